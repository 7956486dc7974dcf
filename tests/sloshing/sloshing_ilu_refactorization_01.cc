// IluRefactorization, the flow's ILU(k) refactorised in place: on a
// nonsymmetric Q1 convection-diffusion matrix (16 x 16 cells, a cell-wise
// varying velocity, Dirichlet rows), factorised by deal.II's
// PreconditionILU (Ifpack) for one set of values, then reassembled with
// other values into the same matrix and refactorised by this class. Its
// preconditioner must give, to the bit, what a fresh Ifpack factorisation
// of the new values gives (the same L, D, U), for fill levels 0-2; the stale
// factors of the first values differ (printed for contrast), and GMRES
// converges with the refactorised ones. Serial and on 2 ranks (each rank's
// diagonal block, additive Schwarz without overlap).

#include <ferroslosh/sloshing/ilu_refactorization.h>

#include <deal.II/base/mpi.h>
#include <deal.II/base/quadrature_lib.h>

#include <deal.II/lac/affine_constraints.h>
#include <deal.II/lac/dynamic_sparsity_pattern.h>
#include <deal.II/lac/solver_control.h>
#include <deal.II/lac/sparsity_tools.h>
#include <deal.II/lac/trilinos_precondition.h>
#include <deal.II/lac/trilinos_solver.h>
#include <deal.II/lac/trilinos_sparse_matrix.h>
#include <deal.II/lac/trilinos_vector.h>

#include <deal.II/grid/grid_generator.h>

#include <deal.II/distributed/tria.h>

#include <deal.II/dofs/dof_handler.h>
#include <deal.II/dofs/dof_renumbering.h>
#include <deal.II/dofs/dof_tools.h>

#include <deal.II/fe/fe_q.h>
#include <deal.II/fe/fe_values.h>

#include <deal.II/numerics/vector_tools.h>

#include <Ifpack_Preconditioner.h>
#include <cmath>

#include "../tests.h"

using namespace dealii;
using namespace ferroslosh;

namespace
{
  // The convection-diffusion operator -nu Laplace u + b . grad u with
  // b = s (cos(3x + y), sin(x - 2y)) (1 + cell index mod 3) on each cell.
  void
  assemble(const DoFHandler<2>             &dof_handler,
           const AffineConstraints<double> &constraints,
           const double                     viscosity,
           const double                     speed,
           TrilinosWrappers::SparseMatrix  &matrix)
  {
    matrix = 0;
    const QGauss<2>    quadrature(2);
    FEValues<2>        fe_values(dof_handler.get_fe(),
                          quadrature,
                          update_values | update_gradients |
                            update_quadrature_points | update_JxW_values);
    const unsigned int n = dof_handler.get_fe().n_dofs_per_cell();
    FullMatrix<double> cell_matrix(n, n);
    std::vector<types::global_dof_index> indices(n);
    for (const auto &cell : dof_handler.active_cell_iterators())
      if (cell->is_locally_owned())
        {
          fe_values.reinit(cell);
          cell_matrix         = 0;
          const double weight = 1 + cell->active_cell_index() % 3;
          for (const unsigned int q : fe_values.quadrature_point_indices())
            {
              const Point<2> &x = fe_values.quadrature_point(q);
              Tensor<1, 2>    velocity;
              velocity[0] = speed * weight * std::cos(3 * x[0] + x[1]);
              velocity[1] = speed * weight * std::sin(x[0] - 2 * x[1]);
              for (const unsigned int i : fe_values.dof_indices())
                for (const unsigned int j : fe_values.dof_indices())
                  cell_matrix(i, j) +=
                    (viscosity * fe_values.shape_grad(i, q) *
                       fe_values.shape_grad(j, q) +
                     fe_values.shape_value(i, q) *
                       (velocity * fe_values.shape_grad(j, q))) *
                    fe_values.JxW(q);
            }
          cell->get_dof_indices(indices);
          constraints.distribute_local_to_global(cell_matrix, indices, matrix);
        }
    matrix.compress(VectorOperation::add);
  }



  double
  max_difference(const TrilinosWrappers::MPI::Vector &a,
                 const TrilinosWrappers::MPI::Vector &b)
  {
    TrilinosWrappers::MPI::Vector difference(a);
    difference -= b;
    return difference.linfty_norm();
  }
} // namespace



int
main(int argc, char *argv[])
{
  Utilities::MPI::MPI_InitFinalize mpi(argc, argv, 1);
  initlog();
  const MPI_Comm communicator = MPI_COMM_WORLD;
  if (Utilities::MPI::this_mpi_process(communicator) != 0)
    deallog.depth_file(0);

  parallel::distributed::Triangulation<2> triangulation(communicator);
  GridGenerator::hyper_cube(triangulation);
  triangulation.refine_global(4);
  const FE_Q<2> fe(1);
  DoFHandler<2> dof_handler(triangulation);
  dof_handler.distribute_dofs(fe);
  DoFRenumbering::Cuthill_McKee(dof_handler);
  const IndexSet owned = dof_handler.locally_owned_dofs();
  IndexSet       relevant;
  DoFTools::extract_locally_relevant_dofs(dof_handler, relevant);

  AffineConstraints<double> constraints(relevant);
  VectorTools::interpolate_boundary_values(dof_handler,
                                           0,
                                           Functions::ZeroFunction<2>(),
                                           constraints);
  constraints.close();
  DynamicSparsityPattern pattern(relevant);
  DoFTools::make_sparsity_pattern(dof_handler, pattern, constraints, false);
  SparsityTools::distribute_sparsity_pattern(pattern,
                                             owned,
                                             communicator,
                                             relevant);
  TrilinosWrappers::SparseMatrix matrix;
  matrix.reinit(owned, owned, pattern, communicator);
  deallog << "DoFs: " << dof_handler.n_dofs() << std::endl;

  // x: a smooth right-hand side to apply the preconditioners to.
  TrilinosWrappers::MPI::Vector x(owned, communicator), fast(x), fresh(x),
    stale(x);
  for (const auto i : owned)
    x(i) = std::sin(0.37 * i) + 0.1 * std::cos(0.011 * i * i);
  x.compress(VectorOperation::insert);

  for (const unsigned int fill : {0U, 1U, 2U})
    {
      assemble(dof_handler, constraints, 0.1, 1., matrix);
      TrilinosWrappers::PreconditionILU ilu;
      ilu.initialize(matrix,
                     TrilinosWrappers::PreconditionILU::AdditionalData(fill));
      IluRefactorization refactorization;
      const bool         bound =
        refactorization.initialize(matrix.trilinos_matrix(),
                                   dynamic_cast<Ifpack_Preconditioner &>(
                                     ilu.trilinos_operator()));
      ilu.vmult(stale, x);

      assemble(dof_handler, constraints, 0.05, 2., matrix);
      refactorization.refactorize();
      ilu.vmult(fast, x);

      TrilinosWrappers::PreconditionILU reference;
      reference.initialize(matrix,
                           TrilinosWrappers::PreconditionILU::AdditionalData(
                             fill));
      reference.vmult(fresh, x);

      TrilinosWrappers::MPI::Vector solution(owned, communicator);
      SolverControl control(200, 1e-10 * x.l2_norm(), false, false);
      TrilinosWrappers::SolverGMRES gmres(control);
      gmres.solve(matrix, solution, x, ilu);

      deallog << "ILU(" << fill << "): bound " << (bound ? "yes" : "no")
              << ", refactorised vs fresh Ifpack: max difference "
              << max_difference(fast, fresh) << " (identical: "
              << (max_difference(fast, fresh) == 0 ? "yes" : "no")
              << "); stale factors differ by "
              << (max_difference(stale, fresh) > 1e-6 ? "more" : "less")
              << " than 1e-6; GMRES with the refactorised ILU: "
              << control.last_step() << " iterations" << std::endl;
    }
}
