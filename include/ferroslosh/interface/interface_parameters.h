#ifndef ferroslosh_interface_interface_parameters_h
#define ferroslosh_interface_interface_parameters_h

#include <ferroslosh/core/parameters.h>

#include <deal.II/base/parameter_handler.h>

#include <string>
#include <vector>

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
    /** The PLIC normal: youngs (Eqs. 2.51-2.54, the default the
     * dissertation validates) or elvira. */
    enum class Normal
    {
      youngs,
      elvira
    };
    Normal normal = Normal::youngs;
    /** height function (Eqs. 2.81-2.82) or corrected height function. */
    enum class Curvature
    {
      height_function,
      corrected_height_function
    };
    Curvature curvature = Curvature::height_function;
    /** The nodal H(f) of the interfacial forces and the mixture
     * density: cell average or plic distance. */
    enum class Heaviside
    {
      cell_average,
      plic_distance
    };
    Heaviside heaviside = Heaviside::cell_average;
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

  /** The spellings of the options of the `Interface` section. */
  const std::vector<std::string> &option_names(InterfaceParameters::Normal);
  const std::vector<std::string> &option_names(InterfaceParameters::Curvature);
  const std::vector<std::string> &option_names(InterfaceParameters::Heaviside);
} // namespace ferroslosh

#endif
