#include <ferroslosh/core/parameters.h>
#include <ferroslosh/sloshing/sloshing_parameters.h>

#include <deal.II/base/utilities.h>

#include <cmath>

namespace ferroslosh
{
  namespace
  {
    /** The number `text` of entry `entry`, all of it, or an InputError. */
    double
    parse_number(const std::string &entry, const std::string &text)
    {
      try
        {
          std::size_t  used  = 0;
          const double value = std::stod(text, &used);
          if (used == text.size())
            return value;
        }
      catch (const std::exception &)
        {
        }
      throw InputError("The entry <" + entry + "> has <" + text +
                       "> where a number belongs.");
    }
  } // namespace



  const std::vector<std::string> &
  option_names(SloshingParameters::TimeIntegration)
  {
    static const std::vector<std::string> names = {"theta",
                                                   "generalized alpha"};
    return names;
  }



  const std::vector<std::string> &
  option_names(SloshingParameters::LinearSolver)
  {
    static const std::vector<std::string> names = {"lagged direct",
                                                   "direct",
                                                   "gmres"};
    return names;
  }



  const std::vector<std::string> &
  option_names(SloshingParameters::AccelerationPredictor)
  {
    static const std::vector<std::string> names = {"zero", "last"};
    return names;
  }



  const std::vector<std::string> &
  option_names(SloshingParameters::PreconditionerRefresh)
  {
    static const std::vector<std::string> names = {"every correction",
                                                   "every step"};
    return names;
  }



  const std::vector<std::string> &
  option_names(SloshingParameters::DirectSolver)
  {
    static const std::vector<std::string> names = {"klu", "mumps"};
    return names;
  }



  const std::vector<std::string> &
  option_names(SloshingParameters::BoundaryConditions)
  {
    static const std::vector<std::string> names = {"no-slip",
                                                   "slip",
                                                   "periodic x, slip y",
                                                   "periodic x, no-slip y"};
    return names;
  }



  const std::vector<std::string> &
  option_names(SloshingParameters::BodyForceForm)
  {
    static const std::vector<std::string> names = {"interface", "volume"};
    return names;
  }



  const std::vector<std::string> &
  option_names(SloshingParameters::KelvinForceForm)
  {
    static const std::vector<std::string> names = {"cell", "interface"};
    return names;
  }



  const std::vector<std::string> &
  option_names(SloshingParameters::MomentumForm)
  {
    static const std::vector<std::string> names = {"advective",
                                                   "energy-stable"};
    return names;
  }



  const std::vector<std::string> &
  option_names(SloshingParameters::InterfaceVelocity)
  {
    static const std::vector<std::string> names = {"extrapolated", "last"};
    return names;
  }



  const std::vector<std::string> &
  option_names(SloshingParameters::SurfaceTensionIntegration)
  {
    static const std::vector<std::string> names = {"explicit", "semi-implicit"};
    return names;
  }



  const std::vector<std::string> &
  option_names(SloshingParameters::ReferenceSolution)
  {
    static const std::vector<std::string> names = {"none",
                                                   "linear sloshing",
                                                   "capillary wave"};
    return names;
  }



  namespace
  {
    /** Flow: the time integration, the Newton iterations and the linear
     * solvers. */
    void
    declare_solver_entries(ParameterHandler         &prm,
                           const SloshingParameters &defaults)
    {
      prm.declare_entry("Time integration",
                        option_name(defaults.time_integration),
                        option_pattern<SloshingParameters::TimeIntegration>(),
                        "theta: the predictor-corrector of appendix B (Eqs. "
                        "87-94) with <Integration parameter>, second order "
                        "only at 0.5, which does not damp unresolved modes; "
                        "generalized alpha: the same corrector with the "
                        "inertia taken at t_n + alpha_m dt, second order for "
                        "every <Spectral radius at infinity>, which sets how "
                        "much the unresolved modes are damped (the "
                        "Integration parameter is then not used).");
      prm.declare_entry(
        "Spectral radius at infinity",
        number_to_string(defaults.spectral_radius),
        Patterns::Double(0, 1),
        "rho_infinity of <Time integration = generalized "
        "alpha> (dimensionless), in [0, 1]: the factor by which a mode far "
        "above 1 / dt is multiplied per step (1 is the "
        "trapezoidal rule, 0 removes such modes in one step); "
        "gamma = 1 / (1 + rho_infinity), alpha_m = gamma + "
        "1/2.");
      prm.declare_entry("Integration parameter",
                        number_to_string(defaults.integration_parameter),
                        Patterns::Double(0.5, 1),
                        "beta of the predictor-corrector time integration "
                        "(appendix B, Eqs. 87-94), in [0.5, 1]: 0.5 is the "
                        "trapezoidal rule, 1 backward Euler.");
      prm.declare_entry("Nonlinear iterations",
                        std::to_string(defaults.nonlinear_iterations),
                        Patterns::Integer(1, 100),
                        "Newton iterations per time step (Eqs. 99-100), in [1, "
                        "100], from the acceleration of <Acceleration "
                        "predictor>; the first step from rest takes at least "
                        "2. One iteration is a linearly implicit step: the "
                        "flow's Jacobian at the predicted state.");
      prm.declare_entry(
        "Acceleration predictor",
        option_name(defaults.acceleration_predictor),
        option_pattern<SloshingParameters::AccelerationPredictor>(),
        "The acceleration a_(n+1) the Newton iterations of a step start "
        "from: zero (appendix B, Eqs. 87-90: v predicted as v_n + dt (1 - "
        "beta) a_n), or last: the last step's a_n, with v_n + dt a_n (and the "
        "pressure alike), so that the first correction is the change of the "
        "acceleration over the step rather than all of it.");
      prm.declare_entry(
        "Nonlinear tolerance",
        number_to_string(defaults.nonlinear_tolerance),
        Patterns::Double(0, 1),
        "0: every step takes exactly <Nonlinear iterations> Newton "
        "corrections. > 0: after those, more corrections while the last one, "
        "relative to the acceleration (dimensionless), exceeds this value "
        "(e.g. 1e-3), up to <Maximum nonlinear iterations> in all, for flows "
        "where two corrections leave a large residual. In [0, 1].");
      prm.declare_entry("Maximum nonlinear iterations",
                        std::to_string(defaults.maximum_nonlinear_iterations),
                        Patterns::Integer(2, 100),
                        "Most Newton corrections of a step with <Nonlinear "
                        "tolerance> > 0, in [max(2, <Nonlinear iterations>), "
                        "100].");
      prm.declare_entry(
        "Linear solver",
        option_name(defaults.linear_solver),
        option_pattern<SloshingParameters::LinearSolver>(),
        "Solver of each Newton correction: lagged direct "
        "(GMRES preconditioned by the direct factorisation of "
        "an earlier Jacobian, refactorised when GMRES needs "
        "more than 8 iterations), direct (a factorisation "
        "every correction) or gmres (ILU-preconditioned, <ILU fill level>, "
        "a direct solve where it fails).");
      prm.declare_entry(
        "Linear tolerance",
        number_to_string(defaults.linear_tolerance),
        Patterns::Double(0, 0.5),
        "The forcing term eta of the inexact Newton method, in [0, 0.5]: the "
        "Krylov solve of each Newton correction (gmres, lagged direct) stops "
        "once its residual has fallen to eta times that correction's "
        "right-hand side, the nonlinear residual. 0: every correction to "
        "1e-10 of the step's first residual (an exact Newton step).");
      prm.declare_entry(
        "Preconditioner refresh",
        option_name(defaults.preconditioner_refresh),
        option_pattern<SloshingParameters::PreconditionerRefresh>(),
        "gmres: when its ILU is refactorised: for every Newton correction, or "
        "for the first correction of every step, the later corrections of the "
        "step reusing it (refactorised again within the step once a solve "
        "needs more than twice the iterations of the step's first, or "
        "fails).");
      prm.declare_entry("ILU fill level",
                        std::to_string(defaults.ilu_fill_level),
                        Patterns::Integer(0, 4),
                        "gmres: the fill level k of its ILU(k) preconditioner, "
                        "in [0, 4].");
      prm.declare_entry(
        "ILU reuse steps",
        std::to_string(defaults.ilu_reuse_steps),
        Patterns::Integer(1, 100),
        "gmres with <Preconditioner refresh> = every step: its ILU is "
        "refactorised at the first correction of the steps 1, n + 1, 2n + "
        "1, ... only, the steps between reusing the factors of an earlier "
        "Jacobian (sooner once a solve needs more than twice the iterations "
        "of the first with them, or fails). <Checkpoint/Interval> must be a "
        "multiple of n. In [1, 100].");
      prm.declare_entry(
        "Direct solver",
        option_name(defaults.direct_solver),
        option_pattern<SloshingParameters::DirectSolver>(),
        "Sparse direct solver of <Linear solver> = direct and lagged direct "
        "and of gmres's fallback: klu (Trilinos Amesos KLU; under MPI the "
        "matrix is gathered on one rank) or mumps (Amesos MUMPS, distributed "
        "over the ranks; its speed depends on the BLAS, doc/sloshing.md). Both "
        "analyse the "
        "sparsity pattern once and refactorise only the values.");
    }



    /** Flow: the boundary conditions, the body and interfacial forces, the
     * momentum form and the probes. */
    void
    declare_force_entries(ParameterHandler         &prm,
                          const SloshingParameters &defaults)
    {
      prm.declare_entry(
        "Boundary conditions",
        option_name(defaults.boundary_conditions),
        option_pattern<SloshingParameters::BoundaryConditions>(),
        "no-slip: all walls (Eq. 2.23); slip: no penetration "
        "at every wall, the tangential velocity free (an "
        "inviscid liquid's walls: no boundary layer, which a "
        "coarse mesh would smear over its first cells); "
        "periodic x, slip y: "
        "periodic in x, no penetration at the top and bottom "
        "(capillary wave); periodic x, no-slip y: a channel "
        "(Poiseuille). Periodic scenes are flow only for now.");
      prm.declare_entry("Body acceleration",
                        defaults.body_acceleration,
                        Patterns::List(Patterns::Double(), 2, 2, ","),
                        "A constant acceleration 'ax, ay' (m/s^2) added to "
                        "gravity, e.g. the pressure gradient of a channel "
                        "flow divided by the density.");
      prm.declare_entry("Gravity",
                        number_to_string(defaults.gravity),
                        Patterns::Double(0, 1e3),
                        "Gravitational acceleration (m/s^2) along -y, in [0, "
                        "1e3].");
      prm.declare_entry(
        "Kelvin force form",
        option_name(defaults.kelvin_force_form),
        option_pattern<SloshingParameters::KelvinForceForm>(),
        "How the harvester's Kelvin force enters the flow: cell: the force "
        "density f mu0 (M_1 . grad) H_1 of each tank cell (Eq. 2.37); "
        "interface: -phi_K grad H(f), phi_K = mu0 chi_1 |H_1|^2 / 2 of the cell "
        "(H_1 of Eq. 2.34 at its centre), which is the same force up to a "
        "gradient (curl H = 0: mu0 chi (H . grad) H = grad phi_K) and which "
        "the pressure balances like the surface tension, so the field alone "
        "drives no flow in the gas next to the interface (doc/harvester.md).");
      prm.declare_entry("Body force form",
                        option_name(defaults.body_force_form),
                        option_pattern<SloshingParameters::BodyForceForm>(),
                        "With an interface, how gravity and the shaker's "
                        "acceleration a enter: volume: rho a in every cell "
                        "(Eq. 2.37); interface: rho_gas a plus "
                        "-(rho_fluid - rho_gas)(a . x_Gamma) grad H(f), with "
                        "x_Gamma the PLIC interface position, which the "
                        "pressure balances exactly at rest, and the inertia "
                        "with the density of the same bilinear H(f) "
                        "(doc/sloshing.md). "
                        "Scenes without an interface always use volume.");
      prm.declare_entry(
        "Momentum form",
        option_name(defaults.momentum_form),
        option_pattern<SloshingParameters::MomentumForm>(),
        "advective: the inertia rho (a + (grad v) v) of Eq. (2.35); "
        "energy-stable: plus (1/2) max(c, 0) v, c = d rho/dt + div(rho v), "
        "which vanishes where the flow carries its density (mass "
        "conservation). With the advective form alone the kinetic energy "
        "changes by the work of the forces plus int c |v|^2 / 2, and where the "
        "VOF-carried density and the velocity disagree (breaking waves, thin "
        "films at a large density ratio) c > 0 feeds the gas; the "
        "energy-stable form removes that source and also damps breaking "
        "waves somewhat (doc/sloshing.md, \"The momentum form\"). d rho/dt is "
        "taken between the interfaces before and after the step's advection; "
        "with <Body force form = volume> only from the cell fractions, "
        "without the jumps between cells.");
      prm.declare_entry(
        "Energy-stable gas weighting",
        number_to_string(defaults.energy_stable_gas_weighting),
        Patterns::Double(0, 100),
        "The exponent k (dimensionless), in [0, 100]: with <Momentum form = "
        "energy-stable> the term is multiplied by (1 - H)^k, H the nodal H(f) "
        "at the point. 0 keeps the energy bound everywhere; k > 0 confines the "
        "term to the gas side of the interface band, where the relative "
        "source c / rho is about rho_1 / rho_2 times that on the liquid side, "
        "and leaves the liquid side to the advective form (the measured "
        "effect of k on Config. 1 is in doc/sloshing.md). Only with the "
        "interface body-force form.");
      prm.declare_entry(
        "Interface velocity",
        option_name(defaults.interface_velocity),
        option_pattern<SloshingParameters::InterfaceVelocity>(),
        "The velocity the VOF interface moves with over a step (Fig. 2.10 "
        "advects it before the flow step): last: the last step's u_n, a "
        "first-order kinematic update that feeds energy into surface waves "
        "(an amplitude growth of dt omega^2 / 4 per second, omega the wave's "
        "angular frequency); extrapolated: u_n + (dt_n / 2)(u_n - "
        "u_{n-1}) / dt_{n-1}, the midpoint velocity to second order "
        "(doc/sloshing.md).");
      prm.declare_entry(
        "Surface tension integration",
        option_name(defaults.surface_tension_integration),
        option_pattern<SloshingParameters::SurfaceTensionIntegration>(),
        "How the surface tension enters a flow step: explicit: the force "
        "sigma kappa grad H of the advected interface, and the step stays "
        "within the capillary limit sqrt((rho_1 + rho_2) h^3 / (4 pi "
        "sigma)); semi-implicit: plus dt sigma int |grad H| grad_s(v - v*) : "
        "grad_s w (grad_s the gradient along the interface, v* the velocity "
        "the interface moved with), the response of the interface's position "
        "to the new velocity; the capillary limit is then not applied "
        "(doc/sloshing.md).");
      prm.declare_entry("Reference solution",
                        option_name(defaults.reference_solution),
                        option_pattern<SloshingParameters::ReferenceSolution>(),
                        "Compare the first probe with an analytical solution "
                        "and report its RMS over time, divided by the "
                        "reference's maximum, in summary.json. linear "
                        "sloshing: a flat layer shaken from rest in the tank "
                        "frame (elevation_error_rms_rel, doc/sloshing.md); "
                        "capillary wave: Prosperetti's solution (2.91)-(2.93) "
                        "for a disturbance A0 cos(2 pi x / L) of the periodic "
                        "tank (amplitude_error_rms_rel).");
      prm.declare_entry("Probe positions",
                        defaults.probes,
                        Patterns::List(Patterns::Double(), 0, 1000, ","),
                        "x positions (m) where probes.csv records the free-"
                        "surface elevation from the column sums of f, "
                        "comma-separated, inside the tank.");
    }



    /** Excitation: the shaker's frequency, amplitude and the EMF window. */
    void
    declare_excitation_entries(ParameterHandler         &prm,
                               const SloshingParameters &defaults)
    {
      prm.declare_entry(
        "Amplitude",
        number_to_string(defaults.excitation_amplitude),
        Patterns::Double(0, 10),
        "Shaker displacement amplitude A (m), in [0, 10]: x_b = A "
        "sin(2 pi f t), applied as the tank-frame body force "
        "-rho x_b'' (the body force of Eq. 2.22, whose cos "
        "form is the same motion shifted by a quarter "
        "period).");
      prm.declare_entry("Frequency",
                        number_to_string(defaults.excitation_frequency),
                        Patterns::Double(1e-3, 1e4),
                        "Shaker frequency f (Hz), in [1e-3, 1e4].");
      prm.declare_entry(
        "Acceleration amplitude",
        number_to_string(defaults.acceleration_amplitude),
        Patterns::Double(0, 1e3),
        "Shaker acceleration amplitude a0 (m/s^2), in [0, 1e3]; "
        "when > 0 it replaces <Amplitude> (which must then be "
        "0) by a0 / (2 pi f)^2 at every frequency, as the "
        "experiments of Sec. 2.3.2 keep a0 fixed.");
      prm.declare_entry("Frequencies",
                        defaults.frequencies,
                        Patterns::Anything(),
                        "A frequency sweep (Hz), each frequency a run from "
                        "rest: a comma-separated list, or a range "
                        "'start:step:end' (end included), increasing, each "
                        "frequency in [1e-3, 1e4]; empty runs the one "
                        "<Frequency>.");
      prm.declare_entry("RMS cycles",
                        defaults.rms_cycles,
                        Patterns::List(Patterns::Integer(0), 2, 2, ","),
                        "The excitation cycles N1, N2 between which the EMF "
                        "RMS is taken, t in [N1/f, N2/f] (Eqs. 2.18-2.19), "
                        "integers 0 <= N1 < N2; a harvester run ends at "
                        "N2/f (plus the settling time).");
      prm.declare_entry("Settling time",
                        number_to_string(defaults.settling_time),
                        Patterns::Double(0),
                        "The shaker starts at t = T_s (s), >= 0: x_b = A sin(2 "
                        "pi f (t - T_s)) after, 0 before, so that the fluid "
                        "first settles at rest under gravity and the "
                        "magnets' field (the flat initial layer is not their "
                        "equilibrium). The excitation cycles, and so the RMS "
                        "window, count from T_s.");
      prm.declare_entry(
        "EMF samples per cycle",
        std::to_string(defaults.emf_samples_per_cycle),
        Patterns::Integer(0, 100000),
        "Harvester scenes: besides the EMF RMS of Eqs. 2.18-2.19 (the central "
        "difference over each step), the RMS with the flux linkage resampled "
        "at this many equally spaced times per excitation cycle over the RMS "
        "window (linear between steps), each EMF the difference over one "
        "interval: a low-pass that keeps the slosh and drops the linkage's "
        "changes from one step to the next, which the vertical winding's "
        "small EMF carries (doc/harvester.md). Written to summary.json and "
        "the log; 0 (not computed) or in [3, 100000].");
    }
  } // namespace



  void
  SloshingParameters::declare_parameters(ParameterHandler &prm)
  {
    const SloshingParameters defaults;
    prm.enter_subsection("Flow");
    declare_solver_entries(prm, defaults);
    declare_force_entries(prm, defaults);
    prm.leave_subsection();
    prm.enter_subsection("Excitation");
    declare_excitation_entries(prm, defaults);
    prm.leave_subsection();
  }



  void
  SloshingParameters::parse_parameters(ParameterHandler &prm)
  {
    prm.enter_subsection("Flow");
    const std::string flow = "Flow";
    time_integration =
      get_option<TimeIntegration>(prm, flow, "Time integration");
    integration_parameter = prm.get_double("Integration parameter");
    spectral_radius       = prm.get_double("Spectral radius at infinity");
    nonlinear_iterations  = prm.get_integer("Nonlinear iterations");
    acceleration_predictor =
      get_option<AccelerationPredictor>(prm, flow, "Acceleration predictor");
    nonlinear_tolerance = prm.get_double("Nonlinear tolerance");
    {
      const long maximum = prm.get_integer("Maximum nonlinear iterations");
      // Checked only where it is used: an input with more fixed
      // iterations than the default maximum and no tolerance stays valid.
      if (nonlinear_tolerance > 0 &&
          maximum < static_cast<long>(nonlinear_iterations))
        throw_out_of_range("Flow/Maximum nonlinear iterations",
                           std::to_string(maximum),
                           "[<Flow/Nonlinear iterations> = " +
                             std::to_string(nonlinear_iterations) + ", 100]");
      maximum_nonlinear_iterations = maximum;
    }
    linear_solver    = get_option<LinearSolver>(prm, flow, "Linear solver");
    direct_solver    = get_option<DirectSolver>(prm, flow, "Direct solver");
    linear_tolerance = prm.get_double("Linear tolerance");
    preconditioner_refresh =
      get_option<PreconditionerRefresh>(prm, flow, "Preconditioner refresh");
    ilu_fill_level  = prm.get_integer("ILU fill level");
    ilu_reuse_steps = prm.get_integer("ILU reuse steps");
    if (ilu_reuse_steps > 1 &&
        (linear_solver != LinearSolver::gmres ||
         preconditioner_refresh != PreconditionerRefresh::every_step))
      throw InputError(
        "The entry <Flow/ILU reuse steps> = " +
        std::to_string(ilu_reuse_steps) +
        " needs <Flow/Linear solver> = gmres and <Flow/Preconditioner "
        "refresh> = every step (they are <" +
        option_name(linear_solver) + "> and <" +
        option_name(preconditioner_refresh) +
        ">): only gmres keeps an ILU over steps. Use 1, or those two.");
    boundary_conditions =
      get_option<BoundaryConditions>(prm, flow, "Boundary conditions");
    body_acceleration = prm.get("Body acceleration");
    gravity           = prm.get_double("Gravity");
    body_force_form   = get_option<BodyForceForm>(prm, flow, "Body force form");
    kelvin_force_form =
      get_option<KelvinForceForm>(prm, flow, "Kelvin force form");
    momentum_form = get_option<MomentumForm>(prm, flow, "Momentum form");
    energy_stable_gas_weighting = prm.get_double("Energy-stable gas weighting");
    interface_velocity =
      get_option<InterfaceVelocity>(prm, flow, "Interface velocity");
    surface_tension_integration =
      get_option<SurfaceTensionIntegration>(prm,
                                            flow,
                                            "Surface tension integration");
    probes = prm.get("Probe positions");
    reference_solution =
      get_option<ReferenceSolution>(prm, flow, "Reference solution");
    prm.leave_subsection();
    prm.enter_subsection("Excitation");
    excitation_amplitude   = prm.get_double("Amplitude");
    excitation_frequency   = prm.get_double("Frequency");
    acceleration_amplitude = prm.get_double("Acceleration amplitude");
    frequencies            = prm.get("Frequencies");
    rms_cycles             = prm.get("RMS cycles");
    settling_time          = prm.get_double("Settling time");
    {
      const long samples = prm.get_integer("EMF samples per cycle");
      // Fewer than 3 samples per cycle do not resolve the excitation: with
      // 2 the RMS of a sinusoid depends on its phase, with 1 it is 0.
      if (samples == 1 || samples == 2)
        throw_out_of_range("Excitation/EMF samples per cycle",
                           std::to_string(samples),
                           "0 or [3, 100000]");
      emf_samples_per_cycle = samples;
    }
    prm.leave_subsection();

    if (settling_time > 0 && reference_solution != ReferenceSolution::none)
      throw InputError("The entry <Excitation/Settling time> = " +
                       number_to_string(settling_time) +
                       " s must be 0 with <Flow/Reference solution> = <" +
                       option_name(reference_solution) +
                       ">: the reference solutions start at t = 0.");
    if (acceleration_amplitude > 0 && excitation_amplitude > 0)
      throw InputError("The entries <Excitation/Amplitude> = " +
                       number_to_string(excitation_amplitude) +
                       " m and <Excitation/Acceleration amplitude> = " +
                       number_to_string(acceleration_amplitude) +
                       " m/s^2 both set the shaker's amplitude; give one "
                       "and leave the other 0.");
    excitation_frequencies();
    rms_cycle_window();
    set_excitation_frequency(excitation_frequency);
    probe_positions();
    body_acceleration_vector();
  }



  std::vector<double>
  SloshingParameters::excitation_frequencies() const
  {
    const std::string entry = "Excitation/Frequencies";
    if (Utilities::trim(frequencies).empty())
      return {excitation_frequency};
    std::vector<double> result;
    const auto          range = Utilities::split_string_list(frequencies, ':');
    if (range.size() == 3)
      {
        const double start = parse_number(entry, range[0]),
                     step  = parse_number(entry, range[1]),
                     end   = parse_number(entry, range[2]);
        if (!(step > 0) || !(end >= start))
          throw InputError("The entry <" + entry + "> = <" + frequencies +
                           "> is not a range 'start:step:end' with step > 0 "
                           "and end >= start.");
        const double n = std::floor((end - start) / step + 1e-9);
        if (n > 10000)
          throw InputError("The entry <" + entry + "> = <" + frequencies +
                           "> gives more than 10000 frequencies.");
        for (unsigned int i = 0; i <= static_cast<unsigned int>(n); ++i)
          result.push_back(start + i * step);
      }
    else if (range.size() == 1)
      for (const auto &item : Utilities::split_string_list(frequencies, ','))
        result.push_back(parse_number(entry, item));
    else
      throw InputError("The entry <" + entry + "> = <" + frequencies +
                       "> is neither a comma-separated list nor a range "
                       "'start:step:end'.");
    // The bounds of <Excitation/Frequency>: the list is no Pattern.
    for (const double f : result)
      if (!(f >= 1e-3 && f <= 1e4))
        throw_out_of_range(entry, number_to_string(f), "[1e-3, 1e4] Hz");
    for (unsigned int i = 1; i < result.size(); ++i)
      if (!(result[i] > result[i - 1]))
        throw InputError("The entry <" + entry + "> = <" + frequencies +
                         "> must list increasing frequencies.");
    return result;
  }



  std::pair<unsigned int, unsigned int>
  SloshingParameters::rms_cycle_window() const
  {
    const auto items = Utilities::split_string_list(rms_cycles, ',');
    bool       valid = items.size() == 2;
    int        first = 0, last = 0;
    if (valid)
      {
        try
          {
            first = Utilities::string_to_int(items[0]);
            last  = Utilities::string_to_int(items[1]);
          }
        catch (...)
          {
            valid = false;
          }
      }
    if (!valid || first < 0 || last <= first)
      throw InputError("The entry <Excitation/RMS cycles> = <" + rms_cycles +
                       "> must be two integers N1, N2 with 0 <= N1 < N2.");
    return {static_cast<unsigned int>(first), static_cast<unsigned int>(last)};
  }



  std::pair<double, double>
  SloshingParameters::rms_time_window() const
  {
    const auto cycles = rms_cycle_window();
    return {settling_time + cycles.first / excitation_frequency,
            settling_time + cycles.second / excitation_frequency};
  }



  void
  SloshingParameters::set_excitation_frequency(const double frequency)
  {
    excitation_frequency = frequency;
    if (acceleration_amplitude > 0)
      excitation_amplitude =
        acceleration_amplitude / std::pow(2 * numbers::PI * frequency, 2);
  }



  bool
  SloshingParameters::periodic_x() const
  {
    return boundary_conditions == BoundaryConditions::periodic_x_slip_y ||
           boundary_conditions == BoundaryConditions::periodic_x_no_slip_y;
  }



  std::vector<double>
  SloshingParameters::body_acceleration_vector() const
  {
    const auto items = Utilities::split_string_list(body_acceleration, ',');
    std::vector<double> values;
    try
      {
        for (const auto &item : items)
          {
            std::size_t used = 0;
            values.push_back(std::stod(item, &used));
            if (used != item.size())
              throw std::invalid_argument(item);
          }
      }
    catch (const std::exception &)
      {
        values.clear();
      }
    if (values.size() != 2)
      throw InputError("The entry <Flow/Body acceleration> = <" +
                       body_acceleration +
                       "> is not two comma-separated numbers 'ax, ay' "
                       "(m/s^2).");
    return values;
  }



  std::vector<double>
  SloshingParameters::probe_positions() const
  {
    std::vector<double> positions;
    for (const auto &item : Utilities::split_string_list(probes, ','))
      positions.push_back(parse_number("Flow/Probe positions", item));
    return positions;
  }
} // namespace ferroslosh
