// One-way against two-way coupling on the static layer of Config. 1 (2.5 cm
// of fluid at rest, 20^2 tank cells). The fluid's magnetization adds
// mu0 int M to the coil flux: one-way coupling takes M = chi f H0 with the
// field H0 of the magnets alone, two-way M = chi_bar H with the field that the
// magnetized fluid itself weakens (demagnetization, Sec. 2.3.2.5). The two M
// agree as chi -> 0 and differ at first order in chi, one-way the larger: the
// printed relative difference of each winding's mu0 int M must fall about
// tenfold per decade of chi. The total linkages differ also by mu0 int
// (H - H0), first order in chi as well; printed for reference. Only the
// vertical winding (int M_x) is compared: the layer is symmetric about the
// tank's centre, so the horizontal winding's int M_y vanishes (to 1e-9 of
// int M_x) and its relative difference is round-off.

#include <ferroslosh/coupling/coupled_harvester.h>
#include <ferroslosh/coupling/harvester_parameters.h>

#include <deal.II/base/mpi.h>

#include <array>
#include <cmath>
#include <fstream>
#include <sstream>

#include "../tests.h"

using namespace ferroslosh;

namespace
{
  // Flux linkages at t = 0 of a short run (no shaking).
  CoupledHarvester<2>::RunSummary
  run(const std::string &coupling, const double susceptibility)
  {
    std::ostringstream prm;
    prm << "include " << SOURCE_DIR << "/../../prm/config1.prm\n"
        << "subsection Scene\n set Name = static_layer\n set Coupling = "
        << coupling << "\nend\n"
        << "subsection Ferrofluid\n set Susceptibility = " << susceptibility
        << "\nend\n"
        << "subsection Mesh\n set Tank cells = 20, 20\nend\n"
        << "subsection Excitation\n set Acceleration amplitude = 0\n"
        << " set Frequency = 100\n set RMS cycles = 0, 1\nend\n"
        << "subsection Output\n set Output directory = static_layer_out\n"
        << " set Print timing = false\nend\n";
    // Through a file: includes resolve against the including file's folder.
    std::ofstream("static_layer.prm") << prm.str();
    std::ostringstream        screen;
    const HarvesterParameters parameters =
      HarvesterParameters::read("static_layer.prm");
    CoupledHarvester<2> harvester(MPI_COMM_WORLD, parameters, screen);
    harvester.run();
    return harvester.get_run_summary();
  }
} // namespace

int
main(int argc, char *argv[])
{
  Utilities::MPI::MPI_InitFinalize mpi(argc, argv, 1);
  initlog();
  std::vector<std::array<double, 2>> differences;
  bool                               one_way_larger = true;
  for (const double chi : {0.1, 0.01, 0.001})
    {
      const auto            one        = run("one-way", chi);
      const auto            two        = run("two-way", chi);
      std::array<double, 2> difference = {{0, 0}};
      for (unsigned int w = 1; w < 2; ++w)
        {
          const double m1 = one.initial_magnetization_linkage[w],
                       m2 = two.initial_magnetization_linkage[w];
          difference[w]   = (m1 - m2) / m1;
          one_way_larger  = one_way_larger && std::abs(m1) > std::abs(m2);
          deallog
            << "chi = " << chi << (w == 0 ? ", horizontal" : ", vertical")
            << " winding: mu0 int M one-way " << 1e6 * m1 << " uWb, two-way "
            << 1e6 * m2 << " uWb, relative difference " << difference[w]
            << "; fluid's share of the linkage one-way "
            << 1e6 * (one.initial_flux_linkage[w] - one.magnet_flux_linkage[w])
            << " uWb, two-way "
            << 1e6 * (two.initial_flux_linkage[w] - one.magnet_flux_linkage[w])
            << " uWb" << std::endl;
        }
      differences.push_back(difference);
    }
  bool first_order = true;
  for (unsigned int w = 1; w < 2; ++w)
    for (unsigned int k = 1; k < 3; ++k)
      {
        const double ratio = differences[k][w] / differences[k - 1][w];
        deallog << (w == 0 ? "horizontal" : "vertical")
                << ": difference ratio per decade of chi " << ratio
                << std::endl;
        first_order = first_order && std::abs(ratio - 0.1) < 0.03;
      }
  deallog << "first order in chi (ratios in [0.07, 0.13]): "
          << (first_order ? "yes" : "NO") << std::endl
          << "one-way magnetization larger: " << (one_way_larger ? "yes" : "NO")
          << std::endl;
}
