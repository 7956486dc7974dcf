// Height-function curvature (Eqs. 2.81-2.85) of circles placed off the grid,
// R/dx = 6.4, 12.8, 25.6: relative L2 and Linf errors against 1/R over the
// interface cells, how each cell's curvature was obtained, and the observed
// order, for the dissertation's height functions (second order) and the
// corrected ones (fourth order on a circle). Then the surface tension force
// (2.80) of a circle centred on a grid line: its integral over the upper half
// must be -2 sigma (the pull of the two cuts through the interface), and over
// the whole tank zero.

#include <ferroslosh/core/initial_fluid.h>
#include <ferroslosh/interface/interface_tracker.h>

#include <cmath>

#include "../tests.h"

using namespace ferroslosh;
using dealii::deallog;

namespace
{
  std::vector<double>
  disk(const TankBlock<2> &tank, const double x, const double y, const double r)
  {
    GeometryParameters geometry;
    geometry.initial_fluid = GeometryParameters::InitialFluid::level_set;
    geometry.level_set = "sqrt((x - " + number_to_string(x) + ")^2 + (y - " +
                         number_to_string(y) + ")^2) - " + number_to_string(r);
    return initial_volume_fractions(tank, geometry);
  }
} // namespace



int
main()
{
  initlog();
  const double radius = 0.16;
  for (const auto method :
       {InterfaceParameters::Curvature::height_function,
        InterfaceParameters::Curvature::corrected_height_function})
    {
      deallog << option_name(method) << ':' << std::endl;
      double previous_l2 = 0, previous_linf = 0;
      for (const unsigned int n : {40u, 80u, 160u})
        {
          const TankBlock<2>  tank(Point<2>(-0.5, -0.5),
                                  Point<2>(0.5, 0.5),
                                  {n, n});
          InterfaceTracker<2> tracker(tank,
                                      InterfaceParameters::Normal::youngs,
                                      method);
          tracker.set_volume_fractions(disk(tank, 0.0123, -0.0217, radius));
          const auto   statistics = tracker.compute_curvature();
          const auto  &f          = tracker.get_volume_fractions();
          double       sum2 = 0, linf = 0;
          unsigned int count = 0;
          for (unsigned int c = 0; c < f.size(); ++c)
            if (f[c] > 0 && f[c] < 1)
              {
                const double e = tracker.get_curvature()[c] * radius - 1;
                sum2 += e * e;
                linf = std::max(linf, std::abs(e));
                ++count;
              }
          const double l2 = std::sqrt(sum2 / count);
          deallog << "R/dx = " << radius * n << ": "
                  << statistics.interface_cells << " cells (heights "
                  << statistics.height_function << ", mean "
                  << statistics.averaged << ", parabola/heights "
                  << statistics.parabola_heights << ", parabola/centres "
                  << statistics.parabola_centres << ", none "
                  << statistics.failed << "), error L2 " << 100 * l2
                  << "%, Linf " << 100 * linf << "%";
          if (previous_l2 > 0)
            deallog << ", order " << std::log2(previous_l2 / l2) << ", "
                    << std::log2(previous_linf / linf);
          deallog << std::endl;
          previous_l2   = l2;
          previous_linf = linf;
        }
    }

  const TankBlock<2>  tank(Point<2>(-0.5, -0.5), Point<2>(0.5, 0.5), {64, 64});
  InterfaceTracker<2> tracker(tank);
  tracker.set_volume_fractions(disk(tank, 0.0123, 0., 0.2));
  tracker.compute_curvature();
  const double sigma = 0.07;
  const auto   force = tracker.surface_tension_force(sigma);
  Tensor<1, 2> total, upper;
  for (unsigned int c = 0; c < force.size(); ++c)
    {
      total += force[c] * tank.cell_volume();
      if (tank.cell_box(c).center()[1] > 0)
        upper += force[c] * tank.cell_volume();
    }
  deallog << "surface tension force, upper half: F_y / (-2 sigma) = "
          << upper[1] / (-2 * sigma) << ", F_x / sigma = " << upper[0] / sigma
          << std::endl
          << "whole tank: |F| / sigma = " << total.norm() / sigma << std::endl;
}
