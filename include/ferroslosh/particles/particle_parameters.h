#ifndef ferroslosh_particles_particle_parameters_h
#define ferroslosh_particles_particle_parameters_h

#include <ferroslosh/core/parameters.h>

#include <deal.II/base/parameter_handler.h>

#include <string>
#include <vector>

namespace ferroslosh
{
  using namespace dealii;

  /**
   * Section `Particles`: the molecular-dynamics model of the ferrofluid's
   * nanoparticles of chapter 4, in the reduced units of Eqs. (4.7)-(4.9)
   * (small-particle diameter sigma_s, mass M_s and the energy epsilon are 1).
   * Every entry is checked in parse_parameters() before LAMMPS sees it: the
   * Debian build of LAMMPS has no C++ exceptions, so an input LAMMPS rejects
   * would end the whole process.
   *
   * The derived quantities (particle counts per species, box length, dipole
   * moments, reduced field) are filled in by parse_parameters().
   */
  struct ParticleParameters
  {
    /** N = N_s + N_l; a cube n^3 (the simple cubic start). */
    unsigned int n_particles = 1000;
    /** phi = phi_s + phi_l, Eq. (4.12). */
    double volume_fraction = 0.1;
    /** phi_l, Eq. (4.12); 0 is a monodisperse system of small particles. */
    double large_volume_fraction = 0.;
    /** sigma_l / sigma_s. */
    double size_ratio = 1.6;
    /** lambda_s = m_s*^2 / T*, Eq. (4.13); lambda_l = lambda_s sigma_l*^3. */
    double dipolar_coupling = 3.;
    /** alpha = m_s* H* / T*, Eq. (4.13). */
    double langevin_parameter = 1.;
    /** theta of H = H (cos theta, sin theta, 0), in degrees. */
    double field_angle = 90.;
    /** gamma* of the shear flow V = (gamma y, 0, 0). */
    double shear_rate = 0.;
    /** Gamma_T*, Gamma_R* of the small and the large particles, Eq. (4.9). */
    double       translational_friction       = 10.;
    double       rotational_friction          = 10. / 3.;
    double       large_translational_friction = 16.;
    double       large_rotational_friction    = 13.6533333333;
    double       temperature                  = 1.;
    double       time_step                    = 0.002;
    unsigned int equilibration_steps          = 50000;
    unsigned int sampling_steps               = 200000;
    /** M is sampled every this many steps. */
    unsigned int sample_interval = 10;
    unsigned int n_blocks        = 10;
    /** Cluster analysis every this many steps of the sampling phase. */
    unsigned int cluster_interval = 1000;
    /** Particle snapshots every this many steps; 0: first and last only. */
    unsigned int snapshot_interval = 0;
    unsigned int random_seed       = 12345;
    /** The long-range dipolar sums: pppm/dipole, ewald/disp, or none (no
     * dipole-dipole interaction). */
    enum class DipolarSolver
    {
      pppm_dipole,
      ewald_disp,
      none
    };
    DipolarSolver dipolar_solver = DipolarSolver::pppm_dipole;
    /** Absolute rms force accuracy of the long-range sums (reduced). */
    double solver_accuracy = 1e-4;
    /** Real-space cutoff of the dipolar sums, in sigma_s. */
    double real_space_cutoff = 7.;
    /**
     * The rotational drag -Gamma_R (omega - Omega) of Eq. (4.11); false drags
     * the spin toward zero as stock `fix langevin ... omega yes` does (only
     * for the control experiment of the shear test).
     */
    bool vorticity_torque = true;

    /** The entries a ladder may vary; none: a single run. */
    enum class LadderEntry
    {
      none,
      langevin_parameter,
      shear_rate,
      field_angle,
      volume_fraction,
      large_particle_volume_fraction,
      dipolar_coupling
    };

    /**
     * A ladder of independent runs (ParticleLadder): the entry varied, its
     * values, and the number of independent replicas (different random
     * seeds) of each value.
     */
    LadderEntry         ladder_entry = LadderEntry::none;
    std::vector<double> ladder_values;
    unsigned int        replicas = 1;

    /**
     * Restart pieces, from the scene's `Checkpoint` subsection (set by
     * HarvesterParameters): LAMMPS' restart file and the samples every
     * this many MD steps (0: never), whether a run finding one continues
     * from it, and the step after whose restart the run stops (0: none).
     */
    unsigned int checkpoint_interval = 0;
    bool         resume              = true;
    unsigned int stop_after_step     = 0;

    // Derived by parse_parameters().
    unsigned int n_small = 0, n_large = 0, lattice_cells = 0;
    double       box_length = 0., dipole_small = 0., dipole_large = 0.;
    /** H* = alpha T* / m_s*. */
    double field_strength = 0.;

    static void
    declare_parameters(ParameterHandler &prm);
    void
    parse_parameters(ParameterHandler &prm);

    /** Check the entries and compute the derived quantities. */
    void
    check_and_derive();

    /**
     * These parameters with `entry` set to `value` and the random seed of
     * replica `replica`, checked and derived.
     */
    ParticleParameters
    ladder_point(const LadderEntry  entry,
                 const double       value,
                 const unsigned int replica) const;

    /** Diameter, mass, moment of inertia and dipole of species 0 or 1. */
    double
    diameter(const unsigned int species) const;
    double
    mass(const unsigned int species) const;
    double
    moment_of_inertia(const unsigned int species) const;
    double
    dipole(const unsigned int species) const;
    double
    translational(const unsigned int species) const;
    double
    rotational(const unsigned int species) const;
  };

  /** The spellings of the options of the `Particles` section; those of
   * LadderEntry are the names of the entries (none: empty). */
  const std::vector<std::string> &
    option_names(ParticleParameters::DipolarSolver);
  const std::vector<std::string> &option_names(ParticleParameters::LadderEntry);
} // namespace ferroslosh

#endif
