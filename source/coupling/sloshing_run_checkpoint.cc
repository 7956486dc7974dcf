// The checkpoint of a sloshing or harvester run (Checkpoint/Interval): what
// the steps so far leave behind, and the resume from it. The mesh, the
// initial state and the field's first assembly are rebuilt from the scene;
// the fingerprint refuses a checkpoint of another scene. The end time may
// differ: a run is continued to more cycles (or stopped at fewer).

#include <ferroslosh/core/checkpoint.h>
#include <ferroslosh/magnetic/magnetic_problem.h>

#include <algorithm>
#include <cmath>
#include <iomanip>

#include "sloshing_run.h"

namespace ferroslosh
{
  namespace internal
  {
    namespace
    {
      /** A fingerprint without its end time, and that end time (0 when it
       * has none). */
      std::pair<std::string, double>
      split_end_time(const std::string &fingerprint)
      {
        const std::string key   = ", end time ";
        const auto        begin = fingerprint.find(key);
        if (begin == std::string::npos)
          return {fingerprint, 0.};
        const auto value = begin + key.size();
        const auto end   = fingerprint.find(',', value);
        return {fingerprint.substr(0, begin) +
                  (end == std::string::npos ? "" : fingerprint.substr(end)),
                std::stod(fingerprint.substr(value, end - value))};
      }
    } // namespace



    template <int dim>
    void
    SloshingRun<dim>::save_checkpoint()
    {
      const auto        &tp = parameters.time;
      TimerOutput::Scope scope(timer, "checkpoint");
      Archive            shared, local;
      shared.put(fingerprint)
        .put(time)
        .put(std::uint64_t(step))
        .put(next_report)
        .put(max_volume_error)
        .put(f_min)
        .put(f_max)
        .put(max_velocity_run)
        .put(peak_elevation)
        .put(reference_error2)
        .put(reference_peak)
        .put(std::uint64_t(reference_samples))
        .put(fragments_integral)
        .put(detached_integral)
        .put(max_fragments)
        .put(max_detached)
        .put(rejected_steps)
        .put(step_cap)
        .put(probe_csv.str())
        .put(writer.series_records());
      if (tp.step_log)
        shared.put(step_csv.str());
      std::ostringstream segment_records;
      segment_records << std::setprecision(17);
      for (const auto &[t, file] : harvester.interface_records)
        segment_records << t << ' ' << file << '\n';
      shared.put(segment_records.str());
      if (has_interface)
        {
          std::vector<double> velocity;
          for (const auto &v : previous_velocity)
            for (unsigned int d = 0; d < dim; ++d)
              velocity.push_back(v[d]);
          shared.put(interface->get_volume_fractions())
            .put(std::uint64_t(interface->n_advances()))
            .put(previous_step)
            .put(velocity);
          if (tp.interface_subcycles > 1)
            shared.put(steps_cut_by_extrapolation).put(max_interface_courant);
        }
      {
        // The flow solver's counters, so that a resumed run's totals (and
        // its Newton corrections per step) are those of the whole run.
        const auto &counters = sloshing->solver_statistics();
        shared.put(std::vector<double>{double(counters.solves),
                                       double(counters.factorizations),
                                       double(counters.iterations),
                                       double(counters.fallbacks),
                                       double(counters.preconditioner_builds)});
      }
      local.put(sloshing->get_state());
      if (magnetic)
        {
          std::vector<double> times = harvester.coil_emf->get_times(), linkages;
          for (const auto &l : harvester.coil_emf->get_linkages())
            linkages.insert(linkages.end(), l.begin(), l.end());
          shared.put(times)
            .put(linkages)
            .put(std::uint64_t(harvester.field_solves))
            .put(std::uint64_t(harvester.field_solve_iterations));
          if (!one_way)
            {
              const auto state = harvester.magnetics->get_state();
              shared.put(state.preconditioner_volume_fraction)
                .put(state.convergence_rate_after_build)
                .put(std::uint64_t(state.preconditioner_is_stale));
              if (nonlinear_field)
                shared.put(state.fluid_susceptibility)
                  .put(state.preconditioner_fluid_susceptibility)
                  .put(std::uint64_t(harvester.field_resolves))
                  .put(std::uint64_t(harvester.max_picard_iterations));
              local.put(state.solution);
              if (flux_adjoints)
                local.put(state.flux_adjoints);
              if (extrapolated_field)
                local.put(state.previous_solution);
            }
        }
      // Last, so that a checkpoint of an older version, which ends before
      // it, still resumes.
      shared.put(harvester.run_summary.wall_time_before_resume +
                 harvester.wall_clock.wall_time());
      // After the wall time for the same reason: the adjoints' CG
      // iterations so far (since 2026-12-18).
      if (flux_adjoints)
        shared.put(std::uint64_t(harvester.magnetics->n_adjoint_iterations()));
      Checkpoint::write(harvester.mpi_communicator,
                        writer.directory(),
                        shared,
                        local);
      // The records so far, so that a stopped run's files reach its
      // checkpoint (window_rms.py reads them).
      if (magnetic)
        harvester.write_coil_records();
      write_step_log();
    }



    template <int dim>
    void
    SloshingRun<dim>::resume()
    {
      const auto &tp = parameters.time;
      Archive     shared, local;
      if (!tp.resume || !Checkpoint::read(harvester.mpi_communicator,
                                          writer.directory(),
                                          shared,
                                          local))
        return;

      // Everything but the end time must match: the run continues to this
      // scene's end time, before or after that of the run that wrote it.
      const auto found = split_end_time(shared.get_string());
      const auto scene = split_end_time(fingerprint);
      if (found.first != scene.first)
        throw InputError("The checkpoint in <" + writer.directory() +
                         "/checkpoint> belongs to another scene (" +
                         found.first + "; this one: " + scene.first +
                         "). Remove it, or set <Checkpoint/Resume> = false.");
      time        = shared.get_double();
      step        = shared.get_integer();
      next_report = shared.get_double();
      const bool new_end_time =
        std::abs(found.second - end_time) > 1e-12 * end_time;
      if (new_end_time)
        {
          if (!(time < end_time * (1 - 1e-12)))
            throw InputError(
              "The checkpoint in <" + writer.directory() +
              "/checkpoint> is at t = " + number_to_string(time) +
              " s, not before this scene's end time " +
              number_to_string(end_time) + " s (" +
              (magnetic ? "<Excitation/RMS cycles>" : "<Time/End time>") +
              "): resume it with a later end time, or remove it.");
          // The progress reports of a run to this end time (every tenth of
          // it, one per step at most).
          const double every = 0.1 * end_time;
          next_report = every * (std::floor(time / every * (1 + 1e-12)) + 1);
        }
      max_volume_error   = shared.get_double();
      f_min              = shared.get_double();
      f_max              = shared.get_double();
      max_velocity_run   = shared.get_double();
      peak_elevation     = shared.get_double();
      reference_error2   = shared.get_double();
      reference_peak     = shared.get_double();
      reference_samples  = shared.get_integer();
      fragments_integral = shared.get_double();
      detached_integral  = shared.get_double();
      max_fragments      = shared.get_double();
      max_detached       = shared.get_double();
      rejected_steps     = shared.get_integer();
      step_cap           = shared.get_double();
      probe_csv.str(std::string());
      probe_csv << shared.get_string();
      writer.restore_series_records(shared.get_string());
      if (tp.step_log)
        {
          step_csv.str(std::string());
          step_csv << shared.get_string();
        }
      harvester.interface_records.clear();
      std::istringstream segment_records(shared.get_string());
      double             t;
      std::string        file;
      while (segment_records >> t >> file)
        harvester.interface_records.emplace_back(t, file);
      if (has_interface)
        {
          interface->set_volume_fractions(shared.get_vector());
          interface->set_n_advances(shared.get_integer());
          previous_step       = shared.get_double();
          const auto velocity = shared.get_vector();
          previous_velocity.resize(velocity.size() / dim);
          for (unsigned int k = 0; k < previous_velocity.size(); ++k)
            for (unsigned int d = 0; d < dim; ++d)
              previous_velocity[k][d] = velocity[dim * k + d];
          if (tp.interface_subcycles > 1)
            {
              steps_cut_by_extrapolation = shared.get_integer();
              max_interface_courant      = shared.get_double();
            }
        }
      {
        const auto counts = shared.get_vector();
        if (counts.size() != 5)
          throw InputError(
            "The checkpoint in <" + writer.directory() +
            "/checkpoint> has no flow solver counters: it was written "
            "by an older harvester. Resume it with the harvester that "
            "wrote it, or remove it (or set <Checkpoint/Resume> = "
            "false).");
        typename SloshingProblem<dim>::SolverStatistics counters;
        counters.solves                = counts[0];
        counters.factorizations        = counts[1];
        counters.iterations            = counts[2];
        counters.fallbacks             = counts[3];
        counters.preconditioner_builds = counts[4];
        sloshing->continue_solver_counters(counters);
      }
      sloshing->set_state(local.get_vector());
      if (magnetic)
        {
          const auto times    = shared.get_vector();
          const auto linkages = shared.get_vector();
          // The EMF RMS needs a sample on the window's start: a window that
          // begins before the checkpoint, where the run did not land, is
          // refused (a run that reaches it later lands on it).
          const auto   window = parameters.flow.rms_time_window();
          const double slack  = 1e-9 * (window.second - window.first);
          if (window.first < time - slack &&
              std::none_of(times.begin(), times.end(), [&](const double t) {
                return std::abs(t - window.first) <= slack;
              }))
            throw InputError(
              "The checkpoint in <" + writer.directory() +
              "/checkpoint> is at t = " + number_to_string(time) +
              " s, past this scene's EMF RMS window start " +
              number_to_string(window.first) +
              " s (<Excitation/RMS cycles>), on which its run's steps did "
              "not land: resume it with the window it was written with, or "
              "remove it.");
          harvester.coil_emf =
            std::make_unique<CoilEmf>(window.first, end_time);
          for (unsigned int k = 0; k < times.size(); ++k)
            harvester.coil_emf->add(times[k],
                                    {{linkages[2 * k], linkages[2 * k + 1]}});
          harvester.field_solves           = shared.get_integer();
          harvester.field_solve_iterations = shared.get_integer();
          if (!one_way)
            {
              typename MagneticProblem<dim>::State state;
              state.preconditioner_volume_fraction = shared.get_vector();
              state.convergence_rate_after_build   = shared.get_double();
              state.preconditioner_is_stale        = shared.get_integer() != 0;
              if (nonlinear_field)
                {
                  state.fluid_susceptibility = shared.get_vector();
                  state.preconditioner_fluid_susceptibility =
                    shared.get_vector();
                  harvester.field_resolves        = shared.get_integer();
                  harvester.max_picard_iterations = shared.get_integer();
                }
              state.solution = local.get_vector();
              if (flux_adjoints)
                state.flux_adjoints = local.get_vector();
              if (extrapolated_field)
                state.previous_solution = local.get_vector();
              TimerOutput::Scope scope(timer, "checkpoint");
              harvester.magnetics->set_state(state,
                                             interface->get_volume_fractions());
            }
        }
      if (!shared.at_end())
        harvester.run_summary.wall_time_before_resume = shared.get_double();
      if (flux_adjoints && !shared.at_end())
        harvester.magnetics->continue_adjoint_iterations(shared.get_integer());
      harvester.run_summary.resumed_from_step = step;
      pcout << "Resumed from the checkpoint of step " << step
            << ", t = " << std::setprecision(8) << time << " s";
      if (new_end_time)
        pcout << ", continued to the end time " << end_time
              << " s (the run that wrote it ended at " << found.second << " s)";
      pcout << std::defaultfloat << std::endl;
    }



    // The members of this file only: the class is instantiated in
    // sloshing_run.cc.
    template void
    SloshingRun<2>::save_checkpoint();
    template void
    SloshingRun<2>::resume();
    template void
    SloshingRun<3>::save_checkpoint();
    template void
    SloshingRun<3>::resume();
  } // namespace internal
} // namespace ferroslosh
