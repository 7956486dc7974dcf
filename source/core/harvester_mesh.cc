#include <ferroslosh/core/harvester_mesh.h>

#include <deal.II/grid/grid_generator.h>
#include <deal.II/grid/grid_tools.h>

#include <algorithm>
#include <cmath>
#include <limits>

namespace ferroslosh
{
  template <int dim>
  TankBlock<dim>::TankBlock(const Point<dim>                &lower_corner,
                            const Point<dim>                &upper_corner,
                            const std::vector<unsigned int> &n_cells)
    : tank_box(std::make_pair(lower_corner, upper_corner))
  {
    AssertThrow(n_cells.size() >= dim, ExcInternalError());
    for (unsigned int d = 0; d < dim; ++d)
      {
        cells_per_direction[d] = n_cells[d];
        spacing[d] = (upper_corner[d] - lower_corner[d]) / n_cells[d];
      }
  }



  template <int dim>
  unsigned int
  TankBlock<dim>::n_cells() const
  {
    unsigned int n = 1;
    for (unsigned int d = 0; d < dim; ++d)
      n *= cells_per_direction[d];
    return n;
  }



  template <int dim>
  unsigned int
  TankBlock<dim>::n_cells(const unsigned int d) const
  {
    return cells_per_direction[d];
  }



  template <int dim>
  unsigned int
  TankBlock<dim>::index_of(const Point<dim> &p) const
  {
    unsigned int index  = 0;
    unsigned int stride = 1;
    for (unsigned int d = 0; d < dim; ++d)
      {
        const double s = (p[d] - tank_box.lower_bound(d)) / spacing[d];
        const int    i = std::min<int>(std::max<int>(int(std::floor(s)), 0),
                                    cells_per_direction[d] - 1);
        index += i * stride;
        stride *= cells_per_direction[d];
      }
    return index;
  }



  template <int dim>
  unsigned int
  TankBlock<dim>::index_of(const std::array<unsigned int, dim> &position) const
  {
    unsigned int index  = 0;
    unsigned int stride = 1;
    for (unsigned int d = 0; d < dim; ++d)
      {
        AssertIndexRange(position[d], cells_per_direction[d]);
        index += position[d] * stride;
        stride *= cells_per_direction[d];
      }
    return index;
  }



  template <int dim>
  std::array<unsigned int, dim>
  TankBlock<dim>::position_of(const unsigned int index) const
  {
    AssertIndexRange(index, n_cells());
    std::array<unsigned int, dim> position;
    unsigned int                  rest = index;
    for (unsigned int d = 0; d < dim; ++d)
      {
        position[d] = rest % cells_per_direction[d];
        rest /= cells_per_direction[d];
      }
    return position;
  }



  template <int dim>
  void
  TankCellMap<dim>::reinit(const Triangulation<dim> &triangulation,
                           const TankBlock<dim>     &tank)
  {
    tank_cell.assign(triangulation.n_active_cells(),
                     numbers::invalid_unsigned_int);
    cell_refinement.assign(triangulation.n_active_cells(), 0);
    // Artificial cells (of a distributed mesh, other ranks' and maybe
    // coarser than theirs) are not mapped.
    for (const auto &cell : triangulation.active_cell_iterators())
      if (!cell->is_artificial() && tank.contains(cell->center()))
        {
          const unsigned int k = cell->active_cell_index();
          tank_cell[k]         = tank.index_of(cell->center());
          // The cells are the tank cell's halved `refinement` times.
          cell_refinement[k] = static_cast<unsigned char>(std::lround(
            std::log2(tank.cell_size(0) / cell->extent_in_direction(0))));
        }
  }



  template <int dim>
  unsigned int
  TankCellMap<dim>::max_refinement() const
  {
    unsigned int maximum = 0;
    for (const unsigned char k : cell_refinement)
      maximum = std::max<unsigned int>(maximum, k);
    return maximum;
  }



  template <int dim>
  bool
  TankBlock<dim>::contains(const Point<dim> &p) const
  {
    for (unsigned int d = 0; d < dim; ++d)
      {
        const double tolerance = 1e-10 * spacing[d];
        if (p[d] < tank_box.lower_bound(d) - tolerance ||
            p[d] > tank_box.upper_bound(d) + tolerance)
          return false;
      }
    return true;
  }



  template <int dim>
  BoundingBox<dim>
  TankBlock<dim>::cell_box(const unsigned int index) const
  {
    Point<dim>   lower, upper;
    unsigned int rest = index;
    for (unsigned int d = 0; d < dim; ++d)
      {
        const unsigned int i = rest % cells_per_direction[d];
        rest /= cells_per_direction[d];
        lower[d] = tank_box.lower_bound(d) + i * spacing[d];
        upper[d] = (i + 1 == cells_per_direction[d]) ?
                     tank_box.upper_bound(d) :
                     tank_box.lower_bound(d) + (i + 1) * spacing[d];
      }
    return BoundingBox<dim>(std::make_pair(lower, upper));
  }



  template <int dim>
  const BoundingBox<dim> &
  TankBlock<dim>::box() const
  {
    return tank_box;
  }



  template <int dim>
  double
  TankBlock<dim>::cell_size(const unsigned int d) const
  {
    return spacing[d];
  }



  template <int dim>
  double
  TankBlock<dim>::cell_volume() const
  {
    double v = 1;
    for (unsigned int d = 0; d < dim; ++d)
      v *= spacing[d];
    return v;
  }



  namespace
  {
    template <int dim>
    BoundingBox<dim>
    box_from(const std::array<double, 3> &centre,
             const std::array<double, 3> &size)
    {
      Point<dim> lower, upper;
      for (unsigned int d = 0; d < dim; ++d)
        {
          lower[d] = centre[d] - 0.5 * size[d];
          upper[d] = centre[d] + 0.5 * size[d];
        }
      return BoundingBox<dim>(std::make_pair(lower, upper));
    }
  } // namespace



  template <int dim>
  HarvesterLayout<dim>::HarvesterLayout(
    const GeometryParameters                    &geometry,
    const std::vector<MagnetParameters::Magnet> &magnet_list)
  {
    const std::array<double, 3> origin    = {{0., 0., 0.}};
    const std::array<double, 3> tank_size = {
      {geometry.tank_length, geometry.tank_height, geometry.tank_width}};
    std::array<double, 3> coil_size = tank_size;
    for (auto &s : coil_size)
      s += 2 * geometry.coil_gap;
    tank        = box_from<dim>(origin, tank_size);
    coil_region = box_from<dim>(origin, coil_size);
    core        = coil_region;
    for (const auto &m : magnet_list)
      {
        magnets.push_back(box_from<dim>(m.centre, m.size));
        core.merge_with(magnets.back());
      }
    const Point<dim> centre = core.center();
    Point<dim>       lower, upper;
    for (unsigned int d = 0; d < dim; ++d)
      {
        const double half = 0.5 * geometry.domain_factor * core.side_length(d);
        lower[d]          = centre[d] - half;
        upper[d]          = centre[d] + half;
      }
    domain = BoundingBox<dim>(std::make_pair(lower, upper));
  }



  template <int dim>
  int
  HarvesterLayout<dim>::magnet_containing(const Point<dim> &p) const
  {
    for (unsigned int m = 0; m < magnets.size(); ++m)
      if (magnets[m].point_inside(p))
        return m;
    return -1;
  }



  std::vector<double>
  graded_step_sizes(std::vector<double> lines,
                    const double        core_lower,
                    const double        core_upper,
                    const double        domain_lower,
                    const double        domain_upper,
                    const double        tank_lower,
                    const double        tank_upper,
                    const unsigned int  tank_cells,
                    const double        growth_ratio,
                    const double        maximum_size)
  {
    const double h     = (tank_upper - tank_lower) / tank_cells;
    const double merge = 1e-9 * (core_upper - core_lower);
    lines.push_back(core_lower);
    lines.push_back(core_upper);
    std::sort(lines.begin(), lines.end());
    std::vector<double> unique_lines;
    for (const double x : lines)
      if (unique_lines.empty() || x - unique_lines.back() > merge)
        unique_lines.push_back(x);
      else if (std::abs(x - tank_lower) < merge ||
               std::abs(x - tank_upper) < merge)
        unique_lines.back() = x; // the tank walls win

    // Cells growing geometrically away from the core over `length`, the
    // first of size h * growth_ratio, at most maximum_size, scaled to fill
    // the length exactly.
    const auto graded = [&](const double length) {
      std::vector<double> sizes;
      double              total = 0, size = h;
      while (total < length * (1 - 1e-12))
        {
          size = std::min(size * growth_ratio, maximum_size);
          sizes.push_back(size);
          total += size;
        }
      // Drop a last cell that would be much smaller than its neighbour.
      if (sizes.size() > 1 && total - length > 0.5 * sizes.back())
        {
          total -= sizes.back();
          sizes.pop_back();
        }
      for (auto &s : sizes)
        s *= length / total;
      return sizes;
    };

    std::vector<double> steps;
    if (core_lower - domain_lower > merge)
      {
        auto outer = graded(core_lower - domain_lower);
        steps.insert(steps.end(), outer.rbegin(), outer.rend());
      }
    for (unsigned int i = 0; i + 1 < unique_lines.size(); ++i)
      {
        const double       a = unique_lines[i], b = unique_lines[i + 1];
        const unsigned int n =
          (std::abs(a - tank_lower) < merge &&
           std::abs(b - tank_upper) < merge) ?
            tank_cells :
            std::max(1u,
                     static_cast<unsigned int>(std::ceil((b - a) / h - 1e-6)));
        for (unsigned int k = 0; k < n; ++k)
          steps.push_back((b - a) / n);
      }
    if (domain_upper - core_upper > merge)
      {
        const auto outer = graded(domain_upper - core_upper);
        steps.insert(steps.end(), outer.begin(), outer.end());
      }
    return steps;
  }



  namespace
  {
    /**
     * A magnet face that lies inside the tank's extent along `moved` (e.g. a
     * magnet beside the tank with its horizontal faces between the tank's
     * floor and lid): no mesh line of the tank's uniform block can be moved
     * to it, so outside the tank the nearest line is bent onto it (see
     * doc/mesh.md).
     */
    struct FaceSnap
    {
      unsigned int moved;        // the coordinate that is displaced
      unsigned int across;       // the direction in which the magnet is outside
      int          side;         // +1: beyond the coil's upper edge, -1: lower
      std::vector<double> knots; // tank lines (and ends), along moved
      std::vector<double> displacement; // at the knots
      double              ramp_start;   // coil edge (distance from the centre)
      double              near_face;    // nearest magnet face
      double              far_face;     // farthest magnet face
      double              ramp_end;     // edge of the uniformly fine box

      double
      weight(const double x) const
      {
        const double s = side * x; // distance outward
        if (s <= ramp_start || s >= ramp_end)
          return 0.;
        if (s < near_face)
          return (s - ramp_start) / (near_face - ramp_start);
        if (s <= far_face)
          return 1.;
        return (ramp_end - s) / (ramp_end - far_face);
      }

      double
      shift(const double y) const
      {
        if (y <= knots.front() || y >= knots.back())
          return 0.;
        const auto   upper = std::upper_bound(knots.begin(), knots.end(), y);
        const auto   j     = (upper - knots.begin()) - 1;
        const double t     = (y - knots[j]) / (knots[j + 1] - knots[j]);
        return (1 - t) * displacement[j] + t * displacement[j + 1];
      }
    };



    template <int dim>
    std::vector<FaceSnap>
    make_face_snaps(const HarvesterLayout<dim> &layout,
                    const MeshParameters       &mesh,
                    const BoundingBox<dim>     &fine_box)
    {
      std::vector<FaceSnap> snaps;
      for (unsigned int moved = 0; moved < std::min(dim, 2); ++moved)
        for (unsigned int across = 0; across < std::min(dim, 2); ++across)
          for (const int side : {-1, +1})
            {
              if (across == moved)
                continue;
              FaceSnap snap;
              snap.moved               = moved;
              snap.across              = across;
              snap.side                = side;
              const double       lower = layout.tank.lower_bound(moved);
              const double       upper = layout.tank.upper_bound(moved);
              const unsigned int n     = mesh.tank_cells[moved];
              const double       h     = (upper - lower) / n;
              const double gap = layout.coil_region.upper_bound(moved) - upper;
              const double end = (gap > 0.5 * h) ? gap : h;
              snap.knots.push_back(lower - end);
              for (unsigned int j = 0; j <= n; ++j)
                snap.knots.push_back(lower + j * h);
              snap.knots.push_back(upper + end);
              snap.displacement.assign(snap.knots.size(), 0.);
              snap.ramp_start = side > 0 ?
                                  layout.coil_region.upper_bound(across) :
                                  -layout.coil_region.lower_bound(across);
              snap.ramp_end   = side > 0 ? fine_box.upper_bound(across) :
                                           -fine_box.lower_bound(across);
              snap.near_face  = std::numeric_limits<double>::max();
              snap.far_face   = 0;

              bool any = false;
              for (unsigned int m = 0; m < layout.magnets.size(); ++m)
                {
                  const auto  &box  = layout.magnets[m];
                  const double near = side > 0 ? box.lower_bound(across) :
                                                 -box.upper_bound(across);
                  const double far  = side > 0 ? box.upper_bound(across) :
                                                 -box.lower_bound(across);
                  if (near < snap.ramp_start - 1e-12)
                    continue; // not on this side
                  for (const double face :
                       {box.lower_bound(moved), box.upper_bound(moved)})
                    {
                      if (face <= lower + 1e-9 * h || face >= upper - 1e-9 * h)
                        continue; // a regular mesh line: nothing to bend
                      const unsigned int j =
                        1 + static_cast<unsigned int>(
                              std::round((face - lower) / h));
                      const double shift = face - snap.knots[j];
                      if (snap.displacement[j] != 0. &&
                          std::abs(snap.displacement[j] - shift) > 1e-12 * h)
                        throw InputError(
                          "Two magnet faces lie within one tank cell of each "
                          "other along " +
                          std::string(moved == 0 ? "x" : "y") +
                          "; the mesh cannot put both on cell faces. Use "
                          "more <Mesh/Tank cells> or move the magnets.");
                      snap.displacement[j] = shift;
                      any                  = true;
                    }
                  snap.near_face = std::min(snap.near_face, near);
                  snap.far_face  = std::max(snap.far_face, far);
                }
              if (!any)
                continue;
              AssertThrow(snap.near_face > snap.ramp_start &&
                            snap.ramp_end > snap.far_face,
                          ExcInternalError());
              snaps.push_back(snap);
            }
      return snaps;
    }
  } // namespace



  template <int dim>
  void
  create_harvester_mesh(Triangulation<dim>          &triangulation,
                        const HarvesterLayout<dim>  &layout,
                        const MeshParameters        &mesh,
                        const std::function<void()> &before_bending)
  {
    // The tank is a block of coarse cells 2^k times the tank cell, refined k
    // times; k is as large as every direction's cell count allows, at most 3
    // (with 4, the coarse cells of narrow gaps such as the coil gap turn into
    // long thin children: 40% more cells for 5% fewer CG iterations, measured
    // on Config. 1; doc/mesh.md).
    unsigned int levels = 3;
    for (unsigned int d = 0; d < dim; ++d)
      {
        unsigned int v = 0;
        while (v < levels && mesh.tank_cells[d] % (1u << (v + 1)) == 0)
          ++v;
        levels = std::min(levels, v);
      }
    const unsigned int factor = 1u << levels;

    // The uniformly fine box: the box around tank, coil and magnets grown by
    // one coarse cell, so that bent lines (FaceSnap) never meet a hanging
    // node.
    Point<dim>              fine_lower, fine_upper;
    std::array<double, dim> h, coarse_size;
    for (unsigned int d = 0; d < dim; ++d)
      {
        h[d]           = layout.tank.side_length(d) / mesh.tank_cells[d];
        coarse_size[d] = factor * h[d];
        fine_lower[d]  = std::max(layout.core.lower_bound(d) - coarse_size[d],
                                 layout.domain.lower_bound(d));
        fine_upper[d]  = std::min(layout.core.upper_bound(d) + coarse_size[d],
                                 layout.domain.upper_bound(d));
      }
    const BoundingBox<dim> fine_box(std::make_pair(fine_lower, fine_upper));

    std::vector<std::vector<double>> step_sizes(dim);
    for (unsigned int d = 0; d < dim; ++d)
      {
        const double        lower = layout.tank.lower_bound(d);
        const double        upper = layout.tank.upper_bound(d);
        std::vector<double> lines = {lower,
                                     upper,
                                     layout.coil_region.lower_bound(d),
                                     layout.coil_region.upper_bound(d),
                                     fine_lower[d],
                                     fine_upper[d]};
        for (const auto &m : layout.magnets)
          for (const double face : {m.lower_bound(d), m.upper_bound(d)})
            if (face <= lower + 1e-9 * h[d] || face >= upper - 1e-9 * h[d])
              lines.push_back(face); // faces inside the tank's range: snapped
        const double maximum_size =
          std::max(2 * coarse_size[d],
                   layout.domain.side_length(d) / (dim == 2 ? 48 : 12));
        step_sizes[d] = graded_step_sizes(lines,
                                          fine_lower[d],
                                          fine_upper[d],
                                          layout.domain.lower_bound(d),
                                          layout.domain.upper_bound(d),
                                          lower,
                                          upper,
                                          mesh.tank_cells[d] / factor,
                                          mesh.growth_ratio,
                                          maximum_size);
        // graded_step_sizes subdivides by the tank's coarse cell size.
      }
    Point<dim> lower, upper;
    for (unsigned int d = 0; d < dim; ++d)
      {
        lower[d] = layout.domain.lower_bound(d);
        upper[d] = layout.domain.upper_bound(d);
      }
    GridGenerator::subdivided_hyper_rectangle(triangulation,
                                              step_sizes,
                                              lower,
                                              upper);

    // Refine to the tank's cell size inside the fine box, and outside it to
    // a size growing by `growth_ratio` per cell: h + (ratio - 1) * distance.
    for (unsigned int level = 0; level < levels; ++level)
      {
        for (const auto &cell : triangulation.active_cell_iterators())
          if (cell->is_locally_owned())
            {
              const BoundingBox<dim> box       = cell->bounding_box();
              double                 distance2 = 0;
              for (unsigned int d = 0; d < dim; ++d)
                {
                  const double gap =
                    std::max({fine_lower[d] - box.upper_bound(d),
                              box.lower_bound(d) - fine_upper[d],
                              0.});
                  distance2 += gap * gap;
                }
              const double distance = std::sqrt(distance2);
              for (unsigned int d = 0; d < dim; ++d)
                if (box.side_length(d) >
                    (h[d] + (mesh.growth_ratio - 1) * distance) * (1 + 1e-6))
                  {
                    cell->set_refine_flag();
                    break;
                  }
            }
        triangulation.execute_coarsening_and_refinement();
      }

    if (before_bending)
      before_bending();

    // Bend the lines nearest to magnet faces inside the tank's range onto
    // them, outside the coil region only (the tank's block stays uniform).
    const auto snaps = make_face_snaps(layout, mesh, fine_box);
    if (!snaps.empty())
      GridTools::transform(
        [&snaps](const Point<dim> &p) {
          Point<dim> q = p;
          for (const auto &snap : snaps)
            q[snap.moved] +=
              snap.weight(p[snap.across]) * snap.shift(p[snap.moved]);
          return q;
        },
        triangulation);

    for (const auto &cell : triangulation.active_cell_iterators())
      {
        const Point<dim> c = cell->center();
        if (layout.tank.point_inside(c))
          cell->set_material_id(MaterialId::tank);
        else if (layout.magnet_containing(c) >= 0)
          cell->set_material_id(MaterialId::magnet);
        else if (layout.coil_region.point_inside(c))
          cell->set_material_id(MaterialId::coil_gap);
        else
          cell->set_material_id(MaterialId::air);
      }
  }



  template <int dim>
  void
  refine_tank_walls(Triangulation<dim>   &triangulation,
                    const TankBlock<dim> &tank,
                    const unsigned int    levels,
                    const bool            periodic_x)
  {
    // The ring of a tank cell: its distance in cells from the nearest wall.
    // Neighbouring rings differ by one level, so the mesh stays balanced.
    const auto target_level = [&](const Point<dim> &centre) {
      unsigned int ring     = std::numeric_limits<unsigned int>::max();
      const auto   position = tank.position_of(tank.index_of(centre));
      for (unsigned int d = 0; d < dim; ++d)
        {
          const unsigned int i = position[d];
          if (d == 0 && periodic_x)
            continue;
          ring = std::min({ring, i, tank.n_cells(d) - 1 - i});
        }
      return ring < levels ? levels - ring : 0u;
    };
    for (unsigned int level = 0; level < levels; ++level)
      {
        for (const auto &cell : triangulation.active_cell_iterators())
          if (cell->is_locally_owned() && tank.contains(cell->center()))
            {
              const auto refinement = std::lround(
                std::log2(tank.cell_size(0) / cell->extent_in_direction(0)));
              if (refinement < target_level(cell->center()))
                cell->set_refine_flag();
            }
        triangulation.execute_coarsening_and_refinement();
      }
  }



  template class TankBlock<2>;
  template class TankBlock<3>;
  template class TankCellMap<2>;
  template class TankCellMap<3>;
  template struct HarvesterLayout<2>;
  template struct HarvesterLayout<3>;
  template void
  refine_tank_walls(Triangulation<2> &,
                    const TankBlock<2> &,
                    const unsigned int,
                    const bool);
  template void
  refine_tank_walls(Triangulation<3> &,
                    const TankBlock<3> &,
                    const unsigned int,
                    const bool);
  template void
  create_harvester_mesh(Triangulation<2> &,
                        const HarvesterLayout<2> &,
                        const MeshParameters &,
                        const std::function<void()> &);
  template void
  create_harvester_mesh(Triangulation<3> &,
                        const HarvesterLayout<3> &,
                        const MeshParameters &,
                        const std::function<void()> &);
} // namespace ferroslosh
