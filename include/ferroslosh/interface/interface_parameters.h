#ifndef ferroslosh_interface_interface_parameters_h
#define ferroslosh_interface_interface_parameters_h

#include <deal.II/base/parameter_handler.h>

#include <string>

namespace ferroslosh
{
  using namespace dealii;

  /**
   * Section `Interface`: the VOF tracker's options and, for interface-only
   * scenes (`Scene/Physics = interface`), the prescribed velocity and the
   * exact solutions the run is measured against.
   */
  struct InterfaceParameters
  {
    /** youngs (Eqs. 2.51-2.54, the default the dissertation validates) or
     * elvira. */
    std::string normal = "youngs";
    /** height function (Eqs. 2.81-2.82) or corrected height function. */
    std::string curvature = "height function";
    /** The nodal H(f) of the interfacial forces and the mixture
     * density: cell average or plic distance. */
    std::string heaviside = "cell average";
    /** Prescribed velocity "u; v" (m/s), muParser of x, y, t. */
    std::string velocity = "0; 0";
    /** Prescribed stream function (m^2/s), muParser of x, y, t; when not
     * empty it replaces the velocity and gives discretely
     * divergence-free face fluxes. */
    std::string stream_function = "";
    /** Exact curvature (1/m, positive for a droplet), muParser of x, y; when
     * not empty the curvature error is reported. */
    std::string exact_curvature = "";
    /** Level set of the exact fluid at the end time; empty: the initial
     * fluid (scenes that return to their start). */
    std::string exact_final_level_set = "";

    static void
    declare_parameters(ParameterHandler &prm);
    void
    parse_parameters(ParameterHandler &prm, const unsigned int dimension);
  };
} // namespace ferroslosh

#endif
