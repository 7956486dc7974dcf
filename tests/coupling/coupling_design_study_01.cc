// A tiny design study (tests/inputs/study_two_values.prm: the chapter-3
// Config. 1 at 20^2 tank cells, one cycle per point, <Magnets/Distance to
// tank> = 0.03 and 0.05 m, each a scan of 3 frequencies around Eq. 3.1),
// from an empty folder: the study's table of both windings. Then the study
// is resumed as after a kill: the second value's value.csv and one of its
// point.csv files are removed and the study runs again. It must run that
// one point only (the first value done, the other points read) and write
// the same study.csv but for the wall times. The 2-rank run spreads each
// batch's points over the ranks, each point on one rank as in the serial
// study, and must print the same tables.

#include <ferroslosh/coupling/design_study.h>

#include <deal.II/base/mpi.h>

#include <filesystem>
#include <fstream>
#include <iostream>
#include <sstream>

#include "../tests.h"

using namespace ferroslosh;

namespace
{
  /** study.csv without its wall-time column (the 9th). */
  std::string
  study_without_wall_times(const std::string &directory)
  {
    std::ifstream      in(directory + "/study.csv");
    std::ostringstream out;
    std::string        line;
    while (std::getline(in, line))
      {
        if (line.empty() || line[0] == '#')
          continue;
        const auto items = Utilities::split_string_list(line, ',');
        for (unsigned int i = 0; i < items.size(); ++i)
          if (i != 8)
            out << items[i] << (i + 1 < items.size() ? "," : "");
        out << '\n';
      }
    return out.str();
  }
} // namespace

int
main(int argc, char *argv[])
{
  Utilities::MPI::MPI_InitFinalize mpi(argc, argv, 1);
  const bool root = Utilities::MPI::this_mpi_process(MPI_COMM_WORLD) == 0;
  // The serial and the 2-rank variants run in the same folder, perhaps at
  // the same time: each its own scene and output folder.
  const std::string name =
    "study_" + std::to_string(Utilities::MPI::n_mpi_processes(MPI_COMM_WORLD)) +
    "_ranks";
  const std::string directory = name + "_results";
  if (root)
    {
      std::filesystem::remove_all(directory);
      std::ofstream prm(name + ".prm");
      prm << "include " << SOURCE_DIR << "/../inputs/study_two_values.prm\n"
          << "subsection Output\n  set Output directory = " << directory
          << "\nend\n";
    }
  MPI_Barrier(MPI_COMM_WORLD);

  if (root)
    std::cout << "--- the study from an empty folder" << std::endl;
  DesignStudy(MPI_COMM_WORLD, name + ".prm").run();
  const std::string first = study_without_wall_times(directory);

  // As if killed during the second value: its value.csv and its last
  // point.csv gone.
  const std::string value = DesignStudy::value_directory(directory, "0.05");
  if (root)
    {
      std::filesystem::remove(value + "/value.csv");
      std::filesystem::path last;
      for (const auto &entry : std::filesystem::directory_iterator(value))
        if (entry.is_directory() && entry.path() > last)
          last = entry.path();
      std::filesystem::remove(last / "point.csv");
      std::cout << "--- removed " << value << "/value.csv and "
                << last.filename().string() << "/point.csv" << std::endl;
    }
  MPI_Barrier(MPI_COMM_WORLD);

  if (root)
    std::cout << "--- the study resumed" << std::endl;
  DesignStudy(MPI_COMM_WORLD, name + ".prm").run();
  if (root)
    std::cout << "--- study.csv of the resumed study "
              << (study_without_wall_times(directory) == first ? "equals" :
                                                                 "DIFFERS FROM")
              << " the first but for the wall times" << std::endl;
}
