// Advection of flat interfaces by uniform velocities, which split PLIC
// advection must reproduce exactly: a horizontal band moved up by v and a
// vertical band moved right by u (20 steps at Courant 0.4, both sweep
// orders), each compared with the exact volume fractions of the moved band.
// Then boundedness and conservation under stress: a disk in a rotation at
// Courant 1 on a 24^2 block, where the sweeps over- and undershoot, must
// keep 0 <= f <= 1 exactly and its volume to 1e-12.

#include <ferroslosh/core/initial_fluid.h>
#include <ferroslosh/interface/interface_tracker.h>

#include <deal.II/base/function_parser.h>

#include <algorithm>
#include <cmath>

#include "../tests.h"

using namespace ferroslosh;
using dealii::deallog;

namespace
{
  // Exact volume fractions of the band lower <= x_d <= upper.
  std::vector<double>
  band(const TankBlock<2> &tank,
       const unsigned int  d,
       const double        lower,
       const double        upper)
  {
    std::vector<double> f(tank.n_cells());
    for (unsigned int c = 0; c < f.size(); ++c)
      {
        const auto   box = tank.cell_box(c);
        const double a = box.lower_bound(d), b = box.upper_bound(d);
        f[c] = std::max(0., std::min(b, upper) - std::max(a, lower)) / (b - a);
      }
    return f;
  }
} // namespace



int
main()
{
  initlog();
  const TankBlock<2> tank(Point<2>(0, 0), Point<2>(1, 1), {20, 20});
  for (const unsigned int d : {1u, 0u})
    {
      InterfaceTracker<2> tracker(tank);
      tracker.set_volume_fractions(band(tank, d, 0.213, 0.517));
      auto         faces = tracker.make_face_velocities();
      const double speed = 0.37;
      std::fill(faces.normal[d].begin(), faces.normal[d].end(), speed);
      const double dt = 0.4 * tank.cell_size(d) / speed;
      for (unsigned int step = 0; step < 20; ++step)
        tracker.advance(faces, dt);
      const double shift = 20 * dt * speed;
      const auto   exact = band(tank, d, 0.213 + shift, 0.517 + shift);
      double       error = 0;
      for (unsigned int c = 0; c < exact.size(); ++c)
        error =
          std::max(error,
                   std::abs(tracker.get_volume_fractions()[c] - exact[c]));
      deallog << (d == 1 ? "horizontal band moved up" :
                           "vertical band moved right")
              << " by " << shift << ": max |f - f_exact| = " << error / 1e-12
              << " x 1e-12" << std::endl;
    }

  // Rotation of an off-centre disk at Courant 1.
  const TankBlock<2> block(Point<2>(-0.5, -0.5), Point<2>(0.5, 0.5), {24, 24});
  GeometryParameters geometry;
  geometry.initial_fluid = GeometryParameters::InitialFluid::level_set;
  geometry.level_set     = "sqrt((x - 0.1)^2 + (y - 0.15)^2) - 0.2";
  InterfaceTracker<2> tracker(block, InterfaceParameters::Normal::youngs);
  tracker.set_volume_fractions(initial_volume_fractions(block, geometry));
  const double      initial_volume = tracker.volume();
  FunctionParser<2> psi(1);
  psi.initialize("x,y", "-0.5*(x^2 + y^2)", {});
  auto faces = tracker.make_face_velocities();
  tracker.interpolate_stream_function(psi, faces);
  const double dt    = 1.0 / tracker.courant_number(faces, 1.0);
  double       f_min = 1, f_max = 0, volume_error = 0;
  unsigned int redistributed = 0;
  for (unsigned int step = 0; step < 200; ++step)
    {
      redistributed += tracker.advance(faces, dt).redistributed;
      for (const double f : tracker.get_volume_fractions())
        {
          f_min = std::min(f_min, f);
          f_max = std::max(f_max, f);
        }
      volume_error =
        std::max(volume_error,
                 std::abs(tracker.volume() - initial_volume) / initial_volume);
    }
  deallog << "rotation at Courant " << tracker.courant_number(faces, dt)
          << ", 200 steps: f in [" << f_min << ", " << f_max
          << "], redistributions " << (redistributed > 0 ? "> 0" : "none")
          << ", volume conserved to 1e-12: "
          << (volume_error <= 1e-12 ? "yes" : "no") << std::endl;
}
