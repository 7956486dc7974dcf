// CoilEmf on a prescribed flux history, against its exact discrete values:
// Lambda(t) = L0 sin(w t) sampled every dt gives the half-step EMF
//   -(Lambda^{n+1} - Lambda^n)/dt = -L0 w cos(w t^{n+1/2}) sinc(w dt / 2)
// exactly (Eq. 2.14), and over whole cycles with an integer number of steps
// per cycle the RMS (2.18) of that is exactly L0 w sinc(w dt / 2) / sqrt(2).
// (The check reads emf.csv, whose 10-digit times limit it to ~1e-8.)
// Also a linear flux history (constant EMF, exact for any steps) with
// uneven steps, and the window: a record short of the window's end gives NaN.
// The resampled RMS (CoilEmf::rms_resampled): the same sinusoid with a
// step-to-step alternation +-eps added to its samples, resampled at 20 times
// per cycle (every second sample, all of one sign), gives the exact RMS of
// steps h = 2 dt, L0 w sinc(w h / 2) / sqrt(2), while the per-step RMS
// carries the alternation (2 eps / dt); the ramp resampled from uneven
// steps gives its rate, at a resampled time between two steps as well, with
// the records changing otherwise outside the window.

#include <ferroslosh/coupling/coil_emf.h>

#include <deal.II/base/numbers.h>

#include <cmath>
#include <sstream>

#include "../tests.h"

using namespace dealii;
using namespace ferroslosh;

int
main()
{
  initlog();
  const double       L0 = 2.5e-3, f = 1.9, w = 2 * dealii::numbers::PI * f;
  const unsigned int steps_per_cycle = 40;
  const double       dt              = 1 / (f * steps_per_cycle);
  // Window cycles 3..12; the vertical winding carries -2 Lambda.
  CoilEmf emf(3 / f, 12 / f);
  double  worst_sample = 0;
  for (unsigned int n = 0; n <= 12 * steps_per_cycle; ++n)
    emf.add(n * dt,
            {{L0 * std::sin(w * n * dt), -2 * L0 * std::sin(w * n * dt)}});
  const double       sinc = std::sin(w * dt / 2) / (w * dt / 2);
  std::istringstream csv(emf.emf_csv());
  std::string        line;
  std::getline(csv, line);
  std::getline(csv, line);
  while (std::getline(csv, line))
    {
      double t, h, v;
      char   comma;
      std::istringstream(line) >> t >> comma >> h >> comma >> v;
      const double exact = -L0 * w * std::cos(w * t) * sinc;
      worst_sample =
        std::max({worst_sample, std::abs(h - exact), std::abs(v + 2 * exact)});
    }
  const double rms_exact = L0 * w * sinc / std::sqrt(2.);
  const auto   rms       = emf.rms();
  deallog << "half-step EMF, largest error relative to the amplitude: "
          << (worst_sample / (L0 * w) < 1e-7 ? "below 1e-7" : "LARGE")
          << std::endl
          << "RMS horizontal / exact - 1: "
          << (std::abs(rms[0] / rms_exact - 1) < 1e-12 ? "below 1e-12" :
                                                         "LARGE")
          << std::endl
          << "RMS vertical / (2 exact) - 1: "
          << (std::abs(rms[1] / (2 * rms_exact) - 1) < 1e-12 ? "below 1e-12" :
                                                               "LARGE")
          << std::endl
          << "RMS horizontal = " << 1e3 * rms[0] << " mV" << std::endl;

  // Linear flux with uneven steps: EMF = -rate exactly, RMS = |rate|, over
  // the window [0.1, 0.9]; outside it the flux changes at the rate 1, which
  // neither RMS may pick up.
  CoilEmf      ramp(0.1, 0.9);
  const double rate    = 0.37;
  const auto   outside = [](const double t) {
    return t < 0.1 ? t - 0.1 : (t > 0.9 ? t - 0.9 : 0.);
  };
  for (const double t : {0., 0.05, 0.1, 0.15, 0.3, 0.32, 0.6, 0.9, 0.95, 1.})
    ramp.add(t, {{rate * t + outside(t), -rate * t - (1 - rate) * outside(t)}});
  deallog << "linear flux, uneven steps: RMS " << ramp.rms()[0] << ", "
          << ramp.rms()[1] << " (exact " << rate << ")" << std::endl;

  CoilEmf short_record(0., 1.);
  short_record.add(0., {{0, 0}});
  short_record.add(0.5, {{1, 1}});
  deallog << "record short of the window: RMS is "
          << (std::isnan(short_record.rms()[0]) ? "NaN" : "a number")
          << ", resampled "
          << (std::isnan(short_record.rms_resampled(4)[0]) ? "NaN" : "a number")
          << std::endl;

  // The alternation is 1e-2 of the amplitude: its per-step EMF, 2 eps / dt,
  // is 2e-2 L0 / dt, about 0.13 L0 w, which the per-step RMS carries. The
  // record runs over cycles 0-14 with three times the amplitude outside the
  // window 3-12, so that a window misplaced by any part of an interval
  // shows.
  CoilEmf      noisy(3 / f, 12 / f);
  const double eps = 1e-2 * L0;
  for (unsigned int n = 0; n <= 14 * steps_per_cycle; ++n)
    {
      const double jitter = (n % 2 == 0) ? eps : -eps;
      const double amplitude =
        (n < 3 * steps_per_cycle || n > 12 * steps_per_cycle) ? 3 * L0 : L0;
      noisy.add(n * dt,
                {{amplitude * std::sin(w * n * dt) + jitter,
                  -2 * amplitude * std::sin(w * n * dt) - jitter}});
    }
  const double h = 2 * dt;
  const double resampled_exact =
    L0 * w * std::sin(w * h / 2) / (w * h / 2) / std::sqrt(2.);
  const auto   resampled        = noisy.rms_resampled(9 * steps_per_cycle / 2);
  const double per_step_rms_err = noisy.rms()[0] / rms_exact - 1;
  deallog << "alternating +-eps: per-step RMS / exact - 1 = "
          << (per_step_rms_err > 1e-3 ? "above 1e-3" : "SMALL")
          << "; resampled at 20 per cycle, horizontal / exact - 1: "
          << (std::abs(resampled[0] / resampled_exact - 1) < 1e-12 ?
                "below 1e-12" :
                "LARGE")
          << ", vertical / (2 exact) - 1: "
          << (std::abs(resampled[1] / (2 * resampled_exact) - 1) < 1e-12 ?
                "below 1e-12" :
                "LARGE")
          << std::endl;
  deallog << "linear flux, uneven steps, resampled at 3 and 7 intervals: "
          << ramp.rms_resampled(3)[0] << ", " << ramp.rms_resampled(7)[1]
          << " (exact " << rate << ")" << std::endl;
}
