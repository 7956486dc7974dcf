// MagneticProblem's graphics: the postprocessor of the potential (H, B, M,
// chi and the fluid's M1/H1 per cell) and attach_output() (the rest of the
// class in magnetic_problem.cc).

#include <ferroslosh/magnetic/magnetic_problem.h>

namespace ferroslosh
{
  template <int dim>
  MagneticProblem<dim>::Postprocessor::Postprocessor(
    const MagneticProblem<dim> &problem)
    : problem(problem)
  {
  }



  template <int dim>
  void
  MagneticProblem<dim>::Postprocessor::evaluate_scalar_field(
    const DataPostprocessorInputs::Scalar<dim> &inputs,
    std::vector<Vector<double>>                &computed_quantities) const
  {
    const auto           cell    = inputs.template get_cell<dim>();
    const double         chi     = problem.cell_susceptibility(cell);
    const Tensor<1, dim> b0      = problem.cell_remanence(cell);
    const bool           in_tank = cell->material_id() == MaterialId::tank;
    const unsigned int   index   = in_tank ? problem.tank_cells(cell) : 0;
    const double         f = in_tank ? problem.tank_volume_fraction[index] : 0.;
    const double chi1 = in_tank ? problem.tank_fluid_susceptibility[index] : 0.;
    for (unsigned int q = 0; q < computed_quantities.size(); ++q)
      {
        const Tensor<1, dim> H = -inputs.solution_gradients[q];
        const Tensor<1, dim> M = chi * H;
        const Tensor<1, dim> B = vacuum_permeability * (H + M) + b0;
        // (2.33)-(2.34) with the cell's own chi_1 (of a nonlinear law).
        const FluidMagnetization fluid{f, chi, chi1};
        Tensor<1, dim>           M1, H1;
        if (fluid.has_fluid())
          {
            M1 = fluid.magnetization(H);
            H1 = fluid.field(H);
          }
        for (unsigned int d = 0; d < dim; ++d)
          {
            computed_quantities[q](d)           = H[d];
            computed_quantities[q](dim + d)     = B[d];
            computed_quantities[q](2 * dim + d) = M[d];
            computed_quantities[q](3 * dim + d) = M1[d];
            computed_quantities[q](4 * dim + d) = H1[d];
          }
        computed_quantities[q](5 * dim) = B.norm();
      }
  }



  template <int dim>
  std::vector<std::string>
  MagneticProblem<dim>::Postprocessor::get_names() const
  {
    std::vector<std::string> names;
    for (const std::string name : {"H", "B", "M", "M1", "H1"})
      for (unsigned int d = 0; d < dim; ++d)
        names.push_back(name);
    names.push_back("B_magnitude");
    return names;
  }



  template <int dim>
  std::vector<DataComponentInterpretation::DataComponentInterpretation>
  MagneticProblem<dim>::Postprocessor::get_data_component_interpretation() const
  {
    std::vector<DataComponentInterpretation::DataComponentInterpretation>
      interpretation(5 * dim,
                     DataComponentInterpretation::component_is_part_of_vector);
    interpretation.push_back(DataComponentInterpretation::component_is_scalar);
    return interpretation;
  }



  template <int dim>
  UpdateFlags
  MagneticProblem<dim>::Postprocessor::get_needed_update_flags() const
  {
    return update_gradients;
  }



  template <int dim>
  void
  MagneticProblem<dim>::attach_output(DataOut<dim> &data_out) const
  {
    make_exterior_current();
    output_susceptibility.reinit(triangulation.n_active_cells());
    output_material_id.reinit(triangulation.n_active_cells());
    for (const auto &cell : triangulation.active_cell_iterators())
      if (cell->is_locally_owned())
        {
          output_susceptibility(cell->active_cell_index()) =
            cell_susceptibility(cell);
          output_material_id(cell->active_cell_index()) = cell->material_id();
        }
    postprocessor = std::make_unique<Postprocessor>(*this);
    data_out.add_data_vector(dof_handler, locally_relevant_solution, "psi");
    data_out.add_data_vector(dof_handler,
                             locally_relevant_solution,
                             *postprocessor);
    // Vectors of n_active_cells entries are written as cell data.
    data_out.add_data_vector(dof_handler, output_susceptibility, "chi");
    data_out.add_data_vector(dof_handler, output_material_id, "material_id");
  }

  // The members of this file only: the class is instantiated in
  // magnetic_problem.cc.
  template class MagneticProblem<2>::Postprocessor;
  template class MagneticProblem<3>::Postprocessor;
  template void
  MagneticProblem<2>::attach_output(DataOut<2> &) const;
  template void
  MagneticProblem<3>::attach_output(DataOut<3> &) const;
} // namespace ferroslosh
