// The one-fluid solver on plane Poiseuille flow: a channel periodic in x
// with no-slip walls at y = -h/2 and h/2, driven by a body acceleration G,
// integrated with backward Euler to the steady state u = G / (2 nu) (h^2/4 -
// y^2). Prints the relative L2 error of u (the piecewise linear vertex
// profile against the parabola, 3-point Gauss per cell), the largest
// vertical velocity and the observed order for 8, 16, 32 cells across.

#include <ferroslosh/core/harvester_mesh.h>
#include <ferroslosh/core/parameters.h>
#include <ferroslosh/sloshing/sloshing_problem.h>

#include <deal.II/base/mpi.h>

#include <cmath>

#include "../tests.h"
#include "periodic_channel.h"

using namespace ferroslosh;
using dealii::deallog;

int
main(int argc, char *argv[])
{
  Utilities::MPI::MPI_InitFinalize mpi(argc, argv, 1);
  initlog();
  const double       height = 0.02, G = 0.01;
  MaterialParameters materials; // EFH3: 1420 kg/m^3, 0.012 Pa s
  const double       nu =
    materials.ferrofluid_viscosity / materials.ferrofluid_density;
  SloshingParameters parameters    = channel_flow_parameters();
  parameters.integration_parameter = 1;
  const auto exact                 = [&](const double y) {
    return G / (2 * nu) * (height * height / 4 - y * y);
  };

  double previous = 0;
  for (const unsigned int n : {8u, 16u, 32u})
    {
      const Point<2> lower(-height / 2, -height / 2),
        upper(height / 2, height / 2);
      parallel::distributed::Triangulation<2> triangulation(MPI_COMM_WORLD);
      make_periodic_channel(triangulation, lower, upper, n);
      const TankBlock<2> tank(lower, upper, {2, n});

      SloshingProblem<2> flow(MPI_COMM_WORLD,
                              triangulation,
                              tank,
                              materials,
                              parameters);
      flow.setup_dofs();
      const std::vector<double> full(tank.n_cells(), 1.);
      for (unsigned int step = 0; step < 200; ++step)
        flow.advance(0.5 * step, 0.5, full, {});

      const auto   v      = flow.vertex_velocities();
      const double dy     = height / n;
      double       error2 = 0, norm2 = 0, vertical = 0;
      for (const auto &value : v)
        vertical = std::max(vertical, std::abs(value[1]));
      const double gauss[3]   = {-std::sqrt(0.6), 0., std::sqrt(0.6)};
      const double weights[3] = {5. / 9, 8. / 9, 5. / 9};
      for (unsigned int j = 0; j < n; ++j)
        for (unsigned int k = 0; k < 3; ++k)
          {
            const double s = 0.5 * (1 + gauss[k]);
            const double y = lower[1] + (j + s) * dy;
            const double u =
              (1 - s) * v[1 + 3 * j][0] + s * v[1 + 3 * (j + 1)][0];
            error2 += 0.5 * weights[k] * dy * std::pow(u - exact(y), 2);
            norm2 += 0.5 * weights[k] * dy * std::pow(exact(y), 2);
          }
      const double error = std::sqrt(error2 / norm2);
      deallog << n << " cells across: relative L2 error of u " << error
              << ", max |v| / u_max " << vertical / exact(0.);
      if (previous > 0)
        deallog << ", order " << std::log2(previous / error);
      deallog << std::endl;
      previous = error;
    }
}
