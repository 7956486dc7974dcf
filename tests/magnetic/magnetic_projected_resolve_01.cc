// The projected start of a re-solve (<Magnetics/Projection basis>,
// MagneticProblem::project_start()) on Config. 1 at 40^2 tank cells: the
// flat layer tilts by 1 ... 4 mm across the tank in four re-solves at
// <Correction tolerance> = 1e-2, started from the last field and from the
// Galerkin projection onto the last four fields. The last re-solve's change
// of int By is compared with a cold tight solve of the 4 mm tilt: the
// projected start must take fewer CG iterations over the four and stay
// accurate to 1e-2. Then the 2 mm tilt comes back: its field lies in the
// span, so the projection recovers it and the re-solve needs (almost) no
// iteration, where the last field's start needs several, and the flux
// equals the first 2 mm re-solve's to about that solve's tolerance.


#include <deal.II/base/mpi.h>

#include <cmath>

#include "../tests.h"
#include "tilted_layer.h"

using namespace ferroslosh;

using tests::scene;
using tests::tilted;

int
main(int argc, char *argv[])
{
  Utilities::MPI::MPI_InitFinalize mpi(argc, argv, 1);
  initlog();

  const std::vector<std::string> tilts = {"0.001", "0.002", "0.003", "0.004"};

  const auto [flat, exact] = tests::flat_and_tilted_flux(tilts.back());

  unsigned int total_iterations[2] = {0, 0};
  double       last_error[2];
  for (const unsigned int basis : {0u, 4u})
    {
      const bool                           projected = basis > 0;
      verification::StaticMagneticSolve<2> run(
        MPI_COMM_WORLD,
        scene(1e-2,
              "  set Projection basis = " + std::to_string(basis) + "\n"));
      deallog << (projected ? "projected start (4 fields):" : "last field:");
      double flux_2mm = 0;
      for (const auto &tilt : tilts)
        {
          run.problem->update_volume_fraction(tilted(run.tank, tilt));
          const auto report = run.problem->solve();
          deallog << ' ' << report.iterations;
          total_iterations[projected] += report.iterations;
          if (tilt == "0.002")
            flux_2mm = run.problem->flux_integrals(run.layout.coil_region)
                         .flux_density[1];
        }
      const double change =
        run.problem->flux_integrals(run.layout.coil_region).flux_density[1];
      last_error[projected] = std::abs(change - exact) / std::abs(exact - flat);
      deallog << " CG iterations; ";

      run.problem->update_volume_fraction(tilted(run.tank, "0.002"));
      const auto   report = run.problem->solve();
      const double back =
        run.problem->flux_integrals(run.layout.coil_region).flux_density[1];
      deallog << "back to 2 mm: " << report.iterations
              << " CG iterations, its int By within 1e-3 of the 4 mm change "
                 "of the first 2 mm solve's: "
              << (std::abs(back - flux_2mm) < 1e-3 * std::abs(exact - flat) ?
                    "yes" :
                    "no")
              << std::endl;
    }
  deallog << "change of int By by the 4 mm tilt: " << 1e6 * (exact - flat)
          << " uWb/m" << std::endl;
  deallog << "projected start: "
          << (total_iterations[1] < total_iterations[0] ?
                "fewer iterations" :
                "NOT FEWER ITERATIONS")
          << ", its error of the 4 mm change "
          << (last_error[1] < 1e-2 ? "below 1e-2" : "NOT BELOW 1e-2")
          << " (the last field's start: "
          << (last_error[0] < 1e-2 ? "below 1e-2" : "NOT BELOW 1e-2") << ")"
          << std::endl;
}
