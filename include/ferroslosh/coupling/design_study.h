#ifndef ferroslosh_coupling_design_study_h
#define ferroslosh_coupling_design_study_h

#include <ferroslosh/coupling/frequency_sweep.h>
#include <ferroslosh/coupling/harvester_parameters.h>
#include <ferroslosh/coupling/resonance_search.h>

#include <deal.II/base/mpi.h>

#include <map>
#include <string>
#include <vector>

namespace ferroslosh
{
  /**
   * A parametric design study of chapter 3 (Sec. 3.1, Figs. 3.2-3.14;
   * doc/design_study.md): the entry <Study/Entry> of a harvester scene takes
   * each of the <Study/Values>; for each value a ResonanceSearch around the
   * first linear sloshing mode of Eq. (3.1) for that value's geometry finds
   * the resonant frequency and the largest EMF RMS of the winding(s)
   * <Study/Winding>.
   *
   * Every point is a CoupledHarvester run from rest, as a FrequencySweep
   * point, in `<Output directory>/v<value>/f<frequency>`; the searches of
   * all values advance together, batch by batch, and each batch's points
   * are spread over the MPI ranks (each point on one rank, the longest
   * first, so the results are those of the serial study). A point with a
   * point.csv is not run again, and a value with its value.csv is done: a
   * study run again resumes. Each value writes its frequency curve
   * (`v<value>/curve.csv`, the columns of sweep.csv) and value.csv; rank 0
   * then writes study.csv, summary.json and study.png (f_res and eps_max
   * against the value for both windings, and the curves, as Figs. 3.2a-d).
   *
   * All values' parameters are built (the entry set, the scene parsed
   * again) in the constructor: an unknown entry, a value outside the
   * entry's range or one that the scene refuses stops the study before
   * any point runs, with an InputError naming the entry.
   */
  class DesignStudy
  {
  public:
    /** Read the scene `filename` and build every value's parameters. */
    DesignStudy(const MPI_Comm mpi_communicator, const std::string &filename);

    /** Run the study; returns the number of points that failed (0 when
     * every point finished or stopped after its checkpoint). */
    unsigned int
    run();

    /** The folder of one value's points: `<study_directory>/v<value>`,
     * the value as written in <Study/Values>. */
    static std::string
    value_directory(const std::string &study_directory,
                    const std::string &value);

  private:
    /** One value's result, a row of study.csv (and its value.csv). */
    struct Result
    {
      /** Per winding (CoilEmf::horizontal, vertical): the resonant
       * frequency (Hz; NaN for a winding not searched) and the largest EMF
       * RMS of the points run (V). */
      double resonance[2] = {0, 0};
      double emf_max[2]   = {0, 0};
      /** The peak elevation (m) of the point with the largest EMF of the
       * first winding searched. */
      double       peak_elevation = 0;
      unsigned int n_points       = 0;
      unsigned int steps          = 0;
      double       wall_time      = 0;
      /** ok, `peak at scan end`, or `N failed`. */
      std::string status = "ok";
    };

    /** One value of the study. */
    struct Value
    {
      std::string         text;
      double              number;
      HarvesterParameters parameters;
      /** One search per winding searched, and the winding of each. */
      std::vector<ResonanceSearch> searches;
      std::vector<unsigned int>    windings;
      /** The points run or read so far, by frequency. */
      std::map<double, FrequencySweep::Point> points;
      unsigned int                            n_failed = 0;
      bool                                    done     = false;
      Result                                  result;
    };

    /** The scene with <Study/Entry> = `value`, parsed (InputError naming
     * the entry if it is unknown or the value outside its range). */
    HarvesterParameters
    value_parameters(const std::string &value) const;

    /** Give the searches of `value` the point at `frequency`. */
    void
    add_point(Value &value, const FrequencySweep::Point &point) const;

    /** Feed every value's searches from the point.csv files on disk;
     * returns the (value, frequency) pairs still to run. */
    std::vector<std::pair<unsigned int, double>>
    pending_points();

    /** Run the points of one batch over the ranks; returns how many
     * stopped after their checkpoint. */
    unsigned int
    run_batch(const std::vector<std::pair<unsigned int, double>> &batch);

    /** A value whose searches are finished: its result, curve.csv and
     * (without failed points) value.csv. */
    void
    finish_value(Value &value) const;

    /** value.csv of a value done by an earlier run, if it is there. */
    bool
    read_value(Value &value) const;

    void
    write_study() const;

    const MPI_Comm      mpi_communicator;
    const std::string   filename;
    HarvesterParameters parameters;
    std::vector<Value>  values;
    /** Points run by this process's study, and their wall time (s). */
    unsigned int n_points_run = 0;
  };
} // namespace ferroslosh

#endif
