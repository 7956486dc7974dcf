#ifndef ferroslosh_sloshing_sloshing_problem_h
#define ferroslosh_sloshing_sloshing_problem_h

#include <ferroslosh/core/harvester_mesh.h>
#include <ferroslosh/core/parameters.h>
#include <ferroslosh/sloshing/sloshing_parameters.h>

#include <deal.II/base/index_set.h>
#include <deal.II/base/tensor.h>

#include <deal.II/lac/affine_constraints.h>
#include <deal.II/lac/trilinos_sparse_matrix.h>
#include <deal.II/lac/trilinos_vector.h>

#include <deal.II/distributed/tria.h>

#include <deal.II/dofs/dof_handler.h>

#include <deal.II/fe/fe_system.h>

#include <deal.II/numerics/data_out.h>

#include <deal.II/hp/fe_collection.h>

#include <array>
#include <memory>
#include <vector>

namespace ferroslosh
{
  namespace SloshingAssembly
  {
    template <int dim>
    struct StepCoefficients;
    template <int dim>
    struct ScratchData;
    struct CopyData;
  } // namespace SloshingAssembly

  /**
   * Two-phase incompressible Navier-Stokes in the tank, Sec. 2.2.2.2
   * (doc/sloshing.md): Q1-Q1 velocity-pressure with the SUPG/PSPG/LSIC
   * weak form (2.35), tau from (2.40)-(2.45), density and viscosity
   * averaged with the volume fraction in every cell (2.38)-(2.39), and the
   * predictor-corrector of appendix B (Eqs. 87-105): v, p predicted,
   * then `Nonlinear iterations` Newton corrections of the acceleration and
   * the pressure with the consistent Jacobian (tau frozen).
   *
   * Body forces (2.37): gravity, the shaker's -rho x_b'' along x, and the
   * per-cell forces handed in by the driver (surface tension, later the
   * Kelvin force). No-slip walls and the pressure pinned at the top centre
   * (2.23)-(2.24).
   *
   * The flow lives on the cells of the mesh it is given that lie in the
   * tank: a mesh of the tank alone (the flow and interface
   * scenes), or the harvester's domain mesh, which it shares with the
   * field (the coupled scenes). There its DoFHandler carries the Q1-Q1
   * element on the tank's cells and FE_Nothing elsewhere (an hp
   * collection, as in step-46), and the no-slip walls are the faces
   * between the tank's cells and the others.
   */
  template <int dim>
  class SloshingProblem
  {
  public:
    SloshingProblem(
      const MPI_Comm                                   mpi_communicator,
      const parallel::distributed::Triangulation<dim> &triangulation,
      const TankBlock<dim>                            &tank,
      const MaterialParameters                        &materials,
      const SloshingParameters                        &parameters);

    ~SloshingProblem();

    void
    setup_dofs();

    /** What the linear solves cost so far. */
    struct SolverStatistics
    {
      unsigned int solves         = 0;
      unsigned int factorizations = 0;
      /** Krylov iterations summed over all solves. */
      unsigned long long iterations = 0;
      /** gmres solves that did not converge and were solved directly. */
      unsigned int fallbacks = 0;
      /** ILU preconditioners built (gmres). */
      unsigned int preconditioner_builds = 0;
      /** Wall time (s) in assembly, in the linear solves, and the part of
       * the latter spent building preconditioners. */
      double assembly_time = 0, solve_time = 0, preconditioner_time = 0;
    };
    const SolverStatistics &
    solver_statistics() const;
    /** Continue the counters of solver_statistics() from a checkpoint
     * (solves, factorisations, iterations, fallbacks, preconditioner
     * builds); the wall times restart with the process. */
    void
    continue_solver_counters(const SolverStatistics &counters);
    /** Refactorise gmres's ILU at the next correction (<Flow/ILU reuse
     * steps>: the driver calls it after every n-th step). */
    void
    renew_preconditioner();

    /**
     * Advance from t to t + dt with the cell-wise volume fraction
     * `volume_fraction` (TankBlock order) and the extra body force
     * `cell_force` per tank cell (N/m^3, may be empty). Returns the norm
     * of the last Newton correction of the acceleration relative to the
     * acceleration.
     */
    double
    advance(const double                       time,
            const double                       time_step,
            const std::vector<double>         &volume_fraction,
            const std::vector<Tensor<1, dim>> &cell_force);

    /**
     * The surface tension as sigma kappa_K grad H(x) at the quadrature
     * points, with the nodal H(f) (tank vertices) and the curvature of
     * each cell (InterfaceTracker::force_curvature()): grad H lies in the
     * gradient space of the Q1 pressure, so a constant curvature is
     * balanced exactly by the pressure (the balanced-force principle).
     */
    void
    set_surface_tension(const std::vector<double> &nodal_heaviside,
                        const std::vector<double> &cell_curvature,
                        const double               surface_tension);

    /**
     * With `Flow/Surface tension integration = semi-implicit`: the velocity
     * v* at the tank vertices that the interface of set_surface_tension()
     * was advected with. The step then adds dt sigma int |grad H|
     * grad_s(v - v*) : grad_s w, grad_s = grad (I - n n) with n = grad H /
     * |grad H|: the surface force of the interface moved with the new
     * velocity instead of v*, to first order (the Laplace-Beltrami form of
     * sigma kappa n). It vanishes as v -> v* and lifts the capillary
     * time-step limit.
     */
    void
    set_tension_velocity(const std::vector<Tensor<1, dim>> &vertex_velocity);

    /**
     * The interface for `Flow/Body force form = interface`: the nodal H(f)
     * and, per tank cell, the interface position x_Gamma its interfacial
     * body force uses (InterfaceTracker::force_positions()). The body
     * force becomes rho_2 a - (rho_1 - rho_2)(a . x_Gamma) grad H(x),
     * which equals rho a up to a gradient, and which a Q1 pressure
     * balances exactly for a level interface at rest.
     */
    void
    set_interface_positions(const std::vector<double>         &nodal_heaviside,
                            const std::vector<Tensor<1, dim>> &force_positions);

    /**
     * The interface form of the Kelvin force (`Flow/Kelvin force form =
     * interface`): the nodal H(f) and, per tank cell, the magnetic
     * potential phi_K; the force is -phi_K grad H(x), another interfacial
     * force like the surface tension. Empty: none.
     */
    void
    set_magnetic_potential(const std::vector<double> &nodal_heaviside,
                           const std::vector<double> &cell_potential);

    /**
     * With `Flow/Momentum form = energy-stable`: the interface before the
     * step's advection, its nodal H(f) (for the interface body-force
     * form) and its cell volume fractions (for the volume form), from
     * which d rho/dt of the term (1/2) max(c, 0) v, c = d rho/dt +
     * div(rho v), is taken.
     * Without it d rho/dt = 0 (flow-only scenes).
     */
    void
    set_previous_interface(const std::vector<double> &nodal_heaviside,
                           const std::vector<double> &volume_fraction);

    /** This rank's entries of (v, p) and of their rates, for a checkpoint. */
    std::vector<double>
    get_state() const;
    /** Restore what get_state() gave (on the same mesh and ranks). */
    void
    set_state(const std::vector<double> &state);

    /** The state before a step, to undo it (a rejected step). */
    struct StepSnapshot
    {
      std::vector<double> state;
      bool                has_rate = false;
    };
    StepSnapshot
    snapshot() const;
    /** Undo the steps since `snapshot` was taken. */
    void
    restore(const StepSnapshot &snapshot);

    /** Velocity at the (n_x + 1)(n_y + 1) tank vertices, replicated. */
    std::vector<Tensor<1, dim>>
    vertex_velocities() const;

    /**
     * On a flow mesh refined inside tank cells (Mesh/Wall refinement): the
     * mean normal velocity over each tank-cell face minus the mean of its
     * two end vertices', for the x faces ((n_x + 1) n_y, index i + (n_x +
     * 1) j) and the y faces (n_x (n_y + 1), index i + n_x j), replicated.
     * The vertex mean is the face's mean on a tank cell; near a resolved
     * no-slip wall the velocity profile across a tank cell is not linear,
     * and the VOF's fluxes take this excess to carry what the flow
     * carries. `vertex_velocity` is vertex_velocities() of the current
     * solution. Empty vectors on an unrefined mesh.
     */
    std::array<std::vector<double>, 2>
    face_velocity_excess(
      const std::vector<Tensor<1, dim>> &vertex_velocity) const;

    /** The mean of the pressure over each tank cell (its vertex values),
     * replicated. */
    std::vector<double>
    cell_mean_pressure() const;

    /** True if any velocity or pressure value is NaN or infinite (max
     * |V| alone does not see a NaN). */
    bool
    has_non_finite() const;

    /** max |V| over the vertices. */
    double
    max_velocity() const;

    void
    attach_output(DataOut<dim> &data_out) const;

    types::global_dof_index
    n_dofs() const;

    /** Shaker acceleration x_b''(t) along x (m/s^2). */
    double
    base_acceleration(const double time) const;

  private:
    unsigned int
    vertex_index(const Point<dim> &x) const;
    /**
     * The Newton system of (2.35) at the current iterate
     * (sloshing_problem_assembly.cc): per cell reinit_scratch(), per
     * quadrature point the terms of sloshing_assembly.h, then
     * copy_local_to_global().
     */
    void
    assemble_system(const double                       time,
                    const double                       time_step,
                    const std::vector<double>         &volume_fraction,
                    const std::vector<Tensor<1, dim>> &cell_force);
    /**
     * The cell's nodal (v, a, p), its mixture density and viscosity
     * (2.38)-(2.39), its body force (2.37) and the interfacial forces'
     * coefficient, and H(f) and v* at its vertices where the terms need
     * them.
     */
    void
    reinit_scratch(const typename DoFHandler<dim>::active_cell_iterator &cell,
                   const std::vector<types::global_dof_index> &dof_indices,
                   const std::vector<double>                  &volume_fraction,
                   const std::vector<Tensor<1, dim>>          &cell_force,
                   const SloshingAssembly::StepCoefficients<dim> &step,
                   SloshingAssembly::ScratchData<dim> &scratch) const;
    /** Add the cell's matrix and right-hand side into system_matrix and
     * system_rhs: through the assembly cache if cell number
     * @p cell_number (of the locally owned cells) is cached, its
     * @p cached_cells-th such cell (then incremented), else through the
     * constraints. */
    void
    copy_local_to_global(const SloshingAssembly::CopyData &copy,
                         const unsigned int                cell_number,
                         unsigned int                     &cached_cells);

    const MPI_Comm                                   mpi_communicator;
    const parallel::distributed::Triangulation<dim> &triangulation;
    const TankBlock<dim>                            &tank;
    /** The tank cell of each of this mesh's active cells. */
    TankCellMap<dim>         tank_cells;
    const MaterialParameters materials;
    const SloshingParameters parameters;
    /** Flow/Body acceleration, parsed once. */
    Tensor<1, dim> body_acceleration;

    /** The flow's element on the tank's cells, and {fe, FE_Nothing}: the
     * collection the DoFHandler takes (active FE index 0 on the tank's
     * cells, 1 elsewhere). */
    FESystem<dim>         fe;
    hp::FECollection<dim> fe_collection;
    DoFHandler<dim>       dof_handler;
    /** True on the cells that carry the flow, those in the tank (this
     * rank's active cells and ghosts by tank_cells, others by their
     * centre). */
    template <class CellIterator>
    bool
    is_flow_cell(const CellIterator &cell) const
    {
      return cell->is_active() && !cell->is_artificial() ?
               tank_cells.in_tank(cell) :
               tank.contains(cell->center());
    }
    /** Whether some flow cell is smaller than its tank cell (Mesh/Wall
     * refinement), on any rank. */
    bool refined_within_tank_cells = false;
    /** The hanging nodes between the flow's cells (Mesh/Wall refinement,
     * the graded domain mesh). */
    void
    make_flow_hanging_node_constraints();
    /** (2.23): the no-slip (or slip) walls, the faces of the tank's cells
     * on the boundary or next to a cell without the flow. */
    void
                              make_wall_constraints();
    IndexSet                  locally_owned_dofs;
    IndexSet                  locally_relevant_dofs;
    AffineConstraints<double> constraints;
    std::vector<bool>         is_pressure_dof;

    TrilinosWrappers::SparseMatrix system_matrix;
    TrilinosWrappers::MPI::Vector  system_rhs;
    /** Where the local matrix and right-hand side of each locally owned
     * cell without constrained or other ranks' DoFs go in the Epetra
     * storage of system_matrix and system_rhs, in the cells' iteration
     * order: assemble_system() adds them there directly instead of
     * searching each entry's column (build_assembly_cache()). Cells not
     * cached go through the constraints. */
    struct AssemblyCache
    {
      bool                  valid = false;
      std::vector<bool>     cell_is_cached;
      std::vector<double *> matrix_entries;
      std::vector<int>      rhs_entries;
    };
    AssemblyCache assembly_cache;
    void
    build_assembly_cache();
    /** (v, p) and their rates (a, dp/dt), owned and ghosted. */
    TrilinosWrappers::MPI::Vector solution, rate;
    TrilinosWrappers::MPI::Vector ghosted_solution, ghosted_rate;
    /** The direct factorisation (Flow/Direct solver) of the direct and lagged
     * direct solvers and of gmres's fallback. */
    struct Factorization;
    std::unique_ptr<Factorization> factorization;
    SolverStatistics               statistics;
    /** Solve the Newton system for @p increment to the residual
     * @p tolerance; @p first_correction: the step's first. */
    void
    solve_linear_system(TrilinosWrappers::MPI::Vector &increment,
                        const double                   tolerance,
                        const bool                     first_correction);

    /** Whether rate holds the rate of a computed step (false before the
     * first step, which is then taken with beta = 1). */
    bool has_rate = false;
    /** The current step's integration parameters: v_{n+1} = v_n + dt
     * ((1 - beta) a_n + beta a_{n+1}), and the inertia at a_n + alpha_m
     * (a_{n+1} - a_n) (alpha_m = 1 for the theta scheme). */
    double step_beta    = 1;
    double step_alpha_m = 1;

    std::vector<double> heaviside, curvature, magnetic_potential;
    /** The interface before the step (set_previous_interface()). */
    std::vector<double>         previous_heaviside, previous_volume_fraction;
    std::vector<Tensor<1, dim>> interface_position;
    /** v* of set_tension_velocity(); empty: explicit surface tension. */
    std::vector<Tensor<1, dim>> tension_velocity;
    double                      sigma = 0;
  };
} // namespace ferroslosh

#endif
