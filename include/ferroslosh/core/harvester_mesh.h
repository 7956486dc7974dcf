#ifndef ferroslosh_core_harvester_mesh_h
#define ferroslosh_core_harvester_mesh_h

#include <ferroslosh/core/parameters.h>

#include <deal.II/base/bounding_box.h>
#include <deal.II/base/point.h>

#include <deal.II/grid/tria.h>

#include <array>
#include <cmath>
#include <functional>
#include <vector>

namespace ferroslosh
{
  /** Material ids of the harvester mesh (doc/mesh.md). */
  namespace MaterialId
  {
    constexpr types::material_id air      = 0;
    constexpr types::material_id tank     = 1;
    constexpr types::material_id magnet   = 2;
    constexpr types::material_id coil_gap = 3;
  } // namespace MaterialId

  /**
   * The tank's structured, axis-aligned block of cells: `n_cells[d]` cells of
   * size `cell_size[d]` from `lower_corner`. Cell (i, j[, k]) has the linear
   * index i + n_x (j + n_y k). Tank-sized data (volume fractions, later the
   * VOF fields) are stored in this order and replicated on every rank.
   */
  template <int dim>
  class TankBlock
  {
  public:
    TankBlock(const Point<dim>                &lower_corner,
              const Point<dim>                &upper_corner,
              const std::vector<unsigned int> &n_cells);

    /** Total number of tank cells. */
    unsigned int
    n_cells() const;

    /** Number of cells along direction d. */
    unsigned int
    n_cells(const unsigned int d) const;

    /** Linear index of the tank cell containing p (p inside the tank). */
    unsigned int
    index_of(const Point<dim> &p) const;

    /** Linear index of the tank cell at position (i, j[, k]). */
    unsigned int
    index_of(const std::array<unsigned int, dim> &position) const;

    /** Position (i, j[, k]) of tank cell `index`. */
    std::array<unsigned int, dim>
    position_of(const unsigned int index) const;

    /** True if p lies inside the tank (closed box, to round-off). */
    bool
    contains(const Point<dim> &p) const;

    /** The box of tank cell `index`. */
    BoundingBox<dim>
    cell_box(const unsigned int index) const;

    const BoundingBox<dim> &
    box() const;

    double
    cell_size(const unsigned int d) const;

    double
    cell_volume() const;

  private:
    BoundingBox<dim>              tank_box;
    std::array<unsigned int, dim> cells_per_direction;
    std::array<double, dim>       spacing;
  };

  /**
   * The tank cell of every active cell of one mesh (the domain's, whose tank
   * is a block of its cells, or the flow's, whose refined cells each lie in
   * one tank cell), built once per mesh by reinit(). The transfers between
   * the field, the flow and the VOF look a cell's tank cell up here by its
   * active_cell_index() instead of locating its centre.
   */
  template <int dim>
  class TankCellMap
  {
  public:
    /** Map the active cells of `triangulation`: those whose centre lies in
     * the tank to TankBlock::index_of() of the centre; artificial cells of a
     * distributed mesh are not mapped. Call again after the mesh changes. */
    void
    reinit(const Triangulation<dim> &triangulation, const TankBlock<dim> &tank);

    /** True if `cell` (an active cell of the mapped mesh) lies in the tank. */
    template <class CellIterator>
    bool
    in_tank(const CellIterator &cell) const
    {
      AssertIndexRange(cell->active_cell_index(), tank_cell.size());
      return tank_cell[cell->active_cell_index()] !=
             numbers::invalid_unsigned_int;
    }

    /** The tank cell of `cell`, which must lie in the tank. */
    template <class CellIterator>
    unsigned int
    operator()(const CellIterator &cell) const
    {
      Assert(in_tank(cell),
             ExcMessage("The cell does not lie in the tank, or the map is of "
                        "another mesh."));
      return tank_cell[cell->active_cell_index()];
    }

    /** How many times `cell` (in the tank) is refined inside its tank cell
     * (Mesh/Wall refinement): 0 for a cell of the tank cell's size. */
    template <class CellIterator>
    unsigned int
    refinement(const CellIterator &cell) const
    {
      Assert(in_tank(cell), ExcMessage("The cell does not lie in the tank."));
      return cell_refinement[cell->active_cell_index()];
    }

    /** The part of its tank cell that `cell` covers, 2^(-dim refinement):
     * the weight of its contribution to a tank cell's mean. */
    template <class CellIterator>
    double
    share(const CellIterator &cell) const
    {
      return std::ldexp(1., -dim * static_cast<int>(refinement(cell)));
    }

    /** The largest refinement() over this rank's cells of the tank. */
    unsigned int
    max_refinement() const;

  private:
    /** By active cell index; numbers::invalid_unsigned_int outside the
     * tank. */
    std::vector<unsigned int> tank_cell;
    /** By active cell index: refinement(); 0 outside the tank. */
    std::vector<unsigned char> cell_refinement;
  };

  /**
   * Mesh/Wall refinement on a mesh whose cells in the tank are the tank
   * block's (the tank alone, or the domain mesh the field and the flow
   * share): the tank's cells in the ring r tank
   * cells from a wall are refined max(levels - r, 0) times inside their tank
   * cell, so neighbouring rings differ by one level. With `periodic_x` only
   * the y walls count. Every refined cell keeps its tank cell, the one its
   * centre lies in (TankBlock::index_of()). On the domain mesh the mesh
   * smoothing refines the air next to the walls as far as the 2:1 balance
   * needs.
   */
  template <int dim>
  void
  refine_tank_walls(Triangulation<dim>   &triangulation,
                    const TankBlock<dim> &tank,
                    const unsigned int    levels,
                    const bool            periodic_x);

  /**
   * The boxes the mesh is built from: tank, coil region (tank grown by the
   * coil gap), the box around tank, coil and magnets, and the domain (that box
   * scaled by the domain factor about its centre).
   */
  template <int dim>
  struct HarvesterLayout
  {
    HarvesterLayout(const GeometryParameters                    &geometry,
                    const std::vector<MagnetParameters::Magnet> &magnets);

    BoundingBox<dim>              tank;
    BoundingBox<dim>              coil_region;
    BoundingBox<dim>              core;
    BoundingBox<dim>              domain;
    std::vector<BoundingBox<dim>> magnets;

    /** Index of the magnet containing p, or -1. */
    int
    magnet_containing(const Point<dim> &p) const;
  };

  /**
   * Build the graded tensor-product mesh of doc/mesh.md into `triangulation`
   * (serial or parallel::distributed) and set the material ids: the tank a
   * uniform block of `mesh.tank_cells`, the tank walls, coil edges and magnet
   * faces on cell faces, cells of the tank's size inside the box around tank
   * and magnets, growing by `mesh.growth_ratio` towards the outer boundary.
   *
   * `before_bending`, if given, runs after the refinement and before the
   * lines next to magnet faces are bent onto them: any further refinement
   * or repartitioning of a parallel::distributed mesh belongs there, since
   * a cell that moves to another rank afterwards is rebuilt from the coarse
   * mesh without the bent vertices (which changed a 3-rank field by 0.6 %).
   */
  template <int dim>
  void
  create_harvester_mesh(Triangulation<dim>          &triangulation,
                        const HarvesterLayout<dim>  &layout,
                        const MeshParameters        &mesh,
                        const std::function<void()> &before_bending = {});

  /**
   * Cell sizes along one direction (exposed for tests): the sorted `lines`
   * are cell faces; between them cells of at most the tank's coarse cell
   * size, (tank_upper - tank_lower) / tank_cells, with exactly `tank_cells`
   * in the tank; outside [core_lower, core_upper] cells growing by
   * `growth_ratio` up to `maximum_size` out to the domain's ends.
   */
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
                    const double        maximum_size);
} // namespace ferroslosh

#endif
