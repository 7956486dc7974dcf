// MagneticProblem's state for checkpoints: get_state() and set_state()
// (the rest of the class in magnetic_problem.cc).

#include <ferroslosh/magnetic/magnetic_problem.h>

namespace ferroslosh
{
  template <int dim>
  typename MagneticProblem<dim>::State
  MagneticProblem<dim>::get_state() const
  {
    make_exterior_current();
    State state;
    for (const auto i : locally_owned_dofs)
      state.solution.push_back(solution[i]);
    state.preconditioner_volume_fraction = preconditioner_volume_fraction;
    state.fluid_susceptibility           = tank_fluid_susceptibility;
    state.preconditioner_fluid_susceptibility =
      preconditioner_fluid_susceptibility;
    state.convergence_rate_after_build = convergence_rate_after_build;
    state.preconditioner_is_stale      = preconditioner_is_stale;
    for (const auto &adjoint : flux_adjoints)
      for (const auto i : locally_owned_dofs)
        state.flux_adjoints.push_back(adjoint[i]);
    if (have_previous_solution)
      for (const auto i : locally_owned_dofs)
        state.previous_solution.push_back(previous_solution[i]);
    for (const auto &x : solution_history)
      for (const auto i : locally_owned_dofs)
        state.solution_history.push_back(x[i]);
    for (const auto row : locally_owned_dofs)
      for (auto entry = system_matrix.begin(row);
           entry != system_matrix.end(row);
           ++entry)
        state.matrix_values.push_back(entry->value());
    return state;
  }



  template <int dim>
  void
  MagneticProblem<dim>::set_state(const State               &state,
                                  const std::vector<double> &volume_fraction)
  {
    AssertThrow(state.solution.size() == locally_owned_dofs.n_elements(),
                ExcMessage("The checkpoint's field does not fit this mesh."));
    // A nonlinear law's chi_1 enters the matrix with the fractions: each
    // is set before the update to its fractions (empty: the linear law).
    const auto set_fluid_susceptibility = [&](const std::vector<double> &chi) {
      if (chi.empty())
        return;
      AssertThrow(chi.size() == tank.n_cells(),
                  ExcMessage("The checkpoint's chi_1 does not fit the tank."));
      tank_fluid_susceptibility = chi;
    };
    if (!state.preconditioner_volume_fraction.empty())
      {
        set_fluid_susceptibility(state.preconditioner_fluid_susceptibility);
        update_volume_fraction(state.preconditioner_volume_fraction);
        build_preconditioner();
      }
    convergence_rate_after_build = state.convergence_rate_after_build;
    preconditioner_is_stale      = state.preconditioner_is_stale;
    set_fluid_susceptibility(state.fluid_susceptibility);
    update_volume_fraction(volume_fraction);
    unsigned int k = 0;
    if (!state.matrix_values.empty())
      {
        // The update above leaves the round-off of one update instead of
        // the run's many: the saved entries replace it.
        for (const auto row : locally_owned_dofs)
          for (auto entry = system_matrix.begin(row);
               entry != system_matrix.end(row);
               ++entry)
            {
              AssertThrow(k < state.matrix_values.size(),
                          ExcMessage("The checkpoint's field matrix does not "
                                     "fit this mesh."));
              entry->value() = state.matrix_values[k++];
            }
        AssertThrow(k == state.matrix_values.size(),
                    ExcMessage("The checkpoint's field matrix does not fit "
                               "this mesh."));
        system_matrix.compress(VectorOperation::insert);
        if (condensation)
          condensation->update(system_matrix);
        k = 0;
      }
    for (const auto i : locally_owned_dofs)
      solution[i] = state.solution[k++];
    solution.compress(VectorOperation::insert);
    locally_relevant_solution = solution;
    have_solution             = true;
    exterior_is_stale         = false;

    have_previous_solution = !state.previous_solution.empty();
    if (have_previous_solution)
      {
        AssertThrow(state.previous_solution.size() ==
                      locally_owned_dofs.n_elements(),
                    ExcMessage("The checkpoint's previous field does not fit "
                               "this mesh."));
        previous_solution.reinit(locally_owned_dofs, mpi_communicator);
        k = 0;
        for (const auto i : locally_owned_dofs)
          previous_solution[i] = state.previous_solution[k++];
        previous_solution.compress(VectorOperation::insert);
      }

    const std::size_t n_owned = locally_owned_dofs.n_elements();
    AssertThrow(state.solution_history.size() % n_owned == 0 &&
                  state.solution_history.size() / n_owned <=
                    parameters.projection_basis,
                ExcMessage("The checkpoint's projection basis does not fit "
                           "this mesh and <Magnetics/Projection basis>."));
    // Vectors saved one after the other as this rank's entries.
    const auto restore = [&](auto &vectors, const std::vector<double> &values) {
      unsigned int k = 0;
      for (auto &x : vectors)
        {
          x.reinit(locally_owned_dofs, mpi_communicator);
          for (const auto i : locally_owned_dofs)
            x[i] = values[k++];
          x.compress(VectorOperation::insert);
        }
    };
    solution_history.resize(state.solution_history.size() / n_owned);
    restore(solution_history, state.solution_history);

    flux_adjoints.clear();
    if (!state.flux_adjoints.empty())
      {
        AssertThrow(
          state.flux_adjoints.size() == dim * locally_owned_dofs.n_elements(),
          ExcMessage("The checkpoint's flux adjoints do not fit this mesh."));
        flux_adjoints.resize(dim);
        restore(flux_adjoints, state.flux_adjoints);
      }
  }



  // ------------------------------------------------------------- output



  // The members of this file only: the class is instantiated in
  // magnetic_problem.cc.
#define FERROSLOSH_INSTANTIATE(dim)                                      \
  template MagneticProblem<dim>::State MagneticProblem<dim>::get_state() \
    const;                                                               \
  template void MagneticProblem<dim>::set_state(const State &,           \
                                                const std::vector<double> &);
  FERROSLOSH_INSTANTIATE(2)
  FERROSLOSH_INSTANTIATE(3)
#undef FERROSLOSH_INSTANTIATE
} // namespace ferroslosh
