#ifndef ferroslosh_core_parameters_h
#define ferroslosh_core_parameters_h

#include <deal.II/base/parameter_handler.h>

#include <array>
#include <iostream>
#include <stdexcept>
#include <string>
#include <vector>

namespace ferroslosh
{
  using namespace dealii;

  /**
   * The error thrown for bad user input: an unknown entry, a malformed number,
   * a value out of its allowed range, an inconsistent geometry, a missing
   * include file. Its message names the entry and the allowed range; main()
   * prints it and exits with status 1 before any work is done.
   */
  class InputError : public std::runtime_error
  {
  public:
    explicit InputError(const std::string &message);
  };

  /**
   * Throw an InputError saying that `entry` (a "Section/Entry name") has a
   * value outside (or at the edge of) its allowed range `range`.
   */
  [[noreturn]] void
  throw_out_of_range(const std::string &entry,
                     const std::string &value,
                     const std::string &range);

  /** The strings joined by `separator`. */
  std::string
  join(const std::vector<std::string> &strings, const std::string &separator);

  /**
   * The options of a Patterns::Selection entry are `enum class` values
   * 0, 1, 2, ..., parsed once by get_option(). Each such enum has an
   * overload `option_names(Enum)` beside it (found by argument-dependent
   * lookup) that returns its spellings in the parameter file, in the order
   * of its values.
   */
  template <typename Enum>
  const std::string &
  option_name(const Enum value)
  {
    return option_names(value).at(static_cast<unsigned int>(value));
  }

  /** The Patterns::Selection of the options of `Enum`. */
  template <typename Enum>
  Patterns::Selection
  option_pattern()
  {
    return Patterns::Selection(join(option_names(Enum()), "|"));
  }

  /**
   * The value of the Selection entry `entry` of the current subsection of
   * `prm`, whose Pattern is option_pattern<Enum>(). The name of the
   * subsection is only for the message of a spelling the enum lacks.
   */
  template <typename Enum>
  Enum
  get_option(const ParameterHandler &prm,
             const std::string      &section,
             const std::string      &entry)
  {
    const std::string               text  = prm.get(entry);
    const std::vector<std::string> &names = option_names(Enum());
    for (unsigned int i = 0; i < names.size(); ++i)
      if (names[i] == text)
        return static_cast<Enum>(i);
    throw InputError("The entry <" + section + "/" + entry + "> = <" + text +
                     "> is none of " + join(names, " | ") + ".");
  }

  /** Section `Scene`: which physics a run builds (DESIGN.md). */
  struct SceneParameters
  {
    std::string name = "harvester";
    /** Any of magnetics, flow, interface, surface tension. */
    std::vector<std::string> physics = {"magnetics"};
    /**
     * How the field and the fluid interact (Sec. 2.3.2.5): two-way (the
     * field re-solved every step with the moving fluid, its Kelvin force on
     * the fluid), one-way (the magnets' field H0, computed once, M = chi
     * H0), none (no magnetic force on the fluid).
     */
    enum class Coupling
    {
      two_way,
      one_way,
      none
    };
    Coupling     coupling  = Coupling::two_way;
    unsigned int dimension = 2;

    bool
    has(const std::string &physics_name) const;

    static void
    declare_parameters(ParameterHandler &prm);
    void
    parse_parameters(ParameterHandler &prm);
  };

  /**
   * Section `Geometry`: the tank (centred at the origin, x in [-L/2, L/2],
   * y in [-H/2, H/2], z in [-W/2, W/2] in 3-D), the initial fluid, the coil
   * region (the tank grown by `Coil gap` on every side) and the size of the
   * computational domain.
   */
  struct GeometryParameters
  {
    double tank_length = 0.127;
    double tank_height = 0.127;
    double tank_width  = 0.127;
    /** The fluid at t = 0: a flat layer of depth `fill_depth`, where the
     * `level_set` is negative, or none. */
    enum class InitialFluid
    {
      flat,
      level_set,
      none
    };
    InitialFluid initial_fluid = InitialFluid::flat;
    double       fill_depth    = 0.025;
    /** muParser expression of x, y (, z); the fluid is where it is < 0. */
    std::string level_set     = "sqrt(x^2+y^2) - 0.02";
    double      domain_factor = 10.0;
    double      coil_gap      = 0.007;
    double      coil_turns    = 1000;
    /** W_t of Eqs. (2.13)-(2.17): the coil's extent in z. */
    double coil_depth = 0.134;

    static void
    declare_parameters(ParameterHandler &prm);
    void
    parse_parameters(ParameterHandler &prm);
  };

  /**
   * Section `Magnets`: permanent magnets as axis-aligned boxes with a uniform
   * remanent flux density B0, Eq. (2.7). Either given one by one (`explicit`)
   * or placed as in Fig. 2.1b of the dissertation (`beside tank`,
   * `above and below tank`) from the distances of Sec. 2.1. See
   * doc/magnets.md for the orientation chosen where the text is ambiguous.
   */
  struct MagnetParameters
  {
    /** none, explicit (the lists `centres`, `sizes`, `remanences`), beside
     * tank (Configs. 1-2) or above and below tank (Configs. 3-4). */
    enum class Arrangement
    {
      none,
      explicit_,
      beside_tank,
      above_and_below_tank
    };
    Arrangement arrangement = Arrangement::beside_tank;
    /** Gap between the tank's inner wall and the nearest magnet face. */
    double distance_to_tank = 0.04;
    /** Beside tank: height of the magnet centres above the initial surface
     * (h_m of Sec. 3.1.1.2), or above the tank floor with `height_reference`
     * = tank floor. */
    double height_above_surface = 0.025;
    /** What `height_above_surface` is measured from: the initial free
     * surface (h_m; the magnets move with the fill depth) or the tank floor
     * (the magnets stay where they are when the fill depth changes, as in
     * the fill-level study of Sec. 3.1.2.2). */
    enum class HeightReference
    {
      initial_surface,
      tank_floor
    };
    HeightReference height_reference = HeightReference::initial_surface;
    /**
     * Extent normal to the tank-facing face, extent along that face (in the
     * sloshing plane), length along z.
     */
    std::array<double, 3> size = {{0.0127, 0.0245, 0.3048}};
    /** The direction of B0: normal to the tank-facing face or along it. */
    enum class Magnetization
    {
      normal_to_face,
      along_face
    };
    Magnetization magnetization = Magnetization::normal_to_face;
    /** aligned (both magnetized the same way), facing (north poles towards
     * each other) or away (south poles towards each other). */
    enum class Poles
    {
      aligned,
      facing,
      away
    };
    Poles       poles      = Poles::aligned;
    double      remanence  = 0.38;
    std::string centres    = "";
    std::string sizes      = "";
    std::string remanences = "";

    /** One magnet as used by the solvers (always 3 components; z unused in
     * 2-D). */
    struct Magnet
    {
      std::array<double, 3> centre;
      std::array<double, 3> size;
      std::array<double, 3> remanent_flux_density;
    };

    static void
    declare_parameters(ParameterHandler &prm);
    void
    parse_parameters(ParameterHandler &prm);

    /**
     * The magnets of this arrangement for the given tank. Checks that no
     * magnet overlaps the coil region (tank plus gap) or another magnet.
     */
    std::vector<Magnet>
    make_magnets(const GeometryParameters &geometry) const;
  };

  /** Sections `Ferrofluid` and `Gas`: material data. */
  struct MaterialParameters
  {
    double susceptibility       = 3.52;
    double ferrofluid_density   = 1420.0;
    double ferrofluid_viscosity = 0.012;
    double surface_tension      = 0.02415;
    double gas_density          = 1.2;
    double gas_viscosity        = 1.8e-5;

    static void
    declare_parameters(ParameterHandler &prm);
    void
    parse_parameters(ParameterHandler &prm);
  };

  /**
   * Section `Mesh`: the tank is a structured block of `Tank cells`; outside
   * it, cells of the tank's size fill the box around tank, coil and magnets,
   * and grow geometrically by `Far field growth ratio` towards the outer
   * boundary (doc/mesh.md). `Wall refinement` splits the flow's cells
   * next to the tank walls (the VOF and the field keep the tank cells).
   */
  struct MeshParameters
  {
    std::vector<unsigned int> tank_cells   = {80, 80, 80};
    double                    growth_ratio = 1.2;
    /** Refinement levels of the flow mesh in the tank cells at a wall; the
     * ring r cells from the wall gets max(L - r, 0). */
    unsigned int wall_refinement = 0;
    /** When > 0 (m): the tank's cells along x are round(L_t / this), in
     * place of the first number of `tank_cells` (HarvesterParameters
     * applies it, knowing L_t), so that a study of the tank length keeps
     * the cell size (Sec. 3.1.2.1). */
    double tank_cell_length = 0;

    static void
    declare_parameters(ParameterHandler &prm);
    void
    parse_parameters(ParameterHandler &prm, const unsigned int dimension);
  };

  /** Section `Output`. */
  struct OutputParameters
  {
    /** Empty means results/<scene name>. */
    std::string directory      = "";
    bool        write_graphics = true;
    /** vtu (VTU + PVD) or hdf5 (XDMF + HDF5). */
    enum class Format
    {
      vtu,
      hdf5
    };
    Format format = Format::vtu;
    /** Patches per cell and direction in the graphics (2 shows Q2). */
    unsigned int subdivisions = 1;
    /** Print wall times on the screen (tests switch this off). */
    bool                  print_timing      = true;
    std::array<double, 3> field_line_start  = {{-0.09, 0.0, 0.0}};
    std::array<double, 3> field_line_end    = {{0.09, 0.0, 0.0}};
    unsigned int          field_line_points = 0;

    static void
    declare_parameters(ParameterHandler &prm);
    void
    parse_parameters(ParameterHandler &prm, const SceneParameters &scene);
  };

  /** The spellings of the options above in the parameter file. */
  const std::vector<std::string> &option_names(SceneParameters::Coupling);
  const std::vector<std::string> &
    option_names(GeometryParameters::InitialFluid);
  const std::vector<std::string> &option_names(MagnetParameters::Arrangement);
  const std::vector<std::string> &option_names(MagnetParameters::Magnetization);
  const std::vector<std::string> &option_names(MagnetParameters::Poles);
  const std::vector<std::string> &
    option_names(MagnetParameters::HeightReference);
  const std::vector<std::string> &option_names(OutputParameters::Format);

  /**
   * Read a parameter file into `prm`. `include FILE` lines at the top level
   * are expanded in place (relative paths are taken from the including file's
   * folder first, then the working directory), so that a scene can be a
   * variant of another: `include config1.prm` followed by `set` lines. Every
   * error (a missing file, an unknown entry, a malformed value) is thrown as
   * an InputError naming the file, the line and the entry.
   */
  void
  read_parameter_file(ParameterHandler &prm, const std::string &filename);

  /**
   * Require lower < value (`open`) or lower <= value, else throw the
   * InputError of throw_out_of_range() with the range "(lower, inf) unit".
   */
  void
  require_above(const std::string &entry,
                const double       value,
                const double       lower,
                const bool         open,
                const std::string &unit = "");

  /**
   * Silences std::cerr while alive: muParser's diagnostics, which deal.II
   * prints there before it throws, would otherwise precede the one-line
   * message naming the entry.
   */
  class QuietStandardError
  {
  public:
    QuietStandardError();
    ~QuietStandardError();

  private:
    std::streambuf *saved;
  };

  /** A number as text with 12 significant digits (std::to_string rounds
   * 1e-8 to "0.000000"). */
  std::string
  number_to_string(const double value);

  /**
   * Parse a list of points "x, y; x, y; ..." (each with 2 or 3 numbers) given
   * in entry `entry`.
   */
  std::vector<std::array<double, 3>>
  parse_point_list(const std::string &text, const std::string &entry);

} // namespace ferroslosh

#endif
