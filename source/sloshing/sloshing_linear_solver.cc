// The linear solve of each Newton correction of SloshingProblem
// (<Flow/Linear solver>, <Flow/Preconditioner refresh>): gmres with ILU(k),
// the lagged direct solver and the direct one, and the solver's counters.

#include <ferroslosh/sloshing/sloshing_problem.h>

#include <deal.II/base/timer.h>

#include <deal.II/lac/solver_control.h>
#include <deal.II/lac/solver_gmres.h>
#include <deal.II/lac/trilinos_solver.h>

#include "sloshing_factorization.h"

namespace ferroslosh
{
  template <int dim>
  const typename SloshingProblem<dim>::SolverStatistics &
  SloshingProblem<dim>::solver_statistics() const
  {
    return statistics;
  }



  template <int dim>
  void
  SloshingProblem<dim>::continue_solver_counters(
    const SolverStatistics &counters)
  {
    statistics.solves                = counters.solves;
    statistics.factorizations        = counters.factorizations;
    statistics.iterations            = counters.iterations;
    statistics.fallbacks             = counters.fallbacks;
    statistics.preconditioner_builds = counters.preconditioner_builds;
  }



  template <int dim>
  void
  SloshingProblem<dim>::renew_preconditioner()
  {
    if (factorization)
      factorization->ilu_stale = true;
  }



  template <int dim>
  void
  SloshingProblem<dim>::solve_linear_system(
    TrilinosWrappers::MPI::Vector &increment,
    const double                   tolerance,
    const bool                     first_correction)
  {
    ++statistics.solves;

    if (!factorization)
      factorization = std::make_unique<Factorization>(parameters.direct_solver);
    if (parameters.linear_solver == SloshingParameters::LinearSolver::direct)
      {
        factorization->factorize(system_matrix);
        ++statistics.factorizations;
        factorization->vmult(increment, system_rhs);
        return;
      }
    if (parameters.linear_solver == SloshingParameters::LinearSolver::gmres)
      {
        // GMRES with ILU(k) on the Cuthill-McKee ordering: about 30
        // iterations at 80^2 cells for ILU(2) and a tolerance of 1e-10,
        // the ILU refactorised for each correction or kept over
        // the step (Flow/Preconditioner refresh, doc/sloshing.md), on a
        // fill pattern computed once. Where it stalls (breaking waves at a
        // large density ratio) the correction is solved directly.
        // Refactorised at each step's first correction in either mode, so
        // that a run resumed from a checkpoint (taken between steps) solves
        // with the same factors as the uninterrupted run. (Kept over the
        // steps until a solve needs twice the iterations of the first with
        // it, the ILU went stale after about one step: at 40^2 17.0
        // instead of 11.4 iterations per correction for 16 % fewer
        // factorisations, benchmarks/results/solver_speed_40_interval.txt.)
        // With <ILU reuse steps> = n > 1 the driver renews the factors
        // before the steps 1, n + 1, 2n + 1, ... (renew_preconditioner()):
        // a fixed cycle, so that a run resumed from a checkpoint at a
        // multiple of n refactorises where the uninterrupted one does.
        if (!factorization->ilu_pattern_valid || factorization->ilu_stale ||
            (first_correction && parameters.ilu_reuse_steps == 1) ||
            parameters.preconditioner_refresh ==
              SloshingParameters::PreconditionerRefresh::every_correction)
          {
            Timer build;
            factorization->refactorize_ilu(system_matrix,
                                           parameters.ilu_fill_level);
            ++statistics.preconditioner_builds;
            statistics.preconditioner_time += build.wall_time();
          }
        const auto                   &ilu = factorization->ilu;
        SolverControl                 control(400, tolerance, false, false);
        TrilinosWrappers::SolverGMRES gmres(
          control,
          TrilinosWrappers::SolverGMRES::AdditionalData(false, 200));
        increment = 0;
        try
          {
            gmres.solve(system_matrix, increment, system_rhs, ilu);
            statistics.iterations += control.last_step();
            factorization->record_ilu_use(control.last_step());
            return;
          }
        catch (const std::exception &)
          {
            // No convergence, or AztecOO's "GMRES Hessenberg
            // ill-conditioned" when the residual is already near
            // round-off (its step count is then meaningless).
            ++statistics.fallbacks;
            factorization->ilu_stale = true;
          }
        factorization->factorize(system_matrix);
        ++statistics.factorizations;
        factorization->vmult(increment, system_rhs);
        return;
      }
    // lagged direct: GMRES preconditioned by the factorisation of an
    // earlier Jacobian. The Jacobian drifts slowly from step to step
    // (density, convection, tau), so a few iterations suffice; it is
    // refactorised when they exceed `refactor_after` or GMRES fails.
    constexpr unsigned int refactor_after = 8, limit = 60;
    for (unsigned int attempt = 0; attempt < 2; ++attempt)
      {
        if (!factorization->valid ||
            factorization->last_iterations > refactor_after || attempt > 0)
          {
            factorization->factorize(system_matrix);
            ++statistics.factorizations;
          }
        SolverControl control(limit, tolerance, false, false);
        SolverGMRES<TrilinosWrappers::MPI::Vector> gmres(
          control,
          SolverGMRES<TrilinosWrappers::MPI::Vector>::AdditionalData(limit +
                                                                     2));
        increment = 0;
        try
          {
            gmres.solve(system_matrix, increment, system_rhs, *factorization);
            factorization->last_iterations = control.last_step();
            statistics.iterations += control.last_step();
            return;
          }
        catch (const SolverControl::NoConvergence &)
          {
            statistics.iterations += control.last_step();
            AssertThrow(attempt == 0,
                        ExcMessage("GMRES preconditioned by a fresh "
                                   "factorisation did not converge."));
          }
      }
  }



  // The members defined here; the class is instantiated in
  // sloshing_problem.cc.
#define FERROSLOSH_INSTANTIATE(dim)                              \
  template const SloshingProblem<dim>::SolverStatistics               &        \
  SloshingProblem<dim>::solver_statistics() const; \
  template void SloshingProblem<dim>::continue_solver_counters(  \
    const SolverStatistics &);                                   \
  template void SloshingProblem<dim>::renew_preconditioner();    \
  template void SloshingProblem<dim>::solve_linear_system(       \
    TrilinosWrappers::MPI::Vector &,                             \
    const double,                                                \
    const bool);
  FERROSLOSH_INSTANTIATE(2)
  FERROSLOSH_INSTANTIATE(3)
#undef FERROSLOSH_INSTANTIATE
} // namespace ferroslosh
