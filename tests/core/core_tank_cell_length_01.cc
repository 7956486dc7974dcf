// <Mesh/Tank cell length>: the tank's cells along x follow the tank length
// at a fixed cell length, as the tank-length study of Sec. 3.1.2.1 needs
// (16 x 80 to 128 x 80 cells for L_t = 2.54 to 20.32 cm at 0.127/80 m).
// Every value of prm/study_tank_length_config1.prm and _config2.prm is
// read as the study reads it (the scene with <Geometry/Tank length> set);
// the cells must be L_t / (0.127 / 80) along x and 80 along y. Without the
// entry (0) the cells are those of <Mesh/Tank cells>.

#include <ferroslosh/coupling/harvester_parameters.h>

#include <deal.II/base/mpi.h>

#include <fstream>

#include "../tests.h"

using namespace ferroslosh;

int
main(int argc, char *argv[])
{
  Utilities::MPI::MPI_InitFinalize mpi(argc, argv, 1);
  initlog();
  const std::string prm_folder = std::string(SOURCE_DIR) + "/../../prm/";
  for (const std::string config : {"1", "2"})
    {
      const HarvesterParameters study = HarvesterParameters::read(
        prm_folder + "study_tank_length_config" + config + ".prm");
      deallog << "study_tank_length_config" << config << ": <"
              << study.study.entry << ">, tank cell length "
              << study.mesh.tank_cell_length << " m" << std::endl;
      for (const auto &value : study.study.values)
        {
          {
            std::ofstream prm("tank_length.prm");
            prm << "include " << prm_folder << "study_tank_length_config"
                << config << ".prm\n"
                << "subsection Geometry\n  set Tank length = " << value
                << "\nend\n";
          }
          const auto p = HarvesterParameters::read("tank_length.prm");
          deallog << "  L_t = " << value << " m: " << p.mesh.tank_cells[0]
                  << " x " << p.mesh.tank_cells[1] << " tank cells"
                  << std::endl;
        }
    }
  const auto plain =
    HarvesterParameters::read(prm_folder + "chapter3_config1.prm");
  deallog << "chapter3_config1 (no cell length): " << plain.mesh.tank_cells[0]
          << " x " << plain.mesh.tank_cells[1] << " tank cells" << std::endl;
}
