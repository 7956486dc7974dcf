// The check of the stability tests at the extremes of chapter 3: run one
// input of benchmarks/sloshing/inputs (the harvester tank, 12.7 cm, 2.5 cm
// of EFH3 under air, density ratio 1420 : 1.2, surface tension, shaken at
// 2 m/s^2 at its first-mode frequency for 10 s at 20^2 tank cells) and
// print what must hold: a finite velocity over the whole run, the fluid
// volume conserved to 1e-12, 0 <= f <= 1 and the end time reached. Waves
// break and droplets may form; the breaking waves themselves depend on
// round-off and are not compared. A divergence ends the run with an
// exception (non-finite velocity) and fails the test.

#ifndef ferroslosh_tests_stability_extremes_h
#define ferroslosh_tests_stability_extremes_h

#include <ferroslosh/coupling/coupled_harvester.h>
#include <ferroslosh/coupling/harvester_parameters.h>

#include <cmath>
#include <fstream>
#include <sstream>
#include <string>

#include "../tests.h"

inline void
check_stability_extreme(const std::string &input)
{
  using namespace ferroslosh;
  std::ofstream("stability.prm")
    << "include " << SOURCE_DIR << "/../../benchmarks/sloshing/inputs/" << input
    << ".prm\n"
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

#endif
