// MagneticProblem's Kelvin force on the tank cells, its total, per-cell
// forces, potentials and field moments (the rest of the class in
// magnetic_problem.cc, the coil flux in magnetic_flux.cc).

#include <ferroslosh/magnetic/magnetic_problem.h>

#include <deal.II/base/quadrature_lib.h>

#include <deal.II/fe/fe_values.h>

#include <memory>
#include <vector>

namespace ferroslosh
{
  template <int dim>
  void
  MagneticProblem<dim>::kelvin_force(
    const typename Triangulation<dim>::active_cell_iterator &tria_cell,
    const Quadrature<dim>                                   &quadrature,
    std::vector<Tensor<1, dim>>                             &force) const
  {
    force.assign(quadrature.size(), Tensor<1, dim>());
    if (tria_cell->material_id() != MaterialId::tank)
      return;
    const unsigned int index = tank_cells(tria_cell);
    const double       f     = tank_volume_fraction[index];
    if (f <= 0 || fluid_susceptibility == 0)
      return;
    // f mu0 (M1.grad)H1 with M1 = (chi_bar/f) H_bar, H1 = M1/chi1 (with a
    // nonlinear law, chi1 of the cell is held fixed over it).
    const double factor = FluidMagnetization{f,
                                             tank_susceptibility[index],
                                             tank_fluid_susceptibility[index]}
                            .kelvin_factor();

    const typename DoFHandler<dim>::active_cell_iterator cell(
      &triangulation,
      tria_cell->level(),
      tria_cell->index(),
      &dof_handler);
    // The flow solver calls this for every tank cell and step: keep the
    // FEValues for the quadrature it uses instead of building one per call.
    if (!kelvin_fe_values || kelvin_fe_values->get_quadrature().get_points() !=
                               quadrature.get_points())
      kelvin_fe_values =
        std::make_unique<FEValues<dim>>(fe,
                                        quadrature,
                                        update_gradients | update_hessians);
    FEValues<dim> &fe_values = *kelvin_fe_values;
    fe_values.reinit(cell);
    std::vector<Tensor<1, dim>> gradients(quadrature.size());
    std::vector<Tensor<2, dim>> hessians(quadrature.size());
    fe_values.get_function_gradients(locally_relevant_solution, gradients);
    fe_values.get_function_hessians(locally_relevant_solution, hessians);
    // H = -grad psi: (H.grad)H = (grad grad psi) grad psi.
    for (unsigned int q = 0; q < quadrature.size(); ++q)
      force[q] = factor * (hessians[q] * gradients[q]);
  }



  template <int dim>
  Tensor<1, dim>
  MagneticProblem<dim>::total_kelvin_force() const
  {
    const QGauss<dim>           quadrature(fe.degree + 1);
    std::vector<Tensor<1, dim>> force;
    Tensor<1, dim>              total;
    for (const auto &cell : triangulation.active_cell_iterators())
      if (cell->is_locally_owned() && cell->material_id() == MaterialId::tank)
        {
          kelvin_force(cell, quadrature, force);
          const double weight_scale = cell->measure();
          for (unsigned int q = 0; q < quadrature.size(); ++q)
            total += force[q] * quadrature.weight(q) * weight_scale;
        }
    return Utilities::MPI::sum(total, mpi_communicator);
  }



  template <int dim>
  std::vector<Tensor<1, dim>>
  MagneticProblem<dim>::cell_kelvin_forces() const
  {
    const QGauss<dim>           quadrature(fe.degree + 1);
    std::vector<Tensor<1, dim>> force;
    std::vector<double>         mean(dim * tank.n_cells(), 0.);
    for (const auto &cell : triangulation.active_cell_iterators())
      if (cell->is_locally_owned() && cell->material_id() == MaterialId::tank)
        {
          kelvin_force(cell, quadrature, force);
          const unsigned int c = tank_cells(cell);
          // The weights of the reference cell sum to one: on these affine
          // cells their weighted sum is the cell mean, and a tank cell's
          // mean that of its cells weighted by their share of it.
          const double share = tank_cells.share(cell);
          for (unsigned int q = 0; q < quadrature.size(); ++q)
            for (unsigned int d = 0; d < dim; ++d)
              mean[dim * c + d] += force[q][d] * quadrature.weight(q) * share;
        }
    Utilities::MPI::sum(mean, mpi_communicator, mean);
    std::vector<Tensor<1, dim>> result(tank.n_cells());
    for (unsigned int c = 0; c < tank.n_cells(); ++c)
      for (unsigned int d = 0; d < dim; ++d)
        result[c][d] = mean[dim * c + d];
    return result;
  }



  template <int dim>
  std::vector<double>
  MagneticProblem<dim>::cell_kelvin_potentials(
    const std::vector<Tensor<1, dim>> &normals) const
  {
    AssertDimension(normals.size(), tank.n_cells());
    FEValues<dim>               fe_values(fe, QGauss<dim>(1), update_gradients);
    std::vector<Tensor<1, dim>> gradient(1);
    std::vector<double>         potential(tank.n_cells(), 0.);
    for (const auto &cell : dof_handler.active_cell_iterators())
      if (cell->is_locally_owned() && cell->material_id() == MaterialId::tank)
        {
          const unsigned int index = tank_cells(cell);
          const double       f     = tank_volume_fraction[index];
          const double       chi1  = tank_fluid_susceptibility[index];
          if (f <= 0 || chi1 <= 0)
            continue;
          fe_values.reinit(cell);
          fe_values.get_function_gradients(locally_relevant_solution, gradient);
          // H_1 = chi_bar H_bar / (f chi_1), Eqs. (2.33)-(2.34).
          const FluidMagnetization fluid{f, tank_susceptibility[index], chi1};
          const Tensor<1, dim>     H1 = -fluid.field_factor() * gradient[0];
          double value = 0.5 * vacuum_permeability * chi1 * (H1 * H1);
          if (f < 1)
            {
              const double M_n = chi1 * (H1 * normals[index]);
              value += 0.5 * vacuum_permeability * M_n * M_n;
            }
          // At the centre of each of the tank cell's cells, their mean.
          potential[index] += tank_cells.share(cell) * value;
        }
    Utilities::MPI::sum(potential, mpi_communicator, potential);

    // The cells next to the interface take their interface neighbours'.
    const auto is_interface = [&](const unsigned int index) {
      return tank_volume_fraction[index] > 0 && tank_volume_fraction[index] < 1;
    };
    std::vector<double> extended = potential;
    for (unsigned int index = 0; index < tank.n_cells(); ++index)
      {
        if (is_interface(index))
          continue;
        const auto   position = tank.position_of(index);
        double       sum      = 0;
        unsigned int n        = 0;
        for (unsigned int d = 0; d < dim; ++d)
          for (const int side : {-1, 1})
            {
              if ((side < 0 && position[d] == 0) ||
                  (side > 0 && position[d] + 1 == tank.n_cells(d)))
                continue;
              auto neighbour = position;
              neighbour[d] += side;
              const unsigned int other = tank.index_of(neighbour);
              if (is_interface(other))
                {
                  sum += potential[other];
                  ++n;
                }
            }
        if (n > 0)
          extended[index] = sum / n;
      }
    return extended;
  }



  template <int dim>
  typename MagneticProblem<dim>::CellFieldMoments
  MagneticProblem<dim>::cell_field_moments() const
  {
    const QGauss<dim>           quadrature(fe.degree + 1);
    FEValues<dim>               fe_values(fe,
                            quadrature,
                            update_gradients | update_hessians |
                              update_JxW_values);
    std::vector<Tensor<1, dim>> gradients(quadrature.size());
    std::vector<Tensor<2, dim>> hessians(quadrature.size());
    std::vector<double>         values(2 * dim * tank.n_cells(), 0.);
    for (const auto &cell : dof_handler.active_cell_iterators())
      if (cell->is_locally_owned() && cell->material_id() == MaterialId::tank)
        {
          fe_values.reinit(cell);
          fe_values.get_function_gradients(locally_relevant_solution,
                                           gradients);
          fe_values.get_function_hessians(locally_relevant_solution, hessians);
          const unsigned int c     = tank_cells(cell);
          const double       share = tank_cells.share(cell);
          for (const unsigned int q : fe_values.quadrature_point_indices())
            {
              // H = -grad psi, (H . grad) H = (grad grad psi) grad psi.
              const Tensor<1, dim> H  = -gradients[q];
              const Tensor<1, dim> HH = hessians[q] * gradients[q];
              for (unsigned int d = 0; d < dim; ++d)
                {
                  values[2 * dim * c + d] += H[d] * fe_values.JxW(q);
                  values[2 * dim * c + dim + d] +=
                    HH[d] * quadrature.weight(q) * share;
                }
            }
        }
    Utilities::MPI::sum(values, mpi_communicator, values);
    CellFieldMoments moments;
    moments.field_integral.resize(tank.n_cells());
    moments.field_gradient_mean.resize(tank.n_cells());
    for (unsigned int c = 0; c < tank.n_cells(); ++c)
      for (unsigned int d = 0; d < dim; ++d)
        {
          moments.field_integral[c][d]      = values[2 * dim * c + d];
          moments.field_gradient_mean[c][d] = values[2 * dim * c + dim + d];
        }
    return moments;
  }



  // The members of this file only: the class is instantiated in
  // magnetic_problem.cc.
#define FERROSLOSH_INSTANTIATE(dim)                                              \
  template void MagneticProblem<dim>::kelvin_force(                              \
    const typename Triangulation<dim>::active_cell_iterator &,                   \
    const Quadrature<dim> &,                                                     \
    std::vector<Tensor<1, dim>> &) const;                                        \
  template Tensor<1, dim> MagneticProblem<dim>::total_kelvin_force() const;      \
  template std::vector<Tensor<1, dim>>                                           \
                               MagneticProblem<dim>::cell_kelvin_forces() const; \
  template std::vector<double> MagneticProblem<dim>::cell_kelvin_potentials(     \
    const std::vector<Tensor<1, dim>> &) const;                                  \
  template MagneticProblem<dim>::CellFieldMoments                                \
  MagneticProblem<dim>::cell_field_moments() const;
  FERROSLOSH_INSTANTIATE(2)
  FERROSLOSH_INSTANTIATE(3)
#undef FERROSLOSH_INSTANTIATE
} // namespace ferroslosh
