#include <ferroslosh/magnetic/field_multigrid.h>

#include <deal.II/base/index_set.h>
#include <deal.II/base/quadrature_lib.h>

#include <deal.II/lac/affine_constraints.h>
#include <deal.II/lac/full_matrix.h>
#include <deal.II/lac/la_parallel_vector.h>
#include <deal.II/lac/precondition.h>
#include <deal.II/lac/trilinos_solver.h>
#include <deal.II/lac/trilinos_sparse_matrix.h>
#include <deal.II/lac/trilinos_sparsity_pattern.h>

#include <deal.II/dofs/dof_tools.h>

#include <deal.II/fe/fe_q.h>
#include <deal.II/fe/fe_values.h>
#include <deal.II/fe/mapping_q1.h>

#include <deal.II/matrix_free/matrix_free.h>
#include <deal.II/matrix_free/operators.h>
#include <deal.II/multigrid/mg_coarse.h>
#include <deal.II/multigrid/mg_constrained_dofs.h>
#include <deal.II/multigrid/mg_matrix.h>
#include <deal.II/multigrid/mg_smoother.h>
#include <deal.II/multigrid/mg_tools.h>
#include <deal.II/multigrid/mg_transfer_matrix_free.h>
#include <deal.II/multigrid/multigrid.h>

#include <algorithm>
#include <array>
#include <limits>

namespace ferroslosh
{
  namespace
  {
    /**
     * The coarse-grid solve of the V-cycle: a sparse direct factorisation
     * (Amesos KLU) of the assembled level-0 matrix. The coarse grid of the
     * harvester mesh is graded over the whole domain (aspect ratios up to
     * the growth ratio's reach): an iterative coarse solve would need
     * hundreds of iterations per cycle.
     */
    class CoarseDirectSolve
      : public MGCoarseGridBase<LinearAlgebra::distributed::Vector<float>>
    {
    public:
      /** Factorise `matrix` (level 0, `pinned` its pinned DoF). */
      void
      initialize(const TrilinosWrappers::SparseMatrix &matrix,
                 const types::global_dof_index         pinned)
      {
        this->pinned = pinned;
        solver.initialize(matrix);
        x.reinit(matrix.locally_owned_domain_indices(),
                 matrix.get_mpi_communicator());
        b.reinit(x);
      }

      void
      operator()(
        const unsigned int,
        LinearAlgebra::distributed::Vector<float>       &dst,
        const LinearAlgebra::distributed::Vector<float> &src) const override
      {
        b.copy_locally_owned_data_from(src);
        if (b.locally_owned_elements().is_element(pinned))
          b(pinned) = 0;
        solver.solve(x, b);
        dst.copy_locally_owned_data_from(x);
      }

    private:
      types::global_dof_index                pinned = 0;
      SolverControl                          control{1, 0., false, false};
      mutable TrilinosWrappers::SolverDirect solver{control};
      mutable LinearAlgebra::distributed::Vector<double> x, b;
    };



    /**
     * The level-0 DoF the active mesh pins (dof_selection.h's
     * top_centre_dof()): of the support points on the top boundary (the
     * largest y of the mesh), the one nearest to `point`, the smallest x on
     * a tie; the same on every rank. The coarse grid is not refined along
     * the outer boundary, so this is the DoF of the same point.
     */
    template <int dim>
    types::global_dof_index
    coarse_pinned_dof(const DoFHandler<dim> &dof_handler,
                      const Mapping<dim>    &mapping,
                      const Point<dim>      &point,
                      const MPI_Comm         mpi_communicator)
    {
      const auto &unit_points = dof_handler.get_fe().get_unit_support_points();
      std::vector<types::global_dof_index> indices(
        dof_handler.get_fe().n_dofs_per_cell());
      std::array<double, 3> best = {{std::numeric_limits<double>::max(),
                                     std::numeric_limits<double>::max(),
                                     -1.}};
      for (const auto &cell : dof_handler.mg_cell_iterators_on_level(0))
        if (cell->is_locally_owned_on_level())
          {
            cell->get_mg_dof_indices(indices);
            for (unsigned int i = 0; i < unit_points.size(); ++i)
              {
                const Point<dim> p =
                  mapping.transform_unit_to_real_cell(cell, unit_points[i]);
                if (std::abs(p[1] - point[1]) > 1e-9 * cell->diameter())
                  continue;
                const double distance = p.distance(point);
                if (distance < best[0] ||
                    (distance == best[0] && p[0] < best[1]))
                  best = {{distance, p[0], double(indices[i])}};
              }
          }
      for (const auto &c : Utilities::MPI::all_gather(mpi_communicator, best))
        if (c[0] < best[0] || (c[0] == best[0] && c[1] < best[1]))
          best = c;
      AssertThrow(best[2] >= 0,
                  ExcMessage("No coarse degree of freedom on the top "
                             "boundary to pin."));
      return static_cast<types::global_dof_index>(best[2]);
    }
  } // namespace



  template <int dim>
  struct FieldMultigrid<dim>::Implementation
  {
    using LevelVector = LinearAlgebra::distributed::Vector<float>;
    // Q2 with the 3-point Gauss rule of the Trilinos assembly.
    using LevelOperator =
      MatrixFreeOperators::LaplaceOperator<dim, 2, 3, 1, LevelVector>;
    using Smoother = PreconditionChebyshev<LevelOperator, LevelVector>;

    Implementation(const DoFHandler<dim> &dof_handler,
                   const Point<dim>      &pinned_point,
                   const unsigned int     smoother_degree,
                   const MPI_Comm         mpi_communicator);

    const DoFHandler<dim>  &dof_handler;
    const unsigned int      smoother_degree;
    const MappingQ1<dim>    mapping;
    MGConstrainedDoFs       mg_constrained_dofs;
    types::global_dof_index coarse_dofs = 0;

    MGLevelObject<LevelOperator> operators;
    MGLevelObject<std::shared_ptr<Table<2, VectorizedArray<float>>>>
      coefficients;
    MGLevelObject<MatrixFreeOperators::MGInterfaceOperator<LevelOperator>>
                                     interface_operators;
    MGTransferMatrixFree<dim, float> transfer;

    TrilinosWrappers::SparseMatrix coarse_matrix;
    types::global_dof_index        pinned_dof = 0;

    mg::SmootherRelaxation<Smoother, LevelVector> smoother;
    CoarseDirectSolve                             coarse;
    std::unique_ptr<mg::Matrix<LevelVector>>      level_matrices;
    std::unique_ptr<mg::Matrix<LevelVector>>      edge_matrices;
    std::unique_ptr<Multigrid<LevelVector>>       multigrid;
    std::unique_ptr<
      PreconditionMG<dim, LevelVector, MGTransferMatrixFree<dim, float>>>
      preconditioner;

    mutable LinearAlgebra::distributed::Vector<double> src_copy, dst_copy;
  };



  template <int dim>
  FieldMultigrid<dim>::Implementation::Implementation(
    const DoFHandler<dim> &dof_handler,
    const Point<dim>      &pinned_point,
    const unsigned int     smoother_degree,
    const MPI_Comm         mpi_communicator)
    : dof_handler(dof_handler)
    , smoother_degree(smoother_degree)
  {
    const unsigned int n_levels =
      dof_handler.get_triangulation().n_global_levels();
    AssertThrow(dof_handler.has_level_dofs(),
                ExcMessage("The field's geometric multigrid needs the level "
                           "DoFs of the mesh (distribute_mg_dofs())."));

    // The field equation is a pure Neumann problem pinned at one point
    // (Eq. 2.11). The levels above 0 cover only part of the domain and are
    // closed by their refinement edges; level 0 covers it all and is
    // pinned at its vertex nearest to that point.
    mg_constrained_dofs.initialize(dof_handler);
    pinned_dof =
      coarse_pinned_dof(dof_handler, mapping, pinned_point, mpi_communicator);
    {
      IndexSet relevant;
      DoFTools::extract_locally_relevant_level_dofs(dof_handler, 0, relevant);
      IndexSet pinned_set(dof_handler.n_dofs(0));
      if (relevant.is_element(pinned_dof))
        pinned_set.add_index(pinned_dof);
      mg_constrained_dofs.add_boundary_indices(dof_handler, 0, pinned_set);
    }
    coarse_dofs = dof_handler.n_dofs(0);
    {
      IndexSet relevant;
      DoFTools::extract_locally_relevant_level_dofs(dof_handler, 0, relevant);
      TrilinosWrappers::SparsityPattern pattern(
        dof_handler.locally_owned_mg_dofs(0),
        dof_handler.locally_owned_mg_dofs(0),
        relevant,
        mpi_communicator);
      MGTools::make_sparsity_pattern(dof_handler, pattern, 0);
      pattern.compress();
      coarse_matrix.reinit(pattern);
    }

    operators.resize(0, n_levels - 1);
    coefficients.resize(0, n_levels - 1);
    interface_operators.resize(0, n_levels - 1);
    for (unsigned int level = 0; level < n_levels; ++level)
      {
        IndexSet relevant;
        DoFTools::extract_locally_relevant_level_dofs(dof_handler,
                                                      level,
                                                      relevant);
        AffineConstraints<double> level_constraints;
        level_constraints.reinit(relevant);
        if (mg_constrained_dofs.get_boundary_indices(level).size() > 0)
          level_constraints.add_lines(
            mg_constrained_dofs.get_boundary_indices(level) & relevant);
        level_constraints.close();

        typename MatrixFree<dim, float>::AdditionalData data;
        data.tasks_parallel_scheme =
          MatrixFree<dim, float>::AdditionalData::none;
        data.mapping_update_flags = update_gradients | update_JxW_values;
        data.mg_level             = level;
        const auto matrix_free    = std::make_shared<MatrixFree<dim, float>>();
        matrix_free->reinit(mapping,
                            dof_handler,
                            level_constraints,
                            QGauss<1>(3),
                            data);
        operators[level].initialize(matrix_free, mg_constrained_dofs, level);

        coefficients[level] =
          std::make_shared<Table<2, VectorizedArray<float>>>(
            matrix_free->n_cell_batches(),
            1);
        operators[level].set_coefficient(coefficients[level]);
        interface_operators[level].initialize(operators[level]);
      }

    transfer.initialize_constraints(mg_constrained_dofs);
    transfer.build(dof_handler);

    level_matrices = std::make_unique<mg::Matrix<LevelVector>>(operators);
    edge_matrices =
      std::make_unique<mg::Matrix<LevelVector>>(interface_operators);
    multigrid = std::make_unique<Multigrid<LevelVector>>(*level_matrices,
                                                         coarse,
                                                         transfer,
                                                         smoother,
                                                         smoother);
    multigrid->set_edge_matrices(*edge_matrices, *edge_matrices);
    preconditioner = std::make_unique<
      PreconditionMG<dim, LevelVector, MGTransferMatrixFree<dim, float>>>(
      dof_handler,
      *multigrid,
      transfer);

    src_copy.reinit(dof_handler.locally_owned_dofs(), mpi_communicator);
    dst_copy.reinit(dof_handler.locally_owned_dofs(), mpi_communicator);
  }



  template <int dim>
  FieldMultigrid<dim>::FieldMultigrid(const DoFHandler<dim> &dof_handler,
                                      const Point<dim>      &pinned_point,
                                      const unsigned int     smoother_degree,
                                      const MPI_Comm         mpi_communicator)
    : implementation(std::make_unique<Implementation>(dof_handler,
                                                      pinned_point,
                                                      smoother_degree,
                                                      mpi_communicator))
  {
  }



  template <int dim>
  FieldMultigrid<dim>::~FieldMultigrid() = default;



  template <int dim>
  void
  FieldMultigrid<dim>::set_coefficient(
    const std::function<
      double(const typename Triangulation<dim>::cell_iterator &)> &coefficient)
  {
    auto &impl     = *implementation;
    using Smoother = typename Implementation::Smoother;
    MGLevelObject<typename Smoother::AdditionalData> smoother_data;
    smoother_data.resize(0, impl.operators.max_level());
    for (unsigned int level = 0; level <= impl.operators.max_level(); ++level)
      {
        const auto &matrix_free = *impl.operators[level].get_matrix_free();
        auto       &table       = *impl.coefficients[level];
        for (unsigned int batch = 0; batch < matrix_free.n_cell_batches();
             ++batch)
          {
            VectorizedArray<float> value = 1.f;
            for (unsigned int lane = 0;
                 lane < matrix_free.n_active_entries_per_cell_batch(batch);
                 ++lane)
              value[lane] =
                coefficient(matrix_free.get_cell_iterator(batch, lane));
            table(batch, 0) = value;
          }
        impl.operators[level].compute_diagonal();

        auto &data = smoother_data[level];
        if (level > 0)
          {
            // Chebyshev over the upper part of each level's spectrum
            // (step-37's choice of range); the coarser level takes the rest.
            data.smoothing_range     = 15.;
            data.degree              = impl.smoother_degree;
            data.eig_cg_n_iterations = 10;
          }
        else
          {
            // Level 0 is solved directly (CoarseDirectSolve); its smoother
            // is never applied.
            data.degree = 1;
          }
        data.preconditioner =
          impl.operators[level].get_matrix_diagonal_inverse();
      }
    impl.smoother.initialize(impl.operators, smoother_data);

    // The coarse matrix, assembled as the system matrix is, with the pinned
    // row and column eliminated.
    {
      AffineConstraints<double> pin;
      pin.add_line(impl.pinned_dof);
      pin.close();
      impl.coarse_matrix                      = 0;
      const auto                          &fe = impl.dof_handler.get_fe();
      const QGauss<dim>                    quadrature(fe.degree + 1);
      FEValues<dim>                        fe_values(impl.mapping,
                              fe,
                              quadrature,
                              update_gradients | update_JxW_values);
      FullMatrix<double>                   cell_matrix(fe.n_dofs_per_cell(),
                                     fe.n_dofs_per_cell());
      std::vector<types::global_dof_index> indices(fe.n_dofs_per_cell());
      for (const auto &cell : impl.dof_handler.mg_cell_iterators_on_level(0))
        if (cell->is_locally_owned_on_level())
          {
            fe_values.reinit(cell);
            const double value = coefficient(cell);
            cell_matrix        = 0;
            for (const unsigned int q : fe_values.quadrature_point_indices())
              for (const unsigned int i : fe_values.dof_indices())
                for (const unsigned int j : fe_values.dof_indices())
                  cell_matrix(i, j) += value * fe_values.shape_grad(i, q) *
                                       fe_values.shape_grad(j, q) *
                                       fe_values.JxW(q);
            cell->get_mg_dof_indices(indices);
            pin.distribute_local_to_global(cell_matrix,
                                           indices,
                                           impl.coarse_matrix);
          }
      impl.coarse_matrix.compress(VectorOperation::add);
      impl.coarse.initialize(impl.coarse_matrix, impl.pinned_dof);
    }
  }



  template <int dim>
  void
  FieldMultigrid<dim>::vmult(TrilinosWrappers::MPI::Vector       &dst,
                             const TrilinosWrappers::MPI::Vector &src) const
  {
    auto &impl = *implementation;
    AssertDimension(src.locally_owned_size(),
                    impl.src_copy.locally_owned_size());
    std::copy(src.begin(), src.end(), impl.src_copy.begin());
    impl.preconditioner->vmult(impl.dst_copy, impl.src_copy);
    std::copy(impl.dst_copy.begin(), impl.dst_copy.end(), dst.begin());
  }



  template <int dim>
  unsigned int
  FieldMultigrid<dim>::n_levels() const
  {
    return implementation->operators.max_level() + 1;
  }



  template <int dim>
  types::global_dof_index
  FieldMultigrid<dim>::n_coarse_dofs() const
  {
    return implementation->coarse_dofs;
  }



  template class FieldMultigrid<2>;
  template class FieldMultigrid<3>;
} // namespace ferroslosh
