// TankCellMap, the cell -> tank cell map every transfer reads: on the domain
// mesh of Config. 1 the cells it places in the tank must be exactly those of
// material id tank, one per tank cell; on a tank mesh with two levels of
// Mesh/Wall refinement every active cell must lie inside the box of its
// tank cell, and the cells of each tank cell must tile it (their areas
// summing to its area). TankBlock::index_of(position) and position_of()
// must invert each other. The counts and the number of violations are
// printed.

#include <ferroslosh/core/harvester_mesh.h>
#include <ferroslosh/coupling/harvester_parameters.h>

#include <deal.II/base/mpi.h>

#include <deal.II/grid/grid_generator.h>

#include <deal.II/distributed/tria.h>

#include <cmath>
#include <vector>

#include "../tests.h"

using namespace ferroslosh;

namespace
{
  // Cells mapped to the tank, violations of "inside its tank cell's box",
  // and tank cells whose mapped area differs from their own.
  void
  check_map(const Triangulation<2> &triangulation,
            const TankBlock<2>     &tank,
            const std::string      &name,
            const bool              check_material)
  {
    TankCellMap<2> map;
    map.reinit(triangulation, tank);
    unsigned int        n_mapped = 0, n_outside = 0, n_material = 0;
    std::vector<double> area(tank.n_cells(), 0.);
    for (const auto &cell : triangulation.active_cell_iterators())
      {
        const bool in_tank = map.in_tank(cell);
        if (check_material &&
            in_tank != (cell->material_id() == MaterialId::tank))
          ++n_material;
        if (!in_tank)
          continue;
        ++n_mapped;
        const unsigned int c   = map(cell);
        const auto         box = tank.cell_box(c);
        for (const unsigned int v : cell->vertex_indices())
          for (unsigned int d = 0; d < 2; ++d)
            if (cell->vertex(v)[d] < box.lower_bound(d) - 1e-12 ||
                cell->vertex(v)[d] > box.upper_bound(d) + 1e-12)
              {
                ++n_outside;
                d = 2;
                break;
              }
        area[c] += cell->measure();
      }
    unsigned int n_untiled = 0;
    for (unsigned int c = 0; c < tank.n_cells(); ++c)
      if (std::abs(area[c] - tank.cell_volume()) > 1e-10 * tank.cell_volume())
        ++n_untiled;
    deallog << name << ": " << triangulation.n_active_cells() << " cells, "
            << n_mapped << " in the tank (" << tank.n_cells()
            << " tank cells); outside their tank cell: " << n_outside
            << ", tank cells not tiled: " << n_untiled;
    if (check_material)
      deallog << ", map and material id disagree: " << n_material;
    deallog << std::endl;
  }
} // namespace

int
main(int argc, char *argv[])
{
  Utilities::MPI::MPI_InitFinalize mpi(argc, argv, 1);
  initlog();

  const auto parameters = HarvesterParameters::from_string(
    "subsection Mesh\n set Tank cells = 20, 16\nend\n");
  const HarvesterLayout<2> layout(parameters.geometry, parameters.magnets);
  const TankBlock<2>       tank(layout.tank.get_boundary_points().first,
                          layout.tank.get_boundary_points().second,
                          parameters.mesh.tank_cells);

  unsigned int n_wrong = 0;
  for (unsigned int c = 0; c < tank.n_cells(); ++c)
    {
      const auto position = tank.position_of(c);
      if (tank.index_of(position) != c ||
          tank.index_of(tank.cell_box(c).center()) != c)
        ++n_wrong;
    }
  deallog << "index_of(position_of(c)) != c or not the cell at its centre: "
          << n_wrong << " of " << tank.n_cells() << std::endl;

  parallel::distributed::Triangulation<2> domain(
    MPI_COMM_WORLD,
    Triangulation<2>::limit_level_difference_at_vertices);
  create_harvester_mesh(domain, layout, parameters.mesh);
  check_map(domain, tank, "domain mesh", true);

  Triangulation<2> tank_mesh;
  GridGenerator::subdivided_hyper_rectangle(
    tank_mesh,
    {tank.n_cells(0), tank.n_cells(1)},
    tank.box().get_boundary_points().first,
    tank.box().get_boundary_points().second);
  refine_tank_walls(tank_mesh, tank, 2, false);
  check_map(tank_mesh, tank, "tank mesh, wall refinement 2", false);
}
