#include <ferroslosh/core/dof_selection.h>

#include <deal.II/dofs/dof_tools.h>

#include <deal.II/fe/mapping_q1.h>

#include <array>
#include <limits>
#include <map>

namespace ferroslosh
{
  template <int dim>
  types::global_dof_index
  top_centre_dof(const DoFHandler<dim>  &dof_handler,
                 const BoundingBox<dim> &box,
                 const std::function<bool(types::global_dof_index)> &eligible,
                 const MPI_Comm mpi_communicator)
  {
    std::map<types::global_dof_index, Point<dim>> support_points;
    DoFTools::map_dofs_to_support_points(MappingQ1<dim>(),
                                         dof_handler,
                                         support_points);
    const IndexSet owned  = dof_handler.locally_owned_dofs();
    const double   top    = box.upper_bound(1);
    Point<dim>     target = box.center();
    target[1]             = top;
    // (distance, x, index) of the best candidate, then the best over ranks.
    std::array<double, 3> best = {{std::numeric_limits<double>::max(),
                                   std::numeric_limits<double>::max(),
                                   -1.}};
    for (const auto &[index, point] : support_points)
      if (owned.is_element(index) && eligible(index) &&
          std::abs(point[1] - top) < 1e-9 * box.side_length(1))
        {
          const double distance = point.distance(target);
          if (distance < best[0] || (distance == best[0] && point[0] < best[1]))
            best = {{distance, point[0], double(index)}};
        }
    for (const auto &c : Utilities::MPI::all_gather(mpi_communicator, best))
      if (c[0] < best[0] || (c[0] == best[0] && c[1] < best[1]))
        best = c;
    AssertThrow(best[2] >= 0,
                ExcMessage("No degree of freedom on the top boundary to pin."));
    return static_cast<types::global_dof_index>(best[2]);
  }



  template types::global_dof_index
  top_centre_dof(const DoFHandler<2> &,
                 const BoundingBox<2> &,
                 const std::function<bool(types::global_dof_index)> &,
                 const MPI_Comm);
  template types::global_dof_index
  top_centre_dof(const DoFHandler<3> &,
                 const BoundingBox<3> &,
                 const std::function<bool(types::global_dof_index)> &,
                 const MPI_Comm);
} // namespace ferroslosh
