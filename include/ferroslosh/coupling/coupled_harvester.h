#ifndef ferroslosh_coupling_coupled_harvester_h
#define ferroslosh_coupling_coupled_harvester_h

#include <ferroslosh/core/harvester_mesh.h>
#include <ferroslosh/core/output_writer.h>
#include <ferroslosh/coupling/harvester_parameters.h>

#include <deal.II/base/conditional_ostream.h>
#include <deal.II/base/mpi.h>
#include <deal.II/base/timer.h>

#include <deal.II/distributed/tria.h>

#include <memory>
#include <vector>

namespace ferroslosh
{
  template <int dim>
  class MagneticProblem;
  template <int dim>
  class InterfaceTracker;
  template <int dim>
  class SloshingProblem;

  /**
   * The driver (DESIGN.md): reads a scene, builds the one Triangulation and
   * only the physics the scene lists, runs it and writes the outputs. This
   * version provides the static magnetic scene: the field of the magnets
   * with the initial fluid in place, the coil flux integrals (2.15), (2.17),
   * the Kelvin force on the fluid, field_line.csv, graphics and
   * summary.json.
   */
  template <int dim>
  class CoupledHarvester
  {
  public:
    CoupledHarvester(const MPI_Comm             mpi_communicator,
                     const HarvesterParameters &parameters);
    ~CoupledHarvester();

    void
    run();

  private:
    void
    make_mesh();
    void
    make_tank_mesh();
    void
    run_interface_scene();
    void
    run_sloshing_scene();
    void
    write_interface_graphics(const unsigned int step, const double time);
    void
    solve_magnetics();
    void
    write_field_line() const;
    void
    write_graphics();
    void
    write_summary() const;

    const MPI_Comm                              mpi_communicator;
    const HarvesterParameters                   parameters;
    ConditionalOStream                          pcout;
    TimerOutput                                 timer;
    Timer                                       wall_clock;
    parallel::distributed::Triangulation<dim>   triangulation;
    const HarvesterLayout<dim>                  layout;
    const TankBlock<dim>                        tank;
    std::vector<double>                         volume_fraction;
    std::unique_ptr<MagneticProblem<dim>>       magnetics;
    std::unique_ptr<InterfaceTracker<dim>>      interface;
    std::unique_ptr<SloshingProblem<dim>>       sloshing;
    std::vector<std::pair<double, std::string>> interface_records;
    OutputWriter                                writer;
    JsonObject                                  results;
  };
} // namespace ferroslosh

#endif
