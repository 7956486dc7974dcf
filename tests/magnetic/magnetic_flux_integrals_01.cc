// MagneticProblem::flux_integrals() from its per-region table of shape
// gradient integrals (computed once per mesh and region) against the
// integrals evaluated here with FEValues at every quadrature point, for
// Config. 1 at 40^2 tank cells: the flat layer, the same problem after the
// fluid moved (the table kept, the solution and chi new), another region
// (the tank, with the magnets' remanence outside it), and the coil region
// again. Each integral must agree to 1e-12 of its size; serial and on two
// ranks (each rank sums its own cells). Over the whole domain, whose
// boundary no flux crosses, int B = int x_d div B + boundary terms = 0: the
// weak form tested with x_d, which the Q2 space holds, so the discrete
// solution meets it to the solver's tolerance.


#include <deal.II/base/mpi.h>
#include <deal.II/base/quadrature_lib.h>

#include <deal.II/fe/fe_values.h>

#include <cmath>

#include "../tests.h"
#include "tilted_layer.h"

using namespace ferroslosh;

using tests::scene;
using tests::tilted;

namespace
{
  /** int_region mu0 H and mu0 M, quadrature point by quadrature point. */
  std::pair<Tensor<1, 2>, Tensor<1, 2>>
  direct_integrals(const verification::StaticMagneticSolve<2> &solve,
                   const std::vector<double>                  &fractions,
                   const BoundingBox<2>                       &region)
  {
    const auto     &dof_handler = solve.problem->get_dof_handler();
    const QGauss<2> quadrature(dof_handler.get_fe().degree + 1);
    FEValues<2>     fe_values(dof_handler.get_fe(),
                          quadrature,
                          update_gradients | update_JxW_values);
    TankCellMap<2>  tank_cells;
    tank_cells.reinit(solve.triangulation, solve.tank);
    std::vector<Tensor<1, 2>> gradients(quadrature.size());
    Tensor<1, 2>              field, magnetization;
    for (const auto &cell : dof_handler.active_cell_iterators())
      if (cell->is_locally_owned() && region.point_inside(cell->center()))
        {
          fe_values.reinit(cell);
          fe_values.get_function_gradients(solve.problem->get_solution(),
                                           gradients);
          const double chi = cell->material_id() == MaterialId::tank ?
                               solve.problem->averaged_susceptibility(
                                 fractions[tank_cells(cell)]) :
                               0.;
          for (const unsigned int q : fe_values.quadrature_point_indices())
            {
              field -= vacuum_permeability * gradients[q] * fe_values.JxW(q);
              magnetization -=
                vacuum_permeability * chi * gradients[q] * fe_values.JxW(q);
            }
        }
    return {Utilities::MPI::sum(field, MPI_COMM_WORLD),
            Utilities::MPI::sum(magnetization, MPI_COMM_WORLD)};
  }

  void
  compare(const std::string                          &label,
          const verification::StaticMagneticSolve<2> &solve,
          const std::vector<double>                  &fractions,
          const BoundingBox<2>                       &region)
  {
    const auto table  = solve.problem->flux_integrals(region);
    const auto direct = direct_integrals(solve, fractions, region);
    const auto agree  = [](const Tensor<1, 2> &a, const Tensor<1, 2> &b) {
      return (a - b).norm() <= 1e-12 * b.norm();
    };
    deallog << label << ": int mu0 H = " << 1e6 * table.field_part
            << " uWb/m, int mu0 M = " << 1e6 * table.magnetization_part
            << " uWb/m; against the quadrature "
            << (agree(table.field_part, direct.first) &&
                    agree(table.magnetization_part, direct.second) ?
                  "agree to 1e-12" :
                  "DIFFER")
            << "; int B0 = "
            << 1e6 * (table.flux_density - table.field_part -
                      table.magnetization_part)
            << " uWb/m" << std::endl;
  }
} // namespace

int
main(int argc, char *argv[])
{
  Utilities::MPI::MPI_InitFinalize mpi(argc, argv, 1);
  initlog(8);
  if (Utilities::MPI::this_mpi_process(MPI_COMM_WORLD) != 0)
    deallog.depth_file(0);

  verification::StaticMagneticSolve<2> solve(MPI_COMM_WORLD, scene(1e-10));
  compare("flat layer, coil region",
          solve,
          solve.volume_fraction,
          solve.layout.coil_region);

  const auto fractions = tilted(solve.tank, "0.002");
  solve.problem->update_volume_fraction(fractions);
  solve.problem->solve();
  compare("tilted layer, coil region",
          solve,
          fractions,
          solve.layout.coil_region);
  compare("tilted layer, tank", solve, fractions, solve.layout.tank);
  compare("tilted layer, domain", solve, fractions, solve.layout.domain);
  const auto domain = solve.problem->flux_integrals(solve.layout.domain);
  const auto remanence =
    domain.flux_density - domain.field_part - domain.magnetization_part;
  deallog << "tilted layer, domain: |int B| / |int B0| "
          << (domain.flux_density.norm() < 1e-8 * remanence.norm() ?
                "below 1e-8" :
                "NOT SMALL")
          << std::endl;
  compare("tilted layer, coil region again",
          solve,
          fractions,
          solve.layout.coil_region);
}
