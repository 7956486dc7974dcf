// The field equation solved on the tank with the fixed exterior condensed
// onto it (FieldCondensation, doc/magnetics.md "The condensed exterior").

#include <ferroslosh/core/parameters.h>
#include <ferroslosh/magnetic/field_condensation.h>

#include <deal.II/lac/dynamic_sparsity_pattern.h>
#include <deal.II/lac/full_matrix.h>
#include <deal.II/lac/solver_cg.h>
#include <deal.II/lac/sparse_matrix.h>
#include <deal.II/lac/sparsity_pattern.h>
#include <deal.II/lac/trilinos_index_access.h>
#include <deal.II/lac/vector.h>

#include <Epetra_CrsMatrix.h>
#include <algorithm>
#include <cholmod.h>
#include <limits>
#include <list>
#include <vector>

namespace ferroslosh
{
  namespace
  {
    /**
     * CHOLMOD's supernodal Cholesky factorisation of a symmetric positive
     * definite deal.II SparseMatrix (its upper triangle read row by row,
     * which is the lower triangle column by column), the ordering and
     * symbolic analysis done once for the fixed pattern. Its solves are two
     * triangular solves (no iterative refinement), with BLAS-3 for many
     * right-hand sides at once.
     */
    class SparseCholesky
    {
    public:
      SparseCholesky()
      {
        cholmod_start(&common);
        common.supernodal = CHOLMOD_SUPERNODAL;
      }

      ~SparseCholesky()
      {
        if (factor != nullptr)
          cholmod_free_factor(&factor, &common);
        if (matrix != nullptr)
          cholmod_free_sparse(&matrix, &common);
        cholmod_finish(&common);
      }

      SparseCholesky(const SparseCholesky &) = delete;
      SparseCholesky &
      operator=(const SparseCholesky &) = delete;

      /** Factorise `a` (the pattern analysed at the first call). */
      void
      factorize(const SparseMatrix<double> &a)
      {
        const auto n = a.m();
        if (matrix == nullptr)
          {
            std::size_t nnz = 0;
            for (unsigned int i = 0; i < n; ++i)
              for (auto entry = a.begin(i); entry != a.end(i); ++entry)
                if (entry->column() >= i)
                  ++nnz;
            matrix = cholmod_allocate_sparse(n,
                                             n,
                                             nnz,
                                             /*sorted=*/false,
                                             /*packed=*/true,
                                             /*stype=*/-1,
                                             CHOLMOD_REAL,
                                             &common);
            AssertThrow(matrix != nullptr,
                        ExcMessage("CHOLMOD could not allocate the matrix."));
            auto       *columns = static_cast<int *>(matrix->p);
            auto       *rows    = static_cast<int *>(matrix->i);
            std::size_t k       = 0;
            for (unsigned int i = 0; i < n; ++i)
              {
                columns[i] = static_cast<int>(k);
                for (auto entry = a.begin(i); entry != a.end(i); ++entry)
                  if (entry->column() >= i)
                    rows[k++] = static_cast<int>(entry->column());
              }
            columns[n] = static_cast<int>(k);
          }
        auto       *values = static_cast<double *>(matrix->x);
        std::size_t k      = 0;
        for (unsigned int i = 0; i < n; ++i)
          for (auto entry = a.begin(i); entry != a.end(i); ++entry)
            if (entry->column() >= i)
              values[k++] = entry->value();
        if (factor == nullptr)
          factor = cholmod_analyze(matrix, &common);
        AssertThrow(factor != nullptr && common.status == CHOLMOD_OK,
                    ExcMessage("CHOLMOD's analysis failed."));
        cholmod_factorize(matrix, factor, &common);
        AssertThrow(common.status == CHOLMOD_OK,
                    ExcMessage("CHOLMOD's factorisation failed (status " +
                               std::to_string(common.status) +
                               "): the field matrix is not positive "
                               "definite."));
      }

      /** x <- A^{-1} x for `n_columns` columns stored one after the other. */
      void
      solve(double *x, const unsigned int n_columns) const
      {
        cholmod_dense b;
        b.nrow                = factor->n;
        b.ncol                = n_columns;
        b.nzmax               = b.nrow * b.ncol;
        b.d                   = b.nrow;
        b.x                   = x;
        b.z                   = nullptr;
        b.xtype               = CHOLMOD_REAL;
        b.dtype               = CHOLMOD_DOUBLE;
        cholmod_dense *result = cholmod_solve(CHOLMOD_A, factor, &b, &common);
        AssertThrow(result != nullptr, ExcMessage("CHOLMOD's solve failed."));
        std::copy_n(static_cast<const double *>(result->x), b.nzmax, x);
        cholmod_free_dense(&result, &common);
      }

      void
      solve(Vector<double> &x) const
      {
        solve(x.begin(), 1);
      }

      /** dst = A^{-1} src: the preconditioner of CG. */
      void
      vmult(Vector<double> &dst, const Vector<double> &src) const
      {
        dst = src;
        solve(dst);
      }

    private:
      mutable cholmod_common common;
      cholmod_sparse        *matrix = nullptr;
      cholmod_factor        *factor = nullptr;
    };
  } // namespace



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
    SparseCholesky       exterior_solver, schur_solver;
    bool                 factorized = false;
    /** A_TE A_EE^{-1} A_ET on the boundary DoFs. */
    FullMatrix<double> boundary_block;
    /** For each entry of the matrix's T rows (in Epetra's row order), its
     * entry in schur_matrix, or invalid for a column in E. */
    std::vector<std::size_t> schur_entry;
    /** The entries of schur_matrix of the boundary pairs (i, j). */
    std::vector<std::size_t> boundary_entry;
    /** schur_matrix's values in the order of its storage. */
    std::vector<double> schur_values;

    /** -A_TE A_EE^{-1} b_E of the last right-hand sides, keyed by their
     * exterior part b_E (newest first), and g(b) = b_T plus it. */
    struct ReducedRhs
    {
      Vector<double> exterior_part;
      Vector<double> correction;
      Vector<double> g;
    };
    mutable std::list<ReducedRhs> reduced_rhs;

    mutable Vector<double> exterior_vector, exterior_scratch, tank_vector,
      tank_scratch, tank_solution;

    /** x_T of a full vector. */
    void
    gather_tank(const TrilinosWrappers::MPI::Vector &x,
                Vector<double>                      &x_t) const
    {
      const double *in = x.begin();
      for (unsigned int k = 0; k < tank_dofs.size(); ++k)
        x_t(k) = in[tank_dofs[k]];
    }

    /** g(b): an exterior solve only for an exterior part not seen among
     * the last few (the field's right-hand side and the adjoints'
     * functionals keep theirs for the run). */
    const Vector<double> &
    reduced(const TrilinosWrappers::MPI::Vector &b) const
    {
      const double *in = b.begin();
      for (unsigned int k = 0; k < exterior_dofs.size(); ++k)
        exterior_vector(k) = in[exterior_dofs[k]];
      auto it = std::find_if(reduced_rhs.begin(),
                             reduced_rhs.end(),
                             [&](const ReducedRhs &entry) {
                               return std::equal(exterior_vector.begin(),
                                                 exterior_vector.end(),
                                                 entry.exterior_part.begin());
                             });
      if (it != reduced_rhs.end())
        reduced_rhs.splice(reduced_rhs.begin(), reduced_rhs, it);
      else
        {
          ReducedRhs entry;
          entry.exterior_part = exterior_vector;
          entry.correction.reinit(tank_dofs.size());
          entry.g.reinit(tank_dofs.size());
          exterior_scratch = exterior_vector;
          exterior_solver.solve(exterior_scratch);
          coupling_matrix.vmult(entry.correction, exterior_scratch);
          entry.correction *= -1.;
          reduced_rhs.push_front(std::move(entry));
          if (reduced_rhs.size() > 2 * dim + 2)
            reduced_rhs.pop_back();
        }
      ReducedRhs &entry = reduced_rhs.front();
      for (unsigned int k = 0; k < tank_dofs.size(); ++k)
        entry.g(k) = in[tank_dofs[k]] + entry.correction(k);
      return entry.g;
    }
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
    const AffineConstraints<double>      &constraints,
    const TrilinosWrappers::SparseMatrix &matrix)
    : implementation(std::make_unique<Implementation>())
  {
    auto                   &data = *implementation;
    const Epetra_CrsMatrix &a    = matrix.trilinos_matrix();
    if (a.Comm().NumProc() != 1)
      throw InputError("<Magnetics/Preconditioner> = condensed exterior "
                       "solves the field on one MPI rank; this run has " +
                       std::to_string(a.Comm().NumProc()) +
                       ". Run it on one rank (a sweep or a study runs each "
                       "point on one rank), or choose algebraic multigrid.");

    // The split: DoFs of tank cells and the masters of their constraints
    // (T), the rest (E). Every change of the tank's cells then stays in the
    // T rows and columns: a fine tank cell's DoF hanging on a coarse
    // exterior cell's face is constrained to that face's DoFs, some of which
    // only the exterior cell has. Boundary: the T DoFs whose rows couple to
    // E in the matrix (those exterior cells share, and the masters of
    // exterior DoFs' constraints).
    const unsigned int                   n_dofs = dof_handler.n_dofs();
    std::vector<bool>                    on_tank(n_dofs, false);
    std::vector<types::global_dof_index> dofs(
      dof_handler.get_fe().n_dofs_per_cell());
    for (const auto &cell : dof_handler.active_cell_iterators())
      if (tank_cells.in_tank(cell))
        {
          cell->get_dof_indices(dofs);
          for (const auto dof : dofs)
            on_tank[dof] = true;
        }
    for (unsigned int i = 0; i < n_dofs; ++i)
      if (on_tank[i] && constraints.is_constrained(i))
        for (const auto &[master, weight] :
             *constraints.get_constraint_entries(i))
          on_tank[master] = true;
    std::vector<bool> couples_to_exterior(n_dofs, false);
    for (int row = 0; row < a.NumMyRows(); ++row)
      for_each_entry(a, row, [&](const auto i, const auto j, const double) {
        if (on_tank[i] && !on_tank[j])
          couples_to_exterior[i] = true;
      });
    data.tank_index.assign(n_dofs, invalid);
    data.exterior_index.assign(n_dofs, invalid);
    for (unsigned int i = 0; i < n_dofs; ++i)
      if (on_tank[i])
        {
          data.tank_index[i] = data.tank_dofs.size();
          if (couples_to_exterior[i])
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
    // The T rows in the order update() reads them.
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
    // of A_ET, which is row boundary[k] of A_TE (A is symmetric), in
    // blocks of columns solved together.
    data.exterior_vector.reinit(n_e);
    data.exterior_scratch.reinit(n_e);
    data.tank_vector.reinit(n_t);
    data.tank_scratch.reinit(n_t);
    data.tank_solution.reinit(n_t);
    data.boundary_block.reinit(n_b, n_b);
    constexpr unsigned int block = 32;
    std::vector<double>    columns(static_cast<std::size_t>(n_e) * block);
    for (unsigned int first = 0; first < n_b; first += block)
      {
        const unsigned int n_columns = std::min(block, n_b - first);
        std::fill(columns.begin(), columns.end(), 0.);
        for (unsigned int c = 0; c < n_columns; ++c)
          for (auto entry =
                 data.coupling_matrix.begin(data.boundary[first + c]);
               entry != data.coupling_matrix.end(data.boundary[first + c]);
               ++entry)
            columns[static_cast<std::size_t>(c) * n_e + entry->column()] =
              entry->value();
        data.exterior_solver.solve(columns.data(), n_columns);
        for (unsigned int c = 0; c < n_columns; ++c)
          {
            std::copy_n(columns.begin() + static_cast<std::size_t>(c) * n_e,
                        n_e,
                        data.exterior_vector.begin());
            data.coupling_matrix.vmult(data.tank_vector, data.exterior_vector);
            for (unsigned int i = 0; i < n_b; ++i)
              data.boundary_block(i, first + c) =
                data.tank_vector(data.boundary[i]);
          }
      }
    for (const unsigned int i : data.boundary)
      for (const unsigned int j : data.boundary)
        data.boundary_entry.push_back(data.schur_pattern(i, j));

    update(matrix);
  }



  template <int dim>
  FieldCondensation<dim>::~FieldCondensation() = default;



  template <int dim>
  void
  FieldCondensation<dim>::update(const TrilinosWrappers::SparseMatrix &matrix)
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
  }



  template <int dim>
  void
  FieldCondensation<dim>::refactorize()
  {
    implementation->schur_solver.factorize(implementation->schur_matrix);
    implementation->factorized = true;
  }



  template <int dim>
  double
  FieldCondensation<dim>::residual_norm(
    const TrilinosWrappers::MPI::Vector &x,
    const TrilinosWrappers::MPI::Vector &b) const
  {
    const auto &data = *implementation;
    data.gather_tank(x, data.tank_solution);
    return data.schur_matrix.residual(data.tank_scratch,
                                      data.tank_solution,
                                      data.reduced(b));
  }



  template <int dim>
  double
  FieldCondensation<dim>::residual(const TrilinosWrappers::MPI::Vector &x,
                                   const TrilinosWrappers::MPI::Vector &b,
                                   TrilinosWrappers::MPI::Vector       &r) const
  {
    const auto &data = *implementation;
    data.gather_tank(x, data.tank_solution);
    const double norm = data.schur_matrix.residual(data.tank_scratch,
                                                   data.tank_solution,
                                                   data.reduced(b));
    r                 = 0;
    double *out       = r.begin();
    for (unsigned int k = 0; k < data.tank_dofs.size(); ++k)
      out[data.tank_dofs[k]] = data.tank_scratch(k);
    return norm;
  }



  template <int dim>
  void
  FieldCondensation<dim>::solve(SolverControl                       &control,
                                TrilinosWrappers::MPI::Vector       &x,
                                const TrilinosWrappers::MPI::Vector &b) const
  {
    const auto &data = *implementation;
    Assert(data.factorized, ExcMessage("Call refactorize() first."));
    const Vector<double> &g = data.reduced(b);
    data.gather_tank(x, data.tank_solution);
    SolverCG<Vector<double>> cg(control);
    cg.solve(data.schur_matrix, data.tank_solution, g, data.schur_solver);
    double *out = x.begin();
    for (unsigned int k = 0; k < data.tank_dofs.size(); ++k)
      out[data.tank_dofs[k]] = data.tank_solution(k);
  }



  template <int dim>
  void
  FieldCondensation<dim>::extend(TrilinosWrappers::MPI::Vector       &x,
                                 const TrilinosWrappers::MPI::Vector &b) const
  {
    const auto &data = *implementation;
    data.gather_tank(x, data.tank_solution);
    data.coupling_matrix.Tvmult(data.exterior_vector, data.tank_solution);
    const double *in = b.begin();
    for (unsigned int k = 0; k < data.exterior_dofs.size(); ++k)
      data.exterior_vector(k) =
        in[data.exterior_dofs[k]] - data.exterior_vector(k);
    data.exterior_solver.solve(data.exterior_vector);
    double *out = x.begin();
    for (unsigned int k = 0; k < data.exterior_dofs.size(); ++k)
      out[data.exterior_dofs[k]] = data.exterior_vector(k);
  }



  template <int dim>
  double
  FieldCondensation<dim>::reduce_functional(
    const TrilinosWrappers::MPI::Vector &l,
    const TrilinosWrappers::MPI::Vector &b,
    TrilinosWrappers::MPI::Vector       &q) const
  {
    const auto   &data = *implementation;
    const double *in   = l.begin();
    for (unsigned int k = 0; k < data.exterior_dofs.size(); ++k)
      data.exterior_scratch(k) = in[data.exterior_dofs[k]];
    data.exterior_solver.solve(data.exterior_scratch);
    data.coupling_matrix.vmult(data.tank_vector, data.exterior_scratch);
    q.reinit(l, true);
    q           = 0;
    double *out = q.begin();
    for (unsigned int k = 0; k < data.tank_dofs.size(); ++k)
      out[data.tank_dofs[k]] = in[data.tank_dofs[k]] - data.tank_vector(k);
    const double *rhs = b.begin();
    double        c   = 0;
    for (unsigned int k = 0; k < data.exterior_dofs.size(); ++k)
      c += data.exterior_scratch(k) * rhs[data.exterior_dofs[k]];
    return c;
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
