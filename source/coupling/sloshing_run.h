// The time loop of CoupledHarvester's sloshing and harvester scenes
// (Scene/Physics = flow[, interface[, surface tension]][, magnetics]).
// Internal: not installed, not part of the interface.
#ifndef ferroslosh_source_coupling_sloshing_run_h
#define ferroslosh_source_coupling_sloshing_run_h

#include <ferroslosh/coupling/coupled_harvester.h>
#include <ferroslosh/interface/interface_tracker.h>
#include <ferroslosh/sloshing/sloshing_problem.h>

#include <array>
#include <cstdint>
#include <limits>
#include <memory>
#include <sstream>
#include <string>
#include <tuple>
#include <utility>
#include <vector>

namespace ferroslosh
{
  class CapillaryWave;
  class LinearSloshing;

  namespace internal
  {
    /**
     * One run of the weakly coupled step of Fig. 2.10 from rest (or from a
     * checkpoint) to the end time: the interface, the field and its Kelvin
     * force, the flow, and what each step records (probes, EMF samples,
     * droplets, the step log). It works on the problems and the outputs of
     * the CoupledHarvester that owns it, and holds the state of the run,
     * which its checkpoint saves.
     *
     * Implemented over three files by role: sloshing_run.cc (set-up and
     * the step), sloshing_run_checkpoint.cc (saving and resuming) and
     * sloshing_run_report.cc (the end: screen, summary.json, the checks
     * against reference solutions).
     */
    template <int dim>
    class SloshingRun
    {
    public:
      explicit SloshingRun(CoupledHarvester<dim> &harvester);
      ~SloshingRun();

      /** Run the scene to its end time, or to <Checkpoint/Stop after
       * step>. */
      void
      run();

    private:
      // Set-up (sloshing_run.cc).
      void
      setup_fluid();
      void
      setup_probes();
      void
      setup_fingerprint();

      // The step (sloshing_run.cc).
      /** The next step: the Courant, capillary and landing limits, the
       * extrapolated speed of the last substep and the bound after a
       * rejection. */
      double
      choose_time_step();
      /** One attempt at the step from `time` to `time + dt`: returns the
       * last Newton correction and the step's largest VOF Courant number
       * (an infinite correction for a substep above 1 with rejection). */
      std::pair<double, double>
      attempt(const double dt);
      /** The step with its rejections (Time/Step rejection); returns its
       * length and last Newton correction and VOF Courant number. */
      std::tuple<double, double, double>
      take_step(double dt);
      void
      record_step(const double dt,
                  const double newton_correction,
                  const double step_courant);
      /** u_n + s (u_n - u_{n-1}) / dt_{n-1}: the velocity extrapolated to
       * t_n + s. */
      std::vector<Tensor<1, dim>>
      extrapolated_velocity(const double s) const;
      /** The largest |u_n + w (u_n - u_{n-1})| over the counted vertices
       * (w = 0: u_n alone). */
      double
      fastest(const double w) const;
      void
      record_probes(const double time);
      double
      reference_elevation(const double time) const;
      void
      track();
      void
      show_progress(const double time_step);
      void
      write_step_log();

      // Checkpoints (sloshing_run_checkpoint.cc).
      void
      save_checkpoint();
      /** Resume from the checkpoint in the output directory if there is
       * one (and Checkpoint/Resume is on). */
      void
      resume();

      // The end (sloshing_run_report.cc).
      void
      finish();
      void
      report_pressure_jump();

      CoupledHarvester<dim>                  &harvester;
      const HarvesterParameters              &parameters;
      ConditionalOStream                     &pcout;
      TimerOutput                            &timer;
      OutputWriter                           &writer;
      const TankBlock<dim>                   &tank;
      std::unique_ptr<InterfaceTracker<dim>> &interface;
      std::unique_ptr<SloshingProblem<dim>>  &sloshing;

      // What the scene asks for.
      bool capillarity            = false;
      bool has_interface          = false;
      bool interfacial_body_force = false;
      bool magnetic               = false;
      bool one_way                = false;
      bool implicit_tension       = false;
      bool rejecting              = false;
      bool extrapolate            = false;
      bool energy_stable          = false;
      bool graphics               = false;
      bool nonlinear_field        = false;
      bool flux_adjoints          = false;
      bool extrapolated_field     = false;
      bool live_progress          = false;

      // The initial fluid and the run's length.
      std::vector<double> initial;
      Tensor<1, dim>      reference_position;
      double              initial_volume = 0;
      double              end_time       = 0;
      std::vector<double> landing_times;
      unsigned int        next_landing   = 0;
      double              h              = 0;
      double              capillary_step = 0;

      // Probes, the reference solution and the peak elevation.
      std::vector<double>             probes;
      std::vector<unsigned int>       columns;
      std::ostringstream              probe_csv;
      std::unique_ptr<LinearSloshing> linear_reference;
      std::unique_ptr<CapillaryWave>  capillary_reference;
      bool                            has_reference = false;
      double                          mean_level = 0, column_factor = 1;
      double                          mean_height       = 0;
      double                          peak_elevation    = 0;
      double                          reference_error2  = 0;
      double                          reference_peak    = 0;
      unsigned int                    reference_samples = 0;

      // The run's state and statistics (all in the checkpoint).
      double       time = 0, max_volume_error = 0, f_min = 1, f_max = 0;
      double       max_velocity_run = 0;
      unsigned int step             = 0;
      double       next_report      = 0;
      /** The liquid bodies but the largest (droplets, splashes) and their
       * volume relative to the liquid's: time integrals and maxima. */
      double fragments_integral = 0, detached_integral = 0, max_fragments = 0,
             max_detached = 0;
      /** The last step's vertex velocities and step, for the extrapolated
       * advection velocity (Flow/Interface velocity). */
      std::vector<Tensor<1, dim>> previous_velocity;
      double                      previous_step = 0;
      /** Steps the extrapolated speed of the last interface substep cut. */
      std::uint64_t steps_cut_by_extrapolation = 0;
      /** The largest VOF Courant number of any (sub)step. */
      double max_interface_courant = 0;
      /** Time/Step rejection: the steps undone, and the bound on the next
       * step after one (none: the largest double). */
      std::uint64_t      rejected_steps = 0;
      double             step_cap       = std::numeric_limits<double>::max();
      std::ostringstream step_csv;
      std::string        fingerprint;

      // The current step's start: its vertex velocities, the cells near
      // the liquid and the vertices the Courant number counts
      // (Time/Courant velocity = near fluid), its interface substeps.
      std::vector<Tensor<1, dim>> vertex_velocity;
      /** SloshingProblem::face_velocity_excess() at the step's start. */
      std::array<std::vector<double>, 2> face_excess;
      std::vector<bool>                  near_fluid;
      std::vector<bool>                  counted_vertex;
      unsigned int                       subcycles = 1;

      typename InterfaceTracker<dim>::FaceVelocities face_velocities;
      std::vector<Tensor<1, dim>>                    force;
      /** The interface form of the Kelvin force: phi_K per tank cell. */
      std::vector<double> kelvin_potential;
      /** The nodal H of the interface the last step left (the
       * energy-stable form's H before the next advection); empty at the
       * start and after a resume, when it is computed from f. */
      std::vector<double> last_heaviside;

      Timer  progress_clock;
      double last_progress = -1;
    };
  } // namespace internal
} // namespace ferroslosh

#endif
