#ifndef ferroslosh_coupling_coil_emf_h
#define ferroslosh_coupling_coil_emf_h

#include <array>
#include <cstdint>
#include <string>
#include <vector>

namespace ferroslosh
{
  /**
   * Faraday's law for the two windings around the tank (Eqs. 2.12-2.19).
   * It records the flux linkage of each winding at every time step,
   * \f$\Lambda_h = N W_t/H_t \int B_y\,d\Omega\f$ (horizontal, 2.13) and
   * \f$\Lambda_v = N W_t/L_t \int B_x\,d\Omega\f$ (vertical, 2.16), and
   * gives the EMF at the half steps by the central difference
   * \f[
   *   \varepsilon^{n+1/2} = -\frac{\Lambda^{n+1} - \Lambda^n}{t^{n+1} - t^n}
   *   \qquad (2.14), (2.16)
   * \f]
   * and its RMS over the window \f$[t^{N_1}, t^{N_2}]\f$ of whole
   * excitation cycles,
   * \f[
   *   \varepsilon^{rms} = \Big(\frac{1}{t^{N_2} - t^{N_1}}
   *   \sum_{n=N_1}^{N_2-1} (\varepsilon^{n+1/2})^2 (t^{n+1} - t^n)
   *   \Big)^{1/2} \qquad (2.18)-(2.19).
   * \f]
   * The time loop lands on the window's ends (CoupledHarvester clips its
   * steps there), so the sum covers the window exactly.
   */
  class CoilEmf
  {
  public:
    /** Windings, in the order of every array here. */
    static constexpr unsigned int horizontal = 0, vertical = 1;

    /** The RMS window [start, end] (s), start < end. */
    CoilEmf(const double rms_start, const double rms_end);

    /** Record the flux linkages (Wb) of both windings at `time`, after
     * the last recorded time. */
    void
    add(const double time, const std::array<double, 2> &linkage);

    /** The EMF RMS (V) of each winding over the window; NaN while the
     * record does not reach the window's end. */
    std::array<double, 2>
    rms() const;

    /**
     * The EMF RMS (V) of each winding over the window with the linkage
     * first resampled: taken linear between the recorded steps at the
     * n_intervals + 1 equally spaced times from the window's start to its
     * end, the EMF is the central difference over each interval h = window
     * / n_intervals. A low-pass at about 1/(2 h): the RMS of the slosh
     * without the linkage's changes from one step to the next. For a
     * sinusoid of frequency f over whole cycles, sampled at least 3 times
     * per cycle, it is rms() of steps h: the exact RMS times sinc(pi f h).
     * NaN while the record does not cover the window; n_intervals >= 1.
     */
    std::array<double, 2>
    rms_resampled(const std::uint64_t n_intervals) const;

    /** The largest |EMF| (V) of each winding over the whole record. */
    std::array<double, 2>
    peak() const;

    /** Half-step times and EMFs: "t,emf_horizontal,emf_vertical". */
    std::string
    emf_csv() const;

    /** Step times and flux linkages: "t,linkage_horizontal,..." */
    std::string
    linkage_csv() const;

    unsigned int
    n_samples() const;

    /** Keep the first n samples only (a rejected time step takes its
     * sample back), n <= n_samples(). */
    void
    truncate(const unsigned int n);

    /** The recorded times and linkages (a checkpoint re-adds them). */
    const std::vector<double> &
    get_times() const;
    const std::vector<std::array<double, 2>> &
    get_linkages() const;

  private:
    const double                       rms_start;
    const double                       rms_end;
    std::vector<double>                times;
    std::vector<std::array<double, 2>> linkages;
  };
} // namespace ferroslosh

#endif
