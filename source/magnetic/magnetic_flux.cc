// MagneticProblem's coil flux: the flux integrals over a region and their
// correction by the adjoints of the two flux functionals (the rest of the
// class in magnetic_problem.cc, the Kelvin force in magnetic_kelvin_force.cc).

#include <ferroslosh/magnetic/magnetic_problem.h>

#include <deal.II/base/quadrature_lib.h>

#include <deal.II/lac/solver_control.h>
#include <deal.II/lac/trilinos_solver.h>

#include <deal.II/fe/fe_values.h>

#include <Epetra_BlockMap.h>
#include <Epetra_MultiVector.h>

namespace ferroslosh
{
  template <int dim>
  const typename MagneticProblem<dim>::RegionIntegrals &
  MagneticProblem<dim>::region_integrals(const BoundingBox<dim> &region) const
  {
    RegionIntegrals &cache = region_cache;
    if (cache.valid &&
        cache.region.get_boundary_points() == region.get_boundary_points())
      return cache;

    cache        = RegionIntegrals();
    cache.region = region;
    const QGauss<dim>                    quadrature(fe.degree + 1);
    FEValues<dim>                        fe_values(fe,
                            quadrature,
                            update_gradients | update_JxW_values);
    const unsigned int                   dofs_per_cell = fe.n_dofs_per_cell();
    std::vector<types::global_dof_index> local_dof_indices(dofs_per_cell);
    const Epetra_BlockMap               &map =
      locally_relevant_solution.trilinos_vector().Map();
    for (const auto &cell : dof_handler.active_cell_iterators())
      if (cell->is_locally_owned() && region.point_inside(cell->center()))
        {
          fe_values.reinit(cell);
          cell->get_dof_indices(local_dof_indices);
          for (const unsigned int i : fe_values.dof_indices())
            {
              Tensor<1, dim> integral;
              for (const unsigned int q : fe_values.quadrature_point_indices())
                integral += fe_values.shape_grad(i, q) * fe_values.JxW(q);
              cache.gradient_integrals.push_back(integral);
              cache.dof_indices.push_back(local_dof_indices[i]);
              const int local =
                map.LID(static_cast<TrilinosWrappers::types::int_type>(
                  local_dof_indices[i]));
              Assert(local >= 0, ExcInternalError());
              cache.local_indices.push_back(local);
            }
          cache.tank_cell.push_back(cell->material_id() == MaterialId::tank ?
                                      static_cast<int>(tank_cells(cell)) :
                                      -1);
          cache.remanence += cell_remanence(cell) * cell->measure();
        }
    cache.valid = true;
    return cache;
  }



  template <int dim>
  void
  MagneticProblem<dim>::reduce_exterior_functional(RegionIntegrals &cells) const
  {
    // int mu0 H over the region's exterior cells as the functional l_d of
    // psi (constraints condensed into it, as for the adjoints), reduced to
    // the tank's DoFs for the extended potential.
    const unsigned int                   dofs_per_cell = fe.n_dofs_per_cell();
    Vector<double>                       cell_vector(dofs_per_cell);
    std::vector<types::global_dof_index> local_dof_indices(dofs_per_cell);
    cells.exterior_functional.resize(dim);
    for (unsigned int d = 0; d < dim; ++d)
      {
        TrilinosWrappers::MPI::Vector functional(locally_owned_dofs,
                                                 mpi_communicator);
        for (unsigned int c = 0; c < cells.tank_cell.size(); ++c)
          if (cells.tank_cell[c] < 0)
            {
              for (unsigned int i = 0; i < dofs_per_cell; ++i)
                {
                  cell_vector(i) =
                    -vacuum_permeability *
                    cells.gradient_integrals[c * dofs_per_cell + i][d];
                  local_dof_indices[i] =
                    cells.dof_indices[c * dofs_per_cell + i];
                }
              constraints.distribute_local_to_global(cell_vector,
                                                     local_dof_indices,
                                                     functional);
            }
        functional.compress(VectorOperation::add);
        cells.exterior_constant[d] =
          condensation->reduce_functional(functional,
                                          system_rhs,
                                          cells.exterior_functional[d]);
      }
  }



  template <int dim>
  typename MagneticProblem<dim>::FluxIntegrals
  MagneticProblem<dim>::flux_integrals(const BoundingBox<dim> &region) const
  {
    const RegionIntegrals &cells         = region_integrals(region);
    const unsigned int     dofs_per_cell = fe.n_dofs_per_cell();
    const double          *psi = locally_relevant_solution.trilinos_vector()[0];

    Tensor<1, dim> field_part, magnetization_part;
    // With the condensed exterior the exterior cells' potential lags: their
    // part comes from the reduced functional of the tank's potential.
    if (condensation)
      {
        if (cells.exterior_functional.size() != dim)
          reduce_exterior_functional(region_cache);
        for (unsigned int d = 0; d < dim; ++d)
          field_part[d] = cells.exterior_functional[d] * solution +
                          cells.exterior_constant[d];
      }
    for (unsigned int c = 0; c < cells.tank_cell.size(); ++c)
      {
        if (condensation && cells.tank_cell[c] < 0)
          continue;
        // int_K mu0 H = -mu0 sum_i psi_i int_K grad phi_i.
        Tensor<1, dim> cell_field;
        for (unsigned int i = c * dofs_per_cell; i < (c + 1) * dofs_per_cell;
             ++i)
          cell_field -=
            psi[cells.local_indices[i]] * cells.gradient_integrals[i];
        cell_field *= vacuum_permeability;
        field_part += cell_field;
        if (cells.tank_cell[c] >= 0)
          magnetization_part +=
            tank_susceptibility[cells.tank_cell[c]] * cell_field;
      }
    FluxIntegrals result;
    result.field_part = Utilities::MPI::sum(field_part, mpi_communicator);
    result.magnetization_part =
      Utilities::MPI::sum(magnetization_part, mpi_communicator);
    result.flux_density =
      result.field_part + result.magnetization_part +
      Utilities::MPI::sum(cells.remanence, mpi_communicator);
    return result;
  }



  template <int dim>
  void
  MagneticProblem<dim>::compute_flux_adjoints(const BoundingBox<dim> &region)
  {
    const RegionIntegrals               &cells = region_integrals(region);
    const unsigned int                   dofs_per_cell = fe.n_dofs_per_cell();
    Vector<double>                       cell_vector(dofs_per_cell);
    std::vector<types::global_dof_index> local_dof_indices(dofs_per_cell);

    const bool warm = flux_adjoints.size() == dim;
    flux_adjoints.resize(dim);
    for (unsigned int d = 0; d < dim; ++d)
      {
        TrilinosWrappers::MPI::Vector functional(locally_owned_dofs,
                                                 mpi_communicator);
        for (unsigned int c = 0; c < cells.tank_cell.size(); ++c)
          {
            const double factor =
              -vacuum_permeability *
              (1. + (cells.tank_cell[c] >= 0 ?
                       tank_susceptibility[cells.tank_cell[c]] :
                       0.));
            for (unsigned int i = 0; i < dofs_per_cell; ++i)
              {
                cell_vector(i) =
                  factor * cells.gradient_integrals[c * dofs_per_cell + i][d];
                local_dof_indices[i] = cells.dof_indices[c * dofs_per_cell + i];
              }
            constraints.distribute_local_to_global(cell_vector,
                                                   local_dof_indices,
                                                   functional);
          }
        functional.compress(VectorOperation::add);

        if (!(preconditioner || multigrid || condensation))
          build_preconditioner();
        // The first solve is cold, to Solver tolerance * |l_d|; a refresh
        // starts from the last adjoint and, like a re-solve of the field,
        // also stops once its residual has fallen by Correction tolerance:
        // its error is then that fraction of the staleness it removes.
        double tolerance =
          parameters.solver_tolerance * std::max(functional.l2_norm(), 1e-300);
        if (warm)
          {
            TrilinosWrappers::MPI::Vector residual(functional);
            if (condensation)
              condensation->residual(flux_adjoints[d], functional, residual);
            else
              system_matrix.residual(residual, flux_adjoints[d], functional);
            constraints.set_zero(residual);
            tolerance =
              std::max(tolerance,
                       parameters.correction_tolerance * residual.l2_norm());
          }
        else
          flux_adjoints[d].reinit(locally_owned_dofs, mpi_communicator);
        SolverControl control(parameters.max_iterations,
                              tolerance,
                              false,
                              false);
        conjugate_gradient(control, flux_adjoints[d], functional);
        constraints.set_zero(flux_adjoints[d]);
        adjoint_iterations += control.last_step();
      }
  }



  template <int dim>
  unsigned int
  MagneticProblem<dim>::n_adjoint_iterations() const
  {
    return adjoint_iterations;
  }



  template <int dim>
  void
  MagneticProblem<dim>::continue_adjoint_iterations(
    const unsigned int iterations)
  {
    adjoint_iterations = iterations;
  }



  template <int dim>
  Tensor<1, dim>
  MagneticProblem<dim>::flux_correction() const
  {
    Assert(flux_adjoints.size() == dim,
           ExcMessage("Call compute_flux_adjoints() first."));
    // Called every step: the residual's storage is kept (set up with the
    // system).
    if (condensation)
      condensation->residual(solution, system_rhs, residual_scratch);
    else
      system_matrix.residual(residual_scratch, solution, system_rhs);
    constraints.set_zero(residual_scratch);
    Tensor<1, dim> correction;
    for (unsigned int d = 0; d < dim; ++d)
      correction[d] = flux_adjoints[d] * residual_scratch;
    return correction;
  }



  template <int dim>
  Tensor<1, dim>
  MagneticProblem<dim>::corrected_flux_integrals(
    const BoundingBox<dim> &region) const
  {
    return flux_integrals(region).flux_density + flux_correction();
  }



  // The members of this file only: the class is instantiated in
  // magnetic_problem.cc.
#define FERROSLOSH_INSTANTIATE(dim)                                         \
  template MagneticProblem<dim>::FluxIntegrals                              \
  MagneticProblem<dim>::flux_integrals(const BoundingBox<dim> &) const;     \
  template void MagneticProblem<dim>::compute_flux_adjoints(                \
    const BoundingBox<dim> &);                                              \
  template unsigned int MagneticProblem<dim>::n_adjoint_iterations() const; \
  template void         MagneticProblem<dim>::continue_adjoint_iterations(  \
    const unsigned int);                                            \
  template Tensor<1, dim> MagneticProblem<dim>::flux_correction() const;    \
  template Tensor<1, dim> MagneticProblem<dim>::corrected_flux_integrals(   \
    const BoundingBox<dim> &) const;
  FERROSLOSH_INSTANTIATE(2)
  FERROSLOSH_INSTANTIATE(3)
#undef FERROSLOSH_INSTANTIATE
} // namespace ferroslosh
