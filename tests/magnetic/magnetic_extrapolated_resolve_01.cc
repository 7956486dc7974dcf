// The extrapolated start of a re-solve (<Magnetics/Extrapolated start>,
// MagneticProblem::solve(true)) on Config. 1 at 40^2 tank cells: the flat
// layer tilts by 1, 2 and 3 mm across the tank in three re-solves at
// <Correction tolerance> = 1e-2, once started from the last field and once
// from the field extrapolated from the last two. The last re-solve's
// change of int By is compared with a cold tight solve of the 3 mm tilt:
// the extrapolated start must take fewer CG iterations and reach at least
// the same accuracy (it stops at the residual the plain start stops at).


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

  const std::vector<std::string> tilts = {"0.001", "0.002", "0.003"};

  const auto [flat, exact] = tests::flat_and_tilted_flux(tilts.back());

  unsigned int last_iterations[2];
  double       last_error[2];
  for (const bool extrapolate : {false, true})
    {
      verification::StaticMagneticSolve<2> run(MPI_COMM_WORLD, scene(1e-2));
      deallog << (extrapolate ? "extrapolated" : "plain") << " start:";
      for (const auto &tilt : tilts)
        {
          run.problem->update_volume_fraction(tilted(run.tank, tilt));
          const auto report = run.problem->solve(extrapolate);
          deallog << ' ' << report.iterations;
          last_iterations[extrapolate] = report.iterations;
        }
      const double change =
        run.problem->flux_integrals(run.layout.coil_region).flux_density[1];
      last_error[extrapolate] =
        std::abs(change - exact) / std::abs(exact - flat);
      deallog << " CG iterations" << std::endl;
    }
  deallog << "change of int By by the 3 mm tilt: " << 1e6 * (exact - flat)
          << " uWb/m" << std::endl;
  deallog << "last re-solve: extrapolated start "
          << (last_iterations[1] < last_iterations[0] ? "fewer iterations" :
                                                        "NOT FEWER ITERATIONS")
          << ", its error of the change "
          << (last_error[1] <= last_error[0] ? "at most the plain start's" :
                                               "LARGER THAN THE PLAIN START'S")
          << (last_error[1] < 1e-2 ? ", below 1e-2" : ", NOT BELOW 1e-2")
          << std::endl;
}
