#include <ferroslosh/core/dof_selection.h>
#include <ferroslosh/sloshing/sloshing_problem.h>

#include <deal.II/base/quadrature_lib.h>
#include <deal.II/base/timer.h>

#include <deal.II/lac/dynamic_sparsity_pattern.h>
#include <deal.II/lac/sparsity_tools.h>

#include <deal.II/dofs/dof_renumbering.h>
#include <deal.II/dofs/dof_tools.h>

#include <deal.II/fe/component_mask.h>
#include <deal.II/fe/fe_nothing.h>
#include <deal.II/fe/fe_q.h>
#include <deal.II/fe/fe_values.h>
#include <deal.II/fe/mapping_q1.h>

#include <deal.II/numerics/vector_tools.h>

#include <cmath>
#include <limits>

#include "sloshing_factorization.h"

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
    fe_collection.push_back(fe);
    // Dominating, so that DoFTools::make_hanging_node_constraints() accepts
    // hanging faces between the tank's cells and the others
    // (make_flow_hanging_node_constraints()).
    fe_collection.push_back(FE_Nothing<dim>(dim + 1, true));
    const auto extra = parameters.body_acceleration_vector();
    for (unsigned int d = 0; d < std::min<unsigned int>(dim, 2); ++d)
      body_acceleration[d] = extra[d];
  }



  template <int dim>
  void
  SloshingProblem<dim>::setup_dofs()
  {
    tank_cells.reinit(triangulation, tank);
    for (const auto &cell : dof_handler.active_cell_iterators())
      if (cell->is_locally_owned())
        cell->set_active_fe_index(is_flow_cell(cell) ? 0 : 1);
    dof_handler.distribute_dofs(fe_collection);
    refined_within_tank_cells =
      Utilities::MPI::max(tank_cells.max_refinement(), mpi_communicator) > 0;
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

    // (2.23): no-slip walls (or slip). The constraints hold for the Newton
    // increments (the acceleration and the pressure change), so they are
    // homogeneous.
    constraints.clear();
    constraints.reinit(locally_relevant_dofs);
    make_flow_hanging_node_constraints();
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
          parameters.boundary_conditions ==
              SloshingParameters::BoundaryConditions::periodic_x_slip_y ?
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
      make_wall_constraints();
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
    assembly_cache = AssemblyCache();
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
  void
  SloshingProblem<dim>::make_flow_hanging_node_constraints()
  {
    // With the dominating FE_Nothing, deal.II sets the flow's DoFs on the
    // faces to the cells without the flow to zero (lines without entries);
    // the walls take their own constraints instead (make_wall_constraints():
    // the velocity, not the pressure). The hanging nodes between the flow's
    // cells have lines with entries, and only those are kept.
    AffineConstraints<double> hanging(locally_relevant_dofs);
    DoFTools::make_hanging_node_constraints(dof_handler, hanging);
    for (const auto &line : hanging.get_lines())
      if (!line.entries.empty())
        {
          constraints.add_line(line.index);
          constraints.add_entries(line.index, line.entries);
          constraints.set_inhomogeneity(line.index, line.inhomogeneity);
        }
  }



  template <int dim>
  void
  SloshingProblem<dim>::make_wall_constraints()
  {
    // The walls are the faces of the flow's cells on the boundary or next
    // to a cell without the flow; on them the velocity is held (no-slip),
    // or with slip its normal component, d on the faces 2d, 2d + 1 of these
    // axis-aligned cells. A DoF already constrained (a hanging node on the
    // wall) keeps its constraint, whose parents lie on the wall too.
    const bool slip = parameters.boundary_conditions ==
                      SloshingParameters::BoundaryConditions::slip;
    std::vector<types::global_dof_index> face_dofs(fe.n_dofs_per_face());
    for (const auto &cell : dof_handler.active_cell_iterators())
      if (!cell->is_artificial() && is_flow_cell(cell))
        for (const unsigned int f : cell->face_indices())
          {
            if (!cell->at_boundary(f) && is_flow_cell(cell->neighbor(f)))
              continue;
            cell->face(f)->get_dof_indices(face_dofs, 0);
            for (unsigned int i = 0; i < face_dofs.size(); ++i)
              {
                const unsigned int component =
                  fe.face_system_to_component_index(i).first;
                if (component >= dim || (slip && component != f / 2))
                  continue;
                const auto index = face_dofs[i];
                if (constraints.can_store_line(index) &&
                    !constraints.is_constrained(index))
                  constraints.add_line(index);
              }
          }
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
  SloshingProblem<dim>::set_tension_velocity(
    const std::vector<Tensor<1, dim>> &vertex_velocity)
  {
    AssertThrow(parameters.surface_tension_integration ==
                  SloshingParameters::SurfaceTensionIntegration::semi_implicit,
                ExcMessage("set_tension_velocity() needs <Flow/Surface "
                           "tension integration> = semi-implicit."));
    tension_velocity = vertex_velocity;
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
  void
  SloshingProblem<dim>::set_magnetic_potential(
    const std::vector<double> &nodal_heaviside,
    const std::vector<double> &cell_potential)
  {
    if (!cell_potential.empty())
      heaviside = nodal_heaviside;
    magnetic_potential = cell_potential;
  }



  template <int dim>
  void
  SloshingProblem<dim>::set_previous_interface(
    const std::vector<double> &nodal_heaviside,
    const std::vector<double> &volume_fraction)
  {
    previous_heaviside       = nodal_heaviside;
    previous_volume_fraction = volume_fraction;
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
    // At rest until the settling time T_s, then x_b = A sin(omega (t -
    // T_s)), whose acceleration starts from 0.
    const double shaken = time - parameters.settling_time;
    if (shaken <= 0)
      return 0;
    const double omega = 2 * numbers::PI * parameters.excitation_frequency;
    return -parameters.excitation_amplitude * omega * omega *
           std::sin(omega * shaken);
  }



  template <int dim>
  double
  SloshingProblem<dim>::advance(const double               time,
                                const double               time_step,
                                const std::vector<double> &volume_fraction,
                                const std::vector<Tensor<1, dim>> &cell_force)
  {
    // The first step is backward Euler (beta = 1), which does not use the
    // rate a_n: a start from rest has a_0 = 0 stored, which is not the
    // initial acceleration when a force acts at t = 0 (the Kelvin force, a
    // displaced interface), and with beta < 1 that wrong a_0 would enter
    // v_1 as dt (1 - beta) a_0 and make the run first order in dt
    // (tests/sloshing/sloshing_startup_poiseuille_01).
    //
    // Generalized alpha (Jansen, Whiting and Hulbert 2000) with alpha_f = 1:
    // the residual is (2.35) at t_{n+1} except for the inertia, which
    // takes a_n + alpha_m (a_{n+1} - a_n). It is second order when beta =
    // alpha_m - 1/2, and with beta = 1 / (1 + rho_inf) a mode far above
    // 1 / dt is multiplied by rho_inf per step, while theta = beta > 1/2
    // damps the resolved modes at first order too. alpha_f = 1 keeps the
    // forces of the other classes (interface, curvature, Kelvin force),
    // which are given at t_{n+1}, consistent with the rest of the residual.
    double beta = 1, alpha_m = 1;
    if (has_rate)
      {
        if (parameters.time_integration ==
            SloshingParameters::TimeIntegration::generalized_alpha)
          {
            beta    = 1. / (1. + parameters.spectral_radius);
            alpha_m = beta + 0.5;
          }
        else
          beta = parameters.integration_parameter;
      }
    step_beta    = beta;
    step_alpha_m = alpha_m;
    // a_n, for the inertia of generalized alpha.
    TrilinosWrappers::MPI::Vector previous_rate;
    if (alpha_m != 1)
      previous_rate = rate;
    // Predictor (87)-(90): a_{n+1} = 0, or (Flow/Acceleration predictor =
    // last) a_{n+1} = a_n, each with the solution of the Newmark relation
    // u_{n+1} = u_n + dt ((1 - beta) a_n + beta a_{n+1}) (the pressure
    // and its rate alike). The correctors below keep that relation.
    const bool last_rate =
      has_rate && parameters.acceleration_predictor ==
                    SloshingParameters::AccelerationPredictor::last;
    for (const auto index : locally_owned_dofs)
      if (last_rate)
        solution[index] += time_step * rate[index];
      else
        {
          solution[index] += time_step * (1 - beta) * rate[index];
          rate[index] = 0;
        }
    solution.compress(VectorOperation::insert);
    rate.compress(VectorOperation::insert);

    TrilinosWrappers::MPI::Vector increment(locally_owned_dofs,
                                            mpi_communicator);
    double                        relative_correction = 0, first_residual = 0;
    // Nonlinear tolerance > 0: more corrections while the last one is
    // large, up to the maximum.
    // The first step from rest takes at least two: it starts from a zero
    // acceleration with backward Euler.
    const unsigned int iterations =
      has_rate ? parameters.nonlinear_iterations :
                 std::max(parameters.nonlinear_iterations, 2u);
    const auto more = [&](const unsigned int iteration) {
      if (iteration < iterations)
        return true;
      return parameters.nonlinear_tolerance > 0 &&
             iteration < parameters.maximum_nonlinear_iterations &&
             relative_correction > parameters.nonlinear_tolerance;
    };
    for (unsigned int iteration = 0; more(iteration); ++iteration)
      {
        ghosted_solution = solution;
        if (alpha_m == 1)
          ghosted_rate = rate;
        else
          {
            // The inertia's acceleration a_n + alpha_m (a_{n+1} - a_n).
            TrilinosWrappers::MPI::Vector inertia_rate(rate);
            inertia_rate.sadd(alpha_m, 1 - alpha_m, previous_rate);
            ghosted_rate = inertia_rate;
          }
        Timer timer;
        assemble_system(time, time_step, volume_fraction, cell_force);
        statistics.assembly_time += timer.wall_time();
        timer.restart();
        // Each correction to 1e-10 of the step's first residual (the later
        // ones start near round-off and need no more), or, with a forcing
        // term eta (Flow/Linear tolerance), to eta of its own residual: the
        // inexact Newton method, whose corrections need not be more
        // accurate than the linearisation they solve. The first step from
        // rest is solved exactly all the same: its residual is the
        // pressure field (hundreds of Pa) while the acceleration is nearly
        // zero, so eta of the residual would leave an acceleration error
        // many times the acceleration, and the step would be rejected.
        const double residual = system_rhs.l2_norm();
        if (iteration == 0)
          first_residual = residual;
        const double forcing = has_rate ? parameters.linear_tolerance : 0.;
        solve_linear_system(increment,
                            std::max(forcing * residual,
                                     1e-10 * first_residual),
                            iteration == 0);
        statistics.solve_time += timer.wall_time();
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
    has_rate         = true;
    return relative_correction;
  }



  template <int dim>
  SloshingProblem<dim>::~SloshingProblem() = default;



  template <int dim>
  std::vector<double>
  SloshingProblem<dim>::get_state() const
  {
    std::vector<double> state;
    state.reserve(2 * locally_owned_dofs.n_elements());
    for (const auto i : locally_owned_dofs)
      state.push_back(solution[i]);
    for (const auto i : locally_owned_dofs)
      state.push_back(rate[i]);
    return state;
  }



  template <int dim>
  void
  SloshingProblem<dim>::set_state(const std::vector<double> &state)
  {
    AssertThrow(state.size() == 2 * locally_owned_dofs.n_elements(),
                ExcMessage("The checkpoint's flow does not fit this mesh."));
    unsigned int k = 0;
    for (const auto i : locally_owned_dofs)
      solution[i] = state[k++];
    for (const auto i : locally_owned_dofs)
      rate[i] = state[k++];
    solution.compress(VectorOperation::insert);
    rate.compress(VectorOperation::insert);
    ghosted_solution = solution;
    ghosted_rate     = rate;
    // A checkpoint is taken after a step: its rate is the real one.
    has_rate = true;
  }



  template <int dim>
  typename SloshingProblem<dim>::StepSnapshot
  SloshingProblem<dim>::snapshot() const
  {
    return {get_state(), has_rate};
  }



  template <int dim>
  void
  SloshingProblem<dim>::restore(const StepSnapshot &snapshot)
  {
    set_state(snapshot.state);
    has_rate = snapshot.has_rate;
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
      if (cell->is_locally_owned() && is_flow_cell(cell))
        for (const unsigned int v : cell->vertex_indices())
          {
            const Point<dim> x = cell->vertex(v);
            const double     s = (x[0] - lower[0]) / tank.cell_size(0),
                         t     = (x[1] - lower[1]) / tank.cell_size(1);
            // Vertices of refined flow cells inside a tank cell are not
            // the tank block's.
            if (tank_cells.refinement(cell) > 0 &&
                (std::abs(s - std::round(s)) > 1e-6 ||
                 std::abs(t - std::round(t)) > 1e-6))
              continue;
            const unsigned int i = static_cast<unsigned int>(std::lround(s));
            const unsigned int j = static_cast<unsigned int>(std::lround(t));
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
  std::array<std::vector<double>, 2>
  SloshingProblem<dim>::face_velocity_excess(
    const std::vector<Tensor<1, dim>> &vertex) const
  {
    std::array<std::vector<double>, 2> excess;
    if (dim != 2 || !refined_within_tank_cells)
      return excess;
    const unsigned int nx = tank.n_cells(0), ny = tank.n_cells(1);
    const Point<dim>   lower = tank.box().get_boundary_points().first;
    const double       h[2]  = {tank.cell_size(0), tank.cell_size(1)};
    // The integral of the normal velocity over every tank-cell face, from
    // the flow faces on it: each Q1 face's exact integral is its
    // trapezoid. Interior faces are seen from both sides (a coarse cell's
    // face with a hanging midpoint integrates the same constrained field).
    std::array<std::vector<double>, 2> integral;
    integral[0].assign((nx + 1) * ny, 0.);
    integral[1].assign(nx * (ny + 1), 0.);
    for (const auto &cell : dof_handler.active_cell_iterators())
      if (cell->is_locally_owned() && is_flow_cell(cell))
        for (const unsigned int f : cell->face_indices())
          {
            const unsigned int d     = f / 2; // the face's normal direction
            const auto         face  = cell->face(f);
            const Point<dim>   x     = face->center();
            const double       along = (x[d] - lower[d]) / h[d];
            const long         line  = std::lround(along);
            if (std::abs(along - line) > 1e-6)
              continue; // inside a tank cell
            const unsigned int o = 1 - d;
            const unsigned int k =
              static_cast<unsigned int>(std::floor((x[o] - lower[o]) / h[o]));
            double sum = 0;
            for (const unsigned int v : face->vertex_indices())
              sum += ghosted_solution[face->vertex_dof_index(v, d, 0)];
            const double value =
              sum / face->n_vertices() * face->measure() / h[o];
            const unsigned int index =
              d == 0 ? line + (nx + 1) * k : k + nx * line;
            integral[d][index] += value;
          }
    for (unsigned int d = 0; d < 2; ++d)
      Utilities::MPI::sum(integral[d], mpi_communicator, integral[d]);

    AssertDimension(vertex.size(), (nx + 1) * (ny + 1));
    excess[0].assign(integral[0].size(), 0.);
    excess[1].assign(integral[1].size(), 0.);
    for (unsigned int j = 0; j < ny; ++j)
      for (unsigned int i = 0; i <= nx; ++i)
        {
          const unsigned int k     = i + (nx + 1) * j;
          const double       sides = (i == 0 || i == nx) ? 1 : 2;
          excess[0][k] =
            integral[0][k] / sides -
            0.5 * (vertex[k][0] + vertex[i + (nx + 1) * (j + 1)][0]);
        }
    for (unsigned int j = 0; j <= ny; ++j)
      for (unsigned int i = 0; i < nx; ++i)
        {
          const double sides    = (j == 0 || j == ny) ? 1 : 2;
          excess[1][i + nx * j] = integral[1][i + nx * j] / sides -
                                  0.5 * (vertex[i + (nx + 1) * j][1] +
                                         vertex[i + 1 + (nx + 1) * j][1]);
        }
    return excess;
  }



  template <int dim>
  std::vector<double>
  SloshingProblem<dim>::cell_mean_pressure() const
  {
    std::vector<double> pressure(tank.n_cells(), 0.);
    for (const auto &cell : dof_handler.active_cell_iterators())
      if (cell->is_locally_owned() && is_flow_cell(cell))
        {
          double sum = 0;
          for (const unsigned int v : cell->vertex_indices())
            sum += ghosted_solution[cell->vertex_dof_index(v, dim)];
          // The mean over the tank cell's flow cells.
          pressure[tank_cells(cell)] +=
            tank_cells.share(cell) * sum / cell->n_vertices();
        }
    Utilities::MPI::sum(pressure, mpi_communicator, pressure);
    return pressure;
  }



  template <int dim>
  bool
  SloshingProblem<dim>::has_non_finite() const
  {
    bool bad = false;
    for (const auto index : locally_owned_dofs)
      bad = bad || !std::isfinite(solution[index]);
    return Utilities::MPI::logical_or(bad, mpi_communicator);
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
