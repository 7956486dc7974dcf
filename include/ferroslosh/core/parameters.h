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

  /** Section `Scene`: which physics a run builds (DESIGN.md). */
  struct SceneParameters
  {
    std::string name = "harvester";
    /** Any of magnetics, flow, interface, surface tension. */
    std::vector<std::string> physics = {"magnetics"};
    /** two-way | one-way | none (Sec. 2.3.2.5). */
    std::string  coupling  = "two-way";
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
    /** flat | level set | none. */
    std::string initial_fluid = "flat";
    double      fill_depth    = 0.025;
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
    /** none | explicit | beside tank | above and below tank. */
    std::string arrangement = "beside tank";
    /** Gap between the tank's inner wall and the nearest magnet face. */
    double distance_to_tank = 0.04;
    /** Beside tank: height of the magnet centres above the initial surface. */
    double height_above_surface = 0.025;
    /**
     * Extent normal to the tank-facing face, extent along that face (in the
     * sloshing plane), length along z.
     */
    std::array<double, 3> size = {{0.0127, 0.0245, 0.3048}};
    /** normal to face | along face. */
    std::string magnetization = "normal to face";
    /** aligned | facing | away. */
    std::string poles      = "aligned";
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
    /** vtu | hdf5 (XDMF + HDF5). */
    std::string format = "vtu";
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

  /** The strings joined by `separator`. */
  std::string
  join(const std::vector<std::string> &strings, const std::string &separator);

  /**
   * Parse a list of points "x, y; x, y; ..." (each with 2 or 3 numbers) given
   * in entry `entry`.
   */
  std::vector<std::array<double, 3>>
  parse_point_list(const std::string &text, const std::string &entry);

} // namespace ferroslosh

#endif
