// The state and the helpers that particle_study.cc (set-up and the run),
// particle_study_checkpoint.cc (restarts) and particle_study_report.cc (the
// block averages and the summary) share. Internal: not installed, not part
// of the interface.
#ifndef ferroslosh_source_particles_particle_study_implementation_h
#define ferroslosh_source_particles_particle_study_implementation_h

#include <ferroslosh/core/checkpoint.h>
#include <ferroslosh/core/output_writer.h>
#include <ferroslosh/particles/cluster_analysis.h>
#include <ferroslosh/particles/particle_study.h>

#include <array>
#include <cstdint>
#include <random>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

namespace ferroslosh
{
  namespace internal
  {
    inline constexpr double pi         = 3.14159265358979323846;
    inline constexpr double wca_factor = 1.12246204830937298; // 2^(1/6)

    /**
     * The rotational Langevin bath, Eq. (4.11): every step, after the forces
     * (LAMMPS zeroed the torques in this step's force_clear() and
     * nve/sphere integrates them in final_integrate()), add
     * -Gamma_R (omega - Omega) + xi_R to each particle's torque.
     */
    struct RotationalBath
    {
      void                            *lammps      = nullptr;
      double                           vorticity_z = 0;
      std::array<double, 3>            friction    = {{0, 0, 0}}; // by type
      std::array<double, 3>            noise       = {{0, 0, 0}}; // by type
      std::mt19937_64                  generator;
      std::normal_distribution<double> normal;
    };

    /** The `fix external` callback that applies a RotationalBath. */
    void
    rotational_bath_callback(void    *context,
                             int64_t  step,
                             int      nlocal,
                             int     *ids,
                             double **x,
                             double **external_force);

    /**
     * Read the checkpoint in `directory` (on every rank) and check that it
     * belongs to the run of `p`; false if there is none or `p` does not
     * resume. Throws an InputError naming the first entry that differs.
     */
    bool
    read_particle_checkpoint(const ParticleParameters &p,
                             const std::string        &directory,
                             Archive                  &shared);

    /** Throw `message` on every rank if `ok` is false on any. */
    void
    require_on_all_ranks(const MPI_Comm     communicator,
                         const bool         ok,
                         const std::string &message);

    /** `value` in fixed notation with `digits` decimals. */
    std::string
    fixed(const double value, const unsigned int digits = 4);

    /** "mean +- standard error", both with `digits` decimals. */
    std::string
    with_error(const ParticleStudy::Estimate &e, const unsigned int digits = 4);
  } // namespace internal



  /** What the study holds: LAMMPS, the bath, the samples, the outputs. */
  struct ParticleStudy::Implementation
  {
    Implementation(const MPI_Comm            mpi_communicator,
                   const ParticleParameters &parameters,
                   const std::string        &scene_name,
                   const OutputParameters   &output,
                   std::ostream             &screen);
    ~Implementation();

    void
    open_lammps();
    void
    command(const std::string &text);
    void
    create_system();
    void
    set_up_interactions();
    void
    begin_segment(const uint64_t first_step);
    void
    save_checkpoint(const double elapsed);
    bool
    load_checkpoint();
    void
    read_restart(const std::string &file);
    void
    run_steps(const unsigned int n_steps);
    void
    sample();
    void
    analyse_clusters();
    void
    write_snapshot();
    void
    gather(std::vector<std::array<double, 3>> &positions,
           std::vector<std::array<double, 3>> &dipoles,
           std::vector<std::array<double, 3>> &velocities,
           std::vector<int>                   &types);
    PeriodicBox
    box() const;
    /** The sampling phase's block estimates and the theory's values for
     * the same system (particle_study_report.cc). */
    struct Estimates;
    ParticleStudy::Result
    report();
    Estimates
    estimate() const;
    void
    print_estimates(const Estimates &e) const;
    void
    write_profiles();
    void
    write_summary(const Estimates &e);

    const MPI_Comm           mpi_communicator;
    const ParticleParameters p;
    const std::string        scene_name;
    const OutputParameters   output;
    const bool               root;
    std::ostream            &out;
    OutputWriter             writer;
    void                    *lammps = nullptr;
    internal::RotationalBath bath;
    uint64_t                 step           = 0;
    uint64_t                 total_steps    = 0;
    uint64_t                 run_start      = 0; // first step of the segment
    bool                     fixes_defined  = false;
    double                   wall_before    = 0; // of the pieces before
    bool                     first_run      = true;
    double                   saturation_sum = 0; // sum_i |m_i|
    double                   volume         = 0;
    std::array<double, 2>    direction      = {{0, 1}};

    // Per-sample observables: M_x, M_y, M_z (over M_sat), <omega_z>,
    // d<v_x>/dy, T_trans, T_rot.
    static constexpr unsigned int                  n_observables = 7;
    std::vector<std::array<double, n_observables>> samples;
    static constexpr unsigned int                  n_bins = 10;
    std::array<double, n_bins>         bin_velocity = {}, bin_count = {};
    std::vector<std::array<double, 4>> cluster_rows; // step, N_c, C_avg, bonds
    std::vector<double>                size_histogram; // summed over analyses
    unsigned int                       n_snapshots = 0;
    std::vector<std::pair<double, std::string>> snapshot_records;
    std::ostringstream                          magnetization_csv;
    double wall_equilibration = 0, wall_sampling = 0, wall_analysis = 0;
  };
} // namespace ferroslosh

#endif
