#include <ferroslosh/core/dof_selection.h>
#include <ferroslosh/sloshing/sloshing_problem.h>

#include <deal.II/base/quadrature_lib.h>

#include <deal.II/lac/dynamic_sparsity_pattern.h>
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

#include <cmath>
#include <limits>

namespace ferroslosh
{
  template <int dim>
  SloshingProblem<dim>::SloshingProblem(
    const MPI_Comm                                   mpi_communicator,
    const parallel::distributed::Triangulation<dim> &triangulation,
    const TankBlock<dim>                            &tank,
    const MaterialParameters                        &materials,
    const SloshingParameters                        &parameters)
    : mpi_communicator(mpi_communicator)
    , triangulation(triangulation)
    , tank(tank)
    , materials(materials)
    , parameters(parameters)
    , fe(FE_Q<dim>(1), dim, FE_Q<dim>(1), 1)
    , dof_handler(triangulation)
  {
    const auto extra = parameters.body_acceleration_vector();
    for (unsigned int d = 0; d < std::min<unsigned int>(dim, 2); ++d)
      body_acceleration[d] = extra[d];
  }



  template <int dim>
  void
  SloshingProblem<dim>::setup_dofs()
  {
    dof_handler.distribute_dofs(fe);
    DoFRenumbering::Cuthill_McKee(dof_handler);
    locally_owned_dofs = dof_handler.locally_owned_dofs();
    DoFTools::extract_locally_relevant_dofs(dof_handler, locally_relevant_dofs);

    const FEValuesExtractors::Vector velocities(0);
    const FEValuesExtractors::Scalar pressure(dim);
    const IndexSet                   pressure_dofs =
      DoFTools::extract_dofs(dof_handler, fe.component_mask(pressure));
    is_pressure_dof.assign(dof_handler.n_dofs(), false);
    for (const auto index : pressure_dofs)
      is_pressure_dof[index] = true;

    // (2.24): the pressure pinned at the top centre, the pressure DoF on
    // the top wall nearest to it (ties to the smaller x), chosen from
    // coordinates so that every partition pins the same one.
    const auto pinned = top_centre_dof(
      dof_handler,
      tank.box(),
      [&](const types::global_dof_index index) {
        return bool(is_pressure_dof[index]);
      },
      mpi_communicator);

    // (2.23): no-slip walls. The constraints hold for the Newton increments
    // (the acceleration and the pressure change), so they are homogeneous.
    constraints.clear();
    constraints.reinit(locally_relevant_dofs);
    DoFTools::make_hanging_node_constraints(dof_handler, constraints);
    if (parameters.periodic_x())
      {
        // Boundary ids of the colorized tank mesh: 0, 1 the x walls, 2, 3
        // the y walls.
        DoFTools::make_periodicity_constraints(dof_handler,
                                               0,
                                               1,
                                               0,
                                               constraints);
        const FEValuesExtractors::Scalar normal_velocity(1);
        const ComponentMask              mask =
          parameters.boundary_conditions == "periodic x, slip y" ?
                         fe.component_mask(normal_velocity) :
                         fe.component_mask(velocities);
        for (const types::boundary_id id : {2, 3})
          VectorTools::interpolate_boundary_values(dof_handler,
                                                   id,
                                                   Functions::ZeroFunction<dim>(
                                                     dim + 1),
                                                   constraints,
                                                   mask);
      }
    else
      for (const auto id : triangulation.get_boundary_ids())
        VectorTools::interpolate_boundary_values(dof_handler,
                                                 id,
                                                 Functions::ZeroFunction<dim>(
                                                   dim + 1),
                                                 constraints,
                                                 fe.component_mask(velocities));
    if (locally_relevant_dofs.is_element(pinned))
      constraints.add_line(pinned);
    constraints.close();

    DynamicSparsityPattern dsp(locally_relevant_dofs);
    DoFTools::make_sparsity_pattern(dof_handler, dsp, constraints, false);
    SparsityTools::distribute_sparsity_pattern(dsp,
                                               locally_owned_dofs,
                                               mpi_communicator,
                                               locally_relevant_dofs);
    system_matrix.reinit(locally_owned_dofs,
                         locally_owned_dofs,
                         dsp,
                         mpi_communicator);
    system_rhs.reinit(locally_owned_dofs, mpi_communicator);
    solution.reinit(locally_owned_dofs, mpi_communicator);
    rate.reinit(locally_owned_dofs, mpi_communicator);
    ghosted_solution.reinit(locally_owned_dofs,
                            locally_relevant_dofs,
                            mpi_communicator);
    ghosted_rate.reinit(locally_owned_dofs,
                        locally_relevant_dofs,
                        mpi_communicator);
  }



  template <int dim>
  unsigned int
  SloshingProblem<dim>::vertex_index(const Point<dim> &x) const
  {
    const Point<dim>   lower = tank.box().get_boundary_points().first;
    const unsigned int i     = static_cast<unsigned int>(
      std::lround((x[0] - lower[0]) / tank.cell_size(0)));
    const unsigned int j = static_cast<unsigned int>(
      std::lround((x[1] - lower[1]) / tank.cell_size(1)));
    return i + (tank.n_cells(0) + 1) * j;
  }



  template <int dim>
  void
  SloshingProblem<dim>::set_surface_tension(
    const std::vector<double> &nodal_heaviside,
    const std::vector<double> &cell_curvature,
    const double               surface_tension)
  {
    heaviside = nodal_heaviside;
    curvature = cell_curvature;
    sigma     = surface_tension;
  }



  template <int dim>
  void
  SloshingProblem<dim>::set_interface_positions(
    const std::vector<double>         &nodal_heaviside,
    const std::vector<Tensor<1, dim>> &force_positions)
  {
    heaviside          = nodal_heaviside;
    interface_position = force_positions;
  }



  template <int dim>
  types::global_dof_index
  SloshingProblem<dim>::n_dofs() const
  {
    return dof_handler.n_dofs();
  }



  template <int dim>
  double
  SloshingProblem<dim>::base_acceleration(const double time) const
  {
    const double omega = 2 * numbers::PI * parameters.excitation_frequency;
    return -parameters.excitation_amplitude * omega * omega *
           std::sin(omega * time);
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
    const QGauss<dim>  quadrature(2);
    FEValues<dim>      fe_values(fe,
                            quadrature,
                            update_values | update_gradients |
                              update_JxW_values);
    const unsigned int n_q     = quadrature.size();
    const unsigned int n_dofs  = fe.n_dofs_per_cell();
    const double       beta_dt = parameters.integration_parameter * time_step;
    const FEValuesExtractors::Vector velocities(0);
    const FEValuesExtractors::Scalar pressure(dim);

    FullMatrix<double>                   cell_matrix(n_dofs, n_dofs);
    Vector<double>                       cell_rhs(n_dofs);
    std::vector<types::global_dof_index> dof_indices(n_dofs);
    std::vector<Tensor<1, dim>>          V(n_q), A(n_q), grad_p(n_q);
    std::vector<Tensor<2, dim>>          grad_V(n_q);
    std::vector<double>                  p(n_q), div_V(n_q);
    std::vector<Tensor<1, dim>>          phi_u(n_dofs), grad_phi_p(n_dofs);
    std::vector<Tensor<2, dim>>          grad_phi_u(n_dofs);
    std::vector<SymmetricTensor<2, dim>> sym_grad_phi_u(n_dofs);
    std::vector<double>                  div_phi_u(n_dofs), phi_p(n_dofs);
    std::vector<Tensor<1, dim>>          d_inertia(n_dofs), d_strong(n_dofs),
      supg_test(n_dofs), supg_linear(n_dofs);
    std::vector<double> d_div(n_dofs);

    Tensor<1, dim> acceleration_field;
    acceleration_field[0] =
      body_acceleration[0] - base_acceleration(time + time_step);
    acceleration_field[1] = body_acceleration[1] - parameters.gravity;

    for (const auto &cell : dof_handler.active_cell_iterators())
      if (cell->is_locally_owned())
        {
          fe_values.reinit(cell);
          cell_matrix          = 0;
          cell_rhs             = 0;
          const unsigned int c = tank.index_of(cell->center());
          // (2.38)-(2.39): the cell's mixture density and viscosity.
          const double f = std::clamp(volume_fraction[c], 0., 1.);
          const double rho_cell =
            f * materials.ferrofluid_density + (1 - f) * materials.gas_density;
          const double eta = f * materials.ferrofluid_viscosity +
                             (1 - f) * materials.gas_viscosity;
          // The interfacial forces are (coefficient) grad H(x): the
          // surface tension sigma kappa_K and, in the interface form of
          // the body force, -(rho_1 - rho_2)(a . x_Gamma).
          const bool     interfacial_body_force = !interface_position.empty();
          Tensor<1, dim> cell_total =
            (interfacial_body_force ? materials.gas_density : rho_cell) *
            acceleration_field;
          if (!cell_force.empty())
            cell_total += cell_force[c];
          double interface_coefficient = 0;
          if (!curvature.empty())
            interface_coefficient += sigma * curvature[c];
          if (interfacial_body_force)
            interface_coefficient -=
              (materials.ferrofluid_density - materials.gas_density) *
              (acceleration_field * interface_position[c]);
          std::array<double, GeometryInfo<dim>::vertices_per_cell> H_vertex;
          bool capillary = false;
          // With the interface form the inertia takes the density of the same
          // bilinear H(x) the interfacial force uses: a gas cell next to
          // the interface then never meets that force with the bare gas
          // density.
          const bool nodal_density = interfacial_body_force;
          if (!heaviside.empty() &&
              (interface_coefficient != 0 || nodal_density))
            for (const unsigned int v : cell->vertex_indices())
              {
                H_vertex[v] = heaviside[vertex_index(cell->vertex(v))];
                capillary   = capillary || H_vertex[v] != H_vertex[0];
              }

          fe_values[velocities].get_function_values(ghosted_solution, V);
          fe_values[velocities].get_function_gradients(ghosted_solution,
                                                       grad_V);
          fe_values[velocities].get_function_divergences(ghosted_solution,
                                                         div_V);
          fe_values[velocities].get_function_values(ghosted_rate, A);
          fe_values[pressure].get_function_values(ghosted_solution, p);
          fe_values[pressure].get_function_gradients(ghosted_solution, grad_p);

          for (unsigned int q = 0; q < n_q; ++q)
            {
              double rho = rho_cell;
              if (nodal_density)
                {
                  double H_q = 0;
                  for (const unsigned int v : cell->vertex_indices())
                    H_q += H_vertex[v] * fe_values.shape_value(
                                           fe.component_to_system_index(dim, v),
                                           q);
                  rho = materials.gas_density +
                        (materials.ferrofluid_density - materials.gas_density) *
                          H_q;
                }
              const double   nu    = eta / rho;
              Tensor<1, dim> force = cell_total;
              if (capillary)
                for (const unsigned int v : cell->vertex_indices())
                  force +=
                    interface_coefficient * H_vertex[v] *
                    fe_values.shape_grad(fe.component_to_system_index(dim, v),
                                         q);
              for (unsigned int k = 0; k < n_dofs; ++k)
                {
                  phi_u[k]      = fe_values[velocities].value(k, q);
                  grad_phi_u[k] = fe_values[velocities].gradient(k, q);
                  sym_grad_phi_u[k] =
                    fe_values[velocities].symmetric_gradient(k, q);
                  div_phi_u[k]  = fe_values[velocities].divergence(k, q);
                  phi_p[k]      = fe_values[pressure].value(k, q);
                  grad_phi_p[k] = fe_values[pressure].gradient(k, q);
                }

              // (2.40)-(2.45), with the element length (2.43) from the
              // scalar shape functions of one velocity component.
              const double speed = V[q].norm();
              double       h     = cell->diameter() / std::sqrt(double(dim));
              if (speed > 1e-12)
                {
                  double sum = 0;
                  for (unsigned int k = 0; k < n_dofs; ++k)
                    if (fe.system_to_component_index(k).first == 0)
                      sum += std::abs(V[q] * fe_values.shape_grad(k, q));
                  if (sum > 0)
                    h = 2 * speed / sum;
                }
              const double tau = 1. / std::sqrt(std::pow(2. / time_step, 2) +
                                                std::pow(2. * speed / h, 2) +
                                                std::pow(4. * nu / (h * h), 2));
              const double reynolds = speed * h / (2 * nu);
              const double tau_lsic =
                0.5 * h * speed * (reynolds <= 3 ? reynolds / 3 : 1.);

              const Tensor<1, dim> convection = grad_V[q] * V[q];
              const Tensor<1, dim> inertia    = rho * (A[q] + convection);
              // Strong momentum residual; the viscous term vanishes for Q1.
              const Tensor<1, dim> strong = inertia + grad_p[q] - force;
              const SymmetricTensor<2, dim> strain = symmetrize(grad_V[q]);
              const double                  JxW    = fe_values.JxW(q);

              // What the increment of DoF j changes: the acceleration
              // (velocity DoFs, with dv = beta dt da) or the pressure.
              for (unsigned int j = 0; j < n_dofs; ++j)
                {
                  d_inertia[j] = rho * phi_u[j] + rho * beta_dt *
                                                    (grad_phi_u[j] * V[q] +
                                                     grad_V[q] * phi_u[j]);
                  d_strong[j]  = d_inertia[j] + grad_phi_p[j];
                  d_div[j]     = beta_dt * div_phi_u[j];
                  supg_test[j] = grad_phi_u[j] * V[q];
                  // tau ((grad w_i) dv_j) . r = (tau beta dt grad w_i^T r)
                  // . phi_j: the SUPG test function's own dependence on v.
                  supg_linear[j] =
                    tau * beta_dt * (transpose(grad_phi_u[j]) * strong);
                }
              const double viscous = 2 * eta * beta_dt;
              const double lsic    = tau_lsic * rho;

              for (unsigned int i = 0; i < n_dofs; ++i)
                {
                  const double residual =
                    phi_u[i] * (inertia - force) - p[q] * div_phi_u[i] +
                    2 * eta * (sym_grad_phi_u[i] * strain) +
                    phi_p[i] * div_V[q] + tau * (supg_test[i] * strong) +
                    tau / rho * (grad_phi_p[i] * strong) +
                    lsic * div_phi_u[i] * div_V[q];
                  cell_rhs(i) -= residual * JxW;

                  const Tensor<1, dim> test =
                    phi_u[i] + tau * supg_test[i] + tau / rho * grad_phi_p[i];
                  for (unsigned int j = 0; j < n_dofs; ++j)
                    {
                      const double entry =
                        test * d_inertia[j] +
                        (tau * supg_test[i] + tau / rho * grad_phi_p[i]) *
                          grad_phi_p[j] -
                        phi_p[j] * div_phi_u[i] +
                        viscous * (sym_grad_phi_u[i] * sym_grad_phi_u[j]) +
                        (phi_p[i] + lsic * div_phi_u[i]) * d_div[j] +
                        supg_linear[i] * phi_u[j];
                      cell_matrix(i, j) += entry * JxW;
                    }
                }
            }
          cell->get_dof_indices(dof_indices);
          constraints.distribute_local_to_global(cell_matrix,
                                                 cell_rhs,
                                                 dof_indices,
                                                 system_matrix,
                                                 system_rhs);
        }
    system_matrix.compress(VectorOperation::add);
    system_rhs.compress(VectorOperation::add);
  }



  template <int dim>
  double
  SloshingProblem<dim>::advance(const double               time,
                                const double               time_step,
                                const std::vector<double> &volume_fraction,
                                const std::vector<Tensor<1, dim>> &cell_force)
  {
    const double beta = parameters.integration_parameter;
    // Predictor (87)-(90).
    for (const auto index : locally_owned_dofs)
      {
        solution[index] += time_step * (1 - beta) * rate[index];
        rate[index] = 0;
      }
    solution.compress(VectorOperation::insert);
    rate.compress(VectorOperation::insert);

    TrilinosWrappers::MPI::Vector increment(locally_owned_dofs,
                                            mpi_communicator);
    double                        relative_correction = 0;
    for (unsigned int iteration = 0;
         iteration < parameters.nonlinear_iterations;
         ++iteration)
      {
        ghosted_solution = solution;
        ghosted_rate     = rate;
        assemble_system(time, time_step, volume_fraction, cell_force);
        if (parameters.linear_solver == "gmres")
          {
            // GMRES with ILU(2) on the Cuthill-McKee ordering: about 50
            // iterations at 100 x 80 cells, half the time of the direct
            // solver there.
            SolverControl                     control(1000,
                                  1e-10 * system_rhs.l2_norm(),
                                  false,
                                  false);
            TrilinosWrappers::PreconditionILU ilu;
            ilu.initialize(system_matrix,
                           TrilinosWrappers::PreconditionILU::AdditionalData(
                             2));
            TrilinosWrappers::SolverGMRES gmres(
              control,
              TrilinosWrappers::SolverGMRES::AdditionalData(false, 200));
            increment = 0;
            gmres.solve(system_matrix, increment, system_rhs, ilu);
          }
        else
          {
            SolverControl                  control(1, 0, false, false);
            TrilinosWrappers::SolverDirect solver(control);
            solver.solve(system_matrix, increment, system_rhs);
          }
        constraints.distribute(increment);
        // Correctors (91)-(94).
        double correction = 0, size = 0;
        for (const auto index : locally_owned_dofs)
          if (is_pressure_dof[index])
            {
              solution[index] += increment[index];
              rate[index] += increment[index] / (beta * time_step);
            }
          else
            {
              solution[index] += beta * time_step * increment[index];
              rate[index] += increment[index];
              correction += increment[index] * increment[index];
              size += rate[index] * rate[index];
            }
        solution.compress(VectorOperation::insert);
        rate.compress(VectorOperation::insert);
        correction          = Utilities::MPI::sum(correction, mpi_communicator);
        size                = Utilities::MPI::sum(size, mpi_communicator);
        relative_correction = std::sqrt(correction / std::max(size, 1e-300));
      }
    ghosted_solution = solution;
    ghosted_rate     = rate;
    return relative_correction;
  }



  template <int dim>
  std::vector<Tensor<1, dim>>
  SloshingProblem<dim>::vertex_velocities() const
  {
    const unsigned int  nx = tank.n_cells(0), ny = tank.n_cells(1);
    const Point<dim>    lower = tank.box().get_boundary_points().first;
    std::vector<double> values(dim * (nx + 1) * (ny + 1), 0.);
    std::vector<double> counts((nx + 1) * (ny + 1), 0.);
    for (const auto &cell : dof_handler.active_cell_iterators())
      if (cell->is_locally_owned())
        for (const unsigned int v : cell->vertex_indices())
          {
            const Point<dim>   x = cell->vertex(v);
            const unsigned int i = static_cast<unsigned int>(
              std::lround((x[0] - lower[0]) / tank.cell_size(0)));
            const unsigned int j = static_cast<unsigned int>(
              std::lround((x[1] - lower[1]) / tank.cell_size(1)));
            const unsigned int k = i + (nx + 1) * j;
            for (unsigned int d = 0; d < dim; ++d)
              values[dim * k + d] +=
                ghosted_solution[cell->vertex_dof_index(v, d)];
            counts[k] += 1;
          }
    Utilities::MPI::sum(values, mpi_communicator, values);
    Utilities::MPI::sum(counts, mpi_communicator, counts);
    std::vector<Tensor<1, dim>> velocity(counts.size());
    for (unsigned int k = 0; k < counts.size(); ++k)
      for (unsigned int d = 0; d < dim; ++d)
        velocity[k][d] = counts[k] > 0 ? values[dim * k + d] / counts[k] : 0.;
    return velocity;
  }



  template <int dim>
  double
  SloshingProblem<dim>::max_velocity() const
  {
    double maximum = 0;
    for (const auto &v : vertex_velocities())
      maximum = std::max(maximum, v.norm());
    return maximum;
  }



  template <int dim>
  void
  SloshingProblem<dim>::attach_output(DataOut<dim> &data_out) const
  {
    std::vector<std::string> names(dim, "velocity");
    names.emplace_back("pressure");
    std::vector<DataComponentInterpretation::DataComponentInterpretation>
      interpretation(dim,
                     DataComponentInterpretation::component_is_part_of_vector);
    interpretation.push_back(DataComponentInterpretation::component_is_scalar);
    data_out.add_data_vector(dof_handler,
                             ghosted_solution,
                             names,
                             interpretation);
  }



  template class SloshingProblem<2>;
  template class SloshingProblem<3>;
} // namespace ferroslosh
