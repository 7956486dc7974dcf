#include <ferroslosh/core/checkpoint.h>
#include <ferroslosh/core/parameters.h>
#include <ferroslosh/coupling/time_step_controller.h>

#include <deal.II/base/exceptions.h>

#include <algorithm>
#include <cmath>

namespace ferroslosh
{
  TimeStepController::TimeStepController(
    const TimeParameters     &parameters,
    const double              cell_size,
    const double              capillary_step,
    const unsigned int        subcycles,
    const std::vector<double> landing_times,
    const std::string        &divergence_hint)
    : parameters(parameters)
    , cell_size(cell_size)
    , capillary_step(capillary_step)
    , subcycles(subcycles)
    , landing_times(landing_times)
    , divergence_hint(divergence_hint)
  {
    Assert(!landing_times.empty(), dealii::ExcInternalError());
  }



  double
  TimeStepController::next_step(const double                         time,
                                const double                         speed,
                                const std::function<double(double)> &late_speed,
                                const double previous_step)
  {
    const auto  &tp  = parameters;
    const double end = end_time();
    while (landing_times[next_landing] - time <= 1e-12 * end)
      ++next_landing;
    const double landing = landing_times[next_landing];
    double       dt =
      std::min({tp.maximum_time_step, landing - time, capillary_step});
    const double limit = subcycles * tp.courant_number * cell_size;
    if (speed > 0)
      dt = std::min(dt, limit / speed);
    // With n > 1 substeps the last one advects with the velocity
    // extrapolated (n - 1/2) / n of the step ahead: a flow that accelerates
    // would exceed the Courant number there, so its speed bounds the step
    // too (the bound shrinks with the step; a few passes reach it). n = 1
    // keeps the bound of u_n alone.
    if (subcycles > 1 && late_speed && previous_step > 0)
      for (unsigned int pass = 0; pass < 4; ++pass)
        {
          const double late =
            late_speed((subcycles - 0.5) / subcycles * dt / previous_step);
          if (late * dt <= limit)
            break;
          if (pass == 0)
            ++steps_cut_by_extrapolation;
          dt = limit / late;
        }
    dt = std::min(dt, step_cap);
    // Land in one step, or in two equal ones when one step would leave a
    // sliver: a step much shorter than the one before makes the next step's
    // extrapolated velocity, u_n + s (u_n - u_{n-1}) / dt_{n-1}, amplify the
    // flow solve's error in u_n - u_{n-1} by s / dt_{n-1} (a 5.6e-6 s sliver
    // before cycle 3 put the VOF Courant number above 1 at 20^2,
    // doc/harvester.md).
    if (landing - (time + dt) < 1e-12 * end)
      dt = landing - time;
    else if (landing - time < 2 * dt)
      dt = 0.5 * (landing - time);
    // A flow that blows up shows first as a time step that collapses.
    AssertThrow(dt > 1e-9 * tp.maximum_time_step,
                dealii::ExcMessage(
                  "The flow solver diverged at t = " + number_to_string(time) +
                  " s: max |V| = " + number_to_string(speed) +
                  " m/s makes the time step " + number_to_string(dt) + " s. " +
                  divergence_hint));
    return dt;
  }



  double
  TimeStepController::next_prescribed_step(
    const double                         time,
    const std::function<void(double)>   &evaluate,
    const std::function<double(double)> &courant) const
  {
    const double limit = parameters.courant_number;
    const double end   = end_time();
    double       dt    = std::min(parameters.maximum_time_step, end - time);
    evaluate(time);
    const double courant_start = courant(dt);
    if (courant_start > limit)
      dt *= 0.99 * limit / courant_start;
    evaluate(time + 0.5 * dt);
    for (unsigned int attempt = 0; attempt < 10; ++attempt)
      {
        const double c = courant(dt);
        if (c <= limit)
          break;
        dt *= 0.99 * limit / c;
        evaluate(time + 0.5 * dt);
      }
    AssertThrow(courant(dt) <= 1.,
                dealii::ExcMessage(
                  "The VOF step at t = " + number_to_string(time) +
                  " s cannot keep the Courant number <= 1."));
    if (end - (time + dt) < 1e-12 * end)
      dt = end - time;
    return dt;
  }



  bool
  TimeStepController::rejecting() const
  {
    return parameters.step_rejection > 0;
  }



  double
  TimeStepController::rejection_threshold() const
  {
    return parameters.step_rejection;
  }



  void
  TimeStepController::count_rejection()
  {
    ++rejected_steps;
  }



  void
  TimeStepController::accept(const double       dt,
                             const unsigned int retries,
                             const double       newton_correction)
  {
    // From the first rejected step on, the next step is at most
    // dt (0.7 threshold / correction)^(1/2), within [0.5, 1.25] dt: it
    // steers the steps below the threshold instead of running into it (the
    // correction grows about as dt^2 where it matters). Once the bound
    // passes the maximum step, no bound again.
    if (retries > 0 || step_cap < std::numeric_limits<double>::max())
      {
        const double factor =
          newton_correction > 0 ?
            std::clamp(std::sqrt(0.7 * parameters.step_rejection /
                                 newton_correction),
                       0.5,
                       1.25) :
            1.25;
        step_cap = factor * dt > parameters.maximum_time_step ?
                     std::numeric_limits<double>::max() :
                     factor * dt;
      }
  }



  std::uint64_t
  TimeStepController::n_rejected_steps() const
  {
    return rejected_steps;
  }



  std::uint64_t
  TimeStepController::n_steps_cut_by_extrapolation() const
  {
    return steps_cut_by_extrapolation;
  }



  bool
  TimeStepController::lands(const double time, const double dt) const
  {
    const double tolerance = 1e-12 * end_time();
    return std::any_of(landing_times.begin(),
                       landing_times.end(),
                       [&](const double landing) {
                         return std::abs(landing - (time + dt)) <= tolerance;
                       });
  }



  double
  TimeStepController::end_time() const
  {
    return landing_times.back();
  }



  void
  TimeStepController::save(Archive &archive) const
  {
    archive.put(rejected_steps).put(step_cap).put(steps_cut_by_extrapolation);
  }



  void
  TimeStepController::load(Archive &archive)
  {
    rejected_steps             = archive.get_integer();
    step_cap                   = archive.get_double();
    steps_cut_by_extrapolation = archive.get_integer();
    // next_landing: found again from the time by next_step().
    next_landing = 0;
  }
} // namespace ferroslosh
