#include <ferroslosh/core/parameters.h>

#include <deal.II/base/exceptions.h>
#include <deal.II/base/function_parser.h>
#include <deal.II/base/patterns.h>
#include <deal.II/base/utilities.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <limits>
#include <sstream>

#include "parameter_bounds.h"

namespace ferroslosh
{
  InputError::InputError(const std::string &message)
    : std::runtime_error(message)
  {
  }



  void
  throw_out_of_range(const std::string &entry,
                     const std::string &value,
                     const std::string &range)
  {
    throw InputError("The entry <" + entry + "> has the value <" + value +
                     ">, but the allowed range is " + range + ".");
  }



  QuietStandardError::QuietStandardError()
    : saved(std::cerr.rdbuf(nullptr))
  {
  }



  QuietStandardError::~QuietStandardError()
  {
    std::cerr.rdbuf(saved);
  }



  void
  require_above(const std::string &entry,
                const double       value,
                const double       lower,
                const bool         open,
                const std::string &unit)
  {
    if ((open && !(value > lower)) || (!open && !(value >= lower)))
      throw_out_of_range(entry,
                         number_to_string(value),
                         std::string(open ? "(" : "[") +
                           number_to_string(lower) + ", inf)" +
                           (unit.empty() ? "" : " " + unit));
  }



  std::string
  number_to_string(const double value)
  {
    std::ostringstream s;
    s.precision(12);
    s << value;
    return s.str();
  }



  namespace
  {
    std::string
    to_string(const double value)
    {
      return number_to_string(value);
    }



    std::string
    trim(const std::string &s)
    {
      const auto begin = s.find_first_not_of(" \t\r");
      if (begin == std::string::npos)
        return "";
      const auto end = s.find_last_not_of(" \t\r");
      return s.substr(begin, end - begin + 1);
    }



    /** The message of a deal.II exception without the source-code banner. */
    std::string
    message_of(const ExceptionBase &e)
    {
      std::ostringstream s;
      e.print_info(s);
      std::string text = trim(s.str());
      // deal.II wraps long lines and starts with "    ": normalise blanks.
      std::string result;
      bool        blank = false;
      for (const char c : text)
        {
          if (c == '\n' || c == ' ' || c == '\t')
            {
              blank = true;
              continue;
            }
          if (blank && !result.empty())
            result += ' ';
          blank = false;
          result += c;
        }
      return result;
    }



    /**
     * Parse `lines` (the lines first_line, first_line+1, ... of `filename`)
     * with deal.II's parser; empty lines in front keep its line numbers true.
     */
    void
    parse_chunk(ParameterHandler  &prm,
                const std::string &text,
                const unsigned int first_line,
                const std::string &filename)
    {
      std::istringstream in(std::string(first_line - 1, '\n') + text);
      try
        {
          prm.parse_input(in, filename);
        }
      catch (const ExceptionBase &e)
        {
          throw InputError(message_of(e));
        }
    }



    void
    read_file_recursively(ParameterHandler            &prm,
                          const std::filesystem::path &path,
                          std::vector<std::string>    &include_stack)
    {
      std::ifstream in(path);
      if (!in)
        throw InputError("Cannot open the parameter file <" + path.string() +
                         ">.");
      include_stack.push_back(std::filesystem::weakly_canonical(path));

      std::string  chunk;
      unsigned int chunk_start = 1;
      unsigned int line_number = 0;
      int          depth       = 0;
      std::string  line;
      while (std::getline(in, line))
        {
          ++line_number;
          const std::string content = trim(line.substr(0, line.find('#')));
          const bool        is_include =
            content.rfind("include", 0) == 0 &&
            (content.size() == 7 || content[7] == ' ' || content[7] == '\t');
          if (content.rfind("subsection", 0) == 0)
            ++depth;
          else if (content == "end")
            --depth;

          if (!is_include)
            {
              chunk += line + '\n';
              continue;
            }

          const std::string where =
            path.string() + ":" + std::to_string(line_number) + ": ";
          if (depth != 0)
            throw InputError(where +
                             "<include> is only allowed outside subsections.");

          parse_chunk(prm, chunk, chunk_start, path.string());
          chunk.clear();
          chunk_start = line_number + 1;

          const std::string name = trim(content.substr(7));
          if (name.empty())
            throw InputError(where + "<include> needs a file name.");
          std::filesystem::path included(name);
          if (included.is_relative())
            {
              const auto beside = path.parent_path() / included;
              included = std::filesystem::exists(beside) ? beside : included;
            }
          if (!std::filesystem::exists(included))
            throw InputError(where + "the include file <" + name +
                             "> was found neither beside <" + path.string() +
                             "> nor in the working directory.");
          const std::string canonical =
            std::filesystem::weakly_canonical(included);
          if (std::find(include_stack.begin(),
                        include_stack.end(),
                        canonical) != include_stack.end())
            throw InputError(where + "<" + name + "> includes itself.");
          read_file_recursively(prm, included, include_stack);
        }
      if (depth != 0)
        throw InputError(path.string() +
                         ": the numbers of <subsection> and <end> differ.");
      parse_chunk(prm, chunk, chunk_start, path.string());
      include_stack.pop_back();
    }
  } // namespace



  void
  read_parameter_file(ParameterHandler &prm, const std::string &filename)
  {
    std::vector<std::string> include_stack;
    read_file_recursively(prm, filename, include_stack);
  }



  std::string
  join(const std::vector<std::string> &strings, const std::string &separator)
  {
    std::string result;
    for (unsigned int i = 0; i < strings.size(); ++i)
      result += (i > 0 ? separator : "") + strings[i];
    return result;
  }



  std::vector<std::array<double, 3>>
  parse_point_list(const std::string &text, const std::string &entry)
  {
    std::vector<std::array<double, 3>> points;
    if (trim(text).empty())
      return points;
    for (const auto &item : Utilities::split_string_list(text, ';'))
      {
        const auto numbers = Utilities::split_string_list(item, ',');
        if (numbers.size() < 2 || numbers.size() > 3)
          throw InputError("The entry <" + entry + "> has the item <" + item +
                           ">, but each item must be 2 or 3 numbers "
                           "separated by ',' (items separated by ';').");
        std::array<double, 3> point = {{0., 0., 0.}};
        for (unsigned int d = 0; d < numbers.size(); ++d)
          {
            try
              {
                point[d] = Utilities::string_to_double(numbers[d]);
              }
            catch (...)
              {
                throw InputError("The entry <" + entry + "> has <" +
                                 numbers[d] + ">, which is not a number.");
              }
          }
        points.push_back(point);
      }
    return points;
  }



  const std::vector<std::string> &
  option_names(SceneParameters::Coupling)
  {
    static const std::vector<std::string> names = {"two-way",
                                                   "one-way",
                                                   "none"};
    return names;
  }



  const std::vector<std::string> &
  option_names(GeometryParameters::InitialFluid)
  {
    static const std::vector<std::string> names = {"flat", "level set", "none"};
    return names;
  }



  const std::vector<std::string> &
  option_names(MagnetParameters::Arrangement)
  {
    static const std::vector<std::string> names = {"none",
                                                   "explicit",
                                                   "beside tank",
                                                   "above and below tank"};
    return names;
  }



  const std::vector<std::string> &
  option_names(MagnetParameters::Magnetization)
  {
    static const std::vector<std::string> names = {"normal to face",
                                                   "along face"};
    return names;
  }



  const std::vector<std::string> &
  option_names(MagnetParameters::Poles)
  {
    static const std::vector<std::string> names = {"aligned", "facing", "away"};
    return names;
  }



  const std::vector<std::string> &
  option_names(MagnetParameters::HeightReference)
  {
    static const std::vector<std::string> names = {"initial surface",
                                                   "tank floor"};
    return names;
  }



  const std::vector<std::string> &
  option_names(OutputParameters::Format)
  {
    static const std::vector<std::string> names = {"vtu", "hdf5"};
    return names;
  }



  // ---------------------------------------------------------------- Scene

  bool
  SceneParameters::has(const std::string &physics_name) const
  {
    return std::find(physics.begin(), physics.end(), physics_name) !=
           physics.end();
  }



  void
  SceneParameters::declare_parameters(ParameterHandler &prm)
  {
    const SceneParameters defaults;
    prm.enter_subsection("Scene");
    prm.declare_entry("Name",
                      defaults.name,
                      Patterns::Anything(),
                      "Name of the scene; the default output directory is "
                      "results/<Name>.");
    prm.declare_entry(
      "Physics",
      join(defaults.physics, ", "),
      Patterns::MultipleSelection(
        "magnetics|flow|interface|surface tension|particles"),
      "The physics this scene builds (nothing else is assembled or stored): "
      "magnetics (the scalar potential of Eq. 2.9), flow (Navier-Stokes in the "
      "tank), interface (VOF; alone, advected by <Interface/Prescribed "
      "velocity>), surface tension; particles (alone: the molecular dynamics "
      "of the nanoparticles, chapter 4, section <Particles>). The "
      "combinations: magnetics (the static field); interface; flow; flow, "
      "interface[, surface tension] (sloshing); magnetics, flow, interface[, "
      "surface tension] (the harvester and its EMF); particles.");
    prm.declare_entry("Coupling",
                      option_name(defaults.coupling),
                      option_pattern<Coupling>(),
                      "With magnetics and flow: two-way: the field is "
                      "re-solved every step with the moving fluid, and its "
                      "Kelvin force drives the fluid; one-way (Sec. 2.3.2.5): "
                      "the field H0 of the magnets alone, computed once, with "
                      "M = chi H0 in the fluid for both the force and the "
                      "flux; none: no magnetic force on the fluid, the field "
                      "re-solved every step for the EMF.");
    prm.declare_entry("Dimension",
                      std::to_string(defaults.dimension),
                      Patterns::Integer(2, 3),
                      "Space dimension: 2 (the sloshing plane) or 3.");
    prm.leave_subsection();
  }



  void
  SceneParameters::parse_parameters(ParameterHandler &prm)
  {
    prm.enter_subsection("Scene");
    name = prm.get("Name");
    if (name.empty() || name.find('/') != std::string::npos)
      throw_out_of_range("Scene/Name", name, "a non-empty name without '/'");
    physics   = Utilities::split_string_list(prm.get("Physics"), ',');
    coupling  = get_option<Coupling>(prm, "Scene", "Coupling");
    dimension = prm.get_integer("Dimension");
    prm.leave_subsection();
  }



  // ---------------------------------------------------------------- Geometry

  void
  GeometryParameters::declare_parameters(ParameterHandler &prm)
  {
    const GeometryParameters defaults;
    prm.enter_subsection("Geometry");
    prm.declare_entry("Tank length",
                      to_string(defaults.tank_length),
                      Patterns::Double(minimum_length, maximum_length),
                      "Inner length L_t of the tank along x (m), in [1e-4, "
                      "1e3]. The tank is centred at the origin.");
    prm.declare_entry("Tank height",
                      to_string(defaults.tank_height),
                      Patterns::Double(minimum_length, maximum_length),
                      "Inner height H_t of the tank along y (m), in [1e-4, "
                      "1e3].");
    prm.declare_entry("Tank width",
                      to_string(defaults.tank_width),
                      Patterns::Double(minimum_length, maximum_length),
                      "Inner width of the tank along z (m), in [1e-4, 1e3]; "
                      "3-D only.");
    prm.declare_entry("Initial fluid",
                      option_name(defaults.initial_fluid),
                      option_pattern<InitialFluid>(),
                      "The fluid at t = 0. flat: a layer of depth <Fill "
                      "depth> on the tank floor; level set: the fluid is "
                      "where <Level set> < 0; none: no fluid.");
    prm.declare_entry("Fill depth",
                      to_string(defaults.fill_depth),
                      Patterns::Double(0),
                      "Depth D of the flat layer (m); with <Initial fluid> = "
                      "flat in (0, Tank height).");
    prm.declare_entry("Level set",
                      defaults.level_set,
                      Patterns::Anything(),
                      "muParser expression of x, y (and z) in m; the fluid "
                      "occupies the tank where it is negative. Every cell gets "
                      "the exact volume fraction by sub-cell integration.");
    prm.declare_entry("Domain factor",
                      to_string(defaults.domain_factor),
                      Patterns::Double(2),
                      "Size of the computational domain as a multiple of the "
                      "box around tank, coil and magnets (dimensionless), "
                      ">= 2 (Sec. 2.2.1.1 finds 10 converged).");
    prm.declare_entry("Coil gap",
                      to_string(defaults.coil_gap),
                      Patterns::Double(0, maximum_length),
                      "Gap between the tank's inner wall and the coil (m), "
                      "in [0, 1e3]; the coil region of Eqs. (2.13)-(2.17) is "
                      "the tank grown by this gap on every side (Sec. "
                      "2.3.2).");
    prm.declare_entry("Coil turns",
                      to_string(defaults.coil_turns),
                      Patterns::Double(1),
                      "Number of turns N_turns of each winding, >= 1.");
    prm.declare_entry(
      "Coil depth",
      to_string(defaults.coil_depth),
      Patterns::Double(minimum_length, maximum_length),
      "Extent W_t of the coil along z (m), in [1e-4, 1e3], multiplying the "
      "2-D flux integrals (Sec. 2.3.2: 0.134).");
    prm.leave_subsection();
  }



  void
  GeometryParameters::parse_parameters(ParameterHandler &prm)
  {
    prm.enter_subsection("Geometry");
    tank_length   = prm.get_double("Tank length");
    tank_height   = prm.get_double("Tank height");
    tank_width    = prm.get_double("Tank width");
    initial_fluid = get_option<InitialFluid>(prm, "Geometry", "Initial fluid");
    fill_depth    = prm.get_double("Fill depth");
    level_set     = prm.get("Level set");
    domain_factor = prm.get_double("Domain factor");
    coil_gap      = prm.get_double("Coil gap");
    coil_turns    = prm.get_double("Coil turns");
    coil_depth    = prm.get_double("Coil depth");
    prm.leave_subsection();

    if (initial_fluid == InitialFluid::flat &&
        !(fill_depth > 0 && fill_depth < tank_height))
      throw_out_of_range("Geometry/Fill depth",
                         to_string(fill_depth),
                         "(0, " + to_string(tank_height) +
                           ") m, i.e. (0, Tank height)");
    if (initial_fluid == InitialFluid::level_set)
      {
        try
          {
            const QuietStandardError quiet;
            FunctionParser<3>        parser(1);
            parser.initialize("x,y,z",
                              level_set,
                              std::map<std::string, double>{
                                {"pi", numbers::PI}});
            parser.value(Point<3>());
          }
        catch (const ExceptionBase &)
          {
            throw InputError("The entry <Geometry/Level set> = <" + level_set +
                             "> is not a valid muParser expression of x, y "
                             "(and z in 3-D).");
          }
      }
  }



  // ---------------------------------------------------------------- Magnets

  void
  MaterialParameters::declare_parameters(ParameterHandler &prm)
  {
    const MaterialParameters defaults;
    prm.enter_subsection("Ferrofluid");
    prm.declare_entry("Susceptibility",
                      to_string(defaults.susceptibility),
                      Patterns::Double(0, 100),
                      "Initial magnetic susceptibility chi of the ferrofluid "
                      "(dimensionless), in [0, 100] (EFH3: 3.52), M = chi H, "
                      "Eq. (2.8).");
    prm.declare_entry("Density",
                      to_string(defaults.ferrofluid_density),
                      Patterns::Double(1e-4, 1e5),
                      "Density of the ferrofluid (kg/m^3), in [1e-4, 1e5] "
                      "(EFH3: 1420).");
    prm.declare_entry("Viscosity",
                      to_string(defaults.ferrofluid_viscosity),
                      Patterns::Double(0, 1e3),
                      "Dynamic viscosity of the ferrofluid (Pa s), in [0, "
                      "1e3] (EFH3: 0.012).");
    prm.declare_entry("Surface tension",
                      to_string(defaults.surface_tension),
                      Patterns::Double(0, 10),
                      "Surface tension coefficient (N/m), in [0, 10] (EFH3: "
                      "0.02415).");
    prm.leave_subsection();
    prm.enter_subsection("Gas");
    prm.declare_entry("Density",
                      to_string(defaults.gas_density),
                      Patterns::Double(1e-4, 1e5),
                      "Density of the gas above the fluid (kg/m^3), in "
                      "[1e-4, 1e5].");
    prm.declare_entry("Viscosity",
                      to_string(defaults.gas_viscosity),
                      Patterns::Double(0, 1e3),
                      "Dynamic viscosity of the gas (Pa s), in [0, 1e3].");
    prm.leave_subsection();
  }



  void
  MaterialParameters::parse_parameters(ParameterHandler &prm)
  {
    prm.enter_subsection("Ferrofluid");
    susceptibility       = prm.get_double("Susceptibility");
    ferrofluid_density   = prm.get_double("Density");
    ferrofluid_viscosity = prm.get_double("Viscosity");
    surface_tension      = prm.get_double("Surface tension");
    prm.leave_subsection();
    prm.enter_subsection("Gas");
    gas_density   = prm.get_double("Density");
    gas_viscosity = prm.get_double("Viscosity");
    prm.leave_subsection();
  }



  // ---------------------------------------------------------------- Mesh

  void
  MeshParameters::declare_parameters(ParameterHandler &prm)
  {
    const MeshParameters defaults;
    prm.enter_subsection("Mesh");
    prm.declare_entry("Tank cells",
                      "80, 80",
                      Patterns::List(Patterns::Integer(1), 2, 3, ","),
                      "Cells of the tank's structured block along x, y (and z "
                      "in 3-D), each >= 1 (Sec. 2.3.2: 80 x 80). Their size "
                      "also sets the cells around the tank and the magnets.");
    prm.declare_entry(
      "Far field growth ratio",
      to_string(defaults.growth_ratio),
      Patterns::Double(1, 2),
      "Ratio of neighbouring cell sizes from the box around "
      "tank and magnets out to the domain boundary (dimensionless), in [1, "
      "2].");
    prm.declare_entry(
      "Wall refinement",
      "0",
      Patterns::Integer(0, 4),
      "Refinement levels L of the flow's cells at the tank walls, in [0, 4]: "
      "the tank cells touching a wall are split into 2^L x 2^L flow cells, "
      "the next ring into 2^(L-1) x 2^(L-1), and so on, so that the no-slip "
      "wall's boundary layer is resolved (EFH3's Stokes layer at 1.9 Hz is "
      "1.2 mm; doc/sloshing.md). The interface (VOF) and the field keep "
      "the tank cells. With a periodic x only the y walls are refined.");
    prm.declare_entry(
      "Tank cell length",
      "0",
      Patterns::Double(0, 1),
      "0, or the length of the tank's cells along x (m), in (0, 1]: the "
      "cells along x are then round(<Geometry/Tank length> / this), "
      "whatever the first number of <Tank cells>, so that a study of the "
      "tank length keeps the cell size (Sec. 3.1.2.1: 0.127/80 m gives 16 "
      "to 128 cells for 2.54 to 20.32 cm).");
    prm.leave_subsection();
  }



  void
  MeshParameters::parse_parameters(ParameterHandler  &prm,
                                   const unsigned int dimension)
  {
    prm.enter_subsection("Mesh");
    const auto cells = Utilities::string_to_int(
      Utilities::split_string_list(prm.get("Tank cells")));
    growth_ratio          = prm.get_double("Far field growth ratio");
    const long refinement = prm.get_integer("Wall refinement");
    tank_cell_length      = prm.get_double("Tank cell length");
    prm.leave_subsection();

    if (cells.size() < dimension)
      throw InputError("The entry <Mesh/Tank cells> lists " +
                       std::to_string(cells.size()) + " numbers, but a " +
                       std::to_string(dimension) + "-D scene needs " +
                       std::to_string(dimension) + ".");
    tank_cells.assign(cells.begin(), cells.end());
    tank_cells.resize(3, tank_cells.back());
    wall_refinement = static_cast<unsigned int>(refinement);
  }



  // ---------------------------------------------------------------- Output

  void
  OutputParameters::declare_parameters(ParameterHandler &prm)
  {
    prm.enter_subsection("Output");
    prm.declare_entry("Output directory",
                      "",
                      Patterns::Anything(),
                      "Folder for every file the run writes; empty means "
                      "results/<Scene/Name>. Never 'output' (deal.II's test "
                      "runner reserves that name).");
    prm.declare_entry("Write graphics",
                      "true",
                      Patterns::Bool(),
                      "Write the graphics series (solution, and field in "
                      "the harvester scene) for ParaView, in <Output "
                      "format>.");
    prm.declare_entry("Output format",
                      "vtu",
                      option_pattern<Format>(),
                      "vtu: <series>-NNNN.vtu (.pvtu + one .vtu per rank in "
                      "parallel) listed in <series>.pvd. hdf5: one "
                      "<series>-NNNN.h5 per output step holding mesh and data "
                      "(written collectively by deal.II's "
                      "write_hdf5_parallel), listed with their times in "
                      "<series>.xdmf, which ParaView opens (XDMF reader); "
                      "for large parallel runs.");
    prm.declare_entry("Subdivisions",
                      "1",
                      Patterns::Integer(1, 4),
                      "Each cell is written as Subdivisions^dim patches, in "
                      "[1, 4]; 2 shows the quadratic variation of psi within "
                      "a cell at four times the file size.");
    prm.declare_entry("Print timing",
                      "true",
                      Patterns::Bool(),
                      "Print wall times on the screen (they are always in "
                      "summary.json).");
    prm.declare_entry("Field line start",
                      "-0.09, 0",
                      Patterns::List(Patterns::Double(), 2, 3, ","),
                      "First point of the segment sampled into field_line.csv "
                      "(m).");
    prm.declare_entry("Field line end",
                      "0.09, 0",
                      Patterns::List(Patterns::Double(), 2, 3, ","),
                      "Last point of the segment (m).");
    prm.declare_entry("Field line points",
                      "0",
                      Patterns::Integer(0),
                      "Number of equidistant samples in field_line.csv "
                      "(x, y, Bx, By, Hx, Hy); 0 writes no field line, "
                      "otherwise >= 2.");
    prm.leave_subsection();
  }



  void
  OutputParameters::parse_parameters(ParameterHandler      &prm,
                                     const SceneParameters &scene)
  {
    prm.enter_subsection("Output");
    directory        = prm.get("Output directory");
    write_graphics   = prm.get_bool("Write graphics");
    format           = get_option<Format>(prm, "Output", "Output format");
    print_timing     = prm.get_bool("Print timing");
    subdivisions     = prm.get_integer("Subdivisions");
    const auto start = Utilities::string_to_double(
      Utilities::split_string_list(prm.get("Field line start")));
    const auto end = Utilities::string_to_double(
      Utilities::split_string_list(prm.get("Field line end")));
    field_line_start = {{0., 0., 0.}};
    field_line_end   = {{0., 0., 0.}};
    for (unsigned int d = 0; d < start.size(); ++d)
      field_line_start[d] = start[d];
    for (unsigned int d = 0; d < end.size(); ++d)
      field_line_end[d] = end[d];
    field_line_points = prm.get_integer("Field line points");
    prm.leave_subsection();

    if (directory.empty())
      directory = "results/" + scene.name;
    if (std::filesystem::path(directory).filename() == "output")
      throw_out_of_range("Output/Output directory",
                         directory,
                         "any folder not named 'output'");
    if (field_line_points == 1)
      throw_out_of_range("Output/Field line points", "1", "0 or >= 2");
  }

} // namespace ferroslosh
