// Bad design-study input stops the study before any point runs, with an
// InputError naming the entry: every tests/inputs/bad_study_*.prm (an
// unknown entry or section, no values, values that do not increase, a
// value outside the entry's own range, a scene without the flow, values
// without an entry), and a value that the scene refuses though the entry's
// Pattern accepts it (a fill depth above the tank height), which only
// parsing the scene with that value finds. Nothing may be written.

#include <ferroslosh/coupling/design_study.h>

#include <deal.II/base/mpi.h>

#include <algorithm>
#include <filesystem>
#include <fstream>

#include "../tests.h"

using namespace ferroslosh;

namespace
{
  void
  try_study(const std::string &file, const std::string &label)
  {
    std::string message = "NO ERROR";
    try
      {
        DesignStudy study(MPI_COMM_WORLD, file);
      }
    catch (const InputError &e)
      {
        message = e.what();
        // Paths differ between machines: keep the file names only.
        const std::string folder =
          std::filesystem::path(file).parent_path().string();
        for (auto at = message.find(folder + "/");
             !folder.empty() && at != std::string::npos;
             at = message.find(folder + "/"))
          message.erase(at, folder.size() + 1);
      }
    deallog << label << ": " << message << std::endl;
  }
} // namespace

int
main(int argc, char *argv[])
{
  Utilities::MPI::MPI_InitFinalize mpi(argc, argv, 1);
  initlog();
  std::filesystem::remove_all("results");
  std::filesystem::remove_all("study_results");

  const std::filesystem::path inputs =
    std::filesystem::path(SOURCE_DIR) / ".." / "inputs";
  std::vector<std::filesystem::path> files;
  for (const auto &entry : std::filesystem::directory_iterator(inputs))
    if (entry.path().filename().string().rfind("bad_study_", 0) == 0)
      files.push_back(entry.path());
  std::sort(files.begin(), files.end());
  for (const auto &file : files)
    try_study(file.string(), file.filename().string());

  {
    std::ofstream prm("study_fill_above_tank.prm");
    prm << "include " << inputs.string() << "/study_two_values.prm\n"
        << "subsection Study\n"
        << "  set Entry  = Geometry/Fill depth\n"
        << "  set Values = 0.025, 0.13\n"
        << "end\n";
  }
  try_study("study_fill_above_tank.prm", "fill depth 0.13 m > tank height");

  deallog << "results/ written: "
          << (std::filesystem::exists("results") ? "yes" : "no")
          << ", study_results/ written: "
          << (std::filesystem::exists("study_results") ? "yes" : "no")
          << std::endl;
}
