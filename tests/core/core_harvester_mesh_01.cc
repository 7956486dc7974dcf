// The harvester mesh of the four static configurations and the magnet pair:
// the tank is a uniform block of exactly Tank cells, the magnets' and the
// coil region's areas are tiled exactly by their cells (so their faces lie
// on cell faces), no cell is inverted, and the sizes are reported.

#include <ferroslosh/core/harvester_mesh.h>
#include <ferroslosh/coupling/harvester_parameters.h>

#include <deal.II/base/mpi.h>

#include <deal.II/distributed/tria.h>

#include <cmath>
#include <string>

#include "../tests.h"

using namespace ferroslosh;

int
main(int argc, char *argv[])
{
  Utilities::MPI::MPI_InitFinalize mpi(argc, argv, 1);
  initlog();

  const std::vector<std::string> scenes = {
    "subsection Magnets\n set Poles = aligned\nend\n",
    "subsection Magnets\n set Arrangement = above and below tank\nend\n",
    "subsection Magnets\n set Arrangement = beside tank\n"
    " set Height above surface = 0.06\nend\n",
    "subsection Magnets\n set Arrangement = explicit\n"
    " set Centres = -0.09715, 0; 0.09715, 0\n"
    " set Sizes = 0.0127, 0.0245; 0.0127, 0.0245\n"
    " set Remanent flux densities = 0.38, 0; -0.38, 0\nend\n",
    "subsection Mesh\n set Tank cells = 100, 60\nend\n"};
  for (const auto &scene : scenes)
    {
      const auto parameters = HarvesterParameters::from_string(scene);
      const HarvesterLayout<2> layout(parameters.geometry, parameters.magnets);
      parallel::distributed::Triangulation<2> triangulation(
        MPI_COMM_WORLD,
        Triangulation<2>::limit_level_difference_at_vertices);
      create_harvester_mesh(triangulation, layout, parameters.mesh);

      const unsigned int nx     = parameters.mesh.tank_cells[0];
      const unsigned int ny     = parameters.mesh.tank_cells[1];
      const double       hx     = layout.tank.side_length(0) / nx;
      const double       hy     = layout.tank.side_length(1) / ny;
      unsigned int       n_tank = 0, n_nonuniform = 0, n_inverted = 0;
      double             magnet_area = 0, coil_area = 0, total_area = 0;
      for (const auto &cell : triangulation.active_cell_iterators())
        {
          const double area = cell->measure();
          total_area += area;
          if (area <= 0)
            ++n_inverted;
          if (cell->material_id() == MaterialId::tank)
            {
              ++n_tank;
              const auto box = cell->bounding_box();
              if (std::abs(box.side_length(0) - hx) > 1e-12 ||
                  std::abs(box.side_length(1) - hy) > 1e-12 ||
                  std::abs(area - hx * hy) > 1e-14)
                ++n_nonuniform;
            }
          if (cell->material_id() == MaterialId::magnet)
            magnet_area += area;
          if (cell->material_id() == MaterialId::tank ||
              cell->material_id() == MaterialId::coil_gap)
            coil_area += area;
        }
      double exact_magnet_area = 0;
      for (const auto &m : layout.magnets)
        exact_magnet_area += m.volume();
      deallog << "cells " << triangulation.n_active_cells() << ", tank "
              << n_tank << " (" << nx << " x " << ny << " expected " << nx * ny
              << "), non-uniform tank cells " << n_nonuniform << ", inverted "
              << n_inverted << std::endl;
      deallog << "  magnet area error "
              << std::abs(magnet_area - exact_magnet_area) /
                   std::max(exact_magnet_area, 1e-300)
              << ", coil region area error "
              << std::abs(coil_area - layout.coil_region.volume()) /
                   layout.coil_region.volume()
              << ", domain area error "
              << std::abs(total_area - layout.domain.volume()) /
                   layout.domain.volume()
              << std::endl;
    }
}
