#ifndef ferroslosh_magnetic_field_condensation_h
#define ferroslosh_magnetic_field_condensation_h

#include <ferroslosh/core/harvester_mesh.h>

#include <deal.II/lac/trilinos_sparse_matrix.h>
#include <deal.II/lac/trilinos_vector.h>

#include <deal.II/dofs/dof_handler.h>

#include <memory>

namespace ferroslosh
{
  using namespace dealii;

  /**
   * The field equation (2.26) solved exactly by condensing the exterior
   * (<Magnetics/Preconditioner> = condensed direct, one MPI rank): the DoFs
   * split into those of the tank's cells, T, and the rest, E. Only the tank's
   * coefficient 1 + chi_bar changes as the fluid moves, so the exterior
   * block A_EE (air, magnets, the far field) and the coupling A_TE (nonzero
   * on the rows of the tank's boundary DoFs only) stay fixed. A_EE is
   * factorised once, and its Schur complement on the tank,
   * \f$S = A_{TT} - A_{TE} A_{EE}^{-1} A_{ET}\f$, differs from A_TT in the
   * dense block of the boundary DoFs only, computed once by one solve with
   * A_EE per boundary DoF. After every change of the matrix, refactorize()
   * factorises S (the tank's DoFs and that block); vmult() then applies
   * \f$A^{-1}\f$ by block elimination: two solves with A_EE and one with S.
   * As CG's preconditioner it makes every solve converge in one iteration.
   *
   * The matrix must be the field's system matrix on one MPI rank, with the
   * same sparsity pattern at every call.
   */
  template <int dim>
  class FieldCondensation
  {
  public:
    /** Split the DoFs by `tank_cells`, factorise the exterior block of
     * `matrix` and compute its Schur complement on the tank's boundary. */
    FieldCondensation(const DoFHandler<dim>                &dof_handler,
                      const TankCellMap<dim>               &tank_cells,
                      const TrilinosWrappers::SparseMatrix &matrix);
    ~FieldCondensation();

    /** Factorise S from the tank block of `matrix` (the current one). */
    void
    refactorize(const TrilinosWrappers::SparseMatrix &matrix);

    /** dst = A^{-1} src for the matrix of the last refactorize(). */
    void
    vmult(TrilinosWrappers::MPI::Vector       &dst,
          const TrilinosWrappers::MPI::Vector &src) const;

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
