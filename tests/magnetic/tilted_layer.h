// The scene and the fluid of the magnetic re-solve tests: Config. 1 at 40^2
// tank cells with a given <Magnetics/Correction tolerance> (and further
// Magnetics entries), and the 2.5 cm layer tilted by `tilt` metres across
// the tank.
#ifndef ferroslosh_tests_magnetic_tilted_layer_h
#define ferroslosh_tests_magnetic_tilted_layer_h

#include <ferroslosh/core/initial_fluid.h>
#include <ferroslosh/magnetic/verification.h>

#include <string>
#include <utility>
#include <vector>

namespace ferroslosh
{
  namespace tests
  {
    inline HarvesterParameters
    scene(const double correction_tolerance, const std::string &magnetics = "")
    {
      return HarvesterParameters::from_string(verification::scene_text(
        "subsection Mesh\n  set Tank cells = 40, 40\nend\n"
        "subsection Magnetics\n  set Correction tolerance = " +
        number_to_string(correction_tolerance) + "\n" + magnetics + "end\n"));
    }

    inline std::vector<double>
    tilted(const TankBlock<2> &tank, const std::string &tilt)
    {
      GeometryParameters geometry;
      geometry.initial_fluid = GeometryParameters::InitialFluid::level_set;
      geometry.level_set = "y - (-0.0635 + 0.025 + " + tilt + " * x / 0.0635)";
      return initial_volume_fractions(tank, geometry);
    }

    /** int By (coil region) of the flat layer, solved tightly, and of a
     * cold tight solve of the layer tilted by `tilt`. */
    inline std::pair<double, double>
    flat_and_tilted_flux(const std::string &tilt)
    {
      verification::StaticMagneticSolve<2> reference(MPI_COMM_WORLD,
                                                     scene(1e-8));
      const double                         flat =
        reference.problem->flux_integrals(reference.layout.coil_region)
          .flux_density[1];
      reference.problem->setup_dofs();
      reference.problem->assemble_system(tilted(reference.tank, tilt));
      reference.problem->build_preconditioner();
      reference.problem->solve();
      return {flat,
              reference.problem->flux_integrals(reference.layout.coil_region)
                .flux_density[1]};
    }
  } // namespace tests
} // namespace ferroslosh

#endif
