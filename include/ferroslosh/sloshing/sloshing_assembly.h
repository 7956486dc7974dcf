#ifndef ferroslosh_sloshing_sloshing_assembly_h
#define ferroslosh_sloshing_sloshing_assembly_h

#include <deal.II/base/geometry_info.h>
#include <deal.II/base/tensor.h>
#include <deal.II/base/types.h>

#include <deal.II/lac/full_matrix.h>
#include <deal.II/lac/vector.h>

#include <deal.II/dofs/dof_handler.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <vector>

namespace ferroslosh
{
  using namespace dealii;

  /**
   * The pieces of SloshingProblem::assemble_system(): the Newton system of
   * the weak form (2.35) with its consistent linearisation (appendix B,
   * Eqs. 99-126), written per component with the test and trial functions
   * N_a e_c (velocity) and N_a (pressure), N_a the scalar Q1 function of
   * the cell's vertex a:
   * @f[
   *   \int w \cdot [\rho (\partial_t V + V \cdot \nabla V) - f]
   *   + \int \epsilon(w) : T + \int q \nabla \cdot V
   *   + \sum_e \int (\tau_{SUPG} V \cdot \nabla w + \tau_{PSPG}
   *     \tfrac{1}{\rho} \nabla q) \cdot [\rho (\partial_t V + V \cdot
   *     \nabla V) - \nabla \cdot T - f]
   *   + \sum_e \int \tau_{LSIC} \nabla \cdot w\, \rho \nabla \cdot V = 0,
   * @f]
   * with the body force f of (2.37), the energy-stable inertia term and
   * the semi-implicit surface tension on top.
   *
   * The data: StepCoefficients (the same for every cell of a step),
   * ScratchData (the shape functions and the cell's nodal fields),
   * PointValues (everything the terms need at one quadrature point) and
   * CopyData (the cell's matrix, right-hand side and DoF indices). The
   * terms: one small inline function per term of (2.35), each giving the
   * term's contribution to one entry at one quadrature point before the
   * weight JxW. assemble_point() adds them up entry by entry in one loop
   * over (a, b), in the order and with the parentheses of the single
   * expression they replaced, so the sums are the same to the bit; a loop
   * over the cell per term would change the order of the additions. All
   * of them are forced inline (DEAL_II_ALWAYS_INLINE): GCC at -O2 left
   * assemble_point() and evaluate_point() as calls, PointValues then lived
   * in memory and was reloaded after every store into the cell matrix, and
   * the assembly took about 16 % longer than the single loop it replaced.
   */
  namespace SloshingAssembly
  {
    /** Q1 in dim dimensions: the cell's vertices are its nodes. */
    template <int dim>
    constexpr unsigned int n_nodes = GeometryInfo<dim>::vertices_per_cell;

    /** The coefficients of one assembly, the same on every cell. */
    template <int dim>
    struct StepCoefficients
    {
      /** dt: the tau_SUPG of (2.40) and d rho/dt. */
      double time_step = 0;
      /** beta dt = d v_{n+1} / d a_{n+1} of the time integrator. */
      double beta_dt = 0;
      /** alpha_m = d a_{n+alpha_m} / d a_{n+1} (1 for the theta scheme). */
      double alpha_m = 1;
      /** The densities and viscosities of the ferrofluid (1) and gas (2). */
      double rho_1 = 0, rho_2 = 0, eta_1 = 0, eta_2 = 0;
      /** The surface tension sigma (semi-implicit form). */
      double sigma = 0;
      /** The acceleration of (2.37) at t + dt: -g plus the shaker's
       * -x_b'' along x plus Flow/Body acceleration. */
      Tensor<1, dim> acceleration;
      /** Flow/Body force form = interface: rho and eta from the nodal
       * H(x), the body force as rho_2 a plus an interfacial force. */
      bool interfacial_body_force = false;
      /** Flow/Surface tension integration = semi-implicit. */
      bool implicit_tension = false;
      /** Flow/Momentum form = energy-stable. */
      bool energy_stable = false;
      /** Flow/Energy-stable gas weighting k: the weight (1 - H)^k. */
      double gas_weighting = 0;
    };

    /**
     * The shape functions of a flow cell and the cell's nodal fields.
     * Every flow cell is the rectangle of the first one scaled by a power
     * of two (Mesh/Wall refinement), so one FEValues on the first cell
     * serves all of them: N_a at the quadrature points, the gradients and
     * weights scaled to the cell's refinement by set_refinement() (both in
     * sloshing_assembly.cc). The nodal fields and the cell's coefficients
     * are filled by SloshingProblem::reinit_scratch().
     */
    template <int dim>
    struct ScratchData
    {
      static constexpr unsigned int n = n_nodes<dim>;

      /** Shape functions of the flow cell @p reference, refined
       * @p reference_refinement times inside its tank cell
       * (TankCellMap::refinement()); @p cell_h: the element length (2.43)
       * at rest on an unrefined tank cell. */
      ScratchData(
        const typename DoFHandler<dim>::active_cell_iterator &reference,
        const unsigned int reference_refinement,
        const double       cell_h);

      /** Scale the gradients and weights to a cell @p refinement times
       * refined inside its tank cell (exact powers of two). */
      void
      set_refinement(const int refinement);

      /** Local DoF index of velocity component c at node a, and of the
       * pressure at node a. */
      std::array<std::array<unsigned int, n>, dim> u_index;
      std::array<unsigned int, n>                  p_index;

      std::vector<std::array<double, n>>         N;
      std::vector<std::array<Tensor<1, dim>, n>> G, G_reference;
      std::vector<double>                        JxW, JxW_reference;
      int                                        reference_refinement = 0;
      int                                        current_refinement   = -1;
      /** The element length at rest, of the first cell and of this one. */
      double reference_h = 0, current_h = 0;

      /** The cell's nodal velocity, inertia acceleration, pressure and
       * the tension velocity v*. */
      std::array<Tensor<1, dim>, n> U, Udot, U_tension;
      std::array<double, n>         P;
      /** H(f) at the nodes now (when need_H) and before the step (when
       * previous_H). */
      std::array<double, n> H_vertex, H_previous;

      /** The cell's mixture density and viscosity (2.38)-(2.39) and the
       * density before the step (energy-stable volume form). */
      double rho_cell = 0, eta_cell = 0, previous_rho_cell = 0;
      /** The cell-wise body force of (2.37): rho a (rho_2 a in the
       * interface form) plus the driver's per-cell force. */
      Tensor<1, dim> cell_force;
      /** The interfacial forces' coefficient c_K of c_K grad H(x): sigma
       * kappa_K - phi_K - (rho_1 - rho_2)(a . x_Gamma). */
      double coefficient = 0;
      /** Whether the terms need H(x), whether it varies on the cell,
       * whether the cell takes the semi-implicit tension, and whether
       * H before the step is needed. */
      bool need_H = false, H_varies = false, cell_tension = false,
           previous_H = false;
    };

    /** What the terms of (2.35) need at one quadrature point. */
    template <int dim>
    struct PointValues
    {
      static constexpr unsigned int n = n_nodes<dim>;

      /** N_a, grad N_a and JxW. */
      std::array<double, n>         N;
      std::array<Tensor<1, dim>, n> G;
      double                        JxW = 0;

      /** v, the inertia's acceleration, p and their gradients; H(x) now
       * and before the step. */
      Tensor<1, dim> V, A, grad_p, grad_H;
      Tensor<2, dim> grad_V;
      double         p = 0, H = 0, H_previous = 0, div_V = 0;

      /** rho, eta, nu = eta / rho. */
      double rho = 0, eta = 0, nu = 0;
      /** The body force f of (2.37). */
      Tensor<1, dim> force;

      /** s_a = v . grad N_a, the element length (2.43), tau_SUPG =
       * tau_PSPG (2.40)-(2.41), tau_LSIC rho (2.42), tau / rho. */
      std::array<double, n> s;
      double                h = 0, tau = 0, lsic = 0, tau_rho = 0;

      /** Semi-implicit surface tension: dt sigma |grad H|, the tangential
       * projections (I - n n) grad N_a and grad (v - v*). */
      double                        tension_weight = 0;
      std::array<Tensor<1, dim>, n> PG;
      Tensor<2, dim>                grad_slip;

      /** The energy-stable form: (1 - H)^k max(c, 0), (1 - H)^k and grad
       * rho. */
      double         mass_residual = 0, mass_weight = 1;
      Tensor<1, dim> grad_rho;

      /** rho (a + grad v v) and the strong momentum residual (the viscous
       * term vanishes for Q1). */
      Tensor<1, dim> inertia, strong;
    };

    /** The cell's matrix, right-hand side and DoF indices. */
    struct CopyData
    {
      explicit CopyData(const unsigned int n_dofs)
        : cell_matrix(n_dofs, n_dofs)
        , cell_rhs(n_dofs)
        , dof_indices(n_dofs)
      {
      }

      FullMatrix<double>                   cell_matrix;
      Vector<double>                       cell_rhs;
      std::vector<types::global_dof_index> dof_indices;
    };



    /** @name The values at a quadrature point */
    /** @{ */

    /** v, a, p, H and their gradients at quadrature point @p q. */
    template <int dim>
    DEAL_II_ALWAYS_INLINE inline void
    interpolate_fields(const ScratchData<dim> &scratch,
                       const unsigned int      q,
                       PointValues<dim>       &point)
    {
      point.N   = scratch.N[q];
      point.G   = scratch.G[q];
      point.JxW = scratch.JxW[q];
      for (unsigned int a = 0; a < n_nodes<dim>; ++a)
        {
          point.V += point.N[a] * scratch.U[a];
          point.A += point.N[a] * scratch.Udot[a];
          point.p += point.N[a] * scratch.P[a];
          point.grad_p += scratch.P[a] * point.G[a];
          point.grad_V += outer_product(scratch.U[a], point.G[a]);
          if (scratch.need_H)
            {
              point.H += point.N[a] * scratch.H_vertex[a];
              point.grad_H += scratch.H_vertex[a] * point.G[a];
            }
          if (scratch.previous_H)
            point.H_previous += point.N[a] * scratch.H_previous[a];
        }
      point.div_V = trace(point.grad_V);
    }

    /**
     * rho and eta: (2.38)-(2.39) of the cell, or in the interface form
     * from the same bilinear H(x) the interfacial force uses. A cell-wise
     * eta over the nodal rho reaches eta_1 / rho_2 in gas corners of
     * interface cells, a kinematic viscosity 1000x that of either fluid,
     * which the trapezoidal rule cannot damp (the 48 mPa s sloshing run
     * blew up with it).
     */
    template <int dim>
    DEAL_II_ALWAYS_INLINE inline void
    mixture_properties(const StepCoefficients<dim> &step,
                       const ScratchData<dim>      &scratch,
                       PointValues<dim>            &point)
    {
      point.rho = step.interfacial_body_force ?
                    step.rho_2 + (step.rho_1 - step.rho_2) * point.H :
                    scratch.rho_cell;
      point.eta = step.interfacial_body_force ?
                    step.eta_2 + (step.eta_1 - step.eta_2) * point.H :
                    scratch.eta_cell;
      point.nu  = point.eta / point.rho;
    }

    /**
     * The body force f of (2.37): gravity, the excitation and the driver's
     * per-cell force (the Kelvin force in its volume form), plus the
     * interfacial forces c_K grad H(x) (surface tension, the Kelvin force
     * and the body force in their interface forms).
     */
    template <int dim>
    DEAL_II_ALWAYS_INLINE inline void
    body_force(const ScratchData<dim> &scratch, PointValues<dim> &point)
    {
      point.force = scratch.cell_force;
      if (scratch.H_varies)
        point.force += scratch.coefficient * point.grad_H;
    }

    /**
     * tau_SUPG = tau_PSPG (2.40)-(2.41) and tau_LSIC rho (2.42), with the
     * element length (2.43) from the scalar shape functions, Re_e (2.44)
     * and z(Re_e) (2.45); s_a = v . grad N_a.
     */
    template <int dim>
    DEAL_II_ALWAYS_INLINE inline void
    stabilization_parameters(const StepCoefficients<dim> &step,
                             const ScratchData<dim>      &scratch,
                             PointValues<dim>            &point)
    {
      const double speed = point.V.norm();
      double       sum   = 0;
      for (unsigned int a = 0; a < n_nodes<dim>; ++a)
        {
          point.s[a] = point.V * point.G[a];
          sum += std::abs(point.s[a]);
        }
      point.h = speed > 1e-12 && sum > 0 ? 2 * speed / sum : scratch.current_h;
      const double h        = point.h;
      point.tau             = 1. / std::sqrt(std::pow(2. / step.time_step, 2) +
                                 std::pow(2. * speed / h, 2) +
                                 std::pow(4. * point.nu / (h * h), 2));
      const double reynolds = speed * h / (2 * point.nu);
      point.lsic =
        0.5 * h * speed * (reynolds <= 3 ? reynolds / 3 : 1.) * point.rho;
      point.tau_rho = point.tau / point.rho;
    }

    /** Semi-implicit surface tension: the weight dt sigma |grad H|, the
     * tangential projections (I - n n) grad N_a, n = grad H / |grad H|,
     * and grad (v - v*). */
    template <int dim>
    DEAL_II_ALWAYS_INLINE inline void
    surface_tension_projection(const StepCoefficients<dim> &step,
                               const ScratchData<dim>      &scratch,
                               PointValues<dim>            &point)
    {
      if (!scratch.cell_tension || !(point.grad_H.norm() > 0))
        return;
      const double         magnitude = point.grad_H.norm();
      const Tensor<1, dim> n         = point.grad_H / magnitude;
      point.tension_weight           = step.time_step * step.sigma * magnitude;
      point.grad_slip                = point.grad_V;
      for (unsigned int a = 0; a < n_nodes<dim>; ++a)
        {
          point.PG[a] = point.G[a] - (n * point.G[a]) * n;
          point.grad_slip -= outer_product(scratch.U_tension[a], point.G[a]);
        }
    }

    /**
     * The energy-stable form. With the advective inertia alone, d/dt int
     * rho |v|^2 / 2 is the work of the forces plus int c |v|^2 / 2, c = d
     * rho/dt + div(rho v) (with v . n = 0 at the walls): where the
     * discrete density does not move with the discrete velocity, c != 0,
     * and where c > 0 the kinetic energy grows by itself. (1/2) max(c, 0)
     * v removes that source and keeps the sink (c < 0); it vanishes where
     * the flow carries its density, so the form stays consistent. Here:
     * max(c, 0) weighted by (1 - H)^k (Flow/Energy-stable gas weighting).
     */
    template <int dim>
    DEAL_II_ALWAYS_INLINE inline void
    energy_stable_source(const StepCoefficients<dim> &step,
                         const ScratchData<dim>      &scratch,
                         PointValues<dim>            &point)
    {
      if (!step.energy_stable)
        return;
      double rho_rate = 0;
      if (step.interfacial_body_force)
        {
          point.grad_rho = (step.rho_1 - step.rho_2) * point.grad_H;
          if (scratch.previous_H)
            rho_rate = (step.rho_1 - step.rho_2) *
                       (point.H - point.H_previous) / step.time_step;
        }
      else
        rho_rate =
          (scratch.rho_cell - scratch.previous_rho_cell) / step.time_step;
      point.mass_residual =
        std::max(rho_rate + point.rho * point.div_V + point.grad_rho * point.V,
                 0.);
      if (step.gas_weighting > 0 && step.interfacial_body_force)
        point.mass_weight =
          std::pow(std::clamp(1 - point.H, 0., 1.), step.gas_weighting);
      point.mass_residual *= point.mass_weight;
    }

    /** All of PointValues at quadrature point @p q. */
    template <int dim>
    DEAL_II_ALWAYS_INLINE inline PointValues<dim>
    evaluate_point(const StepCoefficients<dim> &step,
                   const ScratchData<dim>      &scratch,
                   const unsigned int           q)
    {
      PointValues<dim> point;
      interpolate_fields(scratch, q, point);
      mixture_properties(step, scratch, point);
      body_force(scratch, point);
      stabilization_parameters(step, scratch, point);
      surface_tension_projection(step, scratch, point);
      energy_stable_source(step, scratch, point);
      point.inertia = point.rho * (point.A + point.grad_V * point.V);
      point.strong  = point.inertia + point.grad_p - point.force;
      return point;
    }

    /** @} */



    /**
     * @name The residual: the terms of (2.35) at (v, p), tested with N_a
     * e_c (momentum) and N_a (continuity), before JxW.
     */
    /** @{ */

    /** Inertia and advection, the w . rho (dv/dt + v . grad v) of (2.35):
     * rho (a + grad v v), a the integrator's acceleration. */
    template <int dim>
    DEAL_II_ALWAYS_INLINE inline double
    inertia_residual(const PointValues<dim> &point, const unsigned int c)
    {
      return point.inertia[c];
    }

    /** The body force, the -w . f of (2.35), f of (2.37); subtracted. */
    template <int dim>
    DEAL_II_ALWAYS_INLINE inline double
    body_force_residual(const PointValues<dim> &point, const unsigned int c)
    {
      return point.force[c];
    }

    /** The energy-stable form's (1/2) max(c, 0) v. */
    template <int dim>
    DEAL_II_ALWAYS_INLINE inline double
    energy_stable_residual(const PointValues<dim> &point, const unsigned int c)
    {
      return 0.5 * point.mass_residual * point.V[c];
    }

    /** The pressure part of epsilon(w) : T, T of (2.36): p div w;
     * subtracted. */
    template <int dim>
    DEAL_II_ALWAYS_INLINE inline double
    pressure_residual(const PointValues<dim> &point,
                      const unsigned int      a,
                      const unsigned int      c)
    {
      return point.p * point.G[a][c];
    }

    /** The viscous part of epsilon(w) : T: eta grad w : (grad v + grad
     * v^T). */
    template <int dim>
    DEAL_II_ALWAYS_INLINE inline double
    viscous_residual(const PointValues<dim> &point,
                     const unsigned int      a,
                     const unsigned int      c)
    {
      double viscous = 0;
      for (unsigned int n = 0; n < dim; ++n)
        viscous += point.G[a][n] * (point.grad_V[c][n] + point.grad_V[n][c]);
      return point.eta * viscous;
    }

    /** SUPG: tau_SUPG (v . grad w) . r, r the strong momentum residual. */
    template <int dim>
    DEAL_II_ALWAYS_INLINE inline double
    supg_residual(const PointValues<dim> &point,
                  const unsigned int      a,
                  const unsigned int      c)
    {
      return point.tau * point.s[a] * point.strong[c];
    }

    /** LSIC: tau_LSIC div w rho div v. */
    template <int dim>
    DEAL_II_ALWAYS_INLINE inline double
    lsic_residual(const PointValues<dim> &point,
                  const unsigned int      a,
                  const unsigned int      c)
    {
      return point.lsic * point.G[a][c] * point.div_V;
    }

    /** Semi-implicit surface tension: dt sigma |grad H| grad_s (v - v*) :
     * grad_s w. */
    template <int dim>
    DEAL_II_ALWAYS_INLINE inline double
    surface_tension_residual(const PointValues<dim> &point,
                             const unsigned int      a,
                             const unsigned int      c)
    {
      return point.tension_weight * (point.grad_slip[c] * point.PG[a]);
    }

    /** Continuity, the q div v of (2.35). */
    template <int dim>
    DEAL_II_ALWAYS_INLINE inline double
    continuity_residual(const PointValues<dim> &point, const unsigned int a)
    {
      return point.N[a] * point.div_V;
    }

    /** PSPG: tau_PSPG (1/rho) grad q . r. */
    template <int dim>
    DEAL_II_ALWAYS_INLINE inline double
    pspg_residual(const PointValues<dim> &point, const unsigned int a)
    {
      return point.tau_rho * (point.G[a] * point.strong);
    }

    /** @} */



    /**
     * @name The Jacobian: the derivatives of the terms above with respect
     * to a_{n+1} (velocity trial N_b e_d: d v / d a = beta dt) and p
     * (trial N_b), tau frozen, before JxW.
     */
    /** @{ */

    /** The SUPG test function of the momentum equation, N_a + tau s_a. */
    template <int dim>
    DEAL_II_ALWAYS_INLINE inline double
    supg_test_function(const PointValues<dim> &point, const unsigned int a)
    {
      return point.N[a] + point.tau * point.s[a];
    }

    /** Inertia: the time integrator's weight alpha_m N_b of d a / d
     * a_{n+1}. */
    template <int dim>
    DEAL_II_ALWAYS_INLINE inline double
    time_derivative_weight(const StepCoefficients<dim> &step,
                           const PointValues<dim>      &point,
                           const unsigned int           b)
    {
      return step.alpha_m * point.N[b];
    }

    /** Advection: the part beta dt v . grad N_b of the derivative of v .
     * grad v. */
    template <int dim>
    DEAL_II_ALWAYS_INLINE inline double
    advection_weight(const StepCoefficients<dim> &step,
                     const PointValues<dim>      &point,
                     const unsigned int           b)
    {
      return step.beta_dt * point.s[b];
    }

    /** Inertia and advection tested with @p supg_test: rho ((alpha_m N_b
     * + beta dt v . grad N_b) delta_cd + beta dt (grad v)_cd N_b), the
     * second part the linearisation of the advection. */
    template <int dim>
    DEAL_II_ALWAYS_INLINE inline double
    inertia_advection_jacobian(const StepCoefficients<dim> &step,
                               const PointValues<dim>      &point,
                               const double                 supg_test,
                               const double                 transport,
                               const unsigned int           b,
                               const unsigned int           c,
                               const unsigned int           d)
    {
      return supg_test * point.rho *
             ((c == d ? transport : 0.) +
              step.beta_dt * point.grad_V[c][d] * point.N[b]);
    }

    /** Viscous: eta beta dt (grad N_a . grad N_b delta_cd + (grad N_a)_d
     * (grad N_b)_c); @p GaGb = grad N_a . grad N_b. */
    template <int dim>
    DEAL_II_ALWAYS_INLINE inline double
    viscous_jacobian(const StepCoefficients<dim> &step,
                     const PointValues<dim>      &point,
                     const double                 GaGb,
                     const unsigned int           a,
                     const unsigned int           b,
                     const unsigned int           c,
                     const unsigned int           d)
    {
      return point.eta * step.beta_dt *
             ((c == d ? GaGb : 0.) + point.G[a][d] * point.G[b][c]);
    }

    /** LSIC: tau_LSIC rho beta dt (grad N_a)_c (grad N_b)_d. */
    template <int dim>
    DEAL_II_ALWAYS_INLINE inline double
    lsic_jacobian(const StepCoefficients<dim> &step,
                  const PointValues<dim>      &point,
                  const unsigned int           a,
                  const unsigned int           b,
                  const unsigned int           c,
                  const unsigned int           d)
    {
      return point.lsic * step.beta_dt * point.G[a][c] * point.G[b][d];
    }

    /** SUPG: the derivative of its test function v . grad w, tau beta dt
     * (grad N_a)_d N_b r_c (its derivative of r is in the other terms'
     * @p supg_test). */
    template <int dim>
    DEAL_II_ALWAYS_INLINE inline double
    supg_jacobian(const StepCoefficients<dim> &step,
                  const PointValues<dim>      &point,
                  const unsigned int           a,
                  const unsigned int           b,
                  const unsigned int           c,
                  const unsigned int           d)
    {
      return point.tau * step.beta_dt * point.G[a][d] * point.strong[c] *
             point.N[b];
    }

    /** The energy-stable form: the derivative of (1/2) (1 - H)^k max(c,
     * 0) v, where c > 0. */
    template <int dim>
    DEAL_II_ALWAYS_INLINE inline double
    energy_stable_jacobian(const StepCoefficients<dim> &step,
                           const PointValues<dim>      &point,
                           const unsigned int           a,
                           const unsigned int           b,
                           const unsigned int           c,
                           const unsigned int           d)
    {
      return 0.5 * point.N[a] * step.beta_dt *
             (point.mass_weight *
                (point.rho * point.G[b][d] + point.grad_rho[d] * point.N[b]) *
                point.V[c] +
              (c == d ? point.mass_residual * point.N[b] : 0.));
    }

    /** Semi-implicit surface tension, the diagonal c = d: dt sigma |grad
     * H| beta dt (I - n n) grad N_a . grad N_b. */
    template <int dim>
    DEAL_II_ALWAYS_INLINE inline double
    surface_tension_jacobian(const StepCoefficients<dim> &step,
                             const PointValues<dim>      &point,
                             const unsigned int           a,
                             const unsigned int           b)
    {
      return point.tension_weight * step.beta_dt * (point.PG[a] * point.G[b]);
    }

    /** SUPG, pressure trial: tau s_a (grad N_b)_c. */
    template <int dim>
    DEAL_II_ALWAYS_INLINE inline double
    supg_pressure_jacobian(const PointValues<dim> &point,
                           const unsigned int      a,
                           const unsigned int      b,
                           const unsigned int      c)
    {
      return point.tau * point.s[a] * point.G[b][c];
    }

    /** Pressure, -p div w: N_b (grad N_a)_c; subtracted. */
    template <int dim>
    DEAL_II_ALWAYS_INLINE inline double
    pressure_jacobian(const PointValues<dim> &point,
                      const unsigned int      a,
                      const unsigned int      b,
                      const unsigned int      c)
    {
      return point.N[b] * point.G[a][c];
    }

    /** PSPG, velocity trial: tau ((grad N_a)_d (alpha_m N_b + beta dt v .
     * grad N_b) + beta dt N_b grad N_a . (grad v)_{.d}) (the 1/rho of the
     * test function cancels the rho of the inertia). */
    template <int dim>
    DEAL_II_ALWAYS_INLINE inline double
    pspg_jacobian(const StepCoefficients<dim> &step,
                  const PointValues<dim>      &point,
                  const double                 transport,
                  const unsigned int           a,
                  const unsigned int           b,
                  const unsigned int           d)
    {
      double dV = 0;
      for (unsigned int m = 0; m < dim; ++m)
        dV += point.G[a][m] * point.grad_V[m][d];
      return point.tau *
             (point.G[a][d] * transport + step.beta_dt * point.N[b] * dV);
    }

    /** Continuity, velocity trial: N_a beta dt (grad N_b)_d. */
    template <int dim>
    DEAL_II_ALWAYS_INLINE inline double
    continuity_jacobian(const StepCoefficients<dim> &step,
                        const PointValues<dim>      &point,
                        const unsigned int           a,
                        const unsigned int           b,
                        const unsigned int           d)
    {
      return point.N[a] * step.beta_dt * point.G[b][d];
    }

    /** PSPG, pressure trial: (tau / rho) grad N_a . grad N_b. */
    template <int dim>
    DEAL_II_ALWAYS_INLINE inline double
    pspg_pressure_jacobian(const PointValues<dim> &point, const double GaGb)
    {
      return point.tau_rho * GaGb;
    }

    /** @} */



    /**
     * Add the residual (to the right-hand side, negated) and the Jacobian
     * of all terms at one quadrature point to @p copy. Each entry is the
     * sum of its terms in one fixed order, the order of the single
     * expression this replaced (the sums are the same to the bit).
     */
    template <int dim>
    DEAL_II_ALWAYS_INLINE inline void
    assemble_point(const StepCoefficients<dim> step,
                   const ScratchData<dim>     &scratch,
                   const PointValues<dim>     &point,
                   CopyData                   &copy)
    {
      constexpr unsigned int n = n_nodes<dim>;
      // Local copies (step too, taken by value): the stores into the cell
      // matrix cannot alias them, so they stay in registers.
      const std::array<std::array<unsigned int, n>, dim> u_index =
        scratch.u_index;
      const std::array<unsigned int, n> p_index = scratch.p_index;
      const double                      w       = point.JxW;

      for (unsigned int a = 0; a < n; ++a)
        {
          // Momentum, test N_a e_c (with SUPG).
          for (unsigned int c = 0; c < dim; ++c)
            {
              double residual =
                point.N[a] *
                  (inertia_residual(point, c) - body_force_residual(point, c) +
                   energy_stable_residual(point, c)) -
                pressure_residual(point, a, c) + viscous_residual(point, a, c) +
                supg_residual(point, a, c) + lsic_residual(point, a, c);
              if (point.tension_weight > 0)
                residual += surface_tension_residual(point, a, c);
              copy.cell_rhs(u_index[c][a]) -= residual * w;
            }
          // Continuity with PSPG, test N_a.
          copy.cell_rhs(p_index[a]) -=
            (continuity_residual(point, a) + pspg_residual(point, a)) * w;

          const double supg_test = supg_test_function(point, a);
          for (unsigned int b = 0; b < n; ++b)
            {
              const double transport = time_derivative_weight(step, point, b) +
                                       advection_weight(step, point, b);
              const double GaGb = point.G[a] * point.G[b];
              for (unsigned int c = 0; c < dim; ++c)
                {
                  const unsigned int i = u_index[c][a];
                  // Velocity test, velocity trial.
                  for (unsigned int d = 0; d < dim; ++d)
                    {
                      double entry =
                        inertia_advection_jacobian(step,
                                                   point,
                                                   supg_test,
                                                   transport,
                                                   b,
                                                   c,
                                                   d) +
                        viscous_jacobian(step, point, GaGb, a, b, c, d) +
                        lsic_jacobian(step, point, a, b, c, d) +
                        supg_jacobian(step, point, a, b, c, d);
                      if (point.mass_residual > 0)
                        entry +=
                          energy_stable_jacobian(step, point, a, b, c, d);
                      if (c == d && point.tension_weight > 0)
                        entry += surface_tension_jacobian(step, point, a, b);
                      copy.cell_matrix(i, u_index[d][b]) += entry * w;
                    }
                  // Velocity test, pressure trial.
                  copy.cell_matrix(i, p_index[b]) +=
                    (supg_pressure_jacobian(point, a, b, c) -
                     pressure_jacobian(point, a, b, c)) *
                    w;
                }
              // Pressure test (PSPG and continuity), velocity trial.
              for (unsigned int d = 0; d < dim; ++d)
                copy.cell_matrix(p_index[a], u_index[d][b]) +=
                  (pspg_jacobian(step, point, transport, a, b, d) +
                   continuity_jacobian(step, point, a, b, d)) *
                  w;
              // Pressure test, pressure trial.
              copy.cell_matrix(p_index[a], p_index[b]) +=
                pspg_pressure_jacobian(point, GaGb) * w;
            }
        }
    }
  } // namespace SloshingAssembly
} // namespace ferroslosh

#endif
