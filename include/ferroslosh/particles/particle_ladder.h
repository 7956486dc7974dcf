#ifndef ferroslosh_particles_particle_ladder_h
#define ferroslosh_particles_particle_ladder_h

#include <ferroslosh/core/parameters.h>
#include <ferroslosh/particles/particle_parameters.h>
#include <ferroslosh/particles/particle_study.h>

#include <iostream>
#include <mpi.h>
#include <string>
#include <vector>

namespace ferroslosh
{
  /**
   * A ladder of independent particle runs: the values of one entry of the
   * `Particles` section (`Ladder entry`, `Ladder values`), each with
   * `Replicas` independent replicas (seeds `Random seed` + 7919 k).
   *
   * The points are spread over the ranks of the communicator: with P ranks
   * and K points to run, min(P, K) groups of ranks are split off
   * (MPI_Comm_split), each runs its share of the points one after the
   * other, a point distributed over the group's ranks by LAMMPS. Each point
   * runs in its own folder `<entry>_<value>[_r<k>]/` with its screen output
   * in `log.txt` and writes `point.csv` last (atomically): a rerun of the
   * same command skips the points that have it.
   *
   * At the end the first rank writes `ladder.csv` (one row per point),
   * `ladder_mean.csv` (per value: the mean over the replicas, the standard
   * error from their spread and the combined block error) and
   * `summary.json`.
   */
  class ParticleLadder
  {
  public:
    ParticleLadder(const MPI_Comm            mpi_communicator,
                   const ParticleParameters &parameters,
                   const std::string        &scene_name,
                   const OutputParameters   &output,
                   std::ostream             &screen = std::cout);

    /**
     * Run the points not done yet and write the tables. Progress (a line per
     * finished point, from the first rank of each group) and the final table
     * (first rank) go to `screen`.
     */
    void
    run();

    /** One finished point. */
    struct Point
    {
      double                value   = 0;
      unsigned int          replica = 0;
      ParticleStudy::Result result;
      double                wall_time = 0;
    };

  private:
    std::string
    point_directory(const double value, const unsigned int replica) const;

    bool
    read_point(const double       value,
               const unsigned int replica,
               Point             &point) const;

    Point
    run_point(const MPI_Comm     communicator,
              const double       value,
              const unsigned int replica) const;

    void
    write_tables(const std::vector<Point> &points,
                 const unsigned int        n_computed) const;

    const MPI_Comm           mpi_communicator;
    const ParticleParameters parameters;
    const std::string        scene_name;
    const OutputParameters   output;
    std::ostream            &screen;
    /** The entry varied and its values (a single run: alpha, one value). */
    ParticleParameters::LadderEntry entry;
    std::vector<double>             values;
  };
} // namespace ferroslosh

#endif
