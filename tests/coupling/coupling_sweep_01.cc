// A two-point sweep of Config. 1 (tests/inputs/sweep_two_points.prm: 20^2
// tank cells, one cycle at 3.0 and 3.5 Hz) from an empty output folder: the
// sweep table of both windings. The 2-rank run spreads the two points over
// the ranks, each point on one rank as in the serial sweep, and must print
// the same table.

#include <ferroslosh/coupling/frequency_sweep.h>
#include <ferroslosh/coupling/harvester_parameters.h>

#include <deal.II/base/mpi.h>

#include <filesystem>
#include <iostream>

#include "../tests.h"

using namespace ferroslosh;

int
main(int argc, char *argv[])
{
  Utilities::MPI::MPI_InitFinalize mpi(argc, argv, 1);
  HarvesterParameters              parameters = HarvesterParameters::read(
    std::string(SOURCE_DIR) + "/../inputs/sweep_two_points.prm");
  // The serial and the 2-rank variants run in the same folder, perhaps at
  // the same time (ctest -j): each its own output folder.
  parameters.output.directory =
    "sweep_results_" +
    std::to_string(Utilities::MPI::n_mpi_processes(MPI_COMM_WORLD)) + "_ranks";
  // A rerun of the test must compute both points again.
  if (Utilities::MPI::this_mpi_process(MPI_COMM_WORLD) == 0)
    std::filesystem::remove_all(parameters.output.directory);
  MPI_Barrier(MPI_COMM_WORLD);
  FrequencySweep(MPI_COMM_WORLD, parameters).run();
}
