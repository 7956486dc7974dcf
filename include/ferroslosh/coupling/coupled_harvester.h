#ifndef ferroslosh_coupling_coupled_harvester_h
#define ferroslosh_coupling_coupled_harvester_h

#include <ferroslosh/core/harvester_mesh.h>
#include <ferroslosh/core/output_writer.h>
#include <ferroslosh/coupling/coil_emf.h>
#include <ferroslosh/coupling/harvester_parameters.h>
#include <ferroslosh/coupling/run_recorder.h>
#include <ferroslosh/coupling/time_step_controller.h>
#include <ferroslosh/interface/interface_tracker.h>

#include <deal.II/base/conditional_ostream.h>
#include <deal.II/base/mpi.h>
#include <deal.II/base/timer.h>

#include <deal.II/grid/cell_id.h>

#include <deal.II/distributed/tria.h>

#include <array>
#include <functional>
#include <iostream>
#include <limits>
#include <memory>
#include <vector>

namespace ferroslosh
{
  template <int dim>
  class MagneticProblem;
  class Archive;
  template <int dim>
  class SloshingProblem;

  /**
   * The driver (DESIGN.md, doc/developer.md): builds the meshes (the whole
   * domain for the field, the tank for the flow and the interface; DESIGN.md
   * asks for one shared Triangulation, not built yet) and only the physics
   * the scene lists, runs it and writes the outputs. Two paths: the static
   * magnetic scene (the field of the magnets with the fluid at rest, the
   * coil flux integrals (2.15), (2.17), the Kelvin force, field_line.csv),
   * and the one time loop of Fig. 2.10 (time_loop.cc) for every
   * time-dependent scene: the interface in a prescribed velocity, the
   * sloshing flow with or without the interface, and the harvester with
   * the EMF of both windings; each with graphics and summary.json.
   */
  template <int dim>
  class CoupledHarvester
  {
  public:
    /** The screen output goes to `screen` (rank 0 of the communicator). */
    CoupledHarvester(const MPI_Comm             mpi_communicator,
                     const HarvesterParameters &parameters,
                     std::ostream              &screen = std::cout);
    ~CoupledHarvester();

    void
    run();

    /** The figures of a finished flow run that a sweep tabulates. */
    struct RunSummary
    {
      /** EMF RMS (V) of the horizontal and vertical windings (NaN without
       * magnetics). */
      std::array<double, 2> emf_rms = {
        {std::numeric_limits<double>::quiet_NaN(),
         std::numeric_limits<double>::quiet_NaN()}};
      /** The same from the linkage resampled <Excitation/EMF samples per
       * cycle> times per cycle (NaN when that is 0, or without magnetics). */
      std::array<double, 2> emf_rms_resampled = {
        {std::numeric_limits<double>::quiet_NaN(),
         std::numeric_limits<double>::quiet_NaN()}};
      /** Largest |column height - mean level| over the run (m). */
      double       peak_elevation = 0;
      unsigned int steps          = 0;
      double       end_time       = 0;
      /** max |V| (m/s) over the run, NaN if it ever was not finite. */
      double max_velocity = 0;
      /** Largest relative change of the fluid volume, and the range of f. */
      double volume_error = 0, f_min = 0, f_max = 0;
      /** Flux linkages (Wb) of both windings at t = 0, and (one-way) those
       * of the magnets alone. */
      std::array<double, 2> initial_flux_linkage = {{0, 0}};
      std::array<double, 2> magnet_flux_linkage  = {{0, 0}};
      /** The part mu0 int M of the linkages at t = 0. */
      std::array<double, 2> initial_magnetization_linkage = {{0, 0}};
      /** The run stopped after a checkpoint (Checkpoint/Stop after step):
       * nothing above is final. */
      bool stopped = false;
      /** The step its checkpoint resumed it from (0: a run from the
       * start). */
      unsigned int resumed_from_step = 0;
      /** The wall time (s) of the run's segments before that resume, from
       * its checkpoint (0 for a run from the start, and for checkpoints
       * written before 2026-12-18, which do not hold it). */
      double wall_time_before_resume = 0;
    };

    const RunSummary &
    get_run_summary() const;

  private:
    /** What a time-dependent scene models: set once from <Scene/Physics>
     * and the options that change the step (setup_time_loop()). */
    struct Model
    {
      /** The flow; without it the interface moves in the prescribed
       * velocity of <Interface/Velocity> or <Interface/Stream function>. */
      bool flow = false;
      /** The VOF interface; without it the tank is full of ferrofluid. */
      bool interface   = false;
      bool capillarity = false;
      /** The field and the coil EMF (the harvester). */
      bool magnetic = false;
      /** One-way coupling: the field of the magnets alone. */
      bool one_way = false;
      /** <Flow/Surface tension integration> = semi-implicit. */
      bool implicit_tension = false;
      /** <Flow/Body force form> = interface. */
      bool interfacial_body_force = false;
      /** <Flow/Momentum form> = energy-stable (with the interface). */
      bool energy_stable = false;
      /** <Flow/Interface velocity> = extrapolated. */
      bool extrapolate = false;
    };

    /** The time loop's state: the step, the velocities the interface moves
     * with, the forces the flow takes. */
    struct StepState
    {
      double       time = 0;
      unsigned int step = 0;
      /** The initial volume fractions, the fluid's volume, the mean
       * initial interface position (the interfacial body force's origin). */
      std::vector<double> initial;
      double              initial_volume = 0;
      Tensor<1, dim>      reference_position;
      /** The vertex velocities at the step's start and at the last one's,
       * and the last step (for the extrapolated advection velocity). */
      std::vector<Tensor<1, dim>> vertex_velocity, previous_velocity;
      double                      previous_step = 0;
      /** SloshingProblem::face_velocity_excess() at the step's start. */
      std::array<std::vector<double>, 2> face_excess;
      /** Time/Courant velocity = near fluid: the cells near the liquid and
       * the vertices the Courant number counts. */
      std::vector<bool>                              near_fluid, counted_vertex;
      typename InterfaceTracker<dim>::FaceVelocities face_velocities;
      /** The Kelvin force per tank cell, or its interface form phi_K. */
      std::vector<Tensor<1, dim>> force;
      std::vector<double>         kelvin_potential;
      /** <Magnetics/Field update interval>: the accepted steps since the
       * field was last re-solved, whether the step being attempted
       * re-solves it, and whether a rejected attempt of this step did
       * (its retries then re-solve too, so that no later step keeps the
       * field of a discarded interface). */
      unsigned int steps_since_field         = 0;
      bool         field_solved              = false;
      bool         field_solved_before_retry = false;
      /** The nodal H of the interface the last step left (the
       * energy-stable form's H before the next advection); empty at the
       * start and after a resume, when it is computed from f. */
      std::vector<double> last_heaviside;
      /** Without the flow: sets the face velocities to the prescribed
       * velocity at a time. */
      std::function<void(double)> prescribed_velocity;
    };

    /** The last Newton correction of a step attempt and its largest VOF
     * Courant number (an infinite correction: a substep above 1). */
    struct AttemptResult
    {
      double newton_correction = 0;
      double courant           = 0;
    };

    void
    make_mesh();
    /** The mesh the flow and the VOF live on, and tank_cells of it: in
     * the coupled scenes the domain mesh of make_mesh(), shared with the
     * field; else a mesh of the tank alone. Mesh/Wall refinement refines
     * its tank's cells near the walls. */
    void
    make_flow_mesh();
    /** The mesh of make_flow_mesh(). */
    const parallel::distributed::Triangulation<dim> &
    flow_mesh() const;
    void
    write_interface_graphics(const unsigned int step, const double time);
    void
    solve_magnetics();
    void
    setup_magnetics();

    // The time loop of Fig. 2.10 (time_loop.cc): every time-dependent
    // scene (interface, sloshing, harvester), with the physics it does not
    // model switched off.
    /** Run the loop to the end time, or to <Checkpoint/Stop after step>. */
    void
    run_time_loop();
    /** The interface, the field and the flow of the scene, the step
     * controller and the recorder. */
    void
    setup_time_loop();
    /** `model` from <Scene/Physics> and the options that change the step. */
    void
    setup_model();
    /** The fluid at t = 0: the interface with its volume fractions (f = 1
     * without it), the reference position of the interface form of the
     * body force, and the initial volume. */
    void
    setup_initial_fluid();
    /** The velocities at the step's start, and the step the controller
     * chooses for them. */
    double
    choose_time_step();
    /** The step with its rejections (Time/Step rejection); returns the
     * step taken. */
    double
    take_step(double dt, AttemptResult &result);
    /** One attempt at the step from `time` to `time + dt`. */
    AttemptResult
    attempt(const double dt);
    /** The interface's substeps of one attempt; false: a substep above
     * Courant number 1 with rejection on. */
    bool
    advect_interface(const double dt, double &courant);
    /** The forces of the new interface for the flow (Fig. 2.10): the
     * field's Kelvin force, the interfacial body force, surface tension. */
    void
    update_interface_forces(const double dt);
    /** The step is taken: the state moves on, the recorder records it. */
    void
    record_step(const double dt, const AttemptResult &result);
    /** u_n + s (u_n - u_{n-1}) / dt_{n-1}: the velocity extrapolated to
     * t_n + s. */
    std::vector<Tensor<1, dim>>
    extrapolated_velocity(const double s) const;
    /** The largest |u_n + w (u_n - u_{n-1})| over the counted vertices. */
    double
    fastest(const double w) const;

    // Checkpoints of the time loop (time_loop_checkpoint.cc).
    /** What a checkpoint must have been written by: the scene's settings
     * but the end time. */
    std::string
    checkpoint_fingerprint() const;
    void
    save_checkpoint();
    /** Resume from the checkpoint in the output directory if there is one
     * (and Checkpoint/Resume is on). */
    void
    resume();
    /** The coupled field's share of a checkpoint. */
    void
    save_field(Archive &shared, Archive &local) const;
    void
    load_field(Archive &shared, Archive &local);

    // The interface in a prescribed velocity (interface_scene.cc).
    /** The prescribed velocity of a scene without the flow. */
    void
    setup_prescribed_velocity();
    /** The end of such a run: the shape error against the exact final
     * fluid, the curvature against the exact one. */
    void
    finish_interface_run();
    /** The curvature against <Interface/Exact curvature>. */
    void
    report_curvature_error(JsonObject &json) const;

    // The end of the time loop (time_loop_report.cc).
    void
    finish_time_loop();
    void
    report_pressure_jump();

    // The magnetic part of the harvester's step (harvester_coupling.cc).
    /** Build the field of the coupled scene and its EMF record. */
    void
    setup_coupled_field(const std::vector<double> &volume_fraction,
                        const double               rms_start,
                        const double               rms_end);
    /** The field of the fluid's new position (two-way and none): the
     * matrix of its susceptibility, and with `solve` the field re-solved
     * (else the last field stays, <Magnetics/Field update interval>). */
    void
    transfer_volume_fraction_to_field(
      const std::vector<double> &volume_fraction,
      const bool                 solve);
    /** The Kelvin force per tank cell that the flow applies (Eq. 2.37), or
     * with <Flow/Kelvin force form> = interface the potential phi_K per
     * tank cell of its interface form (the other one left empty). */
    void
    transfer_magnetic_force_to_fluid(const std::vector<double> &volume_fraction,
                                     std::vector<Tensor<1, dim>> &force,
                                     std::vector<double>         &potential);
    /** Record the coil flux linkages at `time`. */
    void
    record_coil_flux(const double               time,
                     const std::vector<double> &volume_fraction);
    /** emf.csv and flux_linkage.csv of the record so far. */
    void
    write_coil_records();
    /** write_coil_records() and the EMF entries of summary.json. */
    void
    finish_coil_emf();
    /** The linkages N W_t/H_t int B_y and N W_t/L_t int B_x of an integral
     * of B over the coil region. */
    std::array<double, 2>
    coil_linkages(const Tensor<1, dim> &flux_integral) const;
    void
    write_field_line() const;
    void
    write_graphics();
    void
    write_summary() const;
    /** The end of every scene: summary.json, the checkpoint removed (a
     * finished run), the wall time. */
    void
    finish_run();

    const MPI_Comm            mpi_communicator;
    const HarvesterParameters parameters;
    ConditionalOStream        pcout;
    TimerOutput               timer;
    Timer                     wall_clock;
    /** The whole domain: tank, coil gap, magnets and air (magnetics). */
    parallel::distributed::Triangulation<dim> triangulation;
    /** The tank alone: the flow and interface scenes without the field. */
    parallel::distributed::Triangulation<dim> tank_triangulation;
    /** The domain mesh's active cells before Mesh/Wall refinement = 1 (all
     * ranks' cells, sorted; empty for any other level): the field keeps
     * their space (MagneticProblem::keep_space_of()). */
    std::vector<CellId>        unrefined_cells;
    const HarvesterLayout<dim> layout;
    const TankBlock<dim>       tank;
    /** The tank cell of each active cell of flow_mesh(). */
    TankCellMap<dim>                       tank_cells;
    std::vector<double>                    volume_fraction;
    std::unique_ptr<MagneticProblem<dim>>  magnetics;
    std::unique_ptr<InterfaceTracker<dim>> interface;
    std::unique_ptr<SloshingProblem<dim>>  sloshing;
    std::unique_ptr<CoilEmf>               coil_emf;
    /** One-way coupling: the field of the magnets alone, per tank cell
     * (its integral and the mean of (H . grad) H), its coil flux, the
     * fluid's chi per tank cell in it and, with the interface form of the
     * Kelvin force, the potential mu0 chi |H0|^2 / 2, fixed for the run. */
    struct MagnetField
    {
      std::vector<Tensor<1, dim>> field_integral;
      std::vector<Tensor<1, dim>> field_gradient;
      Tensor<1, dim>              flux_integral;
      std::vector<double>         susceptibility;
      std::vector<double>         kelvin_potential;
    };
    MagnetField magnet_field;
    /** The field re-solves of the run (one per step attempt), their CG
     * solves (more than one each with a nonlinear law: Picard iterations)
     * and CG iterations, and the most Picard iterations of one re-solve. */
    struct FieldCounters
    {
      unsigned int       resolves   = 0;
      unsigned int       solves     = 0;
      unsigned long long iterations = 0;
      unsigned int       max_picard = 0;
    };
    FieldCounters field_counters;

    Model                                       model;
    StepState                                   state;
    std::unique_ptr<TimeStepController>         step_control;
    std::unique_ptr<RunRecorder<dim>>           recorder;
    std::vector<std::pair<double, std::string>> interface_records;
    OutputWriter                                writer;
    JsonObject                                  results;
    RunSummary                                  run_summary;
  };
} // namespace ferroslosh

#endif
