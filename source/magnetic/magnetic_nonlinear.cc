// MagneticProblem with a nonlinear magnetization law: the Picard iterations
// on chi_1 of the tank cells (the rest of the class in magnetic_problem.cc).

#include <ferroslosh/magnetic/magnetic_problem.h>

#include <deal.II/base/quadrature_lib.h>
#include <deal.II/base/timer.h>

#include <deal.II/fe/fe_values.h>

#include <algorithm>
#include <cmath>

namespace ferroslosh
{
  template <int dim>
  typename MagneticProblem<dim>::PicardReport
  MagneticProblem<dim>::solve_nonlinear(
    const std::vector<double> &volume_fraction)
  {
    return iterate_susceptibility(volume_fraction, false, nullptr);
  }



  template <int dim>
  typename MagneticProblem<dim>::PicardReport
  MagneticProblem<dim>::resolve(const std::vector<double> &volume_fraction,
                                TimerOutput               *timer)
  {
    return iterate_susceptibility(volume_fraction, true, timer);
  }



  template <int dim>
  typename MagneticProblem<dim>::PicardReport
  MagneticProblem<dim>::iterate_susceptibility(
    const std::vector<double> &volume_fraction,
    const bool                 incremental,
    TimerOutput               *timer)
  {
    // A section of `timer` around each phase, when there is one.
    const auto timed = [timer](const char *section, const auto &phase) {
      if (timer == nullptr)
        return phase();
      TimerOutput::Scope scope(*timer, section);
      return phase();
    };
    PicardReport report{0, 0., 0, 0.};
    for (unsigned int k = 1;; ++k)
      {
        if (incremental)
          // The matrix follows the fractions and, from the second
          // iteration on, the cells' new chi_1; the solve starts from the
          // last field.
          timed("magnetics: update",
                [&]() { update_volume_fraction(volume_fraction); });
        else
          {
            assemble_system(volume_fraction);
            // One AMG for all iterations: the matrix changes little between
            // them, and solve() rebuilds it when CG slows down.
            if (k == 1)
              build_preconditioner();
          }
        timed("magnetics: AMG", [&]() { prepare_preconditioner(); });
        const SolverReport cg =
          timed("magnetics: solve", [&]() { return solve(); });
        report.iterations = k;
        report.cg_iterations += cg.iterations;
        report.final_residual = cg.final_residual;
        if (parameters.magnetization_law ==
            MagneticParameters::MagnetizationLaw::linear)
          return report;

        auto [updated, change] = timed("magnetics: chi update", [&]() {
          return updated_fluid_susceptibility(volume_fraction);
        });
        report.change          = change;
        // Converged: keep the chi_1 the field was solved with, so that
        // every output is consistent with it.
        if (report.change <= parameters.picard_tolerance)
          return report;
        AssertThrow(k < parameters.picard_iterations,
                    ExcMessage(
                      "The nonlinear magnetic solve (<Magnetics/Magnetization "
                      "law> = " +
                      option_name(parameters.magnetization_law) +
                      ") did not converge in " + std::to_string(k) +
                      " Picard iterations: the largest relative change of a "
                      "cell's susceptibility is still " +
                      std::to_string(report.change) + " (tolerance " +
                      std::to_string(parameters.picard_tolerance) +
                      "). Raise <Magnetics/Picard iterations> or <Magnetics/"
                      "Picard tolerance>."));
        tank_fluid_susceptibility = std::move(updated);
      }
  }



  template <int dim>
  std::pair<std::vector<double>, double>
  MagneticProblem<dim>::updated_fluid_susceptibility(
    const std::vector<double> &volume_fraction) const
  {
    // chi_1 <- chi(|H_1|) at each tank cell's centre, with
    // |H_1| = chi_bar |H_bar| / (f chi_1), Eqs. (2.33)-(2.34).
    FEValues<dim>               fe_values(fe, QGauss<dim>(1), update_gradients);
    std::vector<Tensor<1, dim>> gradient(1);
    std::vector<double>         updated(tank.n_cells(), 0.);
    double                      change = 0;
    for (const auto &cell : dof_handler.active_cell_iterators())
      if (cell->is_locally_owned() && cell->material_id() == MaterialId::tank)
        {
          const unsigned int index = tank_cells(cell);
          fe_values.reinit(cell);
          fe_values.get_function_gradients(locally_relevant_solution, gradient);
          const double             f        = volume_fraction[index];
          const double             chi1_old = tank_fluid_susceptibility[index];
          const double             H_bar    = gradient[0].norm();
          const FluidMagnetization fluid{f,
                                         tank_susceptibility[index],
                                         chi1_old};
          const double H1 = fluid.has_fluid() ? fluid.field_norm(H_bar) : H_bar;
          const double chi1_new =
            parameters.susceptibility(H1, fluid_susceptibility);
          // At the centre of each of the tank cell's cells, their mean.
          updated[index] += tank_cells.share(cell) * chi1_new;
        }
    Utilities::MPI::sum(updated, mpi_communicator, updated);
    for (unsigned int c = 0; c < tank.n_cells(); ++c)
      {
        const double chi1_old = tank_fluid_susceptibility[c];
        if (volume_fraction[c] > 0 && chi1_old > 0)
          change = std::max(change, std::abs(updated[c] - chi1_old) / chi1_old);
      }
    return {updated, change};
  }



  // The members of this file only: the class is instantiated in
  // magnetic_problem.cc.
#define FERROSLOSH_INSTANTIATE(dim)                                          \
  template MagneticProblem<dim>::PicardReport                                \
  MagneticProblem<dim>::solve_nonlinear(const std::vector<double> &);        \
  template MagneticProblem<dim>::PicardReport MagneticProblem<dim>::resolve( \
    const std::vector<double> &,                                             \
    TimerOutput *);                                                          \
  template MagneticProblem<dim>::PicardReport                                \
  MagneticProblem<dim>::iterate_susceptibility(const std::vector<double> &,  \
                                               const bool,                   \
                                               TimerOutput *);               \
  template std::pair<std::vector<double>, double>                            \
  MagneticProblem<dim>::updated_fluid_susceptibility(                        \
    const std::vector<double> &) const;
  FERROSLOSH_INSTANTIATE(2)
  FERROSLOSH_INSTANTIATE(3)
#undef FERROSLOSH_INSTANTIATE
} // namespace ferroslosh
