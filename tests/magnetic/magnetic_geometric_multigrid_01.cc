// The field's geometric multigrid (<Magnetics/Preconditioner> = geometric
// multigrid, FieldMultigrid) on Config. 1 with its 2.5 cm layer at 20^2 and
// 40^2 tank cells: the cold solve must give the field of the AMG-
// preconditioned solve (int Bx over the coil region to 1e-8), take the same
// number of CG iterations on both meshes to within 2 (the AMG's grows), and
// the warm re-solve after a 2 mm tilt and the adjoint-corrected flux must
// work through it as through the AMG. On 2 ranks the GMG's figures are the
// serial ones (the AMG's iterations differ with the partition).


#include <deal.II/base/mpi.h>

#include <cmath>
#include <iomanip>

#include "../tests.h"
#include "tilted_layer.h"

using namespace ferroslosh;

namespace
{
  HarvesterParameters
  scene(const unsigned int tank_cells, const std::string &preconditioner)
  {
    return HarvesterParameters::from_string(verification::scene_text(
      "subsection Mesh\n  set Tank cells = " + std::to_string(tank_cells) +
      ", " + std::to_string(tank_cells) +
      "\nend\n"
      "subsection Magnetics\n  set Preconditioner = " +
      preconditioner +
      "\n  set Correction tolerance = 1e-2\n"
      "  set Solver tolerance = 1e-12\nend\n"));
  }
} // namespace



int
main(int argc, char *argv[])
{
  Utilities::MPI::MPI_InitFinalize mpi(argc, argv, 1);
  initlog();
  if (Utilities::MPI::this_mpi_process(MPI_COMM_WORLD) != 0)
    deallog.depth_file(0);

  unsigned int gmg_iterations_20 = 0;
  for (const unsigned int n : {20u, 40u})
    {
      deallog << n << "^2 tank cells" << std::endl;
      double       cold_x[2], cold_flux[2], tilted_flux[2], corrected[2];
      unsigned int cold_iterations[2];
      for (const unsigned int gmg : {0u, 1u})
        {
          verification::StaticMagneticSolve<2> run(
            MPI_COMM_WORLD,
            scene(n, gmg ? "geometric multigrid" : "algebraic multigrid"));
          cold_iterations[gmg] = run.report.iterations;
          const auto cold =
            run.problem->flux_integrals(run.layout.coil_region).flux_density;
          cold_x[gmg]    = cold[0];
          cold_flux[gmg] = cold[1];
          run.problem->compute_flux_adjoints(run.layout.coil_region);
          run.problem->update_volume_fraction(tests::tilted(run.tank, "0.002"));
          const auto report = run.problem->solve();
          tilted_flux[gmg] =
            run.problem->flux_integrals(run.layout.coil_region).flux_density[1];
          corrected[gmg] =
            run.problem->corrected_flux_integrals(run.layout.coil_region)[1];
          deallog << "  " << (gmg ? "GMG" : "AMG") << ": cold CG iterations "
                  << cold_iterations[gmg] << (gmg ? "" : " (not compared)")
                  << ", re-solve "
                  << (report.iterations > 0 ? "converged" : "took none")
                  << std::endl;
        }
      if (n == 20)
        gmg_iterations_20 = cold_iterations[1];
      else
        deallog << "  GMG cold iterations at 40^2 "
                << (std::abs(int(cold_iterations[1]) -
                             int(gmg_iterations_20)) <= 2 ?
                      "within 2 of 20^2's" :
                      "NOT WITHIN 2 OF 20^2's")
                << std::endl;
      const double cold_difference =
        std::abs(cold_x[1] - cold_x[0]) / std::abs(cold_x[0]);
      const double change_difference = std::abs((corrected[1] - cold_flux[1]) -
                                                (corrected[0] - cold_flux[0])) /
                                       std::abs(corrected[0] - cold_flux[0]);
      deallog << "  int Bx over the coil region: " << std::setprecision(6)
              << 1e6 * cold_x[0] << " uWb/m, GMG "
              << (cold_difference < 1e-8 ? "agrees to 1e-8" :
                                           "DIFFERS BY MORE THAN 1E-8")
              << std::endl;
      deallog << "  change of int By by the tilt: " << std::setprecision(4)
              << 1e6 * (corrected[0] - cold_flux[0])
              << " uWb/m (adjoint-corrected); GMG and AMG "
              << (change_difference < 1e-3 ? "agree to 1e-3" :
                                             "DIFFER BY MORE THAN 1E-3")
              << ", plain change within 5% of it: "
              << (std::abs((tilted_flux[1] - cold_flux[1]) /
                             (corrected[1] - cold_flux[1]) -
                           1) < 5e-2 ?
                    "yes" :
                    "NO")
              << std::endl;
    }
}
