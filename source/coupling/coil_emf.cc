#include <ferroslosh/coupling/coil_emf.h>

#include <deal.II/base/exceptions.h>

#include <algorithm>
#include <cmath>
#include <iomanip>
#include <limits>
#include <sstream>

namespace ferroslosh
{
  namespace
  {
    /** The RMS of a record that does not cover its window. */
    std::array<double, 2>
    no_rms()
    {
      return {{std::numeric_limits<double>::quiet_NaN(),
               std::numeric_limits<double>::quiet_NaN()}};
    }
  } // namespace



  CoilEmf::CoilEmf(const double rms_start, const double rms_end)
    : rms_start(rms_start)
    , rms_end(rms_end)
  {
    AssertThrow(rms_start < rms_end,
                dealii::ExcMessage("The RMS window of the EMF is empty."));
  }



  void
  CoilEmf::add(const double time, const std::array<double, 2> &linkage)
  {
    AssertThrow(times.empty() || time > times.back(),
                dealii::ExcMessage("CoilEmf: times must increase (" +
                                   std::to_string(time) + " after " +
                                   std::to_string(times.back()) + ")."));
    times.push_back(time);
    linkages.push_back(linkage);
  }



  std::array<double, 2>
  CoilEmf::rms() const
  {
    // The loop lands on the window's ends up to round-off in the sum of
    // the steps: a relative slack of 1e-9 of the window.
    const double slack = 1e-9 * (rms_end - rms_start);
    if (times.empty() || times.back() < rms_end - slack)
      return no_rms();
    std::array<double, 2> sum      = {{0, 0}};
    double                duration = 0;
    for (unsigned int n = 0; n + 1 < times.size(); ++n)
      if (times[n] >= rms_start - slack && times[n + 1] <= rms_end + slack)
        {
          const double dt = times[n + 1] - times[n];
          duration += dt;
          for (unsigned int w = 0; w < 2; ++w)
            sum[w] += std::pow(linkages[n + 1][w] - linkages[n][w], 2) / dt;
        }
    if (duration <= 0)
      return no_rms();
    return {{std::sqrt(sum[0] / duration), std::sqrt(sum[1] / duration)}};
  }



  std::array<double, 2>
  CoilEmf::rms_resampled(const std::uint64_t n_intervals) const
  {
    AssertThrow(n_intervals >= 1,
                dealii::ExcMessage("CoilEmf: resampling needs at least one "
                                   "interval."));
    const double slack = 1e-9 * (rms_end - rms_start);
    if (times.size() < 2 || times.front() > rms_start + slack ||
        times.back() < rms_end - slack)
      return no_rms();
    const double h = (rms_end - rms_start) / n_intervals;
    // The linkage at t, linear between the samples; `n` only moves
    // forward, as the resampled times increase.
    unsigned int n       = 0;
    const auto   linkage = [&](const double t) {
      while (n + 2 < times.size() && times[n + 1] < t)
        ++n;
      const double theta =
        std::clamp((t - times[n]) / (times[n + 1] - times[n]), 0., 1.);
      return std::array<double, 2>{
        {(1 - theta) * linkages[n][0] + theta * linkages[n + 1][0],
         (1 - theta) * linkages[n][1] + theta * linkages[n + 1][1]}};
    };
    std::array<double, 2> sum      = {{0, 0}};
    std::array<double, 2> previous = linkage(rms_start);
    for (std::uint64_t k = 1; k <= n_intervals; ++k)
      {
        const auto next =
          linkage(k == n_intervals ? rms_end : rms_start + k * h);
        for (unsigned int w = 0; w < 2; ++w)
          sum[w] += std::pow((next[w] - previous[w]) / h, 2);
        previous = next;
      }
    return {{std::sqrt(sum[0] / n_intervals), std::sqrt(sum[1] / n_intervals)}};
  }



  std::array<double, 2>
  CoilEmf::peak() const
  {
    std::array<double, 2> result = {{0, 0}};
    for (unsigned int n = 0; n + 1 < times.size(); ++n)
      for (unsigned int w = 0; w < 2; ++w)
        result[w] = std::max(result[w],
                             std::abs(linkages[n + 1][w] - linkages[n][w]) /
                               (times[n + 1] - times[n]));
    return result;
  }



  std::string
  CoilEmf::emf_csv() const
  {
    std::ostringstream csv;
    csv << "# EMF (V) of the horizontal and vertical windings at the half "
           "steps, Eqs. (2.14), (2.16); t in s\n"
        << "t,emf_horizontal,emf_vertical\n"
        << std::scientific << std::setprecision(10);
    for (unsigned int n = 0; n + 1 < times.size(); ++n)
      {
        const double dt = times[n + 1] - times[n];
        csv << 0.5 * (times[n] + times[n + 1]) << ','
            << -(linkages[n + 1][0] - linkages[n][0]) / dt << ','
            << -(linkages[n + 1][1] - linkages[n][1]) / dt << '\n';
      }
    return csv.str();
  }



  std::string
  CoilEmf::linkage_csv() const
  {
    std::ostringstream csv;
    csv << "# flux linkage (Wb) of the horizontal winding, N W_t/H_t int "
           "B_y, and of the vertical one, N W_t/L_t int B_x (Eqs. 2.13, "
           "2.16); t in s\n"
        << "t,linkage_horizontal,linkage_vertical\n"
        << std::scientific << std::setprecision(14);
    for (unsigned int n = 0; n < times.size(); ++n)
      csv << times[n] << ',' << linkages[n][0] << ',' << linkages[n][1] << '\n';
    return csv.str();
  }



  unsigned int
  CoilEmf::n_samples() const
  {
    return times.size();
  }


  void
  CoilEmf::truncate(const unsigned int n)
  {
    AssertThrow(n <= times.size(),
                dealii::ExcMessage("CoilEmf: cannot keep " + std::to_string(n) +
                                   " of " + std::to_string(times.size()) +
                                   " samples."));
    times.resize(n);
    linkages.resize(n);
  }



  const std::vector<double> &
  CoilEmf::get_times() const
  {
    return times;
  }



  const std::vector<std::array<double, 2>> &
  CoilEmf::get_linkages() const
  {
    return linkages;
  }
} // namespace ferroslosh
