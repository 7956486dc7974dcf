#ifndef ferroslosh_particles_particle_study_h
#define ferroslosh_particles_particle_study_h

#include <ferroslosh/core/parameters.h>
#include <ferroslosh/particles/particle_parameters.h>

#include <array>
#include <iostream>
#include <memory>
#include <mpi.h>
#include <string>
#include <vector>

namespace ferroslosh
{
  /**
   * Non-equilibrium molecular dynamics of the ferrofluid's nanoparticles,
   * chapter 4 (doc/particles.md), run in-process by Debian's LAMMPS through
   * its C library interface (library.h) on the run's communicator.
   *
   * The model of Eqs. (4.1)-(4.11) in the reduced units (4.7)-(4.9): point
   * dipoles with long-range dipolar sums under metallic boundaries
   * (pppm/dipole, or ewald/disp which accepts the sheared triclinic box), the
   * WCA repulsion (4.3), and Langevin dynamics relative to the shear flow
   * V = (gamma y, 0, 0):
   * - translation: LAMMPS' `fix langevin` (per-species Gamma_T through its
   *   `scale` factors) acting on the velocity relative to the streaming
   *   profile of the deforming box (`compute temp/deform`);
   * - rotation: \f$-\Gamma_R(\omega - \Omega) + \xi_R\f$ with the flow's
   *   vorticity \f$\Omega = (0, 0, -\gamma/2)\f$ and
   *   \f$\langle\xi_R\xi_R\rangle = 2\Gamma_R T/\Delta t\f$, added to the
   *   per-atom torque by this class in a `fix external` callback (stock
   *   `fix langevin ... omega yes` would damp the spin toward zero, and
   *   fixes Gamma_R / Gamma_T to the sphere's ratio);
   * - the field torque m x H through `fix efield` (point dipoles without
   *   charge: torque only, no net force).
   *
   * Measurements (sampling phase): M of Eq. (4.14) and its components along
   * x, y, theta, theta - pi/2 and |M| with block-average standard errors, the
   * mean spin, the streaming velocity profile, the translational and
   * rotational temperatures, clusters by the energy criterion of Sec. 4.1
   * (ClusterAnalysis) with C_avg of Eq. (4.15) and the size distribution.
   * Writes magnetization.csv, clusters.csv, cluster_sizes.csv,
   * velocity_profile.csv, summary.json, particles-NNNN.vtp + particles.pvd
   * and LAMMPS' log.lammps into the output directory.
   */
  class ParticleStudy
  {
  public:
    /**
     * The study on `mpi_communicator`; its screen output (on the
     * communicator's first rank) goes to `screen`.
     */
    ParticleStudy(const MPI_Comm            mpi_communicator,
                  const ParticleParameters &parameters,
                  const std::string        &scene_name,
                  const OutputParameters   &output,
                  std::ostream             &screen = std::cout);
    ~ParticleStudy();

    /** A measured mean with the standard error of its block means. */
    struct Estimate
    {
      double mean           = 0;
      double standard_error = 0;
    };

    /** The headline figures of a finished run (all over M_sat). */
    struct Result
    {
      Estimate m_x, m_y, m_theta, m_perpendicular, m_magnitude, spin,
        cluster_size;
      /** The Langevin law and MMF2 for the same system. */
      double langevin_law = 0, mmf2 = 0;
      double ms_per_step = 0;
      /**
       * The run stopped after a restart (Checkpoint/Stop after step): the
       * figures above are not set, and running the scene again continues
       * it.
       */
      bool stopped = false;
      /** The wall time of the earlier pieces of a resumed run (s). */
      double wall_time_before_resume = 0;
    };

    /**
     * Check, on every rank, that a checkpoint in `directory` (if `p`
     * resumes) belongs to the run of `p`: an InputError naming the first
     * entry that differs if not. The run does it itself; a ladder checks
     * all its points before the first starts.
     */
    static void
    check_checkpoint(const ParticleParameters &p, const std::string &directory);

    /**
     * Run the study, write its files and return its figures. With
     * Checkpoint/Interval > 0 LAMMPS' restart file and the samples so far
     * go to <Output directory>/checkpoint/ every so many steps (replaced
     * atomically, removed at the end); a run finding one there continues
     * from it (Checkpoint/Resume), on any number of ranks.
     */
    Result
    run();

  private:
    struct Implementation;
    std::unique_ptr<Implementation> implementation;
  };
} // namespace ferroslosh

#endif
