// The resonance search (ResonanceSearch) on synthetic responses with known
// peaks, without any flow run:
// 1. Eq. (3.1) for the 12.7 cm tank with 2.5 cm of EFH3 (the centre of the
//    chapter-3 scans), against the closed form evaluated here by hand.
// 2. A narrow first-mode peak between two scan points and a lower, broader
//    peak near 1.5 Hz (the internal resonance of Sec. 2.3.2.1) that the
//    coarse scan hits on its top: the search must find the first within its
//    tolerance; refining only the highest scan point (candidate ratio 1)
//    would end at the lower peak, which the test prints too.
// 3. A single peak beyond the upper end of the scan: the scan grows until
//    it brackets it.
// 4. Results given in advance (a resumed study) are used, not asked again.
// Each case prints the evaluations it needed.

#include <ferroslosh/coupling/resonance_search.h>

#include <cmath>
#include <iomanip>
#include <iostream>

#include "../tests.h"

using namespace dealii;
using namespace ferroslosh;

namespace
{
  double
  lorentzian(const double f, const double centre, const double width)
  {
    const double x = (f - centre) / width;
    return 1. / (1. + x * x);
  }

  void
  report(const std::string     &name,
         const ResonanceSearch &search,
         const double           true_peak,
         const double           tolerance,
         const unsigned int     n_calls)
  {
    const double error = std::abs(search.resonance_frequency() - true_peak);
    deallog << name << ": resonance " << std::fixed << std::setprecision(4)
            << search.resonance_frequency() << " Hz (true " << true_peak
            << " Hz), best point " << search.maximum_frequency()
            << " Hz, maximum " << search.maximum_response() << ", error "
            << (error <= tolerance ? "within" : "OUTSIDE") << " the tolerance "
            << tolerance << " Hz; " << n_calls << " evaluations, "
            << search.results().size() << " results, " << search.n_batches()
            << " batches, " << search.n_candidates() << " candidate(s)"
            << (search.peak_at_scan_end() ? ", at the scan end" : "")
            << std::endl;
  }
} // namespace

int
main()
{
  initlog();

  // 1. Eq. (3.1): (g k + sigma/rho k^3) tanh(k D), k = pi / L.
  const double L = 0.127, D = 0.025, g = 9.81, sigma = 0.02415, rho = 1420;
  const double k = M_PI / L;
  const double by_hand =
    std::sqrt((g * k + sigma / rho * k * k * k) * std::tanh(k * D)) /
    (2 * M_PI);
  const double f1 =
    ResonanceSearch::linear_first_mode_frequency(L, D, g, sigma, rho);
  deallog << "Eq. (3.1), L_t = 12.7 cm, D = 2.5 cm: f_1 = " << std::fixed
          << std::setprecision(6) << f1 << " Hz, by hand " << by_hand << " Hz"
          << std::endl;

  ResonanceSearch::Settings settings;
  settings.centre_frequency = f1;
  settings.relative_span    = 0.25;
  settings.n_scan_points    = 9;
  settings.tolerance        = 0.02;
  settings.candidate_ratio  = 0.5;

  // 2. The first mode at 1.79 Hz, narrow; the internal resonance at
  // 1.50 Hz, lower and broader; a small background.
  const double first = 1.79, internal = 1.50;
  const auto   two_peaks = [&](const double f) {
    return 1.0 * lorentzian(f, first, 0.025) +
           0.35 * lorentzian(f, internal, 0.05) + 0.02;
  };
  {
    unsigned int    n_calls = 0;
    ResonanceSearch search(settings);
    search.run([&](const double f) {
      ++n_calls;
      return two_peaks(f);
    });
    report("two peaks", search, first, settings.tolerance, n_calls);
    deallog << "  scan and refinement points:";
    for (const auto &[f, response] : search.results())
      deallog << ' ' << std::setprecision(4) << f;
    deallog << std::endl;
  }
  {
    ResonanceSearch::Settings naive = settings;
    naive.candidate_ratio           = 1;
    unsigned int    n_calls         = 0;
    ResonanceSearch search(naive);
    search.run([&](const double f) {
      ++n_calls;
      return two_peaks(f);
    });
    report("two peaks, only the highest scan point refined",
           search,
           first,
           settings.tolerance,
           n_calls);
  }

  // 3. One peak at 2.6 Hz, above the scan's end at 1.25 f_1 = 2.30 Hz.
  {
    unsigned int    n_calls = 0;
    ResonanceSearch search(settings);
    search.run([&](const double f) {
      ++n_calls;
      return lorentzian(f, 2.6, 0.2);
    });
    report("peak beyond the scan", search, 2.6, settings.tolerance, n_calls);
  }

  // 3b. A tighter tolerance on a smooth peak: the vertex of the last
  // parabola lands far inside the tolerance.
  {
    ResonanceSearch::Settings fine = settings;
    fine.tolerance                 = 0.002;
    unsigned int    n_calls        = 0;
    ResonanceSearch search(fine);
    search.run([&](const double f) {
      ++n_calls;
      return lorentzian(f, 1.8123, 0.15);
    });
    report("smooth peak, 0.002 Hz", search, 1.8123, fine.tolerance, n_calls);
  }

  // 4. A resumed search: the scan's results are there before it starts;
  // it asks only for the refinement points.
  {
    ResonanceSearch search(settings);
    for (const double f : search.next_frequencies())
      search.add_result(f, two_peaks(f));
    unsigned int n_calls = 0;
    search.run([&](const double f) {
      ++n_calls;
      return two_peaks(f);
    });
    report("resumed after the scan",
           search,
           first,
           settings.tolerance,
           n_calls);
  }
}
