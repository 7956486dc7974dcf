// Test (c) of issue 2: a flat layer of chi = 3.52 whose surface lies on a row
// of cell faces, in an applied field 60 degrees from the surface. Across the
// surface the normal flux density is continuous, so just inside
// H_n = H_n(outside) / (1 + chi), and the tangential field is unchanged.
// Prints |(1 + chi) H_n(below) / H_n(above) - 1| and
// |H_t(below) / H_t(above) - 1| (largest over three points of the surface)
// for 20^2, 40^2, 80^2 tank cells; both must be below 1% at 80^2.

#include <ferroslosh/magnetic/verification.h>

#include <deal.II/base/mpi.h>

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
      r = verification::flat_layer_case(MPI_COMM_WORLD, n);
      deallog << "tank cells " << n << "^2, DoFs " << r.n_dofs
              << ", normal jump error " << 100 * r.error
              << " %, tangential error " << 100 * r.second_error << " %"
              << std::endl;
    }
  deallog << "within 1% at 80^2: "
          << (r.error < 0.01 && r.second_error < 0.01 ? "yes" : "NO")
          << std::endl;
}
