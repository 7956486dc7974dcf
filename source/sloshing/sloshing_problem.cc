#include <ferroslosh/core/dof_selection.h>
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

#include <Ifpack_Preconditioner.h>
#include <cmath>
#include <limits>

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

    // (2.23): no-slip walls (or slip). The constraints hold for the Newton
    // increments (the acceleration and the pressure change), so they are
    // homogeneous.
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
        {
          // Slip: on the walls 2d, 2d + 1 of the colorized tank only the
          // normal component d is held.
          const FEValuesExtractors::Scalar normal_velocity(id / 2);
          VectorTools::interpolate_boundary_values(
            dof_handler,
            id,
            Functions::ZeroFunction<dim>(dim + 1),
            constraints,
            parameters.boundary_conditions == "slip" ?
              fe.component_mask(normal_velocity) :
              fe.component_mask(velocities));
        }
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
  SloshingProblem<dim>::set_tension_velocity(
    const std::vector<Tensor<1, dim>> &vertex_velocity)
  {
    AssertThrow(parameters.surface_tension_integration == "semi-implicit",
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
  void
  SloshingProblem<dim>::assemble_system(
    const double                       time,
    const double                       time_step,
    const std::vector<double>         &volume_fraction,
    const std::vector<Tensor<1, dim>> &cell_force)
  {
    system_matrix = 0;
    system_rhs    = 0;

    // Every flow cell is the same rectangle as the first one scaled by a
    // power of two (Mesh/Wall refinement), so the shape functions of the
    // first cell serve all of them: the scalar Q1 functions N_a (a = the
    // cell's vertex), the same for each velocity component and the
    // pressure. The weak form below is (2.35) with the consistent Newton
    // terms (Eqs. 99-126) written per component, the test and trial
    // functions being N_a e_c (velocity) and N_a (pressure).
    constexpr unsigned int n_nodes = GeometryInfo<dim>::vertices_per_cell;
    const QGauss<dim>      quadrature(2);
    const unsigned int     n_q     = quadrature.size();
    const unsigned int     n_dofs  = fe.n_dofs_per_cell();
    const double           beta_dt = step_beta * time_step;
    const double           cell_h  = [&]() {
      double volume = 1;
      for (unsigned int d = 0; d < dim; ++d)
        volume *= tank.cell_size(d);
      // The length of (2.43) at rest: the diameter over sqrt(dim).
      double diagonal = 0;
      for (unsigned int d = 0; d < dim; ++d)
        diagonal += tank.cell_size(d) * tank.cell_size(d);
      (void)volume;
      return std::sqrt(diagonal / dim);
    }();
    std::vector<std::array<double, n_nodes>>         N(n_q);
    std::vector<std::array<Tensor<1, dim>, n_nodes>> G(n_q), G_reference(n_q);
    std::vector<double> JxW(n_q), JxW_reference(n_q);
    int                 reference_level = 0;
    // Local DoF index of velocity component c at node a, and of the
    // pressure at node a.
    std::array<std::array<unsigned int, n_nodes>, dim> u_index;
    std::array<unsigned int, n_nodes>                  p_index;
    for (unsigned int a = 0; a < n_nodes; ++a)
      {
        for (unsigned int c = 0; c < dim; ++c)
          u_index[c][a] = fe.component_to_system_index(c, a);
        p_index[a] = fe.component_to_system_index(dim, a);
      }
    {
      FEValues<dim> reference(fe,
                              quadrature,
                              update_values | update_gradients |
                                update_JxW_values);
      reference.reinit(dof_handler.begin_active());
      reference_level = dof_handler.begin_active()->level();
      for (unsigned int q = 0; q < n_q; ++q)
        {
          JxW_reference[q] = reference.JxW(q);
          for (unsigned int a = 0; a < n_nodes; ++a)
            {
              N[q][a]           = reference.shape_value(p_index[a], q);
              G_reference[q][a] = reference.shape_grad(p_index[a], q);
            }
        }
    }
    // The shape gradients and weights of a cell `level` times refined
    // (exact powers of two: a unit scale on an unrefined tank).
    int        current_level   = -1;
    double     current_h       = cell_h;
    const auto scale_reference = [&](const int level) {
      if (level == current_level)
        return;
      current_level         = level;
      const double gradient = std::ldexp(1., level - reference_level);
      const double weight   = std::ldexp(1., dim * (reference_level - level));
      for (unsigned int q = 0; q < n_q; ++q)
        {
          JxW[q] = JxW_reference[q] * weight;
          for (unsigned int a = 0; a < n_nodes; ++a)
            G[q][a] = G_reference[q][a] * gradient;
        }
      current_h = std::ldexp(cell_h, -level);
    };

    const double rho_1 = materials.ferrofluid_density,
                 rho_2 = materials.gas_density;
    Tensor<1, dim> acceleration_field;
    acceleration_field[0] =
      body_acceleration[0] - base_acceleration(time + time_step);
    acceleration_field[1] = body_acceleration[1] - parameters.gravity;
    // The interface form of the body force (Flow/Body force form).
    const bool interfacial_body_force = !interface_position.empty();

    FullMatrix<double>                   cell_matrix(n_dofs, n_dofs);
    Vector<double>                       cell_rhs(n_dofs);
    std::vector<types::global_dof_index> dof_indices(n_dofs);
    std::array<Tensor<1, dim>, n_nodes>  U, Udot, U_tension;
    // The semi-implicit surface tension (set_tension_velocity()).
    const bool implicit_tension =
      !tension_velocity.empty() && !curvature.empty() && sigma > 0;
    std::array<Tensor<1, dim>, n_nodes> PG;
    std::array<double, n_nodes>         P, H_vertex, H_previous, s;
    // Flow/Momentum form = energy-stable: the inertia gets (1/2) max(c, 0)
    // v, c = d rho/dt + div(rho v) (below).
    const bool   energy_stable = parameters.momentum_form == "energy-stable";
    const double gas_weighting = parameters.energy_stable_gas_weighting;

    for (const auto &cell : dof_handler.active_cell_iterators())
      if (cell->is_locally_owned())
        {
          cell->get_dof_indices(dof_indices);
          scale_reference(cell->level());
          // Tank-vertex fields at the cell's vertices: exact on tank
          // cells, interpolated on refined flow cells.
          const bool refined = cell->level() > 0;
          for (unsigned int a = 0; a < n_nodes; ++a)
            {
              for (unsigned int c = 0; c < dim; ++c)
                {
                  U[a][c]    = ghosted_solution(dof_indices[u_index[c][a]]);
                  Udot[a][c] = ghosted_rate(dof_indices[u_index[c][a]]);
                }
              P[a] = ghosted_solution(dof_indices[p_index[a]]);
            }
          cell_matrix          = 0;
          cell_rhs             = 0;
          const unsigned int k = tank.index_of(cell->center());
          // (2.38)-(2.39): the cell's mixture density and viscosity.
          const double f        = std::clamp(volume_fraction[k], 0., 1.);
          const double rho_cell = f * rho_1 + (1 - f) * rho_2;
          const double eta_cell = f * materials.ferrofluid_viscosity +
                                  (1 - f) * materials.gas_viscosity;
          // The interfacial forces are (coefficient) grad H(x): the
          // surface tension sigma kappa_K, in the interface form of the
          // body force -(rho_1 - rho_2)(a . x_Gamma), and in that of the
          // Kelvin force -phi_K.
          Tensor<1, dim> cell_total =
            (interfacial_body_force ? rho_2 : rho_cell) * acceleration_field;
          if (!cell_force.empty())
            cell_total += cell_force[k];
          double coefficient = 0;
          if (!curvature.empty())
            coefficient += sigma * curvature[k];
          if (!magnetic_potential.empty())
            coefficient -= magnetic_potential[k];
          if (interfacial_body_force)
            coefficient -=
              (rho_1 - rho_2) * (acceleration_field * interface_position[k]);
          // With the interface form the inertia takes the density of the
          // same bilinear H(x) the interfacial force uses: a gas cell next
          // to the interface then never meets that force with the bare gas
          // density.
          const bool need_H =
            !heaviside.empty() &&
            (coefficient != 0 || interfacial_body_force || implicit_tension);
          bool H_varies = false;
          if (need_H)
            for (const unsigned int v : cell->vertex_indices())
              {
                H_vertex[v] =
                  refined ?
                    tank_cell_interpolant(tank, heaviside, k, cell->vertex(v)) :
                    heaviside[vertex_index(cell->vertex(v))];
                H_varies = H_varies || H_vertex[v] != H_vertex[0];
              }
          const bool cell_tension = implicit_tension && H_varies;
          // The energy-stable form's density before the step: the nodal
          // H(f) in the interface form, the cell's fraction in the volume
          // form.
          double previous_rho_cell = rho_cell;
          if (energy_stable && !interfacial_body_force &&
              !previous_volume_fraction.empty())
            {
              const double f0 = std::clamp(previous_volume_fraction[k], 0., 1.);
              previous_rho_cell = f0 * rho_1 + (1 - f0) * rho_2;
            }
          const bool previous_H = energy_stable && interfacial_body_force &&
                                  !previous_heaviside.empty();
          if (previous_H)
            for (const unsigned int v : cell->vertex_indices())
              H_previous[v] =
                refined ? tank_cell_interpolant(tank,
                                                previous_heaviside,
                                                k,
                                                cell->vertex(v)) :
                          previous_heaviside[vertex_index(cell->vertex(v))];
          if (cell_tension)
            for (const unsigned int v : cell->vertex_indices())
              U_tension[v] = refined ?
                               tank_cell_interpolant(tank,
                                                     tension_velocity,
                                                     k,
                                                     cell->vertex(v)) :
                               tension_velocity[vertex_index(cell->vertex(v))];

          for (unsigned int q = 0; q < n_q; ++q)
            {
              const auto    &Nq = N[q];
              const auto    &Gq = G[q];
              Tensor<1, dim> V, A, grad_p;
              Tensor<2, dim> grad_V;
              double         p = 0, H_q = 0, H0_q = 0;
              Tensor<1, dim> grad_H;
              for (unsigned int a = 0; a < n_nodes; ++a)
                {
                  V += Nq[a] * U[a];
                  A += Nq[a] * Udot[a];
                  p += Nq[a] * P[a];
                  grad_p += P[a] * Gq[a];
                  grad_V += outer_product(U[a], Gq[a]);
                  if (need_H)
                    {
                      H_q += Nq[a] * H_vertex[a];
                      grad_H += H_vertex[a] * Gq[a];
                    }
                  if (previous_H)
                    H0_q += Nq[a] * H_previous[a];
                }
              const double div_V = trace(grad_V);
              const double rho   = interfacial_body_force ?
                                     rho_2 + (rho_1 - rho_2) * H_q :
                                     rho_cell;
              // The viscosity from the same H as the density: a cell-wise
              // eta over the nodal rho reaches eta_1 / rho_2 in gas
              // corners of interface cells, a kinematic viscosity 1000x
              // that of either fluid, which the trapezoidal rule cannot
              // damp (the 48 mPa s sloshing run blew up with it).
              const double eta =
                interfacial_body_force ?
                  materials.gas_viscosity +
                    (materials.ferrofluid_viscosity - materials.gas_viscosity) *
                      H_q :
                  eta_cell;
              const double   nu    = eta / rho;
              Tensor<1, dim> force = cell_total;
              if (H_varies)
                force += coefficient * grad_H;

              // (2.40)-(2.45), with the element length (2.43) from the
              // scalar shape functions.
              const double speed = V.norm();
              double       sum   = 0;
              for (unsigned int a = 0; a < n_nodes; ++a)
                {
                  s[a] = V * Gq[a];
                  sum += std::abs(s[a]);
                }
              const double h =
                speed > 1e-12 && sum > 0 ? 2 * speed / sum : current_h;
              const double tau = 1. / std::sqrt(std::pow(2. / time_step, 2) +
                                                std::pow(2. * speed / h, 2) +
                                                std::pow(4. * nu / (h * h), 2));
              const double reynolds = speed * h / (2 * nu);
              const double lsic =
                0.5 * h * speed * (reynolds <= 3 ? reynolds / 3 : 1.) * rho;

              // Semi-implicit surface tension: the weight dt sigma |grad
              // H|, the tangential projections P G_a of the shape
              // gradients and grad (v - v*).
              double         tension_weight = 0;
              Tensor<2, dim> grad_slip;
              if (cell_tension && grad_H.norm() > 0)
                {
                  const double         magnitude = grad_H.norm();
                  const Tensor<1, dim> n         = grad_H / magnitude;
                  tension_weight = time_step * sigma * magnitude;
                  grad_slip      = grad_V;
                  for (unsigned int a = 0; a < n_nodes; ++a)
                    {
                      PG[a] = Gq[a] - (n * Gq[a]) * n;
                      grad_slip -= outer_product(U_tension[a], Gq[a]);
                    }
                }

              // The energy-stable form. With the advective inertia alone,
              // d/dt int rho |v|^2 / 2 is the work of the forces plus
              // int c |v|^2 / 2, c = d rho/dt + div(rho v) (with v . n = 0
              // at the walls): where the discrete density does not move
              // with the discrete velocity, c != 0, and where c > 0 the
              // kinetic energy grows by itself. (1/2) max(c, 0) v removes
              // that source and keeps the sink (c < 0); it vanishes where
              // the flow carries its density, so the form stays consistent.
              double         mass_residual = 0, mass_weight = 1;
              Tensor<1, dim> grad_rho;
              if (energy_stable)
                {
                  double rho_rate = 0;
                  if (interfacial_body_force)
                    {
                      grad_rho = (rho_1 - rho_2) * grad_H;
                      if (previous_H)
                        rho_rate = (rho_1 - rho_2) * (H_q - H0_q) / time_step;
                    }
                  else
                    rho_rate = (rho_cell - previous_rho_cell) / time_step;
                  mass_residual =
                    std::max(rho_rate + rho * div_V + grad_rho * V, 0.);
                  // Flow/Energy-stable gas weighting: (1 - H)^k.
                  if (gas_weighting > 0 && interfacial_body_force)
                    mass_weight =
                      std::pow(std::clamp(1 - H_q, 0., 1.), gas_weighting);
                  mass_residual *= mass_weight;
                }

              const Tensor<1, dim> inertia = rho * (A + grad_V * V);
              // Strong momentum residual; the viscous term vanishes for Q1.
              const Tensor<1, dim> strong  = inertia + grad_p - force;
              const double         w       = JxW[q];
              const double         tau_rho = tau / rho;

              for (unsigned int a = 0; a < n_nodes; ++a)
                {
                  const double supg = Nq[a] + tau * s[a];
                  // Momentum residual, test N_a e_c (with SUPG).
                  for (unsigned int c = 0; c < dim; ++c)
                    {
                      double viscous = 0;
                      for (unsigned int n = 0; n < dim; ++n)
                        viscous += Gq[a][n] * (grad_V[c][n] + grad_V[n][c]);
                      double residual =
                        Nq[a] *
                          (inertia[c] - force[c] + 0.5 * mass_residual * V[c]) -
                        p * Gq[a][c] + eta * viscous + tau * s[a] * strong[c] +
                        lsic * Gq[a][c] * div_V;
                      if (tension_weight > 0)
                        residual += tension_weight * (grad_slip[c] * PG[a]);
                      cell_rhs(u_index[c][a]) -= residual * w;
                    }
                  // Continuity with PSPG, test N_a.
                  cell_rhs(p_index[a]) -=
                    (Nq[a] * div_V + tau_rho * (Gq[a] * strong)) * w;

                  for (unsigned int b = 0; b < n_nodes; ++b)
                    {
                      const double transport =
                        step_alpha_m * Nq[b] + beta_dt * s[b];
                      const double GaGb = Gq[a] * Gq[b];
                      for (unsigned int c = 0; c < dim; ++c)
                        {
                          const unsigned int i = u_index[c][a];
                          for (unsigned int d = 0; d < dim; ++d)
                            {
                              double entry =
                                supg * rho *
                                  ((c == d ? transport : 0.) +
                                   beta_dt * grad_V[c][d] * Nq[b]) +
                                eta * beta_dt *
                                  ((c == d ? GaGb : 0.) + Gq[a][d] * Gq[b][c]) +
                                lsic * beta_dt * Gq[a][c] * Gq[b][d] +
                                tau * beta_dt * Gq[a][d] * strong[c] * Nq[b];
                              if (mass_residual > 0)
                                entry +=
                                  0.5 * Nq[a] * beta_dt *
                                  (mass_weight *
                                     (rho * Gq[b][d] + grad_rho[d] * Nq[b]) *
                                     V[c] +
                                   (c == d ? mass_residual * Nq[b] : 0.));
                              if (c == d && tension_weight > 0)
                                entry +=
                                  tension_weight * beta_dt * (PG[a] * Gq[b]);
                              cell_matrix(i, u_index[d][b]) += entry * w;
                            }
                          // Velocity test, pressure trial.
                          cell_matrix(i, p_index[b]) +=
                            (tau * s[a] * Gq[b][c] - Nq[b] * Gq[a][c]) * w;
                        }
                      // Pressure test (PSPG and continuity), velocity trial.
                      for (unsigned int d = 0; d < dim; ++d)
                        {
                          double dV = 0;
                          for (unsigned int m = 0; m < dim; ++m)
                            dV += Gq[a][m] * grad_V[m][d];
                          cell_matrix(p_index[a], u_index[d][b]) +=
                            (tau *
                               (Gq[a][d] * transport + beta_dt * Nq[b] * dV) +
                             Nq[a] * beta_dt * Gq[b][d]) *
                            w;
                        }
                      cell_matrix(p_index[a], p_index[b]) += tau_rho * GaGb * w;
                    }
                }
            }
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
        if (parameters.time_integration == "generalized alpha")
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
    double                        relative_correction = 0, first_residual = 0;
    // Nonlinear tolerance > 0: more corrections while the last one is
    // large, up to the maximum.
    const auto more = [&](const unsigned int iteration) {
      if (iteration < parameters.nonlinear_iterations)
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
        // Each correction to 1e-10 of the step's first residual: the later
        // ones start near round-off and need no more.
        if (iteration == 0)
          first_residual = system_rhs.l2_norm();
        solve_linear_system(increment, 1e-10 * first_residual);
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
  struct SloshingProblem<dim>::Factorization
  {
    // Amesos KLU. (UMFPACK on a serial copy was tried: with Debian's
    // reference BLAS it factorises 7x slower than KLU at 24 000 DoFs.)
    Factorization()
      : control(1, 0, false, false)
      , solver(control)
    {
    }

    /** Krylov iterations of the last solve with it. */
    unsigned int last_iterations = 0;
    bool         valid           = false;
    /** A copy of the factorised Jacobian (the system matrix is
     * reassembled in place). */
    TrilinosWrappers::SparseMatrix matrix;
    SolverControl                  control;
    TrilinosWrappers::SolverDirect solver;
    /** The ILU(2) of the gmres solver. Its fill pattern depends only on
     * the sparsity pattern, which never changes: it is built once and
     * only the numerical factorisation is redone for each correction. */
    TrilinosWrappers::PreconditionILU ilu;
    bool                              ilu_pattern_valid = false;

    /** The ILU(2) of the current values of @p jacobian (the same matrix
     * object at every call). */
    void
    refactorize_ilu(const TrilinosWrappers::SparseMatrix &jacobian)
    {
      if (!ilu_pattern_valid)
        {
          ilu.initialize(jacobian,
                         TrilinosWrappers::PreconditionILU::AdditionalData(2));
          ilu_pattern_valid = true;
          return;
        }
      auto &ifpack =
        dynamic_cast<Ifpack_Preconditioner &>(ilu.trilinos_operator());
      AssertThrow(ifpack.Compute() == 0,
                  ExcMessage("The ILU factorisation of the flow Jacobian "
                             "failed."));
    }

    void
    factorize(const TrilinosWrappers::SparseMatrix &jacobian)
    {
      valid = true;
      matrix.copy_from(jacobian);
      solver.initialize(matrix);
    }

    /** dst = A^-1 src with the factors (also the preconditioner of the
     * lagged solver). */
    void
    vmult(TrilinosWrappers::MPI::Vector       &dst,
          const TrilinosWrappers::MPI::Vector &src) const
    {
      const_cast<TrilinosWrappers::SolverDirect &>(solver).solve(dst, src);
    }
  };



  template <int dim>
  SloshingProblem<dim>::~SloshingProblem() = default;



  template <int dim>
  const typename SloshingProblem<dim>::SolverStatistics &
  SloshingProblem<dim>::solver_statistics() const
  {
    return statistics;
  }



  template <int dim>
  void
  SloshingProblem<dim>::continue_solver_counters(
    const SolverStatistics &counters)
  {
    statistics.solves                = counters.solves;
    statistics.factorizations        = counters.factorizations;
    statistics.iterations            = counters.iterations;
    statistics.fallbacks             = counters.fallbacks;
    statistics.preconditioner_builds = counters.preconditioner_builds;
  }



  template <int dim>
  void
  SloshingProblem<dim>::solve_linear_system(
    TrilinosWrappers::MPI::Vector &increment,
    const double                   tolerance)
  {
    ++statistics.solves;

    if (!factorization)
      factorization = std::make_unique<Factorization>();
    if (parameters.linear_solver == "direct")
      {
        factorization->factorize(system_matrix);
        ++statistics.factorizations;
        factorization->vmult(increment, system_rhs);
        return;
      }
    if (parameters.linear_solver == "gmres")
      {
        // GMRES with ILU(2) on the Cuthill-McKee ordering: about 30
        // iterations at 80^2 cells, the ILU refactorised for each
        // correction (keeping the factors over corrections and steps saved
        // nothing: the extra iterations cost what the factorisations did;
        // doc/sloshing.md), on a fill pattern computed once. Where it
        // stalls (breaking waves at a large density ratio) the correction
        // is solved directly.
        Timer build;
        factorization->refactorize_ilu(system_matrix);
        const auto &ilu = factorization->ilu;
        ++statistics.preconditioner_builds;
        statistics.preconditioner_time += build.wall_time();
        SolverControl                 control(400, tolerance, false, false);
        TrilinosWrappers::SolverGMRES gmres(
          control,
          TrilinosWrappers::SolverGMRES::AdditionalData(false, 200));
        increment = 0;
        try
          {
            gmres.solve(system_matrix, increment, system_rhs, ilu);
            statistics.iterations += control.last_step();
            return;
          }
        catch (const std::exception &)
          {
            // No convergence, or AztecOO's "GMRES Hessenberg
            // ill-conditioned" when the residual is already near
            // round-off (its step count is then meaningless).
            ++statistics.fallbacks;
          }
        factorization->factorize(system_matrix);
        ++statistics.factorizations;
        factorization->vmult(increment, system_rhs);
        return;
      }
    // lagged direct: GMRES preconditioned by the factorisation of an
    // earlier Jacobian. The Jacobian drifts slowly from step to step
    // (density, convection, tau), so a few iterations suffice; it is
    // refactorised when they exceed `refactor_after` or GMRES fails.
    constexpr unsigned int refactor_after = 8, limit = 60;
    for (unsigned int attempt = 0; attempt < 2; ++attempt)
      {
        if (!factorization->valid ||
            factorization->last_iterations > refactor_after || attempt > 0)
          {
            factorization->factorize(system_matrix);
            ++statistics.factorizations;
          }
        SolverControl control(limit, tolerance, false, false);
        SolverGMRES<TrilinosWrappers::MPI::Vector> gmres(
          control,
          SolverGMRES<TrilinosWrappers::MPI::Vector>::AdditionalData(limit +
                                                                     2));
        increment = 0;
        try
          {
            gmres.solve(system_matrix, increment, system_rhs, *factorization);
            factorization->last_iterations = control.last_step();
            statistics.iterations += control.last_step();
            return;
          }
        catch (const SolverControl::NoConvergence &)
          {
            statistics.iterations += control.last_step();
            AssertThrow(attempt == 0,
                        ExcMessage("GMRES preconditioned by a fresh "
                                   "factorisation did not converge."));
          }
      }
  }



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
      if (cell->is_locally_owned())
        for (const unsigned int v : cell->vertex_indices())
          {
            const Point<dim> x = cell->vertex(v);
            const double     s = (x[0] - lower[0]) / tank.cell_size(0),
                         t     = (x[1] - lower[1]) / tank.cell_size(1);
            // Vertices of refined flow cells inside a tank cell are not
            // the tank block's.
            if (cell->level() > 0 && (std::abs(s - std::round(s)) > 1e-6 ||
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
    if (dim != 2 || triangulation.n_global_levels() == 1)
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
      if (cell->is_locally_owned())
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
              sum += ghosted_solution[face->vertex_dof_index(v, d)];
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
      if (cell->is_locally_owned())
        {
          double sum = 0;
          for (const unsigned int v : cell->vertex_indices())
            sum += ghosted_solution[cell->vertex_dof_index(v, dim)];
          // The mean over the tank cell's flow cells (2^-(dim level) of
          // it each).
          pressure[tank.index_of(cell->center())] +=
            std::ldexp(sum / cell->n_vertices(), -dim * cell->level());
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
