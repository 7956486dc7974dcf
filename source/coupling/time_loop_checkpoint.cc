// The checkpoint of a sloshing or harvester run (Checkpoint/Interval): what
// the steps so far leave behind, each component saving and loading its own
// share (the step controller, the recorder, the interface, the flow, the
// field), and the resume from it. The mesh, the initial state and the
// field's first assembly are rebuilt from the scene; the fingerprint refuses
// a checkpoint of another scene. The end time may differ: a run is
// continued to more cycles (or stopped at fewer).

#include <ferroslosh/core/checkpoint.h>
#include <ferroslosh/coupling/coupled_harvester.h>
#include <ferroslosh/magnetic/magnetic_problem.h>
#include <ferroslosh/sloshing/sloshing_problem.h>

#include <algorithm>
#include <cmath>
#include <iomanip>
#include <sstream>

namespace ferroslosh
{
  namespace
  {
    /** The version of the checkpoint's layout, the start of its
     * fingerprint: a checkpoint of another layout is refused. */
    const std::string checkpoint_format = "checkpoint format 3";

    /** A fingerprint without its end time, and that end time (0 when it has
     * none). */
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

    template <int dim>
    std::vector<double>
    flatten(const std::vector<Tensor<1, dim>> &tensors)
    {
      std::vector<double> values;
      for (const auto &t : tensors)
        for (unsigned int d = 0; d < dim; ++d)
          values.push_back(t[d]);
      return values;
    }

    template <int dim>
    std::vector<Tensor<1, dim>>
    unflatten(const std::vector<double> &values)
    {
      std::vector<Tensor<1, dim>> tensors(values.size() / dim);
      for (unsigned int k = 0; k < tensors.size(); ++k)
        for (unsigned int d = 0; d < dim; ++d)
          tensors[k][d] = values[dim * k + d];
      return tensors;
    }
  } // namespace



  template <int dim>
  std::string
  CoupledHarvester<dim>::checkpoint_fingerprint() const
  {
    const auto &tp = parameters.time;
    const auto &ml = parameters.magnetics;
    const bool  linear_law =
      ml.magnetization_law == MagneticParameters::MagnetizationLaw::linear;
    std::ostringstream print;
    print << std::setprecision(17) << checkpoint_format << ", cells "
          << tank.n_cells() << ", flow DoFs "
          << (sloshing ? sloshing->n_dofs() : 0) << ", field DoFs "
          << (model.magnetic ? magnetics->get_dof_handler().n_dofs() : 0)
          << ", physics " << join(parameters.scene.physics, "+")
          << ", coupling " << option_name(parameters.scene.coupling)
          << ", end time " << step_control->end_time() << ", frequency "
          << parameters.flow.excitation_frequency << ", amplitude "
          << parameters.flow.excitation_amplitude << ", Courant "
          << tp.courant_number << " (" << option_name(tp.courant_velocity)
          << "), interface velocity "
          << option_name(parameters.flow.interface_velocity);
    if (model.implicit_tension)
      print << ", semi-implicit surface tension";
    if (tp.interface_subcycles > 1)
      print << ", interface subcycles " << tp.interface_subcycles;
    if (tp.step_log)
      print << ", step log";
    if (model.magnetic && parameters.flow.kelvin_force_form ==
                            SloshingParameters::KelvinForceForm::interface)
      print << ", Kelvin force interface";
    if (parameters.flow.settling_time > 0)
      print << ", settling time " << parameters.flow.settling_time;
    if (model.magnetic && !linear_law)
      print << ", magnetization law " << option_name(ml.magnetization_law);
    // With adjoint-corrected fluxes the checkpoint holds the adjoints too,
    // with extrapolated re-solves the field before the last.
    if (model.magnetic && !model.one_way && ml.adjoint_refresh_interval > 0)
      print << ", adjoint refresh interval " << ml.adjoint_refresh_interval;
    if (model.magnetic && !model.one_way && linear_law && ml.extrapolated_start)
      print << ", extrapolated field start";
    if (model.magnetic && ml.field_update_interval > 1)
      print << ", field update interval " << ml.field_update_interval;
    if (model.magnetic && !model.one_way && ml.projection_basis > 0)
      print << ", field projection basis " << ml.projection_basis;
    return print.str();
  }



  template <int dim>
  void
  CoupledHarvester<dim>::save_field(Archive &shared, Archive &local) const
  {
    std::vector<double> linkages;
    for (const auto &l : coil_emf->get_linkages())
      linkages.insert(linkages.end(), l.begin(), l.end());
    shared.put(coil_emf->get_times())
      .put(linkages)
      .put(std::uint64_t(field_counters.resolves))
      .put(std::uint64_t(field_counters.solves))
      .put(std::uint64_t(field_counters.iterations))
      .put(std::uint64_t(field_counters.max_picard));
    const auto &ml = parameters.magnetics;
    if (ml.field_update_interval > 1)
      shared.put(std::uint64_t(state.steps_since_field));
    if (model.one_way)
      return;
    const auto field = magnetics->get_state();
    shared.put(field.preconditioner_volume_fraction)
      .put(field.convergence_rate_after_build)
      .put(std::uint64_t(field.preconditioner_is_stale));
    const bool nonlinear =
      ml.magnetization_law != MagneticParameters::MagnetizationLaw::linear;
    if (nonlinear)
      shared.put(field.fluid_susceptibility)
        .put(field.preconditioner_fluid_susceptibility);
    local.put(field.solution).put(field.matrix_values);
    if (ml.adjoint_refresh_interval > 0)
      {
        shared.put(std::uint64_t(magnetics->n_adjoint_iterations()));
        local.put(field.flux_adjoints);
      }
    if (!nonlinear && ml.extrapolated_start)
      local.put(field.previous_solution);
    if (ml.projection_basis > 0)
      local.put(field.solution_history);
  }



  template <int dim>
  void
  CoupledHarvester<dim>::load_field(Archive &shared, Archive &local)
  {
    const auto times    = shared.get_vector();
    const auto linkages = shared.get_vector();
    // The EMF RMS needs a sample on the window's start: a window that
    // begins before the checkpoint, where the run did not land, is refused
    // (a run that reaches it later lands on it).
    const auto   window = parameters.flow.rms_time_window();
    const double slack  = 1e-9 * (window.second - window.first);
    if (window.first < state.time - slack &&
        std::none_of(times.begin(), times.end(), [&](const double t) {
          return std::abs(t - window.first) <= slack;
        }))
      throw InputError(
        "The checkpoint in <" + writer.directory() +
        "/checkpoint> is at t = " + number_to_string(state.time) +
        " s, past this scene's EMF RMS window "
        "start " +
        number_to_string(window.first) +
        " s (<Excitation/RMS cycles>), on which its run's steps did not land: "
        "resume it with the window it was written with, or remove it.");
    coil_emf = std::make_unique<CoilEmf>(window.first, window.second);
    for (unsigned int k = 0; k < times.size(); ++k)
      coil_emf->add(times[k], {{linkages[2 * k], linkages[2 * k + 1]}});
    field_counters.resolves   = shared.get_integer();
    field_counters.solves     = shared.get_integer();
    field_counters.iterations = shared.get_integer();
    field_counters.max_picard = shared.get_integer();
    const auto &ml            = parameters.magnetics;
    if (ml.field_update_interval > 1)
      state.steps_since_field = shared.get_integer();
    if (model.one_way)
      return;
    typename MagneticProblem<dim>::State field;
    field.preconditioner_volume_fraction = shared.get_vector();
    field.convergence_rate_after_build   = shared.get_double();
    field.preconditioner_is_stale        = shared.get_integer() != 0;
    const bool nonlinear =
      ml.magnetization_law != MagneticParameters::MagnetizationLaw::linear;
    if (nonlinear)
      {
        field.fluid_susceptibility                = shared.get_vector();
        field.preconditioner_fluid_susceptibility = shared.get_vector();
      }
    field.solution      = local.get_vector();
    field.matrix_values = local.get_vector();
    if (ml.adjoint_refresh_interval > 0)
      {
        magnetics->continue_adjoint_iterations(shared.get_integer());
        field.flux_adjoints = local.get_vector();
      }
    if (!nonlinear && ml.extrapolated_start)
      field.previous_solution = local.get_vector();
    if (ml.projection_basis > 0)
      field.solution_history = local.get_vector();
    TimerOutput::Scope scope(timer, "checkpoint");
    magnetics->set_state(field, interface->get_volume_fractions());
  }



  template <int dim>
  void
  CoupledHarvester<dim>::save_checkpoint()
  {
    TimerOutput::Scope scope(timer, "checkpoint");
    Archive            shared, local;
    shared.put(checkpoint_fingerprint())
      .put(state.time)
      .put(std::uint64_t(state.step))
      .put(state.previous_step)
      .put(flatten<dim>(state.previous_velocity))
      .put(run_summary.wall_time_before_resume + wall_clock.wall_time());
    step_control->save(shared);
    recorder->save(shared);
    // The graphics series so far.
    std::ostringstream segment_records;
    segment_records << std::setprecision(17);
    for (const auto &[t, file] : interface_records)
      segment_records << t << ' ' << file << '\n';
    shared.put(writer.series_records()).put(segment_records.str());
    if (model.interface)
      shared.put(interface->get_volume_fractions())
        .put(std::uint64_t(interface->n_advances()));
    if (sloshing)
      {
        // The flow solver's counters, so that a resumed run's totals (and
        // its Newton corrections per step) are those of the whole run.
        const auto &counters = sloshing->solver_statistics();
        shared.put(std::vector<double>{double(counters.solves),
                                       double(counters.factorizations),
                                       double(counters.iterations),
                                       double(counters.fallbacks),
                                       double(counters.preconditioner_builds)});
        local.put(sloshing->get_state());
      }
    if (model.magnetic)
      save_field(shared, local);
    Checkpoint::write(mpi_communicator, writer.directory(), shared, local);
    // The records so far, so that a stopped run's files reach its
    // checkpoint (window_rms.py reads them).
    if (model.magnetic)
      write_coil_records();
    recorder->write_step_log();
  }



  template <int dim>
  void
  CoupledHarvester<dim>::resume()
  {
    Archive shared, local;
    if (!parameters.time.resume ||
        !Checkpoint::read(mpi_communicator, writer.directory(), shared, local))
      return;

    // Everything but the end time must match: the run continues to this
    // scene's end time, before or after that of the run that wrote it.
    const double      end_time = step_control->end_time();
    const auto        found    = split_end_time(shared.get_string());
    const auto        scene    = split_end_time(checkpoint_fingerprint());
    const std::string where =
      "The checkpoint in <" + writer.directory() + "/checkpoint>";
    if (found.first.rfind(checkpoint_format, 0) != 0)
      throw InputError(where +
                       " was written by an older harvester, in another "
                       "layout. Resume it with the harvester that wrote it, "
                       "or remove it (or set <Checkpoint/Resume> = false).");
    if (found.first != scene.first)
      throw InputError(where + " belongs to another scene (" + found.first +
                       "; this one: " + scene.first +
                       "). Remove it, or set <Checkpoint/Resume> = false.");
    state.time                          = shared.get_double();
    state.step                          = shared.get_integer();
    state.previous_step                 = shared.get_double();
    state.previous_velocity             = unflatten<dim>(shared.get_vector());
    run_summary.wall_time_before_resume = shared.get_double();
    const bool new_end_time =
      std::abs(found.second - end_time) > 1e-12 * end_time;
    if (new_end_time && !(state.time < end_time * (1 - 1e-12)))
      throw InputError(
        where + " is at t = " + number_to_string(state.time) +
        " s, not before this scene's end time " + number_to_string(end_time) +
        " s (" +
        (model.magnetic ? "<Excitation/RMS cycles>" : "<Time/End time>") +
        "): resume it with a later end time, or remove it.");
    step_control->load(shared);
    recorder->load(shared, state.time, new_end_time);
    writer.restore_series_records(shared.get_string());
    interface_records.clear();
    std::istringstream segment_records(shared.get_string());
    double             t;
    std::string        file;
    while (segment_records >> t >> file)
      interface_records.emplace_back(t, file);
    if (model.interface)
      {
        interface->set_volume_fractions(shared.get_vector());
        interface->set_n_advances(shared.get_integer());
      }
    if (sloshing)
      {
        const auto counts = shared.get_vector();
        typename SloshingProblem<dim>::SolverStatistics counters;
        counters.solves                = counts[0];
        counters.factorizations        = counts[1];
        counters.iterations            = counts[2];
        counters.fallbacks             = counts[3];
        counters.preconditioner_builds = counts[4];
        sloshing->continue_solver_counters(counters);
        sloshing->set_state(local.get_vector());
      }
    if (model.magnetic)
      load_field(shared, local);
    run_summary.resumed_from_step = state.step;
    pcout << "Resumed from the checkpoint of step " << state.step
          << ", t = " << std::setprecision(8) << state.time << " s";
    if (new_end_time)
      pcout << ", continued to the end time " << end_time
            << " s (the run that wrote it ended at " << found.second << " s)";
    pcout << std::defaultfloat << std::endl;
  }



#define FERROSLOSH_INSTANTIATE(dim)                                            \
  template std::string CoupledHarvester<dim>::checkpoint_fingerprint() const;  \
  template void CoupledHarvester<dim>::save_field(Archive &, Archive &) const; \
  template void CoupledHarvester<dim>::load_field(Archive &, Archive &);       \
  template void CoupledHarvester<dim>::save_checkpoint();                      \
  template void CoupledHarvester<dim>::resume();
  FERROSLOSH_INSTANTIATE(2)
  FERROSLOSH_INSTANTIATE(3)
#undef FERROSLOSH_INSTANTIATE
} // namespace ferroslosh
