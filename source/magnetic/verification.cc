#include <ferroslosh/core/initial_fluid.h>
#include <ferroslosh/magnetic/verification.h>

#include <deal.II/base/quadrature_lib.h>
#include <deal.II/base/timer.h>

#include <array>
#include <cmath>

namespace ferroslosh
{
  namespace verification
  {
    namespace
    {
      /**
       * Field of a segment from `a` to `b` (along axis `along`, at
       * coordinate a[1 - along] across it) carrying the surface charge
       * `sigma`.
       */
      Tensor<1, 2>
      segment_field(const double       sigma,
                    const Point<2>    &a,
                    const Point<2>    &b,
                    const unsigned int along,
                    const Point<2>    &p)
      {
        const unsigned int across = 1 - along;
        const double       n      = p[across] - a[across]; // normal offset
        const double       s1 = a[along] - p[along], s2 = b[along] - p[along];
        Tensor<1, 2>       H;
        H[across] = (n == 0.) ? 0. :
                                sigma / (2 * numbers::PI) *
                                  (std::atan(s2 / n) - std::atan(s1 / n));
        H[along]  = sigma / (4 * numbers::PI) *
                   (std::log(n * n + s1 * s1) - std::log(n * n + s2 * s2));
        return H;
      }
    } // namespace



    Tensor<1, 2>
    rectangle_magnet_field(const Point<2>     &centre,
                           const Tensor<1, 2> &size,
                           const Tensor<1, 2> &remanent_flux_density,
                           const Point<2>     &p)
    {
      const Tensor<1, 2> M  = remanent_flux_density / vacuum_permeability;
      const double       x1 = centre[0] - 0.5 * size[0];
      const double       x2 = centre[0] + 0.5 * size[0];
      const double       y1 = centre[1] - 0.5 * size[1];
      const double       y2 = centre[1] + 0.5 * size[1];
      Tensor<1, 2>       H;
      H += segment_field(M[0], Point<2>(x2, y1), Point<2>(x2, y2), 1, p);
      H += segment_field(-M[0], Point<2>(x1, y1), Point<2>(x1, y2), 1, p);
      H += segment_field(M[1], Point<2>(x1, y2), Point<2>(x2, y2), 0, p);
      H += segment_field(-M[1], Point<2>(x1, y1), Point<2>(x2, y1), 0, p);
      return H;
    }



    template <int dim>
    StaticMagneticSolve<dim>::StaticMagneticSolve(
      const MPI_Comm             mpi_communicator,
      const HarvesterParameters &parameters)
      : triangulation(mpi_communicator,
                      Triangulation<dim>::limit_level_difference_at_vertices,
                      multigrid_settings<dim>(parameters.magnetics))
      , layout(parameters.geometry, parameters.magnets)
      , tank(layout.tank.get_boundary_points().first,
             layout.tank.get_boundary_points().second,
             parameters.mesh.tank_cells)
    {
      Timer timer;
      create_harvester_mesh(triangulation, layout, parameters.mesh);
      volume_fraction = initial_volume_fractions(tank, parameters.geometry);
      mesh_time       = timer.wall_time();

      timer.restart();
      problem = std::make_unique<MagneticProblem<dim>>(
        mpi_communicator,
        triangulation,
        layout,
        tank,
        parameters.magnets,
        parameters.materials.susceptibility,
        parameters.magnetics);
      problem->setup_dofs();
      problem->assemble_system(volume_fraction);
      setup_time = timer.wall_time();

      timer.restart();
      problem->build_preconditioner();
      preconditioner_time = timer.wall_time();

      timer.restart();
      report     = problem->solve();
      solve_time = timer.wall_time();
    }



    std::string
    scene_text(const std::string &lines)
    {
      return "subsection Output\n"
             "  set Write graphics = false\n"
             "  set Print timing = false\n"
             "end\n" +
             lines;
    }



    namespace
    {
      CaseResult
      result_of(const StaticMagneticSolve<2> &solve,
                const unsigned int            tank_cells,
                const double                  error,
                const double                  second_error)
      {
        return {tank_cells,
                solve.problem->n_dofs(),
                solve.report.iterations,
                error,
                second_error,
                solve.mesh_time + solve.setup_time + solve.preconditioner_time +
                  solve.solve_time};
      }



      // The bar magnet of cases (a) and the Kelvin force: 1.27 x 2.45 cm,
      // B0 = 0.38 T along x, centred at (11, 0) cm beside the tank.
      constexpr std::array<double, 2> bar_centre    = {{0.11, 0.}};
      constexpr std::array<double, 2> bar_size      = {{0.0127, 0.0245}};
      constexpr double                bar_remanence = 0.38;

      std::string
      bar_magnet_text()
      {
        return "subsection Magnets\n"
               "  set Arrangement = explicit\n"
               "  set Centres = " +
               number_to_string(bar_centre[0]) + ", " +
               number_to_string(bar_centre[1]) +
               "\n"
               "  set Sizes = " +
               number_to_string(bar_size[0]) + ", " +
               number_to_string(bar_size[1]) +
               "\n"
               "  set Remanent flux densities = " +
               number_to_string(bar_remanence) +
               ", 0\n"
               "end\n";
      }



      std::string
      tank_cells_text(const unsigned int n)
      {
        return "subsection Mesh\n  set Tank cells = " + std::to_string(n) +
               ", " + std::to_string(n) + "\nend\n";
      }
    } // namespace



    CaseResult
    bar_magnet_case(const MPI_Comm     mpi_communicator,
                    const unsigned int tank_cells,
                    const double       domain_factor)
    {
      const Point<2>     centre(bar_centre[0], bar_centre[1]);
      const Tensor<1, 2> size({bar_size[0], bar_size[1]});
      const Tensor<1, 2> b0({bar_remanence, 0.});
      const auto         parameters = HarvesterParameters::from_string(
        scene_text("subsection Geometry\n"
                           "  set Initial fluid = none\n"
                           "  set Domain factor = " +
                   number_to_string(domain_factor) + "\nend\n" +
                   bar_magnet_text() + tank_cells_text(tank_cells)));
      const StaticMagneticSolve<2> solve(mpi_communicator, parameters);

      // Two lines outside the magnet: towards it along y = 0 through the
      // coil gap, and above it at 7.75 mm from its top face.
      std::vector<Point<2>> points;
      for (unsigned int i = 0; i <= 70; ++i)
        points.emplace_back(0.06 + 0.035 * i / 70., 0.);
      for (unsigned int i = 0; i <= 80; ++i)
        points.emplace_back(0.09 + 0.04 * i / 80., 0.02);
      const auto samples = solve.problem->field_at_points(points);

      double error2 = 0, norm2 = 0, max_error = 0, max_norm = 0;
      for (unsigned int i = 0; i < points.size(); ++i)
        {
          const Tensor<1, 2> exact =
            vacuum_permeability *
            rectangle_magnet_field(centre, size, b0, points[i]);
          const double e = (samples[i].flux_density - exact).norm();
          error2 += e * e;
          norm2 += exact.norm_square();
          max_error = std::max(max_error, e);
          max_norm  = std::max(max_norm, exact.norm());
        }
      return result_of(solve,
                       tank_cells,
                       std::sqrt(error2 / norm2),
                       max_error / max_norm);
    }



    CaseResult
    disk_in_uniform_field_case(const MPI_Comm     mpi_communicator,
                               const unsigned int tank_cells,
                               const double       radius,
                               const std::string &averaging)
    {
      const double chi = 3.52, H0 = 1000.;
      const auto   parameters = HarvesterParameters::from_string(
        scene_text("subsection Geometry\n"
                     "  set Initial fluid = level set\n"
                     "  set Level set = sqrt(x^2 + y^2) - " +
                   number_to_string(radius) +
                   "\n"
                     "end\n"
                     "subsection Magnets\n"
                     "  set Arrangement = none\n"
                     "end\n"
                     "subsection Ferrofluid\n"
                     "  set Susceptibility = 3.52\n"
                     "end\n"
                     "subsection Magnetics\n"
                     "  set Applied field = 1000, 0\n"
                     "  set Susceptibility averaging = " +
                   averaging +
                   "\n"
                     "end\n" +
                   tank_cells_text(tank_cells)));
      const StaticMagneticSolve<2> solve(mpi_communicator, parameters);

      std::vector<Point<2>> points;
      for (int i = -4; i <= 4; ++i)
        for (int j = -4; j <= 4; ++j)
          {
            const Point<2> p(0.5 * radius * i / 4., 0.5 * radius * j / 4.);
            if (p.norm() <= 0.5 * radius + 1e-12)
              points.push_back(p);
          }
      const auto   samples = solve.problem->field_at_points(points);
      const double exact   = 2. / (2. + chi) * H0;
      double       mean = 0, max_error = 0;
      for (const auto &s : samples)
        {
          mean += s.magnetic_field[0] / samples.size();
          max_error =
            std::max(max_error,
                     (s.magnetic_field - Tensor<1, 2>({exact, 0.})).norm() /
                       exact);
        }
      return result_of(solve,
                       tank_cells,
                       std::abs(mean - exact) / exact,
                       max_error);
    }



    CaseResult
    flat_layer_case(const MPI_Comm     mpi_communicator,
                    const unsigned int tank_cells)
    {
      const double chi = 3.52, depth = 0.0254; // 16 cells of the 80 x 80 tank
      const auto   parameters = HarvesterParameters::from_string(
        scene_text("subsection Geometry\n"
                     "  set Initial fluid = flat\n"
                     "  set Fill depth = 0.0254\n"
                     "end\n"
                     "subsection Magnets\n"
                     "  set Arrangement = none\n"
                     "end\n"
                     "subsection Magnetics\n"
                     "  set Applied field = 500, 866.0254037844\n"
                     "end\n" +
                   tank_cells_text(tank_cells)));
      const StaticMagneticSolve<2> solve(mpi_communicator, parameters);

      const double          surface = -0.5 * 0.127 + depth, offset = 1e-9;
      std::vector<Point<2>> points;
      for (const double x : {-0.02, 0., 0.02})
        {
          points.emplace_back(x, surface - offset);
          points.emplace_back(x, surface + offset);
        }
      const auto samples      = solve.problem->field_at_points(points);
      double     normal_error = 0, tangential_error = 0;
      for (unsigned int i = 0; i < points.size(); i += 2)
        {
          const auto &below = samples[i].magnetic_field;
          const auto &above = samples[i + 1].magnetic_field;
          normal_error =
            std::max(normal_error,
                     std::abs((1 + chi) * below[1] / above[1] - 1));
          tangential_error =
            std::max(tangential_error, std::abs(below[0] / above[0] - 1));
        }
      return result_of(solve, tank_cells, normal_error, tangential_error);
    }



    CaseResult
    kelvin_force_case(const MPI_Comm     mpi_communicator,
                      const unsigned int tank_cells)
    {
      const double       chi = 1e-3, depth = 0.0254;
      const Point<2>     centre(bar_centre[0], bar_centre[1]);
      const Tensor<1, 2> size({bar_size[0], bar_size[1]});
      const Tensor<1, 2> b0({bar_remanence, 0.});
      const auto         parameters = HarvesterParameters::from_string(
        scene_text("subsection Geometry\n"
                           "  set Initial fluid = flat\n"
                           "  set Fill depth = 0.0254\n"
                           "end\n"
                           "subsection Ferrofluid\n"
                           "  set Susceptibility = 0.001\n"
                           "end\n" +
                   bar_magnet_text() + tank_cells_text(tank_cells)));
      const StaticMagneticSolve<2> solve(mpi_communicator, parameters);
      const Tensor<1, 2> computed = solve.problem->total_kelvin_force();

      // mu0 chi / 2 oint |H|^2 n ds around the layer, by Gauss quadrature on
      // 64 panels per side.
      const double    x0 = -0.0635, x1 = 0.0635, y0 = -0.0635, y1 = y0 + depth;
      const QGauss<1> gauss(8);
      Tensor<1, 2>    exact;
      const std::array<std::array<double, 6>, 4> sides = {{
        // start x, start y, end x, end y, normal x, normal y
        {{x0, y0, x1, y0, 0., -1.}},
        {{x1, y0, x1, y1, 1., 0.}},
        {{x1, y1, x0, y1, 0., 1.}},
        {{x0, y1, x0, y0, -1., 0.}},
      }};
      for (const auto &side : sides)
        {
          const Point<2>     a(side[0], side[1]), b(side[2], side[3]);
          const Tensor<1, 2> normal({side[4], side[5]});
          for (unsigned int panel = 0; panel < 64; ++panel)
            for (unsigned int q = 0; q < gauss.size(); ++q)
              {
                const double       t = (panel + gauss.point(q)[0]) / 64.;
                const Point<2>     p = a + t * (b - a);
                const Tensor<1, 2> H =
                  rectangle_magnet_field(centre, size, b0, p);
                exact += 0.5 * vacuum_permeability * chi * H.norm_square() *
                         normal * gauss.weight(q) * (b - a).norm() / 64.;
              }
        }
      return result_of(solve,
                       tank_cells,
                       (computed - exact).norm() / exact.norm(),
                       std::abs(computed[0] - exact[0]) / std::abs(exact[0]));
    }



    template class StaticMagneticSolve<2>;
    template class StaticMagneticSolve<3>;
  } // namespace verification
} // namespace ferroslosh
