// Test (d) of issue 2: the domain-size study of Sec. 2.2.1.1. Config. 1 of
// the harvester (2.5 cm of EFH3, magnets beside the tank, 40^2 tank cells)
// on domains 5, 8, 10, 15 and 20 times the box around tank and magnets. The
// potential psi (pinned at the centre of each domain's top boundary, as Eq.
// 2.11) is sampled on a 21 x 21 grid over the box around tank and magnets;
// printed is its discrete L2 difference to the 20x domain relative to the
// 20x norm, as is and with each sample's mean removed. The dissertation
// finds the 10x and 20x potentials within 1.5%.

#include <ferroslosh/magnetic/verification.h>

#include <deal.II/base/mpi.h>

#include <cmath>

#include "../tests.h"

using namespace ferroslosh;

int
main(int argc, char *argv[])
{
  Utilities::MPI::MPI_InitFinalize mpi(argc, argv, 1);
  initlog();

  std::vector<std::vector<double>> potentials;
  const std::vector<double>        factors = {5, 8, 10, 15, 20};
  for (const double factor : factors)
    {
      const auto parameters = HarvesterParameters::from_string(
        verification::scene_text("subsection Geometry\n"
                                 "  set Domain factor = " +
                                 std::to_string(factor) +
                                 "\nend\n"
                                 "subsection Mesh\n"
                                 "  set Tank cells = 40, 40\n"
                                 "end\n"));
      const verification::StaticMagneticSolve<2> solve(MPI_COMM_WORLD,
                                                       parameters);
      const auto                                &core = solve.layout.core;
      std::vector<Point<2>>                      points;
      for (unsigned int i = 0; i <= 20; ++i)
        for (unsigned int j = 0; j <= 20; ++j)
          points.emplace_back(core.lower_bound(0) +
                                core.side_length(0) * i / 20.,
                              core.lower_bound(1) +
                                core.side_length(1) * j / 20.);
      std::vector<double> psi;
      for (const auto &s : solve.problem->field_at_points(points))
        psi.push_back(s.potential);
      potentials.push_back(psi);
    }

  const auto &reference      = potentials.back();
  double      reference_mean = 0;
  for (const double v : reference)
    reference_mean += v / reference.size();
  for (unsigned int k = 0; k < factors.size(); ++k)
    {
      double mean = 0;
      for (const double v : potentials[k])
        mean += v / reference.size();
      double difference = 0, centred_difference = 0, norm = 0, centred_norm = 0;
      for (unsigned int i = 0; i < reference.size(); ++i)
        {
          const double d = potentials[k][i] - reference[i];
          const double c = d - (mean - reference_mean);
          difference += d * d;
          centred_difference += c * c;
          norm += reference[i] * reference[i];
          centred_norm +=
            (reference[i] - reference_mean) * (reference[i] - reference_mean);
        }
      deallog << "domain factor " << factors[k]
              << ": |psi - psi_20| / |psi_20| = "
              << 100 * std::sqrt(difference / norm) << " %, without the mean "
              << 100 * std::sqrt(centred_difference / centred_norm) << " %"
              << std::endl;
      if (factors[k] == 10)
        deallog << "10x within 1.5% of 20x: "
                << (std::sqrt(difference / norm) < 0.015 ? "yes" : "NO")
                << std::endl;
    }
}
