// The time loop of CoupledHarvester's sloshing and harvester scenes
// (Scene/Physics = flow[, interface[, surface tension]][, magnetics]): the
// set-up and the weakly coupled step of Fig. 2.10, on a mesh of the tank
// alone for the flow and the interface (doc/sloshing.md, doc/harvester.md).
// The step's length comes from the TimeStepController, what a step leaves
// is recorded by the RunRecorder; checkpoints in time_loop_checkpoint.cc,
// the end of the run in time_loop_report.cc.

#include <ferroslosh/core/initial_fluid.h>
#include <ferroslosh/coupling/coupled_harvester.h>
#include <ferroslosh/magnetic/magnetic_problem.h>
#include <ferroslosh/sloshing/sloshing_problem.h>

#include <deal.II/base/utilities.h>

#include <algorithm>
#include <cmath>
#include <iomanip>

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
  CoupledHarvester<dim>::run_time_loop()
  {
    make_flow_mesh();
    setup_time_loop();

    const auto &tp = parameters.time;
    recorder->track();
    recorder->record_probes(0.);
    const bool graphics = parameters.output.write_graphics;
    if (!model.flow)
      interface->compute_curvature();
    if (graphics)
      write_interface_graphics(0, 0.);
    if (model.interface)
      state.face_velocities = interface->make_face_velocities();
    if (model.magnetic)
      {
        transfer_magnetic_force_to_fluid(state.initial,
                                         state.force,
                                         state.kelvin_potential);
        record_coil_flux(0., state.initial);
      }
    resume();

    const double end_time = step_control->end_time();
    while (state.time < end_time * (1 - 1e-12))
      {
        AttemptResult result;
        const double  dt = take_step(choose_time_step(), result);
        record_step(dt, result);

        const unsigned int step = state.step;
        // <Flow/ILU reuse steps> = n: the flow's ILU refactorised before
        // the steps 1, n + 1, 2n + 1, ... (and where it went stale); the
        // checkpoints lie on multiples of n, so a resumed run, which starts
        // without it, refactorises where this one does.
        if (sloshing && parameters.flow.ilu_reuse_steps > 1 &&
            step % parameters.flow.ilu_reuse_steps == 0)
          sloshing->renew_preconditioner();
        if (graphics && tp.output_interval > 0 &&
            step % tp.output_interval == 0 && state.time < end_time)
          {
            if (!model.flow)
              interface->compute_curvature();
            write_interface_graphics(step, state.time);
          }
        if (tp.checkpoint_interval > 0 && step % tp.checkpoint_interval == 0 &&
            state.time < end_time * (1 - 1e-12))
          {
            save_checkpoint();
            if (step == tp.stop_after_step)
              {
                recorder->clear_progress_line();
                pcout << "Stopped after the checkpoint of step " << step
                      << ", t = " << std::setprecision(8) << state.time
                      << " s (<Checkpoint/Stop after step>); run the scene "
                         "again to continue."
                      << std::defaultfloat << std::endl;
                run_summary.stopped  = true;
                run_summary.steps    = step;
                run_summary.end_time = state.time;
                return;
              }
          }
      }
    finish_time_loop();
  }



  template <int dim>
  void
  CoupledHarvester<dim>::setup_model()
  {
    const auto &fp = parameters.flow;
    // Without the interface (Scene/Physics = flow) the tank is full of the
    // ferrofluid: one fluid, f = 1 everywhere; without the flow
    // (Scene/Physics = interface) the interface moves in a prescribed
    // velocity.
    model.flow        = parameters.scene.has("flow");
    model.interface   = parameters.scene.has("interface");
    model.capillarity = parameters.scene.has("surface tension");
    model.interfacial_body_force =
      model.interface &&
      fp.body_force_form == SloshingParameters::BodyForceForm::interface;
    // The harvester: the field on the whole domain and the coil EMF.
    model.magnetic = parameters.scene.has("magnetics");
    model.one_way =
      parameters.scene.coupling == SceneParameters::Coupling::one_way;
    model.implicit_tension =
      model.capillarity &&
      fp.surface_tension_integration ==
        SloshingParameters::SurfaceTensionIntegration::semi_implicit;
    model.energy_stable =
      model.interface &&
      fp.momentum_form == SloshingParameters::MomentumForm::energy_stable;
    model.extrapolate = fp.interface_velocity ==
                        SloshingParameters::InterfaceVelocity::extrapolated;
  }



  template <int dim>
  void
  CoupledHarvester<dim>::setup_initial_fluid()
  {
    const auto &ip = parameters.interface;
    const auto &fp = parameters.flow;
    state.initial.assign(tank.n_cells(), 1.);
    if (model.interface)
      {
        TimerOutput::Scope scope(timer, "initial fluid");
        state.initial = initial_volume_fractions(tank, parameters.geometry);
        interface     = std::make_unique<InterfaceTracker<dim>>(tank,
                                                            ip.normal,
                                                            ip.curvature);
        if (model.flow)
          {
            interface->set_periodic_x(fp.periodic_x());
            interface->set_heaviside_method(ip.heaviside);
          }
        interface->set_volume_fractions(state.initial);
      }
    if (model.interfacial_body_force)
      {
        unsigned int n = 0;
        for (unsigned int c = 0; c < tank.n_cells(); ++c)
          {
            const double f = interface->get_volume_fractions()[c];
            if (f > 0 && f < 1)
              {
                const auto x = interface->segment_centre(c);
                state.reference_position[0] += x[0];
                state.reference_position[1] += x[1];
                ++n;
              }
          }
        if (n > 0)
          state.reference_position /= n;
      }
    state.initial_volume =
      model.interface ? interface->volume() : tank.box().volume();
  }



  template <int dim>
  void
  CoupledHarvester<dim>::setup_time_loop()
  {
    const auto &ip = parameters.interface;
    const auto &tp = parameters.time;
    const auto &fp = parameters.flow;
    setup_model();
    setup_initial_fluid();
    if (!model.flow)
      {
        setup_prescribed_velocity();
        step_control =
          std::make_unique<TimeStepController>(tp,
                                               0.,
                                               0.,
                                               1,
                                               std::vector<double>{tp.end_time},
                                               "");
        recorder = std::make_unique<RunRecorder<dim>>(parameters,
                                                      tank,
                                                      interface.get(),
                                                      state.initial,
                                                      state.initial_volume,
                                                      tp.end_time,
                                                      writer,
                                                      pcout);
        return;
      }

    // A harvester run lasts the settling time plus N2 excitation cycles;
    // its EMF RMS is taken over cycles N1 to N2 (2.19), and the steps land
    // on both ends.
    double              end_time = tp.end_time;
    std::vector<double> landing_times;
    if (model.magnetic)
      {
        const auto window = fp.rms_time_window();
        end_time          = window.second;
        if (window.first > 0)
          landing_times.push_back(window.first);
        setup_coupled_field(state.initial, window.first, end_time);
      }
    landing_times.push_back(end_time);

    sloshing = std::make_unique<SloshingProblem<dim>>(mpi_communicator,
                                                      flow_mesh(),
                                                      tank,
                                                      parameters.materials,
                                                      fp);
    {
      TimerOutput::Scope scope(timer, "flow: setup");
      sloshing->setup_dofs();
    }
    // The linear solver only where it is not the default: the solves are
    // converged either way.
    const std::string solver =
      fp.linear_solver == SloshingParameters::LinearSolver::gmres ?
        std::string() :
        ", " + option_name(fp.linear_solver) + " solves (" +
          option_name(fp.direct_solver) + ")";
    pcout << "Flow: Q1-Q1 SUPG/PSPG/LSIC, " << sloshing->n_dofs() << " DoFs"
          << solver << "; interface: " << option_name(ip.normal) << " normals"
          << (model.capillarity ?
                ", surface tension with " + option_name(ip.curvature) :
                std::string())
          << std::endl
          << "Initial fluid: " << option_name(parameters.geometry.initial_fluid)
          << ", volume " << std::scientific << std::setprecision(8)
          << state.initial_volume << " m^2" << std::defaultfloat << std::endl;
    if (fp.settling_time > 0)
      pcout << "Settling: at rest until t = " << fp.settling_time
            << " s, then the shaker starts" << std::endl;

    // The capillary time-step limit (Brackbill et al.).
    const double h         = std::min(tank.cell_size(0), tank.cell_size(1));
    const auto  &materials = parameters.materials;
    const double capillary_step =
      model.capillarity && materials.surface_tension > 0 &&
          !model.implicit_tension ?
        std::sqrt((materials.ferrofluid_density + materials.gas_density) * h *
                  h * h / (4 * numbers::PI * materials.surface_tension)) :
        std::numeric_limits<double>::max();
    const std::string hint =
      fp.time_integration == SloshingParameters::TimeIntegration::theta &&
          fp.integration_parameter < 0.55 ?
        "<Flow/Time integration = generalized alpha> damps the modes the "
        "trapezoidal rule leaves undamped and stays second order." :
        "A smaller <Time/Courant number> or <Time/Maximum time step>, or a "
        "finer mesh, may carry it through.";
    // Time/Interface subcycles: the flow steps n times the VOF's step.
    step_control =
      std::make_unique<TimeStepController>(tp,
                                           h,
                                           capillary_step,
                                           model.interface ?
                                             tp.interface_subcycles :
                                             1,
                                           landing_times,
                                           hint);
    recorder = std::make_unique<RunRecorder<dim>>(parameters,
                                                  tank,
                                                  interface.get(),
                                                  state.initial,
                                                  state.initial_volume,
                                                  end_time,
                                                  writer,
                                                  pcout);
  }



  template <int dim>
  double
  CoupledHarvester<dim>::fastest(const double w) const
  {
    const auto &velocity = state.vertex_velocity;
    double      result   = 0;
    for (unsigned int v = 0; v < velocity.size(); ++v)
      if (state.counted_vertex.empty() || state.counted_vertex[v])
        result =
          std::max(result,
                   (w == 0 ? velocity[v] :
                             velocity[v] +
                               w * (velocity[v] - state.previous_velocity[v]))
                     .norm());
    return result;
  }



  template <int dim>
  std::vector<Tensor<1, dim>>
  CoupledHarvester<dim>::extrapolated_velocity(const double s) const
  {
    auto         velocity = state.vertex_velocity;
    const double weight   = s / state.previous_step;
    for (unsigned int v = 0; v < velocity.size(); ++v)
      velocity[v] +=
        weight * (state.vertex_velocity[v] - state.previous_velocity[v]);
    return velocity;
  }



  template <int dim>
  double
  CoupledHarvester<dim>::choose_time_step()
  {
    if (!model.flow)
      return step_control->next_prescribed_step(
        state.time,
        state.prescribed_velocity,
        [this](const double dt) {
          return interface->courant_number(state.face_velocities, dt);
        });
    state.vertex_velocity = sloshing->vertex_velocities();
    if (model.interface)
      state.face_excess = sloshing->face_velocity_excess(state.vertex_velocity);
    // Time/Courant velocity = near fluid: the vertices of the cells near
    // the liquid only.
    state.near_fluid.clear();
    state.counted_vertex.clear();
    if (model.interface && parameters.time.courant_velocity ==
                             TimeParameters::CourantVelocity::near_fluid)
      {
        state.near_fluid      = interface->near_fluid_cells();
        const unsigned int nx = tank.n_cells(0);
        state.counted_vertex.assign(state.vertex_velocity.size(), false);
        for (unsigned int j = 0; j < tank.n_cells(1); ++j)
          for (unsigned int i = 0; i < nx; ++i)
            if (state.near_fluid[i + nx * j])
              for (unsigned int b = j; b <= j + 1; ++b)
                for (unsigned int a = i; a <= i + 1; ++a)
                  state.counted_vertex[a + (nx + 1) * b] = true;
      }
    try
      {
        return step_control->next_step(state.time,
                                       fastest(0),
                                       model.extrapolate ?
                                         std::function<double(double)>(
                                           [this](const double w) {
                                             return fastest(w);
                                           }) :
                                         std::function<double(double)>(),
                                       state.previous_step);
      }
    catch (...)
      {
        recorder->write_step_log();
        throw;
      }
  }



  template <int dim>
  bool
  CoupledHarvester<dim>::advect_interface(const double dt, double &courant)
  {
    TimerOutput::Scope scope(timer, "interface: advection");
    const bool extrapolated = model.extrapolate && state.previous_step > 0;
    // Substep k spans [t + k dt / n, t + (k + 1) dt / n]; the extrapolated
    // velocity is taken at its midpoint.
    const unsigned int subcycles = parameters.time.interface_subcycles;
    const double       substep   = dt / subcycles;
    for (unsigned int k = 0; k < subcycles; ++k)
      {
        if (extrapolated)
          transfer_velocity_to_interface<dim>(tank,
                                              extrapolated_velocity((k + 0.5) *
                                                                    substep),
                                              state.face_excess,
                                              state.face_velocities);
        else if (k == 0)
          transfer_velocity_to_interface<dim>(tank,
                                              state.vertex_velocity,
                                              state.face_excess,
                                              state.face_velocities);
        if (k == 0 || extrapolated)
          interface->make_divergence_free(state.face_velocities);
        const double substep_courant =
          interface->courant_number(state.face_velocities,
                                    substep,
                                    state.near_fluid.empty() ?
                                      nullptr :
                                      &state.near_fluid);
        courant = std::max(courant, substep_courant);
        // A substep above 1 fails the step: rejected (take_step()), or the
        // end of the run.
        if (substep_courant > 1 && step_control->rejecting())
          return false;
        AssertThrow(substep_courant <= 1.,
                    ExcMessage("The VOF Courant number exceeds 1 at t = " +
                               number_to_string(state.time) + " s."));
        recorder->add_interface_courant(substep_courant);
        interface->advance(state.face_velocities, substep);
      }
    return true;
  }



  template <int dim>
  void
  CoupledHarvester<dim>::update_interface_forces(const double dt)
  {
    // Fig. 2.10: the field of the new interface, its flux and its Kelvin
    // force for the flow. With <Magnetics/Field update interval> n > 1 the
    // field is re-solved and the coil flux sampled on every n-th step and
    // on the steps that end on a landing time (the EMF window's ends); the
    // steps between update the matrix and take the Kelvin force of the
    // last field with each cell's new volume fraction.
    if (model.magnetic)
      {
        state.field_solved = state.steps_since_field + 1 >=
                               parameters.magnetics.field_update_interval ||
                             step_control->lands(state.time, dt) ||
                             state.field_solved_before_retry;
        const auto &f = interface->get_volume_fractions();
        transfer_volume_fraction_to_field(f, state.field_solved);
        if (state.field_solved)
          record_coil_flux(state.time + dt, f);
        transfer_magnetic_force_to_fluid(f,
                                         state.force,
                                         state.kelvin_potential);
      }
    // The nodal H(f) of the new interface, for both interfacial forces.
    const std::vector<double> heaviside = model.interfacial_body_force ||
                                              model.capillarity ||
                                              !state.kelvin_potential.empty() ?
                                            interface->nodal_heaviside() :
                                            std::vector<double>();
    if (model.magnetic)
      sloshing->set_magnetic_potential(heaviside, state.kelvin_potential);
    if (model.energy_stable && model.interfacial_body_force)
      state.last_heaviside = heaviside;
    if (model.interfacial_body_force)
      {
        // Positions relative to the initial mean interface: the shift only
        // adds a multiple of H to the pressure, but it keeps the
        // interfacial coefficient at the size of the dynamic pressure.
        auto positions = interface->force_positions();
        for (auto &x : positions)
          x -= state.reference_position;
        sloshing->set_interface_positions(heaviside, positions);
      }
    if (model.capillarity)
      {
        TimerOutput::Scope scope(timer, "interface: curvature");
        interface->compute_curvature();
        sloshing->set_surface_tension(heaviside,
                                      interface->force_curvature(),
                                      parameters.materials.surface_tension);
        // The velocity the interface moved with over the step (the mean
        // over its substeps).
        if (model.implicit_tension)
          sloshing->set_tension_velocity(model.extrapolate &&
                                             state.previous_step > 0 ?
                                           extrapolated_velocity(0.5 * dt) :
                                           state.vertex_velocity);
      }
  }



  template <int dim>
  typename CoupledHarvester<dim>::AttemptResult
  CoupledHarvester<dim>::attempt(const double dt)
  {
    // The energy-stable momentum form takes d rho/dt between the interfaces
    // before and after the advection.
    if (model.energy_stable)
      {
        if (model.interfacial_body_force && state.last_heaviside.empty())
          state.last_heaviside = interface->nodal_heaviside();
        sloshing->set_previous_interface(state.last_heaviside,
                                         interface->get_volume_fractions());
      }

    // Fig. 2.10: the interface moves with the last velocity, then the
    // surface tension of the new interface, then the flow. With the last
    // velocity alone the explicit kinematic update feeds energy into the
    // surface waves (growth dt omega^2 / 4 per unit time, 0.06 1/s for the
    // harvester tank at dt = 2e-3 s); extrapolated to the step's midpoint,
    // u_n + dt/2 (u_n - u_{n-1}) / dt_{n-1}, it is second order and the
    // growth drops to dt^3 terms.
    AttemptResult result;
    if (!model.flow)
      {
        TimerOutput::Scope scope(timer, "interface: advection");
        recorder->add_advection(interface->advance(state.face_velocities, dt));
        return result;
      }
    if (model.interface)
      {
        if (!advect_interface(dt, result.courant))
          {
            result.newton_correction = std::numeric_limits<double>::infinity();
            return result;
          }
        update_interface_forces(dt);
      }
    TimerOutput::Scope scope(timer, "flow: step");
    result.newton_correction =
      sloshing->advance(state.time,
                        dt,
                        model.interface ? interface->get_volume_fractions() :
                                          state.initial,
                        state.force);
    return result;
  }



  template <int dim>
  double
  CoupledHarvester<dim>::take_step(double dt, AttemptResult &result)
  {
    // Time/Step rejection: a step the flow does not carry (its last Newton
    // correction about as large as the acceleration, or a non-finite flow)
    // is undone and retried with half its size. It is what a breaking
    // crest's gas jet does to a step near the Courant limit
    // (doc/harvester.md, "Rejected steps").
    const bool rejecting = model.flow && step_control->rejecting();
    typename SloshingProblem<dim>::StepSnapshot flow_before;
    std::vector<double>                         fraction_before;
    std::vector<double>                         heaviside_before;
    unsigned int advances_before = 0, samples_before = 0;
    if (rejecting)
      {
        flow_before      = sloshing->snapshot();
        heaviside_before = state.last_heaviside;
        if (model.interface)
          {
            fraction_before = interface->get_volume_fractions();
            advances_before = interface->n_advances();
          }
        if (model.magnetic)
          samples_before = coil_emf->n_samples();
      }
    result               = attempt(dt);
    const double limit   = step_control->rejection_threshold();
    unsigned int retries = 0;
    while (rejecting &&
           !(result.newton_correction <= limit && !sloshing->has_non_finite()))
      {
        if (retries == 16)
          recorder->write_step_log();
        AssertThrow(
          retries < 16,
          ExcMessage(
            "The flow solver diverged at t = " + number_to_string(state.time) +
            " s: the step was halved 16 times to " + number_to_string(dt) +
            " s and " +
            (std::isinf(result.newton_correction) ?
               std::string("its VOF Courant number still exceeds 1") :
               "its last Newton correction is still " +
                 number_to_string(result.newton_correction) +
                 " of the acceleration") +
            " (<Time/Step rejection> = " + number_to_string(limit) + ")."));
        sloshing->restore(flow_before);
        state.last_heaviside = heaviside_before;
        if (model.interface)
          {
            interface->set_volume_fractions(fraction_before);
            interface->set_n_advances(advances_before);
          }
        if (model.magnetic)
          {
            coil_emf->truncate(samples_before);
            state.field_solved_before_retry =
              state.field_solved_before_retry || state.field_solved;
          }
        dt *= 0.5;
        ++retries;
        step_control->count_rejection();
        result = attempt(dt);
      }
    step_control->accept(dt, retries, result.newton_correction);
    return dt;
  }



  template <int dim>
  void
  CoupledHarvester<dim>::record_step(const double         dt,
                                     const AttemptResult &result)
  {
    state.time += dt;
    ++state.step;
    state.previous_velocity = state.vertex_velocity;
    state.previous_step     = dt;
    state.steps_since_field =
      state.field_solved ? 0 : state.steps_since_field + 1;
    state.field_solved_before_retry = false;
    if (recorder->record_step(state.step,
                              state.time,
                              dt,
                              sloshing.get(),
                              result.newton_correction,
                              result.courant,
                              step_control->n_rejected_steps()) &&
        model.magnetic)
      write_coil_records();
  }



#define FERROSLOSH_INSTANTIATE(dim)                                           \
  template void   CoupledHarvester<dim>::run_time_loop();                     \
  template void   CoupledHarvester<dim>::setup_time_loop();                   \
  template void   CoupledHarvester<dim>::setup_model();                       \
  template void   CoupledHarvester<dim>::setup_initial_fluid();               \
  template double CoupledHarvester<dim>::choose_time_step();                  \
  template double CoupledHarvester<dim>::take_step(double, AttemptResult &);  \
  template typename CoupledHarvester<dim>::AttemptResult                      \
                CoupledHarvester<dim>::attempt(const double);                 \
  template bool CoupledHarvester<dim>::advect_interface(const double,         \
                                                        double &);            \
  template void CoupledHarvester<dim>::update_interface_forces(const double); \
  template void CoupledHarvester<dim>::record_step(const double,              \
                                                   const AttemptResult &);    \
  template std::vector<Tensor<1, dim>>                                        \
  CoupledHarvester<dim>::extrapolated_velocity(const double) const;           \
  template double CoupledHarvester<dim>::fastest(const double) const;
  FERROSLOSH_INSTANTIATE(2)
  FERROSLOSH_INSTANTIATE(3)
#undef FERROSLOSH_INSTANTIATE
} // namespace ferroslosh
