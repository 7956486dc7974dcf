#include <ferroslosh/interface/interface_tracker.h>
#include <ferroslosh/core/initial_fluid.h>
#include <iostream>
#include <cmath>
using namespace ferroslosh;
int main(int argc, char**argv){
  const unsigned n = 80; const double R=0.16, cx=0.0123, cy=-0.0217;
  TankBlock<2> tank(Point<2>(-0.5,-0.5), Point<2>(0.5,0.5), {n,n});
  GeometryParameters g; g.initial_fluid="level set"; g.level_set="sqrt((x-0.0123)^2+(y+0.0217)^2)-0.16";
  auto f0 = initial_volume_fractions(tank, g);
  InterfaceTracker<2> tr(tank, "youngs");
  tr.set_volume_fractions(f0);
  tr.compute_curvature();
  for (int j=51;j>=43;--j){ for (int i=46;i<=54;++i) printf("%10.3g ", f0[i+n*j]); printf("   row %d\n", j);} 
  for (unsigned c=0;c<f0.size();++c) if (f0[c]>0 && f0[c]<1) {
    auto x = tr.segment_centre(c);
    double ang = std::atan2(x[1]-cy, x[0]-cx)*180/M_PI;
    double err = tr.get_curvature()[c]*R - 1;
    if (std::abs(err) > 0.003) std::cout << c%n << " " << c/n << " f=" << f0[c] << " ang=" << ang << " err=" << err << " n=" << tr.get_normals()[c] << "\n";
  }
}
