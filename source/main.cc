#include <ferroslosh/coupling/coupled_harvester.h>
#include <ferroslosh/coupling/design_study.h>
#include <ferroslosh/coupling/frequency_sweep.h>
#include <ferroslosh/coupling/harvester_parameters.h>
#ifdef FERROSLOSH_WITH_LAMMPS
#  include <ferroslosh/particles/particle_ladder.h>
#  include <ferroslosh/particles/particle_study.h>
#endif

#include <deal.II/base/mpi.h>

#include <exception>
#include <iostream>
#include <string>

namespace
{
  void
  print_usage(std::ostream &out)
  {
    out << "Usage: harvester [--help | --print-parameters] SCENE.prm\n"
           "\n"
           "  harvester case.prm               run one scene\n"
           "  mpirun -np N harvester case.prm  run it distributed over N "
           "ranks (a\n"
           "                                   sweep: its frequencies spread "
           "over them)\n"
           "  harvester --print-parameters     print every entry with its "
           "default\n"
           "                                   and documentation\n"
           "  harvester --help                 this text\n"
           "\n"
           "A scene is a deal.II parameter file; 'include other.prm' followed "
           "by\n"
           "'set' lines makes a variant. Results go to <Output/Output "
           "directory>\n"
           "(default results/<Scene/Name>). See README.md and doc/.\n";
  }



  // Runs a single scene and destroys it before an error found during the
  // run (a checkpoint of another scene, say) leaves this function: a deal.II
  // TimerOutput destroyed while an exception is in flight prints a warning
  // about skipped MPI synchronisation, which would precede the error text.
  template <int dim>
  void
  run_scene(const ferroslosh::HarvesterParameters &parameters)
  {
    std::exception_ptr error;
    {
      ferroslosh::CoupledHarvester<dim> harvester(MPI_COMM_WORLD, parameters);
      try
        {
          harvester.run();
        }
      catch (...)
        {
          error = std::current_exception();
        }
    }
    if (error)
      std::rethrow_exception(error);
  }



  // The particle studies of chapter 4 (Scene/Physics = particles): a
  // ladder or replicas (ParticleLadder), or one LAMMPS run (ParticleStudy).
  // HarvesterParameters refuses such a scene on a build without LAMMPS.
  void
  run_particle_scene(const ferroslosh::HarvesterParameters &parameters)
  {
#ifdef FERROSLOSH_WITH_LAMMPS
    using namespace ferroslosh;
    const auto &p = parameters.particles;
    if (!p.ladder_values.empty() || p.replicas > 1)
      ParticleLadder(MPI_COMM_WORLD,
                     p,
                     parameters.scene.name,
                     parameters.output)
        .run();
    else
      ParticleStudy(MPI_COMM_WORLD, p, parameters.scene.name, parameters.output)
        .run();
#else
    (void)parameters;
    Assert(false, dealii::ExcInternalError());
#endif
  }
} // namespace



int
main(int argc, char *argv[])
{
  using namespace ferroslosh;
  try
    {
      Utilities::MPI::MPI_InitFinalize mpi(argc, argv, 1);
      const bool root = Utilities::MPI::this_mpi_process(MPI_COMM_WORLD) == 0;

      const std::string argument = (argc > 1) ? argv[1] : "";
      if (argc != 2 || argument == "--help" || argument == "-h")
        {
          if (root)
            print_usage(argc == 2 ? std::cout : std::cerr);
          return (argc == 2) ? 0 : 1;
        }
      if (argument == "--print-parameters")
        {
          ParameterHandler prm;
          HarvesterParameters::declare_parameters(prm);
          if (root)
            prm.print_parameters(std::cout, ParameterHandler::PRM);
          return 0;
        }

      HarvesterParameters parameters;
      try
        {
          parameters = HarvesterParameters::read(argument);
        }
      catch (const InputError &e)
        {
          if (root)
            std::cerr << "harvester: error in the input: " << e.what()
                      << std::endl;
          return 1;
        }

      // An input error found during the run (every rank finds it) ends
      // the run here, within MPI's lifetime: returned, not thrown past
      // `mpi`, whose destructor skips MPI_Finalize while an exception is
      // in flight.
      try
        {
          if (parameters.study.enabled())
            {
              if (DesignStudy(MPI_COMM_WORLD, argument).run() > 0)
                return 1;
            }
          else if (parameters.scene.has("particles"))
            run_particle_scene(parameters);
          else if (!Utilities::trim(parameters.flow.frequencies).empty() &&
                   parameters.scene.has("flow"))
            {
              if (FrequencySweep(MPI_COMM_WORLD, parameters).run() > 0)
                return 1;
            }
          else if (parameters.scene.dimension == 2)
            run_scene<2>(parameters);
          else
            run_scene<3>(parameters);
        }
      catch (const InputError &e)
        {
          if (root)
            std::cerr << "harvester: error in the input: " << e.what()
                      << std::endl;
          return 1;
        }
    }
  catch (std::exception &exc)
    {
      std::cerr << std::endl
                << "----------------------------------------------------"
                << std::endl
                << "Exception on processing: " << std::endl
                << exc.what() << std::endl
                << "Aborting!" << std::endl
                << "----------------------------------------------------"
                << std::endl;
      return 1;
    }
  catch (...)
    {
      std::cerr << std::endl
                << "----------------------------------------------------"
                << std::endl
                << "Unknown exception!" << std::endl
                << "Aborting!" << std::endl
                << "----------------------------------------------------"
                << std::endl;
      return 1;
    }
  return 0;
}
