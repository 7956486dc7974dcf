#ifndef ferroslosh_coupling_frequency_sweep_h
#define ferroslosh_coupling_frequency_sweep_h

#include <ferroslosh/coupling/harvester_parameters.h>

#include <deal.II/base/mpi.h>

#include <limits>
#include <string>
#include <vector>

namespace ferroslosh
{
  /**
   * A frequency sweep (Sec. 2.3.2, Figs. 2.15-2.18): every frequency of
   * <Excitation/Frequencies> is a CoupledHarvester run from rest in its
   * own folder `<Output directory>/f<frequency>`. The frequencies are
   * spread over the ranks (longest runs first, each on its own rank, so the
   * results are those of the serial sweep); each finished point writes its
   * point.csv last and atomically, and a sweep run again skips the points
   * that have one. Rank 0 then writes sweep.csv, summary.json (the
   * resonance and the largest EMF of each winding) and sweep.png.
   */
  class FrequencySweep
  {
  public:
    FrequencySweep(const MPI_Comm             mpi_communicator,
                   const HarvesterParameters &parameters);

    /** Run the sweep; returns the number of points that failed (they are
     * NaN in sweep.csv and are retried by the next run). While a point is
     * stopped after its checkpoint, no sweep files are written. */
    unsigned int
    run();

    /** The folder of one frequency's run (Hz to 4 decimals). */
    static std::string
    point_directory(const std::string &sweep_directory, const double frequency);

    /** One frequency's results, as point.csv holds them. */
    struct Point
    {
      double       frequency          = 0;
      double       emf_rms_horizontal = 0;
      double       emf_rms_vertical   = 0;
      double       peak_elevation     = 0;
      unsigned int steps              = 0;
      double       wall_time          = 0;
      /** EMF RMS (V) from the linkage resampled <Excitation/EMF samples
       * per cycle> times per cycle (NaN when that is 0, and in a point.csv
       * written before 2026-12-23). */
      double emf_rms_resampled_horizontal =
        std::numeric_limits<double>::quiet_NaN();
      double emf_rms_resampled_vertical =
        std::numeric_limits<double>::quiet_NaN();
      /** CPU time (s) of the process that ran the point, over its last
       * segment only if it was resumed from a checkpoint (NaN in a
       * point.csv written before 2026-12-25). */
      double cpu_time = std::numeric_limits<double>::quiet_NaN();
      /** Stopped after a checkpoint (Checkpoint/Stop after step): not
       * done, no point.csv. */
      bool stopped = false;
    };

    /** Run the scene `parameters` at one frequency on `communicator` in
     * point_directory(<Output directory>, frequency), its screen output in
     * log.txt there, and write its point.csv last (unless it stopped after
     * a checkpoint). A failed run's error is rethrown. Also the design
     * study's points (DesignStudy). */
    static Point
    run_point(const MPI_Comm             communicator,
              const HarvesterParameters &parameters,
              const double               frequency);

    /** The point.csv of a frequency in `sweep_directory`, if it is there
     * and is that frequency's. */
    static bool
    read_point(const std::string &sweep_directory,
               const double       frequency,
               Point             &point);

  private:
    void
    write_sweep(const std::vector<Point> &points,
                const unsigned int        n_computed) const;

    const MPI_Comm            mpi_communicator;
    const HarvesterParameters parameters;
    const std::vector<double> frequencies;
  };
} // namespace ferroslosh

#endif
