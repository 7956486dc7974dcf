#include <ferroslosh/core/parameters.h>
#include <ferroslosh/core/time_parameters.h>

namespace ferroslosh
{
  const std::vector<std::string> &
  option_names(TimeParameters::CourantVelocity)
  {
    static const std::vector<std::string> names = {"all", "near fluid"};
    return names;
  }



  void
  TimeParameters::declare_parameters(ParameterHandler &prm)
  {
    const TimeParameters defaults;
    prm.enter_subsection("Time");
    prm.declare_entry("End time",
                      number_to_string(defaults.end_time),
                      Patterns::Double(0),
                      "Simulated time (s), >= 0; 0 evaluates the initial "
                      "state only. Not used by time-dependent scenes with "
                      "magnetics: they end at the last cycle of "
                      "<Excitation/RMS cycles>.");
    prm.declare_entry("Courant number",
                      number_to_string(defaults.courant_number),
                      Patterns::Double(1e-3, 1),
                      "Largest |u| dt / dx of a step along any direction "
                      "(dimensionless), in [1e-3, 1]; the split VOF "
                      "advection needs <= 1.");
    prm.declare_entry("Courant velocity",
                      option_name(defaults.courant_velocity),
                      option_pattern<CourantVelocity>(),
                      "Which velocities the Courant number bounds: all (the "
                      "largest speed anywhere, gas included), or near fluid "
                      "(the cells holding liquid and their neighbours: the "
                      "VOF fluxes stay below the Courant number, the gas "
                      "far from the liquid may move faster than a cell per "
                      "step; the cost and accuracy of both are in "
                      "doc/harvester.md).");
    prm.declare_entry("Maximum time step",
                      number_to_string(defaults.maximum_time_step),
                      Patterns::Double(1e-9),
                      "Largest time step (s), >= 1e-9.");
    prm.declare_entry(
      "Interface subcycles",
      std::to_string(defaults.interface_subcycles),
      Patterns::Integer(1, 64),
      "Substeps n of the interface per flow step, in [1, 64]. The flow (and "
      "the field) steps n times the step the Courant number allows, still "
      "bounded by <Maximum time step> and the capillary limit; the VOF "
      "advects in n substeps with the flow's velocity extrapolated to each "
      "substep's midpoint, each within the Courant number. 1: one advection "
      "per flow step. n > 1 needs <Courant velocity> = all. The cost and "
      "accuracy of subcycling are in doc/harvester.md.");
    prm.declare_entry(
      "Step rejection",
      number_to_string(defaults.step_rejection),
      Patterns::Double(0),
      "Flow scenes: a step whose last Newton correction, relative to the "
      "acceleration (dimensionless), exceeds this value, whose flow is not "
      "finite, or whose VOF substep would exceed Courant number 1, is "
      "undone (flow, interface, field record) and retried with half the "
      "step, up to 16 times. From the first rejection on, each next step is "
      "at most dt (0.7 value / correction)^(1/2), within [0.5, 1.25] dt, "
      "until that bound passes <Maximum time step>. In [0, inf); 0: never "
      "reject. doc/harvester.md (\"Rejected steps\") has the corrections "
      "of healthy and of diverging steps.");
    prm.declare_entry("Output interval",
                      std::to_string(defaults.output_interval),
                      Patterns::Integer(0),
                      "Graphics every this many time steps (with <Output/Write "
                      "graphics>); 0 writes the first and the last step only.");
    prm.declare_entry(
      "Step log",
      defaults.step_log ? "true" : "false",
      Patterns::Bool(),
      "Write steps.csv (flow scenes): per step the time, the step, the "
      "largest node speed after it and that node's position, the last "
      "Newton correction relative to the acceleration, and the largest VOF "
      "Courant number of its substeps; rewritten at every progress report "
      "and when the run diverges, so a diverged run keeps its history.");
    prm.leave_subsection();

    prm.enter_subsection("Checkpoint");
    prm.declare_entry("Interval",
                      std::to_string(defaults.checkpoint_interval),
                      Patterns::Integer(0),
                      "Write the state of a transient run (flow, interface, "
                      "field, EMF record, probes, graphics series; of a "
                      "particle run: LAMMPS' restart file and the samples) "
                      "to <Output directory>/checkpoint/ every this many "
                      "time steps (MD steps), replacing the previous one "
                      "atomically; 0: never. Removed when the run "
                      "finishes.");
    prm.declare_entry("Resume",
                      defaults.resume ? "true" : "false",
                      Patterns::Bool(),
                      "true: a run whose output directory holds a checkpoint "
                      "continues from it and ends with the result of an "
                      "uninterrupted run (a flow run: on the same number of "
                      "MPI ranks; a particle run: on any, continuing the "
                      "same stochastic process with fresh noise seeds; a "
                      "flow run may have another end time, to which it "
                      "continues); false: start afresh (an existing "
                      "checkpoint is discarded).");
    prm.declare_entry("Stop after step",
                      std::to_string(defaults.stop_after_step),
                      Patterns::Integer(0),
                      "Stop the run right after the checkpoint of this step "
                      "(a multiple of <Interval>), as a batch job that "
                      "runs out of time would; rerunning the scene continues "
                      "it. 0: run to the end.");
    prm.leave_subsection();
  }



  void
  TimeParameters::parse_parameters(ParameterHandler &prm)
  {
    prm.enter_subsection("Time");
    end_time       = prm.get_double("End time");
    courant_number = prm.get_double("Courant number");
    courant_velocity =
      get_option<CourantVelocity>(prm, "Time", "Courant velocity");
    maximum_time_step   = prm.get_double("Maximum time step");
    interface_subcycles = prm.get_integer("Interface subcycles");
    step_rejection      = prm.get_double("Step rejection");
    output_interval     = prm.get_integer("Output interval");
    step_log            = prm.get_bool("Step log");
    prm.leave_subsection();
    prm.enter_subsection("Checkpoint");
    checkpoint_interval = prm.get_integer("Interval");
    resume              = prm.get_bool("Resume");
    stop_after_step     = prm.get_integer("Stop after step");
    prm.leave_subsection();
    if (stop_after_step > 0 && (checkpoint_interval == 0 ||
                                stop_after_step % checkpoint_interval != 0))
      throw_out_of_range("Checkpoint/Stop after step",
                         std::to_string(stop_after_step),
                         "0 or a multiple of <Checkpoint/Interval> = " +
                           std::to_string(checkpoint_interval));

    if (interface_subcycles > 1 && courant_velocity != CourantVelocity::all)
      throw InputError(
        "<Time/Interface subcycles> = " + std::to_string(interface_subcycles) +
        " needs <Time/Courant velocity> = all: the band near "
        "the liquid is found at the start of a step, and the "
        "liquid may leave it within the substeps.");
  }
} // namespace ferroslosh
