// make_ancestor_interpolation_constraints(), which keeps the field's Q2
// space when Mesh/Wall refinement refines the shared mesh: a mesh with
// hanging nodes (the left half one level finer) is refined once more in a
// band of its fine cells next to the coarse half, so that the 2:1 balance
// refines coarse cells too, whose children must take the interpolant of
// their coarse ancestor. With the constraints the refined mesh must have
// exactly the coarse mesh's free DoFs, and the Q2 solution of
// -div(a grad u) = 1 (u = 0 on the boundary, a piecewise constant on the
// coarse cells) must be the coarse mesh's to round-off: the same integral of
// u, the same energy, the same flux through a line. Without them the
// refined solution differs (printed for contrast). Serial and on 2 ranks.

#include <ferroslosh/core/dof_selection.h>

#include <deal.II/base/mpi.h>
#include <deal.II/base/quadrature_lib.h>

#include <deal.II/lac/affine_constraints.h>
#include <deal.II/lac/dynamic_sparsity_pattern.h>
#include <deal.II/lac/sparsity_tools.h>
#include <deal.II/lac/trilinos_solver.h>
#include <deal.II/lac/trilinos_sparse_matrix.h>
#include <deal.II/lac/trilinos_vector.h>

#include <deal.II/grid/grid_generator.h>

#include <deal.II/distributed/tria.h>

#include <deal.II/dofs/dof_handler.h>
#include <deal.II/dofs/dof_tools.h>

#include <deal.II/fe/fe_q.h>
#include <deal.II/fe/fe_values.h>

#include <deal.II/numerics/vector_tools.h>

#include <cmath>
#include <vector>

#include "../tests.h"

using namespace ferroslosh;

namespace
{
  struct Result
  {
    types::global_dof_index n_dofs;
    types::global_dof_index n_free;
    types::global_dof_index n_interpolated;
    double                  integral;
    double                  energy;
    double                  flux;
  };

  // The coefficient: 4 on the coarse cells right of x = 0.5 and above
  // y = 0.25, 1 elsewhere (constant on every coarse cell).
  double
  coefficient(const Point<2> &p)
  {
    return (p[0] > 0.5 && p[1] > 0.25) ? 4. : 1.;
  }

  void
  make_coarse_mesh(parallel::distributed::Triangulation<2> &triangulation)
  {
    GridGenerator::subdivided_hyper_rectangle(triangulation,
                                              {4, 4},
                                              Point<2>(0, 0),
                                              Point<2>(1, 1));
    for (const auto &cell : triangulation.active_cell_iterators())
      if (cell->is_locally_owned() && cell->center()[0] < 0.5)
        cell->set_refine_flag();
    triangulation.execute_coarsening_and_refinement();
  }

  Result
  solve(const parallel::distributed::Triangulation<2> &triangulation,
        const std::vector<CellId>                     *coarse_cells)
  {
    const MPI_Comm comm = triangulation.get_communicator();
    const FE_Q<2>  fe(2);
    DoFHandler<2>  dof_handler(triangulation);
    dof_handler.distribute_dofs(fe);
    IndexSet relevant;
    DoFTools::extract_locally_relevant_dofs(dof_handler, relevant);

    AffineConstraints<double> constraints;
    constraints.reinit(relevant);
    DoFTools::make_hanging_node_constraints(dof_handler, constraints);
    Result result;
    result.n_interpolated =
      coarse_cells == nullptr ?
        0 :
        make_ancestor_interpolation_constraints(dof_handler,
                                                *coarse_cells,
                                                constraints,
                                                comm);
    types::global_dof_index n_constrained = 0;
    for (const auto i : dof_handler.locally_owned_dofs())
      if (constraints.is_constrained(i))
        ++n_constrained;
    result.n_dofs = dof_handler.n_dofs();
    result.n_free =
      dof_handler.n_dofs() - Utilities::MPI::sum(n_constrained, comm);
    VectorTools::interpolate_boundary_values(dof_handler,
                                             0,
                                             Functions::ZeroFunction<2>(),
                                             constraints);
    constraints.close();

    DynamicSparsityPattern dsp(relevant);
    DoFTools::make_sparsity_pattern(dof_handler, dsp, constraints, false);
    SparsityTools::distribute_sparsity_pattern(dsp,
                                               dof_handler.locally_owned_dofs(),
                                               comm,
                                               relevant);
    TrilinosWrappers::SparseMatrix matrix;
    matrix.reinit(dof_handler.locally_owned_dofs(),
                  dof_handler.locally_owned_dofs(),
                  dsp,
                  comm);
    TrilinosWrappers::MPI::Vector rhs(dof_handler.locally_owned_dofs(), comm);
    TrilinosWrappers::MPI::Vector solution(rhs);

    const QGauss<2>    quadrature(3);
    FEValues<2>        fe_values(fe,
                          quadrature,
                          update_values | update_gradients |
                            update_quadrature_points | update_JxW_values);
    FullMatrix<double> cell_matrix(fe.n_dofs_per_cell(), fe.n_dofs_per_cell());
    Vector<double>     cell_rhs(fe.n_dofs_per_cell());
    std::vector<types::global_dof_index> dofs(fe.n_dofs_per_cell());
    for (const auto &cell : dof_handler.active_cell_iterators())
      if (cell->is_locally_owned())
        {
          fe_values.reinit(cell);
          cell_matrix    = 0;
          cell_rhs       = 0;
          const double a = coefficient(cell->center());
          for (const unsigned int q : fe_values.quadrature_point_indices())
            for (const unsigned int i : fe_values.dof_indices())
              {
                for (const unsigned int j : fe_values.dof_indices())
                  cell_matrix(i, j) += a * fe_values.shape_grad(i, q) *
                                       fe_values.shape_grad(j, q) *
                                       fe_values.JxW(q);
                cell_rhs(i) += fe_values.shape_value(i, q) * fe_values.JxW(q);
              }
          cell->get_dof_indices(dofs);
          constraints.distribute_local_to_global(cell_matrix,
                                                 cell_rhs,
                                                 dofs,
                                                 matrix,
                                                 rhs);
        }
    matrix.compress(VectorOperation::add);
    rhs.compress(VectorOperation::add);

    SolverControl                  control(1, 0, false, false);
    TrilinosWrappers::SolverDirect direct(control);
    direct.solve(matrix, solution, rhs);
    constraints.distribute(solution);
    TrilinosWrappers::MPI::Vector ghosted(dof_handler.locally_owned_dofs(),
                                          relevant,
                                          comm);
    ghosted = solution;

    // The integral of u, the energy int a |grad u|^2 and the flux
    // int a du/dx over the cells left of x = 0.25.
    std::vector<double>       values(quadrature.size());
    std::vector<Tensor<1, 2>> gradients(quadrature.size());
    double                    integral = 0, energy = 0, flux = 0;
    for (const auto &cell : dof_handler.active_cell_iterators())
      if (cell->is_locally_owned())
        {
          fe_values.reinit(cell);
          fe_values.get_function_values(ghosted, values);
          fe_values.get_function_gradients(ghosted, gradients);
          const double a = coefficient(cell->center());
          for (const unsigned int q : fe_values.quadrature_point_indices())
            {
              integral += values[q] * fe_values.JxW(q);
              energy += a * gradients[q].norm_square() * fe_values.JxW(q);
              if (cell->center()[0] < 0.25)
                flux += a * gradients[q][0] * fe_values.JxW(q);
            }
        }
    result.integral = Utilities::MPI::sum(integral, comm);
    result.energy   = Utilities::MPI::sum(energy, comm);
    result.flux     = Utilities::MPI::sum(flux, comm);
    return result;
  }

  void
  print(const std::string &name, const Result &r, const Result *coarse)
  {
    deallog << name << ": " << r.n_dofs << " DoFs, " << r.n_free << " free ("
            << r.n_interpolated << " interpolated); int u " << r.integral
            << ", energy " << r.energy << ", flux " << r.flux;
    if (coarse != nullptr)
      {
        const double difference = std::max(
          {std::abs(r.integral - coarse->integral) / std::abs(coarse->integral),
           std::abs(r.energy - coarse->energy) / std::abs(coarse->energy),
           std::abs(r.flux - coarse->flux) / std::abs(coarse->flux)});
        deallog << "; largest relative difference to the coarse mesh ";
        if (difference < 1e-10)
          deallog << "below 1e-10";
        else
          deallog << std::scientific << std::setprecision(2) << difference
                  << std::defaultfloat << std::setprecision(6);
      }
    deallog << std::endl;
  }
} // namespace

int
main(int argc, char *argv[])
{
  Utilities::MPI::MPI_InitFinalize mpi(argc, argv, 1);
  initlog();
  if (Utilities::MPI::this_mpi_process(MPI_COMM_WORLD) != 0)
    deallog.depth_file(0);

  parallel::distributed::Triangulation<2> coarse(MPI_COMM_WORLD);
  make_coarse_mesh(coarse);
  const Result reference = solve(coarse, nullptr);
  print("coarse mesh (" + std::to_string(coarse.n_global_active_cells()) +
          " cells)",
        reference,
        nullptr);

  parallel::distributed::Triangulation<2> refined(MPI_COMM_WORLD);
  make_coarse_mesh(refined);
  std::vector<CellId> owned;
  for (const auto &cell : refined.active_cell_iterators())
    if (cell->is_locally_owned())
      owned.push_back(cell->id());
  std::vector<CellId> coarse_cells;
  for (const auto &part : Utilities::MPI::all_gather(MPI_COMM_WORLD, owned))
    coarse_cells.insert(coarse_cells.end(), part.begin(), part.end());
  std::sort(coarse_cells.begin(), coarse_cells.end());

  // The fine cells next to the coarse half, and those along y = 0.5: the
  // balance refines the coarse cells beside them.
  for (const auto &cell : refined.active_cell_iterators())
    if (cell->is_locally_owned() && cell->level() == 1 &&
        (cell->center()[0] > 0.375 || std::abs(cell->center()[1] - 0.5) < 0.1))
      cell->set_refine_flag();
  refined.execute_coarsening_and_refinement();
  unsigned int n_coarse_refined = 0;
  for (const auto &cell : refined.active_cell_iterators())
    if (cell->is_locally_owned() && cell->level() == 1 &&
        cell->parent()->center()[0] > 0.5)
      ++n_coarse_refined;
  deallog << "refined mesh: " << refined.n_global_active_cells()
          << " cells, of them "
          << Utilities::MPI::sum(n_coarse_refined, MPI_COMM_WORLD)
          << " children of the coarse half's cells (the balance)" << std::endl;

  print("refined mesh, constrained", solve(refined, &coarse_cells), &reference);
  print("refined mesh, its own space", solve(refined, nullptr), &reference);
}
