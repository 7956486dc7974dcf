#ifndef ferroslosh_magnetic_magnetic_parameters_h
#define ferroslosh_magnetic_magnetic_parameters_h

#include <ferroslosh/core/parameters.h>

#include <deal.II/base/parameter_handler.h>

#include <array>
#include <string>
#include <vector>

namespace ferroslosh
{
  using namespace dealii;

  /** Section `Magnetics`: the scalar-potential solve of Eq. (2.26). */
  struct MagneticParameters
  {
    /** Uniform applied field H_a (A/m), imposed as the flux -H_a.n through
     * the outer boundary (a Helmholtz pair far away). */
    std::array<double, 3> applied_field = {{0., 0., 0.}};
    /** The susceptibility of a partly filled cell. */
    enum class SusceptibilityAveraging
    {
      /** The weighted harmonic mean of the permeabilities, Eq. (2.29). */
      harmonic,
      /** f chi, Eq. (2.27). */
      arithmetic
    };
    SusceptibilityAveraging susceptibility_averaging =
      SusceptibilityAveraging::harmonic;
    double solver_tolerance = 1e-10;
    /** A re-solve stops when its residual has fallen by this factor. */
    double       correction_tolerance = 1e-3;
    unsigned int max_iterations       = 2000;
    /** The coupled harvester's coil flux: 0 takes the plain flux
     * integrals of each re-solve; n > 0 corrects them with adjoint
     * solutions (MagneticProblem::flux_correction()) recomputed
     * every n steps, so a looser <Correction tolerance> suffices. */
    unsigned int adjoint_refresh_interval = 0;
    /** The coupled harvester's field is re-solved and its coil flux
     * sampled every n steps (and on the EMF window's ends); the steps
     * between take the Kelvin force of the last field with the new volume
     * fractions. */
    unsigned int field_update_interval = 1;
    /** The coupled harvester's re-solves start from the field extrapolated
     * from the last two steps (MagneticProblem::solve(true)). */
    bool extrapolated_start = false;
    /** Re-solves start from the Galerkin projection of the field equation
     * onto the last n fields (MagneticProblem::solve()); 0: off. */
    unsigned int projection_basis = 0;
    /** The degree of the AMG's Chebyshev smoother, in [1, 6]. */
    unsigned int smoother_sweeps = 3;
    /** How CG on the field equation is preconditioned. */
    enum class Preconditioner
    {
      /** Trilinos ML on the assembled matrix. */
      algebraic_multigrid,
      /** FieldMultigrid: matrix-free levels of the mesh. */
      geometric_multigrid,
      /** FieldCondensation: CG on the tank, the exterior condensed onto
       * it, preconditioned by a factorisation of the condensed matrix
       * (one MPI rank). */
      condensed_exterior
    };
    Preconditioner preconditioner = Preconditioner::algebraic_multigrid;
    /** The degree of the geometric multigrid's level Chebyshev smoothers,
     * in [1, 10]. */
    unsigned int multigrid_smoother_degree = 4;

    /**
     * linear: M = chi H with chi = <Ferrofluid/Susceptibility> (Sec. 2.2.1);
     * langevin: M = M_sat L(alpha) H/|H|, appendix A.1 Eqs. (2)-(4), with
     * alpha = 3 chi_L |H| / M_sat, so that chi_L (= <Ferrofluid/
     * Susceptibility>) is the small-field susceptibility; table: M/M_sat as a
     * function of alpha read from <Magnetization table> (e.g. written by an
     * equilibrium particle scene, doc/particles.md).
     */
    enum class MagnetizationLaw
    {
      linear,
      langevin,
      table
    };
    MagnetizationLaw magnetization_law = MagnetizationLaw::linear;
    /** M_sat = phi M_d (A/m), appendix A.1 Eq. (3). */
    double      saturation_magnetization = 3.5e4;
    std::string magnetization_table      = "";
    /** The table's alpha and M/M_sat, from (0, 0), increasing. */
    std::vector<double> table_alpha, table_magnetization;
    /** Picard stops when no cell's chi changes by more than this fraction. */
    double       picard_tolerance  = 1e-8;
    unsigned int picard_iterations = 100;

    /**
     * The fluid's own susceptibility chi(|H1|) = |M1|/|H1| of the law for a
     * fluid field of magnitude H (A/m); chi_L is the small-field (Langevin)
     * susceptibility.
     */
    double
    susceptibility(const double H, const double chi_L) const;

    static void
    declare_parameters(ParameterHandler &prm);
    void
    parse_parameters(ParameterHandler &prm);
  };

  /** The prm spellings of the magnetic options (core/parameters.h). */
  const std::vector<std::string> &
    option_names(MagneticParameters::SusceptibilityAveraging);
  const std::vector<std::string> &
    option_names(MagneticParameters::Preconditioner);
  const std::vector<std::string> &
    option_names(MagneticParameters::MagnetizationLaw);
} // namespace ferroslosh

#endif
