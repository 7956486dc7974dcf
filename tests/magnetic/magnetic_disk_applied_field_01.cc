// Test (b) of issue 2: a disk of chi = 3.52 (R = 4 cm, exact sub-cell volume
// fractions, harmonic-mean susceptibility in the cut cells) in the uniform
// field H0 = (1000, 0) A/m applied through the outer boundary. Inside, the
// exact field is uniform, H = 2/(2 + chi) H0 = 362.32 A/m. Prints the error
// of the mean and the largest pointwise error over r < R/2 for 20^2, 40^2,
// 80^2 tank cells (R/h = 6.3, 12.6, 25.2); at 80^2 both must be below 1%.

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
  deallog << "exact H inside: " << 2. / (2. + 3.52) * 1000. << " A/m"
          << std::endl;
  verification::CaseResult r{};
  for (const unsigned int n : {20u, 40u, 80u})
    {
      r = verification::disk_in_uniform_field_case(MPI_COMM_WORLD, n);
      deallog << "tank cells " << n << "^2 (R/h = " << 0.04 / (0.127 / n)
              << "), DoFs " << r.n_dofs << ", error of the mean "
              << 100 * r.error << " %, max " << 100 * r.second_error << " %"
              << std::endl;
    }
  deallog << "within 1% at 80^2: "
          << (r.error < 0.01 && r.second_error < 0.01 ? "yes" : "NO")
          << std::endl;
}
