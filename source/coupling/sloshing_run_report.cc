// The end of a sloshing or harvester run: the last records, the screen
// report, the checks against the reference solutions (the linear sloshing
// and capillary wave elevations, the Laplace pressure jump) and
// summary.json.

#include <ferroslosh/core/checkpoint.h>
#include <ferroslosh/sloshing/capillary_wave.h>
#include <ferroslosh/sloshing/linear_sloshing.h>

#include <deal.II/base/function_parser.h>

#include <cmath>
#include <iomanip>

#include "sloshing_run.h"

namespace ferroslosh
{
  namespace internal
  {
    template <int dim>
    void
    SloshingRun<dim>::finish()
    {
      const auto &tp = parameters.time;
      if (live_progress)
        std::cerr << '\r' << std::string(79, ' ') << '\r' << std::flush;
      if (graphics)
        harvester.write_interface_graphics(step, time);
      if (!probes.empty())
        writer.write_text_file("probes.csv", probe_csv.str());
      write_step_log();
      if (magnetic)
        harvester.finish_coil_emf();

      const double final_velocity = sloshing->max_velocity();
      pcout << "Steps: " << step;
      if (has_interface && tp.interface_subcycles > 1)
        pcout << " (" << tp.interface_subcycles << " interface substeps each, "
              << steps_cut_by_extrapolation
              << " shortened for the extrapolated velocity of the last; "
              << "largest VOF Courant number " << std::setprecision(4)
              << max_interface_courant << ")";
      pcout << ", end time " << std::setprecision(8) << time << " s"
            << std::endl;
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
      pcout << "max_velocity = " << std::scientific << std::setprecision(3)
            << final_velocity << " m/s at the end, " << max_velocity_run
            << " m/s over the run" << std::endl
            << "volume_error_rel = " << std::setprecision(2) << max_volume_error
            << " (conserved to 1e-12: "
            << (max_volume_error <= 1e-12 ? "yes" : "no") << ")" << std::endl
            << "f_min = " << f_min << ", f_max = " << f_max << std::defaultfloat
            << std::endl;
      if (has_interface && time > 0)
        pcout << "liquid_fragments = " << std::fixed << std::setprecision(2)
              << fragments_integral / time << " on average, "
              << static_cast<unsigned int>(max_fragments)
              << " at most; detached_volume_rel = " << std::scientific
              << std::setprecision(2) << detached_integral / time
              << " on average, " << max_detached << " at most"
              << std::defaultfloat << std::endl;

      auto &results = harvester.results;
      if (has_reference)
        {
          const double error =
            std::sqrt(reference_error2 / reference_samples) / reference_peak;
          const std::string key = linear_reference ? "elevation_error_rms_rel" :
                                                     "amplitude_error_rms_rel";
          pcout << key << " = " << std::scientific << std::setprecision(4)
                << error << " (first probe against "
                << option_name(parameters.flow.reference_solution) << ", "
                << std::defaultfloat << std::setprecision(8)
                << (linear_reference ? "omega_1 = " : "omega_0 = ")
                << (linear_reference ?
                      linear_reference->first_mode() :
                      capillary_reference->inviscid_frequency())
                << " rad/s)" << std::endl;
          results.set(key, error).set("reference_max_m", reference_peak);
        }
      if (capillarity && !parameters.interface.exact_curvature.empty())
        report_pressure_jump();

      const auto &solver = sloshing->solver_statistics();
      // Iteration counts depend on round-off: reported with the timing.
      if (parameters.output.print_timing)
        pcout << "Linear solver (" << option_name(parameters.flow.linear_solver)
              << "; direct: " << option_name(parameters.flow.direct_solver)
              << "): " << solver.solves << " solves, " << solver.factorizations
              << " factorisations, " << std::fixed << std::setprecision(1)
              << (solver.solves > 0 ?
                    double(solver.iterations) / solver.solves :
                    0.)
              << " Krylov iterations per solve, " << solver.fallbacks
              << " direct fallbacks, " << solver.preconditioner_builds
              << " ILU builds" << std::endl
              << "Flow wall time: assembly " << std::setprecision(2)
              << solver.assembly_time << " s, solves " << solver.solve_time
              << " s (of which ILU builds " << solver.preconditioner_time
              << " s)" << std::defaultfloat << std::endl;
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
        .set("interface_subcycles", has_interface ? tp.interface_subcycles : 0u)
        .set("max_interface_courant", max_interface_courant)
        .set("steps_shortened_for_substep_velocity",
             static_cast<unsigned long long>(steps_cut_by_extrapolation))
        .set("rejected_steps", static_cast<unsigned long long>(rejected_steps))
        .set("end_time_s", time)
        .set("time_integration", option_name(parameters.flow.time_integration))
        .set("integration_parameter", parameters.flow.integration_parameter)
        .set("spectral_radius", parameters.flow.spectral_radius)
        .set("nonlinear_iterations", parameters.flow.nonlinear_iterations)
        .set("nonlinear_tolerance", parameters.flow.nonlinear_tolerance);
      results.set("flow", json)
        .set("max_velocity", final_velocity)
        .set("max_velocity_over_run", max_velocity_run)
        .set("volume_error_rel", max_volume_error)
        .set("f_min", f_min)
        .set("f_max", f_max);
      if (has_interface && time > 0)
        results.set("liquid_fragments_mean", fragments_integral / time)
          .set("liquid_fragments_max", max_fragments)
          .set("detached_volume_rel_mean", detached_integral / time)
          .set("detached_volume_rel_max", max_detached);
      if (has_interface && !probes.empty())
        results.set("peak_elevation_m", peak_elevation);
      auto &run_summary          = harvester.run_summary;
      run_summary.peak_elevation = peak_elevation;
      run_summary.steps          = step;
      run_summary.end_time       = time;
      run_summary.max_velocity   = max_velocity_run;
      run_summary.volume_error   = max_volume_error;
      run_summary.f_min          = f_min;
      run_summary.f_max          = f_max;
      if (run_summary.resumed_from_step > 0)
        results.set("resumed_from_step", run_summary.resumed_from_step)
          .set("wall_time_before_resume_s",
               run_summary.wall_time_before_resume);
      harvester.write_summary();
      pcout << "Wrote " << writer.directory() << "/summary.json" << std::endl;
      // The run is complete: its checkpoint would only resume a finished run.
      if (tp.checkpoint_interval > 0 || run_summary.resumed_from_step > 0)
        Checkpoint::remove(harvester.mpi_communicator, writer.directory());
      if (parameters.output.print_timing)
        {
          pcout << "Wall time: " << std::fixed << std::setprecision(2)
                << harvester.wall_clock.wall_time() << " s";
          if (run_summary.wall_time_before_resume > 0)
            pcout << " (" << run_summary.wall_time_before_resume
                  << " s before the resume, "
                  << run_summary.wall_time_before_resume +
                       harvester.wall_clock.wall_time()
                  << " s in all)";
          pcout << std::defaultfloat << std::endl;
        }
    }



    template <int dim>
    void
    SloshingRun<dim>::report_pressure_jump()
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
          harvester.results.set("pressure_jump", jump)
            .set("pressure_jump_exact", exact)
            .set("pressure_jump_error_rel", (jump - exact) / exact);
        }
    }



    // The members of this file only: the class is instantiated in
    // sloshing_run.cc.
    template void
    SloshingRun<2>::finish();
    template void
    SloshingRun<2>::report_pressure_jump();
    template void
    SloshingRun<3>::finish();
    template void
    SloshingRun<3>::report_pressure_jump();
  } // namespace internal
} // namespace ferroslosh
