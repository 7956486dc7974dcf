#ifndef ferroslosh_sloshing_ilu_refactorization_h
#define ferroslosh_sloshing_ilu_refactorization_h

#include <vector>

class Epetra_CrsMatrix;
class Ifpack_Preconditioner;

namespace ferroslosh
{
  /**
   * The numerical ILU(k) factorisation of an Ifpack ILU preconditioner
   * redone for new values of the same matrix, written straight into the
   * preconditioner's own factors.
   *
   * Ifpack_ILU::Compute() copies the matrix into its factors L, D, U and
   * writes every factorised row back, both through
   * Epetra_CrsMatrix::ReplaceMyValues(), which searches each column: on the
   * flow Jacobian more than half of its time. The fill pattern never
   * changes, so this class finds every position once (initialize()) and
   * then factorises with the same operations in the same order as Ifpack
   * (row-wise elimination of A = L D U with unit triangular L and U, D
   * stored inverted, U scaled by it), giving the same factors to the bit.
   * Ifpack's ApplyInverse() then solves with them as before.
   *
   * It handles Ifpack_ILU (serial) and Ifpack_AdditiveSchwarz<Ifpack_ILU>
   * without overlap (under MPI: each rank's diagonal block), with relax
   * value 0, absolute threshold 0 and relative threshold 1, the settings of
   * deal.II's PreconditionILU by default. initialize() refactorises the
   * values Ifpack has just factorised and compares: for any other
   * preconditioner or setting, or factors that differ in a bit, it restores
   * Ifpack's factors and returns false, and the caller keeps Ifpack's
   * Compute().
   */
  class IluRefactorization
  {
  public:
    /**
     * Bind to @p preconditioner, computed once by Ifpack from @p matrix,
     * whose sparsity pattern and storage stay fixed from now on (values
     * only are changed in place). Returns whether the preconditioner is one
     * this class can refactorise.
     */
    bool
    initialize(const Epetra_CrsMatrix &matrix,
               Ifpack_Preconditioner  &preconditioner);

    /** initialize() succeeded. */
    bool
    is_initialized() const;

    /**
     * Factorise the current values of the matrix into the
     * preconditioner's L, D and U, as Ifpack_ILU::Compute() would.
     */
    void
    refactorize();

  private:
    /** One row of the local factors: views into L's and U's storage. */
    struct Row
    {
      double      *lower_values  = nullptr;
      const int   *lower_columns = nullptr;
      unsigned int n_lower       = 0;
      double      *upper_values  = nullptr;
      const int   *upper_columns = nullptr;
      unsigned int n_upper       = 0;
    };

    /** The matrix's values, row by row in its storage order. */
    std::vector<const double *> matrix_rows;
    std::vector<unsigned int>   matrix_row_lengths;
    /** Where each stored matrix entry goes in L, D or U (flattened over
     * the rows in storage order; nullptr for the off-rank columns an
     * additive Schwarz preconditioner drops). */
    std::vector<double *> targets;
    std::vector<Row>      rows;
    /** D, the inverted pivots, of the factorisation. */
    double             *diagonal = nullptr;
    std::vector<double> row_buffer;
    std::vector<int>    column_position;
    bool                initialized = false;
  };
} // namespace ferroslosh

#endif
