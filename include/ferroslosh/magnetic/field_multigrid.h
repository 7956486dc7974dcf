#ifndef ferroslosh_magnetic_field_multigrid_h
#define ferroslosh_magnetic_field_multigrid_h

#include <ferroslosh/magnetic/magnetic_parameters.h>

#include <deal.II/base/mpi.h>
#include <deal.II/base/point.h>

#include <deal.II/lac/trilinos_vector.h>

#include <deal.II/grid/tria.h>

#include <deal.II/distributed/tria.h>

#include <deal.II/dofs/dof_handler.h>

#include <functional>
#include <memory>

namespace ferroslosh
{
  using namespace dealii;

  /**
   * A geometric multigrid preconditioner for the field equation (2.26),
   * \f$-\nabla\cdot(1+\bar\chi)\nabla\psi\f$, on the refinement levels of
   * the harvester mesh (local smoothing, as in step-50): matrix-free Q2
   * level operators in single precision with a cell-wise coefficient,
   * Chebyshev smoothing around the point Jacobi diagonal, and a Chebyshev
   * solve on the coarse grid, where psi is pinned at the level DoF nearest
   * to Eq. (2.11)'s point. The coefficient of a level cell is the mean of
   * 1 + chi over the active cells it covers (set_coefficient()): the
   * operators are cheap to refresh when the fluid moves, no matrix is
   * built.
   *
   * The DoFHandler must have its level DoFs (DoFHandler::distribute_mg_dofs()
   * on a Triangulation with the multigrid hierarchy). Its vectors are those
   * of the Trilinos system: vmult() copies in and out.
   */
  template <int dim>
  class FieldMultigrid
  {
  public:
    /**
     * `smoother_degree`: the degree of the level Chebyshev smoothers, in
     * [1, 10]; `pinned_point`: where psi = 0 (Eq. 2.11).
     */
    FieldMultigrid(const DoFHandler<dim> &dof_handler,
                   const Point<dim>      &pinned_point,
                   const unsigned int     smoother_degree,
                   const MPI_Comm         mpi_communicator);
    ~FieldMultigrid();

    /**
     * Set the coefficient of every level cell to `coefficient(cell)` (a
     * level cell, active or not; 1 + chi averaged over what it covers) and
     * refresh diagonals and smoothers.
     */
    void
    set_coefficient(
      const std::function<double(
        const typename Triangulation<dim>::cell_iterator &)> &coefficient);

    /** One V-cycle: dst = P^{-1} src. */
    void
    vmult(TrilinosWrappers::MPI::Vector       &dst,
          const TrilinosWrappers::MPI::Vector &src) const;

    /** The number of levels and the level-0 DoFs (for reports). */
    unsigned int
    n_levels() const;
    types::global_dof_index
    n_coarse_dofs() const;

  private:
    struct Implementation;
    std::unique_ptr<Implementation> implementation;
  };

  /** The settings of a parallel::distributed::Triangulation for the field's
   * <Magnetics/Preconditioner>: the geometric multigrid needs the level
   * hierarchy on every rank. */
  template <int dim>
  inline typename parallel::distributed::Triangulation<dim>::Settings
  multigrid_settings(const MagneticParameters &parameters)
  {
    return parameters.preconditioner ==
               MagneticParameters::Preconditioner::geometric_multigrid ?
             parallel::distributed::Triangulation<
               dim>::construct_multigrid_hierarchy :
             parallel::distributed::Triangulation<dim>::default_setting;
  }
} // namespace ferroslosh

#endif
