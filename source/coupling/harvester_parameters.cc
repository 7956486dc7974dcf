#include <ferroslosh/core/harvester_mesh.h>
#include <ferroslosh/coupling/harvester_parameters.h>

#include <algorithm>
#include <cmath>
#include <sstream>

namespace ferroslosh
{
  void
  HarvesterParameters::declare_parameters(ParameterHandler &prm)
  {
    SceneParameters::declare_parameters(prm);
    GeometryParameters::declare_parameters(prm);
    MagnetParameters::declare_parameters(prm);
    MaterialParameters::declare_parameters(prm);
    MeshParameters::declare_parameters(prm);
    MagneticParameters::declare_parameters(prm);
    InterfaceParameters::declare_parameters(prm);
    SloshingParameters::declare_parameters(prm);
    TimeParameters::declare_parameters(prm);
    OutputParameters::declare_parameters(prm);
    ParticleParameters::declare_parameters(prm);
    StudyParameters::declare_parameters(prm);
  }



  namespace
  {
    template <int dim>
    void
    check_field_line(const HarvesterParameters &p)
    {
      if (p.output.field_line_points == 0)
        return;
      const HarvesterLayout<dim> layout(p.geometry, p.magnets);
      for (const auto &end :
           {p.output.field_line_start, p.output.field_line_end})
        {
          Point<dim> point;
          for (unsigned int d = 0; d < dim; ++d)
            point[d] = end[d];
          if (!layout.domain.point_inside(point))
            throw InputError(
              "The entries <Output/Field line start> and <Output/Field line "
              "end> must lie inside the computational domain, x in [" +
              std::to_string(layout.domain.lower_bound(0)) + ", " +
              std::to_string(layout.domain.upper_bound(0)) + "], y in [" +
              std::to_string(layout.domain.lower_bound(1)) + ", " +
              std::to_string(layout.domain.upper_bound(1)) + "] m.");
        }
    }
  } // namespace



  namespace
  {
    /** <Scene/Physics> must be a combination this version provides, and
     * an interface scene needs 2-D and fluid. */
    void
    check_physics(const HarvesterParameters &p)
    {
      // The physics combinations this version provides: magnetics (the
      // static field), interface (VOF with a prescribed velocity), and flow
      // with interface (sloshing), with or without surface tension.
      const std::vector<std::string> available    = {"magnetics",
                                                     "flow",
                                                     "interface",
                                                     "surface tension",
                                                     "particles"};
      const std::vector<std::string> combinations = {
        "magnetics",
        "interface",
        "flow",
        "flow, interface",
        "flow, interface, surface tension",
        "magnetics, flow, interface",
        "magnetics, flow, interface, surface tension",
        "particles"};
      if (p.scene.physics.empty())
        throw InputError("The entry <Scene/Physics> is empty; name one of: " +
                         join(combinations, " | ") + ".");
      std::vector<std::string> sorted;
      for (const auto &name : available)
        if (p.scene.has(name))
          sorted.push_back(name);
      if (std::find(combinations.begin(),
                    combinations.end(),
                    join(sorted, ", ")) == combinations.end())
        throw InputError("The entry <Scene/Physics> = <" +
                         join(p.scene.physics, ", ") +
                         "> is not a combination this version of ferroslosh "
                         "provides; the available ones are: " +
                         join(combinations, " | ") + ".");
      if (p.scene.has("interface"))
        {
          if (p.scene.dimension != 2)
            throw InputError("The entry <Scene/Physics> = <" +
                             join(p.scene.physics, ", ") +
                             "> needs <Scene/Dimension> = 2 (the VOF tracker "
                             "is 2-D).");
          if (p.geometry.initial_fluid ==
              GeometryParameters::InitialFluid::none)
            throw InputError(
              "The entry <Geometry/Initial fluid> is <none>, but "
              "an interface scene needs fluid: flat or level "
              "set.");
        }
    }



    /** The flow's entries that must agree with each other and with the
     * scene (ranges of single entries are their Patterns). */
    void
    check_flow_settings(const HarvesterParameters &p)
    {
      if (p.flow.kelvin_force_form ==
            SloshingParameters::KelvinForceForm::interface &&
          p.scene.has("magnetics") &&
          p.flow.body_force_form !=
            SloshingParameters::BodyForceForm::interface)
        throw InputError("The entry <Flow/Kelvin force form> = interface needs "
                         "<Flow/Body force form> = interface (its density of "
                         "the bilinear H(f) in the inertia), not " +
                         option_name(p.flow.body_force_form) + ".");
      // With one Newton iteration the last correction of a step is the change
      // of its acceleration, not a convergence measure: the rejection may
      // judge it only where Nonlinear tolerance has added corrections above
      // that size.
      if (p.flow.ilu_reuse_steps > 1 && p.time.checkpoint_interval > 0 &&
          p.time.checkpoint_interval % p.flow.ilu_reuse_steps != 0)
        throw InputError(
          "The entry <Checkpoint/Interval> = " +
          std::to_string(p.time.checkpoint_interval) +
          " must be a multiple of <Flow/ILU reuse steps> = " +
          std::to_string(p.flow.ilu_reuse_steps) +
          ": the ILU is refactorised after every such multiple, and a run "
          "resumed from a checkpoint starts with a fresh one.");
      if (p.flow.nonlinear_iterations == 1 && p.time.step_rejection > 0 &&
          !(p.flow.nonlinear_tolerance > 0 &&
            p.flow.nonlinear_tolerance <= p.time.step_rejection))
        throw InputError(
          "The entry <Flow/Nonlinear iterations> = 1 with <Time/Step "
          "rejection> = " +
          number_to_string(p.time.step_rejection) +
          " needs <Flow/Nonlinear tolerance> in (0, " +
          number_to_string(p.time.step_rejection) + "] (it is " +
          number_to_string(p.flow.nonlinear_tolerance) +
          "): a single correction is the change of the step's acceleration, "
          "and the rejection would judge that instead of the Newton "
          "convergence.");
      if (p.flow.reference_solution ==
            SloshingParameters::ReferenceSolution::linear_sloshing &&
          (p.flow.probe_positions().empty() ||
           p.geometry.initial_fluid != GeometryParameters::InitialFluid::flat ||
           !p.scene.has("interface")))
        throw InputError("The entry <Flow/Reference solution> = <linear "
                         "sloshing> needs <Scene/Physics> with interface, "
                         "<Geometry/Initial fluid> = flat and at least one "
                         "<Flow/Probe positions>.");
      if (p.flow.reference_solution ==
          SloshingParameters::ReferenceSolution::capillary_wave)
        {
          const double nu_1 = p.materials.ferrofluid_viscosity /
                              p.materials.ferrofluid_density,
                       nu_2 =
                         p.materials.gas_viscosity / p.materials.gas_density;
          if (p.flow.probe_positions().empty() || !p.flow.periodic_x() ||
              !p.scene.has("surface tension") || p.flow.gravity != 0 ||
              !(std::abs(nu_1 - nu_2) <= 1e-12 * nu_1))
            throw InputError(
              "The entry <Flow/Reference solution> = <capillary wave> "
              "(Prosperetti's solution) needs <Scene/Physics> with surface "
              "tension, periodic <Flow/Boundary conditions>, <Flow/Gravity> = "
              "0, the same kinematic viscosity in both fluids (now " +
              number_to_string(nu_1) + " and " + number_to_string(nu_2) +
              " m^2/s) and at least one <Flow/Probe positions>.");
        }
      for (const double x : p.flow.probe_positions())
        if (!(std::abs(x) <= 0.5 * p.geometry.tank_length))
          throw_out_of_range("Flow/Probe positions",
                             number_to_string(x),
                             "[-L/2, L/2] = [" +
                               number_to_string(-0.5 * p.geometry.tank_length) +
                               ", " +
                               number_to_string(0.5 * p.geometry.tank_length) +
                               "] m (the tank is centred at x = 0)");
    }
  } // namespace



  void
  HarvesterParameters::parse_parameters(ParameterHandler &prm)
  {
    scene.parse_parameters(prm);
    geometry.parse_parameters(prm);
    magnet_parameters.parse_parameters(prm);
    materials.parse_parameters(prm);
    mesh.parse_parameters(prm, scene.dimension);
    if (mesh.tank_cell_length > 0)
      mesh.tank_cells[0] = static_cast<unsigned int>(
        std::max(1l,
                 std::lround(geometry.tank_length / mesh.tank_cell_length)));
    magnetics.parse_parameters(prm);
    output.parse_parameters(prm, scene);

    check_physics(*this);

    particles.parse_parameters(prm);
#ifndef FERROSLOSH_WITH_LAMMPS
    if (scene.has("particles"))
      throw InputError(
        "The entry <Scene/Physics> = particles needs LAMMPS, and this build "
        "has none: install LAMMPS' C library (Debian: lammps liblammps-dev, "
        "contrib/setup) and configure with -DFERROSLOSH_WITH_LAMMPS=ON.");
#endif
    if (magnetics.magnetization_law !=
          MagneticParameters::MagnetizationLaw::linear &&
        !scene.has("magnetics"))
      throw InputError("The entry <Magnetics/Magnetization law> = " +
                       option_name(magnetics.magnetization_law) +
                       " (a nonlinear magnetic solve) needs a scene that "
                       "solves the field: <Scene/Physics> with magnetics.");
    interface.parse_parameters(prm, scene.dimension);
    time.parse_parameters(prm);
    particles.checkpoint_interval = time.checkpoint_interval;
    particles.resume              = time.resume;
    particles.stop_after_step     = time.stop_after_step;
    flow.parse_parameters(prm);
    check_flow_settings(*this);

    study.parse_parameters(prm);
    if (study.enabled() && !(scene.has("magnetics") && scene.has("flow")))
      throw InputError("The entry <Study/Entry> = <" + study.entry +
                       "> makes the scene a design study of the harvester's "
                       "EMF, which needs <Scene/Physics> with magnetics and "
                       "flow, not <" +
                       join(scene.physics, ", ") + ">.");
    if (study.enabled())
      {
        ParameterHandler declarations;
        declare_parameters(declarations);
        study.check_values(declarations);
      }

    magnets = magnet_parameters.make_magnets(geometry);
    if (scene.dimension == 2)
      check_field_line<2>(*this);
    else
      check_field_line<3>(*this);
  }



  HarvesterParameters
  HarvesterParameters::read(const std::string &filename)
  {
    ParameterHandler prm;
    declare_parameters(prm);
    read_parameter_file(prm, filename);
    HarvesterParameters parameters;
    parameters.parse_parameters(prm);
    return parameters;
  }


  HarvesterParameters
  HarvesterParameters::from_string(const std::string &prm_text)
  {
    ParameterHandler prm;
    declare_parameters(prm);
    try
      {
        prm.parse_input_from_string(prm_text);
      }
    catch (const ExceptionBase &e)
      {
        std::ostringstream message;
        e.print_info(message);
        throw InputError(message.str());
      }
    HarvesterParameters parameters;
    parameters.parse_parameters(prm);
    return parameters;
  }
} // namespace ferroslosh
