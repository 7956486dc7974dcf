// Mesh/Wall refinement on plane Poiseuille flow: the channel of
// sloshing_poiseuille_01 (periodic in x, no-slip walls at y = -h/2, h/2),
// 4 tank cells across, its flow cells refined L = 0, 1, 2 times at the walls
// (refine_tank_walls(): 2^L x 2^L flow cells in the tank cells at a wall,
// 2^(L-1) x 2^(L-1) in the next ring, with hanging nodes between the rings).
// Backward Euler to the steady state u = G / (2 nu) (h^2/4 - y^2). Q1 is
// nodally exact for this profile on any mesh, so
// - the tank-vertex velocities must be the parabola's values (relative error
//   at the solver's tolerance): the assembly on the refined cells (scaled
//   shape gradients and weights) and the hanging-node constraints;
// - SloshingProblem::face_velocity_excess() on the x faces must equal the
//   trapezoid of the parabola over the row's flow nodes minus the mean of
//   its two tank vertices (exact to the same tolerance), and 0 on the y
//   faces;
// - the VOF's face mean (vertex mean + excess) must approach the exact
//   mean of the parabola over each tank row as L grows: the error of the
//   wall row falls by 4 per level (the trapezoid's h^2), which is what the
//   refinement gives the interface's fluxes next to a no-slip wall.

#include <ferroslosh/core/harvester_mesh.h>
#include <ferroslosh/core/parameters.h>
#include <ferroslosh/sloshing/sloshing_problem.h>

#include <deal.II/base/mpi.h>

#include <algorithm>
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
  const unsigned int n = 4;
  MaterialParameters materials; // EFH3: 1420 kg/m^3, 0.012 Pa s
  const double       nu =
    materials.ferrofluid_viscosity / materials.ferrofluid_density;
  SloshingParameters parameters    = channel_flow_parameters();
  parameters.integration_parameter = 1;
  const auto exact                 = [&](const double y) {
    return G / (2 * nu) * (height * height / 4 - y * y);
  };
  // The exact integral of the parabola over [a, b].
  const auto integral = [&](const double a, const double b) {
    return G / (2 * nu) *
           (height * height / 4 * (b - a) - (b * b * b - a * a * a) / 3);
  };
  const double u_max = exact(0.);

  for (const unsigned int levels : {0u, 1u, 2u})
    {
      const Point<2> lower(-height / 2, -height / 2),
        upper(height / 2, height / 2);
      parallel::distributed::Triangulation<2> triangulation(
        MPI_COMM_WORLD,
        Triangulation<2>::limit_level_difference_at_vertices);
      make_periodic_channel(triangulation, lower, upper, n);
      const TankBlock<2> tank(lower, upper, {2, n});
      refine_tank_walls(triangulation, tank, levels, true);

      SloshingProblem<2> flow(MPI_COMM_WORLD,
                              triangulation,
                              tank,
                              materials,
                              parameters);
      flow.setup_dofs();
      const std::vector<double> full(tank.n_cells(), 1.);
      for (unsigned int step = 0; step < 200; ++step)
        flow.advance(0.5 * step, 0.5, full, {});

      const double dy           = height / n;
      const auto   v            = flow.vertex_velocities();
      double       vertex_error = 0;
      for (unsigned int j = 0; j <= n; ++j)
        for (unsigned int i = 0; i <= 2; ++i)
          vertex_error =
            std::max(vertex_error,
                     std::abs(v[i + 3 * j][0] - exact(lower[1] + j * dy)));

      const auto excess       = flow.face_velocity_excess(v);
      double     excess_error = 0, y_excess = 0, wall_row = 0, centre_row = 0;
      for (unsigned int j = 0; j < n; ++j)
        {
          // The flow nodes of row j: 2^level intervals.
          const unsigned int ring  = std::min(j, n - 1 - j);
          const unsigned int parts = 1u << (ring < levels ? levels - ring : 0);
          const double       a = lower[1] + j * dy, b = a + dy;
          double             trapezoid = 0;
          for (unsigned int p = 0; p < parts; ++p)
            trapezoid +=
              0.5 *
              (exact(a + p * dy / parts) + exact(a + (p + 1) * dy / parts)) /
              parts;
          const double vertex_mean = 0.5 * (exact(a) + exact(b));
          for (unsigned int i = 0; i <= 2; ++i)
            {
              const unsigned int k = i + 3 * j;
              const double       expected =
                excess.empty() ? 0. : trapezoid - vertex_mean;
              const double computed = excess[0].empty() ? 0. : excess[0][k];
              excess_error =
                std::max(excess_error, std::abs(computed - expected));
              const double face_mean =
                0.5 * (v[i + 3 * j][0] + v[i + 3 * (j + 1)][0]) + computed;
              const double error = std::abs(face_mean - integral(a, b) / dy);
              if (ring == 0)
                wall_row = std::max(wall_row, error);
              else
                centre_row = std::max(centre_row, error);
            }
        }
      for (const double e : excess[1])
        y_excess = std::max(y_excess, std::abs(e));
      deallog << "L = " << levels << ": " << triangulation.n_active_cells()
              << " flow cells; tank-vertex error / u_max "
              << vertex_error / u_max << "; face excess error / u_max "
              << excess_error / u_max << ", y faces " << y_excess / u_max
              << "; face mean error / u_max: wall row " << wall_row / u_max
              << ", inner row " << centre_row / u_max << std::endl;
    }
}
