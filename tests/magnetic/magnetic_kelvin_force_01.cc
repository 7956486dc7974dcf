// The Kelvin force mu0 (M.grad)H on a weakly magnetizable layer (chi = 1e-3)
// in the bottom 2.54 cm of the tank, next to a bar magnet: its integral over
// the layer against mu0 chi / 2 oint |H|^2 n ds with the closed-form field of
// the magnet (exact for curl-free H, up to the O(chi) self-field). Prints the
// relative error of the total force for 20^2, 40^2, 80^2 tank cells.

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
  verification::CaseResult r{};
  for (const unsigned int n : {20u, 40u, 80u})
    {
      r = verification::kelvin_force_case(MPI_COMM_WORLD, n);
      deallog << "tank cells " << n << "^2: error of the total Kelvin force "
              << 100 * r.error << " %, of its x component "
              << 100 * r.second_error << " %" << std::endl;
    }
  deallog << "within 2% at 80^2: " << (r.error < 0.02 ? "yes" : "NO")
          << std::endl;
}
