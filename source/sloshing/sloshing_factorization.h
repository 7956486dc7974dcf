// SloshingProblem's linear solvers (<Flow/Linear solver>): the sparse direct
// factorisation of the flow Jacobian (Amesos KLU or MUMPS) and the ILU(k)
// of gmres, with the bookkeeping of when they are refreshed. Private to
// source/sloshing: sloshing_problem.cc needs the complete type for the
// class's constructor and destructor, sloshing_linear_solver.cc for the
// solves.
#ifndef ferroslosh_sloshing_factorization_h
#define ferroslosh_sloshing_factorization_h

#include <ferroslosh/sloshing/ilu_refactorization.h>
#include <ferroslosh/sloshing/sloshing_problem.h>

#include <deal.II/lac/trilinos_precondition.h>
#include <deal.II/lac/trilinos_sparse_matrix.h>
#include <deal.II/lac/trilinos_vector.h>

#include <Amesos.h>
#include <Amesos_BaseSolver.h>
#include <Epetra_LinearProblem.h>
#include <Ifpack_Preconditioner.h>
#include <memory>
#include <string>

namespace ferroslosh
{
  using namespace dealii;

  template <int dim>
  struct SloshingProblem<dim>::Factorization
  {
    /** @p package: <Flow/Direct solver>. UMFPACK on a
     * serial copy was tried too: with Debian's reference BLAS it factorises
     * 7x slower than KLU at 24 000 DoFs. deal.II's SolverDirect is not
     * used: it analyses the pattern anew at every factorisation, and with
     * Amesos_Mumps (Debian's Trilinos 13.2) it crashes in its first
     * initialize(). */
    explicit Factorization(const SloshingParameters::DirectSolver package)
      : package(package == SloshingParameters::DirectSolver::mumps ?
                  "Amesos_Mumps" :
                  "Amesos_Klu")
    {
    }

    /** Krylov iterations of the last solve with it. */
    unsigned int last_iterations = 0;
    bool         valid           = false;
    /** A copy of the factorised Jacobian (the system matrix is
     * reassembled in place): the operator of the Amesos solver. */
    TrilinosWrappers::SparseMatrix        matrix;
    std::string                           package;
    std::unique_ptr<Epetra_LinearProblem> problem;
    std::unique_ptr<Amesos_BaseSolver>    direct;
    /** The ILU(k) of the gmres solver. Its fill pattern depends only on
     * the sparsity pattern, which never changes: it is built once and
     * only the numerical factorisation is redone for each correction. */
    TrilinosWrappers::PreconditionILU ilu;
    bool                              ilu_pattern_valid = false;
    /** The refactorisation of `ilu` in place (the same factors as
     * Ifpack's Compute(), without its searches for every column). */
    IluRefactorization ilu_values;
    /** Corrections solved with the current ILU factors, and the GMRES
     * iterations of the first of them (Flow/Preconditioner refresh). */
    unsigned int ilu_uses = 0, ilu_first_iterations = 0;
    bool         ilu_stale = false;

    /** Count a solve with the current factors; it marks them stale once
     * it needed more than twice the iterations of the first one. */
    void
    record_ilu_use(const unsigned int iterations)
    {
      if (ilu_uses == 0)
        ilu_first_iterations = iterations;
      else if (iterations > 2 * ilu_first_iterations)
        ilu_stale = true;
      ++ilu_uses;
    }

    /** The ILU(k) of the current values of @p jacobian (the same matrix
     * object at every call). */
    void
    refactorize_ilu(const TrilinosWrappers::SparseMatrix &jacobian,
                    const unsigned int                    fill_level)
    {
      ilu_uses  = 0;
      ilu_stale = false;
      if (!ilu_pattern_valid)
        {
          ilu.initialize(jacobian,
                         TrilinosWrappers::PreconditionILU::AdditionalData(
                           fill_level));
          ilu_pattern_valid = true;
          ilu_values.initialize(jacobian.trilinos_matrix(),
                                dynamic_cast<Ifpack_Preconditioner &>(
                                  ilu.trilinos_operator()));
          return;
        }
      if (ilu_values.is_initialized())
        {
          ilu_values.refactorize();
          return;
        }
      auto &ifpack =
        dynamic_cast<Ifpack_Preconditioner &>(ilu.trilinos_operator());
      AssertThrow(ifpack.Compute() == 0,
                  ExcMessage("The ILU factorisation of the flow Jacobian "
                             "failed."));
    }

    /** Factorise the values of @p jacobian; the first call also analyses
     * its sparsity pattern, which the later ones share. */
    void
    factorize(const TrilinosWrappers::SparseMatrix &jacobian)
    {
      matrix.copy_from(jacobian);
      if (!direct)
        {
          problem = std::make_unique<Epetra_LinearProblem>();
          problem->SetOperator(
            const_cast<Epetra_CrsMatrix *>(&matrix.trilinos_matrix()));
          Amesos factory;
          direct.reset(factory.Create(package.c_str(), *problem));
          AssertThrow(direct != nullptr,
                      ExcMessage("This Trilinos has no " + package + "."));
          AssertThrow(direct->SymbolicFactorization() == 0,
                      ExcMessage(package + ": the symbolic factorisation "
                                           "of the flow Jacobian failed."));
        }
      // copy_from() of the same pattern copies the values in place.
      AssertThrow(problem->GetMatrix() == &matrix.trilinos_matrix(),
                  ExcInternalError());
      valid     = false;
      int error = direct->NumericFactorization();
      // The analysis of the first Jacobian may not suit a later one (MUMPS
      // sizes its workspace from it): analysed anew once.
      if (error != 0 && direct->SymbolicFactorization() == 0)
        error = direct->NumericFactorization();
      AssertThrow(error == 0,
                  ExcMessage(package +
                             ": the factorisation of the flow "
                             "Jacobian failed (error " +
                             std::to_string(error) + ")."));
      valid = true;
    }

    /** dst = A^-1 src with the factors (also the preconditioner of the
     * lagged solver). */
    void
    vmult(TrilinosWrappers::MPI::Vector       &dst,
          const TrilinosWrappers::MPI::Vector &src) const
    {
      problem->SetLHS(&dst.trilinos_vector());
      problem->SetRHS(const_cast<Epetra_MultiVector *>(&src.trilinos_vector()));
      AssertThrow(direct->Solve() == 0,
                  ExcMessage(package + ": the direct solve failed."));
    }
  };
} // namespace ferroslosh

#endif
