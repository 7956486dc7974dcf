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
      if (cell->is_locally_owned())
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
      // The length of (2.43) at rest: the diameter over sqrt(dim).
      double diagonal = 0;
      for (unsigned int d = 0; d < dim; ++d)
        diagonal += tank.cell_size(d) * tank.cell_size(d);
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
    const bool energy_stable = parameters.momentum_form ==
                               SloshingParameters::MomentumForm::energy_stable;
    const double gas_weighting = parameters.energy_stable_gas_weighting;

    if (!assembly_cache.valid)
      build_assembly_cache();
    double *const rhs_values  = system_rhs.trilinos_vector()[0];
    unsigned int  cell_number = 0, cached_cells = 0;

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
          // Each entry receives the cells' contributions in the same order
          // either way: the sums are the same to the bit.
          if (assembly_cache.cell_is_cached[cell_number++])
            {
              double *const *entry =
                &assembly_cache.matrix_entries[cached_cells * n_dofs * n_dofs];
              const int *rhs_entry =
                &assembly_cache.rhs_entries[cached_cells * n_dofs];
              for (unsigned int i = 0; i < n_dofs; ++i)
                {
                  for (unsigned int j = 0; j < n_dofs; ++j)
                    *entry[j] += cell_matrix(i, j);
                  entry += n_dofs;
                  rhs_values[rhs_entry[i]] += cell_rhs(i);
                }
              ++cached_cells;
            }
          else
            constraints.distribute_local_to_global(cell_matrix,
                                                   cell_rhs,
                                                   dof_indices,
                                                   system_matrix,
                                                   system_rhs);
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
