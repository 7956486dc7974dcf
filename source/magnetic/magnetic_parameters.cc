#include <ferroslosh/core/parameters.h>
#include <ferroslosh/magnetic/magnetic_parameters.h>

#include <deal.II/base/utilities.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <sstream>

namespace ferroslosh
{
  namespace
  {
    /** The range of the relative tolerances: from round-off to just below
     * 1 (a tolerance of 1 stops before the first iteration). */
    const double minimum_tolerance = 1e-15;
    const double maximum_tolerance = 0.99;
  } // namespace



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
                      option_name(defaults.susceptibility_averaging),
                      option_pattern<SusceptibilityAveraging>(),
                      "Susceptibility of partly filled cells: harmonic, the "
                      "weighted harmonic mean of the permeabilities, Eq. "
                      "(2.29), as the dissertation uses; arithmetic, Eq. "
                      "(2.27).");
    prm.declare_entry("Solver tolerance",
                      "1e-10",
                      Patterns::Double(minimum_tolerance, maximum_tolerance),
                      "CG stops when the residual falls below this times the "
                      "norm of the right-hand side; in [1e-15, 0.99].");
    prm.declare_entry(
      "Correction tolerance",
      number_to_string(defaults.correction_tolerance),
      Patterns::Double(minimum_tolerance, maximum_tolerance),
      "A re-solve after the fluid moved starts from the last "
      "solution and also stops when its residual has fallen by "
      "this factor below the one it starts from (what the "
      "fluid's move left), in [1e-15, 0.99]: the change of the field "
      "per step, what the EMF is made of, is then solved to "
      "about this fraction (benchmarks/magnetics; the EMF "
      "RMS against the factor in doc/harvester.md).");
    prm.declare_entry("Adjoint refresh interval",
                      "0",
                      Patterns::Integer(0),
                      "Harvester scenes: 0 takes the coil flux from the "
                      "plain flux integrals of each re-solve; n > 0 corrects "
                      "them with the adjoint solutions of the two flux "
                      "functionals, recomputed every n flux samples (the "
                      "steps, or the re-solves with <Field update interval> "
                      "> 1; from the last "
                      "ones, to <Correction tolerance>), which keeps the "
                      "per-step flux change accurate at a looser "
                      "<Correction tolerance> (doc/harvester.md).");
    prm.declare_entry(
      "Field update interval",
      std::to_string(defaults.field_update_interval),
      Patterns::Integer(1, 1000),
      "Harvester scenes: the field is re-solved (two-way coupling) and the "
      "coil flux sampled on every n-th time step, in [1, 1000], on the "
      "steps that end on the EMF window's start or end or on the end time, "
      "and on the retries of a rejected step that did; 1: every step. The "
      "steps between update the matrix to the fluid's new susceptibility "
      "and hand the flow the Kelvin force of the last field with each "
      "cell's new volume fraction; the EMF is the difference quotient of "
      "the flux linkage between the samples.");
    prm.declare_entry(
      "Extrapolated start",
      defaults.extrapolated_start ? "true" : "false",
      Patterns::Bool(),
      "Harvester scenes with a linear magnetization law and two-way "
      "coupling: true starts each re-solve from the field extrapolated "
      "linearly from the last two re-solves, 2 psi_n - psi_(n-1), and stops "
      "it at "
      "the residual the start from psi_n would stop at (<Correction "
      "tolerance> times the residual psi_n leaves in the new matrix): as "
      "accurate, in fewer CG iterations. false: start from psi_n.");
    prm.declare_entry(
      "Projection basis",
      std::to_string(defaults.projection_basis),
      Patterns::Integer(0, 16),
      "Re-solves of the field (the harvester's and the Picard iterations' "
      "warm solves) start from the field in the span of the last n solutions "
      "that is closest in energy for the new matrix (Galerkin projection, "
      "A-orthonormalised by modified Gram-Schmidt; n products with the "
      "matrix per re-solve), in [0, 16]; it replaces <Extrapolated start>, "
      "whose start lies in that span for n >= 2, and stops at the same "
      "residual. 0: off.");
    prm.declare_entry("AMG smoother sweeps",
                      std::to_string(defaults.smoother_sweeps),
                      Patterns::Integer(1, 6),
                      "The degree of the Chebyshev smoother of the field's "
                      "algebraic multigrid (ML), in [1, 6]: a higher degree "
                      "costs more per CG iteration and takes fewer "
                      "iterations.");
    prm.declare_entry(
      "Preconditioner",
      option_name(defaults.preconditioner),
      option_pattern<Preconditioner>(),
      "The preconditioner of CG on the field equation. algebraic multigrid: "
      "Trilinos ML built from the assembled matrix (<AMG smoother sweeps>); "
      "a rebuild copies and coarsens the matrix. geometric multigrid: a "
      "V-cycle over the refinement levels of the mesh with matrix-free "
      "level operators (<Multigrid smoother degree>): fewer CG iterations, "
      "growing less with the mesh, each costing more; a rebuild only "
      "refreshes the cell coefficients. condensed exterior (one MPI rank, "
      "<Projection basis> = 0): the fixed exterior (air, magnets, far "
      "field) factorised once and condensed onto the tank's DoFs, CG on "
      "the tank alone preconditioned by a sparse direct factorisation of "
      "the condensed matrix; the exterior's potential is computed only for "
      "output, probes and checkpoints; a rebuild refactorises the tank's "
      "matrix (doc/magnetics.md, \"The condensed exterior\").");
    prm.declare_entry("Multigrid smoother degree",
                      std::to_string(defaults.multigrid_smoother_degree),
                      Patterns::Integer(1, 10),
                      "<Preconditioner> = geometric multigrid: the degree of "
                      "the Chebyshev smoother on each level, in [1, 10]: a "
                      "higher degree costs more per V-cycle and takes fewer "
                      "CG iterations.");
    prm.declare_entry("Maximum iterations",
                      std::to_string(defaults.max_iterations),
                      Patterns::Integer(1),
                      "Most CG iterations before the solve is declared "
                      "failed, >= 1.");
    prm.declare_entry("Magnetization law",
                      option_name(defaults.magnetization_law),
                      option_pattern<MagnetizationLaw>(),
                      "linear: M = chi H with chi = <Ferrofluid/"
                      "Susceptibility>; langevin: M = M_sat L(alpha), "
                      "appendix A.1 Eqs. (2)-(4), alpha = 3 chi |H| / M_sat "
                      "(chi is then the small-field susceptibility); table: "
                      "M/M_sat as a function of alpha from <Magnetization "
                      "table>. The last two make the magnetic solve "
                      "nonlinear (Picard iterations on chi(H) in every "
                      "solve and re-solve).");
    prm.declare_entry(
      "Saturation magnetization",
      number_to_string(defaults.saturation_magnetization),
      Patterns::Double(1e-3),
      "M_sat = phi M_d (A/m), >= 1e-3, of the langevin and table "
      "laws.");
    prm.declare_entry("Magnetization table",
                      defaults.magnetization_table,
                      Patterns::Anything(),
                      "CSV file of the table law: lines 'alpha, M/M_sat' "
                      "with alpha increasing from > 0 and M/M_sat in (0, 1] "
                      "increasing ('#' lines and a header are skipped); (0, "
                      "0) is added, the value is interpolated linearly and "
                      "held beyond the last alpha.");
    prm.declare_entry("Picard tolerance",
                      number_to_string(defaults.picard_tolerance),
                      Patterns::Double(minimum_tolerance, maximum_tolerance),
                      "The nonlinear solve stops when no tank cell's "
                      "susceptibility changes by more than this fraction, in "
                      "[1e-15, 0.99].");
    prm.declare_entry("Picard iterations",
                      std::to_string(defaults.picard_iterations),
                      Patterns::Integer(1),
                      "Most Picard iterations before the nonlinear solve is "
                      "declared failed, >= 1.");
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
    susceptibility_averaging =
      get_option<SusceptibilityAveraging>(prm,
                                          "Magnetics",
                                          "Susceptibility averaging");
    solver_tolerance         = prm.get_double("Solver tolerance");
    correction_tolerance     = prm.get_double("Correction tolerance");
    max_iterations           = prm.get_integer("Maximum iterations");
    adjoint_refresh_interval = prm.get_integer("Adjoint refresh interval");
    field_update_interval    = prm.get_integer("Field update interval");
    extrapolated_start       = prm.get_bool("Extrapolated start");
    projection_basis         = prm.get_integer("Projection basis");
    smoother_sweeps          = prm.get_integer("AMG smoother sweeps");
    preconditioner =
      get_option<Preconditioner>(prm, "Magnetics", "Preconditioner");
    multigrid_smoother_degree = prm.get_integer("Multigrid smoother degree");
    if (preconditioner == Preconditioner::condensed_exterior &&
        projection_basis > 0)
      throw InputError(
        "<Magnetics/Preconditioner> = condensed exterior solves on the "
        "tank's DoFs and keeps no field history: set <Magnetics/Projection "
        "basis> = 0 (it is " +
        std::to_string(projection_basis) + ").");
    magnetization_law =
      get_option<MagnetizationLaw>(prm, "Magnetics", "Magnetization law");
    saturation_magnetization = prm.get_double("Saturation magnetization");
    magnetization_table      = prm.get("Magnetization table");
    picard_tolerance         = prm.get_double("Picard tolerance");
    picard_iterations        = prm.get_integer("Picard iterations");
    prm.leave_subsection();
    table_alpha.clear();
    table_magnetization.clear();
    if (magnetization_law == MagnetizationLaw::table)
      {
        const std::string entry = "Magnetics/Magnetization table";
        std::ifstream     in(magnetization_table);
        if (!in)
          throw InputError("The entry <" + entry + "> names the file <" +
                           magnetization_table + ">, which cannot be read.");
        table_alpha         = {0.};
        table_magnetization = {0.};
        std::string  line;
        unsigned int line_number = 0;
        while (std::getline(in, line))
          {
            ++line_number;
            if (line.empty() || line[0] == '#' ||
                !(std::isdigit(line[0]) || line[0] == '.'))
              continue;
            std::replace(line.begin(), line.end(), ',', ' ');
            std::istringstream fields(line);
            double             alpha, m;
            if (!(fields >> alpha >> m) || !(alpha > table_alpha.back()) ||
                !(m > table_magnetization.back()) || !(m <= 1.))
              throw InputError(
                "The file <" + magnetization_table + "> of the entry <" +
                entry + ">, line " + std::to_string(line_number) +
                ": need 'alpha, M/M_sat' with alpha and M/M_sat increasing "
                "and M/M_sat in (0, 1].");
            table_alpha.push_back(alpha);
            table_magnetization.push_back(m);
          }
        if (table_alpha.size() < 3)
          throw InputError("The file <" + magnetization_table +
                           "> of the entry <" + entry +
                           "> needs at least two points.");
      }
  }



  double
  MagneticParameters::susceptibility(const double H, const double chi_L) const
  {
    if (magnetization_law == MagnetizationLaw::linear || chi_L == 0.)
      return chi_L;
    // alpha = 3 chi_L H / M_sat; chi = M_sat m(alpha) / H = 3 chi_L m / alpha.
    const double alpha = 3. * chi_L * H / saturation_magnetization;
    if (magnetization_law == MagnetizationLaw::langevin)
      {
        if (alpha < 1e-3)
          return chi_L * (1. - alpha * alpha / 15.);
        return 3. * chi_L * (1. / std::tanh(alpha) - 1. / alpha) / alpha;
      }
    // table: linear interpolation, held beyond the last point; below the
    // first point m/alpha is the slope of the first segment.
    const auto  &a = table_alpha, &m = table_magnetization;
    const double slope0 = m[1] / a[1];
    if (alpha <= a[1])
      return 3. * chi_L * slope0;
    if (alpha >= a.back())
      return 3. * chi_L * m.back() / alpha;
    const auto   upper = std::upper_bound(a.begin(), a.end(), alpha);
    const auto   k     = static_cast<unsigned int>(upper - a.begin());
    const double w     = (alpha - a[k - 1]) / (a[k] - a[k - 1]);
    return 3. * chi_L * ((1. - w) * m[k - 1] + w * m[k]) / alpha;
  }


  const std::vector<std::string> &
  option_names(MagneticParameters::SusceptibilityAveraging)
  {
    static const std::vector<std::string> names = {"harmonic", "arithmetic"};
    return names;
  }



  const std::vector<std::string> &
  option_names(MagneticParameters::Preconditioner)
  {
    static const std::vector<std::string> names = {"algebraic multigrid",
                                                   "geometric multigrid",
                                                   "condensed exterior"};
    return names;
  }



  const std::vector<std::string> &
  option_names(MagneticParameters::MagnetizationLaw)
  {
    static const std::vector<std::string> names = {"linear",
                                                   "langevin",
                                                   "table"};
    return names;
  }
} // namespace ferroslosh
