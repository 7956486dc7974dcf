#include <ferroslosh/core/dof_selection.h>
#include <ferroslosh/sloshing/sloshing_assembly.h>
#include <ferroslosh/sloshing/sloshing_problem.h>

#include <deal.II/base/quadrature_lib.h>
#include <deal.II/base/timer.h>

#include <deal.II/lac/dynamic_sparsity_pattern.h>
#include <deal.II/lac/solver_gmres.h>
#include <deal.II/lac/sparsity_tools.h>
#include <deal.II/lac/trilinos_precondition.h>
#include <deal.II/lac/trilinos_solver.h>

#include <deal.II/dofs/dof_renumbering.h>
#include <deal.II/dofs/dof_tools.h>

#include <deal.II/fe/component_mask.h>
#include <deal.II/fe/fe_q.h>
#include <deal.II/fe/fe_values.h>
#include <deal.II/fe/mapping_q1.h>

#include <deal.II/numerics/vector_tools.h>

#include <Epetra_CrsMatrix.h>
#include <Ifpack_Preconditioner.h>
#include <algorithm>
#include <cmath>
#include <limits>

// SloshingProblem's Newton system, Eq. (2.35) with its consistent
// linearisation: the rest of the class is in sloshing_problem.cc.

namespace ferroslosh
{
  namespace
  {
    /**
     * The value at x of the bilinear interpolant of `values` (given at the
     * tank block's vertices) on tank cell `index`: the tank-vertex fields
     * (H(f), the tension velocity) at the vertices of flow cells refined
     * inside a tank cell (Mesh/Wall refinement).
     */
    template <int dim, typename Number>
    Number
    tank_cell_interpolant(const TankBlock<dim>      &tank,
                          const std::vector<Number> &values,
                          const unsigned int         index,
                          const Point<dim>          &x)
    {
      const unsigned int nx = tank.n_cells(0);
      const unsigned int i = index % nx, j = (index / nx) % tank.n_cells(1);
      const Point<dim> lower = tank.cell_box(index).get_boundary_points().first;
      const double     s     = (x[0] - lower[0]) / tank.cell_size(0),
                   t         = (x[1] - lower[1]) / tank.cell_size(1);
      const auto at          = [&](const unsigned int a, const unsigned int b) {
        return values[a + (nx + 1) * b];
      };
      return (1 - t) * ((1 - s) * at(i, j) + s * at(i + 1, j)) +
             t * ((1 - s) * at(i, j + 1) + s * at(i + 1, j + 1));
    }
  } // namespace



  template <int dim>
  void
  SloshingProblem<dim>::build_assembly_cache()
  {
    auto &matrix =
      const_cast<Epetra_CrsMatrix &>(system_matrix.trilinos_matrix());
    const Epetra_BlockMap &rows = matrix.RowMap(), &columns = matrix.ColMap();
    const Epetra_BlockMap &rhs_map = system_rhs.trilinos_vector().Map();
    const unsigned int     n_dofs  = fe.n_dofs_per_cell();
    AssemblyCache         &cache   = assembly_cache;
    cache                          = AssemblyCache();
    std::vector<types::global_dof_index> dof_indices(n_dofs);
    using Index = TrilinosWrappers::types::int_type;
    for (const auto &cell : dof_handler.active_cell_iterators())
      if (cell->is_locally_owned() && is_flow_cell(cell))
        {
          cell->get_dof_indices(dof_indices);
          bool plain = true;
          for (const auto index : dof_indices)
            plain = plain && !constraints.is_constrained(index) &&
                    locally_owned_dofs.is_element(index);
          cache.cell_is_cached.push_back(plain);
          if (!plain)
            continue;
          for (const auto row : dof_indices)
            {
              const int local_row = rows.LID(static_cast<Index>(row));
              int       n_entries = 0;
              double   *values    = nullptr;
              int      *indices   = nullptr;
              AssertThrow(matrix.ExtractMyRowView(local_row,
                                                  n_entries,
                                                  values,
                                                  indices) == 0,
                          ExcInternalError());
              for (const auto column : dof_indices)
                {
                  const int local_column =
                    columns.LID(static_cast<Index>(column));
                  const int *const found =
                    std::find(indices, indices + n_entries, local_column);
                  AssertThrow(found != indices + n_entries, ExcInternalError());
                  cache.matrix_entries.push_back(values + (found - indices));
                }
              cache.rhs_entries.push_back(rhs_map.LID(static_cast<Index>(row)));
            }
        }
    cache.valid = true;
  }



  template <int dim>
  void
  SloshingProblem<dim>::reinit_scratch(
    const typename DoFHandler<dim>::active_cell_iterator &cell,
    const std::vector<types::global_dof_index>           &dof_indices,
    const std::vector<double>                            &volume_fraction,
    const std::vector<Tensor<1, dim>>                    &cell_force,
    const SloshingAssembly::StepCoefficients<dim>        &step,
    SloshingAssembly::ScratchData<dim>                   &scratch) const
  {
    constexpr unsigned int n_nodes = SloshingAssembly::n_nodes<dim>;
    scratch.set_refinement(tank_cells.refinement(cell));
    for (unsigned int a = 0; a < n_nodes; ++a)
      {
        for (unsigned int c = 0; c < dim; ++c)
          {
            scratch.U[a][c] =
              ghosted_solution(dof_indices[scratch.u_index[c][a]]);
            scratch.Udot[a][c] =
              ghosted_rate(dof_indices[scratch.u_index[c][a]]);
          }
        scratch.P[a] = ghosted_solution(dof_indices[scratch.p_index[a]]);
      }
    // Tank-vertex fields at the cell's vertices: exact on tank cells,
    // interpolated on refined flow cells.
    const unsigned int k       = tank_cells(cell);
    const bool         refined = tank_cells.refinement(cell) > 0;
    const auto at_vertex       = [&](const auto &values, const unsigned int v) {
      return refined ? tank_cell_interpolant(tank, values, k, cell->vertex(v)) :
                             values[vertex_index(cell->vertex(v))];
    };

    // (2.38)-(2.39): the cell's mixture density and viscosity.
    const double f   = std::clamp(volume_fraction[k], 0., 1.);
    scratch.rho_cell = f * step.rho_1 + (1 - f) * step.rho_2;
    scratch.eta_cell = f * step.eta_1 + (1 - f) * step.eta_2;
    // The interfacial forces are (coefficient) grad H(x): the surface
    // tension sigma kappa_K, in the interface form of the body force
    // -(rho_1 - rho_2)(a . x_Gamma), and in that of the Kelvin force
    // -phi_K.
    scratch.cell_force =
      (step.interfacial_body_force ? step.rho_2 : scratch.rho_cell) *
      step.acceleration;
    if (!cell_force.empty())
      scratch.cell_force += cell_force[k];
    double coefficient = 0;
    if (!curvature.empty())
      coefficient += sigma * curvature[k];
    if (!magnetic_potential.empty())
      coefficient -= magnetic_potential[k];
    if (step.interfacial_body_force)
      coefficient -=
        (step.rho_1 - step.rho_2) * (step.acceleration * interface_position[k]);
    scratch.coefficient = coefficient;
    // With the interface form the inertia takes the density of the same
    // bilinear H(x) the interfacial force uses: a gas cell next to the
    // interface then never meets that force with the bare gas density.
    scratch.need_H =
      !heaviside.empty() && (coefficient != 0 || step.interfacial_body_force ||
                             step.implicit_tension);
    scratch.H_varies = false;
    if (scratch.need_H)
      for (const unsigned int v : cell->vertex_indices())
        {
          scratch.H_vertex[v] = at_vertex(heaviside, v);
          scratch.H_varies =
            scratch.H_varies || scratch.H_vertex[v] != scratch.H_vertex[0];
        }
    scratch.cell_tension = step.implicit_tension && scratch.H_varies;
    // The energy-stable form's density before the step: the nodal H(f) in
    // the interface form, the cell's fraction in the volume form.
    scratch.previous_rho_cell = scratch.rho_cell;
    if (step.energy_stable && !step.interfacial_body_force &&
        !previous_volume_fraction.empty())
      {
        const double f0 = std::clamp(previous_volume_fraction[k], 0., 1.);
        scratch.previous_rho_cell = f0 * step.rho_1 + (1 - f0) * step.rho_2;
      }
    scratch.previous_H = step.energy_stable && step.interfacial_body_force &&
                         !previous_heaviside.empty();
    if (scratch.previous_H)
      for (const unsigned int v : cell->vertex_indices())
        scratch.H_previous[v] = at_vertex(previous_heaviside, v);
    if (scratch.cell_tension)
      for (const unsigned int v : cell->vertex_indices())
        scratch.U_tension[v] = at_vertex(tension_velocity, v);
  }



  template <int dim>
  void
  SloshingProblem<dim>::copy_local_to_global(
    const SloshingAssembly::CopyData &copy,
    const unsigned int                cell_number,
    unsigned int                     &cached_cells)
  {
    // Each entry receives the cells' contributions in the same order
    // either way: the sums are the same to the bit.
    if (!assembly_cache.cell_is_cached[cell_number])
      {
        constraints.distribute_local_to_global(copy.cell_matrix,
                                               copy.cell_rhs,
                                               copy.dof_indices,
                                               system_matrix,
                                               system_rhs);
        return;
      }
    const unsigned int n_dofs     = copy.dof_indices.size();
    double *const      rhs_values = system_rhs.trilinos_vector()[0];
    double *const     *entry =
      &assembly_cache.matrix_entries[cached_cells * n_dofs * n_dofs];
    const int *rhs_entry = &assembly_cache.rhs_entries[cached_cells * n_dofs];
    for (unsigned int i = 0; i < n_dofs; ++i)
      {
        for (unsigned int j = 0; j < n_dofs; ++j)
          *entry[j] += copy.cell_matrix(i, j);
        entry += n_dofs;
        rhs_values[rhs_entry[i]] += copy.cell_rhs(i);
      }
    ++cached_cells;
  }



  template <int dim>
  void
  SloshingProblem<dim>::assemble_system(
    const double                       time,
    const double                       time_step,
    const std::vector<double>         &volume_fraction,
    const std::vector<Tensor<1, dim>> &cell_force)
  {
    system_matrix = 0;
    system_rhs    = 0;

    SloshingAssembly::StepCoefficients<dim> step;
    step.time_step = time_step;
    step.beta_dt   = step_beta * time_step;
    step.alpha_m   = step_alpha_m;
    step.rho_1     = materials.ferrofluid_density;
    step.rho_2     = materials.gas_density;
    step.eta_1     = materials.ferrofluid_viscosity;
    step.eta_2     = materials.gas_viscosity;
    step.sigma     = sigma;
    step.acceleration[0] =
      body_acceleration[0] - base_acceleration(time + time_step);
    step.acceleration[1] = body_acceleration[1] - parameters.gravity;
    // The interface form of the body force (Flow/Body force form).
    step.interfacial_body_force = !interface_position.empty();
    // The semi-implicit surface tension (set_tension_velocity()).
    step.implicit_tension =
      !tension_velocity.empty() && !curvature.empty() && sigma > 0;
    // Flow/Momentum form = energy-stable: the inertia gets (1/2) max(c, 0)
    // v, c = d rho/dt + div(rho v).
    step.energy_stable = parameters.momentum_form ==
                         SloshingParameters::MomentumForm::energy_stable;
    step.gas_weighting = parameters.energy_stable_gas_weighting;

    // The length of (2.43) at rest: the diameter over sqrt(dim).
    double diagonal = 0;
    for (unsigned int d = 0; d < dim; ++d)
      diagonal += tank.cell_size(d) * tank.cell_size(d);
    // The shape functions of this rank's first flow cell (a rank may have
    // none on the shared mesh).
    std::unique_ptr<SloshingAssembly::ScratchData<dim>> scratch_data;
    SloshingAssembly::CopyData copy(fe.n_dofs_per_cell());

    if (!assembly_cache.valid)
      build_assembly_cache();
    unsigned int cell_number = 0, cached_cells = 0;
    for (const auto &cell : dof_handler.active_cell_iterators())
      if (cell->is_locally_owned() && is_flow_cell(cell))
        {
          if (!scratch_data)
            scratch_data = std::make_unique<SloshingAssembly::ScratchData<dim>>(
              cell,
              tank_cells.refinement(cell),
              std::sqrt(diagonal / dim));
          auto &scratch = *scratch_data;
          cell->get_dof_indices(copy.dof_indices);
          reinit_scratch(cell,
                         copy.dof_indices,
                         volume_fraction,
                         cell_force,
                         step,
                         scratch);
          copy.cell_matrix = 0;
          copy.cell_rhs    = 0;
          for (unsigned int q = 0; q < scratch.N.size(); ++q)
            {
              const SloshingAssembly::PointValues<dim> point =
                SloshingAssembly::evaluate_point(step, scratch, q);
              SloshingAssembly::assemble_point(step, scratch, point, copy);
            }
          copy_local_to_global(copy, cell_number++, cached_cells);
        }
    system_matrix.compress(VectorOperation::add);
    system_rhs.compress(VectorOperation::add);
  }



  // The member defined here; the class is instantiated in
  // sloshing_problem.cc.
  template void
  SloshingProblem<2>::assemble_system(const double,
                                      const double,
                                      const std::vector<double> &,
                                      const std::vector<Tensor<1, 2>> &);
  template void
  SloshingProblem<3>::assemble_system(const double,
                                      const double,
                                      const std::vector<double> &,
                                      const std::vector<Tensor<1, 3>> &);
} // namespace ferroslosh
