// The scene and the fluid of the magnetic re-solve tests: Config. 1 at 40^2
// tank cells with a given <Magnetics/Correction tolerance> (and further
// Magnetics entries), and the 2.5 cm layer tilted by `tilt` metres across
// the tank.
#ifndef ferroslosh_tests_magnetic_tilted_layer_h
#define ferroslosh_tests_magnetic_tilted_layer_h

#include <ferroslosh/core/initial_fluid.h>
#include <ferroslosh/magnetic/verification.h>

#include <string>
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
  } // namespace tests
} // namespace ferroslosh

#endif
