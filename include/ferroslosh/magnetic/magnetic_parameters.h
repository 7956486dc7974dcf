#ifndef ferroslosh_magnetic_magnetic_parameters_h
#define ferroslosh_magnetic_magnetic_parameters_h

#include <deal.II/base/parameter_handler.h>

#include <array>
#include <string>

namespace ferroslosh
{
  using namespace dealii;

  /** Section `Magnetics`: the scalar-potential solve of Eq. (2.26). */
  struct MagneticParameters
  {
    /** Uniform applied field H_a (A/m), imposed as the flux -H_a.n through
     * the outer boundary (a Helmholtz pair far away). */
    std::array<double, 3> applied_field = {{0., 0., 0.}};
    /** harmonic (Eq. 2.29) | arithmetic (Eq. 2.27). */
    std::string susceptibility_averaging = "harmonic";
    double      solver_tolerance         = 1e-10;
    /** A re-solve stops when its residual has fallen by this factor. */
    double       correction_tolerance = 1e-6;
    unsigned int max_iterations       = 2000;

    static void
    declare_parameters(ParameterHandler &prm);
    void
    parse_parameters(ParameterHandler &prm);
  };
} // namespace ferroslosh

#endif
