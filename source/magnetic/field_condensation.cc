// The field equation solved by condensing the fixed exterior onto the tank
// (FieldCondensation, doc/magnetics.md "Condensed direct solve").

#include <ferroslosh/core/parameters.h>
#include <ferroslosh/magnetic/field_condensation.h>

#include <deal.II/lac/dynamic_sparsity_pattern.h>
#include <deal.II/lac/full_matrix.h>
#include <deal.II/lac/sparse_direct.h>
#include <deal.II/lac/sparse_matrix.h>
#include <deal.II/lac/sparsity_pattern.h>
#include <deal.II/lac/trilinos_index_access.h>
#include <deal.II/lac/vector.h>

#include <limits>
#include <vector>

namespace ferroslosh
{
  template <int dim>
  struct FieldCondensation<dim>::Implementation
  {
    /** Global DoF -> its index in T or in E (the other is invalid). */
    std::vector<unsigned int>            tank_index, exterior_index;
    std::vector<types::global_dof_index> tank_dofs, exterior_dofs;
    /** T-indices of the boundary DoFs (on tank and exterior cells). */
    std::vector<unsigned int> boundary;

    SparsityPattern      exterior_pattern, coupling_pattern, schur_pattern;
    SparseMatrix<double> exterior_matrix, coupling_matrix, schur_matrix;
    SparseDirectUMFPACK  exterior_solver, schur_solver;
    /** A_TE A_EE^{-1} A_ET on the boundary DoFs. */
    FullMatrix<double> boundary_block;
    /** For each entry of the matrix's T rows (in Epetra's row order), its
     * entry in schur_matrix, or invalid for a column in E. */
    std::vector<std::size_t> schur_entry;
    /** The entries of schur_matrix of the boundary pairs (i, j). */
    std::vector<std::size_t> boundary_entry;
    /** schur_matrix's values in the order of its storage (the entry
     * numbers of schur_pattern). */
    std::vector<double> schur_values;

    mutable Vector<double> exterior_vector, exterior_scratch, tank_vector,
      tank_scratch;
  };



  namespace
  {
    constexpr unsigned int invalid = numbers::invalid_unsigned_int;

    /** Calls f(global row, global column, value) for every stored entry of
     * the (serial) matrix's row `row` (a local row index). */
    template <class Function>
    void
    for_each_entry(const Epetra_CrsMatrix &matrix,
                   const int               row,
                   const Function         &f)
    {
      int     n       = 0;
      double *values  = nullptr;
      int    *columns = nullptr;
      matrix.ExtractMyRowView(row, n, values, columns);
      const auto global_row = TrilinosWrappers::global_row_index(matrix, row);
      for (int k = 0; k < n; ++k)
        f(global_row,
          TrilinosWrappers::global_column_index(matrix, columns[k]),
          values[k]);
    }
  } // namespace



  template <int dim>
  FieldCondensation<dim>::FieldCondensation(
    const DoFHandler<dim>                &dof_handler,
    const TankCellMap<dim>               &tank_cells,
    const TrilinosWrappers::SparseMatrix &matrix)
    : implementation(std::make_unique<Implementation>())
  {
    auto                   &data = *implementation;
    const Epetra_CrsMatrix &a    = matrix.trilinos_matrix();
    if (a.Comm().NumProc() != 1)
      throw InputError("<Magnetics/Preconditioner> = condensed direct solves "
                       "the field on one MPI rank; this run has " +
                       std::to_string(a.Comm().NumProc()) +
                       ". Run it on one rank (a sweep or a study runs each "
                       "point on one rank), or choose algebraic multigrid.");

    // The split: DoFs of tank cells (T) and the rest (E); boundary: T DoFs
    // that exterior cells share.
    const unsigned int n_dofs = dof_handler.n_dofs();
    std::vector<bool>  on_tank(n_dofs, false), on_exterior(n_dofs, false);
    std::vector<types::global_dof_index> dofs(
      dof_handler.get_fe().n_dofs_per_cell());
    for (const auto &cell : dof_handler.active_cell_iterators())
      {
        cell->get_dof_indices(dofs);
        auto &mark = tank_cells.in_tank(cell) ? on_tank : on_exterior;
        for (const auto dof : dofs)
          mark[dof] = true;
      }
    data.tank_index.assign(n_dofs, invalid);
    data.exterior_index.assign(n_dofs, invalid);
    for (unsigned int i = 0; i < n_dofs; ++i)
      if (on_tank[i])
        {
          data.tank_index[i] = data.tank_dofs.size();
          if (on_exterior[i])
            data.boundary.push_back(data.tank_dofs.size());
          data.tank_dofs.push_back(i);
        }
      else
        {
          data.exterior_index[i] = data.exterior_dofs.size();
          data.exterior_dofs.push_back(i);
        }
    const unsigned int n_t = data.tank_dofs.size();
    const unsigned int n_e = data.exterior_dofs.size();
    const unsigned int n_b = data.boundary.size();

    // The blocks' patterns from the matrix's, S with the full boundary block.
    DynamicSparsityPattern exterior(n_e, n_e), coupling(n_t, n_e),
      schur(n_t, n_t);
    for (int row = 0; row < a.NumMyRows(); ++row)
      for_each_entry(a, row, [&](const auto i, const auto j, const double) {
        if (data.tank_index[i] != invalid)
          {
            if (data.tank_index[j] != invalid)
              schur.add(data.tank_index[i], data.tank_index[j]);
            else
              coupling.add(data.tank_index[i], data.exterior_index[j]);
          }
        else if (data.exterior_index[j] != invalid)
          exterior.add(data.exterior_index[i], data.exterior_index[j]);
      });
    for (const unsigned int i : data.boundary)
      for (const unsigned int j : data.boundary)
        schur.add(i, j);
    data.exterior_pattern.copy_from(exterior);
    data.coupling_pattern.copy_from(coupling);
    data.schur_pattern.copy_from(schur);
    data.exterior_matrix.reinit(data.exterior_pattern);
    data.coupling_matrix.reinit(data.coupling_pattern);
    data.schur_matrix.reinit(data.schur_pattern);
    // The T rows in the order refactorize() reads them.
    for (const auto dof : data.tank_dofs)
      for_each_entry(a,
                     a.LRID(static_cast<int>(dof)),
                     [&](const auto i, const auto j, const double v) {
                       if (data.tank_index[j] != invalid)
                         data.schur_entry.push_back(
                           data.schur_pattern(data.tank_index[i],
                                              data.tank_index[j]));
                       else
                         {
                           data.schur_entry.push_back(
                             std::numeric_limits<std::size_t>::max());
                           data.coupling_matrix.set(data.tank_index[i],
                                                    data.exterior_index[j],
                                                    v);
                         }
                     });
    for (const auto dof : data.exterior_dofs)
      for_each_entry(a,
                     a.LRID(static_cast<int>(dof)),
                     [&](const auto i, const auto j, const double v) {
                       if (data.exterior_index[j] != invalid)
                         data.exterior_matrix.set(data.exterior_index[i],
                                                  data.exterior_index[j],
                                                  v);
                     });
    data.exterior_solver.factorize(data.exterior_matrix);

    // A_TE A_EE^{-1} A_ET: column k from A_EE^{-1} times column boundary[k]
    // of A_ET, which is row boundary[k] of A_TE (A is symmetric).
    data.exterior_vector.reinit(n_e);
    data.exterior_scratch.reinit(n_e);
    data.tank_vector.reinit(n_t);
    data.tank_scratch.reinit(n_t);
    data.boundary_block.reinit(n_b, n_b);
    for (unsigned int k = 0; k < n_b; ++k)
      {
        data.exterior_vector = 0;
        for (auto entry = data.coupling_matrix.begin(data.boundary[k]);
             entry != data.coupling_matrix.end(data.boundary[k]);
             ++entry)
          data.exterior_vector(entry->column()) = entry->value();
        data.exterior_solver.solve(data.exterior_vector);
        data.coupling_matrix.vmult(data.tank_vector, data.exterior_vector);
        for (unsigned int i = 0; i < n_b; ++i)
          data.boundary_block(i, k) = data.tank_vector(data.boundary[i]);
      }
    for (const unsigned int i : data.boundary)
      for (const unsigned int j : data.boundary)
        data.boundary_entry.push_back(data.schur_pattern(i, j));

    refactorize(matrix);
  }



  template <int dim>
  FieldCondensation<dim>::~FieldCondensation() = default;



  template <int dim>
  void
  FieldCondensation<dim>::refactorize(
    const TrilinosWrappers::SparseMatrix &matrix)
  {
    auto                   &data = *implementation;
    const Epetra_CrsMatrix &a    = matrix.trilinos_matrix();
    data.schur_values.assign(data.schur_pattern.n_nonzero_elements(), 0.);
    std::size_t next = 0;
    for (const auto dof : data.tank_dofs)
      {
        int     n       = 0;
        double *values  = nullptr;
        int    *columns = nullptr;
        a.ExtractMyRowView(a.LRID(static_cast<int>(dof)), n, values, columns);
        for (int k = 0; k < n; ++k, ++next)
          if (data.schur_entry[next] != std::numeric_limits<std::size_t>::max())
            data.schur_values[data.schur_entry[next]] += values[k];
      }
    AssertDimension(next, data.schur_entry.size());
    const unsigned int n_b = data.boundary.size();
    for (unsigned int i = 0, e = 0; i < n_b; ++i)
      for (unsigned int j = 0; j < n_b; ++j, ++e)
        data.schur_values[data.boundary_entry[e]] -= data.boundary_block(i, j);
    // The matrix's iterator visits its entries in the order of storage.
    std::size_t k = 0;
    for (auto entry = data.schur_matrix.begin();
         entry != data.schur_matrix.end();
         ++entry, ++k)
      entry->value() = data.schur_values[k];
    data.schur_solver.factorize(data.schur_matrix);
  }



  template <int dim>
  void
  FieldCondensation<dim>::vmult(TrilinosWrappers::MPI::Vector       &dst,
                                const TrilinosWrappers::MPI::Vector &src) const
  {
    const auto   &data = *implementation;
    const double *in   = src.begin();
    for (unsigned int k = 0; k < data.exterior_dofs.size(); ++k)
      data.exterior_vector(k) = in[data.exterior_dofs[k]];
    for (unsigned int k = 0; k < data.tank_dofs.size(); ++k)
      data.tank_vector(k) = in[data.tank_dofs[k]];
    // y_E = A_EE^{-1} b_E; S u_T = b_T - A_TE y_E; u_E = y_E - A_EE^{-1}
    // A_ET u_T.
    data.exterior_solver.solve(data.exterior_vector);
    data.coupling_matrix.vmult(data.tank_scratch, data.exterior_vector);
    data.tank_vector -= data.tank_scratch;
    data.schur_solver.solve(data.tank_vector);
    data.coupling_matrix.Tvmult(data.exterior_scratch, data.tank_vector);
    data.exterior_solver.solve(data.exterior_scratch);
    data.exterior_vector -= data.exterior_scratch;
    double *out = dst.begin();
    for (unsigned int k = 0; k < data.exterior_dofs.size(); ++k)
      out[data.exterior_dofs[k]] = data.exterior_vector(k);
    for (unsigned int k = 0; k < data.tank_dofs.size(); ++k)
      out[data.tank_dofs[k]] = data.tank_vector(k);
  }



  template <int dim>
  unsigned int
  FieldCondensation<dim>::n_tank_dofs() const
  {
    return implementation->tank_dofs.size();
  }



  template <int dim>
  unsigned int
  FieldCondensation<dim>::n_boundary_dofs() const
  {
    return implementation->boundary.size();
  }



  template class FieldCondensation<2>;
  template class FieldCondensation<3>;
} // namespace ferroslosh
