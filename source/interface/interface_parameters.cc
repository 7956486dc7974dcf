#include <ferroslosh/core/parameters.h>
#include <ferroslosh/interface/interface_parameters.h>

#include <deal.II/base/function_parser.h>
#include <deal.II/base/numbers.h>
#include <deal.II/base/utilities.h>

#include <deal.II/lac/vector.h>

#include <map>

namespace ferroslosh
{
  namespace
  {
    template <int dim>
    void
    try_parse(const std::string &expression,
              const std::string &variables,
              const unsigned int n_components,
              const bool         time_dependent)
    {
      AssertThrow(Utilities::split_string_list(expression, ';').size() ==
                    n_components,
                  ExcInternalError());
      FunctionParser<dim> parser(n_components);
      parser.initialize(variables,
                        expression,
                        std::map<std::string, double>{{"pi", numbers::PI}},
                        time_dependent);
      Point<dim> p;
      for (unsigned int d = 0; d < dim; ++d)
        p[d] = 0.1234 * (d + 1);
      Vector<double> values(n_components);
      parser.vector_value(p, values);
    }



    /** Parse `expression` (n_components ';'-separated parts) once, so that
     * a typo stops the run before any work, naming the entry. */
    void
    check_expression(const std::string &entry,
                     const std::string &expression,
                     const unsigned int dimension,
                     const unsigned int n_components,
                     const bool         time_dependent)
    {
      const std::string variables =
        std::string(dimension == 2 ? "x,y" : "x,y,z") +
        (time_dependent ? ",t" : "");
      try
        {
          const QuietStandardError quiet;
          if (dimension == 2)
            try_parse<2>(expression, variables, n_components, time_dependent);
          else
            try_parse<3>(expression, variables, n_components, time_dependent);
        }
      catch (const ExceptionBase &)
        {
          throw InputError(
            "The entry <" + entry + "> = <" + expression + "> is not " +
            std::to_string(n_components) + " valid muParser expression(s) of " +
            variables + (n_components > 1 ? ", separated by ';'" : "") + ".");
        }
    }
  } // namespace



  const std::vector<std::string> &
  option_names(InterfaceParameters::Normal)
  {
    static const std::vector<std::string> names = {"youngs", "elvira"};
    return names;
  }



  const std::vector<std::string> &
  option_names(InterfaceParameters::Curvature)
  {
    static const std::vector<std::string> names = {"height function",
                                                   "corrected height function"};
    return names;
  }



  const std::vector<std::string> &
  option_names(InterfaceParameters::Heaviside)
  {
    static const std::vector<std::string> names = {"cell average",
                                                   "plic distance"};
    return names;
  }



  void
  InterfaceParameters::declare_parameters(ParameterHandler &prm)
  {
    const InterfaceParameters defaults;
    prm.enter_subsection("Interface");
    prm.declare_entry("Normal",
                      option_name(defaults.normal),
                      option_pattern<Normal>(),
                      "Interface normal of the PLIC reconstruction: youngs "
                      "(Eqs. 2.51-2.54, validated by the dissertation) or "
                      "elvira (exact for straight lines).");
    prm.declare_entry("Curvature",
                      option_name(defaults.curvature),
                      option_pattern<Curvature>(),
                      "height function: Eqs. (2.81)-(2.82) with the fallbacks "
                      "of (2.83)-(2.85), as validated by the dissertation; "
                      "corrected height function: the same with the leading "
                      "truncation error of the column sums removed "
                      "(doc/interface.md).");
    prm.declare_entry("Heaviside",
                      option_name(defaults.heaviside),
                      option_pattern<Heaviside>(),
                      "The nodal H(f) whose bilinear interpolant carries the "
                      "surface tension, the interface form of the body force "
                      "and the mixture density: cell average: the mean f of "
                      "the cells at a vertex (a transition over two to three "
                      "cells); plic distance: at vertices of interface cells "
                      "1/2 - d/w, d the signed distance to the PLIC line, w "
                      "the cell's width along the normal (one to two cells; "
                      "doc/sloshing.md, capillary wave).");
    prm.declare_entry("Prescribed velocity",
                      defaults.velocity,
                      Patterns::Anything(),
                      "Interface-only scenes: the velocity 'u; v' (m/s), "
                      "muParser expressions of x, y (m) and t (s); sampled at "
                      "the face centres at mid-step.");
    prm.declare_entry("Prescribed stream function",
                      defaults.stream_function,
                      Patterns::Anything(),
                      "Interface-only scenes: stream function psi (m^2/s) of "
                      "x, y, t with u = dpsi/dy, v = -dpsi/dx; when given it "
                      "replaces <Prescribed velocity> and the face fluxes are "
                      "its exact differences (discretely divergence-free).");
    prm.declare_entry("Exact curvature",
                      defaults.exact_curvature,
                      Patterns::Anything(),
                      "Exact interface curvature (1/m, positive for a "
                      "droplet), muParser of x, y; when given, the curvature "
                      "error over the interface cells is reported.");
    prm.declare_entry("Exact final level set",
                      defaults.exact_final_level_set,
                      Patterns::Anything(),
                      "Level set (fluid where negative) of the exact fluid at "
                      "the end time, for shape_error_L1; empty: the initial "
                      "fluid.");
    prm.leave_subsection();
  }



  void
  InterfaceParameters::parse_parameters(ParameterHandler  &prm,
                                        const unsigned int dimension)
  {
    prm.enter_subsection("Interface");
    normal          = get_option<Normal>(prm, "Interface", "Normal");
    curvature       = get_option<Curvature>(prm, "Interface", "Curvature");
    heaviside       = get_option<Heaviside>(prm, "Interface", "Heaviside");
    velocity        = prm.get("Prescribed velocity");
    stream_function = prm.get("Prescribed stream function");
    exact_curvature = prm.get("Exact curvature");
    exact_final_level_set = prm.get("Exact final level set");
    prm.leave_subsection();

    if (stream_function.empty())
      check_expression("Interface/Prescribed velocity",
                       velocity,
                       dimension,
                       dimension,
                       true);
    else
      {
        if (dimension != 2)
          throw InputError("The entry <Interface/Prescribed stream function> "
                           "is for 2-D scenes; give <Interface/Prescribed "
                           "velocity> in 3-D.");
        check_expression("Interface/Prescribed stream function",
                         stream_function,
                         dimension,
                         1,
                         true);
      }
    if (!exact_curvature.empty())
      check_expression("Interface/Exact curvature",
                       exact_curvature,
                       dimension,
                       1,
                       false);
    if (!exact_final_level_set.empty())
      check_expression("Interface/Exact final level set",
                       exact_final_level_set,
                       dimension,
                       1,
                       false);
  }
} // namespace ferroslosh
