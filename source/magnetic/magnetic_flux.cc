// MagneticProblem's coil flux: the flux integrals over a region and their
// correction by the adjoints of the two flux functionals (the rest of the
// class in magnetic_problem.cc, the Kelvin force in magnetic_kelvin_force.cc).

#include <ferroslosh/magnetic/magnetic_problem.h>

#include <deal.II/base/quadrature_lib.h>

#include <deal.II/lac/solver_control.h>
#include <deal.II/lac/trilinos_solver.h>

#include <deal.II/fe/fe_values.h>

namespace ferroslosh
{
  template <int dim>
  typename MagneticProblem<dim>::FluxIntegrals
  MagneticProblem<dim>::flux_integrals(const BoundingBox<dim> &region) const
  {
    const QGauss<dim>           quadrature(fe.degree + 1);
    FEValues<dim>               fe_values(fe,
                            quadrature,
                            update_gradients | update_JxW_values);
    std::vector<Tensor<1, dim>> gradients(quadrature.size());

    Tensor<1, dim> field_part, magnetization_part, remanence_part;
    for (const auto &cell : dof_handler.active_cell_iterators())
      if (cell->is_locally_owned() && region.point_inside(cell->center()))
        {
          fe_values.reinit(cell);
          fe_values.get_function_gradients(locally_relevant_solution,
                                           gradients);
          const double chi = cell_susceptibility(cell);
          for (const unsigned int q : fe_values.quadrature_point_indices())
            {
              const Tensor<1, dim> H = -gradients[q];
              field_part += vacuum_permeability * H * fe_values.JxW(q);
              magnetization_part +=
                vacuum_permeability * chi * H * fe_values.JxW(q);
            }
          remanence_part += cell_remanence(cell) * cell->measure();
        }
    FluxIntegrals result;
    result.field_part = Utilities::MPI::sum(field_part, mpi_communicator);
    result.magnetization_part =
      Utilities::MPI::sum(magnetization_part, mpi_communicator);
    result.flux_density = result.field_part + result.magnetization_part +
                          Utilities::MPI::sum(remanence_part, mpi_communicator);
    return result;
  }



  template <int dim>
  void
  MagneticProblem<dim>::compute_flux_adjoints(const BoundingBox<dim> &region)
  {
    const QGauss<dim>                    quadrature(fe.degree + 1);
    FEValues<dim>                        fe_values(fe,
                            quadrature,
                            update_gradients | update_JxW_values);
    const unsigned int                   dofs_per_cell = fe.n_dofs_per_cell();
    Vector<double>                       cell_vector(dofs_per_cell);
    std::vector<types::global_dof_index> local_dof_indices(dofs_per_cell);

    const bool warm = flux_adjoints.size() == dim;
    flux_adjoints.resize(dim);
    for (unsigned int d = 0; d < dim; ++d)
      {
        TrilinosWrappers::MPI::Vector functional(locally_owned_dofs,
                                                 mpi_communicator);
        for (const auto &cell : dof_handler.active_cell_iterators())
          if (cell->is_locally_owned() && region.point_inside(cell->center()))
            {
              fe_values.reinit(cell);
              cell_vector = 0;
              const double factor =
                -vacuum_permeability * (1. + cell_susceptibility(cell));
              for (const unsigned int q : fe_values.quadrature_point_indices())
                for (const unsigned int i : fe_values.dof_indices())
                  cell_vector(i) +=
                    factor * fe_values.shape_grad(i, q)[d] * fe_values.JxW(q);
              cell->get_dof_indices(local_dof_indices);
              constraints.distribute_local_to_global(cell_vector,
                                                     local_dof_indices,
                                                     functional);
            }
        functional.compress(VectorOperation::add);

        if (!(preconditioner || multigrid))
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
