// The sloshing and harvester scenes of CoupledHarvester (Scene/Physics =
// flow[, interface[, surface tension]][, magnetics]): the set-up and the
// weakly coupled step of Fig. 2.10, on a mesh of the tank alone for the
// flow and the interface (doc/sloshing.md, doc/harvester.md). Checkpoints
// in sloshing_run_checkpoint.cc, the end of the run in
// sloshing_run_report.cc.

#include <ferroslosh/core/initial_fluid.h>
#include <ferroslosh/magnetic/magnetic_problem.h>
#include <ferroslosh/sloshing/capillary_wave.h>
#include <ferroslosh/sloshing/linear_sloshing.h>

#include "sloshing_run.h"

#include <deal.II/base/utilities.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <iomanip>
#include <unistd.h>

namespace ferroslosh
{
  namespace
  {
    /** The VOF face velocities from the Q1 vertex velocities: the mean of
     * the face's two vertices, its midpoint value, plus on a refined flow
     * mesh the excess of the face's mean over it
     * (SloshingProblem::face_velocity_excess()). */
    template <int dim>
    void
    transfer_velocity_to_interface(
      const TankBlock<dim>                           &tank,
      const std::vector<Tensor<1, dim>>              &vertex_velocity,
      const std::array<std::vector<double>, 2>       &excess,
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
      for (unsigned int d = 0; d < 2; ++d)
        for (unsigned int k = 0; k < excess[d].size(); ++k)
          faces.normal[d][k] += excess[d][k];
    }
  } // namespace



  template <int dim>
  void
  CoupledHarvester<dim>::run_sloshing_scene()
  {
    internal::SloshingRun<dim>(*this).run();
  }



  namespace internal
  {
    template <int dim>
    SloshingRun<dim>::SloshingRun(CoupledHarvester<dim> &harvester)
      : harvester(harvester)
      , parameters(harvester.parameters)
      , pcout(harvester.pcout)
      , timer(harvester.timer)
      , writer(harvester.writer)
      , tank(harvester.tank)
      , interface(harvester.interface)
      , sloshing(harvester.sloshing)
    {
    }



    template <int dim>
    SloshingRun<dim>::~SloshingRun() = default;



    template <int dim>
    void
    SloshingRun<dim>::run()
    {
      harvester.make_tank_mesh();
      setup_fluid();
      setup_probes();

      const auto &tp = parameters.time;
      h              = std::min(tank.cell_size(0), tank.cell_size(1));
      // The capillary time-step limit (Brackbill et al.).
      implicit_tension =
        capillarity &&
        parameters.flow.surface_tension_integration ==
          SloshingParameters::SurfaceTensionIntegration::semi_implicit;
      const auto &materials = parameters.materials;
      capillary_step =
        capillarity && materials.surface_tension > 0 && !implicit_tension ?
          std::sqrt((materials.ferrofluid_density + materials.gas_density) * h *
                    h * h / (4 * numbers::PI * materials.surface_tension)) :
          std::numeric_limits<double>::max();

      graphics  = parameters.output.write_graphics;
      rejecting = tp.step_rejection > 0;
      // Time/Step log: steps.csv, one line per step.
      if (tp.step_log)
        step_csv << "# per step: the step dt (s) ending at t (s), the largest "
                    "node speed after it (m/s) and its node, the last Newton "
                    "correction relative to the acceleration, the largest VOF "
                    "Courant number of its substeps, the liquid bodies but the "
                    "largest and their volume relative to the liquid's\n"
                 << "step,t,dt,max_speed," << (dim == 2 ? "x,y" : "x,y,z")
                 << ",newton_correction,interface_courant,fragments,"
                    "detached_volume_rel\n";
      extrapolate = parameters.flow.interface_velocity ==
                    SloshingParameters::InterfaceVelocity::extrapolated;
      track();
      record_probes(0.);
      if (graphics)
        harvester.write_interface_graphics(0, 0.);

      if (has_interface)
        face_velocities = interface->make_face_velocities();
      next_report = 0.1 * end_time;
      if (magnetic)
        {
          harvester.transfer_magnetic_force_to_fluid(initial,
                                                     force,
                                                     kelvin_potential);
          harvester.record_coil_flux(0., initial);
        }

      // A live progress line on a terminal (rank 0 of the whole run only, so
      // that the points of a parallel sweep do not write over each other).
      live_progress = isatty(fileno(stderr)) &&
                      Utilities::MPI::this_mpi_process(MPI_COMM_WORLD) == 0;
      progress_clock.restart();
      setup_fingerprint();
      resume();

      energy_stable =
        has_interface && parameters.flow.momentum_form ==
                           SloshingParameters::MomentumForm::energy_stable;

      while (time < end_time * (1 - 1e-12))
        {
          const double dt = choose_time_step();
          double       taken, newton_correction, step_courant;
          std::tie(taken, newton_correction, step_courant) = take_step(dt);
          record_step(taken, newton_correction, step_courant);

          if (graphics && tp.output_interval > 0 &&
              step % tp.output_interval == 0 && time < end_time)
            harvester.write_interface_graphics(step, time);
          if (tp.checkpoint_interval > 0 &&
              step % tp.checkpoint_interval == 0 &&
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
                  harvester.run_summary.stopped  = true;
                  harvester.run_summary.steps    = step;
                  harvester.run_summary.end_time = time;
                  return;
                }
            }
        }
      finish();
    }



    template <int dim>
    void
    SloshingRun<dim>::setup_fluid()
    {
      const auto &ip = parameters.interface;
      capillarity    = parameters.scene.has("surface tension");
      // Without the interface (Scene/Physics = flow) the tank is full of the
      // ferrofluid: one fluid, f = 1 everywhere.
      has_interface = parameters.scene.has("interface");
      interfacial_body_force =
        has_interface && parameters.flow.body_force_form ==
                           SloshingParameters::BodyForceForm::interface;
      // The harvester: the field on the whole domain and the coil EMF.
      magnetic = parameters.scene.has("magnetics");
      one_way = parameters.scene.coupling == SceneParameters::Coupling::one_way;

      initial.assign(tank.n_cells(), 1.);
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
      initial_volume =
        has_interface ? interface->volume() : tank.box().volume();

      // A harvester run lasts the settling time plus N2 excitation cycles;
      // its EMF RMS is taken over cycles N1 to N2 (2.19), and the steps land
      // on both ends.
      end_time = parameters.time.end_time;
      if (magnetic)
        {
          const auto window = parameters.flow.rms_time_window();
          end_time          = window.second;
          if (window.first > 0)
            landing_times.push_back(window.first);
          harvester.setup_coupled_field(initial, window.first, end_time);
        }
      landing_times.push_back(end_time);

      sloshing =
        std::make_unique<SloshingProblem<dim>>(harvester.mpi_communicator,
                                               harvester.tank_triangulation,
                                               tank,
                                               parameters.materials,
                                               parameters.flow);
      {
        TimerOutput::Scope scope(timer, "flow: setup");
        sloshing->setup_dofs();
      }
      // The linear solver only where it is not the default: the solves
      // are converged either way.
      const std::string solver =
        parameters.flow.linear_solver ==
            SloshingParameters::LinearSolver::gmres ?
          std::string() :
          ", " + option_name(parameters.flow.linear_solver) + " solves (" +
            option_name(parameters.flow.direct_solver) + ")";
      pcout << "Flow: Q1-Q1 SUPG/PSPG/LSIC, " << sloshing->n_dofs() << " DoFs"
            << solver << "; interface: " << option_name(ip.normal) << " normals"
            << (capillarity ?
                  ", surface tension with " + option_name(ip.curvature) :
                  std::string())
            << std::endl
            << "Initial fluid: "
            << option_name(parameters.geometry.initial_fluid) << ", volume "
            << std::scientific << std::setprecision(8) << initial_volume
            << " m^2" << std::defaultfloat << std::endl;
      if (parameters.flow.settling_time > 0)
        pcout << "Settling: at rest until t = " << parameters.flow.settling_time
              << " s, then the shaker starts" << std::endl;
    }



    template <int dim>
    void
    SloshingRun<dim>::setup_probes()
    {
      const auto &materials = parameters.materials;
      // Probes: the free-surface elevation from the column sums of f.
      probes          = parameters.flow.probe_positions();
      const double x0 = tank.box().lower_bound(0);
      for (const double x : probes)
        columns.push_back(std::min<unsigned int>(
          static_cast<unsigned int>((x - x0) / tank.cell_size(0)),
          tank.n_cells(0) - 1));
      probe_csv << "# free-surface elevation (m, from the tank floor) at the "
                   "probe x positions (m), from the column sums of f\nt";
      for (const double x : probes)
        probe_csv << ",x=" << x;
      // The reference solution at the first probe's column, as the
      // elevation above the mean level averaged over the column.
      const auto reference = parameters.flow.reference_solution;
      if (reference == SloshingParameters::ReferenceSolution::linear_sloshing)
        {
          linear_reference = std::make_unique<LinearSloshing>(
            parameters.geometry.tank_length,
            parameters.geometry.fill_depth,
            parameters.flow.excitation_amplitude,
            parameters.flow.excitation_frequency,
            parameters.flow.gravity,
            columns[0] * tank.cell_size(0),
            tank.cell_size(0));
          mean_level = parameters.geometry.fill_depth;
        }
      else if (reference ==
               SloshingParameters::ReferenceSolution::capillary_wave)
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
      has_reference = linear_reference || capillary_reference;
      if (has_reference)
        probe_csv << ",reference (first probe)";
      probe_csv << '\n' << std::scientific << std::setprecision(10);
      // The largest elevation of any column above (or below) the mean level.
      mean_height = initial_volume / tank.box().side_length(0);
    }



    template <int dim>
    void
    SloshingRun<dim>::setup_fingerprint()
    {
      // The checkpoint: what the steps so far leave behind. The mesh, the
      // initial state and the field's first assembly are rebuilt from the
      // scene as above; the fingerprint refuses a checkpoint of another.
      const auto        &tp = parameters.time;
      std::ostringstream print;
      print << std::setprecision(17) << "cells " << tank.n_cells()
            << ", flow DoFs " << sloshing->n_dofs() << ", field DoFs "
            << (magnetic ? harvester.magnetics->get_dof_handler().n_dofs() : 0)
            << ", physics " << join(parameters.scene.physics, "+")
            << ", coupling " << option_name(parameters.scene.coupling)
            << ", end time " << end_time << ", frequency "
            << parameters.flow.excitation_frequency << ", amplitude "
            << parameters.flow.excitation_amplitude << ", Courant "
            << tp.courant_number << " (" << option_name(tp.courant_velocity)
            << "), interface velocity "
            << option_name(parameters.flow.interface_velocity);
      if (implicit_tension)
        print << ", semi-implicit surface tension";
      if (tp.interface_subcycles > 1)
        print << ", interface subcycles " << tp.interface_subcycles;
      if (tp.step_log)
        print << ", step log";
      if (magnetic && parameters.flow.kelvin_force_form ==
                        SloshingParameters::KelvinForceForm::interface)
        print << ", Kelvin force interface";
      if (parameters.flow.settling_time > 0)
        print << ", settling time " << parameters.flow.settling_time;
      // A nonlinear law's checkpoint holds its chi_1 as well.
      nonlinear_field = magnetic && !one_way &&
                        parameters.magnetics.magnetization_law !=
                          MagneticParameters::MagnetizationLaw::linear;
      if (magnetic && parameters.magnetics.magnetization_law !=
                        MagneticParameters::MagnetizationLaw::linear)
        print << ", magnetization law "
              << option_name(parameters.magnetics.magnetization_law);
      // With adjoint-corrected fluxes the checkpoint holds the adjoints too.
      flux_adjoints = magnetic && !one_way &&
                      parameters.magnetics.adjoint_refresh_interval > 0;
      if (flux_adjoints)
        print << ", adjoint refresh interval "
              << parameters.magnetics.adjoint_refresh_interval;
      // With extrapolated re-solves it holds the field before the last too.
      extrapolated_field = magnetic && !one_way && !nonlinear_field &&
                           parameters.magnetics.extrapolated_start;
      if (extrapolated_field)
        print << ", extrapolated field start";
      fingerprint = print.str();
    }



    template <int dim>
    double
    SloshingRun<dim>::fastest(const double w) const
    {
      double result = 0;
      for (unsigned int v = 0; v < vertex_velocity.size(); ++v)
        if (counted_vertex.empty() || counted_vertex[v])
          result =
            std::max(result,
                     (w == 0 ? vertex_velocity[v] :
                               vertex_velocity[v] + w * (vertex_velocity[v] -
                                                         previous_velocity[v]))
                       .norm());
      return result;
    }



    template <int dim>
    std::vector<Tensor<1, dim>>
    SloshingRun<dim>::extrapolated_velocity(const double s) const
    {
      auto         velocity = vertex_velocity;
      const double weight   = s / previous_step;
      for (unsigned int v = 0; v < velocity.size(); ++v)
        velocity[v] += weight * (vertex_velocity[v] - previous_velocity[v]);
      return velocity;
    }



    template <int dim>
    double
    SloshingRun<dim>::choose_time_step()
    {
      const auto &tp  = parameters.time;
      vertex_velocity = sloshing->vertex_velocities();
      if (has_interface)
        face_excess = sloshing->face_velocity_excess(vertex_velocity);
      // Time/Courant velocity = near fluid: the vertices of the cells
      // near the liquid only.
      near_fluid.clear();
      counted_vertex.clear();
      if (has_interface &&
          tp.courant_velocity == TimeParameters::CourantVelocity::near_fluid)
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
      const double speed = fastest(0);
      while (landing_times[next_landing] - time <= 1e-12 * end_time)
        ++next_landing;
      const double landing = landing_times[next_landing];
      double       dt =
        std::min({tp.maximum_time_step, landing - time, capillary_step});
      // Time/Interface subcycles: the flow steps n times the VOF's step.
      subcycles = has_interface ? tp.interface_subcycles : 1;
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
        ExcMessage("The flow solver diverged at t = " + number_to_string(time) +
                   " s: max |V| = " + number_to_string(speed) +
                   " m/s makes the time step " + number_to_string(dt) + " s. " +
                   (parameters.flow.time_integration ==
                          SloshingParameters::TimeIntegration::theta &&
                        parameters.flow.integration_parameter < 0.55 ?
                      "<Flow/Time integration = generalized "
                      "alpha> damps the modes the trapezoidal "
                      "rule leaves undamped and stays second "
                      "order." :
                      "A smaller <Time/Courant number> or "
                      "<Time/Maximum time step>, or a finer "
                      "mesh, may carry it through.")));
      return dt;
    }



    template <int dim>
    std::pair<double, double>
    SloshingRun<dim>::attempt(const double dt)
    {
      const auto &materials = parameters.materials;
      // The energy-stable momentum form takes d rho/dt between the
      // interfaces before and after the advection.
      if (energy_stable)
        {
          if (interfacial_body_force && last_heaviside.empty())
            last_heaviside = interface->nodal_heaviside();
          sloshing->set_previous_interface(last_heaviside,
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
                                                    face_excess,
                                                    face_velocities);
              else if (k == 0)
                transfer_velocity_to_interface<dim>(tank,
                                                    vertex_velocity,
                                                    face_excess,
                                                    face_velocities);
              if (k == 0 || (extrapolate && previous_step > 0))
                interface->make_divergence_free(face_velocities);
              const double courant =
                interface->courant_number(face_velocities,
                                          substep,
                                          near_fluid.empty() ? nullptr :
                                                               &near_fluid);
              step_courant = std::max(step_courant, courant);
              // A substep above 1 fails the step: rejected (take_step()),
              // or the end of the run.
              if (courant > 1 && rejecting)
                return std::make_pair(std::numeric_limits<double>::infinity(),
                                      step_courant);
              AssertThrow(courant <= 1.,
                          ExcMessage(
                            "The VOF Courant number exceeds 1 at t = " +
                            number_to_string(time) + " s."));
              max_interface_courant = std::max(max_interface_courant, courant);
              interface->advance(face_velocities, substep);
            }
        }
      // Fig. 2.10: the field of the new interface, its flux and its
      // Kelvin force for the flow.
      if (magnetic)
        {
          const auto &f = interface->get_volume_fractions();
          harvester.transfer_volume_fraction_to_field(f);
          harvester.record_coil_flux(time + dt, f);
          harvester.transfer_magnetic_force_to_fluid(f,
                                                     force,
                                                     kelvin_potential);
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
              sloshing->set_tension_velocity(extrapolate && previous_step > 0 ?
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
                            has_interface ? interface->get_volume_fractions() :
                                            initial,
                            force);
      }
      return std::make_pair(newton_correction, step_courant);
    }



    template <int dim>
    std::tuple<double, double, double>
    SloshingRun<dim>::take_step(double dt)
    {
      const auto &tp = parameters.time;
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
            samples_before = harvester.coil_emf->n_samples();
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
            harvester.coil_emf->truncate(samples_before);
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
              std::clamp(std::sqrt(0.7 * tp.step_rejection / newton_correction),
                         0.5,
                         1.25) :
              1.25;
          step_cap = factor * dt > tp.maximum_time_step ?
                       std::numeric_limits<double>::max() :
                       factor * dt;
        }
      return {dt, newton_correction, step_courant};
    }



    template <int dim>
    void
    SloshingRun<dim>::record_step(const double dt,
                                  const double newton_correction,
                                  const double step_courant)
    {
      const auto &tp = parameters.time;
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
                harvester.write_coil_records();
              write_step_log();
            }
        }
    }



    template <int dim>
    double
    SloshingRun<dim>::reference_elevation(const double time) const
    {
      return linear_reference ?
               linear_reference->elevation(time) :
               capillary_reference->amplitude(time) * column_factor;
    }



    template <int dim>
    void
    SloshingRun<dim>::record_probes(const double time)
    {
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
    }



    template <int dim>
    void
    SloshingRun<dim>::track()
    {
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
    }



    template <int dim>
    void
    SloshingRun<dim>::show_progress(const double time_step)
    {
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
    }



    template <int dim>
    void
    SloshingRun<dim>::write_step_log()
    {
      if (parameters.time.step_log)
        writer.write_text_file("steps.csv", step_csv.str());
    }



    template class SloshingRun<2>;
    template class SloshingRun<3>;
  } // namespace internal



  template void
  CoupledHarvester<2>::run_sloshing_scene();
  template void
  CoupledHarvester<3>::run_sloshing_scene();
} // namespace ferroslosh
