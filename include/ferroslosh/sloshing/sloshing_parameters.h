#ifndef ferroslosh_sloshing_sloshing_parameters_h
#define ferroslosh_sloshing_sloshing_parameters_h

#include <ferroslosh/core/parameters.h>

#include <deal.II/base/parameter_handler.h>

#include <string>
#include <utility>
#include <vector>

namespace ferroslosh
{
  using namespace dealii;

  /** Sections `Flow` and `Excitation`: the Navier-Stokes solver of the tank
   * (Sec. 2.2.2.2) and the shaker's motion x_b = A sin(2 pi f t). */
  struct SloshingParameters
  {
    /** theta: the predictor-corrector of appendix B with
     * `integration_parameter`; generalized alpha: the same corrector with
     * the inertia at t_{n + alpha_m} (second order for every
     * `spectral_radius`, doc/sloshing.md). */
    enum class TimeIntegration
    {
      theta,
      generalized_alpha
    };
    TimeIntegration time_integration = TimeIntegration::theta;
    /** beta of the predictor-corrector (Eqs. 87-94), in [0.5, 1]. */
    double integration_parameter = 0.5;
    /** rho_infinity of `generalized alpha`, in [0, 1]: the amplification
     * of the unresolved modes per step (1: the trapezoidal rule). */
    double spectral_radius = 0.5;
    /** Newton iterations per step (Eqs. 99-100), >= 1 (the first step
     * from rest takes at least 2). */
    unsigned int nonlinear_iterations = 2;
    /** The acceleration a_{n+1} the Newton iterations of a step start
     * from: zero (the predictor of appendix B, Eqs. 87-90) or the last
     * step's a_n (v and p predicted with it, Newmark-consistent). */
    enum class AccelerationPredictor
    {
      zero,
      last
    };
    AccelerationPredictor acceleration_predictor = AccelerationPredictor::zero;
    /** > 0: after `nonlinear_iterations`, further Newton corrections while
     * the last one's norm relative to the acceleration exceeds this, up to
     * `maximum_nonlinear_iterations` in all; 0: exactly
     * `nonlinear_iterations`. */
    double       nonlinear_tolerance          = 0;
    unsigned int maximum_nonlinear_iterations = 8;
    /** lagged direct (GMRES with an earlier step's factorisation), direct
     * (a factorisation every correction) or gmres (ILU(k) preconditioned,
     * k = `ilu_fill_level`). */
    enum class LinearSolver
    {
      lagged_direct,
      direct,
      gmres
    };
    LinearSolver linear_solver = LinearSolver::gmres;
    /** The forcing term eta of the inexact Newton method: each correction's
     * Krylov solve stops once its residual is eta times that correction's
     * right-hand side (the nonlinear residual), in [0, 0.5]; 0: every
     * correction to 1e-10 of the step's first residual. */
    double linear_tolerance = 0;
    /** When gmres refactorises its ILU: for every Newton correction, or
     * for the first correction of every step (and again within the step
     * once a solve needs more than twice the iterations of the step's
     * first, or fails). */
    enum class PreconditionerRefresh
    {
      every_correction,
      every_step
    };
    PreconditionerRefresh preconditioner_refresh =
      PreconditionerRefresh::every_correction;
    /** gmres: the fill level k of its ILU(k), in [0, 4]. */
    unsigned int ilu_fill_level = 2;
    /** gmres with <Preconditioner refresh> = every step: the ILU is
     * refactorised at the first correction of the steps 1, n + 1, 2n + 1,
     * ... (sooner where it went stale, see above), in [1, 100]. */
    unsigned int ilu_reuse_steps = 1;
    /** The sparse direct solver of direct, lagged direct and gmres's
     * fallback: klu (Amesos KLU, on one rank) or mumps (Amesos MUMPS,
     * distributed). */
    enum class DirectSolver
    {
      klu,
      mumps
    };
    DirectSolver direct_solver = DirectSolver::klu;
    /** no-slip, slip (no penetration) at every wall, or periodic x with
     * slip or no-slip walls in y. */
    enum class BoundaryConditions
    {
      no_slip,
      slip,
      periodic_x_slip_y,
      periodic_x_no_slip_y
    };
    BoundaryConditions boundary_conditions = BoundaryConditions::no_slip;
    /** A constant body acceleration (m/s^2) added to gravity. */
    std::string body_acceleration = "0, 0";
    /** Gravitational acceleration (m/s^2), along -y. */
    double gravity = 9.81;
    /** How the body force (gravity and the shaker) enters with an
     * interface: volume (rho a in every cell, Eq. 2.37) or interface
     * (rho_2 a plus the interfacial force -(rho_1 - rho_2)(a . x_Gamma)
     * grad H, balanced by the pressure like the surface tension, and
     * the inertia with the density of the bilinear H(f)). */
    enum class BodyForceForm
    {
      interface,
      volume
    };
    BodyForceForm body_force_form = BodyForceForm::interface;
    /** How the Kelvin force of the harvester enters: cell (the force
     * density of each tank cell, Eq. 2.37) or interface (-phi_K grad H,
     * phi_K = mu0 chi_1 |H_1|^2 / 2 of the cell: the same force up to a
     * gradient, balanced by the pressure like the surface tension). */
    enum class KelvinForceForm
    {
      cell,
      interface
    };
    KelvinForceForm kelvin_force_form = KelvinForceForm::cell;
    /** advective: the inertia rho (a + (grad v) v) of Eq. (2.35);
     * energy-stable: plus (1/2) max(c, 0) v, c = d rho/dt + div(rho v),
     * which removes the kinetic energy that a density moving otherwise
     * than the velocity would create. */
    enum class MomentumForm
    {
      advective,
      energy_stable
    };
    MomentumForm momentum_form = MomentumForm::advective;
    /** k of the energy-stable term's weight (1 - H)^k: 0 everywhere, k > 0
     * mostly on the gas side of the interface band. */
    double energy_stable_gas_weighting = 0;
    /** The velocity the interface is advected with over a step: last
     * (u_n, Fig. 2.10) or extrapolated (to the step's midpoint from u_n
     * and u_{n-1}). */
    enum class InterfaceVelocity
    {
      extrapolated,
      last
    };
    InterfaceVelocity interface_velocity = InterfaceVelocity::extrapolated;
    /** explicit (the force of the advected interface, within the
     * capillary time-step limit) or semi-implicit (plus dt sigma int |grad
     * H| grad_s(v - v*) : grad_s w, v* the velocity the interface moved
     * with: the position's response to the new velocity, which lifts the
     * capillary limit). */
    enum class SurfaceTensionIntegration
    {
      explicit_,
      semi_implicit
    };
    SurfaceTensionIntegration surface_tension_integration =
      SurfaceTensionIntegration::explicit_;
    /** none, linear sloshing (LinearSloshing, elevation_error_rms_rel)
     * or capillary wave (CapillaryWave, amplitude_error_rms_rel): the
     * first probe against the analytical solution. */
    enum class ReferenceSolution
    {
      none,
      linear_sloshing,
      capillary_wave
    };
    ReferenceSolution reference_solution = ReferenceSolution::none;
    /** x positions (m) of the free-surface probes of probes.csv. */
    std::string probes = "";
    /** Shaker amplitude A (m) and frequency f (Hz). */
    double excitation_amplitude = 0;
    double excitation_frequency = 1;
    /** Shaker acceleration amplitude a0 (m/s^2); when > 0 each frequency
     * gets A = a0 / (2 pi f)^2 (the experiments keep a0 fixed). */
    double acceleration_amplitude = 0;
    /** A frequency sweep (Hz): a list "1.5, 1.9" or a range
     * "start:step:end"; empty for the single `excitation_frequency`. */
    std::string frequencies = "";
    /** The excitation cycles N1, N2 of the EMF RMS window (2.19). */
    std::string rms_cycles = "3, 12";
    /** The shaker starts at t = T_s (s); before, the fluid settles at rest
     * under gravity (and the field). Cycles count from T_s. */
    double settling_time = 0;
    /** Harvester scenes: the linkage resampled at this many times per
     * cycle for a second, low-passed EMF RMS (0: none). */
    unsigned int emf_samples_per_cycle = 32;

    static void
    declare_parameters(ParameterHandler &prm);
    void
    parse_parameters(ParameterHandler &prm);

    /** True for the periodic boundary conditions in x. */
    bool
    periodic_x() const;

    /** The body acceleration, parsed. */
    std::vector<double>
    body_acceleration_vector() const;

    /** The frequencies of the run (Hz): the sweep's, or the one
     * `excitation_frequency`. */
    std::vector<double>
    excitation_frequencies() const;

    /** The RMS window's cycles {N1, N2}, parsed. */
    std::pair<unsigned int, unsigned int>
    rms_cycle_window() const;

    /** The RMS window in time (s) at the frequency of the run: {T_s +
     * N1/f, T_s + N2/f}; a harvester run ends at the second. */
    std::pair<double, double>
    rms_time_window() const;

    /** Set the single frequency f (Hz) of a run, and with an acceleration
     * amplitude the displacement amplitude a0 / (2 pi f)^2. */
    void
    set_excitation_frequency(const double frequency);

    /** The probe positions, parsed. */
    std::vector<double>
    probe_positions() const;
  };

  /** The spellings of the options of the `Flow` section. */
  const std::vector<std::string> &
    option_names(SloshingParameters::TimeIntegration);
  const std::vector<std::string> &
    option_names(SloshingParameters::AccelerationPredictor);
  const std::vector<std::string> &
    option_names(SloshingParameters::LinearSolver);
  const std::vector<std::string> &
    option_names(SloshingParameters::PreconditionerRefresh);
  const std::vector<std::string> &
    option_names(SloshingParameters::DirectSolver);
  const std::vector<std::string> &
    option_names(SloshingParameters::BoundaryConditions);
  const std::vector<std::string> &
    option_names(SloshingParameters::BodyForceForm);
  const std::vector<std::string> &
    option_names(SloshingParameters::KelvinForceForm);
  const std::vector<std::string> &
    option_names(SloshingParameters::MomentumForm);
  const std::vector<std::string> &
    option_names(SloshingParameters::InterfaceVelocity);
  const std::vector<std::string> &
    option_names(SloshingParameters::SurfaceTensionIntegration);
  const std::vector<std::string> &
    option_names(SloshingParameters::ReferenceSolution);
} // namespace ferroslosh

#endif
