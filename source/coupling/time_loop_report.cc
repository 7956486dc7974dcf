// The end of a sloshing or harvester run: the last records, the screen
// report, the checks against the reference solutions (the linear sloshing
// and capillary wave elevations, the Laplace pressure jump) and
// summary.json.

#include <ferroslosh/coupling/coupled_harvester.h>
#include <ferroslosh/sloshing/capillary_wave.h>
#include <ferroslosh/sloshing/linear_sloshing.h>
#include <ferroslosh/sloshing/sloshing_problem.h>

#include <deal.II/base/function_parser.h>

#include <cmath>
#include <iomanip>

namespace ferroslosh
{
  template <int dim>
  void
  CoupledHarvester<dim>::finish_time_loop()
  {
    if (!model.flow)
      {
        finish_interface_run();
        return;
      }
    const auto        &tp   = parameters.time;
    const unsigned int step = state.step;
    const double       time = state.time;
    recorder->clear_progress_line();
    if (parameters.output.write_graphics)
      write_interface_graphics(step, time);
    recorder->write_records();
    if (model.magnetic)
      finish_coil_emf();

    const double final_velocity = sloshing->max_velocity();
    pcout << "Steps: " << step;
    if (model.interface && tp.interface_subcycles > 1)
      pcout << " (" << tp.interface_subcycles << " interface substeps each, "
            << step_control->n_steps_cut_by_extrapolation()
            << " shortened for the extrapolated velocity of the last; "
            << "largest VOF Courant number " << std::setprecision(4)
            << recorder->statistics().max_interface_courant << ")";
    pcout << ", end time " << std::setprecision(8) << time << " s" << std::endl;
    const auto rejected_steps = step_control->n_rejected_steps();
    if (rejected_steps > 0)
      pcout << "Rejected steps: " << rejected_steps
            << " (each retried with half the step; <Time/Step rejection> = "
            << tp.step_rejection << ")" << std::endl;
    if (parameters.flow.nonlinear_tolerance > 0 && step > 0)
      pcout << "Newton corrections: " << sloshing->solver_statistics().solves
            << ", " << std::setprecision(3)
            << double(sloshing->solver_statistics().solves) / step
            << " per step (Nonlinear tolerance "
            << parameters.flow.nonlinear_tolerance << ")" << std::endl;
    recorder->report(final_velocity, time, results);
    if (model.capillarity && !parameters.interface.exact_curvature.empty())
      report_pressure_jump();

    const auto &solver = sloshing->solver_statistics();
    // Iteration counts depend on round-off: reported with the timing.
    if (parameters.output.print_timing)
      pcout << "Linear solver (" << option_name(parameters.flow.linear_solver)
            << "; direct: " << option_name(parameters.flow.direct_solver)
            << "): " << solver.solves << " solves, " << solver.factorizations
            << " factorisations, " << std::fixed << std::setprecision(1)
            << (solver.solves > 0 ? double(solver.iterations) / solver.solves :
                                    0.)
            << " Krylov iterations per solve, " << solver.fallbacks
            << " direct fallbacks, " << solver.preconditioner_builds
            << " ILU builds" << std::endl
            << "Flow wall time: assembly " << std::setprecision(2)
            << solver.assembly_time << " s, solves " << solver.solve_time
            << " s (of which ILU builds " << solver.preconditioner_time << " s)"
            << std::defaultfloat << std::endl;
    JsonObject json;
    json.set("linear_solver", option_name(parameters.flow.linear_solver))
      .set("direct_solver", option_name(parameters.flow.direct_solver))
      .set("solves", solver.solves)
      .set("factorizations", solver.factorizations)
      .set("direct_fallbacks", solver.fallbacks)
      .set("preconditioner_builds", solver.preconditioner_builds)
      .set("krylov_iterations",
           static_cast<unsigned long long>(solver.iterations));
    json.set("dofs", static_cast<unsigned long long>(sloshing->n_dofs()))
      .set("steps", step)
      .set("interface_subcycles", model.interface ? tp.interface_subcycles : 0u)
      .set("max_interface_courant",
           recorder->statistics().max_interface_courant)
      .set("steps_shortened_for_substep_velocity",
           static_cast<unsigned long long>(
             step_control->n_steps_cut_by_extrapolation()))
      .set("rejected_steps", static_cast<unsigned long long>(rejected_steps))
      .set("end_time_s", time)
      .set("time_integration", option_name(parameters.flow.time_integration))
      .set("integration_parameter", parameters.flow.integration_parameter)
      .set("spectral_radius", parameters.flow.spectral_radius)
      .set("nonlinear_iterations", parameters.flow.nonlinear_iterations)
      .set("nonlinear_tolerance", parameters.flow.nonlinear_tolerance);
    results.set("flow", json);
    run_summary.peak_elevation = recorder->statistics().peak_elevation;
    run_summary.steps          = step;
    run_summary.end_time       = time;
    run_summary.max_velocity   = recorder->statistics().max_velocity;
    run_summary.volume_error   = recorder->statistics().max_volume_error;
    run_summary.f_min          = recorder->statistics().f_min;
    run_summary.f_max          = recorder->statistics().f_max;
    finish_run();
  }



  template <int dim>
  void
  CoupledHarvester<dim>::report_pressure_jump()
  {
    // The Laplace pressure jump: the mean pressure of the fluid cells
    // whose 5 x 5 block (clipped at the walls) is all fluid minus that
    // of the gas cells whose block is all gas, against sigma times the mean
    // exact curvature at the interface cells' curvature locations.
    const auto        &f  = interface->get_volume_fractions();
    const auto         p  = sloshing->cell_mean_pressure();
    const unsigned int nx = tank.n_cells(0), ny = tank.n_cells(1);
    double             inside = 0, outside = 0;
    unsigned int       n_inside = 0, n_outside = 0;
    for (unsigned int j = 0; j < ny; ++j)
      for (unsigned int i = 0; i < nx; ++i)
        {
          bool full = true, empty = true;
          for (unsigned int b = (j > 1 ? j - 2 : 0);
               b <= std::min(j + 2, ny - 1);
               ++b)
            for (unsigned int a = (i > 1 ? i - 2 : 0);
                 a <= std::min(i + 2, nx - 1);
                 ++a)
              {
                full  = full && f[a + nx * b] >= 1;
                empty = empty && f[a + nx * b] <= 0;
              }
          if (full)
            inside += p[i + nx * j], ++n_inside;
          if (empty)
            outside += p[i + nx * j], ++n_outside;
        }
    FunctionParser<dim> exact_curvature(1);
    exact_curvature.initialize(dim == 2 ? "x,y" : "x,y,z",
                               parameters.interface.exact_curvature,
                               {{"pi", numbers::PI}});
    double       kappa = 0;
    unsigned int n     = 0;
    for (unsigned int c = 0; c < f.size(); ++c)
      if (f[c] > 0 && f[c] < 1)
        {
          Point<dim> x;
          x[0] = interface->get_curvature_locations()[c][0];
          x[1] = interface->get_curvature_locations()[c][1];
          kappa += exact_curvature.value(x);
          ++n;
        }
    if (n_inside > 0 && n_outside > 0 && n > 0)
      {
        const double jump  = inside / n_inside - outside / n_outside;
        const double exact = parameters.materials.surface_tension * kappa / n;
        pcout << "pressure_jump = " << std::setprecision(6) << jump
              << " Pa, sigma kappa = " << exact << ", relative error "
              << std::scientific << std::setprecision(3)
              << (jump - exact) / exact << std::defaultfloat << std::endl;
        results.set("pressure_jump", jump)
          .set("pressure_jump_exact", exact)
          .set("pressure_jump_error_rel", (jump - exact) / exact);
      }
  }



  template void
  CoupledHarvester<2>::finish_time_loop();
  template void
  CoupledHarvester<2>::report_pressure_jump();
  template void
  CoupledHarvester<3>::finish_time_loop();
  template void
  CoupledHarvester<3>::report_pressure_jump();
} // namespace ferroslosh
