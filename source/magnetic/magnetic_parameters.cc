#include <ferroslosh/core/parameters.h>
#include <ferroslosh/magnetic/magnetic_parameters.h>

#include <deal.II/base/utilities.h>

namespace ferroslosh
{
  void
  MagneticParameters::declare_parameters(ParameterHandler &prm)
  {
    const MagneticParameters defaults;
    prm.enter_subsection("Magnetics");
    prm.declare_entry("Applied field",
                      "0, 0",
                      Patterns::List(Patterns::Double(), 2, 3, ","),
                      "Uniform applied field H_a (A/m), as from a Helmholtz "
                      "pair: imposed as the normal flux d(psi)/dn = -H_a.n on "
                      "the outer boundary, Eq. (2.10) with a source.");
    prm.declare_entry("Susceptibility averaging",
                      defaults.susceptibility_averaging,
                      Patterns::Selection("harmonic|arithmetic"),
                      "Susceptibility of partly filled cells: harmonic, the "
                      "weighted harmonic mean of the permeabilities, Eq. "
                      "(2.29), as the dissertation uses; arithmetic, Eq. "
                      "(2.27).");
    prm.declare_entry("Solver tolerance",
                      "1e-10",
                      Patterns::Double(),
                      "CG stops when the residual falls below this times the "
                      "norm of the right-hand side; in (0, 1).");
    prm.declare_entry("Correction tolerance",
                      "1e-6",
                      Patterns::Double(),
                      "A re-solve after the fluid moved starts from the last "
                      "solution and also stops when its residual has fallen by "
                      "this factor, in (0, 1): the change of the field per "
                      "step (what the EMF is made of) is then accurate to "
                      "about this fraction (benchmarks/magnetics).");
    prm.declare_entry("Maximum iterations",
                      std::to_string(defaults.max_iterations),
                      Patterns::Integer(1),
                      "Most CG iterations before the solve is declared "
                      "failed, >= 1.");
    prm.leave_subsection();
  }



  void
  MagneticParameters::parse_parameters(ParameterHandler &prm)
  {
    prm.enter_subsection("Magnetics");
    const auto field = Utilities::string_to_double(
      Utilities::split_string_list(prm.get("Applied field")));
    applied_field = {{0., 0., 0.}};
    for (unsigned int d = 0; d < field.size(); ++d)
      applied_field[d] = field[d];
    susceptibility_averaging = prm.get("Susceptibility averaging");
    solver_tolerance         = prm.get_double("Solver tolerance");
    correction_tolerance     = prm.get_double("Correction tolerance");
    max_iterations           = prm.get_integer("Maximum iterations");
    prm.leave_subsection();
    if (!(solver_tolerance > 0 && solver_tolerance < 1))
      throw_out_of_range("Magnetics/Solver tolerance",
                         number_to_string(solver_tolerance),
                         "(0, 1)");
    if (!(correction_tolerance > 0 && correction_tolerance < 1))
      throw_out_of_range("Magnetics/Correction tolerance",
                         number_to_string(correction_tolerance),
                         "(0, 1)");
  }
} // namespace ferroslosh
