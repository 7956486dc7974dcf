// The time integration of the one-fluid solver on start-up Poiseuille flow:
// a channel periodic in x with no-slip walls at y = -a and a, at rest at
// t = 0 when a body acceleration G is switched on. Exact:
//   u(y, t) = G/(2 nu) (a^2 - y^2)
//             - sum_k c_k cos(l_k y) exp(-nu l_k^2 t),
//   l_k = (2k+1) pi / (2a),  c_k = 2 G (-1)^k / (nu a l_k^3).
// On a fixed mesh (32 cells across) the solution at T = a^2 / (4 nu) is
// computed with 8, 16, 32, 64 steps, for the theta scheme with the
// integration parameter 1 (backward Euler) and 0.5 (trapezoidal), and for
// generalized alpha with the spectral radius at infinity 0.5 and 0. The
// differences between successive step sizes remove the spatial error and
// give the temporal order (expected 1, then 2 for the other three); the
// error against the exact profile of the finest run shows where the
// spatial error takes over.

#include <ferroslosh/core/harvester_mesh.h>
#include <ferroslosh/core/parameters.h>
#include <ferroslosh/sloshing/sloshing_problem.h>

#include <deal.II/base/mpi.h>

#include <cmath>
#include <sstream>
#include <string>
#include <utility>

#include "../tests.h"
#include "periodic_channel.h"

using namespace ferroslosh;
using dealii::deallog;

namespace
{
  constexpr unsigned int n_across = 32;

  // The x velocity at the middle vertex column, bottom to top.
  std::vector<double>
  run(const SloshingParameters::TimeIntegration scheme,
      const double                              value,
      const unsigned int                        steps,
      const double                              end_time)
  {
    const double       a = 0.01;
    MaterialParameters materials; // EFH3: 1420 kg/m^3, 0.012 Pa s
    SloshingParameters parameters = channel_flow_parameters();
    parameters.time_integration   = scheme;
    if (scheme == SloshingParameters::TimeIntegration::theta)
      parameters.integration_parameter = value;
    else
      parameters.spectral_radius = value;

    const Point<2>                          lower(-a, -a), upper(a, a);
    parallel::distributed::Triangulation<2> triangulation(MPI_COMM_WORLD);
    make_periodic_channel(triangulation, lower, upper, n_across);
    const TankBlock<2> tank(lower, upper, {2, n_across});

    SloshingProblem<2> flow(MPI_COMM_WORLD,
                            triangulation,
                            tank,
                            materials,
                            parameters);
    flow.setup_dofs();
    const std::vector<double> full(tank.n_cells(), 1.);
    const double              dt = end_time / steps;
    for (unsigned int step = 0; step < steps; ++step)
      flow.advance(step * dt, dt, full, {});

    const auto          v = flow.vertex_velocities();
    std::vector<double> u(n_across + 1);
    for (unsigned int j = 0; j <= n_across; ++j)
      u[j] = v[1 + 3 * j][0];
    return u;
  }

  // The L2 norm over (-a, a) of the piecewise linear profile u minus g(y).
  template <typename Function>
  double
  l2_norm(const std::vector<double> &u, const Function &g)
  {
    const double a = 0.01, dy = 2 * a / n_across;
    const double gauss[3]   = {-std::sqrt(0.6), 0., std::sqrt(0.6)};
    const double weights[3] = {5. / 9, 8. / 9, 5. / 9};
    double       sum        = 0;
    for (unsigned int j = 0; j < n_across; ++j)
      for (unsigned int q = 0; q < 3; ++q)
        {
          const double s = 0.5 * (1 + gauss[q]);
          const double y = -a + (j + s) * dy;
          sum += 0.5 * weights[q] * dy *
                 std::pow((1 - s) * u[j] + s * u[j + 1] - g(y), 2);
        }
    return std::sqrt(sum);
  }
} // namespace

int
main(int argc, char *argv[])
{
  Utilities::MPI::MPI_InitFinalize mpi(argc, argv, 1);
  initlog();
  const double       a = 0.01, G = 0.01;
  MaterialParameters materials;
  const double       nu =
    materials.ferrofluid_viscosity / materials.ferrofluid_density;
  const double end_time = a * a / (4 * nu);
  const auto   exact    = [&](const double y) {
    double u = G / (2 * nu) * (a * a - y * y);
    for (unsigned int k = 0; k < 200; ++k)
      {
        const double l = (2 * k + 1) * numbers::PI / (2 * a);
        const double c = 2 * G * (k % 2 == 0 ? 1. : -1.) / (nu * a * l * l * l);
        u -= c * std::cos(l * y) * std::exp(-nu * l * l * end_time);
      }
    return u;
  };
  const double norm = l2_norm(std::vector<double>(n_across + 1, 0.),
                              [&](const double y) { return exact(y); });
  deallog << "T = " << end_time << " s, " << n_across
          << " cells across, |u_exact(T)| = " << norm << std::endl;

  using TimeIntegration = SloshingParameters::TimeIntegration;
  const std::pair<TimeIntegration, double> schemes[] = {
    {TimeIntegration::theta, 1.},
    {TimeIntegration::theta, 0.5},
    {TimeIntegration::generalized_alpha, 0.5},
    {TimeIntegration::generalized_alpha, 0.}};
  for (const auto &[scheme, value] : schemes)
    {
      std::vector<std::vector<double>> solutions;
      for (const unsigned int steps : {8u, 16u, 32u, 64u})
        solutions.push_back(run(scheme, value, steps, end_time));
      std::ostringstream label;
      label << option_name(scheme) << " " << value;
      double previous = 0;
      for (unsigned int i = 0; i + 1 < solutions.size(); ++i)
        {
          std::vector<double> difference(n_across + 1);
          for (unsigned int j = 0; j <= n_across; ++j)
            difference[j] = solutions[i][j] - solutions[i + 1][j];
          const double change =
            l2_norm(difference, [](const double) { return 0.; }) / norm;
          deallog << label.str() << ": steps " << (8u << i) << " -> "
                  << (16u << i) << ", relative change " << change;
          if (previous > 0)
            deallog << ", temporal order " << std::log2(previous / change);
          deallog << std::endl;
          previous = change;
        }
      deallog << label.str() << ": 64 steps, relative error against "
              << "the exact profile " << l2_norm(solutions.back(), exact) / norm
              << std::endl;
    }
}
