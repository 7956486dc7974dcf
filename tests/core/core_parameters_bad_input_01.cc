// Every bad input of tests/inputs/bad_*.prm stops the parameter reading with
// an InputError whose message names the entry (or the file) and the allowed
// range. Prints the messages, so that a change of wording is seen in review.

#include <ferroslosh/coupling/harvester_parameters.h>

#include <deal.II/base/mpi.h>

#include <algorithm>
#include <filesystem>

#include "../tests.h"

using namespace ferroslosh;

int
main(int argc, char *argv[])
{
  Utilities::MPI::MPI_InitFinalize mpi(argc, argv, 1);
  initlog();
  const std::filesystem::path inputs =
    std::filesystem::path(SOURCE_DIR) / ".." / "inputs";
  std::vector<std::filesystem::path> files;
  for (const auto &entry : std::filesystem::directory_iterator(inputs))
    if (entry.path().filename().string().rfind("bad_", 0) == 0)
      files.push_back(entry.path());
  std::sort(files.begin(), files.end());
  for (const auto &file : files)
    {
      std::string message = "NO ERROR";
      try
        {
          HarvesterParameters::read(file.string());
        }
      catch (const InputError &e)
        {
          message = e.what();
          // Paths differ between machines: keep the file name only.
          const std::string folder = file.parent_path().string() + "/";
          for (auto at = message.find(folder); at != std::string::npos;
               at      = message.find(folder))
            message.erase(at, folder.size());
        }
      deallog << file.filename().string() << ": " << message << std::endl;
    }
}
