#include <ferroslosh/core/checkpoint.h>
#include <ferroslosh/coupling/run_recorder.h>
#include <ferroslosh/interface/interface_tracker.h>
#include <ferroslosh/sloshing/capillary_wave.h>
#include <ferroslosh/sloshing/linear_sloshing.h>
#include <ferroslosh/sloshing/sloshing_problem.h>

#include <deal.II/base/utilities.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <iomanip>
#include <iostream>
#include <unistd.h>

namespace ferroslosh
{
  template <int dim>
  RunRecorder<dim>::RunRecorder(const HarvesterParameters   &parameters,
                                const TankBlock<dim>        &tank,
                                const InterfaceTracker<dim> *interface,
                                const std::vector<double>   &initial,
                                const double                 initial_volume,
                                const double                 end_time,
                                OutputWriter                &writer,
                                ConditionalOStream          &pcout)
    : parameters(parameters)
    , tank(tank)
    , interface(interface)
    , initial_volume(initial_volume)
    , end_time(end_time)
    , writer(writer)
    , pcout(pcout)
  {
    setup_probes(initial);
    // Time/Step log: steps.csv, one line per step.
    if (parameters.time.step_log)
      step_csv << "# per step: the step dt (s) ending at t (s), the largest "
                  "node speed after it (m/s) and its node, the last Newton "
                  "correction relative to the acceleration, the largest VOF "
                  "Courant number of its substeps, the liquid bodies but the "
                  "largest and their volume relative to the liquid's\n"
               << "step,t,dt,max_speed," << (dim == 2 ? "x,y" : "x,y,z")
               << ",newton_correction,interface_courant,fragments,"
                  "detached_volume_rel\n";
    next_report = 0.1 * end_time;
    // Rank 0 of the whole run only, so that the points of a parallel sweep
    // do not write over each other.
    live_progress = isatty(fileno(stderr)) &&
                    Utilities::MPI::this_mpi_process(MPI_COMM_WORLD) == 0;
    progress_clock.restart();
  }



  template <int dim>
  RunRecorder<dim>::~RunRecorder() = default;



  template <int dim>
  void
  RunRecorder<dim>::setup_probes(const std::vector<double> &initial)
  {
    const auto &materials = parameters.materials;
    // Probes: the free-surface elevation from the column sums of f (a
    // scene without the flow has none).
    if (parameters.scene.has("flow"))
      probes = parameters.flow.probe_positions();
    const double x0 = tank.box().lower_bound(0);
    for (const double x : probes)
      columns.push_back(std::min<unsigned int>(static_cast<unsigned int>(
                                                 (x - x0) / tank.cell_size(0)),
                                               tank.n_cells(0) - 1));
    probe_csv << "# free-surface elevation (m, from the tank floor) at the "
                 "probe x positions (m), from the column sums of f\nt";
    for (const double x : probes)
      probe_csv << ",x=" << x;
    // The reference solution at the first probe's column, as the elevation
    // above the mean level averaged over the column.
    const auto reference = probes.empty() ?
                             SloshingParameters::ReferenceSolution::none :
                             parameters.flow.reference_solution;
    if (reference == SloshingParameters::ReferenceSolution::linear_sloshing)
      {
        linear_reference =
          std::make_unique<LinearSloshing>(parameters.geometry.tank_length,
                                           parameters.geometry.fill_depth,
                                           parameters.flow.excitation_amplitude,
                                           parameters.flow.excitation_frequency,
                                           parameters.flow.gravity,
                                           columns[0] * tank.cell_size(0),
                                           tank.cell_size(0));
        mean_level = parameters.geometry.fill_depth;
      }
    else if (reference == SloshingParameters::ReferenceSolution::capillary_wave)
      {
        // A0 cos(k x), k = 2 pi / L: one wavelength across the periodic
        // tank. The mean level is the initial volume over L; A0 is read from
        // the initial column sum, divided by the column mean of cos(k x), so
        // the initialisation's own error is not counted.
        const double L  = tank.box().side_length(0);
        const double k  = 2 * numbers::PI / L;
        const double xa = x0 + columns[0] * tank.cell_size(0),
                     xb = xa + tank.cell_size(0);
        column_factor =
          (std::sin(k * xb) - std::sin(k * xa)) / (k * tank.cell_size(0));
        mean_level    = initial_volume / L;
        double height = 0;
        for (unsigned int j = 0; j < tank.n_cells(1); ++j)
          height +=
            initial[columns[0] + tank.n_cells(0) * j] * tank.cell_size(1);
        capillary_reference = std::make_unique<CapillaryWave>(
          materials.ferrofluid_density,
          materials.gas_density,
          materials.ferrofluid_viscosity / materials.ferrofluid_density,
          materials.surface_tension,
          k,
          (height - mean_level) / column_factor);
      }
    if (linear_reference || capillary_reference)
      probe_csv << ",reference (first probe)";
    probe_csv << '\n' << std::scientific << std::setprecision(10);
    // The largest elevation of any column above (or below) the mean level.
    mean_height = initial_volume / tank.box().side_length(0);
  }



  template <int dim>
  double
  RunRecorder<dim>::reference_elevation(const double time) const
  {
    return linear_reference ?
             linear_reference->elevation(time) :
             capillary_reference->amplitude(time) * column_factor;
  }



  template <int dim>
  void
  RunRecorder<dim>::track()
  {
    if (!interface)
      {
        stats.f_min = stats.f_max = 1;
        return;
      }
    for (const double f : interface->get_volume_fractions())
      {
        stats.f_min = std::min(stats.f_min, f);
        stats.f_max = std::max(stats.f_max, f);
      }
    stats.max_volume_error =
      std::max(stats.max_volume_error,
               std::abs(interface->volume() - initial_volume) / initial_volume);
  }



  template <int dim>
  void
  RunRecorder<dim>::record_probes(const double time)
  {
    if (probes.empty() || !interface)
      return;
    const auto &f = interface->get_volume_fractions();
    for (unsigned int i = 0; i < tank.n_cells(0); ++i)
      {
        double height = 0;
        for (unsigned int j = 0; j < tank.n_cells(1); ++j)
          height += f[i + tank.n_cells(0) * j] * tank.cell_size(1);
        stats.peak_elevation =
          std::max(stats.peak_elevation, std::abs(height - mean_height));
      }
    probe_csv << time;
    double first = 0;
    for (unsigned int p = 0; p < columns.size(); ++p)
      {
        double height = 0;
        for (unsigned int j = 0; j < tank.n_cells(1); ++j)
          height += f[columns[p] + tank.n_cells(0) * j] * tank.cell_size(1);
        probe_csv << ',' << height;
        if (p == 0)
          first = height;
      }
    if (linear_reference || capillary_reference)
      {
        const double exact = reference_elevation(time);
        probe_csv << ',' << mean_level + exact;
        reference_error2 += std::pow(first - mean_level - exact, 2);
        reference_peak = std::max(reference_peak, std::abs(exact));
        ++reference_samples;
      }
    probe_csv << '\n';
  }



  template <int dim>
  void
  RunRecorder<dim>::add_interface_courant(const double courant)
  {
    stats.max_interface_courant =
      std::max(stats.max_interface_courant, courant);
  }



  template <int dim>
  void
  RunRecorder<dim>::add_advection(
    const typename InterfaceTracker<dim>::StepReport &advection)
  {
    stats.max_active_cells =
      std::max(stats.max_active_cells, advection.active_cells);
    stats.redistributed_cells += advection.redistributed;
    stats.redistributed_volume += advection.redistributed_volume;
  }



  template <int dim>
  bool
  RunRecorder<dim>::record_step(const unsigned int          step,
                                const double                time,
                                const double                dt,
                                const SloshingProblem<dim> *flow,
                                const double                newton_correction,
                                const double                step_courant,
                                const unsigned long long    rejected_steps)
  {
    track();
    if (!flow)
      {
        // The interface in a prescribed velocity: the report line alone.
        if (time >= next_report * (1 - 1e-12) || time >= end_time)
          {
            pcout << "  t = " << std::fixed << std::setprecision(4) << time
                  << " s, step " << step << ", volume error " << std::scientific
                  << std::setprecision(1) << stats.max_volume_error
                  << std::defaultfloat << std::endl;
            next_report += 0.1 * end_time;
          }
        return false;
      }
    record_probes(time);
    double fragments = 0, detached = 0;
    if (interface)
      {
        const auto bodies = interface->liquid_bodies();
        fragments         = bodies.n_bodies > 0 ? bodies.n_bodies - 1. : 0.;
        detached          = bodies.detached_volume / initial_volume;
        stats.fragments_integral += dt * fragments;
        stats.detached_integral += dt * detached;
        stats.max_fragments = std::max(stats.max_fragments, fragments);
        stats.max_detached  = std::max(stats.max_detached, detached);
      }
    const double current = flow->max_velocity();
    if (parameters.time.step_log)
      {
        // The fastest vertex (lexicographic numbering, x fastest).
        const auto   velocity       = flow->vertex_velocities();
        unsigned int fastest_vertex = 0;
        for (unsigned int v = 1; v < velocity.size(); ++v)
          if (velocity[v].norm() > velocity[fastest_vertex].norm())
            fastest_vertex = v;
        step_csv << step << ',' << std::setprecision(10) << time << ',' << dt
                 << ',' << std::setprecision(6)
                 << velocity[fastest_vertex].norm();
        unsigned int rest = fastest_vertex;
        for (unsigned int d = 0; d < dim; ++d)
          {
            const unsigned int n = tank.n_cells(d) + 1;
            step_csv << ','
                     << tank.box().lower_bound(d) +
                          (rest % n) * tank.cell_size(d);
            rest /= n;
          }
        step_csv << ',' << newton_correction << ',' << step_courant << ','
                 << fragments << ',' << detached << '\n';
      }
    if (!std::isfinite(current) || flow->has_non_finite())
      write_step_log();
    AssertThrow(std::isfinite(current) && !flow->has_non_finite(),
                ExcMessage(
                  "The flow solver diverged at t = " + number_to_string(time) +
                  " s (non-finite velocity)."));
    stats.max_velocity = std::max(stats.max_velocity, current);
    show_progress(step, time, dt);

    if (time >= next_report * (1 - 1e-12) || time >= end_time)
      {
        pcout << "  t = " << std::fixed << std::setprecision(4) << time
              << " s, step " << step << ", max |V| " << std::scientific
              << std::setprecision(3) << current << " m/s, volume error "
              << std::setprecision(1) << stats.max_volume_error
              << std::defaultfloat;
        if (rejected_steps > 0)
          pcout << ", " << rejected_steps << " steps rejected";
        pcout << std::endl;
        next_report += 0.1 * end_time;
        // The record so far, so that a long run stopped from outside keeps
        // it (summary.json is written only at the end).
        if (time < end_time * (1 - 1e-12))
          {
            write_records();
            return true;
          }
      }
    return false;
  }



  template <int dim>
  void
  RunRecorder<dim>::write_records() const
  {
    if (!probes.empty())
      writer.write_text_file("probes.csv", probe_csv.str());
    write_step_log();
  }



  template <int dim>
  void
  RunRecorder<dim>::write_step_log() const
  {
    if (parameters.time.step_log)
      writer.write_text_file("steps.csv", step_csv.str());
  }



  template <int dim>
  void
  RunRecorder<dim>::show_progress(const unsigned int step,
                                  const double       time,
                                  const double       time_step)
  {
    if (!live_progress || progress_clock.wall_time() - last_progress < 0.5)
      return;
    last_progress    = progress_clock.wall_time();
    const double eta = time > 0 ? last_progress * (end_time - time) / time : 0;
    std::ostringstream line;
    line << "\r  ";
    if (parameters.flow.excitation_amplitude > 0)
      line << "f = " << std::fixed << std::setprecision(4)
           << parameters.flow.excitation_frequency << " Hz, ";
    line << "step " << step << ", t = " << std::fixed << std::setprecision(4)
         << time << " / " << end_time << " s, dt = " << std::scientific
         << std::setprecision(2) << time_step << " s, ETA "
         << static_cast<unsigned int>(eta) / 60 << " min "
         << static_cast<unsigned int>(eta) % 60 << " s    ";
    std::cerr << line.str() << std::flush;
  }



  template <int dim>
  void
  RunRecorder<dim>::clear_progress_line() const
  {
    if (live_progress)
      std::cerr << '\r' << std::string(79, ' ') << '\r' << std::flush;
  }



  template <int dim>
  void
  RunRecorder<dim>::report(const double final_velocity,
                           const double time,
                           JsonObject  &results) const
  {
    pcout << "max_velocity = " << std::scientific << std::setprecision(3)
          << final_velocity << " m/s at the end, " << stats.max_velocity
          << " m/s over the run" << std::endl
          << "volume_error_rel = " << std::setprecision(2)
          << stats.max_volume_error << " (conserved to 1e-12: "
          << (stats.max_volume_error <= 1e-12 ? "yes" : "no") << ")"
          << std::endl
          << "f_min = " << stats.f_min << ", f_max = " << stats.f_max
          << std::defaultfloat << std::endl;
    if (interface && time > 0)
      pcout << "liquid_fragments = " << std::fixed << std::setprecision(2)
            << stats.fragments_integral / time << " on average, "
            << static_cast<unsigned int>(stats.max_fragments)
            << " at most; detached_volume_rel = " << std::scientific
            << std::setprecision(2) << stats.detached_integral / time
            << " on average, " << stats.max_detached << " at most"
            << std::defaultfloat << std::endl;
    if (linear_reference || capillary_reference)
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
              << (linear_reference ? linear_reference->first_mode() :
                                     capillary_reference->inviscid_frequency())
              << " rad/s)" << std::endl;
        results.set(key, error).set("reference_max_m", reference_peak);
      }
    results.set("max_velocity", final_velocity)
      .set("max_velocity_over_run", stats.max_velocity)
      .set("volume_error_rel", stats.max_volume_error)
      .set("f_min", stats.f_min)
      .set("f_max", stats.f_max);
    if (interface && time > 0)
      results.set("liquid_fragments_mean", stats.fragments_integral / time)
        .set("liquid_fragments_max", stats.max_fragments)
        .set("detached_volume_rel_mean", stats.detached_integral / time)
        .set("detached_volume_rel_max", stats.max_detached);
    if (interface && !probes.empty())
      results.set("peak_elevation_m", stats.peak_elevation);
  }



  template <int dim>
  const typename RunRecorder<dim>::Statistics &
  RunRecorder<dim>::statistics() const
  {
    return stats;
  }



  template <int dim>
  void
  RunRecorder<dim>::save(Archive &archive) const
  {
    archive.put(next_report)
      .put(stats.max_volume_error)
      .put(stats.f_min)
      .put(stats.f_max)
      .put(stats.max_velocity)
      .put(stats.peak_elevation)
      .put(reference_error2)
      .put(reference_peak)
      .put(std::uint64_t(reference_samples))
      .put(stats.fragments_integral)
      .put(stats.detached_integral)
      .put(stats.max_fragments)
      .put(stats.max_detached)
      .put(stats.max_interface_courant)
      .put(probe_csv.str())
      .put(step_csv.str());
  }



  template <int dim>
  void
  RunRecorder<dim>::load(Archive     &archive,
                         const double time,
                         const bool   new_end_time)
  {
    next_report = archive.get_double();
    if (new_end_time)
      {
        // The progress reports of a run to this end time (every tenth of
        // it, one per step at most).
        const double every = 0.1 * end_time;
        next_report = every * (std::floor(time / every * (1 + 1e-12)) + 1);
      }
    stats.max_volume_error      = archive.get_double();
    stats.f_min                 = archive.get_double();
    stats.f_max                 = archive.get_double();
    stats.max_velocity          = archive.get_double();
    stats.peak_elevation        = archive.get_double();
    reference_error2            = archive.get_double();
    reference_peak              = archive.get_double();
    reference_samples           = archive.get_integer();
    stats.fragments_integral    = archive.get_double();
    stats.detached_integral     = archive.get_double();
    stats.max_fragments         = archive.get_double();
    stats.max_detached          = archive.get_double();
    stats.max_interface_courant = archive.get_double();
    probe_csv.str(std::string());
    probe_csv << archive.get_string();
    step_csv.str(std::string());
    step_csv << archive.get_string();
  }



  template class RunRecorder<2>;
  template class RunRecorder<3>;
} // namespace ferroslosh
