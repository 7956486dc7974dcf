// Stability at the extremes of chapter 3: the harvester tank (12.7 cm, 2.5 cm
// of EFH3 under air, density ratio 1420 : 1.2, surface tension) shaken at
// 2 m/s^2 at its first-mode frequency for 10 s with the highest viscosity of
// Fig. 3.12 (48 mPa s), 20^2 tank cells
// (benchmarks/sloshing/inputs/stability_high_viscosity.prm; the lowest
// viscosity, which takes longer, is in benchmarks/sloshing/
// stability_extremes.py). Waves break and droplets may form; what must hold
// is printed: a finite velocity over the whole run, the fluid volume
// conserved to 1e-12, 0 <= f <= 1 and the end time reached. The breaking
// waves themselves depend on round-off and are not compared.

#include <ferroslosh/coupling/coupled_harvester.h>
#include <ferroslosh/coupling/harvester_parameters.h>

#include <deal.II/base/mpi.h>

#include <cmath>
#include <fstream>
#include <sstream>

#include "../tests.h"

using namespace ferroslosh;

int
main(int argc, char *argv[])
{
  Utilities::MPI::MPI_InitFinalize mpi(argc, argv, 1);
  initlog();
  std::ofstream("stability.prm")
    << "include " << SOURCE_DIR
    << "/../../benchmarks/sloshing/inputs/stability_high_viscosity.prm\n"
    << "subsection Output\n set Output directory = stability_out\n"
    << " set Print timing = false\nend\n";
  const HarvesterParameters parameters =
    HarvesterParameters::read("stability.prm");
  std::ostringstream  screen;
  CoupledHarvester<2> harvester(MPI_COMM_WORLD, parameters, screen);
  harvester.run();
  const auto &s = harvester.get_run_summary();
  deallog << "finite velocity over the run: "
          << (std::isfinite(s.max_velocity) ? "yes" : "NO") << std::endl
          << "volume conserved to 1e-12: "
          << (s.volume_error <= 1e-12 ? "yes" : "NO") << std::endl
          << "0 <= f <= 1: " << (s.f_min >= 0 && s.f_max <= 1 ? "yes" : "NO")
          << std::endl
          << "reached t = 10 s: "
          << (std::abs(s.end_time - 10) < 1e-9 ? "yes" : "NO") << std::endl;
}
