#ifndef ferroslosh_coupling_time_step_controller_h
#define ferroslosh_coupling_time_step_controller_h

#include <ferroslosh/core/time_parameters.h>

#include <cstdint>
#include <functional>
#include <limits>
#include <string>
#include <vector>

namespace ferroslosh
{
  class Archive;

  /**
   * The step choice of the time loop (Fig. 2.10): the VOF Courant limit of
   * the fastest counted vertex (times the interface subcycles), the
   * capillary limit, <Time/Maximum time step>, landing on given times (the
   * EMF window's ends, the end time) and, from the first rejected step on
   * (<Time/Step rejection>), the bound that steers the steps below the
   * rejection threshold. It holds no field: the caller hands it the speeds.
   */
  class TimeStepController
  {
  public:
    /**
     * `cell_size`: the smallest tank cell side (m); `capillary_step`: the
     * explicit surface tension's step limit (the largest double without);
     * `subcycles`: the VOF substeps per step; `landing_times`: increasing,
     * the last the end time; `divergence_hint`: what the error of a
     * collapsing step suggests.
     */
    TimeStepController(const TimeParameters     &parameters,
                       const double              cell_size,
                       const double              capillary_step,
                       const unsigned int        subcycles,
                       const std::vector<double> landing_times,
                       const std::string        &divergence_hint);

    /**
     * The step from `time` for the speed `speed` (m/s) of the fastest
     * counted vertex. With `late_speed` (the fastest speed of the velocity
     * extrapolated by the weight w, u_n + w (u_n - u_{n-1})) and a previous
     * step, the last substep's extrapolated speed bounds the step too.
     * Throws when the step collapses (a flow that blows up).
     */
    double
    next_step(const double                         time,
              const double                         speed,
              const std::function<double(double)> &late_speed,
              const double                         previous_step);

    /**
     * The step from `time` of an interface in a prescribed velocity: at
     * most the maximum step, landing on the end time, and shortened until
     * the Courant number of the velocity at the step's start and at its
     * midpoint (the one the step uses) is at most <Time/Courant number>;
     * the start guards against a long step centred on a reversal of the
     * flow. `evaluate(t)` sets the face velocities to those at t,
     * `courant(dt)` is their Courant number for the step dt; the face
     * velocities are left at the chosen step's midpoint.
     */
    double
    next_prescribed_step(const double                         time,
                         const std::function<void(double)>   &evaluate,
                         const std::function<double(double)> &courant) const;

    /** Steps are rejected (<Time/Step rejection> > 0). */
    bool
    rejecting() const;

    /** The rejection threshold on the last Newton correction. */
    double
    rejection_threshold() const;

    /** A step was undone (it will be retried with half its length). */
    void
    count_rejection();

    /** After a step of length `dt` that was retried `retries` times and
     * ended with `newton_correction`: the bound on the next step. */
    void
    accept(const double       dt,
           const unsigned int retries,
           const double       newton_correction);

    std::uint64_t
    n_rejected_steps() const;

    /** The steps the last substep's extrapolated speed shortened. */
    std::uint64_t
    n_steps_cut_by_extrapolation() const;

    /** The step from `time` of length `dt` ends on a landing time. */
    bool
    lands(const double time, const double dt) const;

    /** The end time (the last landing time). */
    double
    end_time() const;

    /** The state a checkpoint holds. */
    void
    save(Archive &archive) const;
    void
    load(Archive &archive);

  private:
    const TimeParameters      parameters;
    const double              cell_size;
    const double              capillary_step;
    const unsigned int        subcycles;
    const std::vector<double> landing_times;
    const std::string         divergence_hint;
    unsigned int              next_landing = 0;
    /** The bound after a rejection (none: the largest double). */
    double        step_cap       = std::numeric_limits<double>::max();
    std::uint64_t rejected_steps = 0;
    std::uint64_t steps_cut_by_extrapolation = 0;
  };
} // namespace ferroslosh

#endif
