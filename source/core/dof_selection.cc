#include <ferroslosh/core/dof_selection.h>

#include <deal.II/base/geometry_info.h>

#include <deal.II/lac/full_matrix.h>

#include <deal.II/dofs/dof_tools.h>

#include <deal.II/fe/fe_q.h>
#include <deal.II/fe/mapping_q1.h>

#include <algorithm>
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



  namespace
  {
    // The global DoF of local DoF `i` of the (refined) FE_Q(2) cell
    // `ancestor`: one DoF per vertex, line, quad and hex, the latter three
    // at their centres, which are vertices of the objects' first children.
    // numbers::invalid_dof_index where this rank does not see the vertex.
    template <int dim>
    types::global_dof_index
    ancestor_dof(const typename DoFHandler<dim>::cell_iterator &ancestor,
                 const FiniteElement<dim>                      &fe,
                 const unsigned int                             i)
    {
      constexpr unsigned int last_vertex =
        GeometryInfo<dim>::vertices_per_cell - 1;
      if (i < fe.get_first_line_index())
        return ancestor->vertex_dof_index(i, 0);
      if (i < fe.get_first_quad_index(0))
        {
          const auto line = ancestor->line(i - fe.get_first_line_index());
          return line->has_children() ? line->child(0)->vertex_dof_index(1, 0) :
                                        numbers::invalid_dof_index;
        }
      if constexpr (dim == 3)
        if (i < fe.get_first_hex_index())
          {
            const auto quad = ancestor->quad(i - fe.get_first_quad_index(0));
            return quad->has_children() ?
                     quad->child(0)->vertex_dof_index(3, 0) :
                     numbers::invalid_dof_index;
          }
      return ancestor->child(0)->vertex_dof_index(last_vertex, 0);
    }
  } // namespace



  template <int dim>
  types::global_dof_index
  make_ancestor_interpolation_constraints(
    const DoFHandler<dim>     &dof_handler,
    const std::vector<CellId> &coarse_cells,
    AffineConstraints<double> &constraints,
    const MPI_Comm             mpi_communicator)
  {
    const auto &fe = dof_handler.get_fe();
    AssertThrow(dynamic_cast<const FE_Q<dim> *>(&fe) != nullptr &&
                  fe.degree == 2,
                ExcNotImplemented("Only for FE_Q(2)."));
    const unsigned int n         = fe.n_dofs_per_cell();
    const auto         is_coarse = [&](const auto &cell) {
      return std::binary_search(coarse_cells.begin(),
                                coarse_cells.end(),
                                cell->id());
    };

    IndexSet active;
    DoFTools::extract_locally_active_dofs(dof_handler, active);

    using Line = std::vector<std::pair<types::global_dof_index, double>>;
    std::map<types::global_dof_index, Line> lines;
    bool                                    masters_seen = true;
    std::vector<types::global_dof_index>    dof_indices(n), masters(n);
    std::vector<unsigned int>               path;
    FullMatrix<double>                      weights(n, n), product(n, n);
    for (const auto &cell : dof_handler.active_cell_iterators())
      if (!cell->is_artificial() && !is_coarse(cell))
        {
          // The children taken from the coarse ancestor down to `cell`.
          path.clear();
          typename DoFHandler<dim>::cell_iterator ancestor = cell;
          while (!is_coarse(ancestor))
            {
              AssertThrow(ancestor->level() > 0,
                          ExcMessage("A cell has no ancestor among the "
                                     "coarse mesh's cells."));
              const auto   parent = ancestor->parent();
              unsigned int c      = 0;
              while (parent->child(c) != ancestor)
                ++c;
              path.push_back(c);
              ancestor = parent;
            }
          for (unsigned int j = 0; j < n; ++j)
            masters[j] = ancestor_dof<dim>(ancestor, fe, j);

          // The cell's DoF values of the ancestor's interpolant: the
          // prolongation matrices multiplied down the path.
          weights = IdentityMatrix(n);
          for (auto c = path.rbegin(); c != path.rend(); ++c)
            {
              fe.get_prolongation_matrix(*c).mmult(product, weights);
              weights = product;
            }
          // Lines for this rank's locally active DoFs (a ghost cell's too:
          // a DoF of an own unrefined cell may lie on the edge of a refined
          // ghost). Their masters must lie on this rank's own cells, where
          // the masters' hanging-node lines, which these chain to, are
          // known; a family of cells split over the ranks below its
          // ancestor (from two levels of refinement on) can break this.
          cell->get_dof_indices(dof_indices);
          for (unsigned int i = 0; i < n; ++i)
            {
              const auto dof = dof_indices[i];
              if (!active.is_element(dof) || constraints.is_constrained(dof) ||
                  lines.count(dof) > 0 ||
                  std::find(masters.begin(), masters.end(), dof) !=
                    masters.end())
                continue;
              Line line;
              for (unsigned int j = 0; j < n; ++j)
                if (std::abs(weights(i, j)) > 1e-12)
                  {
                    if (masters[j] == numbers::invalid_dof_index ||
                        !active.is_element(masters[j]))
                      masters_seen = false;
                    line.emplace_back(masters[j], weights(i, j));
                  }
              lines.emplace(dof, std::move(line));
            }
        }

    if (Utilities::MPI::logical_or(!masters_seen, mpi_communicator))
      return numbers::invalid_dof_index;
    types::global_dof_index n_owned = 0;
    for (const auto &[dof, line] : lines)
      {
        constraints.add_line(dof);
        constraints.add_entries(dof, line);
        if (dof_handler.locally_owned_dofs().is_element(dof))
          ++n_owned;
      }
    return Utilities::MPI::sum(n_owned, mpi_communicator);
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
  template types::global_dof_index
  make_ancestor_interpolation_constraints(const DoFHandler<2> &,
                                          const std::vector<CellId> &,
                                          AffineConstraints<double> &,
                                          const MPI_Comm);
  template types::global_dof_index
  make_ancestor_interpolation_constraints(const DoFHandler<3> &,
                                          const std::vector<CellId> &,
                                          AffineConstraints<double> &,
                                          const MPI_Comm);
} // namespace ferroslosh
