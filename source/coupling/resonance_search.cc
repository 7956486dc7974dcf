#include <ferroslosh/coupling/resonance_search.h>

#include <deal.II/base/exceptions.h>

#include <algorithm>
#include <cmath>
#include <limits>

namespace ferroslosh
{
  using namespace dealii;

  namespace
  {
    /** The resolution of the frequencies (Hz). */
    const double resolution = 1e-4;

    /** Stages of bracket halving from half width h to the tolerance. */
    unsigned int
    n_stages(const double half_width, const double tolerance)
    {
      return half_width > tolerance ?
               static_cast<unsigned int>(
                 std::ceil(std::log2(half_width / tolerance) - 1e-9)) :
               0;
    }

    /** The vertex of the parabola through three points x0 < x1 < x2, in
     * [x0, x2]; x1 if the parabola does not open downwards. */
    double
    parabola_vertex(const double x0,
                    const double y0,
                    const double x1,
                    const double y1,
                    const double x2,
                    const double y2)
    {
      const double d = (x0 - x1) * (x0 - x2) * (x1 - x2);
      const double a = (x2 * (y1 - y0) + x1 * (y0 - y2) + x0 * (y2 - y1)) / d;
      const double b =
        (x2 * x2 * (y0 - y1) + x1 * x1 * (y2 - y0) + x0 * x0 * (y1 - y2)) / d;
      if (!(a < 0) || !std::isfinite(b))
        return x1;
      return std::clamp(-b / (2 * a), x0, x2);
    }
  } // namespace



  ResonanceSearch::ResonanceSearch(const Settings &settings)
    : settings(settings)
  {
    AssertThrow(settings.centre_frequency > 0 && settings.relative_span > 0 &&
                  settings.relative_span < 1 && settings.n_scan_points >= 3 &&
                  settings.tolerance >= resolution &&
                  settings.candidate_ratio >= 0 &&
                  settings.candidate_ratio <= 1,
                ExcMessage("ResonanceSearch: a centre frequency > 0, a "
                           "relative span in (0, 1), at least 3 scan points, "
                           "a tolerance >= 1e-4 Hz and a candidate ratio in "
                           "[0, 1]."));
    const double lower =
      settings.centre_frequency * (1 - settings.relative_span);
    const double spacing = 2 * settings.relative_span *
                           settings.centre_frequency /
                           (settings.n_scan_points - 1);
    for (unsigned int i = 0; i < settings.n_scan_points; ++i)
      scan.push_back(round_frequency(lower + i * spacing));
    batch   = scan;
    batches = 1;
  }



  double
  ResonanceSearch::linear_first_mode_frequency(const double tank_length,
                                               const double fill_depth,
                                               const double gravity,
                                               const double surface_tension,
                                               const double density)
  {
    const double k = M_PI / tank_length;
    const double omega_squared =
      (gravity * k + surface_tension / density * k * k * k) *
      std::tanh(k * fill_depth);
    return std::sqrt(omega_squared) / (2 * M_PI);
  }



  double
  ResonanceSearch::round_frequency(const double frequency)
  {
    return std::round(frequency / resolution) * resolution;
  }



  double
  ResonanceSearch::value(const double frequency) const
  {
    const auto p = evaluated.find(frequency);
    Assert(p != evaluated.end(), ExcInternalError());
    return std::isfinite(p->second) ? p->second :
                                      -std::numeric_limits<double>::infinity();
  }



  std::vector<double>
  ResonanceSearch::next_frequencies() const
  {
    std::vector<double> missing;
    for (const double f : batch)
      if (evaluated.find(f) == evaluated.end() &&
          std::find(missing.begin(), missing.end(), f) == missing.end())
        missing.push_back(f);
    return missing;
  }



  void
  ResonanceSearch::add_result(const double frequency, const double response)
  {
    evaluated[round_frequency(frequency)] = response;
    while (!is_finished && next_frequencies().empty())
      advance();
  }



  void
  ResonanceSearch::advance()
  {
    if (brackets.empty())
      {
        // The scan (and its extensions) is complete: grow it past an end
        // that holds the highest point, else start refining.
        const double spacing = scan[1] - scan[0];
        unsigned int best    = 0;
        for (unsigned int i = 1; i < scan.size(); ++i)
          if (value(scan[i]) > value(scan[best]))
            best = i;
        const double below = round_frequency(scan.front() - spacing);
        if (best == 0 && std::isfinite(value(scan[0])) &&
            n_lower_extensions < settings.max_extensions && below > 0)
          {
            ++n_lower_extensions;
            scan.insert(scan.begin(), below);
            batch = {below};
            ++batches;
            return;
          }
        if (best == scan.size() - 1 && std::isfinite(value(scan[best])) &&
            n_upper_extensions < settings.max_extensions)
          {
            ++n_upper_extensions;
            scan.push_back(round_frequency(scan.back() + spacing));
            batch = {scan.back()};
            ++batches;
            return;
          }
        start_refinement();
        return;
      }

    // A refinement stage is complete: each bracket that was refined
    // shrinks around the best of its five points.
    std::vector<double> next;
    for (auto &bracket : brackets)
      {
        const double below =
          round_frequency(0.5 * (bracket.lower + bracket.best));
        const double above =
          round_frequency(0.5 * (bracket.best + bracket.upper));
        if (std::find(batch.begin(), batch.end(), below) == batch.end())
          continue; // narrow enough already
        const double points[5] = {bracket.lower,
                                  below,
                                  bracket.best,
                                  above,
                                  bracket.upper};
        unsigned int k         = 2;
        for (const unsigned int j : {1u, 3u})
          if (value(points[j]) > value(points[k]))
            k = j;
        bracket = {points[k - 1], points[k], points[k + 1]};
      }
    batch.clear();
    for (const auto &bracket : brackets)
      {
        const double below =
          round_frequency(0.5 * (bracket.lower + bracket.best));
        const double above =
          round_frequency(0.5 * (bracket.best + bracket.upper));
        const bool wide =
          std::max(bracket.best - bracket.lower, bracket.upper - bracket.best) >
          settings.tolerance + 1e-9;
        // At the resolution of 1e-4 Hz a bracket cannot shrink further.
        if (wide && below > bracket.lower && below < bracket.best &&
            above > bracket.best && above < bracket.upper)
          {
            next.push_back(below);
            next.push_back(above);
          }
      }
    if (next.empty())
      {
        finish();
        return;
      }
    batch = next;
    ++batches;
  }



  void
  ResonanceSearch::start_refinement()
  {
    unsigned int best = 0;
    for (unsigned int i = 1; i < scan.size(); ++i)
      if (value(scan[i]) > value(scan[best]))
        best = i;
    const double highest = value(scan[best]);
    if (!std::isfinite(highest) || best == 0 || best == scan.size() - 1)
      {
        // Every point failed, or the peak lies beyond the grown scan.
        at_scan_end = std::isfinite(highest);
        is_finished = true;
        batch.clear();
        resonance  = scan[best];
        maximum_at = scan[best];
        maximum    = evaluated[scan[best]];
        return;
      }
    const double threshold =
      highest > 0 ? settings.candidate_ratio * highest : highest;
    for (unsigned int i = 1; i + 1 < scan.size(); ++i)
      {
        const double v = value(scan[i]);
        if (v > value(scan[i - 1]) && v >= value(scan[i + 1]) && v >= threshold)
          brackets.push_back({scan[i - 1], scan[i], scan[i + 1]});
      }
    Assert(!brackets.empty(), ExcInternalError());

    // The first stage: the midpoints of every bracket (advance() checks
    // which brackets are still wider than the tolerance).
    batch.clear();
    for (const auto &bracket : brackets)
      if (std::max(bracket.best - bracket.lower, bracket.upper - bracket.best) >
          settings.tolerance + 1e-9)
        {
          const double below =
            round_frequency(0.5 * (bracket.lower + bracket.best));
          const double above =
            round_frequency(0.5 * (bracket.best + bracket.upper));
          if (below > bracket.lower && above < bracket.upper)
            {
              batch.push_back(below);
              batch.push_back(above);
            }
        }
    if (batch.empty())
      finish();
    else
      ++batches;
  }



  void
  ResonanceSearch::finish()
  {
    is_finished = true;
    batch.clear();
    const Bracket *best = &brackets.front();
    for (const auto &bracket : brackets)
      if (value(bracket.best) > value(best->best))
        best = &bracket;
    resonance  = parabola_vertex(best->lower,
                                value(best->lower),
                                best->best,
                                value(best->best),
                                best->upper,
                                value(best->upper));
    maximum_at = best->best;
    maximum    = evaluated[best->best];
  }



  bool
  ResonanceSearch::finished() const
  {
    return is_finished;
  }



  double
  ResonanceSearch::resonance_frequency() const
  {
    Assert(is_finished, ExcMessage("The search is not finished."));
    return resonance;
  }



  double
  ResonanceSearch::maximum_response() const
  {
    Assert(is_finished, ExcMessage("The search is not finished."));
    return maximum;
  }



  double
  ResonanceSearch::maximum_frequency() const
  {
    Assert(is_finished, ExcMessage("The search is not finished."));
    return maximum_at;
  }



  bool
  ResonanceSearch::peak_at_scan_end() const
  {
    return at_scan_end;
  }



  unsigned int
  ResonanceSearch::n_candidates() const
  {
    return brackets.size();
  }



  unsigned int
  ResonanceSearch::n_batches() const
  {
    return batches;
  }



  const std::map<double, double> &
  ResonanceSearch::results() const
  {
    return evaluated;
  }



  unsigned int
  ResonanceSearch::n_evaluations_left() const
  {
    if (is_finished)
      return 0;
    unsigned int left = next_frequencies().size();
    if (brackets.empty())
      return left + 2 * n_stages(scan[1] - scan[0], settings.tolerance);
    for (const auto &bracket : brackets)
      left += 2 * n_stages(0.5 * std::max(bracket.best - bracket.lower,
                                          bracket.upper - bracket.best),
                           settings.tolerance);
    return left;
  }



  double
  ResonanceSearch::run(const std::function<double(double)> &response)
  {
    while (!is_finished)
      for (const double f : next_frequencies())
        add_result(f, response(f));
    return resonance;
  }
} // namespace ferroslosh
