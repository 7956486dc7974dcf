// InterfaceTracker's surface tension: the curvature by height functions
// (Sec. 2.2.2.4, Fig. 2.9) with the parabola fit where they fail, and the
// sharp surface tension force from it (the rest of the class in
// interface_tracker.cc).

#include <ferroslosh/interface/interface_tracker.h>
#include <ferroslosh/interface/plic.h>

#include <deal.II/base/exceptions.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <vector>

#include "vof_cells.h"

namespace ferroslosh
{
  using internal::is_partial;
  using internal::snap_tolerance;



  template <int dim>
  bool
  InterfaceTracker<dim>::column_height(const unsigned int direction,
                                       const int          along,
                                       const int          across,
                                       const int          gas_side,
                                       double            &position) const
  {
    // A column of the tank along `direction` through cell `along`, extended
    // cell by cell (at most 3 each way: the adaptive asymmetric stencils of
    // Fig. 2.9a) until it reaches an empty cell on the gas side and a full
    // cell on the fluid side; its height (2.81) is the sum of f h.
    const int    n_along  = direction == 0 ? nx : ny;
    const int    n_across = direction == 0 ? ny : nx;
    const double h        = direction == 0 ? dx : dy;
    // Vertical columns run across x, which may be periodic; horizontal
    // ones stop at the seam (the other fits take over).
    const int across_index = direction == 1 ? column_index(across) : across;
    if (across_index < 0 || across_index >= n_across)
      return false;
    const auto f = [&](const int p) {
      return direction == 0 ? volume_fraction[p + nx * across_index] :
                              volume_fraction[across_index + nx * p];
    };
    const double f0  = f(along);
    double       sum = f0;
    bool         gas = f0 <= snap_tolerance;
    for (int m = 1; !gas && m <= 3; ++m)
      {
        const int p = along + m * gas_side;
        if (p < 0 || p >= n_along)
          return false;
        sum += f(p);
        gas = f(p) <= snap_tolerance;
      }
    if (!gas)
      return false;
    bool fluid      = f0 >= 1 - snap_tolerance;
    int  fluid_cell = along;
    for (int m = 1; !fluid && m <= 3; ++m)
      {
        const int p = along - m * gas_side;
        if (p < 0 || p >= n_along)
          return false;
        sum += f(p);
        fluid      = f(p) >= 1 - snap_tolerance;
        fluid_cell = p;
      }
    if (!fluid)
      return false;
    const double start = origin[direction];
    position           = gas_side > 0 ? start + fluid_cell * h + sum * h :
                                        start + (fluid_cell + 1) * h - sum * h;
    return true;
  }



  template <int dim>
  bool
  InterfaceTracker<dim>::height_function_curvature(
    const unsigned int         direction,
    const int                  i,
    const int                  j,
    const Tensor<1, 2>        &n,
    double                    &kappa,
    std::vector<Tensor<1, 2>> &points) const
  {
    if (n[direction] == 0)
      return false;
    const int    gas_side = n[direction] > 0 ? 1 : -1;
    const int    along    = direction == 0 ? i : j;
    const int    across   = direction == 0 ? j : i;
    const double h_across = direction == 0 ? dy : dx;
    double       height[3];
    bool         all = true;
    for (int k = -1; k <= 1; ++k)
      {
        if (!column_height(direction,
                           along,
                           across + k,
                           gas_side,
                           height[k + 1]))
          {
            all = false;
            continue;
          }
        Tensor<1, 2> point;
        point[direction] = height[k + 1];
        point[1 - direction] =
          origin[1 - direction] + (across + k + 0.5) * h_across;
        points.push_back(point);
      }
    if (!all)
      return false;
    // (2.82) by central differences; the sign makes a droplet positive.
    const double difference = (height[2] - height[0]) / (2 * h_across);
    const double second_difference =
      (height[2] - 2 * height[1] + height[0]) / (h_across * h_across);
    double slope = difference, second = second_difference;
    if (corrected_heights)
      {
        // The heights are column averages: the differences are h' +
        // (5/24) h_xxx dx^2 and h'' + (1/8) h_xxxx dx^2 to fourth order.
        // h_xxx and h_xxxx are taken from the osculating circle (kappa
        // constant): h_xxx = 3 h' h''^2 / q, h_xxxx = 3 h''^3 / q +
        // 6 h' h'' h_xxx / q - 6 h'^2 h''^3 / q^2 with q = 1 + h'^2; two
        // fixed-point passes.
        const double dx2 = h_across * h_across;
        for (unsigned int pass = 0; pass < 2; ++pass)
          {
            const double q     = 1 + slope * slope;
            const double third = 3 * slope * second * second / q;
            const double fourth =
              3 * std::pow(second, 3) / q + 6 * slope * second * third / q -
              6 * slope * slope * std::pow(second, 3) / (q * q);
            slope  = difference - 5. / 24. * third * dx2;
            second = second_difference - fourth * dx2 / 8;
          }
      }
    kappa = -gas_side * second / std::pow(1 + slope * slope, 1.5);
    return true;
  }



  template <int dim>
  Tensor<1, 2>
  InterfaceTracker<dim>::segment_centre(const unsigned int c) const
  {
    std::array<double, 4> ends;
    const unsigned int    i = c % nx, j = c / nx;
    Tensor<1, 2>          centre;
    centre[0] = origin[0] + (i + 0.5) * dx;
    centre[1] = origin[1] + (j + 0.5) * dy;
    if (Plic::segment(normal[c][0],
                      normal[c][1],
                      line_constant[c],
                      dx,
                      dy,
                      ends))
      {
        centre[0] = origin[0] + i * dx + 0.5 * (ends[0] + ends[2]);
        centre[1] = origin[1] + j * dy + 0.5 * (ends[1] + ends[3]);
      }
    return centre;
  }



  template <int dim>
  bool
  InterfaceTracker<dim>::fit_parabola(const unsigned int               c,
                                      const std::vector<Tensor<1, 2>> &points,
                                      double &kappa) const
  {
    // Steps 2-3: the frame R = [o, i', m] at the segment centre.
    const Tensor<1, 2> o = segment_centre(c);
    Tensor<1, 2>       m;
    m[0] = normal[c][0];
    m[1] = normal[c][1];
    const Tensor<1, 2> t({-m[1], m[0]});

    // Step 1: at least 3 mutually independent positions (|x_i - x_j| >=
    // Delta), counted greedily in the order along the interface so that
    // points 0.7 Delta apart on a diagonal do not hide the others.
    const double              delta = std::min(dx, dy);
    std::vector<Tensor<1, 2>> sorted(points);
    std::sort(sorted.begin(),
              sorted.end(),
              [&](const Tensor<1, 2> &p, const Tensor<1, 2> &q) {
                return (p - o) * t < (q - o) * t;
              });
    std::vector<Tensor<1, 2>> independent;
    for (const auto &p : sorted)
      if (std::all_of(independent.begin(),
                      independent.end(),
                      [&](const Tensor<1, 2> &q) {
                        return (p - q).norm() >= delta * (1 - 1e-10);
                      }))
        independent.push_back(p);
    if (independent.size() < 3)
      return false;

    // Steps 4-5: the least squares parabola (2.83)-(2.84) through all the
    // positions and its curvature (2.85) at o.
    double a[3][3] = {{0, 0, 0}, {0, 0, 0}, {0, 0, 0}};
    double b[3]    = {0, 0, 0};
    for (const auto &p : points)
      {
        const double x = (p - o) * t / delta, y = (p - o) * m / delta;
        const double basis[3] = {x * x, x, 1.};
        for (unsigned int r = 0; r < 3; ++r)
          {
            for (unsigned int s = 0; s < 3; ++s)
              a[r][s] += basis[r] * basis[s];
            b[r] += basis[r] * y;
          }
      }
    // Gaussian elimination with partial pivoting on the 3x3 system.
    for (unsigned int col = 0; col < 3; ++col)
      {
        unsigned int pivot = col;
        for (unsigned int r = col + 1; r < 3; ++r)
          if (std::abs(a[r][col]) > std::abs(a[pivot][col]))
            pivot = r;
        if (!(std::abs(a[pivot][col]) > 1e-12))
          return false;
        std::swap(a[col], a[pivot]);
        std::swap(b[col], b[pivot]);
        for (unsigned int r = col + 1; r < 3; ++r)
          {
            const double factor = a[r][col] / a[col][col];
            for (unsigned int s = col; s < 3; ++s)
              a[r][s] -= factor * a[col][s];
            b[r] -= factor * b[col];
          }
      }
    double coefficient[3];
    for (int r = 2; r >= 0; --r)
      {
        double sum = b[r];
        for (unsigned int s = r + 1; s < 3; ++s)
          sum -= a[r][s] * coefficient[s];
        coefficient[r] = sum / a[r][r];
      }
    // The fit was in units of delta: a0 scales as 1/delta.
    kappa = -2 * coefficient[0] / delta /
            std::pow(1 + coefficient[1] * coefficient[1], 1.5);
    return std::isfinite(kappa);
  }



  template <int dim>
  typename InterfaceTracker<dim>::CurvatureStatistics
  InterfaceTracker<dim>::compute_curvature()
  {
    CurvatureStatistics       statistics;
    std::vector<Tensor<1, 2>> points;
    curvature_location.resize(volume_fraction.size());
    const auto unit_normal = [&](const unsigned int c) {
      return Tensor<1, 2>({normal[c][0], normal[c][1]});
    };

    // Pass 1: height functions, the direction best aligned with the normal
    // first, then the other (Sec. 2.2.2.4).
    std::vector<unsigned char> from_heights(volume_fraction.size(), 0);
    for (unsigned int j = 0; j < ny; ++j)
      for (unsigned int i = 0; i < nx; ++i)
        {
          const unsigned int c = i + nx * j;
          curvature[c]         = 0;
          if (!is_partial(volume_fraction[c]))
            continue;
          ++statistics.interface_cells;
          const Tensor<1, 2> n       = unit_normal(c);
          const unsigned int primary = std::abs(n[1]) >= std::abs(n[0]) ? 1 : 0;
          double             kappa   = 0;
          points.clear();
          if (height_function_curvature(primary, i, j, n, kappa, points) ||
              height_function_curvature(1 - primary, i, j, n, kappa, points))
            {
              curvature[c]    = kappa;
              from_heights[c] = 1;
              // The central column's interface point, where (2.82) holds.
              curvature_location[c] = points[points.size() - 2];
              ++statistics.height_function;
            }
        }

    // Pass 2, where both directions failed (typically a cell cut near a
    // corner by a 45 degree interface, whose neighbouring column needs more
    // than 3 cells): the mean of the height-function curvatures of the
    // 3x3 block, as Popinet's solvers do, then the fits of (2.83)-(2.85)
    // through the heights of both directions and through the segment
    // centres, and zero only when all fail.
    for (unsigned int j = 0; j < ny; ++j)
      for (unsigned int i = 0; i < nx; ++i)
        {
          const unsigned int c = i + nx * j;
          if (!is_partial(volume_fraction[c]) || from_heights[c])
            continue;
          curvature_location[c]     = segment_centre(c);
          double       sum          = 0;
          unsigned int n_neighbours = 0;
          for (int b = -1; b <= 1; ++b)
            for (int a = -1; a <= 1; ++a)
              {
                const int ia = column_index(i + a), jb = j + b;
                if (ia >= 0 && jb >= 0 && jb < static_cast<int>(ny) &&
                    from_heights[ia + nx * jb])
                  {
                    sum += curvature[ia + nx * jb];
                    ++n_neighbours;
                  }
              }
          if (n_neighbours > 0)
            {
              curvature[c] = sum / n_neighbours;
              ++statistics.averaged;
              continue;
            }

          const Tensor<1, 2> n     = unit_normal(c);
          double             kappa = 0;
          points.clear();
          for (const unsigned int direction : {0u, 1u})
            {
              height_function_curvature(direction, i, j, n, kappa, points);
              // The next columns on either side, for a well-posed fit.
              if (n[direction] != 0)
                for (const int k : {-2, 2})
                  {
                    const int    along    = direction == 0 ? i : j;
                    const int    across   = (direction == 0 ? j : i) + k;
                    const double h_across = direction == 0 ? dy : dx;
                    double       position;
                    if (column_height(direction,
                                      along,
                                      across,
                                      n[direction] > 0 ? 1 : -1,
                                      position))
                      {
                        Tensor<1, 2> point;
                        point[direction] = position;
                        point[1 - direction] =
                          origin[1 - direction] + (across + 0.5) * h_across;
                        points.push_back(point);
                      }
                  }
            }
          if (fit_parabola(c, points, kappa))
            {
              curvature[c] = kappa;
              ++statistics.parabola_heights;
              continue;
            }
          points.clear();
          for (const auto &[k, shift] : interface_neighbours(i, j))
            {
              Tensor<1, 2> x = segment_centre(k);
              x[0] += shift;
              points.push_back(x);
            }
          if (fit_parabola(c, points, kappa))
            {
              curvature[c] = kappa;
              ++statistics.parabola_centres;
            }
          else
            ++statistics.failed;
        }
    return statistics;
  }



  // ------------------------------------------------------- surface tension



  template <int dim>
  std::vector<double>
  InterfaceTracker<dim>::force_curvature() const
  {
    const std::vector<double> heaviside = nodal_heaviside();
    std::vector<double>       kappa(volume_fraction.size(), 0.);
    for (unsigned int j = 0; j < ny; ++j)
      for (unsigned int i = 0; i < nx; ++i)
        {
          const unsigned int c = i + nx * j;
          if (is_partial(volume_fraction[c]))
            {
              kappa[c] = curvature[c];
              continue;
            }
          // Only cells where H varies carry a force.
          if (!heaviside_varies(heaviside, i, j))
            continue;
          const auto neighbours = interface_neighbours(i, j);
          double     sum        = 0;
          for (const auto &neighbour : neighbours)
            sum += curvature[neighbour.first];
          kappa[c] = neighbours.empty() ? 0. : sum / neighbours.size();
        }
    return kappa;
  }



  template <int dim>
  std::vector<Tensor<1, dim>>
  InterfaceTracker<dim>::force_positions() const
  {
    const std::vector<double>   heaviside = nodal_heaviside();
    std::vector<Tensor<1, dim>> position(volume_fraction.size());
    const auto H = [&](const unsigned int i, const unsigned int j) {
      return heaviside[i + (nx + 1) * j];
    };
    for (unsigned int j = 0; j < ny; ++j)
      for (unsigned int i = 0; i < nx; ++i)
        {
          const unsigned int c     = i + nx * j;
          const auto         store = [&](const Tensor<1, 2> &x) {
            position[c][0] = x[0];
            position[c][1] = x[1];
          };
          if (is_partial(volume_fraction[c]))
            {
              store(segment_centre(c));
              continue;
            }
          if (!heaviside_varies(heaviside, i, j))
            continue;
          const auto   neighbours = interface_neighbours(i, j);
          Tensor<1, 2> sum;
          for (const auto &[k, shift] : neighbours)
            {
              Tensor<1, 2> x = segment_centre(k);
              x[0] += shift;
              sum += x;
            }
          if (!neighbours.empty())
            {
              store(sum / static_cast<double>(neighbours.size()));
              continue;
            }
          // No interface cell around: the interface lies on a cell face.
          const double h00 = H(i, j), h10 = H(i + 1, j), h01 = H(i, j + 1),
                       h11 = H(i + 1, j + 1);
          Tensor<1, 2> gradient, x;
          gradient[0]            = (h10 + h11 - h00 - h01) / (2 * dx);
          gradient[1]            = (h01 + h11 - h00 - h10) / (2 * dy);
          const double centre_H  = 0.25 * (h00 + h10 + h01 + h11);
          x[0]                   = origin[0] + (i + 0.5) * dx;
          x[1]                   = origin[1] + (j + 0.5) * dy;
          const double magnitude = gradient.norm_square();
          if (magnitude > 0)
            x += (0.5 - centre_H) / magnitude * gradient;
          store(x);
        }
    return position;
  }



  template <int dim>
  std::vector<Tensor<1, dim>>
  InterfaceTracker<dim>::surface_tension_force(
    const double surface_tension) const
  {
    const std::vector<double>   heaviside = nodal_heaviside();
    const std::vector<double>   kappa     = force_curvature();
    std::vector<Tensor<1, dim>> force(volume_fraction.size());
    const auto H = [&](const unsigned int i, const unsigned int j) {
      return heaviside[i + (nx + 1) * j];
    };
    for (unsigned int j = 0; j < ny; ++j)
      for (unsigned int i = 0; i < nx; ++i)
        {
          // grad H of the bilinear interpolant at the centre: its cell mean.
          Tensor<1, dim> gradient;
          gradient[0] =
            (H(i + 1, j) + H(i + 1, j + 1) - H(i, j) - H(i, j + 1)) / (2 * dx);
          gradient[1] =
            (H(i, j + 1) + H(i + 1, j + 1) - H(i, j) - H(i + 1, j)) / (2 * dy);
          const unsigned int c = i + nx * j;
          force[c]             = surface_tension * kappa[c] * gradient;
        }
    return force;
  }



  // --------------------------------------------------------------- queries



  // The members of this file only: the class is instantiated in
  // interface_tracker.cc.
#define FERROSLOSH_INSTANTIATE(dim)                                            \
  template bool InterfaceTracker<dim>::column_height(const unsigned int,       \
                                                     const int,                \
                                                     const int,                \
                                                     const int,                \
                                                     double &) const;          \
  template bool InterfaceTracker<dim>::height_function_curvature(              \
    const unsigned int,                                                        \
    const int,                                                                 \
    const int,                                                                 \
    const Tensor<1, 2> &,                                                      \
    double &,                                                                  \
    std::vector<Tensor<1, 2>> &) const;                                        \
  template Tensor<1, 2> InterfaceTracker<dim>::segment_centre(                 \
    const unsigned int) const;                                                 \
  template bool InterfaceTracker<dim>::fit_parabola(                           \
    const unsigned int,                                                        \
    const std::vector<Tensor<1, 2>> &,                                         \
    double &) const;                                                           \
  template InterfaceTracker<dim>::CurvatureStatistics                          \
                               InterfaceTracker<dim>::compute_curvature();     \
  template std::vector<double> InterfaceTracker<dim>::force_curvature() const; \
  template std::vector<Tensor<1, dim>>                                         \
  InterfaceTracker<dim>::force_positions() const;                              \
  template std::vector<Tensor<1, dim>>                                         \
  InterfaceTracker<dim>::surface_tension_force(const double) const;
  FERROSLOSH_INSTANTIATE(2)
  FERROSLOSH_INSTANTIATE(3)
#undef FERROSLOSH_INSTANTIATE
} // namespace ferroslosh
