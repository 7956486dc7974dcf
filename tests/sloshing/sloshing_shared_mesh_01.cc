// The flow on the tank's cells of a larger mesh (the harvester's domain mesh,
// which the field shares) against the flow on a mesh of the tank alone: a
// 4 x 4 tank, half full of EFH3 under air, pushed sideways by a body
// acceleration of 2 m/s^2 for 20 steps. The larger mesh is 12 x 12 cells of
// the tank's size with the tank in its middle; the air cells along the
// tank's left wall are refined once, so that the wall has hanging nodes on
// its outer side. With Mesh/Wall refinement L = 1 the tank's cells next to
// the walls are refined on both meshes (and, on the larger one, the air
// beside them as far as the 2:1 balance needs).
//
// The two must be the same discrete problem: the same number of flow DoFs,
// and the tank-vertex velocities and the tank cells' mean pressures equal
// to 1e-6 of their largest values (the DoF numbering and, on 2 ranks, the
// partition change the ILU-preconditioned GMRES's iterates within its
// tolerance: 2e-8 measured on 2 ranks, 1e-15 on one). This checks the hp
// DoFHandler with FE_Nothing outside the tank, the no-slip walls on the
// faces between the tank and the other cells (make_wall_constraints()),
// the hanging nodes kept between flow cells only, and the assembly on
// tank cells that are not the mesh's coarsest.

#include <ferroslosh/core/harvester_mesh.h>
#include <ferroslosh/core/parameters.h>
#include <ferroslosh/sloshing/sloshing_problem.h>

#include <deal.II/base/mpi.h>

#include <deal.II/grid/grid_generator.h>

#include <deal.II/distributed/tria.h>

#include <algorithm>
#include <cmath>

#include "../tests.h"

using namespace ferroslosh;
using dealii::deallog;

namespace
{
  struct FlowResult
  {
    types::global_dof_index   n_dofs = 0;
    std::vector<Tensor<1, 2>> velocity;
    std::vector<double>       pressure;
    unsigned long long        n_cells = 0;
  };

  FlowResult
  run_flow(parallel::distributed::Triangulation<2> &triangulation,
           const TankBlock<2>                      &tank)
  {
    MaterialParameters materials; // EFH3 under air
    SloshingParameters parameters;
    parameters.body_acceleration = "2, 0";
    SloshingProblem<2> flow(MPI_COMM_WORLD,
                            triangulation,
                            tank,
                            materials,
                            parameters);
    flow.setup_dofs();
    // The lower two rows full of the ferrofluid.
    std::vector<double> fraction(tank.n_cells(), 0.);
    for (unsigned int c = 0; c < tank.n_cells(); ++c)
      if (tank.position_of(c)[1] < 2)
        fraction[c] = 1;
    for (unsigned int step = 0; step < 20; ++step)
      flow.advance(0.01 * step, 0.01, fraction, {});
    return {flow.n_dofs(),
            flow.vertex_velocities(),
            flow.cell_mean_pressure(),
            triangulation.n_global_active_cells()};
  }
} // namespace

int
main(int argc, char *argv[])
{
  Utilities::MPI::MPI_InitFinalize mpi(argc, argv, 1);
  initlog();
  if (Utilities::MPI::this_mpi_process(MPI_COMM_WORLD) != 0)
    deallog.depth_file(0);
  const double       h = 0.01;
  const Point<2>     lower(0, 0), upper(4 * h, 4 * h);
  const TankBlock<2> tank(lower, upper, {4, 4});

  for (const unsigned int levels : {0u, 1u})
    {
      parallel::distributed::Triangulation<2> alone(
        MPI_COMM_WORLD,
        Triangulation<2>::limit_level_difference_at_vertices);
      GridGenerator::subdivided_hyper_rectangle(alone, {4, 4}, lower, upper);
      refine_tank_walls(alone, tank, levels, false);
      const FlowResult reference = run_flow(alone, tank);

      parallel::distributed::Triangulation<2> domain(
        MPI_COMM_WORLD,
        Triangulation<2>::limit_level_difference_at_vertices);
      GridGenerator::subdivided_hyper_rectangle(domain,
                                                {12, 12},
                                                Point<2>(-4 * h, -4 * h),
                                                Point<2>(8 * h, 8 * h));
      for (const auto &cell : domain.active_cell_iterators())
        if (cell->is_locally_owned() && cell->center()[0] > -h &&
            cell->center()[0] < 0 && cell->center()[1] > 0 &&
            cell->center()[1] < 4 * h)
          cell->set_refine_flag();
      domain.execute_coarsening_and_refinement();
      refine_tank_walls(domain, tank, levels, false);
      const FlowResult shared = run_flow(domain, tank);

      double velocity_difference = 0, velocity_max = 0;
      for (unsigned int k = 0; k < reference.velocity.size(); ++k)
        {
          velocity_difference =
            std::max(velocity_difference,
                     (shared.velocity[k] - reference.velocity[k]).norm());
          velocity_max = std::max(velocity_max, reference.velocity[k].norm());
        }
      double pressure_difference = 0, pressure_max = 0;
      for (unsigned int c = 0; c < reference.pressure.size(); ++c)
        {
          pressure_difference =
            std::max(pressure_difference,
                     std::abs(shared.pressure[c] - reference.pressure[c]));
          pressure_max =
            std::max(pressure_max, std::abs(reference.pressure[c]));
        }
      deallog << "L = " << levels << ": " << reference.n_cells
              << " cells of the tank alone, " << shared.n_cells
              << " of the larger mesh; flow DoFs " << reference.n_dofs
              << " and " << shared.n_dofs << std::endl
              << "  max |V| " << (velocity_max > 1e-3 ? "above" : "BELOW")
              << " 1 mm/s; velocity difference / max |V| below 1e-6: "
              << (velocity_difference <= 1e-6 * velocity_max ? "yes" : "NO")
              << "; mean-pressure difference / max |p| below 1e-6: "
              << (pressure_difference <= 1e-6 * pressure_max ? "yes" : "NO")
              << std::endl;
    }
}
