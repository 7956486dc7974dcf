// The sloshing scene of CoupledHarvester (Scene/Physics = flow, interface
// [, surface tension]): the weakly coupled step of Fig. 2.10 without the
// magnetic part, on a mesh of the tank alone (doc/sloshing.md).

#include <ferroslosh/core/checkpoint.h>
#include <ferroslosh/core/initial_fluid.h>
#include <ferroslosh/coupling/coupled_harvester.h>
#include <ferroslosh/interface/interface_tracker.h>
#include <ferroslosh/magnetic/magnetic_problem.h>
#include <ferroslosh/sloshing/capillary_wave.h>
#include <ferroslosh/sloshing/linear_sloshing.h>
#include <ferroslosh/sloshing/sloshing_problem.h>

#include <deal.II/base/function_parser.h>
#include <deal.II/base/timer.h>
#include <deal.II/base/utilities.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <iomanip>
#include <sstream>
#include <tuple>
#include <unistd.h>

namespace ferroslosh
{
  namespace
  {
    /** The VOF face velocities from the Q1 vertex velocities: the mean of
     * the face's two vertices, its midpoint value. */
    template <int dim>
    void
    transfer_velocity_to_interface(
      const TankBlock<dim>                           &tank,
      const std::vector<Tensor<1, dim>>              &vertex_velocity,
      typename InterfaceTracker<dim>::FaceVelocities &faces)
    {
      const unsigned int nx = tank.n_cells(0), ny = tank.n_cells(1);
      const auto vertex = [&](const unsigned int i, const unsigned int j) {
        return vertex_velocity[i + (nx + 1) * j];
      };
      for (unsigned int j = 0; j < ny; ++j)
        for (unsigned int i = 0; i <= nx; ++i)
          faces.normal[0][i + (nx + 1) * j] =
            0.5 * (vertex(i, j)[0] + vertex(i, j + 1)[0]);
      for (unsigned int j = 0; j <= ny; ++j)
        for (unsigned int i = 0; i < nx; ++i)
          faces.normal[1][i + nx * j] =
            0.5 * (vertex(i, j)[1] + vertex(i + 1, j)[1]);
    }
  } // namespace



  template <int dim>
  void
  CoupledHarvester<dim>::run_sloshing_scene()
  {
    make_tank_mesh();
    const auto &ip          = parameters.interface;
    const auto &tp          = parameters.time;
    const auto &materials   = parameters.materials;
    const bool  capillarity = parameters.scene.has("surface tension");
    // Without the interface (Scene/Physics = flow) the tank is full of the
    // ferrofluid: one fluid, f = 1 everywhere.
    const bool has_interface = parameters.scene.has("interface");
    const bool interfacial_body_force =
      has_interface && parameters.flow.body_force_form == "interface";
    // The harvester: the field on the whole domain and the coil EMF.
    const bool magnetic = parameters.scene.has("magnetics");

    std::vector<double> initial(tank.n_cells(), 1.);
    if (has_interface)
      {
        TimerOutput::Scope scope(timer, "initial fluid");
        initial   = initial_volume_fractions(tank, parameters.geometry);
        interface = std::make_unique<InterfaceTracker<dim>>(tank,
                                                            ip.normal,
                                                            ip.curvature);
        interface->set_periodic_x(parameters.flow.periodic_x());
        interface->set_heaviside_method(ip.heaviside);
        interface->set_volume_fractions(initial);
      }
    Tensor<1, dim> reference_position;
    if (interfacial_body_force)
      {
        unsigned int n = 0;
        for (unsigned int c = 0; c < tank.n_cells(); ++c)
          {
            const double f = interface->get_volume_fractions()[c];
            if (f > 0 && f < 1)
              {
                const auto x = interface->segment_centre(c);
                reference_position[0] += x[0];
                reference_position[1] += x[1];
                ++n;
              }
          }
        if (n > 0)
          reference_position /= n;
      }
    const double initial_volume =
      has_interface ? interface->volume() : tank.box().volume();

    // A harvester run lasts the settling time plus N2 excitation cycles;
    // its EMF RMS is taken over cycles N1 to N2 (2.19), and the steps land
    // on both ends.
    double              end_time = tp.end_time;
    std::vector<double> landing_times;
    if (magnetic)
      {
        const auto window = parameters.flow.rms_time_window();
        end_time          = window.second;
        if (window.first > 0)
          landing_times.push_back(window.first);
        setup_coupled_field(initial, window.first, end_time);
      }
    landing_times.push_back(end_time);

    sloshing = std::make_unique<SloshingProblem<dim>>(mpi_communicator,
                                                      tank_triangulation,
                                                      tank,
                                                      materials,
                                                      parameters.flow);
    {
      TimerOutput::Scope scope(timer, "flow: setup");
      sloshing->setup_dofs();
    }
    pcout << "Flow: Q1-Q1 SUPG/PSPG/LSIC, " << sloshing->n_dofs()
          << " DoFs; interface: " << ip.normal << " normals"
          << (capillarity ? ", surface tension with " + ip.curvature :
                            std::string())
          << std::endl
          << "Initial fluid: " << parameters.geometry.initial_fluid
          << ", volume " << std::scientific << std::setprecision(8)
          << initial_volume << " m^2" << std::defaultfloat << std::endl;
    if (parameters.flow.settling_time > 0)
      pcout << "Settling: at rest until t = " << parameters.flow.settling_time
            << " s, then the shaker starts" << std::endl;

    // Probes: the free-surface elevation from the column sums of f.
    const std::vector<double> probes = parameters.flow.probe_positions();
    const double              x0     = tank.box().lower_bound(0);
    std::vector<unsigned int> columns;
    for (const double x : probes)
      columns.push_back(std::min<unsigned int>(static_cast<unsigned int>(
                                                 (x - x0) / tank.cell_size(0)),
                                               tank.n_cells(0) - 1));
    std::ostringstream probe_csv;
    probe_csv << "# free-surface elevation (m, from the tank floor) at the "
                 "probe x positions (m), from the column sums of f\nt";
    for (const double x : probes)
      probe_csv << ",x=" << x;
    // The reference solution at the first probe's column, as the
    // elevation above the mean level averaged over the column.
    const std::string &reference_name = parameters.flow.reference_solution;
    std::unique_ptr<LinearSloshing> linear_reference;
    std::unique_ptr<CapillaryWave>  capillary_reference;
    double                          mean_level = 0, column_factor = 1;
    if (reference_name == "linear sloshing")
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
    else if (reference_name == "capillary wave")
      {
        // A0 cos(k x), k = 2 pi / L: one wavelength across the periodic
        // tank. The mean level is the initial volume over L; A0 is read
        // from the initial column sum, divided by the column mean of
        // cos(k x), so the initialisation's own error is not counted.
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
    const auto reference_elevation = [&](const double time) {
      return linear_reference ?
               linear_reference->elevation(time) :
               capillary_reference->amplitude(time) * column_factor;
    };
    const bool has_reference = linear_reference || capillary_reference;
    if (has_reference)
      probe_csv << ",reference (first probe)";
    probe_csv << '\n' << std::scientific << std::setprecision(10);
    // The largest elevation of any column above (or below) the mean level.
    const double mean_height      = initial_volume / tank.box().side_length(0);
    double       peak_elevation   = 0;
    double       reference_error2 = 0, reference_peak = 0;
    unsigned int reference_samples = 0;
    const auto   record_probes     = [&](const double time) {
      if (probes.empty() || !has_interface)
        return;
      const auto &f = interface->get_volume_fractions();
      for (unsigned int i = 0; i < tank.n_cells(0); ++i)
        {
          double height = 0;
          for (unsigned int j = 0; j < tank.n_cells(1); ++j)
            height += f[i + tank.n_cells(0) * j] * tank.cell_size(1);
          peak_elevation =
            std::max(peak_elevation, std::abs(height - mean_height));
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
      if (has_reference)
        {
          const double exact = reference_elevation(time);
          probe_csv << ',' << mean_level + exact;
          reference_error2 += std::pow(first - mean_level - exact, 2);
          reference_peak = std::max(reference_peak, std::abs(exact));
          ++reference_samples;
        }
      probe_csv << '\n';
    };

    const double h = std::min(tank.cell_size(0), tank.cell_size(1));
    // The capillary time-step limit (Brackbill et al.).
    const bool implicit_tension =
      capillarity &&
      parameters.flow.surface_tension_integration == "semi-implicit";
    const double capillary_step =
      capillarity && materials.surface_tension > 0 && !implicit_tension ?
        std::sqrt((materials.ferrofluid_density + materials.gas_density) * h *
                  h * h / (4 * numbers::PI * materials.surface_tension)) :
        std::numeric_limits<double>::max();

    const bool   graphics = parameters.output.write_graphics;
    double       time = 0, max_volume_error = 0, f_min = 1, f_max = 0;
    double       max_velocity_run = 0;
    unsigned int step             = 0;
    // The liquid bodies but the largest (droplets, splashes) and their
    // volume relative to the liquid's: time integrals and maxima.
    double fragments_integral = 0, detached_integral = 0, max_fragments = 0,
           max_detached = 0;
    // The last step's vertex velocities and step, for the extrapolated
    // advection velocity (Flow/Interface velocity).
    std::vector<Tensor<1, dim>> previous_velocity;
    double                      previous_step = 0;
    // Steps the extrapolated speed of the last interface substep cut.
    std::uint64_t steps_cut_by_extrapolation = 0;
    // The largest VOF Courant number of any (sub)step.
    double max_interface_courant = 0;
    // Time/Step rejection: the steps undone, and the bound on the next
    // step after one (none: the largest double).
    std::uint64_t rejected_steps = 0;
    double        step_cap       = std::numeric_limits<double>::max();
    const bool    rejecting      = tp.step_rejection > 0;
    // Time/Step log: steps.csv, one line per step.
    std::ostringstream step_csv;
    if (tp.step_log)
      step_csv << "# per step: the step dt (s) ending at t (s), the largest "
                  "node speed after it (m/s) and its node, the last Newton "
                  "correction relative to the acceleration, the largest VOF "
                  "Courant number of its substeps, the liquid bodies but the "
                  "largest and their volume relative to the liquid's\n"
               << "step,t,dt,max_speed," << (dim == 2 ? "x,y" : "x,y,z")
               << ",newton_correction,interface_courant,fragments,"
                  "detached_volume_rel\n";
    const auto write_step_log = [&]() {
      if (tp.step_log)
        writer.write_text_file("steps.csv", step_csv.str());
    };
    const bool extrapolate =
      parameters.flow.interface_velocity == "extrapolated";
    const auto track = [&]() {
      if (!has_interface)
        {
          f_min = f_max = 1;
          return;
        }
      for (const double f : interface->get_volume_fractions())
        {
          f_min = std::min(f_min, f);
          f_max = std::max(f_max, f);
        }
      max_volume_error =
        std::max(max_volume_error,
                 std::abs(interface->volume() - initial_volume) /
                   initial_volume);
    };
    track();
    record_probes(0.);
    if (graphics)
      write_interface_graphics(0, 0.);

    auto                        faces       = has_interface ?
                                                interface->make_face_velocities() :
                                                typename InterfaceTracker<dim>::FaceVelocities();
    double                      next_report = 0.1 * end_time;
    std::vector<Tensor<1, dim>> force;
    // The interface form of the Kelvin force: phi_K per tank cell.
    std::vector<double> kelvin_potential;
    if (magnetic)
      {
        transfer_magnetic_force_to_fluid(initial, force, kelvin_potential);
        record_coil_flux(0., initial);
      }
    unsigned int next_landing = 0;

    // A live progress line on a terminal (rank 0 of the whole run only, so
    // that the points of a parallel sweep do not write over each other).
    const bool live_progress =
      isatty(fileno(stderr)) &&
      Utilities::MPI::this_mpi_process(MPI_COMM_WORLD) == 0;
    Timer      progress_clock;
    double     last_progress = -1;
    const auto show_progress = [&](const double time_step) {
      if (!live_progress || progress_clock.wall_time() - last_progress < 0.5)
        return;
      last_progress = progress_clock.wall_time();
      const double eta =
        time > 0 ? last_progress * (end_time - time) / time : 0;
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
    };
    // The checkpoint: what the steps so far leave behind. The mesh, the
    // initial state and the field's first assembly are rebuilt from the
    // scene as above; the fingerprint refuses a checkpoint of another.
    const bool         one_way = parameters.scene.coupling == "one-way";
    std::ostringstream fingerprint;
    fingerprint << std::setprecision(17) << "cells " << tank.n_cells()
                << ", flow DoFs " << sloshing->n_dofs() << ", field DoFs "
                << (magnetic ? magnetics->get_dof_handler().n_dofs() : 0)
                << ", physics " << join(parameters.scene.physics, "+")
                << ", coupling " << parameters.scene.coupling << ", end time "
                << end_time << ", frequency "
                << parameters.flow.excitation_frequency << ", amplitude "
                << parameters.flow.excitation_amplitude << ", Courant "
                << tp.courant_number << " (" << tp.courant_velocity
                << "), interface velocity "
                << parameters.flow.interface_velocity;
    if (implicit_tension)
      fingerprint << ", semi-implicit surface tension";
    if (tp.interface_subcycles > 1)
      fingerprint << ", interface subcycles " << tp.interface_subcycles;
    if (tp.step_log)
      fingerprint << ", step log";
    if (magnetic && parameters.flow.kelvin_force_form == "interface")
      fingerprint << ", Kelvin force interface";
    if (parameters.flow.settling_time > 0)
      fingerprint << ", settling time " << parameters.flow.settling_time;
    // A nonlinear law's checkpoint holds its chi_1 as well.
    const bool nonlinear_field =
      magnetic && !one_way &&
      parameters.magnetics.magnetization_law != "linear";
    if (magnetic && parameters.magnetics.magnetization_law != "linear")
      fingerprint << ", magnetization law "
                  << parameters.magnetics.magnetization_law;
    // With adjoint-corrected fluxes the checkpoint holds the adjoints too.
    const bool flux_adjoints =
      magnetic && !one_way && parameters.magnetics.adjoint_refresh_interval > 0;
    if (flux_adjoints)
      fingerprint << ", adjoint refresh interval "
                  << parameters.magnetics.adjoint_refresh_interval;
    const auto save_checkpoint = [&]() {
      TimerOutput::Scope scope(timer, "checkpoint");
      Archive            shared, local;
      shared.put(fingerprint.str())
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
      for (const auto &[t, file] : interface_records)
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
          std::vector<double> times = coil_emf->get_times(), linkages;
          for (const auto &l : coil_emf->get_linkages())
            linkages.insert(linkages.end(), l.begin(), l.end());
          shared.put(times)
            .put(linkages)
            .put(std::uint64_t(field_solves))
            .put(std::uint64_t(field_solve_iterations));
          if (!one_way)
            {
              const auto state = magnetics->get_state();
              shared.put(state.preconditioner_volume_fraction)
                .put(state.convergence_rate_after_build)
                .put(std::uint64_t(state.preconditioner_is_stale));
              if (nonlinear_field)
                shared.put(state.fluid_susceptibility)
                  .put(state.preconditioner_fluid_susceptibility)
                  .put(std::uint64_t(field_resolves))
                  .put(std::uint64_t(max_picard_iterations));
              local.put(state.solution);
              if (flux_adjoints)
                local.put(state.flux_adjoints);
            }
        }
      // Last, so that a checkpoint of an older version, which ends before
      // it, still resumes.
      shared.put(run_summary.wall_time_before_resume + wall_clock.wall_time());
      // After the wall time for the same reason: the adjoints' CG
      // iterations so far (since 2026-12-18).
      if (flux_adjoints)
        shared.put(std::uint64_t(magnetics->n_adjoint_iterations()));
      Checkpoint::write(mpi_communicator, writer.directory(), shared, local);
      // The records so far, so that a stopped run's files reach its
      // checkpoint (window_rms.py reads them).
      if (magnetic)
        write_coil_records();
      write_step_log();
    };
    {
      Archive shared, local;
      if (tp.resume &&
          Checkpoint::read(mpi_communicator, writer.directory(), shared, local))
        {
          const std::string found = shared.get_string();
          if (found != fingerprint.str())
            throw InputError(
              "The checkpoint in <" + writer.directory() +
              "/checkpoint> belongs to another scene (" + found +
              "; this one: " + fingerprint.str() +
              "). Remove it, or set <Checkpoint/Resume> = false.");
          time               = shared.get_double();
          step               = shared.get_integer();
          next_report        = shared.get_double();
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
          interface_records.clear();
          std::istringstream segment_records(shared.get_string());
          double             t;
          std::string        file;
          while (segment_records >> t >> file)
            interface_records.emplace_back(t, file);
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
              coil_emf            = std::make_unique<CoilEmf>(
                parameters.flow.rms_time_window().first,
                end_time);
              for (unsigned int k = 0; k < times.size(); ++k)
                coil_emf->add(times[k],
                              {{linkages[2 * k], linkages[2 * k + 1]}});
              field_solves           = shared.get_integer();
              field_solve_iterations = shared.get_integer();
              if (!one_way)
                {
                  typename MagneticProblem<dim>::State state;
                  state.preconditioner_volume_fraction = shared.get_vector();
                  state.convergence_rate_after_build   = shared.get_double();
                  state.preconditioner_is_stale = shared.get_integer() != 0;
                  if (nonlinear_field)
                    {
                      state.fluid_susceptibility = shared.get_vector();
                      state.preconditioner_fluid_susceptibility =
                        shared.get_vector();
                      field_resolves        = shared.get_integer();
                      max_picard_iterations = shared.get_integer();
                    }
                  state.solution = local.get_vector();
                  if (flux_adjoints)
                    state.flux_adjoints = local.get_vector();
                  TimerOutput::Scope scope(timer, "checkpoint");
                  magnetics->set_state(state,
                                       interface->get_volume_fractions());
                }
            }
          if (!shared.at_end())
            run_summary.wall_time_before_resume = shared.get_double();
          if (flux_adjoints && !shared.at_end())
            magnetics->continue_adjoint_iterations(shared.get_integer());
          run_summary.resumed_from_step = step;
          pcout << "Resumed from the checkpoint of step " << step
                << ", t = " << std::setprecision(8) << time << " s"
                << std::defaultfloat << std::endl;
        }
    }

    // The nodal H of the interface the last step left (the energy-stable
    // form's H before the next advection); empty at the start and after a
    // resume, when it is computed from f.
    std::vector<double> last_heaviside;
    const bool          energy_stable =
      has_interface && parameters.flow.momentum_form == "energy-stable";

    while (time < end_time * (1 - 1e-12))
      {
        const auto vertex_velocity = sloshing->vertex_velocities();
        // Time/Courant velocity = near fluid: the vertices of the cells
        // near the liquid only.
        std::vector<bool> near_fluid;
        std::vector<bool> counted_vertex;
        if (has_interface && tp.courant_velocity == "near fluid")
          {
            near_fluid            = interface->near_fluid_cells();
            const unsigned int nx = tank.n_cells(0);
            counted_vertex.assign(vertex_velocity.size(), false);
            for (unsigned int j = 0; j < tank.n_cells(1); ++j)
              for (unsigned int i = 0; i < nx; ++i)
                if (near_fluid[i + nx * j])
                  for (unsigned int b = j; b <= j + 1; ++b)
                    for (unsigned int a = i; a <= i + 1; ++a)
                      counted_vertex[a + (nx + 1) * b] = true;
          }
        // The largest |u_n + w (u_n - u_{n-1})| over the counted vertices
        // (w = 0: u_n alone, which the first step, without u_{n-1}, uses).
        const auto fastest = [&](const double w) {
          double result = 0;
          for (unsigned int v = 0; v < vertex_velocity.size(); ++v)
            if (counted_vertex.empty() || counted_vertex[v])
              result =
                std::max(result,
                         (w == 0 ?
                            vertex_velocity[v] :
                            vertex_velocity[v] +
                              w * (vertex_velocity[v] - previous_velocity[v]))
                           .norm());
          return result;
        };
        const double speed = fastest(0);
        while (landing_times[next_landing] - time <= 1e-12 * end_time)
          ++next_landing;
        const double landing = landing_times[next_landing];
        double       dt =
          std::min({tp.maximum_time_step, landing - time, capillary_step});
        // Time/Interface subcycles: the flow steps n times the VOF's step.
        const unsigned int subcycles =
          has_interface ? tp.interface_subcycles : 1;
        if (speed > 0)
          dt = std::min(dt, subcycles * tp.courant_number * h / speed);
        // With n > 1 substeps the last one advects with the velocity
        // extrapolated (n - 1/2) / n of the step ahead: a flow that
        // accelerates would exceed the Courant number there, so its speed
        // bounds the step too (the bound shrinks with the step; a few
        // passes reach it). n = 1 keeps the bound of u_n alone.
        if (subcycles > 1 && extrapolate && previous_step > 0)
          for (unsigned int pass = 0; pass < 4; ++pass)
            {
              const double late =
                fastest((subcycles - 0.5) / subcycles * dt / previous_step);
              if (late * dt <= subcycles * tp.courant_number * h)
                break;
              if (pass == 0)
                ++steps_cut_by_extrapolation;
              dt = subcycles * tp.courant_number * h / late;
            }
        dt = std::min(dt, step_cap);
        // Land in one step, or in two equal ones when one step would leave
        // a sliver: a step much shorter than the one before makes the
        // next step's extrapolated velocity, u_n + s (u_n - u_{n-1}) /
        // dt_{n-1}, amplify the flow solve's error in u_n - u_{n-1} by
        // s / dt_{n-1} (a 5.6e-6 s sliver before cycle 3 put the VOF
        // Courant number above 1 at 20^2, doc/harvester.md).
        if (landing - (time + dt) < 1e-12 * end_time)
          dt = landing - time;
        else if (landing - time < 2 * dt)
          dt = 0.5 * (landing - time);
        // A flow that blows up shows first as a time step that collapses.
        if (!(dt > 1e-9 * tp.maximum_time_step))
          write_step_log();
        AssertThrow(
          dt > 1e-9 * tp.maximum_time_step,
          ExcMessage(
            "The flow solver diverged at t = " + number_to_string(time) +
            " s: max |V| = " + number_to_string(speed) +
            " m/s makes the time step " + number_to_string(dt) + " s. " +
            (parameters.flow.time_integration == "theta" &&
                 parameters.flow.integration_parameter < 0.55 ?
               "<Flow/Time integration = generalized "
               "alpha> damps the modes the trapezoidal "
               "rule leaves undamped and stays second "
               "order." :
               "A smaller <Time/Courant number> or "
               "<Time/Maximum time step>, or a finer "
               "mesh, may carry it through.")));

        // u_n + s (u_n - u_{n-1}) / dt_{n-1}: the velocity extrapolated to
        // t_n + s.
        const auto extrapolated_velocity = [&](const double s) {
          auto         velocity = vertex_velocity;
          const double weight   = s / previous_step;
          for (unsigned int v = 0; v < velocity.size(); ++v)
            velocity[v] += weight * (vertex_velocity[v] - previous_velocity[v]);
          return velocity;
        };

        // One attempt at the step from t to t + dt: the interface, the
        // field and its force, the flow. It returns the last Newton
        // correction and the step's largest VOF Courant number.
        const auto attempt = [&](const double dt) {
          // The energy-stable momentum form takes d rho/dt between the
          // interfaces before and after the advection.
          if (energy_stable)
            {
              if (interfacial_body_force && last_heaviside.empty())
                last_heaviside = interface->nodal_heaviside();
              sloshing->set_previous_interface(
                last_heaviside,
                interface->get_volume_fractions());
            }

          // Fig. 2.10: the interface moves with the last velocity, then the
          // surface tension of the new interface, then the flow. With the
          // last velocity alone the explicit kinematic update feeds energy
          // into the surface waves (growth dt omega^2 / 4 per unit time,
          // 0.06 1/s for the harvester tank at dt = 2e-3 s); extrapolated to
          // the step's midpoint, u_n + dt/2 (u_n - u_{n-1}) / dt_{n-1}, it
          // is second order and the growth drops to dt^3 terms.
          double step_courant = 0;
          if (has_interface)
            {
              TimerOutput::Scope scope(timer, "interface: advection");
              // Substep k spans [t + k dt / n, t + (k + 1) dt / n]; the
              // extrapolated velocity is taken at its midpoint.
              const double substep = dt / subcycles;
              for (unsigned int k = 0; k < subcycles; ++k)
                {
                  if (extrapolate && previous_step > 0)
                    transfer_velocity_to_interface<dim>(tank,
                                                        extrapolated_velocity(
                                                          (k + 0.5) * substep),
                                                        faces);
                  else if (k == 0)
                    transfer_velocity_to_interface<dim>(tank,
                                                        vertex_velocity,
                                                        faces);
                  if (k == 0 || (extrapolate && previous_step > 0))
                    interface->make_divergence_free(faces);
                  const double courant =
                    interface->courant_number(faces,
                                              substep,
                                              near_fluid.empty() ? nullptr :
                                                                   &near_fluid);
                  step_courant = std::max(step_courant, courant);
                  // A substep above 1 fails the step: rejected (below),
                  // or the end of the run.
                  if (courant > 1 && rejecting)
                    return std::make_pair(
                      std::numeric_limits<double>::infinity(),
                      step_courant);
                  AssertThrow(courant <= 1.,
                              ExcMessage(
                                "The VOF Courant number exceeds 1 at t = " +
                                number_to_string(time) + " s."));
                  max_interface_courant =
                    std::max(max_interface_courant, courant);
                  interface->advance(faces, substep);
                }
            }
          // Fig. 2.10: the field of the new interface, its flux and its
          // Kelvin force for the flow.
          if (magnetic)
            {
              const auto &f = interface->get_volume_fractions();
              transfer_volume_fraction_to_field(f);
              record_coil_flux(time + dt, f);
              transfer_magnetic_force_to_fluid(f, force, kelvin_potential);
            }
          // The nodal H(f) of the new interface, for both interfacial forces.
          const std::vector<double> heaviside =
            interfacial_body_force || capillarity || !kelvin_potential.empty() ?
              interface->nodal_heaviside() :
              std::vector<double>();
          if (magnetic)
            sloshing->set_magnetic_potential(heaviside, kelvin_potential);
          if (energy_stable && interfacial_body_force)
            last_heaviside = heaviside;
          if (interfacial_body_force)
            {
              // Positions relative to the initial mean interface: the shift
              // only adds a multiple of H to the pressure, but it keeps the
              // interfacial coefficient at the size of the dynamic pressure.
              auto positions = interface->force_positions();
              for (auto &x : positions)
                x -= reference_position;
              sloshing->set_interface_positions(heaviside, positions);
            }
          if (capillarity)
            {
              TimerOutput::Scope scope(timer, "interface: curvature");
              interface->compute_curvature();
              sloshing->set_surface_tension(heaviside,
                                            interface->force_curvature(),
                                            materials.surface_tension);
              if (implicit_tension)
                {
                  // The velocity the interface moved with over the step (the
                  // mean over its substeps).
                  sloshing->set_tension_velocity(
                    extrapolate && previous_step > 0 ?
                      extrapolated_velocity(0.5 * dt) :
                      vertex_velocity);
                }
            }
          double newton_correction = 0;
          {
            TimerOutput::Scope scope(timer, "flow: step");
            newton_correction =
              sloshing->advance(time,
                                dt,
                                has_interface ?
                                  interface->get_volume_fractions() :
                                  initial,
                                force);
          }
          return std::make_pair(newton_correction, step_courant);
        };

        // Time/Step rejection: a step the flow does not carry (its last
        // Newton correction about as large as the acceleration, or a
        // non-finite flow) is undone and retried with half its size.
        // It is what a breaking crest's gas jet does to a step near the
        // Courant limit (doc/harvester.md, "Rejected steps").
        typename SloshingProblem<dim>::StepSnapshot flow_before;
        std::vector<double>                         fraction_before;
        std::vector<double>                         heaviside_before;
        unsigned int advances_before = 0, samples_before = 0;
        if (rejecting)
          {
            flow_before      = sloshing->snapshot();
            heaviside_before = last_heaviside;
            if (has_interface)
              {
                fraction_before = interface->get_volume_fractions();
                advances_before = interface->n_advances();
              }
            if (magnetic)
              samples_before = coil_emf->n_samples();
          }
        double newton_correction = 0, step_courant = 0;
        std::tie(newton_correction, step_courant) = attempt(dt);
        unsigned int retries                      = 0;
        while (rejecting && !(newton_correction <= tp.step_rejection &&
                              !sloshing->has_non_finite()))
          {
            if (retries == 16)
              write_step_log();
            AssertThrow(
              retries < 16,
              ExcMessage(
                "The flow solver diverged at t = " + number_to_string(time) +
                " s: the step was halved 16 times to " + number_to_string(dt) +
                " s and " +
                (std::isinf(newton_correction) ?
                   std::string("its VOF Courant number still exceeds 1") :
                   "its last Newton correction is still " +
                     number_to_string(newton_correction) +
                     " of the acceleration") +
                " (<Time/Step rejection> = " +
                number_to_string(tp.step_rejection) + ")."));
            sloshing->restore(flow_before);
            last_heaviside = heaviside_before;
            if (has_interface)
              {
                interface->set_volume_fractions(fraction_before);
                interface->set_n_advances(advances_before);
              }
            if (magnetic)
              coil_emf->truncate(samples_before);
            dt *= 0.5;
            ++retries;
            ++rejected_steps;
            std::tie(newton_correction, step_courant) = attempt(dt);
          }
        // From the first rejected step on, the next step is at most
        // dt (0.7 threshold / correction)^(1/2), within [0.5, 1.25] dt: it
        // steers the steps below the threshold instead of running into it
        // (the correction grows about as dt^2 where it matters). Once the
        // bound passes the maximum step, no bound again.
        if (retries > 0 || step_cap < std::numeric_limits<double>::max())
          {
            const double factor =
              newton_correction > 0 ?
                std::clamp(std::sqrt(0.7 * tp.step_rejection /
                                     newton_correction),
                           0.5,
                           1.25) :
                1.25;
            step_cap = factor * dt > tp.maximum_time_step ?
                         std::numeric_limits<double>::max() :
                         factor * dt;
          }
        time += dt;
        ++step;
        previous_velocity = vertex_velocity;
        previous_step     = dt;
        track();
        record_probes(time);
        double fragments = 0, detached = 0;
        if (has_interface)
          {
            const auto bodies = interface->liquid_bodies();
            fragments         = bodies.n_bodies > 0 ? bodies.n_bodies - 1. : 0.;
            detached          = bodies.detached_volume / initial_volume;
            fragments_integral += dt * fragments;
            detached_integral += dt * detached;
            max_fragments = std::max(max_fragments, fragments);
            max_detached  = std::max(max_detached, detached);
          }
        const double current = sloshing->max_velocity();
        if (tp.step_log)
          {
            // The fastest vertex (lexicographic numbering, x fastest).
            const auto   velocity       = sloshing->vertex_velocities();
            unsigned int fastest_vertex = 0;
            for (unsigned int v = 1; v < velocity.size(); ++v)
              if (velocity[v].norm() > velocity[fastest_vertex].norm())
                fastest_vertex = v;
            step_csv << step << ',' << std::setprecision(10) << time << ','
                     << dt << ',' << std::setprecision(6)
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
        if (!std::isfinite(current) || sloshing->has_non_finite())
          write_step_log();
        AssertThrow(std::isfinite(current) && !sloshing->has_non_finite(),
                    ExcMessage("The flow solver diverged at t = " +
                               number_to_string(time) +
                               " s (non-finite velocity)."));
        max_velocity_run = std::max(max_velocity_run, current);
        show_progress(dt);

        if (time >= next_report * (1 - 1e-12) || time >= end_time)
          {
            pcout << "  t = " << std::fixed << std::setprecision(4) << time
                  << " s, step " << step << ", max |V| " << std::scientific
                  << std::setprecision(3) << current << " m/s, volume error "
                  << std::setprecision(1) << max_volume_error
                  << std::defaultfloat;
            if (rejected_steps > 0)
              pcout << ", " << rejected_steps << " steps rejected";
            pcout << std::endl;
            next_report += 0.1 * end_time;
            // The record so far, so that a long run stopped from outside
            // keeps it (summary.json is written only at the end).
            if (time < end_time * (1 - 1e-12))
              {
                if (!probes.empty())
                  writer.write_text_file("probes.csv", probe_csv.str());
                if (magnetic)
                  write_coil_records();
                write_step_log();
              }
          }
        if (graphics && tp.output_interval > 0 &&
            step % tp.output_interval == 0 && time < end_time)
          write_interface_graphics(step, time);
        if (tp.checkpoint_interval > 0 && step % tp.checkpoint_interval == 0 &&
            time < end_time * (1 - 1e-12))
          {
            save_checkpoint();
            if (step == tp.stop_after_step)
              {
                if (live_progress)
                  std::cerr << '\r' << std::string(79, ' ') << '\r'
                            << std::flush;
                pcout << "Stopped after the checkpoint of step " << step
                      << ", t = " << std::setprecision(8) << time
                      << " s (<Checkpoint/Stop after step>); run the scene "
                         "again to continue."
                      << std::defaultfloat << std::endl;
                run_summary.stopped  = true;
                run_summary.steps    = step;
                run_summary.end_time = time;
                return;
              }
          }
      }
    if (live_progress)
      std::cerr << '\r' << std::string(79, ' ') << '\r' << std::flush;
    if (graphics)
      write_interface_graphics(step, time);
    if (!probes.empty())
      writer.write_text_file("probes.csv", probe_csv.str());
    write_step_log();
    if (magnetic)
      finish_coil_emf();

    const double final_velocity = sloshing->max_velocity();
    pcout << "Steps: " << step;
    if (has_interface && tp.interface_subcycles > 1)
      pcout << " (" << tp.interface_subcycles << " interface substeps each, "
            << steps_cut_by_extrapolation
            << " shortened for the extrapolated velocity of the last; "
            << "largest VOF Courant number " << std::setprecision(4)
            << max_interface_courant << ")";
    pcout << ", end time " << std::setprecision(8) << time << " s" << std::endl;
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

    if (has_reference)
      {
        const double error =
          std::sqrt(reference_error2 / reference_samples) / reference_peak;
        const std::string key = linear_reference ? "elevation_error_rms_rel" :
                                                   "amplitude_error_rms_rel";
        pcout << key << " = " << std::scientific << std::setprecision(4)
              << error << " (first probe against " << reference_name << ", "
              << std::defaultfloat << std::setprecision(8)
              << (linear_reference ? "omega_1 = " : "omega_0 = ")
              << (linear_reference ? linear_reference->first_mode() :
                                     capillary_reference->inviscid_frequency())
              << " rad/s)" << std::endl;
        results.set(key, error).set("reference_max_m", reference_peak);
      }
    if (capillarity && !ip.exact_curvature.empty())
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
                                   ip.exact_curvature,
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
            const double exact = materials.surface_tension * kappa / n;
            pcout << "pressure_jump = " << std::setprecision(6) << jump
                  << " Pa, sigma kappa = " << exact << ", relative error "
                  << std::scientific << std::setprecision(3)
                  << (jump - exact) / exact << std::defaultfloat << std::endl;
            results.set("pressure_jump", jump)
              .set("pressure_jump_exact", exact)
              .set("pressure_jump_error_rel", (jump - exact) / exact);
          }
      }
    const auto &solver = sloshing->solver_statistics();
    // Iteration counts depend on round-off: reported with the timing.
    if (parameters.output.print_timing)
      pcout << "Linear solver (" << parameters.flow.linear_solver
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
    json.set("linear_solver", parameters.flow.linear_solver)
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
      .set("time_integration", parameters.flow.time_integration)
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
    run_summary.peak_elevation = peak_elevation;
    run_summary.steps          = step;
    run_summary.end_time       = time;
    run_summary.max_velocity   = max_velocity_run;
    run_summary.volume_error   = max_volume_error;
    run_summary.f_min          = f_min;
    run_summary.f_max          = f_max;
    if (run_summary.resumed_from_step > 0)
      results.set("resumed_from_step", run_summary.resumed_from_step)
        .set("wall_time_before_resume_s", run_summary.wall_time_before_resume);
    write_summary();
    pcout << "Wrote " << writer.directory() << "/summary.json" << std::endl;
    // The run is complete: its checkpoint would only resume a finished run.
    if (tp.checkpoint_interval > 0 || run_summary.resumed_from_step > 0)
      Checkpoint::remove(mpi_communicator, writer.directory());
    if (parameters.output.print_timing)
      {
        pcout << "Wall time: " << std::fixed << std::setprecision(2)
              << wall_clock.wall_time() << " s";
        if (run_summary.wall_time_before_resume > 0)
          pcout << " (" << run_summary.wall_time_before_resume
                << " s before the resume, "
                << run_summary.wall_time_before_resume + wall_clock.wall_time()
                << " s in all)";
        pcout << std::defaultfloat << std::endl;
      }
  }



  template void
  CoupledHarvester<2>::run_sloshing_scene();
  template void
  CoupledHarvester<3>::run_sloshing_scene();
} // namespace ferroslosh
