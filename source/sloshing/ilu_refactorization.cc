#include <ferroslosh/sloshing/ilu_refactorization.h>

#include <Epetra_ConfigDefs.h>
#include <Epetra_CrsMatrix.h>
#include <Epetra_Vector.h>
#include <Ifpack_AdditiveSchwarz.h>
#include <Ifpack_ILU.h>
#include <algorithm>
#include <cmath>

namespace ferroslosh
{
  namespace
  {
    /** The position of @p column among the @p n entries at @p columns, or
     * -1. */
    int
    position_of(const int *columns, const unsigned int n, const int column)
    {
      const int *const found = std::find(columns, columns + n, column);
      return found == columns + n ? -1 : static_cast<int>(found - columns);
    }
  } // namespace



  bool
  IluRefactorization::initialize(const Epetra_CrsMatrix &matrix,
                                 Ifpack_Preconditioner  &preconditioner)
  {
    *this = IluRefactorization();

    const Ifpack_ILU *ilu = dynamic_cast<const Ifpack_ILU *>(&preconditioner);
    if (ilu == nullptr)
      {
        const auto *schwarz =
          dynamic_cast<const Ifpack_AdditiveSchwarz<Ifpack_ILU> *>(
            &preconditioner);
        if (schwarz == nullptr || schwarz->IsOverlapping())
          return false;
        ilu = schwarz->Inverse();
      }
    if (ilu == nullptr || !ilu->IsComputed())
      return false;

    const Epetra_CrsMatrix &lower = ilu->L(), &upper = ilu->U();
    const int               n_rows = matrix.NumMyRows();
    if (lower.NumMyRows() != n_rows || upper.NumMyRows() != n_rows ||
        ilu->D().MyLength() != n_rows)
      return false;

    // The views of L's and U's rows, and the largest column index in them
    // (the size of the column flags).
    rows.resize(n_rows);
    int n_columns = n_rows;
    for (int i = 0; i < n_rows; ++i)
      {
        int     n       = 0;
        double *values  = nullptr;
        int    *columns = nullptr;
        if (lower.ExtractMyRowView(i, n, values, columns) != 0)
          return false;
        rows[i].lower_values  = values;
        rows[i].lower_columns = columns;
        rows[i].n_lower       = n;
        for (int k = 0; k < n; ++k)
          n_columns = std::max(n_columns, columns[k] + 1);
        if (upper.ExtractMyRowView(i, n, values, columns) != 0)
          return false;
        rows[i].upper_values  = values;
        rows[i].upper_columns = columns;
        rows[i].n_upper       = n;
        for (int k = 0; k < n; ++k)
          n_columns = std::max(n_columns, columns[k] + 1);
      }
    diagonal = const_cast<Epetra_Vector &>(ilu->D()).Values();

    // Where each matrix entry goes: as Ifpack's copy into the factors, by
    // its local column k (the diagonal, L for k < i, U for i < k < the
    // number of rows, dropped beyond).
    matrix_rows.resize(n_rows);
    matrix_row_lengths.resize(n_rows);
    for (int i = 0; i < n_rows; ++i)
      {
        int     n       = 0;
        double *values  = nullptr;
        int    *columns = nullptr;
        if (matrix.ExtractMyRowView(i, n, values, columns) != 0)
          return false;
        matrix_rows[i]        = values;
        matrix_row_lengths[i] = n;
        for (int e = 0; e < n; ++e)
          {
            const int k      = columns[e];
            double   *target = nullptr;
            if (k == i)
              target = diagonal + i;
            else if (k < i)
              {
                const int p =
                  position_of(rows[i].lower_columns, rows[i].n_lower, k);
                if (p < 0)
                  return false;
                target = rows[i].lower_values + p;
              }
            else if (k < n_rows)
              {
                const int p =
                  position_of(rows[i].upper_columns, rows[i].n_upper, k);
                if (p < 0)
                  return false;
                target = rows[i].upper_values + p;
              }
            targets.push_back(target);
          }
      }

    unsigned int longest = 0;
    for (const Row &row : rows)
      longest = std::max(longest, row.n_lower + row.n_upper + 1);
    row_buffer.resize(longest);
    column_position.assign(n_columns, -1);

    // Check against Ifpack's factors of the same values, which the
    // preconditioner holds now: a setting this class does not follow
    // (a relax value, a threshold) shows here, and the factors are then
    // left as Ifpack made them.
    std::vector<double> ifpack_factors;
    const auto          for_all_factors = [&](const auto &action) {
      for (int i = 0; i < n_rows; ++i)
        {
          for (unsigned int k = 0; k < rows[i].n_lower; ++k)
            action(rows[i].lower_values[k]);
          action(diagonal[i]);
          for (unsigned int k = 0; k < rows[i].n_upper; ++k)
            action(rows[i].upper_values[k]);
        }
    };
    for_all_factors(
      [&](const double value) { ifpack_factors.push_back(value); });
    initialized = true;
    refactorize();
    std::size_t index     = 0;
    bool        identical = true;
    for_all_factors([&](const double value) {
      identical = identical && value == ifpack_factors[index];
      ++index;
    });
    if (!identical)
      {
        index = 0;
        for_all_factors(
          [&](double &value) { value = ifpack_factors[index++]; });
        *this = IluRefactorization();
      }
    return identical;
  }



  bool
  IluRefactorization::is_initialized() const
  {
    return initialized;
  }



  void
  IluRefactorization::refactorize()
  {
    // The copy of the matrix into the factors (Ifpack_ILU::ComputeSetup()):
    // the fill entries and a missing pivot are zero.
    const int n_rows = static_cast<int>(rows.size());
    for (int i = 0; i < n_rows; ++i)
      {
        std::fill(rows[i].lower_values,
                  rows[i].lower_values + rows[i].n_lower,
                  0.);
        std::fill(rows[i].upper_values,
                  rows[i].upper_values + rows[i].n_upper,
                  0.);
        diagonal[i] = 0.;
      }
    std::size_t entry = 0;
    for (int i = 0; i < n_rows; ++i)
      {
        const double *const values = matrix_rows[i];
        for (unsigned int e = 0; e < matrix_row_lengths[i]; ++e, ++entry)
          if (targets[entry] != nullptr)
            *targets[entry] = values[e];
      }

    // Row-wise elimination, in Ifpack_ILU::Compute()'s order: row i's
    // entries (L part, pivot, U part) in a buffer, each L entry l_ij in
    // turn (ascending storage order) scaled by the inverted pivot of row j
    // and, unscaled, times row j of U (already scaled) subtracted from
    // the entries of row i's pattern; then the pivot inverted and U's row
    // scaled by it.
    const double largest_pivot = 1. / Epetra_MinDouble;
    for (int i = 0; i < n_rows; ++i)
      {
        const Row         &row     = rows[i];
        const unsigned int n_lower = row.n_lower;
        double *const      buffer  = row_buffer.data();
        for (unsigned int k = 0; k < n_lower; ++k)
          {
            buffer[k]                             = row.lower_values[k];
            column_position[row.lower_columns[k]] = k;
          }
        buffer[n_lower]    = diagonal[i];
        column_position[i] = n_lower;
        for (unsigned int k = 0; k < row.n_upper; ++k)
          {
            buffer[n_lower + 1 + k]               = row.upper_values[k];
            column_position[row.upper_columns[k]] = n_lower + 1 + k;
          }

        for (unsigned int jj = 0; jj < n_lower; ++jj)
          {
            const int    j          = row.lower_columns[jj];
            const double multiplier = buffer[jj];
            buffer[jj] *= diagonal[j];
            const Row &above = rows[j];
            for (unsigned int k = 0; k < above.n_upper; ++k)
              {
                const int position = column_position[above.upper_columns[k]];
                if (position > -1)
                  buffer[position] -= multiplier * above.upper_values[k];
              }
          }

        std::copy(buffer, buffer + n_lower, row.lower_values);
        double pivot = buffer[n_lower];
        if (std::fabs(pivot) > largest_pivot)
          pivot = pivot < 0 ? -Epetra_MinDouble : Epetra_MinDouble;
        else
          pivot = 1. / pivot;
        diagonal[i] = pivot;
        for (unsigned int k = 0; k < row.n_upper; ++k)
          row.upper_values[k] = buffer[n_lower + 1 + k] * pivot;

        for (unsigned int k = 0; k < n_lower; ++k)
          column_position[row.lower_columns[k]] = -1;
        column_position[i] = -1;
        for (unsigned int k = 0; k < row.n_upper; ++k)
          column_position[row.upper_columns[k]] = -1;
      }
  }
} // namespace ferroslosh
