#ifndef ferroslosh_core_time_parameters_h
#define ferroslosh_core_time_parameters_h

#include <ferroslosh/core/parameters.h>

#include <deal.II/base/parameter_handler.h>

#include <string>
#include <vector>

namespace ferroslosh
{
  using namespace dealii;

  /** Section `Time`: the time loop of transient scenes. */
  struct TimeParameters
  {
    /** End time (s); 0 runs the initial state only. */
    double end_time = 1.0;
    /** Largest Courant number |u| dt / dx of a step, in (0, 1]. */
    double courant_number = 0.25;
    /** Which speeds the Courant number bounds: all (the largest speed
     * anywhere) or near fluid (only within one cell of cells holding
     * liquid, f > 0). */
    enum class CourantVelocity
    {
      all,
      near_fluid
    };
    CourantVelocity courant_velocity = CourantVelocity::all;
    /** Largest time step (s). */
    double maximum_time_step = 1.0e-2;
    /** VOF substeps per flow step: the flow (and field) step is this many
     * times the step the Courant number allows, the interface advances in
     * as many substeps, each within the Courant number. */
    unsigned int interface_subcycles = 1;
    /** A flow step whose last Newton correction relative to the
     * acceleration exceeds this (or whose flow is not finite) is undone
     * and retried with half the step; 0: steps are never rejected. */
    double step_rejection = 0.5;
    /** Graphics every this many steps; 0: the first and last step only. */
    unsigned int output_interval = 0;
    /** Write steps.csv: one line per step of a sloshing or harvester run
     * (time step, fastest node and where, Newton correction, VOF Courant
     * number), for diagnosing a run whose step collapses. */
    bool step_log = false;

    /** Section `Checkpoint`. A checkpoint every this many steps; 0: none. */
    unsigned int checkpoint_interval = 0;
    /** Continue from the checkpoint in the output directory, if any. */
    bool resume = true;
    /** Stop (as if killed) after writing the checkpoint of this step; 0:
     * run to the end. */
    unsigned int stop_after_step = 0;

    static void
    declare_parameters(ParameterHandler &prm);
    void
    parse_parameters(ParameterHandler &prm);
  };

  /** The spellings of <Time/Courant velocity>. */
  const std::vector<std::string> &option_names(TimeParameters::CourantVelocity);
} // namespace ferroslosh

#endif
