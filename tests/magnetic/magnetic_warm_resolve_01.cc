// Re-solving after the fluid moved (Config. 1, 40^2 tank cells, the flat
// layer tilted by 2 mm across the tank):
// 1. the incremental matrix update (only the cells whose chi changed) gives
//    the same flux integrals as a full re-assembly and a cold solve;
// 2. a loose re-solve (Correction tolerance 1e-1) from the previous solution
//    has a visible flux error, and the adjoint correction with adjoints of
//    the previous state removes most of it;
// 3. the AMG built from a matrix snapshot stays usable after the update;
// 4. a refresh of the adjoints on the tilted state starts from the stale
//    ones: it takes fewer CG iterations than their cold solve, and the
//    correction with the refreshed adjoints is more accurate than with the
//    stale ones.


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

  // Reference: the tilted state assembled and solved cold.
  verification::StaticMagneticSolve<2> reference(MPI_COMM_WORLD, scene(1e-8));
  const auto fractions = tilted(reference.tank, "0.002");
  reference.problem->setup_dofs(); // forget the flat solution: a cold solve
  reference.problem->assemble_system(fractions);
  reference.problem->build_preconditioner();
  reference.problem->solve();
  const auto exact =
    reference.problem->flux_integrals(reference.layout.coil_region)
      .flux_density;

  // 1. Incremental update from the flat state, tight re-solve.
  verification::StaticMagneticSolve<2> tight(MPI_COMM_WORLD, scene(1e-12));
  const auto                           flat =
    tight.problem->flux_integrals(tight.layout.coil_region).flux_density;
  const unsigned int changed = tight.problem->update_volume_fraction(fractions);
  const auto         report  = tight.problem->solve();
  const auto         updated =
    tight.problem->flux_integrals(tight.layout.coil_region).flux_density;
  deallog << "cells changed: " << changed << ", re-solve CG iterations "
          << (report.iterations < reference.report.iterations + 10 ? "fine" :
                                                                     "TOO MANY")
          << std::endl;
  deallog << "change of int By by the tilt: " << 1e6 * (exact[1] - flat[1])
          << " uWb/m" << std::endl;
  deallog << "incremental update vs re-assembly, int By: "
          << (std::abs(updated[1] - exact[1]) <
                  1e-8 * std::abs(exact[1] - flat[1]) ?
                "agree to 1e-8 of the change" :
                "DIFFER")
          << std::endl;

  // 2. A loose re-solve, plain and adjoint-corrected.
  verification::StaticMagneticSolve<2> loose(MPI_COMM_WORLD, scene(1e-1));
  loose.problem->compute_flux_adjoints(loose.layout.coil_region);
  const unsigned int cold_adjoint_iterations =
    loose.problem->n_adjoint_iterations();
  loose.problem->update_volume_fraction(fractions);
  loose.problem->solve();
  const double plain =
    loose.problem->flux_integrals(loose.layout.coil_region).flux_density[1];
  const double corrected =
    loose.problem->corrected_flux_integrals(loose.layout.coil_region)[1];
  const double plain_error =
    std::abs(plain - exact[1]) / std::abs(exact[1] - flat[1]);
  const double corrected_error =
    std::abs(corrected - exact[1]) / std::abs(exact[1] - flat[1]);
  deallog << "loose re-solve: error of the change of int By, plain "
          << (plain_error > 1e-3 ? "above 1e-3" : "BELOW 1e-3")
          << ", adjoint-corrected "
          << (corrected_error < 0.1 * plain_error ? "10x smaller or better" :
                                                    "NOT SMALLER")
          << std::endl;

  // 4. The adjoints refreshed on the tilted state, warm.
  loose.problem->compute_flux_adjoints(loose.layout.coil_region);
  const unsigned int warm_adjoint_iterations =
    loose.problem->n_adjoint_iterations() - cold_adjoint_iterations;
  const double refreshed_error =
    std::abs(
      loose.problem->corrected_flux_integrals(loose.layout.coil_region)[1] -
      exact[1]) /
    std::abs(exact[1] - flat[1]);
  deallog << "adjoint refresh: CG iterations "
          << (warm_adjoint_iterations > 0 &&
                  2 * warm_adjoint_iterations < cold_adjoint_iterations ?
                "under half the cold solve's" :
                "NOT FEWER THAN HALF")
          << ", corrected error "
          << (refreshed_error < 0.5 * corrected_error ?
                "under half the stale adjoints'" :
                "NOT SMALLER")
          << std::endl;
}
