#ifndef ferroslosh_coupling_run_recorder_h
#define ferroslosh_coupling_run_recorder_h

#include <ferroslosh/core/harvester_mesh.h>
#include <ferroslosh/core/output_writer.h>
#include <ferroslosh/coupling/harvester_parameters.h>
#include <ferroslosh/interface/interface_tracker.h>

#include <deal.II/base/conditional_ostream.h>
#include <deal.II/base/timer.h>

#include <memory>
#include <sstream>
#include <vector>

namespace ferroslosh
{
  class Archive;
  class CapillaryWave;
  class LinearSloshing;
  template <int dim>
  class SloshingProblem;

  /**
   * What the time loop records of a flow run: the probes (the free-surface
   * elevation from the column sums of f, probes.csv) against the reference
   * solution, the largest elevation, the run's statistics (volume error,
   * range of f, largest speed, droplets), steps.csv, the progress line and
   * the report every tenth of the run, and their lines of the final report
   * and summary.json. It reads the interface and the flow, never changes
   * them. A scene without the flow (the interface in a prescribed velocity)
   * records the statistics and the report line only.
   */
  template <int dim>
  class RunRecorder
  {
  public:
    /** The run's statistics so far. */
    struct Statistics
    {
      /** Largest relative change of the fluid volume, range of f. */
      double max_volume_error = 0, f_min = 1, f_max = 0;
      /** Largest max |V| after a step (m/s). */
      double max_velocity = 0;
      /** Largest |column height - mean level| over the run (m). */
      double peak_elevation = 0;
      /** The largest VOF Courant number of any (sub)step. */
      double max_interface_courant = 0;
      /** The liquid bodies but the largest (droplets, splashes) and their
       * volume relative to the liquid's: time integrals and maxima. */
      double fragments_integral = 0, detached_integral = 0, max_fragments = 0,
             max_detached = 0;
      /** The advection's reports: the most cells it updated in one step,
       * the cells and the volume its redistribution moved in all. */
      unsigned int max_active_cells = 0, redistributed_cells = 0;
      double       redistributed_volume = 0;
    };

    /** `interface`: the tracker of the run, nullptr for a tank full of
     * ferrofluid (Scene/Physics without interface); `initial`: the initial
     * volume fractions; `end_time`: the run's (s). */
    RunRecorder(const HarvesterParameters   &parameters,
                const TankBlock<dim>        &tank,
                const InterfaceTracker<dim> *interface,
                const std::vector<double>   &initial,
                const double                 initial_volume,
                const double                 end_time,
                OutputWriter                &writer,
                ConditionalOStream          &pcout);
    ~RunRecorder();

    /** The range of f and the volume error of the current interface. */
    void
    track();

    /** One line of probes.csv at `time`, and the largest elevation. */
    void
    record_probes(const double time);

    /** The VOF Courant number of a substep that was taken. */
    void
    add_interface_courant(const double courant);

    /** What an advection step of the interface did. */
    void
    add_advection(const typename InterfaceTracker<dim>::StepReport &advection);

    /**
     * After the step `step` of length `dt` to `time`: track(), the probes,
     * the droplets, steps.csv, the divergence check (throws on a
     * non-finite flow) and the progress line; every tenth of the run the
     * report line (with `rejected_steps`) and the records so far. Returns
     * whether the records were written (the caller adds its own). `flow`:
     * nullptr in a scene without the flow (the statistics and the report
     * line only).
     */
    bool
    record_step(const unsigned int          step,
                const double                time,
                const double                dt,
                const SloshingProblem<dim> *flow,
                const double                newton_correction,
                const double                step_courant,
                const unsigned long long    rejected_steps);

    /** probes.csv and steps.csv as they are (a long run's partial record,
     * a checkpoint, the end). */
    void
    write_records() const;
    /** steps.csv alone (before an error that ends the run). */
    void
    write_step_log() const;

    /** Clear the live progress line of a terminal. */
    void
    clear_progress_line() const;

    /** The final report's statistics lines and their summary.json entries
     * (`final_velocity`: max |V| at the end, `time`: the end time). */
    void
    report(const double final_velocity,
           const double time,
           JsonObject  &results) const;

    const Statistics &
    statistics() const;

    /** The state a checkpoint holds. */
    void
    save(Archive &archive) const;
    /** Resume from `archive` at `time`; `new_end_time`: the run continues
     * to another end time than the one that wrote the checkpoint. */
    void
    load(Archive &archive, const double time, const bool new_end_time);

  private:
    void
    setup_probes(const std::vector<double> &initial);
    double
    reference_elevation(const double time) const;
    void
    show_progress(const unsigned int step,
                  const double       time,
                  const double       time_step);

    const HarvesterParameters   &parameters;
    const TankBlock<dim>        &tank;
    const InterfaceTracker<dim> *interface;
    const double                 initial_volume;
    const double                 end_time;
    OutputWriter                &writer;
    ConditionalOStream          &pcout;

    // The probes, the reference solution at the first one, the largest
    // elevation.
    std::vector<double>             probes;
    std::vector<unsigned int>       columns;
    std::ostringstream              probe_csv;
    std::unique_ptr<LinearSloshing> linear_reference;
    std::unique_ptr<CapillaryWave>  capillary_reference;
    double                          mean_level = 0, column_factor = 1;
    double                          mean_height       = 0;
    double                          reference_error2  = 0;
    double                          reference_peak    = 0;
    unsigned int                    reference_samples = 0;

    Statistics         stats;
    std::ostringstream step_csv;
    double             next_report = 0;

    /** A live progress line on a terminal (rank 0 of the whole run). */
    bool   live_progress = false;
    Timer  progress_clock;
    double last_progress = -1;
  };
} // namespace ferroslosh

#endif
