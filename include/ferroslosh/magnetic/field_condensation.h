#ifndef ferroslosh_magnetic_field_condensation_h
#define ferroslosh_magnetic_field_condensation_h

#include <ferroslosh/core/harvester_mesh.h>

#include <deal.II/lac/affine_constraints.h>
#include <deal.II/lac/solver_control.h>
#include <deal.II/lac/trilinos_sparse_matrix.h>
#include <deal.II/lac/trilinos_vector.h>

#include <deal.II/dofs/dof_handler.h>

#include <memory>

namespace ferroslosh
{
  using namespace dealii;

  /**
   * The field equation (2.26) solved on the tank alone, the fixed exterior
   * condensed onto it (<Magnetics/Preconditioner> = condensed exterior, one
   * MPI rank). The DoFs split into those of the tank's cells, T, and the
   * rest, E. Only the tank's coefficient 1 + chi_bar changes as the fluid
   * moves, so the exterior block A_EE (air, magnets, the far field) and the
   * coupling A_TE (nonzero in the rows of the tank's boundary DoFs only)
   * stay fixed. A_EE is factorised once, and the Schur complement
   * \f[
   *   S = A_{TT} - A_{TE} A_{EE}^{-1} A_{ET}
   * \f]
   * differs from A_TT in the dense block of the boundary DoFs only, computed
   * once by one solve with A_EE per boundary DoF. For a right-hand side b,
   * the tank's part of A^{-1} b solves S x_T = g(b) = b_T - A_TE A_EE^{-1}
   * b_E, and the exterior's follows as x_E = A_EE^{-1} (b_E - A_ET x_T)
   * (extend()), needed only for output, probes and checkpoints. A step of a
   * moving fluid therefore costs CG on S, preconditioned by a factorisation
   * of S at an earlier fluid (refactorize()), with no exterior solve: g(b)
   * is kept for the last few right-hand sides, whose exterior parts do not
   * change. The residual of the extended x in the full system is g(b) - S
   * x_T in the tank's rows and zero in the exterior's, so the solver's
   * tolerances keep their meaning.
   *
   * Vectors are the full system's (serial); constrained DoFs carry the
   * identity rows of the assembled matrix and stay zero in the solves.
   */
  template <int dim>
  class FieldCondensation
  {
  public:
    /** Split the DoFs by `tank_cells` (and the masters of the tank's DoFs
     * in `constraints`), factorise the exterior block of `matrix` and
     * compute its Schur complement on the tank's boundary. Throws an
     * InputError on more than one MPI rank. */
    FieldCondensation(const DoFHandler<dim>                &dof_handler,
                      const TankCellMap<dim>               &tank_cells,
                      const AffineConstraints<double>      &constraints,
                      const TrilinosWrappers::SparseMatrix &matrix);
    ~FieldCondensation();

    /** Copy S's tank block from `matrix` (the current one; its exterior
     * block must be the one of construction). */
    void
    update(const TrilinosWrappers::SparseMatrix &matrix);

    /** Factorise the current S: the preconditioner of solve(). */
    void
    refactorize();

    /** |g(b) - S x_T|: the residual norm of the full system for x's tank
     * entries and their extension. */
    double
    residual_norm(const TrilinosWrappers::MPI::Vector &x,
                  const TrilinosWrappers::MPI::Vector &b) const;

    /** r = g(b) - S x_T in the tank's entries, 0 in the exterior's: the
     * full system's residual of x's tank entries and their extension.
     * Returns its norm. */
    double
    residual(const TrilinosWrappers::MPI::Vector &x,
             const TrilinosWrappers::MPI::Vector &b,
             TrilinosWrappers::MPI::Vector       &r) const;

    /** CG on S x_T = g(b) from x's tank entries, to `control`'s tolerance;
     * x's exterior entries are left as they were. Throws
     * SolverControl::NoConvergence. */
    void
    solve(SolverControl                       &control,
          TrilinosWrappers::MPI::Vector       &x,
          const TrilinosWrappers::MPI::Vector &b) const;

    /** x_E = A_EE^{-1} (b_E - A_ET x_T). */
    void
    extend(TrilinosWrappers::MPI::Vector       &x,
           const TrilinosWrappers::MPI::Vector &b) const;

    /**
     * For a functional l and right-hand side b, the vector q (tank entries
     * only) and number c with l . x = q . x_T + c for every x whose exterior
     * is its extension: q = l_T - A_TE A_EE^{-1} l_E, c = (A_EE^{-1} l_E) .
     * b_E.
     */
    double
    reduce_functional(const TrilinosWrappers::MPI::Vector &l,
                      const TrilinosWrappers::MPI::Vector &b,
                      TrilinosWrappers::MPI::Vector       &q) const;

    /** The DoFs of the tank's cells, and those on its boundary. */
    unsigned int
    n_tank_dofs() const;
    unsigned int
    n_boundary_dofs() const;

  private:
    struct Implementation;
    std::unique_ptr<Implementation> implementation;
  };
} // namespace ferroslosh

#endif
