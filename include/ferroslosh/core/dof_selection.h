#ifndef ferroslosh_core_dof_selection_h
#define ferroslosh_core_dof_selection_h

#include <deal.II/base/bounding_box.h>
#include <deal.II/base/mpi.h>

#include <deal.II/lac/affine_constraints.h>

#include <deal.II/grid/cell_id.h>

#include <deal.II/dofs/dof_handler.h>

#include <functional>
#include <vector>

namespace ferroslosh
{
  using namespace dealii;

  /**
   * The DoF whose support point lies on the top face of `box` (y = its
   * upper bound) nearest to the face's centre, among the DoFs `eligible`
   * accepts; ties go to the smaller x. Chosen from coordinates, so every
   * partition returns the same DoF. Pins the potential (2.11) and the
   * pressure (2.24).
   */
  template <int dim>
  types::global_dof_index
  top_centre_dof(const DoFHandler<dim>  &dof_handler,
                 const BoundingBox<dim> &box,
                 const std::function<bool(types::global_dof_index)> &eligible,
                 const MPI_Comm mpi_communicator);

  /**
   * Make the FE_Q(2) space of `dof_handler` that of a coarser mesh whose
   * active cells were `coarse_cells` (sorted): every DoF of an active cell
   * not in that list is constrained to the interpolant of its ancestor in
   * it (the product of the element's prolongation matrices down the
   * refinement path), so that the finer cells add no freedom. The masters
   * are the DoFs at the ancestor's nine (2-D) or 27 (3-D) support points,
   * which are vertices of its descendants. DoFs that `constraints`
   * constrains already (hanging nodes) keep their lines; the lines added
   * here are consistent with them.
   *
   * Returns the number of DoFs constrained over all ranks. The lines are
   * made on each rank's own cells, whose masters must lie on its own cells
   * too (where their hanging-node lines are known). If that fails on some
   * rank (a family of cells split over ranks below its ancestor, possible
   * from two levels of refinement on), nothing is added on any rank and the
   * return value is numbers::invalid_dof_index.
   */
  template <int dim>
  types::global_dof_index
  make_ancestor_interpolation_constraints(
    const DoFHandler<dim>     &dof_handler,
    const std::vector<CellId> &coarse_cells,
    AffineConstraints<double> &constraints,
    const MPI_Comm             mpi_communicator);
} // namespace ferroslosh

#endif
