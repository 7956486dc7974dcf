// benchmarks/magnetics: accuracy against cost of the magnetic problem.
//  (a) one bar magnet against its closed-form field: B error on two lines,
//      tank cells 10 ... 160, domain factors 10 and 20;
//  (b) a disk of chi = 3.52 in a uniform field, R = 4 cm and 2 cm, harmonic
//      (Eq. 2.29) and arithmetic (Eq. 2.27) averaging;
//  (c) the re-solve after the fluid moves by one time step (a few interface
//      cells change chi): incremental matrix update, AMG kept, warm start,
//      against a cold solve (DoFs, assembly, AMG set-up, solve);
//  (d) AMG against the geometric multigrid on tank meshes 20 ... 160: cold
//      CG iterations and time, warm re-solves and their flux-change error.
// Prints tables (resolution, DoFs, iterations, error, observed order, wall
// time, memory). See benchmarks/magnetics/README.md.

#include <ferroslosh/core/initial_fluid.h>
#include <ferroslosh/magnetic/verification.h>

#include <deal.II/base/mpi.h>
#include <deal.II/base/timer.h>
#include <deal.II/base/utilities.h>

#include <cmath>
#include <iomanip>
#include <iostream>
#include <sstream>

using namespace ferroslosh;

namespace
{
  double
  memory_MB()
  {
    Utilities::System::MemoryStats stats;
    Utilities::System::get_memory_stats(stats);
    return stats.VmRSS / 1024.;
  }



  void
  print_ladder(const std::string                           &title,
               const std::vector<verification::CaseResult> &results,
               const std::string                           &second_name)
  {
    std::cout << "\n"
              << title << "\n"
              << "tank cells |    DoFs | CG its | error %    | order | "
              << std::setw(10) << second_name << " | wall s | RSS MB\n";
    for (unsigned int i = 0; i < results.size(); ++i)
      {
        const auto &r = results[i];
        std::cout << std::setw(6) << r.tank_cells << "^2   | " << std::setw(7)
                  << r.n_dofs << " | " << std::setw(6) << r.iterations << " | "
                  << std::scientific << std::setprecision(3) << std::setw(10)
                  << 100 * r.error << " | " << std::fixed
                  << std::setprecision(2) << std::setw(5);
        if (i > 0)
          std::cout << std::log2(results[i - 1].error / r.error);
        else
          std::cout << "-";
        std::cout << " | " << std::scientific << std::setprecision(3)
                  << std::setw(10) << 100 * r.second_error << " | "
                  << std::fixed << std::setprecision(2) << std::setw(6)
                  << r.wall_time << " | " << std::setprecision(0) << memory_MB()
                  << "\n";
      }
    std::cout << std::defaultfloat;
  }



  // The surface of a sloshing layer at time t: D + a cos(pi (x + L/2) / L)
  // sin(omega t) above the floor, as a level set.
  std::vector<double>
  sloshing_fractions(const TankBlock<2> &tank, const double t)
  {
    GeometryParameters geometry;
    geometry.initial_fluid = GeometryParameters::InitialFluid::level_set;
    geometry.level_set =
      "y - (-0.0635 + 0.025 + 0.005 * cos(pi * (x + 0.0635) / 0.127) * "
      "sin(2 * pi * 1.9 * " +
      std::to_string(t) + "))";
    return initial_volume_fractions(tank, geometry);
  }



  void
  warm_resolve_study(const unsigned int tank_cells)
  {
    const auto scene = [&](const double correction_tolerance) {
      std::ostringstream text;
      text << "subsection Mesh\n  set Tank cells = " << tank_cells << ", "
           << tank_cells << "\nend\n"
           << "subsection Magnetics\n  set Correction tolerance = "
           << correction_tolerance << "\nend\n";
      return HarvesterParameters::from_string(
        verification::scene_text(text.str()));
    };

    // Surface moving at up to a * omega = 0.06 m/s, a time step of Courant
    // number 0.25 on the tank cells, 12 steps.
    const double       h       = 0.127 / tank_cells;
    const double       dt      = 0.25 * h / (0.005 * 2 * numbers::PI * 1.9);
    const unsigned int n_steps = 12;

    // Reference: every state solved cold to the solver tolerance.
    std::vector<double> reference_flux;
    double       cold_time = 0, cold_setup = 0, cold_amg = 0, cold_cg = 0;
    unsigned int cold_iterations   = 0;
    types::global_dof_index n_dofs = 0;
    for (unsigned int step = 0; step <= n_steps; ++step)
      {
        // Correction tolerance tiny: only Solver tolerance * |b| counts.
        const auto                           parameters = scene(1e-14);
        Timer                                timer;
        verification::StaticMagneticSolve<2> cold(MPI_COMM_WORLD, parameters);
        const double                         mesh_time = cold.mesh_time;
        timer.restart();
        cold.problem->assemble_system(sloshing_fractions(cold.tank, step * dt));
        cold.problem->build_preconditioner();
        cold.problem->solve();
        if (step == 0)
          {
            // The cold cost: DoFs + assembly + AMG + CG, without the mesh.
            cold_setup      = cold.setup_time;
            cold_amg        = cold.preconditioner_time;
            cold_cg         = cold.solve_time;
            cold_time       = cold_setup + cold_amg + cold_cg;
            cold_iterations = cold.report.iterations;
            n_dofs          = cold.problem->n_dofs();
          }
        (void)mesh_time;
        reference_flux.push_back(
          cold.problem->flux_integrals(cold.layout.coil_region)
            .flux_density[0]);
      }

    std::cout << "\n(c) Re-solve after one fluid time step (Config. 1, "
              << tank_cells << "^2 tank cells, " << n_dofs << " DoFs, "
              << n_steps << " steps of a sloshing surface, Courant 0.25)\n"
              << "cold solve: DoFs + assembly " << std::fixed
              << std::setprecision(3) << cold_setup << " s + AMG " << cold_amg
              << " s + CG " << cold_cg << " s (" << cold_iterations
              << " its) = " << cold_time << " s\n"
              << "flux, corr. tol | mean CG its | mean warm s | warm/cold | "
                 "AMG rebuilds | max err of dPhi_V per step\n";

    for (const bool adjoint : {false, true})
      for (const double correction_tolerance : {1e-1, 1e-2, 1e-3, 1e-5})
        {
          verification::StaticMagneticSolve<2> warm(MPI_COMM_WORLD,
                                                    scene(
                                                      correction_tolerance));
          warm.problem->assemble_system(sloshing_fractions(warm.tank, 0.));
          warm.problem->build_preconditioner();
          warm.problem->solve();
          if (adjoint)
            warm.problem->compute_flux_adjoints(warm.layout.coil_region);
          const auto flux_of = [&]() {
            return adjoint ?
                     warm.problem->corrected_flux_integrals(
                       warm.layout.coil_region)[0] :
                     warm.problem->flux_integrals(warm.layout.coil_region)
                       .flux_density[0];
          };
          double       previous   = flux_of();
          double       total_time = 0, worst = 0;
          unsigned int total_iterations = 0, rebuilds = 0;
          for (unsigned int step = 1; step <= n_steps; ++step)
            {
              const auto fractions = sloshing_fractions(warm.tank, step * dt);
              Timer      timer;
              warm.problem->update_volume_fraction(fractions);
              const auto report = warm.problem->solve();
              total_time += timer.wall_time();
              total_iterations += report.iterations;
              rebuilds += report.rebuilt_preconditioner;
              const double flux = flux_of();
              const double exact_change =
                reference_flux[step] - reference_flux[step - 1];
              worst    = std::max(worst,
                               std::abs((flux - previous) - exact_change) /
                                 std::abs(exact_change));
              previous = flux;
            }
          std::cout << (adjoint ? "adjoint " : "plain   ") << std::scientific
                    << std::setprecision(0) << std::setw(6)
                    << correction_tolerance << " | " << std::fixed
                    << std::setprecision(1) << std::setw(11)
                    << double(total_iterations) / n_steps << " | "
                    << std::setprecision(4) << std::setw(11)
                    << total_time / n_steps << " | " << std::setw(9)
                    << total_time / n_steps / cold_time << " | "
                    << std::setw(12) << rebuilds << " | " << std::scientific
                    << std::setprecision(2) << worst << std::defaultfloat
                    << "\n";
        }
  }


  // (d) The preconditioners against the mesh: for each tank mesh and each
  // variant (lines for subsection Magnetics), the cold solve and the warm
  // re-solves of (c) with adjoint-corrected fluxes at two correction
  // tolerances, the per-step flux change against cold solves of every state.
  using Variants = std::vector<std::pair<std::string, std::string>>;

  void
  preconditioner_ladder(const std::vector<unsigned int> &meshes,
                        const Variants                  &variants,
                        const std::vector<double>       &tolerances);

  void
  preconditioner_ladder(const std::vector<unsigned int> &meshes)
  {
    std::cout << "\n(d) Field preconditioners against the tank mesh ";
    preconditioner_ladder(
      meshes,
      {{"AMG, sweeps 3", "set Preconditioner = algebraic multigrid\n"},
       {"AMG, sweeps 2",
        "set Preconditioner = algebraic multigrid\nset AMG smoother sweeps = "
        "2\n"},
       {"GMG, degree 2",
        "set Preconditioner = geometric multigrid\nset Multigrid smoother "
        "degree = 2\n"},
       {"GMG, degree 4",
        "set Preconditioner = geometric multigrid\nset Multigrid smoother "
        "degree = 4\n"},
       {"GMG, degree 6",
        "set Preconditioner = geometric multigrid\nset Multigrid smoother "
        "degree = 6\n"}},
      {1e-2, 1e-3});
  }



  // (e) The re-solve's start (<Magnetics/Projection basis>): the last field
  // against the Galerkin projection onto the last n fields, as in (d).
  void
  projection_ladder(const std::vector<unsigned int> &meshes)
  {
    std::cout << "\n(e) Re-solves from the projection onto the last n fields "
                 "(<Magnetics/Projection basis>), ";
    preconditioner_ladder(
      meshes,
      {{"AMG, last", "set Projection basis = 0\n"},
       {"AMG, extrap.", "set Extrapolated start = true\n"},
       {"AMG, proj. 2", "set Projection basis = 2\n"},
       {"AMG, proj. 4", "set Projection basis = 4\n"},
       {"AMG, proj. 8", "set Projection basis = 8\n"},
       {"GMG2, proj. 4",
        "set Preconditioner = geometric multigrid\nset Multigrid smoother "
        "degree = 2\nset Projection basis = 4\n"}},
      {1e-1, 1e-2, 1e-3, 1e-4});
  }



  void
  preconditioner_ladder(const std::vector<unsigned int> &meshes,
                        const Variants                  &variants,
                        const std::vector<double>       &tolerances)
  {
    std::cout << "(Config. 1 with its initial fluid; cold: DoFs + assembly + "
                 "preconditioner + CG to 1e-10 |b|; warm: 12 steps of (c), "
                 "adjoint-corrected flux, mean per step)\n"
              << "tank cells |    DoFs | preconditioner | cold its | cold s "
                 "| s/it   ";
    for (const double tolerance : tolerances)
      std::cout << "| tol " << std::scientific << std::setprecision(0)
                << tolerance << ": its | warm/cold | err dPhi ";
    std::cout << std::defaultfloat << "\n";

    for (const unsigned int n : meshes)
      {
        const auto scene = [&](const std::string &lines,
                               const double       correction_tolerance) {
          std::ostringstream text;
          text << "subsection Mesh\n  set Tank cells = " << n << ", " << n
               << "\nend\nsubsection Magnetics\n"
               << lines << "set Correction tolerance = " << correction_tolerance
               << "\nend\n";
          return HarvesterParameters::from_string(
            verification::scene_text(text.str()));
        };
        const double           h  = 0.127 / n;
        const double           dt = 0.25 * h / (0.005 * 2 * numbers::PI * 1.9);
        constexpr unsigned int n_steps = 12;

        std::vector<double> reference_flux;
        {
          verification::StaticMagneticSolve<2> cold(MPI_COMM_WORLD,
                                                    scene(variants[0].second,
                                                          1e-14));
          for (unsigned int step = 0; step <= n_steps; ++step)
            {
              cold.problem->assemble_system(
                sloshing_fractions(cold.tank, step * dt));
              cold.problem->build_preconditioner();
              cold.problem->solve();
              // Each state solved to the solver tolerance from the last:
              // the correction tolerance of 1e-14 leaves only Solver
              // tolerance * |b|.
              reference_flux.push_back(
                cold.problem->flux_integrals(cold.layout.coil_region)
                  .flux_density[0]);
            }
        }

        for (const auto &[name, lines] : variants)
          {
            // The harvester's flag for MagneticProblem::solve(true).
            const bool extrapolate =
              lines.find("Extrapolated start = true") != std::string::npos;
            verification::StaticMagneticSolve<2> cold(MPI_COMM_WORLD,
                                                      scene(lines, 1e-14));
            const double                         cold_time =
              cold.setup_time + cold.preconditioner_time + cold.solve_time;
            std::cout << std::setw(6) << n << "^2   | " << std::setw(7)
                      << cold.problem->n_dofs() << " | " << std::setw(14)
                      << name << " | " << std::setw(8) << cold.report.iterations
                      << " | " << std::fixed << std::setprecision(3)
                      << std::setw(6) << cold_time << " | "
                      << std::setprecision(4) << std::setw(6)
                      << cold.solve_time / cold.report.iterations << " ";

            for (const double tolerance : tolerances)
              {
                verification::StaticMagneticSolve<2> warm(MPI_COMM_WORLD,
                                                          scene(lines,
                                                                tolerance));
                warm.problem->compute_flux_adjoints(warm.layout.coil_region);
                double previous = warm.problem->corrected_flux_integrals(
                  warm.layout.coil_region)[0];
                double       total_time = 0, worst = 0;
                unsigned int total_iterations = 0;
                for (unsigned int step = 1; step <= n_steps; ++step)
                  {
                    const auto fractions =
                      sloshing_fractions(warm.tank, step * dt);
                    Timer timer;
                    warm.problem->update_volume_fraction(fractions);
                    total_iterations +=
                      warm.problem->solve(extrapolate).iterations;
                    total_time += timer.wall_time();
                    const double flux = warm.problem->corrected_flux_integrals(
                      warm.layout.coil_region)[0];
                    const double exact_change =
                      reference_flux[step] - reference_flux[step - 1];
                    worst =
                      std::max(worst,
                               std::abs((flux - previous) - exact_change) /
                                 std::abs(exact_change));
                    previous = flux;
                  }
                std::cout << "| " << std::setprecision(1) << std::setw(12)
                          << double(total_iterations) / n_steps << " | "
                          << std::setprecision(4) << std::setw(9)
                          << total_time / n_steps / cold_time << " | "
                          << std::scientific << std::setprecision(2)
                          << std::setw(8) << worst << std::fixed << " ";
              }
            std::cout << std::defaultfloat << std::endl;
          }
      }
  }
} // namespace



int
main(int argc, char *argv[])
{
  Utilities::MPI::MPI_InitFinalize mpi(argc, argv, 1);
  // Arguments select parts: magnetics_benchmark [a] [b] [c] [d] [e] [small]
  // (small: parts d and e on 20^2 and 40^2 only); none: all.
  std::string parts;
  bool        small = false;
  for (int i = 1; i < argc; ++i)
    if (std::string(argv[i]) == "small")
      small = true;
    else
      parts += argv[i];
  if (parts.empty())
    parts = "abcde";
  std::cout << "ferroslosh magnetics benchmark, "
            << Utilities::MPI::n_mpi_processes(MPI_COMM_WORLD)
            << " MPI rank(s)\n";

  if (parts.find('a') != std::string::npos)
    for (const double factor : {10., 20.})
      {
        std::vector<verification::CaseResult> results;
        for (const unsigned int n : {10u, 20u, 40u, 80u, 160u})
          results.push_back(
            verification::bar_magnet_case(MPI_COMM_WORLD, n, factor));
        print_ladder("(a) Bar magnet, B on two lines outside it, relative L2 "
                     "error; domain factor " +
                       std::to_string(int(factor)),
                     results,
                     "max err %");
      }

  if (parts.find('b') != std::string::npos)
    for (const double radius : {0.04, 0.02})
      for (const std::string averaging : {"harmonic", "arithmetic"})
        {
          std::vector<verification::CaseResult> results;
          for (const unsigned int n : {20u, 40u, 80u, 160u})
            results.push_back(
              verification::disk_in_uniform_field_case(MPI_COMM_WORLD,
                                                       n,
                                                       radius,
                                                       averaging));
          print_ladder("(b) Disk R = " + number_to_string(radius) +
                         " m in a uniform field, error of the mean H inside, " +
                         averaging + " averaging",
                       results,
                       "max err %");
        }

  if (parts.find('c') != std::string::npos)
    {
      warm_resolve_study(80);
      warm_resolve_study(160);
    }

  const std::vector<unsigned int> meshes =
    small ? std::vector<unsigned int>{20, 40} :
            std::vector<unsigned int>{20, 40, 80, 160};
  if (parts.find('d') != std::string::npos)
    preconditioner_ladder(meshes);
  if (parts.find('e') != std::string::npos)
    projection_ladder(meshes);
}
