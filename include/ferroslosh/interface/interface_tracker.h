#ifndef ferroslosh_interface_interface_tracker_h
#define ferroslosh_interface_interface_tracker_h

#include <ferroslosh/core/harvester_mesh.h>
#include <ferroslosh/interface/interface_parameters.h>

#include <deal.II/base/function.h>
#include <deal.II/base/tensor.h>

#include <array>
#include <memory>
#include <string>
#include <utility>
#include <vector>

namespace dealii
{
  class SparseDirectUMFPACK;
}

namespace ferroslosh
{
  /**
   * Cell-wise geometric VOF on the tank's structured block of cells,
   * Sec. 2.2.2.3-2.2.2.4 (doc/interface.md). The volume fraction f of every
   * tank cell (TankBlock order) is advected by face-normal velocities:
   *
   * - normals by Youngs' stencil (2.51)-(2.54), n = -grad f (out of the
   *   fluid), the 3x3 block truncated at the walls (mirrored neighbours,
   *   i.e. a 90 degree contact angle), or optionally ELVIRA;
   * - PLIC lines n.x = alpha with the analytic inversion of (2.56) (Plic);
   * - operator-split advection with the divergence correction
   *   (2.74)-(2.78): the first sweep implicit in f, the second explicit,
   *   the order alternating every step, each face's volume flux the fluid
   *   of the donor cell's reconstruction inside the strip |u| dt wide
   *   (Fig. 2.3); only active cells (2.73) are updated;
   * - redistribution of over- and undershoots to neighbouring interface
   *   cells so that 0 <= f <= 1 exactly with the volume unchanged;
   * - curvature by height functions on adaptive columns of up to 7 cells
   *   (2.81)-(2.82); where they fail the mean of the neighbours' height
   *   function curvatures (an addition, as in Popinet's solvers), then a
   *   parabola fitted to the heights found in both directions
   *   (2.83)-(2.85), then to the PLIC segment centres of the 3x3 block, and
   *   zero only when all fail;
   * - nodal H(f) and the sharp surface tension force (2.80).
   *
   * Curvature is positive for a droplet (kappa = div n, n out of the fluid),
   * so the force (2.80) reads sigma kappa grad H(f) here: the dissertation's
   * kappa is the opposite sign.
   *
   * Only 2-D is implemented; the 3-D instantiation refuses to construct.
   * The data are replicated on every rank (the tank is small in 2-D).
   *
   * Implemented over three files: source/interface/interface_tracker.cc
   * (set-up, face velocities, normals, H(f), bodies),
   * interface_advection.cc (the divergence-free face velocities, the split
   * advection and the redistribution) and interface_surface_tension.cc
   * (the curvature and the force (2.80)).
   */
  template <int dim>
  class InterfaceTracker
  {
  public:
    /** Face-normal velocities (m/s). normal[d] holds the faces normal to
     * direction d: in 2-D, x faces i + (n_x + 1) j and y faces i + n_x j. */
    struct FaceVelocities
    {
      std::array<std::vector<double>, dim> normal;
    };

    /** How the curvature of the interface cells was obtained. */
    struct CurvatureStatistics
    {
      unsigned int interface_cells  = 0;
      unsigned int height_function  = 0;
      unsigned int averaged         = 0;
      unsigned int parabola_heights = 0;
      unsigned int parabola_centres = 0;
      unsigned int failed           = 0;
    };

    /** The liquid split into bodies (liquid_bodies()). Volumes in m^2
     * (per unit depth). */
    struct LiquidBodies
    {
      unsigned int n_bodies        = 0;
      double       largest_volume  = 0;
      double       detached_volume = 0;
    };

    /** What one advection step did. */
    struct StepReport
    {
      unsigned int active_cells         = 0;
      unsigned int redistributed        = 0;
      double       redistributed_volume = 0;
    };

    /**
     * `normal_method`: youngs or elvira. `curvature_method`: height
     * function (Eqs. 2.81-2.82) or corrected height function, which removes
     * the leading truncation error of the column averages and of the
     * central differences, closing the third and fourth derivatives of the
     * height with those of the osculating circle (doc/interface.md).
     */
    InterfaceTracker(const TankBlock<dim>             &tank,
                     const InterfaceParameters::Normal normal_method =
                       InterfaceParameters::Normal::youngs,
                     const InterfaceParameters::Curvature curvature_method =
                       InterfaceParameters::Curvature::height_function);
    ~InterfaceTracker();

    /** Periodic in x (the capillary wave): the columns i = 0 and n_x - 1
     * are neighbours, the faces x = x_min and x_max are one face. Call
     * before the first make_divergence_free(). */
    void
    set_periodic_x(const bool periodic);

    void
    set_volume_fractions(const std::vector<double> &volume_fraction);

    /** The number of advance() calls (its parity sets the direction order
     * of the next), for a checkpoint; and its restoration. */
    unsigned int
    n_advances() const;
    void
    set_n_advances(const unsigned int n);
    const std::vector<double> &
    get_volume_fractions() const;

    /** Zero face velocities of the right sizes. */
    FaceVelocities
    make_face_velocities() const;

    /** Sample `velocity` (dim components, its time already set) at the face
     * centres. */
    void
    interpolate_velocity(const Function<dim> &velocity,
                         FaceVelocities      &face_velocities) const;

    /** Face velocities from a stream function (time set): the difference
     * of psi over each face divided by its length, so that every cell's
     * discrete divergence vanishes. 2-D only. */
    void
    interpolate_stream_function(const Function<dim> &stream_function,
                                FaceVelocities      &face_velocities) const;

    /**
     * Project face velocities of a closed tank onto discretely
     * divergence-free ones: u_f -= (phi_R - phi_L) / h with the cell
     * potential phi of the finite-volume Poisson problem sum_f (u_f.n -
     * dphi/dn) |f| = 0 (no flux through the walls, factorised once). The
     * flow solver's velocities satisfy continuity only weakly; with the
     * projected fluxes the split advection conserves the volume to
     * round-off. Returns the largest |div u| |K| before the projection.
     */
    double
    make_divergence_free(FaceVelocities &face_velocities);

    /** max over faces of |u| dt / h; with `cells`, only over the faces
     * of the cells it marks. */
    double
    courant_number(const FaceVelocities    &face_velocities,
                   const double             time_step,
                   const std::vector<bool> *cells = nullptr) const;

    /** The cells holding liquid (f > 0) and their (8) neighbours. */
    std::vector<bool>
    near_fluid_cells() const;

    /** Normals and line constants of the partially filled cells. */
    void
    reconstruct();

    /**
     * One time step of (2.74)-(2.78): both sweeps, the first implicit in
     * f, the direction order alternating from call to call, then the
     * redistribution. Leaves the reconstruction of the new f in place.
     */
    StepReport
    advance(const FaceVelocities &face_velocities, const double time_step);

    /** Curvature of every cell with 0 < f < 1 (zero elsewhere). Needs the
     * reconstruction of the current f. */
    CurvatureStatistics
    compute_curvature();

    const std::vector<double> &
    get_curvature() const;

    /** Where each interface cell's curvature was measured (m): the central
     * column's interface point for height functions, else the segment
     * centre. Set by compute_curvature(). */
    const std::vector<Tensor<1, 2>> &
    get_curvature_locations() const;

    /** How nodal_heaviside() is computed: cell average (the default) or
     * plic distance. */
    void
    set_heaviside_method(const InterfaceParameters::Heaviside method);

    /** H(f) at the (n_x + 1)(n_y + 1) vertices of the tank block. cell
     * average: the mean volume fraction of the cells sharing the vertex,
     * a transition over two to three cells; plic distance: at a vertex of
     * an interface cell, 1/2 - d / w clamped to [0, 1], with d the signed
     * distance (positive in the gas) to the nearest PLIC line of the
     * vertex's interface cells and w that cell's width along the normal,
     * a transition over one to two cells (doc/sloshing.md). Elsewhere both
     * take the cell average. */
    std::vector<double>
    nodal_heaviside() const;

    /**
     * The surface tension force (2.80) sigma kappa grad H(f) (N/m^3) at
     * every tank cell, grad H from the bilinear interpolant of the nodal
     * values. It is non-zero where grad H is (the interface cells and their
     * neighbours); cells without a curvature of their own take the mean of
     * the interface cells around them. Needs compute_curvature().
     */
    std::vector<Tensor<1, dim>>
    surface_tension_force(const double surface_tension) const;

    /** The curvature each cell's surface tension force uses: its own in
     * the interface cells, the mean of the interface cells around in the
     * other cells where H(f) varies, zero elsewhere. */
    std::vector<double>
    force_curvature() const;

    /** Where the interface is, as seen by each cell that carries an
     * interfacial force (where H(f) varies): the PLIC segment centre in
     * the interface cells, the mean of the segment centres of the
     * interface cells around in the others, and where there are none
     * (an interface on a cell face) the point where the bilinear H(f)
     * crosses 1/2 along its gradient. Zero where H(f) is constant. In m.
     */
    std::vector<Tensor<1, dim>>
    force_positions() const;

    /** Fluid volume sum f |K| (compensated summation). */
    double
    volume() const;

    /** The bodies of liquid: the sets of cells with f > `threshold`
     * connected through faces (and across a periodic boundary). The
     * detached volume is that of every body but the largest (droplets,
     * splashes); cells at or below the threshold (the flotsam of the
     * advection) belong to none. */
    LiquidBodies
    liquid_bodies(const double threshold = 1e-3) const;

    /** Outward unit normal of each cell (zero where f is 0 or 1). */
    const std::vector<Tensor<1, dim>> &
    get_normals() const;

    /** The PLIC segments (x0, y0, x1, y1) in m, one per interface cell. */
    std::vector<std::array<double, 4>>
    interface_segments() const;

    /** Centre of the PLIC segment of tank cell `cell` (the cell centre if
     * it has none), in m. */
    Tensor<1, 2>
    segment_centre(const unsigned int cell) const;

  private:
    /** Column i wrapped into [0, n_x) when periodic in x; -1 outside a
     * walled tank. */
    int
    column_index(const int i) const;
    /** The x offset (m) of the periodic image holding column i. */
    double
    image_shift(const int i) const;
    double
    value(const int i, const int j) const;
    /** The interface cells (0 < f < 1) of the 3 x 3 block around cell (i,
     * j), row by row, each with the x offset (m) of its periodic image. */
    std::vector<std::pair<unsigned int, double>>
    interface_neighbours(const int i, const int j) const;
    /** Whether the nodal H(f) differs between the vertices of cell (i, j),
     * i.e. whether the cell carries an interfacial force. */
    bool
    heaviside_varies(const std::vector<double> &heaviside,
                     const unsigned int         i,
                     const unsigned int         j) const;
    void
    compute_normal(const unsigned int i, const unsigned int j);
    Tensor<1, 2>
    youngs_normal(const int i, const int j) const;
    Tensor<1, 2>
    elvira_normal(const int i, const int j, const Tensor<1, 2> &youngs) const;
    void
    sweep(const unsigned int    direction,
          const bool            implicit,
          const FaceVelocities &face_velocities,
          const double          time_step,
          StepReport           &report);
    void
    redistribute(StepReport &report);
    bool
    column_height(const unsigned int direction,
                  const int          along,
                  const int          across,
                  const int          gas_side,
                  double            &position) const;
    bool
    height_function_curvature(const unsigned int         direction,
                              const int                  i,
                              const int                  j,
                              const Tensor<1, 2>        &normal,
                              double                    &kappa,
                              std::vector<Tensor<1, 2>> &points) const;
    bool
                          fit_parabola(const unsigned int               cell,
                                       const std::vector<Tensor<1, 2>> &points,
                                       double                          &kappa) const;
    const TankBlock<dim> &tank;
    const bool            use_elvira;
    const bool            corrected_heights;
    bool                  periodic                = false;
    bool                  plic_distance_heaviside = false;
    unsigned int          nx, ny;
    double                dx, dy;
    Tensor<1, 2>          origin;

    std::vector<double>                  volume_fraction;
    std::vector<Tensor<1, dim>>          normal;
    std::vector<double>                  line_constant;
    std::vector<double>                  curvature;
    std::vector<Tensor<1, 2>>            curvature_location;
    std::vector<double>                  face_flux;
    std::vector<unsigned char>           active;
    unsigned int                         step_parity;
    std::unique_ptr<SparseDirectUMFPACK> cell_laplacian;
  };
} // namespace ferroslosh

#endif
