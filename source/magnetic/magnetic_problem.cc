#include <ferroslosh/core/dof_selection.h>
#include <ferroslosh/magnetic/magnetic_problem.h>

#include <deal.II/base/quadrature_lib.h>
#include <deal.II/base/timer.h>

#include <deal.II/lac/dynamic_sparsity_pattern.h>
#include <deal.II/lac/solver_cg.h>
#include <deal.II/lac/sparsity_tools.h>
#include <deal.II/lac/trilinos_solver.h>

#include <deal.II/dofs/dof_tools.h>

#include <deal.II/fe/fe_values.h>
#include <deal.II/fe/mapping_q1.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>

namespace ferroslosh
{
  namespace
  {
    /** A preconditioner whose vmult is a callable. */
    template <typename Operation>
    struct PreconditionByFunction
    {
      const Operation &operation;

      void
      vmult(TrilinosWrappers::MPI::Vector       &dst,
            const TrilinosWrappers::MPI::Vector &src) const
      {
        operation(dst, src);
      }
    };
  } // namespace



  template <int dim>
  MagneticProblem<dim>::MagneticProblem(
    const MPI_Comm                               mpi_communicator,
    const Triangulation<dim>                    &triangulation,
    const HarvesterLayout<dim>                  &layout,
    const TankBlock<dim>                        &tank,
    const std::vector<MagnetParameters::Magnet> &magnets,
    const double                                 susceptibility,
    const MagneticParameters                    &parameters)
    : mpi_communicator(mpi_communicator)
    , triangulation(triangulation)
    , layout(layout)
    , tank(tank)
    , magnets(magnets)
    , fluid_susceptibility(susceptibility)
    , parameters(parameters)
    , tank_fluid_susceptibility(tank.n_cells(), susceptibility)
    , fe(2)
    , dof_handler(triangulation)
    , tank_susceptibility(tank.n_cells(), 0.)
    , tank_volume_fraction(tank.n_cells(), 0.)
  {
  }



  template <int dim>
  double
  MagneticProblem<dim>::averaged_susceptibility(
    const double volume_fraction) const
  {
    return averaged_susceptibility(volume_fraction, fluid_susceptibility);
  }



  template <int dim>
  double
  MagneticProblem<dim>::averaged_susceptibility(const double volume_fraction,
                                                const double fluid_chi) const
  {
    const double f = volume_fraction, chi = fluid_chi;
    if (parameters.susceptibility_averaging ==
        MagneticParameters::SusceptibilityAveraging::arithmetic)
      return f * chi;
    return f * chi / (1. + (1. - f) * chi);
  }



  template <int dim>
  double
  MagneticProblem<dim>::cell_susceptibility(
    const typename Triangulation<dim>::active_cell_iterator &cell) const
  {
    if (cell->material_id() != MaterialId::tank)
      return 0.;
    return tank_susceptibility[tank_cells(cell)];
  }



  template <int dim>
  Tensor<1, dim>
  MagneticProblem<dim>::cell_remanence(
    const typename Triangulation<dim>::active_cell_iterator &cell) const
  {
    Tensor<1, dim> b0;
    if (cell->material_id() != MaterialId::magnet)
      return b0;
    const int m = layout.magnet_containing(cell->center());
    Assert(m >= 0, ExcInternalError());
    for (unsigned int d = 0; d < dim; ++d)
      b0[d] = magnets[m].remanent_flux_density[d];
    return b0;
  }



  template <int dim>
  void
  MagneticProblem<dim>::setup_dofs()
  {
    tank_cells.reinit(triangulation, tank);
    region_cache.valid = false;
    dof_handler.distribute_dofs(fe);
    if (parameters.preconditioner ==
        MagneticParameters::Preconditioner::geometric_multigrid)
      dof_handler.distribute_mg_dofs();
    locally_owned_dofs = dof_handler.locally_owned_dofs();
    DoFTools::extract_locally_relevant_dofs(dof_handler, locally_relevant_dofs);

    // Eq. (2.11): psi = 0 at the centre of the top boundary.
    const auto pinned_dof = top_centre_dof(
      dof_handler,
      layout.domain,
      [](const types::global_dof_index) { return true; },
      mpi_communicator);

    constraints.clear();
    constraints.reinit(locally_relevant_dofs);
    DoFTools::make_hanging_node_constraints(dof_handler, constraints);
    make_unrefined_space_constraints();
    if (locally_relevant_dofs.is_element(pinned_dof))
      constraints.add_line(pinned_dof);
    constraints.close();

    DynamicSparsityPattern dsp(locally_relevant_dofs);
    DoFTools::make_sparsity_pattern(dof_handler, dsp, constraints, false);
    SparsityTools::distribute_sparsity_pattern(dsp,
                                               locally_owned_dofs,
                                               mpi_communicator,
                                               locally_relevant_dofs);
    system_matrix.reinit(locally_owned_dofs,
                         locally_owned_dofs,
                         dsp,
                         mpi_communicator);
    system_rhs.reinit(locally_owned_dofs, mpi_communicator);
    residual_scratch.reinit(locally_owned_dofs, mpi_communicator);
    solution.reinit(locally_owned_dofs, mpi_communicator);
    locally_relevant_solution.reinit(locally_owned_dofs,
                                     locally_relevant_dofs,
                                     mpi_communicator);
    multigrid_scratch.reinit(locally_owned_dofs, mpi_communicator);
    preconditioner.reset();
    multigrid.reset();
    condensation.reset();
    exterior_is_stale = false;
    have_solution     = false;
    solution_history.clear();
  }



  template <int dim>
  void
  MagneticProblem<dim>::keep_space_of(std::vector<CellId> cells)
  {
    std::sort(cells.begin(), cells.end());
    unrefined_cells = std::move(cells);
  }



  template <int dim>
  void
  MagneticProblem<dim>::make_unrefined_space_constraints()
  {
    n_interpolated = 0;
    if (unrefined_cells.empty())
      return;
    n_interpolated = make_ancestor_interpolation_constraints(dof_handler,
                                                             unrefined_cells,
                                                             constraints,
                                                             mpi_communicator);
    // A family of cells split over the ranks below its ancestor: the field
    // is then solved on the refined mesh.
    if (n_interpolated == numbers::invalid_dof_index)
      n_interpolated = 0;
  }



  template <int dim>
  types::global_dof_index
  MagneticProblem<dim>::n_interpolated_dofs() const
  {
    return n_interpolated;
  }



  template <int dim>
  void
  MagneticProblem<dim>::assemble_system(
    const std::vector<double> &volume_fraction)
  {
    AssertDimension(volume_fraction.size(), tank.n_cells());
    tank_volume_fraction = volume_fraction;
    for (unsigned int i = 0; i < volume_fraction.size(); ++i)
      tank_susceptibility[i] =
        averaged_susceptibility(volume_fraction[i],
                                tank_fluid_susceptibility[i]);

    system_matrix = 0;
    system_rhs    = 0;

    const QGauss<dim>     quadrature(fe.degree + 1);
    const QGauss<dim - 1> face_quadrature(fe.degree + 1);
    FEValues<dim>         fe_values(fe,
                            quadrature,
                            update_values | update_gradients |
                              update_JxW_values);
    FEFaceValues<dim>     fe_face_values(fe,
                                     face_quadrature,
                                     update_values | update_normal_vectors |
                                       update_JxW_values);

    Tensor<1, dim> applied_field;
    for (unsigned int d = 0; d < dim; ++d)
      applied_field[d] = parameters.applied_field[d];
    const bool has_applied_field = applied_field.norm() > 0;

    const unsigned int dofs_per_cell = fe.n_dofs_per_cell();
    FullMatrix<double> cell_matrix(dofs_per_cell, dofs_per_cell);
    Vector<double>     cell_rhs(dofs_per_cell);
    std::vector<types::global_dof_index> local_dof_indices(dofs_per_cell);

    for (const auto &cell : dof_handler.active_cell_iterators())
      if (cell->is_locally_owned())
        {
          fe_values.reinit(cell);
          cell_matrix                      = 0;
          cell_rhs                         = 0;
          const double         coefficient = 1. + cell_susceptibility(cell);
          const Tensor<1, dim> b0_over_mu0 =
            cell_remanence(cell) / vacuum_permeability;
          const bool in_magnet = b0_over_mu0.norm() > 0;

          for (const unsigned int q : fe_values.quadrature_point_indices())
            for (const unsigned int i : fe_values.dof_indices())
              {
                const Tensor<1, dim> grad_i = fe_values.shape_grad(i, q);
                for (const unsigned int j : fe_values.dof_indices())
                  cell_matrix(i, j) += coefficient * grad_i *
                                       fe_values.shape_grad(j, q) *
                                       fe_values.JxW(q);
                if (in_magnet)
                  cell_rhs(i) += grad_i * b0_over_mu0 * fe_values.JxW(q);
              }

          // The flux of a uniform applied field through the outer
          // boundary: d(psi)/dn = -H_a . n.
          if (has_applied_field)
            for (const auto &face : cell->face_iterators())
              if (face->at_boundary())
                {
                  fe_face_values.reinit(cell, face);
                  for (const unsigned int q :
                       fe_face_values.quadrature_point_indices())
                    {
                      const double flux =
                        -applied_field * fe_face_values.normal_vector(q);
                      for (const unsigned int i : fe_face_values.dof_indices())
                        cell_rhs(i) += flux * fe_face_values.shape_value(i, q) *
                                       fe_face_values.JxW(q);
                    }
                }

          cell->get_dof_indices(local_dof_indices);
          constraints.distribute_local_to_global(cell_matrix,
                                                 cell_rhs,
                                                 local_dof_indices,
                                                 system_matrix,
                                                 system_rhs);
        }
    system_matrix.compress(VectorOperation::add);
    system_rhs.compress(VectorOperation::add);
    if (condensation)
      condensation->update(system_matrix);
  }



  template <int dim>
  unsigned int
  MagneticProblem<dim>::update_volume_fraction(
    const std::vector<double> &volume_fraction)
  {
    AssertDimension(volume_fraction.size(), tank.n_cells());

    // All tank cells are the same rectangle: one Laplace matrix serves them.
    const QGauss<dim>  quadrature(fe.degree + 1);
    FEValues<dim>      fe_values(fe,
                            quadrature,
                            update_gradients | update_JxW_values);
    const unsigned int dofs_per_cell = fe.n_dofs_per_cell();
    FullMatrix<double> laplace_matrix(dofs_per_cell, dofs_per_cell);
    FullMatrix<double> cell_matrix(dofs_per_cell, dofs_per_cell);
    std::vector<types::global_dof_index> local_dof_indices(dofs_per_cell);
    bool                                 have_laplace_matrix = false;
    unsigned int                         n_changed           = 0;

    for (const auto &cell : dof_handler.active_cell_iterators())
      if (cell->is_locally_owned() && cell->material_id() == MaterialId::tank)
        {
          const unsigned int index = tank_cells(cell);
          const double       chi_new =
            averaged_susceptibility(volume_fraction[index],
                                    tank_fluid_susceptibility[index]);
          const double change = chi_new - tank_susceptibility[index];
          if (change == 0.)
            continue;
          if (!have_laplace_matrix)
            {
              fe_values.reinit(cell);
              laplace_matrix = 0;
              for (const unsigned int q : fe_values.quadrature_point_indices())
                for (const unsigned int i : fe_values.dof_indices())
                  for (const unsigned int j : fe_values.dof_indices())
                    laplace_matrix(i, j) += fe_values.shape_grad(i, q) *
                                            fe_values.shape_grad(j, q) *
                                            fe_values.JxW(q);
              have_laplace_matrix = true;
            }
          cell_matrix.equ(change, laplace_matrix);
          cell->get_dof_indices(local_dof_indices);
          constraints.distribute_local_to_global(cell_matrix,
                                                 local_dof_indices,
                                                 system_matrix);
          ++n_changed;
        }
    system_matrix.compress(VectorOperation::add);
    // Unchanged cells leave S as it is.
    if (condensation && Utilities::MPI::max(n_changed, mpi_communicator) > 0)
      condensation->update(system_matrix);

    tank_volume_fraction = volume_fraction;
    for (unsigned int i = 0; i < volume_fraction.size(); ++i)
      tank_susceptibility[i] =
        averaged_susceptibility(volume_fraction[i],
                                tank_fluid_susceptibility[i]);
    return Utilities::MPI::sum(n_changed, mpi_communicator);
  }



  template <int dim>
  void
  MagneticProblem<dim>::build_preconditioner()
  {
    if (parameters.preconditioner ==
        MagneticParameters::Preconditioner::condensed_exterior)
      {
        // The exterior is factorised and condensed once; a rebuild
        // factorises the tank's condensed matrix as it is now (S follows
        // every change of the matrix: assemble_system(),
        // update_volume_fraction(), set_state()).
        if (!condensation)
          condensation =
            std::make_unique<FieldCondensation<dim>>(dof_handler,
                                                     tank_cells,
                                                     constraints,
                                                     system_matrix);
        condensation->refactorize();
        ++preconditioner_builds;
        convergence_rate_after_build = std::numeric_limits<double>::quiet_NaN();
        preconditioner_volume_fraction      = tank_volume_fraction;
        preconditioner_fluid_susceptibility = tank_fluid_susceptibility;
        return;
      }
    if (parameters.preconditioner ==
        MagneticParameters::Preconditioner::geometric_multigrid)
      {
        // The level operators and the transfer depend on the mesh only:
        // built once; a rebuild refreshes the coefficient (no matrix).
        if (!multigrid)
          {
            Point<dim> pinned_point = layout.domain.center();
            pinned_point[1]         = layout.domain.upper_bound(1);
            multigrid               = std::make_unique<FieldMultigrid<dim>>(
              dof_handler,
              pinned_point,
              parameters.multigrid_smoother_degree,
              mpi_communicator);
          }
        multigrid->set_coefficient(
          [this](const typename Triangulation<dim>::cell_iterator &cell) {
            return level_cell_coefficient(cell);
          });
        ++preconditioner_builds;
        convergence_rate_after_build = std::numeric_limits<double>::quiet_NaN();
        preconditioner_volume_fraction      = tank_volume_fraction;
        preconditioner_fluid_susceptibility = tank_fluid_susceptibility;
        return;
      }

    TrilinosWrappers::PreconditionAMG::AdditionalData data;
    data.elliptic              = true;
    data.higher_order_elements = true;
    // Magnetics/AMG smoother sweeps: the default 3 takes 44 instead of 56
    // CG iterations in a cold solve on the harvester mesh for 10% more work
    // per cycle than 2 (measured, doc/magnetics.md).
    data.smoother_sweeps       = parameters.smoother_sweeps;
    data.aggregation_threshold = 0.02;
    // ML keeps a pointer to the matrix it was built from and its Chebyshev
    // smoother the spectrum bounds of that matrix: it must see a snapshot,
    // not the system matrix that update_volume_fraction() changes (else the
    // V-cycle stops being SPD for the changed matrix and CG breaks down).
    preconditioner_matrix.copy_from(system_matrix);
    preconditioner = std::make_unique<TrilinosWrappers::PreconditionAMG>();
    preconditioner->initialize(preconditioner_matrix, data);
    ++preconditioner_builds;
    convergence_rate_after_build   = std::numeric_limits<double>::quiet_NaN();
    preconditioner_volume_fraction = tank_volume_fraction;
    preconditioner_fluid_susceptibility = tank_fluid_susceptibility;
  }



  template <int dim>
  bool
  MagneticProblem<dim>::prepare_preconditioner()
  {
    const bool rebuild =
      !(preconditioner || multigrid || condensation) || preconditioner_is_stale;
    if (rebuild)
      build_preconditioner();
    preconditioner_is_stale = false;
    return rebuild;
  }



  template <int dim>
  unsigned int
  MagneticProblem<dim>::n_preconditioner_builds() const
  {
    return preconditioner_builds;
  }



  template <int dim>
  typename MagneticProblem<dim>::SolverReport
  MagneticProblem<dim>::solve(const bool extrapolate)
  {
    const bool rebuild = prepare_preconditioner();

    // A cold solve (no previous solution) stops at Solver tolerance * |b|; a
    // re-solve from the previous solution also stops once its residual has
    // fallen by Correction tolerance: the change of the solution, which is
    // what the EMF sees, is then accurate to about that factor
    // (doc/magnetics.md).
    // The constrained entries are zeroed first (their rows are the
    // identity times a diagonal with a zero right-hand side): with their
    // distributed values in, r_0 was dominated by those rows, 1e2-1e3 times
    // the residual CG starts from, and the tolerance that much looser.
    constraints.set_zero(solution);
    const double rhs_norm  = system_rhs.l2_norm();
    double       tolerance = parameters.solver_tolerance * rhs_norm;
    if (have_solution)
      {
        const double initial = residual_norm(solution, system_rhs);
        tolerance =
          std::max(tolerance, parameters.correction_tolerance * initial);
        if (parameters.projection_basis > 0 && !solution_history.empty())
          project_start();
        else if (extrapolate)
          {
            // The field follows the fluid smoothly from step to step:
            // 2 psi_n - psi_{n-1} leaves a smaller residual than psi_n,
            // and the same tolerance then takes fewer iterations.
            if (have_previous_solution)
              {
                residual_scratch = solution;
                solution.sadd(2., -1., previous_solution);
                previous_solution = residual_scratch;
                constraints.set_zero(solution);
              }
            else
              previous_solution = solution;
            have_previous_solution = true;
          }
      }
    SolverControl control(parameters.max_iterations,
                          std::max(tolerance, 1e-300),
                          false,
                          false);
    control.enable_history_data();
    try
      {
        conjugate_gradient(control, solution, system_rhs);
      }
    catch (const SolverControl::NoConvergence &e)
      {
        AssertThrow(false,
                    ExcMessage(
                      "The magnetic CG solve did not converge: after " +
                      std::to_string(e.last_step) +
                      " iterations the residual is " +
                      std::to_string(e.last_residual) + " (target " +
                      std::to_string(control.tolerance()) +
                      "). Raise <Magnetics/Maximum iterations> or "
                      "check the mesh."));
      }
    record_solution();
    constraints.distribute(solution);
    locally_relevant_solution = solution;
    have_solution             = true;
    exterior_is_stale         = static_cast<bool>(condensation);

    // Rebuild the AMG before the next solve once CG converges at less than
    // half the rate (residual reduction per iteration, in log) it had in the
    // first solve after the last build: the matrix has drifted too far from
    // the snapshot the AMG was built from.
    const auto &residuals = control.get_history_data();
    if (control.last_step() >= 3 && residuals.size() > 1 &&
        residuals.front() > 0 && control.last_value() > 0)
      {
        const double rate = std::log(control.last_value() / residuals.front()) /
                            control.last_step();
        if (!std::isfinite(convergence_rate_after_build))
          convergence_rate_after_build = rate;
        else if (rate > 0.5 * convergence_rate_after_build)
          preconditioner_is_stale = true;
      }

    const auto &history = control.get_history_data();
    return {control.last_step(),
            history.empty() ? 0. : history.front(),
            control.last_value(),
            rebuild};
  }



  template <int dim>
  void
  MagneticProblem<dim>::record_solution()
  {
    if (parameters.projection_basis == 0)
      return;
    // The CG iterate: its constrained entries are zero, as the start's.
    if (solution_history.size() == parameters.projection_basis)
      {
        solution_history.push_front(std::move(solution_history.back()));
        solution_history.pop_back();
        solution_history.front() = solution;
      }
    else
      solution_history.push_front(solution);
  }



  template <int dim>
  void
  MagneticProblem<dim>::project_start()
  {
    const unsigned int n = solution_history.size();
    projection_vectors.resize(n);
    projection_products.resize(n);
    unsigned int rank = 0;
    for (const auto &x : solution_history)
      {
        auto &q = projection_vectors[rank];
        auto &w = projection_products[rank];
        q       = x;
        w.reinit(q, true);
        system_matrix.vmult(w, q);
        const double energy_before = q * w;
        // Modified Gram-Schmidt in the energy inner product: the products
        // follow the vectors, so each step needs no further vmult.
        for (unsigned int j = 0; j < rank; ++j)
          {
            const double alpha = w * projection_vectors[j];
            q.add(-alpha, projection_vectors[j]);
            w.add(-alpha, projection_products[j]);
          }
        // Dropped once its remainder is below 1e-6 of its energy norm.
        const double energy = q * w;
        if (!(energy > 1e-12 * energy_before))
          continue;
        q /= std::sqrt(energy);
        w /= std::sqrt(energy);
        ++rank;
      }
    solution = 0;
    for (unsigned int j = 0; j < rank; ++j)
      solution.add(projection_vectors[j] * system_rhs, projection_vectors[j]);
  }



  template <int dim>
  void
  MagneticProblem<dim>::conjugate_gradient(
    SolverControl                       &control,
    TrilinosWrappers::MPI::Vector       &x,
    const TrilinosWrappers::MPI::Vector &b) const
  {
    if (condensation)
      {
        condensation->solve(control, x, b);
        return;
      }
    if (!multigrid)
      {
        TrilinosWrappers::SolverCG cg(control);
        cg.solve(system_matrix, x, b, *preconditioner);
        return;
      }
    // The constrained rows are the identity times a diagonal with zero
    // right-hand side: the V-cycle sees and returns zeros there, so that
    // CG stays in the unconstrained subspace.
    const auto precondition = [this](TrilinosWrappers::MPI::Vector       &dst,
                                     const TrilinosWrappers::MPI::Vector &src) {
      multigrid_scratch = src;
      constraints.set_zero(multigrid_scratch);
      multigrid->vmult(dst, multigrid_scratch);
      constraints.set_zero(dst);
    };
    SolverCG<TrilinosWrappers::MPI::Vector> cg(control);
    cg.solve(system_matrix,
             x,
             b,
             PreconditionByFunction<decltype(precondition)>{precondition});
  }



  template <int dim>
  double
  MagneticProblem<dim>::level_cell_coefficient(
    const typename Triangulation<dim>::cell_iterator &cell) const
  {
    if (!tank.contains(cell->center()))
      return 1.;
    // The tank block is aligned with the coarse cells: a level cell inside
    // it covers a block of whole tank cells.
    const BoundingBox<dim>        box = cell->bounding_box();
    std::array<unsigned int, dim> first, last;
    for (unsigned int d = 0; d < dim; ++d)
      {
        const double h     = tank.cell_size(d);
        const double lower = tank.box().lower_bound(d);
        const auto   index = [&](const double x) {
          return static_cast<unsigned int>(
            std::clamp(std::floor((x - lower) / h + 0.5),
                       0.,
                       double(tank.n_cells(d))));
        };
        first[d] = index(box.lower_bound(d));
        last[d]  = std::max(index(box.upper_bound(d)), first[d] + 1);
        last[d]  = std::min(last[d], tank.n_cells(d));
      }
    double       sum = 0;
    unsigned int n   = 0;
    for (unsigned int j = first[1]; j < last[1]; ++j)
      for (unsigned int i = first[0]; i < last[0]; ++i)
        for (unsigned int k = (dim == 3 ? first[dim - 1] : 0);
             k < (dim == 3 ? last[dim - 1] : 1);
             ++k)
          {
            const std::array<unsigned int, 3> ijk = {{i, j, k}};
            std::array<unsigned int, dim>     position;
            std::copy_n(ijk.begin(), dim, position.begin());
            sum += tank_susceptibility[tank.index_of(position)];
            ++n;
          }
    return 1. + (n > 0 ? sum / n : 0.);
  }



  template <int dim>
  typename MagneticProblem<dim>::FieldSample
  MagneticProblem<dim>::sample_in_cell(
    const typename DoFHandler<dim>::active_cell_iterator &cell,
    const Point<dim>                                     &unit_point) const
  {
    const Quadrature<dim> quadrature(unit_point);
    FEValues<dim> fe_values(fe, quadrature, update_values | update_gradients);
    fe_values.reinit(cell);
    std::vector<Tensor<1, dim>> gradient(1);
    std::vector<double>         value(1);
    fe_values.get_function_gradients(locally_relevant_solution, gradient);
    fe_values.get_function_values(locally_relevant_solution, value);

    FieldSample sample;
    sample.potential      = value[0];
    sample.magnetic_field = -gradient[0];
    sample.flux_density   = vacuum_permeability *
                            (1. + cell_susceptibility(cell)) *
                            sample.magnetic_field +
                          cell_remanence(cell);
    return sample;
  }



  template <int dim>
  std::vector<typename MagneticProblem<dim>::FieldSample>
  MagneticProblem<dim>::field_at_points(
    const std::vector<Point<dim>> &points) const
  {
    make_exterior_current();
    const MappingQ1<dim> mapping;
    // Per point: H (dim), B (dim), psi and the number of cells containing it.
    constexpr unsigned int n = 2 * dim + 2;
    std::vector<double>    sums(points.size() * n, 0.);
    for (const auto &cell : dof_handler.active_cell_iterators())
      if (cell->is_locally_owned())
        {
          const BoundingBox<dim> box = cell->bounding_box();
          for (unsigned int p = 0; p < points.size(); ++p)
            {
              bool inside = true;
              for (unsigned int d = 0; d < dim; ++d)
                {
                  const double tolerance = 1e-10 * box.side_length(d);
                  inside                 = inside &&
                           points[p][d] >= box.lower_bound(d) - tolerance &&
                           points[p][d] <= box.upper_bound(d) + tolerance;
                }
              if (!inside)
                continue;
              Point<dim> unit =
                mapping.transform_real_to_unit_cell(cell, points[p]);
              for (unsigned int d = 0; d < dim; ++d)
                unit[d] = std::clamp(unit[d], 0., 1.);
              const FieldSample s     = sample_in_cell(cell, unit);
              double           *entry = &sums[p * n];
              for (unsigned int d = 0; d < dim; ++d)
                {
                  entry[d] += s.magnetic_field[d];
                  entry[dim + d] += s.flux_density[d];
                }
              entry[2 * dim] += s.potential;
              entry[2 * dim + 1] += 1;
            }
        }
    Utilities::MPI::sum(sums, mpi_communicator, sums);

    std::vector<FieldSample> samples(points.size());
    for (unsigned int p = 0; p < points.size(); ++p)
      {
        const double *entry = &sums[p * n];
        const double  count = entry[2 * dim + 1];
        AssertThrow(count > 0,
                    ExcMessage("A field sample point lies outside the "
                               "computational domain."));
        for (unsigned int d = 0; d < dim; ++d)
          {
            samples[p].magnetic_field[d] = entry[d] / count;
            samples[p].flux_density[d]   = entry[dim + d] / count;
          }
        samples[p].potential = entry[2 * dim] / count;
      }
    return samples;
  }



  template <int dim>
  types::global_dof_index
  MagneticProblem<dim>::n_dofs() const
  {
    return dof_handler.n_dofs();
  }



  template <int dim>
  const DoFHandler<dim> &
  MagneticProblem<dim>::get_dof_handler() const
  {
    return dof_handler;
  }



  template <int dim>
  const TrilinosWrappers::MPI::Vector &
  MagneticProblem<dim>::get_solution() const
  {
    make_exterior_current();
    return locally_relevant_solution;
  }



  template <int dim>
  void
  MagneticProblem<dim>::make_exterior_current() const
  {
    if (!exterior_is_stale)
      return;
    condensation->extend(solution, system_rhs);
    constraints.distribute(solution);
    locally_relevant_solution = solution;
    exterior_is_stale         = false;
  }



  template <int dim>
  double
  MagneticProblem<dim>::residual_norm(
    const TrilinosWrappers::MPI::Vector &x,
    const TrilinosWrappers::MPI::Vector &b) const
  {
    if (condensation)
      return condensation->residual_norm(x, b);
    return system_matrix.residual(residual_scratch, x, b);
  }



  template class MagneticProblem<2>;
  template class MagneticProblem<3>;
} // namespace ferroslosh
