// ParticleLadder: a ladder of ideal dipoles (no dipole-dipole interaction,
// N = 125, theta = 30 deg) over alpha = 1, 2 with 2 replicas each, i.e. four
// independent runs. Each replica mean of M_theta/M_sat must lie within 3
// standard errors (from the replicas' spread and from the blocks) of the
// Langevin law L(alpha). The 2-rank variant spreads the four points over two
// groups of one rank; as each point runs on one rank with its own seed in
// both variants, the table must be identical to the serial one. A second
// run of the ladder in the same folder must reuse all four points.

#include <ferroslosh/particles/particle_ladder.h>

#include <deal.II/base/mpi.h>

#include <filesystem>
#include <fstream>
#include <iostream>
#include <sstream>

#include "../tests.h"

using namespace ferroslosh;

int
main(int argc, char *argv[])
{
  Utilities::MPI::MPI_InitFinalize mpi(argc, argv, 1);
  const bool root = Utilities::MPI::this_mpi_process(MPI_COMM_WORLD) == 0;

  ParameterHandler prm;
  ParticleParameters::declare_parameters(prm);
  prm.parse_input_from_string(R"(
subsection Particles
  set Number of particles = 125
  set Dipolar solver      = none
  set Field angle         = 30
  set Equilibration steps = 2000
  set Sampling steps      = 20000
  set Ladder entry        = Langevin parameter
  set Ladder values       = 1, 2
  set Replicas            = 2
end
)");
  ParticleParameters parameters;
  parameters.parse_parameters(prm);

  // The serial and 2-rank variants may run at once (ctest -j) in the same
  // folder: each its own output folder, emptied first.
  OutputParameters output;
  output.directory =
    "ladder_results_" +
    std::to_string(Utilities::MPI::n_mpi_processes(MPI_COMM_WORLD)) + "_ranks";
  output.write_graphics = false;
  output.print_timing   = false;
  if (root)
    std::filesystem::remove_all(output.directory);
  MPI_Barrier(MPI_COMM_WORLD);

  // The progress lines carry wall times: not compared.
  std::ostringstream progress;
  ParticleLadder(MPI_COMM_WORLD, parameters, "ladder", output, progress).run();
  std::ostringstream second;
  ParticleLadder(MPI_COMM_WORLD, parameters, "ladder", output, second).run();

  if (root)
    {
      std::cout << (second.str().find("4 already done, 0 to run") !=
                        std::string::npos ?
                      "rerun: all 4 points reused" :
                      "rerun: points were recomputed")
                << std::endl;
      // The table without the cost columns (ms per step, wall time); then
      // the verdicts of the screen output.
      std::ifstream in(output.directory + "/ladder.csv");
      std::string   line;
      while (std::getline(in, line))
        {
          if (line[0] != '#')
            for (unsigned int c = 0; c < 2; ++c)
              line = line.substr(0, line.rfind(','));
          std::cout << line << std::endl;
        }
      std::istringstream screen(progress.str());
      while (std::getline(screen, line))
        if (line.find("Langevin parameter = ") == 2 &&
            line.find("block standard errors") != std::string::npos)
          std::cout << line << std::endl;
    }
}
