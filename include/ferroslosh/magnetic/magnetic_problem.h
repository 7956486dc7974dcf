#ifndef ferroslosh_magnetic_magnetic_problem_h
#define ferroslosh_magnetic_magnetic_problem_h

#include <ferroslosh/core/harvester_mesh.h>
#include <ferroslosh/core/parameters.h>
#include <ferroslosh/magnetic/field_condensation.h>
#include <ferroslosh/magnetic/field_multigrid.h>
#include <ferroslosh/magnetic/fluid_magnetization.h>
#include <ferroslosh/magnetic/magnetic_parameters.h>

#include <deal.II/base/bounding_box.h>
#include <deal.II/base/index_set.h>
#include <deal.II/base/mpi.h>
#include <deal.II/base/quadrature.h>
#include <deal.II/base/tensor.h>

#include <deal.II/lac/affine_constraints.h>
#include <deal.II/lac/solver_control.h>
#include <deal.II/lac/trilinos_precondition.h>
#include <deal.II/lac/trilinos_sparse_matrix.h>
#include <deal.II/lac/trilinos_vector.h>

#include <deal.II/grid/cell_id.h>

#include <deal.II/dofs/dof_handler.h>

#include <deal.II/fe/fe_q.h>
#include <deal.II/fe/fe_values.h>

#include <deal.II/numerics/data_out.h>
#include <deal.II/numerics/data_postprocessor.h>

#include <deque>
#include <limits>
#include <memory>
#include <utility>
#include <vector>

DEAL_II_NAMESPACE_OPEN
class TimerOutput;
DEAL_II_NAMESPACE_CLOSE

namespace ferroslosh
{
  /**
   * The magnetostatic problem of Sec. 2.2.1.1 and 2.2.2.1: the magnetic
   * scalar potential psi, H = -grad psi (2.4), of
   * \f[
   *   \nabla\cdot\left[(1+\bar\chi)\nabla\psi - \frac{1}{\mu_0}\mathbf B_0
   *   \right] = 0 \qquad (2.9)
   * \f]
   * in weak form (2.26) with Q2 elements on the whole domain, the remanent
   * flux density B0 in the magnets (2.7), the cell-wise susceptibility of
   * the ferrofluid from its volume fraction f by the weighted harmonic mean
   * \f$\bar\chi = f\chi_1/(1+(1-f)\chi_1)\f$ (2.29), a natural boundary
   * condition on the outer boundary (zero flux (2.10), or the flux of a
   * uniform applied field) and psi = 0 at the centre of the top boundary
   * (2.11). Solved by CG with Trilinos' algebraic multigrid or a geometric
   * multigrid on the mesh's levels (FieldMultigrid, <Magnetics/
   * Preconditioner>).
   *
   * From psi it gives H, B (2.5)-(2.7), the fluid's M1 and H1 in partly
   * filled cells (2.33)-(2.34), the Kelvin force and the coil flux integrals
   * (2.15), (2.17).
   *
   * Implemented over three files: source/magnetic/magnetic_problem.cc (set-up,
   * solves, state, output), magnetic_flux.cc (the coil flux and its adjoint
   * correction) and magnetic_kelvin_force.cc (the Kelvin force).
   */
  template <int dim>
  class MagneticProblem
  {
  public:
    /** What a solve did. */
    struct SolverReport
    {
      unsigned int iterations;
      double       initial_residual;
      double       final_residual;
      /** Whether the AMG was (re)built before this solve. */
      bool rebuilt_preconditioner;
    };

    /** psi (A), H (A/m) and B (T) at a point. */
    struct FieldSample
    {
      double         potential;
      Tensor<1, dim> magnetic_field;
      Tensor<1, dim> flux_density;
    };

    /**
     * Integrals over a region of the flux density, split as in Eq. (2.15)
     * into the parts mu0 H and mu0 M (and B0 where a magnet lies inside).
     */
    struct FluxIntegrals
    {
      Tensor<1, dim> flux_density;
      Tensor<1, dim> field_part;
      Tensor<1, dim> magnetization_part;
    };

    MagneticProblem(const MPI_Comm              mpi_communicator,
                    const Triangulation<dim>   &triangulation,
                    const HarvesterLayout<dim> &layout,
                    const TankBlock<dim>       &tank,
                    const std::vector<MagnetParameters::Magnet> &magnets,
                    const double                                 susceptibility,
                    const MagneticParameters                    &parameters);

    /** Distribute the Q2 DoFs, pin psi at the top centre, size the matrix. */
    void
    setup_dofs();

    /**
     * Assemble matrix and right-hand side for the fluid volume fractions
     * `volume_fraction` (one per tank cell, TankBlock order).
     */
    void
    assemble_system(const std::vector<double> &volume_fraction);

    /**
     * Change the fluid to `volume_fraction`: only the cells whose
     * susceptibility changes add the difference of their (identical) tank
     * cell matrices, so a time step of the fluid costs O(interface cells).
     * Returns the number of cells changed. The preconditioner is kept.
     */
    unsigned int
    update_volume_fraction(const std::vector<double> &volume_fraction);

    /** Set up the preconditioner (AMG or geometric multigrid) for the
     * current matrix. */
    void
    build_preconditioner();

    /** Build the AMG if there is none or the last solve found it stale
     * (what solve() would do first); true if it was built. */
    bool
    prepare_preconditioner();

    /** The AMG builds since the object was made (a resumed run: since the
     * resume). */
    unsigned int
    n_preconditioner_builds() const;

    /**
     * Solve with CG, starting from the current solution (a warm start after
     * a fluid update) and using the current preconditioner (built if none,
     * rebuilt once CG converges at less than half the rate it had in the
     * first solve after the last build). A cold solve stops at <Solver
     * tolerance> times |b|; a re-solve also once its residual has fallen by
     * <Correction tolerance>. Throws if CG does not converge.
     *
     * With @p extrapolate, a re-solve starts from the field extrapolated
     * linearly from the last two solutions, 2 psi_n - psi_{n-1}, and stops
     * at the residual the start from psi_n would stop at (<Correction
     * tolerance> times the residual psi_n leaves): as accurate, from a
     * start closer to the solution (<Magnetics/Extrapolated start>).
     */
    SolverReport
    solve(const bool extrapolate = false);

    /** psi, H, B, M, M1, H1, chi and the material id for DataOut. */
    void
    attach_output(DataOut<dim> &data_out) const;

    /**
     * H and B at each point (the same answer on every rank). Where a point
     * lies on faces between cells the values of all cells containing it are
     * averaged, so the result does not depend on the partition.
     */
    std::vector<FieldSample>
    field_at_points(const std::vector<Point<dim>> &points) const;

    /** The integrals of B, mu0 H, mu0 M over the cells inside `region`. */
    FluxIntegrals
    flux_integrals(const BoundingBox<dim> &region) const;

    /**
     * Solve the adjoint problems of the flux integrals over `region`: for
     * each component d the functional J_d(psi) = int_region mu0 (1 + chi)
     * (-d psi/dx_d) is l_d . psi, and A z_d = l_d. With them,
     * corrected_flux_integrals() recovers J_d of the exact discrete solution
     * from an inexact one. Call again after the fluid has moved far (the
     * correction is then second order in the staleness of z): a refresh
     * starts from the last adjoints and stops, like a re-solve, once the
     * residual has fallen by Correction tolerance.
     */
    void
    compute_flux_adjoints(const BoundingBox<dim> &region);

    /** CG iterations of all compute_flux_adjoints() calls so far. */
    unsigned int
    n_adjoint_iterations() const;

    /** Count on from the `iterations` a checkpointed run had reached. */
    void
    continue_adjoint_iterations(const unsigned int iterations);

    /**
     * The adjoints' correction of the flux integrals of the current
     * solution psi_k: z_d . (b - A psi_k) for each component d. Added to
     * flux_integrals().flux_density over the adjoints' region it gives J_d of
     * the exact discrete solution up to (z_d - z_d*) . r_k, the product of
     * the adjoint's staleness and the residual. Requires a call of
     * compute_flux_adjoints() before.
     */
    Tensor<1, dim>
    flux_correction() const;

    /** flux_integrals(region).flux_density + flux_correction(); `region`
     * must be the one the adjoints were computed for. */
    Tensor<1, dim>
    corrected_flux_integrals(const BoundingBox<dim> &region) const;

    /**
     * The Kelvin force density on the fluid at the quadrature points of a
     * tank cell: f mu0 (M1 . grad) H1 with M1, H1 of Eqs. (2.33)-(2.34),
     * i.e. \f$\mu_0 \bar\chi^2/(f\chi_1)\,(\bar{\mathbf H}\cdot\nabla)
     * \bar{\mathbf H}\f$, which is \f$\mu_0\chi_1(\mathbf H\cdot\nabla)
     * \mathbf H\f$ in full cells and zero in empty ones (N/m^3).
     */
    void
    kelvin_force(const typename Triangulation<dim>::active_cell_iterator &cell,
                 const Quadrature<dim>       &quadrature,
                 std::vector<Tensor<1, dim>> &force) const;

    /** Integral of the Kelvin force over the tank (N/m in 2-D). */
    Tensor<1, dim>
    total_kelvin_force() const;

    /**
     * The mean of kelvin_force() over each tank cell (N/m^3), TankBlock
     * order, the same on every rank: the force the flow solver applies per
     * cell (Eq. 2.37).
     */
    std::vector<Tensor<1, dim>>
    cell_kelvin_forces() const;

    /**
     * The coefficient phi_K of the interface form -phi_K grad H(f) of the
     * Kelvin force, per tank cell (J/m^3, TankBlock order, the same on
     * every rank): in the fluid mu0 chi (H . grad) H = grad (mu0 chi |H|^2
     * / 2), so the force is -(mu0 chi_1 |H_1|^2 / 2) grad f up to a
     * gradient, and across a sharp interface the jump of H_n adds the
     * normal traction mu0 M_n^2 / 2. An interface cell (0 < f < 1, with
     * the unit `normals` of the interface) takes both, mu0 chi_1 |H_1|^2 /
     * 2 + mu0 (chi_1 H_1 . n)^2 / 2, H_1 of Eq. (2.34) at its centre; the
     * other cells, where grad H(f) reaches only next to the interface, the
     * mean over their face neighbours that are interface cells, else their
     * own mu0 chi_1 |H_1|^2 / 2 (fluid) or 0.
     */
    std::vector<double>
    cell_kelvin_potentials(const std::vector<Tensor<1, dim>> &normals) const;

    /** The two cell moments of the current field that one-way coupling
     * needs (Sec. 2.3.2.5). */
    struct CellFieldMoments
    {
      /** \f$\int_K \mathbf H\,dA\f$ per tank cell (A m in 2-D). */
      std::vector<Tensor<1, dim>> field_integral;
      /** The mean of \f$(\mathbf H\cdot\nabla)\mathbf H\f$ over each
       * tank cell (A^2/m^3). */
      std::vector<Tensor<1, dim>> field_gradient_mean;
    };

    /**
     * CellFieldMoments of the current solution per tank cell (TankBlock
     * order, the same on every rank). With the field H0 of the magnets
     * alone, one-way coupling takes M = chi H0 f in a cell: its Kelvin force
     * is mu0 chi f (H0 . grad) H0 and its share of the coil flux mu0 chi f
     * int_K H0.
     */
    CellFieldMoments
    cell_field_moments() const;

    /** Averaged susceptibility of Eq. (2.29) (or 2.27) for fraction f. */
    double
    averaged_susceptibility(const double volume_fraction) const;

    /** The same with the fluid susceptibility chi_1 of a nonlinear law. */
    double
    averaged_susceptibility(const double volume_fraction,
                            const double fluid_chi) const;

    /** What solve_nonlinear() did. */
    struct PicardReport
    {
      unsigned int iterations;
      /** Largest relative change of a cell's chi_1 in the last iteration. */
      double       change;
      unsigned int cg_iterations;
      double       final_residual;
    };

    /**
     * Assemble and solve with the nonlinear <Magnetics/Magnetization law>:
     * Picard iterations chi_1 <- chi(|H_1|) per tank cell (H_1 of Eq. 2.34
     * at the cell centre), each a full assembly and CG solve, until no
     * cell's chi_1 changes by more than <Picard tolerance>. With the linear
     * law this is one assembly and solve.
     */
    PicardReport
    solve_nonlinear(const std::vector<double> &volume_fraction);

    /**
     * The re-solve of a run whose fluid moves, with any <Magnetics/
     * Magnetization law>: update_volume_fraction() and a warm solve(); with
     * a nonlinear law then Picard iterations from the chi_1 of the last
     * re-solve, each an incremental matrix update and a warm solve, until
     * no cell's chi_1 changes by more than <Picard tolerance>. With the
     * linear law this is update_volume_fraction() and solve(). With a
     * `timer`, its sections "magnetics: update", "magnetics: AMG",
     * "magnetics: solve" and "magnetics: chi update" take the matrix
     * updates, AMG rebuilds, CG solves and chi_1 evaluations of all
     * iterations.
     */
    PicardReport
    resolve(const std::vector<double> &volume_fraction,
            TimerOutput               *timer = nullptr);

    types::global_dof_index
    n_dofs() const;

    /**
     * Solve the field in the space of the mesh whose active cells were
     * `cells` before it was refined further (Mesh/Wall refinement and its
     * 2:1 balance): the DoFs of the finer cells are constrained to their
     * ancestor's interpolant, so that a refinement for the flow changes
     * neither the field nor its cost beyond those constrained DoFs. Call
     * before setup_dofs(); an empty list (the default) keeps the mesh's own
     * space.
     */
    void
    keep_space_of(std::vector<CellId> cells);

    /**
     * How many of the n_dofs() are constrained to their ancestor's
     * interpolant (keep_space_of()).
     */
    types::global_dof_index
    n_interpolated_dofs() const;

    const DoFHandler<dim> &
    get_dof_handler() const;

    /** The potential with ghost values. */
    const TrilinosWrappers::MPI::Vector &
    get_solution() const;

    /**
     * What a checkpoint of a run that updates the fluid (update_volume_
     * fraction() and warm re-solves) needs to continue as if it had not
     * stopped: this rank's entries of the solution, and the volume
     * fractions and convergence state of the last AMG build; with a
     * nonlinear law also the chi_1 per tank cell, now and at that build.
     */
    struct State
    {
      std::vector<double> solution;
      std::vector<double> preconditioner_volume_fraction;
      std::vector<double> fluid_susceptibility;
      std::vector<double> preconditioner_fluid_susceptibility;
      double              convergence_rate_after_build = 0;
      bool                preconditioner_is_stale      = false;
      /** The flux adjoints' owned entries, component after component;
       * empty before compute_flux_adjoints(). */
      std::vector<double> flux_adjoints;
      /** The owned entries of the solution before the last extrapolated
       * solve (solve(true)); empty if there was none. */
      std::vector<double> previous_solution;
      /** The owned entries of the fields a projected start spans
       * (<Magnetics/Projection basis>), newest first, one after the other;
       * empty if off. */
      std::vector<double> solution_history;
      /** The field matrix's entries of this rank's rows, row after row in
       * the order of its sparsity pattern: the restored matrix equals the
       * one updated step by step to the last bit. */
      std::vector<double> matrix_values;
    };
    State
    get_state() const;
    /**
     * Restore a State on a problem assembled as the run started: the AMG is
     * rebuilt from the matrix of the saved build's volume fractions, then
     * the matrix updated to `volume_fraction` (its entries then set to the
     * saved ones, if any) and the solution restored.
     */
    void
    set_state(const State &state, const std::vector<double> &volume_fraction);

  private:
    /** The constraints of n_interpolated_dofs(), added to `constraints`
     * after the hanging nodes. */
    void
    make_unrefined_space_constraints();

    /** The Picard iterations of solve_nonlinear() (a full assembly each)
     * and of resolve() (`incremental`: an update of the matrix each). */
    PicardReport
    iterate_susceptibility(const std::vector<double> &volume_fraction,
                           const bool                 incremental,
                           TimerOutput               *timer);

    /**
     * chi(|H_1|) of every tank cell for the present field (Eqs. 2.33-2.34
     * at the cell centre), and the largest relative change against the
     * chi_1 in use over the cells with fluid.
     */
    std::pair<std::vector<double>, double>
    updated_fluid_susceptibility(
      const std::vector<double> &volume_fraction) const;

    /** CG on the system matrix with the preconditioner of <Magnetics/
     * Preconditioner>, from `x`; throws SolverControl::NoConvergence. */
    void
    conjugate_gradient(SolverControl                       &control,
                       TrilinosWrappers::MPI::Vector       &x,
                       const TrilinosWrappers::MPI::Vector &b) const;

    /** The geometric multigrid's coefficient of a level cell: 1 + chi
     * averaged over the tank cells it covers (1 outside the tank). */
    double
    level_cell_coefficient(
      const typename Triangulation<dim>::cell_iterator &cell) const;

    /** Evaluate H, B at reference point `unit_point` of a cell. */
    FieldSample
    sample_in_cell(const typename DoFHandler<dim>::active_cell_iterator &cell,
                   const Point<dim> &unit_point) const;

    /** chi of a cell (0 outside the tank). */
    double
    cell_susceptibility(
      const typename Triangulation<dim>::active_cell_iterator &cell) const;

    /** B0 of a cell (0 outside the magnets). */
    Tensor<1, dim>
    cell_remanence(
      const typename Triangulation<dim>::active_cell_iterator &cell) const;

    /** Computes H, B, M in DataOut from the gradient of psi. */
    class Postprocessor : public DataPostprocessor<dim>
    {
    public:
      explicit Postprocessor(const MagneticProblem<dim> &problem);
      void
      evaluate_scalar_field(
        const DataPostprocessorInputs::Scalar<dim> &inputs,
        std::vector<Vector<double>> &computed_quantities) const override;
      std::vector<std::string>
      get_names() const override;
      std::vector<DataComponentInterpretation::DataComponentInterpretation>
      get_data_component_interpretation() const override;
      UpdateFlags
      get_needed_update_flags() const override;

    private:
      const MagneticProblem<dim> &problem;
    };

    const MPI_Comm             mpi_communicator;
    const Triangulation<dim>  &triangulation;
    const HarvesterLayout<dim> layout;
    const TankBlock<dim>      &tank;
    /** The tank cell of each of this mesh's active cells. */
    TankCellMap<dim> tank_cells;
    /** See keep_space_of() and n_interpolated_dofs(). */
    std::vector<CellId>                         unrefined_cells;
    types::global_dof_index                     n_interpolated = 0;
    const std::vector<MagnetParameters::Magnet> magnets;
    const double                                fluid_susceptibility;
    const MagneticParameters                    parameters;
    /** chi_1 per tank cell: fluid_susceptibility for the linear law. */
    std::vector<double> tank_fluid_susceptibility;

    const FE_Q<dim>           fe;
    DoFHandler<dim>           dof_handler;
    IndexSet                  locally_owned_dofs;
    IndexSet                  locally_relevant_dofs;
    AffineConstraints<double> constraints;

    TrilinosWrappers::SparseMatrix system_matrix;
    TrilinosWrappers::MPI::Vector  system_rhs;
    /** The potential; mutable because with <Preconditioner> = condensed
     * exterior the solves update the tank's entries only and the exterior's
     * are computed when first read (make_exterior_current()). */
    mutable TrilinosWrappers::MPI::Vector solution;
    mutable TrilinosWrappers::MPI::Vector locally_relevant_solution;
    /** The matrix the AMG was built from (a snapshot, see solve()). */
    TrilinosWrappers::SparseMatrix                     preconditioner_matrix;
    std::unique_ptr<TrilinosWrappers::PreconditionAMG> preconditioner;
    /** The geometric multigrid, instead of `preconditioner`. */
    std::unique_ptr<FieldMultigrid<dim>> multigrid;
    /** The condensed exterior, instead of `preconditioner`. */
    std::unique_ptr<FieldCondensation<dim>> condensation;
    /** Whether the exterior entries of `solution` lag its tank entries
     * (condensed exterior). */
    mutable bool exterior_is_stale = false;
    /** With the condensed exterior: extend the tank's potential into the
     * exterior, if it lags (one solve with the exterior block). */
    void
    make_exterior_current() const;
    /** |b - A x| over the unconstrained rows (with the condensed exterior:
     * of the tank's part of x and its extension). */
    double
    residual_norm(const TrilinosWrappers::MPI::Vector &x,
                  const TrilinosWrappers::MPI::Vector &b) const;
    /** Scratch of the multigrid's vmult (constrained entries zeroed). */
    mutable TrilinosWrappers::MPI::Vector multigrid_scratch;
    bool                                  preconditioner_is_stale = false;
    unsigned int                          preconditioner_builds   = 0;
    /** log(residual reduction) per CG iteration in the first solve after
     * the last AMG build (NaN until known). */
    double convergence_rate_after_build =
      std::numeric_limits<double>::quiet_NaN();
    bool have_solution = false;
    /** The solution before the last solve(true), the start of the next
     * extrapolation. */
    TrilinosWrappers::MPI::Vector previous_solution;
    bool                          have_previous_solution = false;
    /** The last <Projection basis> solutions, constrained entries zero,
     * newest first: the span of a projected start. */
    std::deque<TrilinosWrappers::MPI::Vector> solution_history;
    /** The projection's A-orthonormal basis and its products with the
     * matrix (scratch of project_start()). */
    std::vector<TrilinosWrappers::MPI::Vector> projection_vectors;
    std::vector<TrilinosWrappers::MPI::Vector> projection_products;
    /**
     * Replace the solution by the Galerkin approximation of the current
     * system in the span of solution_history: the basis A-orthonormalised
     * by modified Gram-Schmidt (a vector whose remainder has fallen below
     * 1e-6 of its energy norm is dropped), then the start sum_j (q_j . b)
     * q_j, which minimises the energy norm of the error over that span.
     */
    void
    project_start();
    /** Add the solution (constrained entries zero) to solution_history. */
    void
    record_solution();

    /**
     * What flux_integrals() and compute_flux_adjoints() need of the cells of
     * one region, computed once for the fixed mesh: for each locally owned
     * cell whose centre lies inside the region, its DoFs and the integrals
     * of its shape functions' gradients over it, cell after cell. With them
     * the integral of H over a cell is a sum over its DoFs, with no
     * FEValues per step.
     */
    struct RegionIntegrals
    {
      BoundingBox<dim> region;
      bool             valid = false;
      /** The cells' DoFs, and their positions in the storage of
       * locally_relevant_solution. */
      std::vector<types::global_dof_index> dof_indices;
      std::vector<int>                     local_indices;
      /** The integral of the gradient of each of those shape functions over
       * its cell (m in 2-D). */
      std::vector<Tensor<1, dim>> gradient_integrals;
      /** Each cell's tank cell (TankBlock order), -1 outside the tank. */
      std::vector<int> tank_cell;
      /** The integral of B0 over this rank's cells of the region. */
      Tensor<1, dim> remanence;
      /** With the condensed exterior: int mu0 H over the region's exterior
       * cells is exterior_functional[d] . psi_T + exterior_constant[d] for
       * the extended potential (FieldCondensation::reduce_functional). */
      std::vector<TrilinosWrappers::MPI::Vector> exterior_functional;
      Tensor<1, dim>                             exterior_constant;
    };
    /** The RegionIntegrals of `region`, computed at the first call for it
     * (one region is kept: the coil's). */
    const RegionIntegrals &
    region_integrals(const BoundingBox<dim> &region) const;
    /** Fill `cells`' exterior_functional and exterior_constant. */
    void
    reduce_exterior_functional(RegionIntegrals &cells) const;
    mutable RegionIntegrals region_cache;

    /** Adjoint solutions of the flux functionals (compute_flux_adjoints). */
    std::vector<TrilinosWrappers::MPI::Vector> flux_adjoints;
    unsigned int                               adjoint_iterations = 0;
    /** Scratch for the field equation's residual (solve(),
     * flux_correction()), sized in setup_dofs(). */
    mutable TrilinosWrappers::MPI::Vector residual_scratch;

    /** Averaged susceptibility per tank cell, as last assembled. */
    std::vector<double> tank_susceptibility;
    /** Volume fraction per tank cell, as last assembled. */
    std::vector<double> tank_volume_fraction;
    /** ... and as the AMG was last built from, with its chi_1. */
    std::vector<double> preconditioner_volume_fraction;
    std::vector<double> preconditioner_fluid_susceptibility;

    /** FEValues of the last quadrature kelvin_force() was asked for. */
    mutable std::unique_ptr<FEValues<dim>> kelvin_fe_values;
    mutable std::unique_ptr<Postprocessor> postprocessor;
    mutable Vector<float>                  output_susceptibility;
    mutable Vector<float>                  output_material_id;
  };
} // namespace ferroslosh

#endif
