#ifndef ferroslosh_coupling_resonance_search_h
#define ferroslosh_coupling_resonance_search_h

#include <functional>
#include <map>
#include <vector>

namespace ferroslosh
{
  /**
   * The adaptive search for the resonance of a harvester (chapter 3: the
   * frequency of the largest EMF RMS, f_res and eps_max of Figs. 3.2c-d),
   * independent of what computes the response: it asks for frequencies and
   * is given each one's response, in batches, so that a study can run a
   * batch spread over MPI ranks and resume from the points it has on disk.
   *
   * 1. Coarse scan: `n_scan_points` frequencies evenly spaced (spacing h_0)
   *    over [(1 - s) f_c, (1 + s) f_c], f_c the linear first mode of Eq.
   *    (3.1) (linear_first_mode_frequency()), s = `relative_span`. While the
   *    highest point is at an end of the scan, the scan grows by one point
   *    beyond that end (at most `max_extensions` times per end).
   * 2. Candidates: every interior local maximum of the scan whose response
   *    is at least `candidate_ratio` times the highest one. Refining each
   *    (not just the highest scan point) keeps a narrow first-mode peak that
   *    fell between two scan points from losing to the lower internal
   *    resonance near 1.5 Hz (Sec. 2.3.2.1), whose shoulder a scan point
   *    may happen to hit.
   * 3. Refinement of every candidate at once by bracket halving: with the
   *    best point f_b and its neighbours f_b -/+ h, run the midpoints f_b
   *    -/+ h/2; the best of the five points and its neighbours are the new
   *    bracket of half width h/2. Each stage is a batch of two points per
   *    candidate. It ends when h <= `tolerance`.
   * 4. The resonance: the candidate with the largest computed response;
   *    its frequency is the vertex of the parabola through its bracket
   *    (clamped to the bracket), its maximum the largest computed response.
   *    For a response with a single maximum inside the final bracket the
   *    true peak lies within h <= `tolerance` of the best point, and so of
   *    the vertex.
   *
   * Frequencies are rounded to 1e-4 Hz (the precision of the point folders
   * of FrequencySweep::point_directory()); a response that is not finite (a
   * failed point) counts as lower than any other.
   */
  class ResonanceSearch
  {
  public:
    /** The search's settings (section `Study` of a scene). */
    struct Settings
    {
      /** f_c (Hz), the centre of the scan. */
      double centre_frequency = 1;
      /** s: the scan covers [(1 - s) f_c, (1 + s) f_c]. */
      double       relative_span = 0.25;
      unsigned int n_scan_points = 9;
      /** Final half width of the bracket around the resonance (Hz). */
      double tolerance = 0.02;
      /** Scan maxima at least this fraction of the highest are refined. */
      double candidate_ratio = 0.5;
      /** Points the scan may grow by beyond each end. */
      unsigned int max_extensions = 4;
    };

    explicit ResonanceSearch(const Settings &settings);

    /**
     * The first sloshing mode of Eq. (3.1), in Hz:
     * \f[ \omega_1^2 = \left(g k_1 + \frac{\sigma}{\rho} k_1^3\right)
     *     \tanh(k_1 D), \quad k_1 = \frac{\pi}{L_t} . \f]
     */
    static double
    linear_first_mode_frequency(const double tank_length,
                                const double fill_depth,
                                const double gravity,
                                const double surface_tension,
                                const double density);

    /** A frequency rounded to the search's resolution (1e-4 Hz). */
    static double
    round_frequency(const double frequency);

    /** The frequencies of the current batch that have no result yet;
     * empty once the search is finished. */
    std::vector<double>
    next_frequencies() const;

    /** The response at `frequency` (one of next_frequencies(), or any
     * other: it is kept and used if the search asks for it later). When
     * the batch is complete, the search moves to its next batch. */
    void
    add_result(const double frequency, const double response);

    bool
    finished() const;

    /** The resonance frequency (Hz), once finished. */
    double
    resonance_frequency() const;

    /** The largest computed response and the frequency it was computed at,
     * once finished. */
    double
    maximum_response() const;
    double
    maximum_frequency() const;

    /** True if the largest response lies at an end of the scan after all
     * its extensions (the resonance is then that end, not refined). */
    bool
    peak_at_scan_end() const;

    /** The number of refinement candidates and of batches so far. */
    unsigned int
    n_candidates() const;
    unsigned int
    n_batches() const;

    /** Every result given so far, by frequency. */
    const std::map<double, double> &
    results() const;

    /** A guess of the points still to run (for a progress line). */
    unsigned int
    n_evaluations_left() const;

    /** Run the whole search serially with `response`; returns the
     * resonance frequency. */
    double
    run(const std::function<double(double)> &response);

  private:
    /** A refinement bracket: its best point in the middle. */
    struct Bracket
    {
      double lower, best, upper;
    };

    /** The response at a frequency given, -inf if it is not finite. */
    double
    value(const double frequency) const;

    /** Every point of the current batch has its result: go on. */
    void
    advance();

    /** After the scan (with its extensions): the candidates. */
    void
    start_refinement();

    /** The result once every bracket is narrow enough. */
    void
    finish();

    const Settings           settings;
    std::map<double, double> evaluated;
    /** The scan, ascending. */
    std::vector<double>  scan;
    unsigned int         n_lower_extensions = 0, n_upper_extensions = 0;
    std::vector<Bracket> brackets;
    /** The frequencies of the current batch. */
    std::vector<double> batch;
    unsigned int        batches     = 0;
    bool                is_finished = false, at_scan_end = false;
    double              resonance = 0, maximum = 0, maximum_at = 0;
  };
} // namespace ferroslosh

#endif
