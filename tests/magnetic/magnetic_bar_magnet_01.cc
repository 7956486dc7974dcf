// Test (a) of issue 2: one bar magnet (1.27 x 2.45 cm, B0 = 0.38 T along x)
// beside the empty tank, against the closed-form 2-D field of a uniformly
// magnetized rectangle (pole-face charges). Prints the relative L2 and max
// errors of B on two lines outside the magnet for 20^2, 40^2, 80^2 tank cells
// and the observed order; at the default 80^2 the L2 error must be < 1%.
// First checks the closed form itself against brute-force quadrature of the
// pole-face charges.

#include <ferroslosh/magnetic/verification.h>

#include <deal.II/base/mpi.h>
#include <deal.II/base/quadrature_lib.h>

#include <cmath>

#include "../tests.h"

using namespace ferroslosh;

namespace
{
  // Field of the rectangle by Gauss quadrature over its four faces.
  Tensor<1, 2>
  quadrature_field(const Point<2>     &c,
                   const Tensor<1, 2> &size,
                   const Tensor<1, 2> &b0,
                   const Point<2>     &p)
  {
    const Tensor<1, 2> M = b0 / vacuum_permeability;
    const QGauss<1>    gauss(40);
    Tensor<1, 2>       H;
    for (unsigned int face = 0; face < 4; ++face)
      {
        const unsigned int normal = face / 2, along = 1 - normal;
        const double       sign     = (face % 2 == 0) ? -1. : 1.;
        const double       sigma    = sign * M[normal];
        const double       position = c[normal] + sign * 0.5 * size[normal];
        // 64 panels so that points close to a face are resolved.
        for (unsigned int panel = 0; panel < 64; ++panel)
          for (unsigned int q = 0; q < gauss.size(); ++q)
            {
              const double t = (panel + gauss.point(q)[0]) / 64. - 0.5;
              Point<2>     s;
              s[normal]            = position;
              s[along]             = c[along] + t * size[along];
              const Tensor<1, 2> r = p - s;
              H += sigma / (2 * numbers::PI) * r / r.norm_square() *
                   gauss.weight(q) * size[along] / 64.;
            }
      }
    return H;
  }
} // namespace

int
main(int argc, char *argv[])
{
  Utilities::MPI::MPI_InitFinalize mpi(argc, argv, 1);
  initlog();

  const Point<2>     centre(0.11, 0.);
  const Tensor<1, 2> size({0.0127, 0.0245});
  const Tensor<1, 2> b0({0.38, 0.});
  double             worst = 0;
  for (const Point<2> p : {Point<2>(0.06, 0.),
                           Point<2>(0.1, 0.02),
                           Point<2>(0.13, -0.03),
                           Point<2>(0.11, 0.)})
    {
      const Tensor<1, 2> exact = quadrature_field(centre, size, b0, p);
      worst =
        std::max(worst,
                 (verification::rectangle_magnet_field(centre, size, b0, p) -
                  exact)
                     .norm() /
                   exact.norm());
    }
  deallog << "closed form vs quadrature: "
          << (worst < 1e-8 ? "agree to 1e-8" : "DIFFER") << std::endl;

  double previous = 0;
  for (const unsigned int n : {20u, 40u, 80u})
    {
      const auto r = verification::bar_magnet_case(MPI_COMM_WORLD, n);
      deallog << "tank cells " << n << "^2, DoFs " << r.n_dofs
              << ", B error L2 " << 100 * r.error << " %, max "
              << 100 * r.second_error << " %";
      if (previous > 0)
        deallog << ", order " << std::log2(previous / r.error);
      deallog << std::endl;
      previous = r.error;
    }
  deallog << "L2 error at 80^2 below 1%: " << (previous < 0.01 ? "yes" : "NO")
          << std::endl;
}
