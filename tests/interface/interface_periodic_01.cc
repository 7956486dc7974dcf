// The periodic InterfaceTracker (Scene: capillary wave), across the seam
// x_min = x_max:
// 1. a disk carried by u = (1, 0) at Courant 1 moves exactly one cell per
//    step, so after n_x steps (once round the tank) f must equal the
//    initial field to round-off;
// 2. the same disk carried diagonally by a periodic, divergence-free
//    velocity made discretely divergence-free by the periodic projection:
//    the volume to 1e-12 and 0 <= f <= 1;
// 3. the nodal H(f) is the same at x_min and x_max, and the height-function
//    curvature of a cosine interface A cos(k x) in the seam columns equals
//    that in the middle (the curvature -A k^2 cos(k x) at the crest).

#include <ferroslosh/core/initial_fluid.h>
#include <ferroslosh/interface/interface_tracker.h>

#include <deal.II/base/function_parser.h>

#include <algorithm>
#include <cmath>

#include "../tests.h"

using namespace ferroslosh;
using dealii::deallog;

int
main()
{
  initlog();
  const double       pi = numbers::PI;
  const TankBlock<2> tank(Point<2>(-pi, -pi), Point<2>(pi, pi), {32, 32});
  GeometryParameters geometry;
  geometry.initial_fluid = GeometryParameters::InitialFluid::level_set;
  // A disk cut by the seam.
  geometry.level_set =
    "min(sqrt((x - 2.9)^2 + y^2), sqrt((x + 3.383185307179586)^2 + y^2)) - 0.9";
  const std::vector<double> initial = initial_volume_fractions(tank, geometry);

  {
    InterfaceTracker<2> tracker(tank);
    tracker.set_periodic_x(true);
    tracker.set_volume_fractions(initial);
    auto faces = tracker.make_face_velocities();
    std::fill(faces.normal[0].begin(), faces.normal[0].end(), 1.);
    const double dt = tank.cell_size(0);
    for (unsigned int step = 0; step < tank.n_cells(0); ++step)
      tracker.advance(faces, dt);
    double error = 0;
    for (unsigned int c = 0; c < initial.size(); ++c)
      error =
        std::max(error,
                 std::abs(tracker.get_volume_fractions()[c] - initial[c]));
    deallog << "once round at Courant 1: max |f - f_0| = " << error / 1e-12
            << " x 1e-12" << std::endl;
  }

  {
    InterfaceTracker<2> tracker(tank);
    tracker.set_periodic_x(true);
    tracker.set_volume_fractions(initial);
    const double      volume = tracker.volume();
    FunctionParser<2> velocity(2);
    velocity.initialize("x,y", "1 + 0.3*sin(y); 0.5*cos(x)*cos(y/2)^2", {});
    auto faces = tracker.make_face_velocities();
    tracker.interpolate_velocity(velocity, faces);
    const double divergence = tracker.make_divergence_free(faces);
    // The seam is one face.
    double seam = 0;
    for (unsigned int j = 0; j < tank.n_cells(1); ++j)
      seam = std::max(
        seam,
        std::abs(faces.normal[0][(tank.n_cells(0) + 1) * j] -
                 faces.normal[0][tank.n_cells(0) + (tank.n_cells(0) + 1) * j]));
    const double dt    = 0.5 / tracker.courant_number(faces, 1.0);
    double       f_min = 1, f_max = 0, volume_error = 0;
    for (unsigned int step = 0; step < 150; ++step)
      {
        tracker.advance(faces, dt);
        for (const double f : tracker.get_volume_fractions())
          {
            f_min = std::min(f_min, f);
            f_max = std::max(f_max, f);
          }
        volume_error =
          std::max(volume_error, std::abs(tracker.volume() - volume) / volume);
      }
    deallog << "projection: largest cell outflow before " << divergence
            << ", seam mismatch after " << seam / 1e-12 << " x 1e-12"
            << std::endl
            << "150 steps at Courant 0.5: volume error " << volume_error / 1e-12
            << " x 1e-12, f in [" << f_min << ", " << f_max << "]" << std::endl;
  }

  {
    geometry.level_set = "y - 0.2*cos(x)";
    InterfaceTracker<2> tracker(tank);
    tracker.set_periodic_x(true);
    tracker.set_volume_fractions(initial_volume_fractions(tank, geometry));
    tracker.compute_curvature();
    const auto         H  = tracker.nodal_heaviside();
    const unsigned int nx = tank.n_cells(0), ny = tank.n_cells(1);
    double             mismatch = 0;
    for (unsigned int j = 0; j <= ny; ++j)
      mismatch =
        std::max(mismatch, std::abs(H[(nx + 1) * j] - H[nx + (nx + 1) * j]));
    deallog << "nodal H at x_min and x_max: max difference " << mismatch
            << std::endl;
    // The curvature kappa = div n (n out of the fluid) of y = A cos x at
    // the column centre x_i: -y'' / (1 + y'^2)^(3/2) = A cos x / (...).
    const auto &kappa = tracker.get_curvature();
    const auto &where = tracker.get_curvature_locations();
    for (const unsigned int i : {0u, 1u, nx / 2 - 1, nx / 2, nx - 2, nx - 1})
      for (unsigned int j = 0; j < ny; ++j)
        {
          const unsigned int c = i + nx * j;
          const double       f = tracker.get_volume_fractions()[c];
          if (f > 0 && f < 1)
            {
              const double x = where[c][0];
              const double exact =
                0.2 * std::cos(x) /
                std::pow(1 + std::pow(0.2 * std::sin(x), 2), 1.5);
              deallog << "column " << i << ": kappa " << kappa[c] << ", exact "
                      << exact << std::endl;
            }
        }
  }
}
