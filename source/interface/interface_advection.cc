// InterfaceTracker's advection: the face velocities made discretely
// divergence free, and the split geometric advection of Sec. 2.2.2.3 with
// the redistribution that keeps 0 <= f <= 1 (the rest of the class in
// interface_tracker.cc and interface_surface_tension.cc).

#include <ferroslosh/interface/interface_tracker.h>
#include <ferroslosh/interface/plic.h>

#include <deal.II/base/exceptions.h>

#include <deal.II/lac/dynamic_sparsity_pattern.h>
#include <deal.II/lac/sparse_direct.h>
#include <deal.II/lac/sparse_matrix.h>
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
  double
  InterfaceTracker<dim>::make_divergence_free(FaceVelocities &faces)
  {
    const unsigned int n = nx * ny;
    if (!cell_laplacian)
      {
        // The 5-point Laplacian with no flux through the walls; cell 0's
        // equation (implied by the others in a closed tank) pins phi.
        DynamicSparsityPattern dsp(n, n);
        for (unsigned int c = 0; c < n; ++c)
          {
            dsp.add(c, c);
            const unsigned int i = c % nx, j = c / nx;
            if (c == 0)
              continue;
            if (i > 0 || periodic)
              dsp.add(c, column_index(i - 1) + nx * j);
            if (i + 1 < nx || periodic)
              dsp.add(c, column_index(i + 1) + nx * j);
            if (j > 0)
              dsp.add(c, c - nx);
            if (j + 1 < ny)
              dsp.add(c, c + nx);
          }
        SparsityPattern pattern;
        pattern.copy_from(dsp);
        SparseMatrix<double> matrix(pattern);
        const double         wx = dy / dx, wy = dx / dy;
        for (unsigned int c = 0; c < n; ++c)
          {
            if (c == 0)
              {
                matrix.set(0, 0, wx + wy);
                continue;
              }
            const unsigned int i = c % nx, j = c / nx;
            const auto link = [&](const unsigned int k, const double w) {
              matrix.add(c, c, w);
              matrix.add(c, k, -w);
            };
            if (i > 0 || periodic)
              link(column_index(i - 1) + nx * j, wx);
            if (i + 1 < nx || periodic)
              link(column_index(i + 1) + nx * j, wx);
            if (j > 0)
              link(c - nx, wy);
            if (j + 1 < ny)
              link(c + nx, wy);
          }
        cell_laplacian = std::make_unique<SparseDirectUMFPACK>();
        cell_laplacian->initialize(matrix);
      }

    auto          &u = faces.normal[0];
    auto          &v = faces.normal[1];
    Vector<double> phi(n);
    double         largest = 0;
    for (unsigned int c = 0; c < n; ++c)
      {
        const unsigned int i = c % nx, j = c / nx;
        const double       outflow =
          (u[i + 1 + (nx + 1) * j] - u[i + (nx + 1) * j]) * dy +
          (v[i + nx * (j + 1)] - v[i + nx * j]) * dx;
        largest = std::max(largest, std::abs(outflow));
        phi[c]  = c == 0 ? 0. : -outflow;
      }
    cell_laplacian->solve(phi);
    for (unsigned int j = 0; j < ny; ++j)
      for (unsigned int i = 1; i < nx; ++i)
        u[i + (nx + 1) * j] -= (phi[i + nx * j] - phi[i - 1 + nx * j]) / dx;
    if (periodic)
      // The seam x_min = x_max is one face.
      for (unsigned int j = 0; j < ny; ++j)
        {
          double &seam = u[(nx + 1) * j];
          seam -= (phi[nx * j] - phi[nx - 1 + nx * j]) / dx;
          u[nx + (nx + 1) * j] = seam;
        }
    for (unsigned int j = 1; j < ny; ++j)
      for (unsigned int i = 0; i < nx; ++i)
        v[i + nx * j] -= (phi[i + nx * j] - phi[i + nx * (j - 1)]) / dy;
    return largest;
  }



  // ------------------------------------------------------------- advection

  template <int dim>
  void
  InterfaceTracker<dim>::sweep(const unsigned int    direction,
                               const bool            implicit,
                               const FaceVelocities &face_velocities,
                               const double          time_step,
                               StepReport           &report)
  {
    reconstruct();
    const std::vector<double> &u         = face_velocities.normal[direction];
    const unsigned int         n_along   = direction == 0 ? nx : ny;
    const unsigned int         n_across  = direction == 0 ? ny : nx;
    const double               h_along   = direction == 0 ? dx : dy;
    const double               h_across  = direction == 0 ? dy : dx;
    const double               cell_area = dx * dy;
    // Faces normal to `direction`: index along + (n_along + 1) * across for
    // x faces, and i + nx * j (= across + n_across * along) for y faces.
    const auto face = [&](const unsigned int along, const unsigned int across) {
      return direction == 0 ? along + (nx + 1) * across : across + nx * along;
    };
    const auto cell = [&](const unsigned int along, const unsigned int across) {
      return direction == 0 ? along + nx * across : across + nx * along;
    };

    // The volume crossing every face during the step (positive along
    // +direction): the fluid of the donor's reconstruction inside the strip
    // of width |u| dt next to the face (Fig. 2.3). Nothing enters from
    // outside the tank.
    face_flux.resize(u.size());
    for (unsigned int q = 0; q < n_across; ++q)
      for (unsigned int p = 0; p <= n_along; ++p)
        {
          const unsigned int k     = face(p, q);
          const double       speed = u[k];
          const double       width = std::abs(speed) * time_step;
          Assert(width <= h_along * (1 + 1e-12),
                 ExcMessage("VOF strip wider than a cell: Courant > 1."));
          double volume = 0;
          // Periodic in x: the seam's donor is the cell on the other side.
          const bool seam = periodic && direction == 0;
          if (speed > 0 && (p > 0 || seam))
            {
              const unsigned int donor = cell(p > 0 ? p - 1 : n_along - 1, q);
              const double       f     = volume_fraction[donor];
              if (f >= 1)
                volume = width * h_across;
              else if (f > 0)
                {
                  const auto &n = normal[donor];
                  volume        = direction == 0 ?
                                    Plic::sub_rectangle_area(n[0],
                                                      n[1],
                                                      line_constant[donor],
                                                      dx - width,
                                                      dx,
                                                      0,
                                                      dy) :
                                    Plic::sub_rectangle_area(n[0],
                                                      n[1],
                                                      line_constant[donor],
                                                      0,
                                                      dx,
                                                      dy - width,
                                                      dy);
                }
            }
          else if (speed < 0 && (p < n_along || seam))
            {
              const unsigned int donor = cell(p < n_along ? p : 0, q);
              const double       f     = volume_fraction[donor];
              if (f >= 1)
                volume = -width * h_across;
              else if (f > 0)
                {
                  const auto &n = normal[donor];
                  volume        = -(direction == 0 ?
                                      Plic::sub_rectangle_area(n[0],
                                                        n[1],
                                                        line_constant[donor],
                                                        0,
                                                        width,
                                                        0,
                                                        dy) :
                                      Plic::sub_rectangle_area(n[0],
                                                        n[1],
                                                        line_constant[donor],
                                                        0,
                                                        dx,
                                                        0,
                                                        width));
                }
            }
          face_flux[k] = volume;
        }

    // Active cells (2.73): partially filled, or full/empty next to a cell
    // in another state. Internal and external cells keep f exactly.
    const auto state = [&](const double f) {
      return f >= 1 ? 2 : f <= 0 ? 0 : 1;
    };
    unsigned int n_active = 0;
    for (unsigned int j = 0; j < ny; ++j)
      for (unsigned int i = 0; i < nx; ++i)
        {
          const unsigned int c = i + nx * j;
          const int          s = state(volume_fraction[c]);
          bool               a = (s == 1);
          if (!a)
            a = (column_index(i - 1) >= 0 &&
                 state(volume_fraction[column_index(i - 1) + nx * j]) != s) ||
                (column_index(i + 1) >= 0 &&
                 state(volume_fraction[column_index(i + 1) + nx * j]) != s) ||
                (j > 0 && state(volume_fraction[c - nx]) != s) ||
                (j + 1 < ny && state(volume_fraction[c + nx]) != s);
          active[c] = a;
          n_active += a;
        }
    report.active_cells = std::max(report.active_cells, n_active);

    // (2.77) implicit or (2.78) explicit in the dilatation term.
    for (unsigned int q = 0; q < n_across; ++q)
      for (unsigned int p = 0; p < n_along; ++p)
        {
          const unsigned int c = cell(p, q);
          if (!active[c])
            continue;
          const unsigned int lower = face(p, q), upper = face(p + 1, q);
          const double net = (face_flux[lower] - face_flux[upper]) / cell_area;
          const double dilatation = (u[upper] - u[lower]) * time_step / h_along;
          double      &f          = volume_fraction[c];
          if (implicit)
            f = (f + net) / (1 - dilatation);
          else
            f = f + net + f * dilatation;
        }
  }



  template <int dim>
  void
  InterfaceTracker<dim>::redistribute(StepReport &report)
  {
    // Over- and undershoots, and values within snap_tolerance of 0 or 1,
    // are set to 0 or 1; the difference goes to (or comes from) the
    // interface cells around, ring after ring, in proportion to what each
    // can take, then to any cell of the ring, then to all interface cells.
    std::vector<unsigned int> neighbours;
    for (unsigned int c = 0; c < volume_fraction.size(); ++c)
      {
        double &f = volume_fraction[c];
        if ((f >= snap_tolerance && f <= 1 - snap_tolerance) || f == 0 ||
            f == 1)
          continue;
        const double target = f < 0.5 ? 0. : 1.;
        double       rest   = f - target;
        f                   = target;
        ++report.redistributed;
        report.redistributed_volume += std::abs(rest) * dx * dy;

        const int i = c % nx, j = c / nx;
        // Capacity of cell k for `rest`: room below 1 or content above 0.
        const bool excess   = rest > 0;
        const auto capacity = [&](const unsigned int k, const bool any) {
          const double g = volume_fraction[k];
          if (!any && !is_partial(g))
            return 0.;
          // Cells still out of [0, 1] (not yet treated) have no room.
          return std::max(excess ? 1 - g : g, 0.);
        };
        const auto spread = [&](const std::vector<unsigned int> &cells,
                                const bool                       any) {
          double total = 0;
          for (const unsigned int k : cells)
            total += capacity(k, any);
          if (!(total > 0))
            return;
          if (total <= std::abs(rest))
            {
              for (const unsigned int k : cells)
                {
                  const double room = capacity(k, any);
                  if (room > 0)
                    {
                      rest -= excess ? room : -room;
                      volume_fraction[k] = excess ? 1. : 0.;
                    }
                }
              return;
            }
          const double share = rest / total;
          for (const unsigned int k : cells)
            volume_fraction[k] += share * capacity(k, any);
          rest = 0;
        };
        for (const bool any : {false, true})
          for (int ring = 1; ring <= 3 && rest != 0; ++ring)
            {
              neighbours.clear();
              for (int b = -ring; b <= ring; ++b)
                for (int a = -ring; a <= ring; ++a)
                  if ((std::abs(a) == ring || std::abs(b) == ring) &&
                      column_index(i + a) >= 0 && j + b >= 0 &&
                      j + b < static_cast<int>(ny) &&
                      column_index(i + a) + nx * (j + b) != c)
                    neighbours.push_back(column_index(i + a) + nx * (j + b));
              // A periodic ring wider than the tank meets cells twice.
              std::sort(neighbours.begin(), neighbours.end());
              neighbours.erase(std::unique(neighbours.begin(),
                                           neighbours.end()),
                               neighbours.end());
              spread(neighbours, any);
            }
        if (rest != 0)
          {
            neighbours.clear();
            for (unsigned int k = 0; k < volume_fraction.size(); ++k)
              if (k != c)
                neighbours.push_back(k);
            spread(neighbours, true);
          }
        // Only a completely full or empty tank has no room left.
        f += rest;
      }
  }



  template <int dim>
  typename InterfaceTracker<dim>::StepReport
  InterfaceTracker<dim>::advance(const FaceVelocities &face_velocities,
                                 const double          time_step)
  {
    AssertDimension(face_velocities.normal[0].size(), (nx + 1) * ny);
    AssertDimension(face_velocities.normal[1].size(), nx * (ny + 1));
    StepReport         report;
    const unsigned int first = step_parity % 2;
    sweep(first, true, face_velocities, time_step, report);
    sweep(1 - first, false, face_velocities, time_step, report);
    redistribute(report);
    reconstruct();
    ++step_parity;
    return report;
  }


#define FERROSLOSH_INSTANTIATE(dim)                                  \
  template double InterfaceTracker<dim>::make_divergence_free(       \
    FaceVelocities &);                                               \
  template void InterfaceTracker<dim>::sweep(const unsigned int,     \
                                             const bool,             \
                                             const FaceVelocities &, \
                                             const double,           \
                                             StepReport &);          \
  template void InterfaceTracker<dim>::redistribute(StepReport &);   \
  template typename InterfaceTracker<dim>::StepReport                \
  InterfaceTracker<dim>::advance(const FaceVelocities &, const double);
  FERROSLOSH_INSTANTIATE(2)
  FERROSLOSH_INSTANTIATE(3)
#undef FERROSLOSH_INSTANTIATE
} // namespace ferroslosh
