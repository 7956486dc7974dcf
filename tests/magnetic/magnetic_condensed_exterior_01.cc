// <Magnetics/Preconditioner> = condensed exterior against the algebraic
// multigrid on Config. 1 at 20^2 tank cells (the walls refined once), both
// solved to 1e-10 of |b|:
// 1. the flat layer: the coil region's flux integrals (the exterior cells'
//    part from the reduced functional of the tank's potential, without the
//    exterior's potential), the field at points outside the tank (the
//    exterior extended on demand) and the Kelvin force agree to 1e-7;
// 2. the layer tilted by 2 mm, re-solved after the incremental update
//    (the lagged factorisation as preconditioner): the same;
// 3. a loose re-solve (Correction tolerance 1e-1) of the tilt from the flat
//    layer's factorisation: its flux error (11 % of the change the tilt
//    makes) is cut by the adjoint correction with the flat layer's adjoints
//    (to 0.6 %), as with the multigrid (magnetic_warm_resolve_01).
// The condensed CG takes one iteration for the cold solve (a current
// factorisation).


#include <deal.II/base/mpi.h>

#include <cmath>

#include "../tests.h"
#include "tilted_layer.h"

using namespace ferroslosh;

using tests::tilted;

namespace
{
  HarvesterParameters
  scene(const std::string &preconditioner, const double correction_tolerance)
  {
    return HarvesterParameters::from_string(verification::scene_text(
      "subsection Mesh\n  set Tank cells = 20, 20\n"
      "  set Wall refinement = 1\nend\n"
      "subsection Magnetics\n  set Solver tolerance = 1e-10\n"
      "  set Correction tolerance = " +
      number_to_string(correction_tolerance) +
      "\n  set Preconditioner = " + preconditioner + "\nend\n"));
  }

  struct Figures
  {
    Tensor<1, 2> flux, magnetization, kelvin;
    Tensor<1, 2> field_outside;
  };

  Figures
  figures(const verification::StaticMagneticSolve<2> &solve)
  {
    const auto integrals =
      solve.problem->flux_integrals(solve.layout.coil_region);
    // Points in the coil gap and in the air above the tank.
    const std::vector<Point<2>> points = {Point<2>(0.07, 0.01),
                                          Point<2>(0.0, 0.09)};
    const auto samples                 = solve.problem->field_at_points(points);
    return {integrals.flux_density,
            integrals.magnetization_part,
            solve.problem->total_kelvin_force(),
            samples[0].flux_density + samples[1].flux_density};
  }

  std::string
  agreement(const Tensor<1, 2> &a, const Tensor<1, 2> &b)
  {
    return (a - b).norm() <= 1e-7 * b.norm() ? "agree to 1e-7" : "DIFFER";
  }

  void
  compare(const std::string &label,
          const Figures     &condensed,
          const Figures     &amg)
  {
    deallog << label << ": int B over the coil region " << 1e6 * condensed.flux
            << " uWb/m (" << agreement(condensed.flux, amg.flux)
            << "), mu0 int M "
            << agreement(condensed.magnetization, amg.magnetization)
            << ", B outside the tank "
            << agreement(condensed.field_outside, amg.field_outside)
            << ", Kelvin force " << agreement(condensed.kelvin, amg.kelvin)
            << std::endl;
  }
} // namespace

int
main(int argc, char *argv[])
{
  Utilities::MPI::MPI_InitFinalize mpi(argc, argv, 1);
  initlog(7);

  verification::StaticMagneticSolve<2> amg(MPI_COMM_WORLD,
                                           scene("algebraic multigrid", 1e-10));
  verification::StaticMagneticSolve<2> condensed(MPI_COMM_WORLD,
                                                 scene("condensed exterior",
                                                       1e-10));
  deallog << "condensed: " << condensed.problem->n_dofs() << " DoFs, cold CG "
          << condensed.report.iterations << " iteration(s)" << std::endl;
  compare("flat layer", figures(condensed), figures(amg));

  const auto fractions = tilted(amg.tank, "0.002");
  const auto flat      = figures(amg).flux;
  for (auto *solve : {&amg, &condensed})
    {
      solve->problem->update_volume_fraction(fractions);
      solve->problem->solve();
    }
  const auto tilted_amg = figures(amg);
  compare("tilted layer", figures(condensed), tilted_amg);

  verification::StaticMagneticSolve<2> loose(MPI_COMM_WORLD,
                                             scene("condensed exterior", 1e-1));
  loose.problem->compute_flux_adjoints(loose.layout.coil_region);
  loose.problem->update_volume_fraction(fractions);
  const auto   report = loose.problem->solve();
  const double change = (tilted_amg.flux - flat).norm();
  const double plain_error =
    (loose.problem->flux_integrals(loose.layout.coil_region).flux_density -
     tilted_amg.flux)
      .norm() /
    change;
  const double corrected_error =
    (loose.problem->corrected_flux_integrals(loose.layout.coil_region) -
     tilted_amg.flux)
      .norm() /
    change;
  deallog << "loose re-solve: " << report.iterations
          << " CG iteration(s); error of the change of int B, plain "
          << (plain_error > 1e-6 ? "above 1e-6" : "BELOW 1e-6")
          << ", adjoint-corrected "
          << (corrected_error < 0.1 * plain_error ? "10x smaller or better" :
                                                    "NOT SMALLER")
          << std::endl;
}
