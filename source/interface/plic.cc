#include <ferroslosh/interface/plic.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <utility>

namespace ferroslosh
{
  namespace Plic
  {
    namespace
    {
      /** Length ratio of the wet part of an edge, clamped to [0, 1]. */
      double
      wet_ratio(const double wet_length_times_n, const double edge_times_n)
      {
        if (!(edge_times_n > 0))
          return wet_length_times_n > 0 ? 1. : 0.;
        return std::clamp(wet_length_times_n / edge_times_n, 0., 1.);
      }
    } // namespace



    double
    cut_area(double       nx,
             double       ny,
             double       alpha,
             const double dx,
             const double dy)
    {
      // Reflect the cell so that both normal components are >= 0
      // (Fig. 2.4): x -> dx - x turns n_x x <= alpha into
      // -n_x x <= alpha - n_x dx.
      if (nx < 0)
        {
          alpha -= nx * dx;
          nx = -nx;
        }
      if (ny < 0)
        {
          alpha -= ny * dy;
          ny = -ny;
        }
      const double a = nx * dx;
      const double b = ny * dy;
      if (alpha <= 0)
        return 0.;
      if (alpha >= a + b)
        return dx * dy;
      const double lower = std::min(a, b);
      const double upper = std::max(a, b);
      double       fraction;
      if (alpha <= lower) // (4-1): the triangle AEH
        fraction = alpha * alpha / (2 * a * b);
      else if (alpha <= upper) // (4-3), (4-4): a trapezoid
        fraction = (alpha - 0.5 * lower) / upper;
      else // (4-2): the cell minus the dry triangle
        {
          const double r = a + b - alpha;
          fraction       = 1. - r * r / (2 * a * b);
        }
      return fraction * dx * dy;
    }



    double
    line_constant(const double nx,
                  const double ny,
                  double       f,
                  const double dx,
                  const double dy)
    {
      f                  = std::clamp(f, 0., 1.);
      const double a     = std::abs(nx) * dx;
      const double b     = std::abs(ny) * dy;
      const double lower = std::min(a, b);
      const double upper = std::max(a, b);

      double alpha;
      if (f <= 0)
        alpha = 0;
      else if (f >= 1)
        alpha = a + b;
      else
        {
          // The critical volume fraction between the triangle and the
          // trapezoid: the triangle with alpha = min(a, b).
          const double critical = upper > 0 ? 0.5 * lower / upper : 0.;
          if (f <= critical) // (2.58)
            alpha = std::sqrt(2 * f * a * b);
          else if (f <= 1 - critical) // (2.69), (2.71)
            alpha = f * upper + 0.5 * lower;
          else // (2.64)
            alpha = a + b - std::sqrt(2 * (1 - f) * a * b);
        }
      // Undo the reflection of cut_area().
      if (nx < 0)
        alpha += nx * dx;
      if (ny < 0)
        alpha += ny * dy;
      return alpha;
    }



    std::array<double, 4>
    edge_wet_ratios(const double nx,
                    const double ny,
                    double       alpha,
                    const double dx,
                    const double dy)
    {
      if (nx < 0)
        alpha -= nx * dx;
      if (ny < 0)
        alpha -= ny * dy;
      const double a = std::abs(nx) * dx;
      const double b = std::abs(ny) * dy;
      // In the reflected cell the fluid touches the left and bottom edges
      // from the origin: left y <= alpha / n_y, bottom x <= alpha / n_x,
      // right y <= (alpha - a) / n_y, top x <= (alpha - b) / n_x.
      std::array<double, 4> ratios = {{wet_ratio(alpha, b),
                                       wet_ratio(alpha - a, b),
                                       wet_ratio(alpha, a),
                                       wet_ratio(alpha - b, a)}};
      if (nx < 0)
        std::swap(ratios[0], ratios[1]);
      if (ny < 0)
        std::swap(ratios[2], ratios[3]);
      return ratios;
    }



    double
    sub_rectangle_area(const double nx,
                       const double ny,
                       const double alpha,
                       const double x0,
                       const double x1,
                       const double y0,
                       const double y1)
    {
      return cut_area(nx, ny, alpha - nx * x0 - ny * y0, x1 - x0, y1 - y0);
    }



    bool
    segment(const double           nx,
            const double           ny,
            const double           alpha,
            const double           dx,
            const double           dy,
            std::array<double, 4> &ends)
    {
      const double norm2 = nx * nx + ny * ny;
      if (!(norm2 > 0))
        return false;
      // The line p(s) = p0 + s t with p0 its point nearest the origin and t
      // along it, clipped to the cell (Liang-Barsky).
      const double p0[2]   = {alpha * nx / norm2, alpha * ny / norm2};
      const double t[2]    = {-ny, nx};
      const double size[2] = {dx, dy};
      double       s_min   = -std::numeric_limits<double>::infinity();
      double       s_max   = std::numeric_limits<double>::infinity();
      for (unsigned int d = 0; d < 2; ++d)
        {
          if (t[d] == 0)
            {
              if (p0[d] < 0 || p0[d] > size[d])
                return false;
              continue;
            }
          double s0 = -p0[d] / t[d];
          double s1 = (size[d] - p0[d]) / t[d];
          if (s0 > s1)
            std::swap(s0, s1);
          s_min = std::max(s_min, s0);
          s_max = std::min(s_max, s1);
        }
      if (!(s_max > s_min))
        return false;
      ends = {{p0[0] + s_min * t[0],
               p0[1] + s_min * t[1],
               p0[0] + s_max * t[0],
               p0[1] + s_max * t[1]}};
      return true;
    }
  } // namespace Plic
} // namespace ferroslosh
