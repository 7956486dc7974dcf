// InterfaceTracker: set-up, face velocities, normals and reconstruction,
// H(f) and the liquid bodies (the advection in interface_advection.cc, the
// surface tension in interface_surface_tension.cc).

#include <ferroslosh/interface/interface_tracker.h>
#include <ferroslosh/interface/plic.h>

#include <deal.II/base/exceptions.h>

#include <deal.II/lac/sparse_direct.h>
#include <deal.II/lac/vector.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <utility>

#include "vof_cells.h"

namespace ferroslosh
{
  using internal::is_partial;
  using internal::snap_tolerance;



  template <int dim>
  InterfaceTracker<dim>::InterfaceTracker(
    const TankBlock<dim>                &tank,
    const InterfaceParameters::Normal    normal_method,
    const InterfaceParameters::Curvature curvature_method)
    : tank(tank)
    , use_elvira(normal_method == InterfaceParameters::Normal::elvira)
    , corrected_heights(
        curvature_method ==
        InterfaceParameters::Curvature::corrected_height_function)
    , nx(tank.n_cells(0))
    , ny(tank.n_cells(1))
    , dx(tank.cell_size(0))
    , dy(tank.cell_size(1))
    , step_parity(0)
  {
    AssertThrow(dim == 2,
                ExcMessage("The InterfaceTracker (VOF) is implemented in 2-D "
                           "only; set <Scene/Dimension> = 2."));
    origin[0] = tank.box().get_boundary_points().first[0];
    origin[1] = tank.box().get_boundary_points().first[1];
    volume_fraction.assign(tank.n_cells(), 0.);
    normal.assign(tank.n_cells(), Tensor<1, dim>());
    line_constant.assign(tank.n_cells(), 0.);
    curvature.assign(tank.n_cells(), 0.);
    active.assign(tank.n_cells(), 0);
  }



  template <int dim>
  InterfaceTracker<dim>::~InterfaceTracker() = default;



  template <int dim>
  void
  InterfaceTracker<dim>::set_volume_fractions(
    const std::vector<double> &new_volume_fraction)
  {
    AssertDimension(new_volume_fraction.size(), volume_fraction.size());
    volume_fraction = new_volume_fraction;
    for (double &f : volume_fraction)
      f = std::clamp(f, 0., 1.);
    reconstruct();
    std::fill(curvature.begin(), curvature.end(), 0.);
  }



  template <int dim>
  unsigned int
  InterfaceTracker<dim>::n_advances() const
  {
    return step_parity;
  }



  template <int dim>
  void
  InterfaceTracker<dim>::set_n_advances(const unsigned int n)
  {
    step_parity = n;
  }



  template <int dim>
  const std::vector<double> &
  InterfaceTracker<dim>::get_volume_fractions() const
  {
    return volume_fraction;
  }



  template <int dim>
  const std::vector<double> &
  InterfaceTracker<dim>::get_curvature() const
  {
    return curvature;
  }



  template <int dim>
  const std::vector<Tensor<1, 2>> &
  InterfaceTracker<dim>::get_curvature_locations() const
  {
    return curvature_location;
  }



  template <int dim>
  const std::vector<Tensor<1, dim>> &
  InterfaceTracker<dim>::get_normals() const
  {
    return normal;
  }



  template <int dim>
  void
  InterfaceTracker<dim>::set_periodic_x(const bool periodic_x)
  {
    periodic = periodic_x;
    cell_laplacian.reset();
  }



  template <int dim>
  inline int
  InterfaceTracker<dim>::column_index(const int i) const
  {
    const int n = static_cast<int>(nx);
    if (periodic)
      return ((i % n) + n) % n;
    return i >= 0 && i < n ? i : -1;
  }



  template <int dim>
  inline double
  InterfaceTracker<dim>::image_shift(const int i) const
  {
    return periodic ? (i - column_index(i)) * dx : 0.;
  }



  template <int dim>
  std::vector<std::pair<unsigned int, double>>
  InterfaceTracker<dim>::interface_neighbours(const int i, const int j) const
  {
    std::vector<std::pair<unsigned int, double>> cells;
    for (int b = -1; b <= 1; ++b)
      for (int a = -1; a <= 1; ++a)
        {
          const int ia = column_index(i + a), jb = j + b;
          if (ia >= 0 && jb >= 0 && jb < static_cast<int>(ny) &&
              is_partial(volume_fraction[ia + nx * jb]))
            cells.emplace_back(ia + nx * jb, image_shift(i + a));
        }
    return cells;
  }



  template <int dim>
  bool
  InterfaceTracker<dim>::heaviside_varies(const std::vector<double> &heaviside,
                                          const unsigned int         i,
                                          const unsigned int         j) const
  {
    const double h00 = heaviside[i + (nx + 1) * j];
    return heaviside[i + 1 + (nx + 1) * j] != h00 ||
           heaviside[i + (nx + 1) * (j + 1)] != h00 ||
           heaviside[i + 1 + (nx + 1) * (j + 1)] != h00;
  }



  template <int dim>
  inline double
  InterfaceTracker<dim>::value(const int i, const int j) const
  {
    // Outside the tank the mirrored neighbour: the stencils of (2.52)-(2.54)
    // shrink to 2x3, 3x2 or 2x2 blocks with no difference across a wall.
    // Periodic in x: the image column.
    const int ic =
      periodic ? column_index(i) : std::clamp(i, 0, static_cast<int>(nx) - 1);
    const int jc = std::clamp(j, 0, static_cast<int>(ny) - 1);
    return volume_fraction[ic + nx * jc];
  }



  // ------------------------------------------------------------ velocities

  template <int dim>
  typename InterfaceTracker<dim>::FaceVelocities
  InterfaceTracker<dim>::make_face_velocities() const
  {
    FaceVelocities v;
    v.normal[0].assign((nx + 1) * ny, 0.);
    v.normal[1].assign(nx * (ny + 1), 0.);
    return v;
  }



  template <int dim>
  void
  InterfaceTracker<dim>::interpolate_velocity(
    const Function<dim> &velocity,
    FaceVelocities      &face_velocities) const
  {
    AssertDimension(velocity.n_components, dim);
    Point<dim> p;
    for (unsigned int j = 0; j < ny; ++j)
      for (unsigned int i = 0; i <= nx; ++i)
        {
          p[0] = origin[0] + i * dx;
          p[1] = origin[1] + (j + 0.5) * dy;
          face_velocities.normal[0][i + (nx + 1) * j] = velocity.value(p, 0);
        }
    for (unsigned int j = 0; j <= ny; ++j)
      for (unsigned int i = 0; i < nx; ++i)
        {
          p[0]                                  = origin[0] + (i + 0.5) * dx;
          p[1]                                  = origin[1] + j * dy;
          face_velocities.normal[1][i + nx * j] = velocity.value(p, 1);
        }
  }



  template <int dim>
  void
  InterfaceTracker<dim>::interpolate_stream_function(
    const Function<dim> &stream_function,
    FaceVelocities      &face_velocities) const
  {
    std::vector<double> psi((nx + 1) * (ny + 1));
    Point<dim>          p;
    for (unsigned int j = 0; j <= ny; ++j)
      for (unsigned int i = 0; i <= nx; ++i)
        {
          p[0]                  = origin[0] + i * dx;
          p[1]                  = origin[1] + j * dy;
          psi[i + (nx + 1) * j] = stream_function.value(p);
        }
    const auto vertex = [&](const unsigned int i, const unsigned int j) {
      return psi[i + (nx + 1) * j];
    };
    for (unsigned int j = 0; j < ny; ++j)
      for (unsigned int i = 0; i <= nx; ++i)
        face_velocities.normal[0][i + (nx + 1) * j] =
          (vertex(i, j + 1) - vertex(i, j)) / dy;
    for (unsigned int j = 0; j <= ny; ++j)
      for (unsigned int i = 0; i < nx; ++i)
        face_velocities.normal[1][i + nx * j] =
          -(vertex(i + 1, j) - vertex(i, j)) / dx;
  }



  template <int dim>
  double
  InterfaceTracker<dim>::courant_number(const FaceVelocities &face_velocities,
                                        const double          time_step,
                                        const std::vector<bool> *cells) const
  {
    const auto marked = [&](const int i, const int j) {
      return i >= 0 && j >= 0 && i < int(nx) && j < int(ny) &&
             (*cells)[i + nx * j];
    };
    double courant = 0;
    for (unsigned int j = 0; j < ny; ++j)
      for (unsigned int i = 0; i <= nx; ++i)
        if (!cells || marked(int(i) - 1, j) || marked(i, j) ||
            (periodic && (i == 0 || i == nx) &&
             (marked(0, j) || marked(nx - 1, j))))
          courant =
            std::max(courant,
                     std::abs(face_velocities.normal[0][i + (nx + 1) * j]) *
                       time_step / dx);
    for (unsigned int j = 0; j <= ny; ++j)
      for (unsigned int i = 0; i < nx; ++i)
        if (!cells || marked(i, int(j) - 1) || marked(i, j))
          courant = std::max(courant,
                             std::abs(face_velocities.normal[1][i + nx * j]) *
                               time_step / dy);
    return courant;
  }



  template <int dim>
  std::vector<bool>
  InterfaceTracker<dim>::near_fluid_cells() const
  {
    std::vector<bool> near(nx * ny, false);
    for (unsigned int j = 0; j < ny; ++j)
      for (unsigned int i = 0; i < nx; ++i)
        if (volume_fraction[i + nx * j] > 0)
          for (int b = int(j) - 1; b <= int(j) + 1; ++b)
            for (int a = int(i) - 1; a <= int(i) + 1; ++a)
              {
                int column = a;
                if (periodic)
                  column = (a + int(nx)) % int(nx);
                if (column >= 0 && column < int(nx) && b >= 0 && b < int(ny))
                  near[column + nx * b] = true;
              }
    return near;
  }



  // -------------------------------------------------------- reconstruction

  template <int dim>
  Tensor<1, 2>
  InterfaceTracker<dim>::youngs_normal(const int i, const int j) const
  {
    // Eqs. (2.52)-(2.54) on a uniform block: the mean of the four vertex
    // gradients, n = -grad f.
    Tensor<1, 2> n;
    n[0] =
      -((value(i + 1, j + 1) + 2 * value(i + 1, j) + value(i + 1, j - 1)) -
        (value(i - 1, j + 1) + 2 * value(i - 1, j) + value(i - 1, j - 1))) /
      (8 * dx);
    n[1] =
      -((value(i + 1, j + 1) + 2 * value(i, j + 1) + value(i - 1, j + 1)) -
        (value(i + 1, j - 1) + 2 * value(i, j - 1) + value(i - 1, j - 1))) /
      (8 * dy);
    return n;
  }



  template <int dim>
  Tensor<1, 2>
  InterfaceTracker<dim>::elvira_normal(const int           i,
                                       const int           j,
                                       const Tensor<1, 2> &youngs) const
  {
    // ELVIRA (Pilliod and Puckett): the candidate lines from backward,
    // central and forward differences of the column and row sums of the
    // 3x3 block; the one whose extension reproduces the block's volume
    // fractions best in the least-squares sense wins.
    double column[3], row[3];
    for (int k = -1; k <= 1; ++k)
      {
        column[k + 1] =
          value(i + k, j - 1) + value(i + k, j) + value(i + k, j + 1);
        row[k + 1] =
          value(i - 1, j + k) + value(i, j + k) + value(i + 1, j + k);
      }
    const double column_slopes[3] = {column[1] - column[0],
                                     0.5 * (column[2] - column[0]),
                                     column[2] - column[1]};
    const double row_slopes[3]    = {row[1] - row[0],
                                     0.5 * (row[2] - row[0]),
                                     row[2] - row[1]};

    std::vector<Tensor<1, 2>> candidates;
    const auto                signs = [](const double component) {
      return component > 0 ? std::vector<double>{1.} :
                            component < 0 ? std::vector<double>{-1.} :
                                            std::vector<double>{1., -1.};
    };
    for (const double s : signs(youngs[1]))
      for (const double slope : column_slopes)
        candidates.push_back(Tensor<1, 2>({-slope * dy / dx, s}));
    for (const double s : signs(youngs[0]))
      for (const double slope : row_slopes)
        candidates.push_back(Tensor<1, 2>({s, -slope * dx / dy}));

    const double f_centre   = volume_fraction[i + nx * j];
    double       best_error = std::numeric_limits<double>::max();
    Tensor<1, 2> best       = youngs;
    for (const auto &n : candidates)
      {
        const double alpha = Plic::line_constant(n[0], n[1], f_centre, dx, dy);
        double       error = 0;
        for (int b = -1; b <= 1; ++b)
          for (int a = -1; a <= 1; ++a)
            {
              if (column_index(i + a) < 0 || j + b < 0 ||
                  j + b >= static_cast<int>(ny))
                continue;
              const double predicted =
                Plic::cut_area(n[0],
                               n[1],
                               alpha - n[0] * a * dx - n[1] * b * dy,
                               dx,
                               dy) /
                (dx * dy);
              const double difference = predicted - value(i + a, j + b);
              error += difference * difference;
            }
        if (error < best_error)
          {
            best_error = error;
            best       = n;
          }
      }
    return best;
  }



  template <int dim>
  void
  InterfaceTracker<dim>::compute_normal(const unsigned int i,
                                        const unsigned int j)
  {
    const unsigned int c = i + nx * j;
    Tensor<1, 2>       n = youngs_normal(i, j);
    if (use_elvira)
      n = elvira_normal(i, j, n);
    double norm = n.norm();
    if (!(norm > 0))
      {
        // An isolated fragment has no gradient: reconstruct it as a layer
        // on the cell's floor.
        n    = Tensor<1, 2>({0., 1.});
        norm = 1;
      }
    n /= norm;
    for (unsigned int d = 0; d < 2; ++d)
      normal[c][d] = n[d];
    line_constant[c] =
      Plic::line_constant(n[0], n[1], volume_fraction[c], dx, dy);
  }



  template <int dim>
  void
  InterfaceTracker<dim>::reconstruct()
  {
    for (unsigned int j = 0; j < ny; ++j)
      for (unsigned int i = 0; i < nx; ++i)
        {
          const unsigned int c = i + nx * j;
          if (is_partial(volume_fraction[c]))
            compute_normal(i, j);
          else
            normal[c] = Tensor<1, dim>();
        }
  }



  // ------------------------------------------------------------- curvature

  template <int dim>
  void
  InterfaceTracker<dim>::set_heaviside_method(
    const InterfaceParameters::Heaviside method)
  {
    plic_distance_heaviside =
      method == InterfaceParameters::Heaviside::plic_distance;
  }



  template <int dim>
  std::vector<double>
  InterfaceTracker<dim>::nodal_heaviside() const
  {
    std::vector<double> heaviside((nx + 1) * (ny + 1), 0.);
    for (unsigned int j = 0; j <= ny; ++j)
      for (unsigned int i = 0; i <= nx; ++i)
        {
          double       sum = 0;
          unsigned int n   = 0;
          for (unsigned int b = (j > 0 ? j - 1 : 0); b <= std::min(j, ny - 1);
               ++b)
            for (const int a : {static_cast<int>(i) - 1, static_cast<int>(i)})
              if (column_index(a) >= 0)
                {
                  sum += volume_fraction[column_index(a) + nx * b];
                  ++n;
                }
          heaviside[i + (nx + 1) * j] = sum / n;
          if (!plic_distance_heaviside)
            continue;
          // The signed distance from the vertex to the nearest PLIC line of
          // its interface cells, spread over that cell's width along the
          // normal: the transition is half as wide as the cell average's,
          // with the same centroid.
          Tensor<1, 2> vertex;
          vertex[0]      = origin[0] + i * dx;
          vertex[1]      = origin[1] + j * dy;
          double nearest = std::numeric_limits<double>::max(), value = 0;
          for (unsigned int b = (j > 0 ? j - 1 : 0); b <= std::min(j, ny - 1);
               ++b)
            for (const int a : {static_cast<int>(i) - 1, static_cast<int>(i)})
              if (column_index(a) >= 0 &&
                  is_partial(volume_fraction[column_index(a) + nx * b]))
                {
                  const unsigned int k = column_index(a) + nx * b;
                  Tensor<1, 2>       x = segment_centre(k);
                  x[0] += image_shift(a);
                  const double d = normal[k][0] * (vertex[0] - x[0]) +
                                   normal[k][1] * (vertex[1] - x[1]);
                  if (std::abs(d) < nearest)
                    {
                      const double width = std::abs(normal[k][0]) * dx +
                                           std::abs(normal[k][1]) * dy;
                      nearest = std::abs(d);
                      value   = std::clamp(0.5 - d / width, 0., 1.);
                    }
                }
          if (nearest < std::numeric_limits<double>::max())
            heaviside[i + (nx + 1) * j] = value;
        }
    return heaviside;
  }



  template <int dim>
  double
  InterfaceTracker<dim>::volume() const
  {
    // Neumaier's compensated sum: the volume error is measured against
    // 1e-12, far below what a plain sum of 10^4 terms resolves.
    double sum = 0, compensation = 0;
    for (const double f : volume_fraction)
      {
        const double t = sum + f;
        if (std::abs(sum) >= std::abs(f))
          compensation += (sum - t) + f;
        else
          compensation += (f - t) + sum;
        sum = t;
      }
    return (sum + compensation) * dx * dy;
  }



  template <int dim>
  typename InterfaceTracker<dim>::LiquidBodies
  InterfaceTracker<dim>::liquid_bodies(const double threshold) const
  {
    LiquidBodies        result;
    std::vector<bool>   visited(volume_fraction.size(), false);
    std::vector<int>    stack;
    std::vector<double> body_volume;
    const auto          wet = [&](const int i, const int j) {
      return volume_fraction[i + nx * j] > threshold;
    };
    for (unsigned int start = 0; start < volume_fraction.size(); ++start)
      {
        if (visited[start] || !(volume_fraction[start] > threshold))
          continue;
        // Flood fill from the first unvisited wet cell.
        double volume  = 0;
        visited[start] = true;
        stack.assign(1, static_cast<int>(start));
        while (!stack.empty())
          {
            const int k = stack.back();
            stack.pop_back();
            volume += volume_fraction[k];
            const int i = k % static_cast<int>(nx),
                      j = k / static_cast<int>(nx);
            for (const auto &[di, dj] : {std::pair{-1, 0},
                                         std::pair{1, 0},
                                         std::pair{0, -1},
                                         std::pair{0, 1}})
              {
                const int a = column_index(i + di), b = j + dj;
                if (a < 0 || b < 0 || b >= static_cast<int>(ny))
                  continue;
                const int n = a + static_cast<int>(nx) * b;
                if (!visited[n] && wet(a, b))
                  {
                    visited[n] = true;
                    stack.push_back(n);
                  }
              }
          }
        body_volume.push_back(volume * dx * dy);
      }
    result.n_bodies = body_volume.size();
    for (const double v : body_volume)
      {
        result.largest_volume = std::max(result.largest_volume, v);
        result.detached_volume += v;
      }
    result.detached_volume -= result.largest_volume;
    return result;
  }



  template <int dim>
  std::vector<std::array<double, 4>>
  InterfaceTracker<dim>::interface_segments() const
  {
    std::vector<std::array<double, 4>> segments;
    for (unsigned int c = 0; c < volume_fraction.size(); ++c)
      {
        std::array<double, 4> ends;
        if (is_partial(volume_fraction[c]) && Plic::segment(normal[c][0],
                                                            normal[c][1],
                                                            line_constant[c],
                                                            dx,
                                                            dy,
                                                            ends))
          {
            const double x0 = origin[0] + (c % nx) * dx;
            const double y0 = origin[1] + (c / nx) * dy;
            segments.push_back(
              {{x0 + ends[0], y0 + ends[1], x0 + ends[2], y0 + ends[3]}});
          }
      }
    return segments;
  }



  template class InterfaceTracker<2>;
  template class InterfaceTracker<3>;
} // namespace ferroslosh
