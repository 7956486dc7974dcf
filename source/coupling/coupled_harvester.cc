#include <ferroslosh/core/checkpoint.h>
#include <ferroslosh/core/initial_fluid.h>
#include <ferroslosh/coupling/coupled_harvester.h>
#include <ferroslosh/interface/interface_tracker.h>
#include <ferroslosh/magnetic/magnetic_problem.h>
#include <ferroslosh/sloshing/sloshing_problem.h>

#include <deal.II/base/utilities.h>

#include <deal.II/numerics/data_out.h>

#include <iomanip>
#include <sstream>

namespace ferroslosh
{
  namespace
  {
    template <int dim>
    Point<dim>
    to_point(const std::array<double, 3> &x)
    {
      Point<dim> p;
      for (unsigned int d = 0; d < dim; ++d)
        p[d] = x[d];
      return p;
    }

    template <int dim>
    std::vector<double>
    to_vector(const Tensor<1, dim> &t)
    {
      std::vector<double> v(dim);
      for (unsigned int d = 0; d < dim; ++d)
        v[d] = t[d];
      return v;
    }
  } // namespace



  namespace
  {
    /** `parameters`, or an InputError for settings this run's ranks cannot
     * take (before any output is written). */
    const HarvesterParameters &
    checked_for_ranks(const HarvesterParameters &parameters,
                      const MPI_Comm             mpi_communicator)
    {
      const unsigned int ranks =
        Utilities::MPI::n_mpi_processes(mpi_communicator);
      if (parameters.magnetics.preconditioner ==
            MagneticParameters::Preconditioner::condensed_exterior &&
          ranks > 1)
        throw InputError(
          "<Magnetics/Preconditioner> = condensed exterior solves the field "
          "on one MPI rank; this run has " +
          std::to_string(ranks) +
          ". Run it on one rank (a sweep or a design study runs each point on "
          "one rank), or choose algebraic multigrid.");
      return parameters;
    }
  } // namespace



  template <int dim>
  CoupledHarvester<dim>::CoupledHarvester(const MPI_Comm mpi_communicator,
                                          const HarvesterParameters &parameters,
                                          std::ostream              &screen)
    : mpi_communicator(mpi_communicator)
    , parameters(checked_for_ranks(parameters, mpi_communicator))
    , pcout(screen, Utilities::MPI::this_mpi_process(mpi_communicator) == 0)
    , timer(mpi_communicator,
            pcout,
            TimerOutput::never,
            TimerOutput::wall_times)
    , triangulation(mpi_communicator,
                    Triangulation<dim>::limit_level_difference_at_vertices,
                    multigrid_settings<dim>(parameters.magnetics))
    , tank_triangulation(mpi_communicator,
                         Triangulation<dim>::limit_level_difference_at_vertices)
    , layout(parameters.geometry, parameters.magnets)
    , tank(layout.tank.get_boundary_points().first,
           layout.tank.get_boundary_points().second,
           parameters.mesh.tank_cells)
    , writer(mpi_communicator,
             parameters.output.directory,
             parameters.output.format)
  {
  }



  template <int dim>
  CoupledHarvester<dim>::~CoupledHarvester() = default;



  template <int dim>
  const typename CoupledHarvester<dim>::RunSummary &
  CoupledHarvester<dim>::get_run_summary() const
  {
    return run_summary;
  }



  template <int dim>
  void
  CoupledHarvester<dim>::make_mesh()
  {
    TimerOutput::Scope scope(timer, "mesh");
    // The flow shares this mesh on its tank cells. p4est balances the ranks
    // by the cells' cost: a tank cell carries the flow besides the field,
    // about ten times a field cell's work per step (the 20^2 and 80^2
    // profiles of doc/cost.md). Mesh/Wall refinement refines the tank's
    // cells near the walls (doc/mesh.md, section 4). Both before the mesh's
    // lines are bent onto the magnet faces (create_harvester_mesh()).
    unrefined_cells.clear();
    const auto refine_for_flow = [this]() {
      if (!parameters.scene.has("flow"))
        return;
      triangulation.signals.weight.connect(
        [this](const typename Triangulation<dim>::cell_iterator &cell,
               const typename Triangulation<dim>::CellStatus) -> unsigned int {
          return tank.contains(cell->center()) ? 11 : 1;
        });
      // With one level the refined cells are families of four (eight)
      // children, which p4est keeps on one rank, so that every rank sees
      // the masters of its lines (make_ancestor_interpolation_constraints());
      // with more levels a family below the ancestor may be split, and on 3
      // ranks the lines then disagreed between ranks: the field is solved
      // on the refined mesh from L = 2 on.
      if (parameters.mesh.wall_refinement == 1)
        {
          std::vector<CellId> owned;
          for (const auto &cell : triangulation.active_cell_iterators())
            if (cell->is_locally_owned())
              owned.push_back(cell->id());
          for (const auto &part :
               Utilities::MPI::all_gather(mpi_communicator, owned))
            unrefined_cells.insert(unrefined_cells.end(),
                                   part.begin(),
                                   part.end());
        }
      refine_tank_walls(triangulation,
                        tank,
                        parameters.mesh.wall_refinement,
                        false);
      triangulation.repartition();
    };
    create_harvester_mesh(triangulation,
                          layout,
                          parameters.mesh,
                          refine_for_flow);

    std::vector<unsigned int> count(4, 0);
    for (const auto &cell : triangulation.active_cell_iterators())
      if (cell->is_locally_owned())
        ++count[cell->material_id()];
    std::vector<unsigned int> total(4);
    Utilities::MPI::sum(count, mpi_communicator, total);

    pcout << "Mesh: " << triangulation.n_global_active_cells()
          << " cells (tank " << total[MaterialId::tank] << ", magnets "
          << total[MaterialId::magnet] << ", coil gap "
          << total[MaterialId::coil_gap] << ", air " << total[MaterialId::air]
          << ")" << std::endl;
    std::ostringstream extent;
    extent << std::setprecision(6);
    for (unsigned int d = 0; d < dim; ++d)
      extent << (d > 0 ? " x " : "") << layout.domain.side_length(d);
    pcout << "Domain: " << extent.str() << " m (factor "
          << parameters.geometry.domain_factor << " of the box around tank, "
          << "coil and magnets)" << std::endl;

    JsonObject mesh;
    mesh
      .set("cells",
           static_cast<unsigned long long>(
             triangulation.n_global_active_cells()))
      .set("tank_cells", tank.n_cells())
      .set("cells_in_tank", total[MaterialId::tank])
      .set("magnet_cells", total[MaterialId::magnet])
      .set("domain_size_m",
           to_vector(
             Tensor<1, dim>(layout.domain.get_boundary_points().second -
                            layout.domain.get_boundary_points().first)));
    results.set("mesh", mesh);
  }



  template <int dim>
  void
  CoupledHarvester<dim>::setup_magnetics()
  {
    magnetics = std::make_unique<MagneticProblem<dim>>(
      mpi_communicator,
      triangulation,
      layout,
      tank,
      parameters.magnets,
      parameters.materials.susceptibility,
      parameters.magnetics);
    magnetics->keep_space_of(unrefined_cells);
    {
      TimerOutput::Scope scope(timer, "magnetics: setup");
      magnetics->setup_dofs();
    }
    pcout << "Magnetic problem: " << magnetics->n_dofs() << " DoFs (Q2)";
    if (magnetics->n_interpolated_dofs() > 0)
      pcout << ", " << magnetics->n_interpolated_dofs()
            << " of them on the wall-refined cells, constrained to the "
               "unrefined mesh's space";
    pcout << std::endl;
  }



  template <int dim>
  std::array<double, 2>
  CoupledHarvester<dim>::coil_linkages(
    const Tensor<1, dim> &flux_integral) const
  {
    // Eqs. (2.13), (2.16): the flux linked by each winding, N W_t / H_t
    // int B_y (horizontal) and N W_t / L_t int B_x (vertical).
    const auto &g = parameters.geometry;
    return {{g.coil_turns * g.coil_depth / g.tank_height * flux_integral[1],
             g.coil_turns * g.coil_depth / g.tank_length * flux_integral[0]}};
  }



  template <int dim>
  void
  CoupledHarvester<dim>::solve_magnetics()
  {
    setup_magnetics();
    typename MagneticProblem<dim>::SolverReport report;
    JsonObject                                  picard_json;
    if (parameters.magnetics.magnetization_law !=
        MagneticParameters::MagnetizationLaw::linear)
      {
        TimerOutput::Scope scope(timer, "magnetics: nonlinear solve");
        const auto         picard = magnetics->solve_nonlinear(volume_fraction);
        report = {picard.cg_iterations, 0., picard.final_residual, true};
        pcout << "Magnetic solve ("
              << option_name(parameters.magnetics.magnetization_law)
              << " law): " << picard.iterations
              << " Picard iterations, last relative change of chi "
              << std::scientific << std::setprecision(1) << picard.change
              << std::defaultfloat << ", " << picard.cg_iterations
              << " CG iterations" << std::endl;
        picard_json
          .set("law", option_name(parameters.magnetics.magnetization_law))
          .set("picard_iterations", picard.iterations)
          .set("picard_last_change", picard.change);
      }
    else
      {
        {
          TimerOutput::Scope scope(timer, "magnetics: assembly");
          magnetics->assemble_system(volume_fraction);
        }
        {
          TimerOutput::Scope scope(timer, "magnetics: preconditioner");
          magnetics->build_preconditioner();
        }
        {
          TimerOutput::Scope scope(timer, "magnetics: solve");
          report = magnetics->solve();
        }
        pcout << "Magnetic solve: " << report.iterations << " CG iterations"
              << std::endl;
      }

    // Eqs. (2.13)-(2.17): the flux integrals over the coil region and the
    // flux linked by each winding.
    const auto           flux = magnetics->flux_integrals(layout.coil_region);
    const auto           linkage            = coil_linkages(flux.flux_density);
    const double         linkage_horizontal = linkage[CoilEmf::horizontal];
    const double         linkage_vertical   = linkage[CoilEmf::vertical];
    const Tensor<1, dim> kelvin             = magnetics->total_kelvin_force();

    // Printed in units that make them O(1) (the test suite compares them
    // with an absolute tolerance of 1e-6): uWb/m = 1e-6 T m^2 for the 2-D
    // flux integrals, mWb for the linkage.
    pcout << std::setprecision(6)
          << "Flux integrals over the coil region: int Bx = "
          << 1e6 * flux.flux_density[0]
          << ", int By = " << 1e6 * flux.flux_density[1] << " uWb/m"
          << std::endl
          << "  of which mu0 int Mx = " << 1e6 * flux.magnetization_part[0]
          << ", mu0 int My = " << 1e6 * flux.magnetization_part[1] << " uWb/m"
          << std::endl
          << "Flux linkage: horizontal winding " << 1e3 * linkage_horizontal
          << " mWb, vertical winding " << 1e3 * linkage_vertical << " mWb"
          << std::endl
          << "Kelvin force on the fluid: " << kelvin[0] << ", " << kelvin[1]
          << " N/m" << std::endl;

    JsonObject magnetic;
    magnetic.set("dofs", static_cast<unsigned long long>(magnetics->n_dofs()))
      .set("cg_iterations", report.iterations)
      .set("final_residual", report.final_residual)
      .set("flux_integral_Bx_Tm2", flux.flux_density[0])
      .set("flux_integral_By_Tm2", flux.flux_density[1])
      .set("flux_integral_mu0Mx_Tm2", flux.magnetization_part[0])
      .set("flux_integral_mu0My_Tm2", flux.magnetization_part[1])
      .set("flux_linkage_horizontal_Wb", linkage_horizontal)
      .set("flux_linkage_vertical_Wb", linkage_vertical)
      .set("kelvin_force_N_per_m", to_vector(kelvin));
    if (parameters.magnetics.magnetization_law !=
        MagneticParameters::MagnetizationLaw::linear)
      magnetic.set("magnetization_law", picard_json);
    results.set("magnetics", magnetic);
  }



  template <int dim>
  void
  CoupledHarvester<dim>::write_field_line() const
  {
    const auto        &o = parameters.output;
    const unsigned int n = o.field_line_points;
    if (n == 0 || !magnetics)
      return;
    const Point<dim>        a = to_point<dim>(o.field_line_start);
    const Point<dim>        b = to_point<dim>(o.field_line_end);
    std::vector<Point<dim>> points(n);
    for (unsigned int i = 0; i < n; ++i)
      points[i] = a + (double(i) / (n - 1)) * (b - a);
    const auto samples = magnetics->field_at_points(points);

    std::ostringstream csv;
    csv << "# field along the segment of <Output/Field line start/end>; "
           "x, y in m, B in T, H in A/m\n"
        << "x,y,Bx,By,Hx,Hy\n"
        << std::scientific << std::setprecision(10);
    for (unsigned int i = 0; i < n; ++i)
      csv << points[i][0] << ',' << points[i][1] << ','
          << samples[i].flux_density[0] << ',' << samples[i].flux_density[1]
          << ',' << samples[i].magnetic_field[0] << ','
          << samples[i].magnetic_field[1] << '\n';
    writer.write_text_file("field_line.csv", csv.str());
    pcout << "Wrote " << writer.directory() << "/field_line.csv (" << n
          << " points)" << std::endl;
  }



  template <int dim>
  void
  CoupledHarvester<dim>::write_graphics()
  {
    if (!parameters.output.write_graphics)
      return;
    TimerOutput::Scope scope(timer, "output");
    DataOut<dim>       data_out;
    data_out.attach_triangulation(triangulation);
    if (magnetics)
      magnetics->attach_output(data_out);
    Vector<float> subdomain(triangulation.n_active_cells());
    subdomain = triangulation.locally_owned_subdomain();
    data_out.add_data_vector(subdomain, "subdomain");
    data_out.build_patches(parameters.output.subdivisions);
    DataOutBase::VtkFlags flags;
    flags.compression_level = DataOutBase::VtkFlags::best_speed;
    data_out.set_flags(flags);
    writer.write_solution(data_out, 0, 0.);
    pcout << "Wrote " << writer.directory() << "/solution.pvd" << std::endl;
  }



  template <int dim>
  void
  CoupledHarvester<dim>::write_summary() const
  {
    JsonObject summary;
    summary.set("scene", parameters.scene.name)
      .set("physics", parameters.scene.physics)
      .set("dimension", dim)
      .set("mpi_ranks", Utilities::MPI::n_mpi_processes(mpi_communicator));

    JsonObject timing;
    for (const auto &[section, seconds] :
         timer.get_summary_data(TimerOutput::total_wall_time))
      timing.set(section, seconds);
    timing.set("total", wall_clock.wall_time());
    Utilities::System::MemoryStats memory;
    Utilities::System::get_memory_stats(memory);

    summary.append(results)
      .set("wall_time_s", timing)
      .set("peak_memory_MB_rank0", memory.VmHWM / 1024.);
    writer.write_text_file("summary.json", summary.str() + "\n");
  }



  template <int dim>
  void
  CoupledHarvester<dim>::finish_run()
  {
    if (run_summary.resumed_from_step > 0)
      results.set("resumed_from_step", run_summary.resumed_from_step)
        .set("wall_time_before_resume_s", run_summary.wall_time_before_resume);
    write_summary();
    pcout << "Wrote " << writer.directory() << "/summary.json" << std::endl;
    // The run is complete: its checkpoint would only resume a finished run.
    if (step_control && (parameters.time.checkpoint_interval > 0 ||
                         run_summary.resumed_from_step > 0))
      Checkpoint::remove(mpi_communicator, writer.directory());
    if (parameters.output.print_timing)
      {
        pcout << "Wall time: " << std::fixed << std::setprecision(2)
              << wall_clock.wall_time() << " s";
        if (run_summary.wall_time_before_resume > 0)
          pcout << " (" << run_summary.wall_time_before_resume
                << " s before the resume, "
                << run_summary.wall_time_before_resume + wall_clock.wall_time()
                << " s in all)";
        pcout << std::defaultfloat << std::endl;
      }
  }



  template <int dim>
  void
  CoupledHarvester<dim>::run()
  {
    wall_clock.restart();
    pcout << "ferroslosh: scene <" << parameters.scene.name << ">, " << dim
          << "-D, physics: " << join(parameters.scene.physics, ", ") << ", on "
          << Utilities::MPI::n_mpi_processes(mpi_communicator) << " MPI rank(s)"
          << std::endl;
    writer.create_directory();
    if (parameters.scene.has("flow") || parameters.scene.has("interface"))
      {
        run_time_loop();
        return;
      }
    make_mesh();

    {
      TimerOutput::Scope scope(timer, "initial fluid");
      volume_fraction = initial_volume_fractions(tank, parameters.geometry);
    }
    double fluid_volume = 0;
    for (const double f : volume_fraction)
      fluid_volume += f * tank.cell_volume();
    pcout << "Initial fluid: " << option_name(parameters.geometry.initial_fluid)
          << ", volume " << std::scientific << std::setprecision(8)
          << fluid_volume << (dim == 2 ? " m^2" : " m^3") << std::defaultfloat
          << std::endl;
    results.set("fluid_volume", fluid_volume);

    if (parameters.scene.has("magnetics"))
      solve_magnetics();
    write_field_line();
    write_graphics();
    finish_run();
  }



  template class CoupledHarvester<2>;
  template class CoupledHarvester<3>;
} // namespace ferroslosh
