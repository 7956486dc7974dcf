#ifndef ferroslosh_core_dof_selection_h
#define ferroslosh_core_dof_selection_h

#include <deal.II/base/bounding_box.h>
#include <deal.II/base/mpi.h>

#include <deal.II/dofs/dof_handler.h>

#include <functional>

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
} // namespace ferroslosh

#endif
