#include <ferroslosh/core/dof_selection.h>

#include <deal.II/fe/mapping_q1.h>

#include <array>
#include <cmath>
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
    // The support points of this rank's cells' DoFs: cells of an hp
    // collection with FE_Nothing (no DoFs) are skipped.
    std::map<types::global_dof_index, Point<dim>> support_points;
    const MappingQ1<dim>                          mapping;
    std::vector<types::global_dof_index>          dof_indices;
    for (const auto &cell : dof_handler.active_cell_iterators())
      if (cell->is_locally_owned() && cell->get_fe().n_dofs_per_cell() > 0)
        {
          const auto &unit_points = cell->get_fe().get_unit_support_points();
          dof_indices.resize(cell->get_fe().n_dofs_per_cell());
          cell->get_dof_indices(dof_indices);
          for (unsigned int i = 0; i < dof_indices.size(); ++i)
            support_points.emplace(
              dof_indices[i],
              mapping.transform_unit_to_real_cell(cell, unit_points[i]));
        }
    const IndexSet owned  = dof_handler.locally_owned_dofs();
    const double   top    = box.upper_bound(1);
    Point<dim>     target = box.center();
    target[1]             = top;
    // (distance, x, index) of the best candidate, then the best over ranks;
    // distances equal to round-off are a tie, which the smaller x wins.
    const double tie    = 1e-12 * box.side_length(0);
    const auto   closer = [tie](const double                 distance,
                              const double                 x,
                              const std::array<double, 3> &best) {
      return distance < best[0] - tie ||
             (std::abs(distance - best[0]) <= tie && x < best[1]);
    };
    std::array<double, 3> best = {{std::numeric_limits<double>::max(),
                                   std::numeric_limits<double>::max(),
                                   -1.}};
    for (const auto &[index, point] : support_points)
      if (owned.is_element(index) && eligible(index) &&
          std::abs(point[1] - top) < 1e-9 * box.side_length(1))
        {
          const double distance = point.distance(target);
          if (closer(distance, point[0], best))
            best = {{distance, point[0], double(index)}};
        }
    for (const auto &c : Utilities::MPI::all_gather(mpi_communicator, best))
      if (closer(c[0], c[1], best))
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
