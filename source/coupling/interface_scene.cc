// The interface-only scene of CoupledHarvester (Scene/Physics = interface):
// the VOF field on a mesh of the tank alone, advected by a prescribed
// velocity through the time loop of time_loop.cc, measured against its exact
// final state and, for static interfaces, the exact curvature
// (doc/interface.md). The tank mesh and the graphics of the interface, which
// the sloshing scenes share.

#include <ferroslosh/core/initial_fluid.h>
#include <ferroslosh/coupling/coupled_harvester.h>
#include <ferroslosh/interface/interface_tracker.h>
#include <ferroslosh/magnetic/magnetic_problem.h>
#include <ferroslosh/sloshing/sloshing_problem.h>

#include <deal.II/base/function_parser.h>
#include <deal.II/base/utilities.h>

#include <deal.II/lac/vector.h>

#include <deal.II/grid/grid_generator.h>
#include <deal.II/grid/grid_tools.h>

#include <deal.II/numerics/data_out.h>

#include <cmath>
#include <iomanip>
#include <map>
#include <sstream>

namespace ferroslosh
{
  namespace
  {
    const std::map<std::string, double> constants = {{"pi", numbers::PI}};

    /** The PLIC segments as VTK line cells (ASCII .vtu). */
    std::string
    segments_vtu(const std::vector<std::array<double, 4>> &segments)
    {
      std::ostringstream out;
      out << std::setprecision(10);
      out << "<?xml version=\"1.0\"?>\n"
          << "<!-- PLIC interface segments written by ferroslosh -->\n"
          << "<VTKFile type=\"UnstructuredGrid\" version=\"0.1\" "
             "byte_order=\"LittleEndian\">\n<UnstructuredGrid>\n"
          << "<Piece NumberOfPoints=\"" << 2 * segments.size()
          << "\" NumberOfCells=\"" << segments.size() << "\">\n"
          << "<Points>\n<DataArray type=\"Float64\" NumberOfComponents=\"3\" "
             "format=\"ascii\">\n";
      for (const auto &s : segments)
        out << s[0] << ' ' << s[1] << " 0 " << s[2] << ' ' << s[3] << " 0\n";
      out << "</DataArray>\n</Points>\n<Cells>\n"
          << "<DataArray type=\"Int64\" Name=\"connectivity\" "
             "format=\"ascii\">\n";
      for (unsigned int k = 0; k < segments.size(); ++k)
        out << 2 * k << ' ' << 2 * k + 1 << '\n';
      out << "</DataArray>\n<DataArray type=\"Int64\" Name=\"offsets\" "
             "format=\"ascii\">\n";
      for (unsigned int k = 0; k < segments.size(); ++k)
        out << 2 * (k + 1) << '\n';
      out << "</DataArray>\n<DataArray type=\"UInt8\" Name=\"types\" "
             "format=\"ascii\">\n";
      for (unsigned int k = 0; k < segments.size(); ++k)
        out << "3\n";
      out << "</DataArray>\n</Cells>\n</Piece>\n</UnstructuredGrid>\n"
          << "</VTKFile>\n";
      return out.str();
    }
  } // namespace



  template <int dim>
  void
  CoupledHarvester<dim>::make_flow_mesh()
  {
    const bool         flow     = parameters.scene.has("flow");
    const bool         periodic = flow && parameters.flow.periodic_x();
    const unsigned int levels   = flow ? parameters.mesh.wall_refinement : 0;
    if (levels > 0 && dim != 2)
      throw InputError("<Mesh/Wall refinement> = " + std::to_string(levels) +
                       " is implemented in 2-D only; set it to 0.");
    if (parameters.scene.has("magnetics"))
      {
        // The coupled scenes: the flow on the tank's cells of the domain
        // mesh (make_mesh(), which refines its walls).
        make_mesh();
        tank_cells.reinit(triangulation, tank);
        return;
      }

    TimerOutput::Scope        scope(timer, "mesh");
    std::vector<unsigned int> repetitions(dim);
    for (unsigned int d = 0; d < dim; ++d)
      repetitions[d] = tank.n_cells(d);
    // Colorized: boundary ids 0, 1 (x walls), 2, 3 (y walls).
    GridGenerator::subdivided_hyper_rectangle(
      tank_triangulation,
      repetitions,
      tank.box().get_boundary_points().first,
      tank.box().get_boundary_points().second,
      true);
    if (periodic)
      {
        std::vector<GridTools::PeriodicFacePair<
          typename parallel::distributed::Triangulation<dim>::cell_iterator>>
          pairs;
        GridTools::collect_periodic_faces(tank_triangulation, 0, 1, 0, pairs);
        tank_triangulation.add_periodicity(pairs);
      }
    for (const auto &cell : tank_triangulation.active_cell_iterators())
      cell->set_material_id(MaterialId::tank);
    // Mesh/Wall refinement: the flow's cells near the walls.
    refine_tank_walls(tank_triangulation, tank, levels, periodic);
    tank_cells.reinit(tank_triangulation, tank);
    pcout << "Mesh: the tank alone, "
          << tank_triangulation.n_global_active_cells() << " cells"
          << std::endl;
    JsonObject mesh;
    mesh
      .set("cells",
           static_cast<unsigned long long>(
             tank_triangulation.n_global_active_cells()))
      .set("tank_cells", tank.n_cells());
    results.set("mesh", mesh);
  }



  template <int dim>
  const parallel::distributed::Triangulation<dim> &
  CoupledHarvester<dim>::flow_mesh() const
  {
    return parameters.scene.has("magnetics") ? triangulation :
                                               tank_triangulation;
  }



  template <int dim>
  void
  CoupledHarvester<dim>::write_interface_graphics(const unsigned int step,
                                                  const double       time)
  {
    TimerOutput::Scope scope(timer, "output");
    const auto        &mesh = flow_mesh();
    // This rank's cells of the tank (on the shared mesh the field's series
    // below has the others).
    using CellIterator        = typename Triangulation<dim>::cell_iterator;
    const auto next_tank_cell = [this](CellIterator cell) {
      while (cell.state() == IteratorState::valid &&
             !(cell->is_active() && cell->is_locally_owned() &&
               tank_cells.in_tank(cell)))
        ++cell;
      return cell;
    };
    const auto select_tank_cells = [&](DataOut<dim> &data_out) {
      data_out.set_cell_selection(
        [next_tank_cell](const Triangulation<dim> &t) {
          return next_tank_cell(t.begin());
        },
        [next_tank_cell](const Triangulation<dim> &, CellIterator cell) {
          return next_tank_cell(++cell);
        });
    };
    if (!interface)
      {
        // A flow-only scene: velocity and pressure.
        DataOut<dim> data_out;
        data_out.attach_triangulation(mesh);
        select_tank_cells(data_out);
        sloshing->attach_output(data_out);
        data_out.build_patches();
        writer.write_solution(data_out, step, time);
        return;
      }
    const auto &f       = interface->get_volume_fractions();
    const auto &kappa   = interface->get_curvature();
    const auto &normals = interface->get_normals();
    const auto  force =
      interface->surface_tension_force(parameters.materials.surface_tension);

    const unsigned int n = mesh.n_active_cells();
    Vector<float>      fraction(n), curvature(n), normal_x(n), normal_y(n),
      force_x(n), force_y(n), subdomain(n);
    for (const auto &cell : mesh.active_cell_iterators())
      if (cell->is_locally_owned() && tank_cells.in_tank(cell))
        {
          const unsigned int k = cell->active_cell_index();
          const unsigned int c = tank_cells(cell);
          fraction[k]          = f[c];
          curvature[k]         = kappa[c];
          normal_x[k]          = normals[c][0];
          normal_y[k]          = normals[c][1];
          force_x[k]           = force[c][0];
          force_y[k]           = force[c][1];
        }
    subdomain = mesh.locally_owned_subdomain();

    DataOut<dim> data_out;
    data_out.attach_triangulation(mesh);
    select_tank_cells(data_out);
    data_out.add_data_vector(fraction, "volume_fraction");
    data_out.add_data_vector(curvature, "curvature");
    data_out.add_data_vector(normal_x, "normal_x");
    data_out.add_data_vector(normal_y, "normal_y");
    data_out.add_data_vector(force_x, "surface_tension_force_x");
    data_out.add_data_vector(force_y, "surface_tension_force_y");
    data_out.add_data_vector(subdomain, "subdomain");
    if (sloshing)
      sloshing->attach_output(data_out);
    data_out.build_patches();
    DataOutBase::VtkFlags flags;
    flags.compression_level = DataOutBase::VtkFlags::best_speed;
    flags.time              = time;
    data_out.set_flags(flags);
    writer.write_solution(data_out, step, time);

    // The PLIC segments, replicated data written by rank 0, and their own
    // .pvd so that ParaView shows them over the cells.
    const std::string name =
      "interface-" + Utilities::int_to_string(step, 4) + ".vtu";
    writer.write_text_file(name, segments_vtu(interface->interface_segments()));
    interface_records.emplace_back(time, name);
    writer.write_pvd("interface.pvd", interface_records);

    // The field on the whole domain, its own series.
    if (magnetics)
      {
        DataOut<dim> field_out;
        field_out.attach_triangulation(triangulation);
        magnetics->attach_output(field_out);
        field_out.build_patches(parameters.output.subdivisions);
        field_out.set_flags(flags);
        writer.write_solution(field_out, step, time, "field");
      }
  }



  template <int dim>
  void
  CoupledHarvester<dim>::setup_prescribed_velocity()
  {
    const auto &ip = parameters.interface;
    pcout << "Interface: VOF/PLIC with " << option_name(ip.normal)
          << " normals, " << option_name(ip.curvature) << " curvature, on "
          << tank.n_cells(0) << " x " << tank.n_cells(1) << " tank cells"
          << std::endl
          << "Initial fluid: " << option_name(parameters.geometry.initial_fluid)
          << ", volume " << std::scientific << std::setprecision(8)
          << state.initial_volume << " m^2" << std::defaultfloat << std::endl;

    // The prescribed velocity, or the stream function whose differences
    // give discretely divergence-free face fluxes.
    const bool        use_stream_function = !ip.stream_function.empty();
    const std::string variables =
      std::string(dim == 2 ? "x,y" : "x,y,z") + ",t";
    auto velocity =
      std::make_shared<FunctionParser<dim>>(use_stream_function ? 1 : dim);
    velocity->initialize(variables,
                         use_stream_function ? ip.stream_function : ip.velocity,
                         constants,
                         true);
    state.prescribed_velocity =
      [this, velocity, use_stream_function](const double t) {
        velocity->set_time(t);
        if (use_stream_function)
          interface->interpolate_stream_function(*velocity,
                                                 state.face_velocities);
        else
          interface->interpolate_velocity(*velocity, state.face_velocities);
      };
  }



  template <int dim>
  void
  CoupledHarvester<dim>::finish_interface_run()
  {
    const auto        &ip   = parameters.interface;
    const unsigned int step = state.step;
    const double       time = state.time;
    typename InterfaceTracker<dim>::CurvatureStatistics curvature;
    {
      TimerOutput::Scope scope(timer, "interface: curvature");
      curvature = interface->compute_curvature();
    }
    if (parameters.output.write_graphics)
      write_interface_graphics(step, time);

    // The shape error against the exact final fluid: the initial one unless
    // the scene gives another level set.
    std::vector<double> exact = state.initial;
    if (!ip.exact_final_level_set.empty())
      {
        GeometryParameters exact_geometry = parameters.geometry;
        exact_geometry.initial_fluid =
          GeometryParameters::InitialFluid::level_set;
        exact_geometry.level_set = ip.exact_final_level_set;
        exact = initial_volume_fractions(tank, exact_geometry);
      }
    double shape_error = 0;
    for (unsigned int c = 0; c < exact.size(); ++c)
      shape_error += std::abs(interface->get_volume_fractions()[c] - exact[c]) *
                     tank.cell_volume();

    const auto  &statistics       = recorder->statistics();
    const double max_volume_error = statistics.max_volume_error;
    const bool   conserved        = max_volume_error <= 1e-12;
    pcout << "Steps: " << step << ", end time " << std::setprecision(8) << time
          << " s" << std::endl
          << "volume_error_rel = " << std::scientific << std::setprecision(2)
          << max_volume_error
          << " (conserved to 1e-12: " << (conserved ? "yes" : "no") << ")"
          << std::endl
          << "f_min = " << statistics.f_min << ", f_max = " << statistics.f_max
          << std::endl
          << "shape_error_L1 = " << std::setprecision(6) << shape_error
          << " m^2" << std::defaultfloat << std::endl
          << "Curvature: " << curvature.interface_cells
          << " interface cells: height functions " << curvature.height_function
          << ", neighbours' mean " << curvature.averaged
          << ", parabola through heights " << curvature.parabola_heights
          << ", through segment centres " << curvature.parabola_centres
          << ", none " << curvature.failed << std::endl;

    JsonObject json;
    json.set("normal", option_name(ip.normal))
      .set("curvature", option_name(ip.curvature))
      .set("steps", step)
      .set("end_time_s", time)
      .set("initial_volume", state.initial_volume)
      .set("volume_error_rel", max_volume_error)
      .set("shape_error_L1", shape_error)
      .set("f_min", statistics.f_min)
      .set("f_max", statistics.f_max)
      .set("max_active_cells", statistics.max_active_cells)
      .set("redistributed_cells", statistics.redistributed_cells)
      .set("redistributed_volume", statistics.redistributed_volume);
    JsonObject curvature_counts;
    curvature_counts.set("interface_cells", curvature.interface_cells)
      .set("height_function", curvature.height_function)
      .set("averaged", curvature.averaged)
      .set("parabola_heights", curvature.parabola_heights)
      .set("parabola_centres", curvature.parabola_centres)
      .set("failed", curvature.failed);
    json.set("curvature_methods", curvature_counts);
    if (!ip.exact_curvature.empty())
      report_curvature_error(json);
    results.set("interface", json);
    results.set("volume_error_rel", max_volume_error)
      .set("shape_error_L1", shape_error)
      .set("f_min", statistics.f_min)
      .set("f_max", statistics.f_max);
    finish_run();
  }



  template <int dim>
  void
  CoupledHarvester<dim>::report_curvature_error(JsonObject &json) const
  {
    FunctionParser<dim> exact_curvature(1);
    exact_curvature.initialize(dim == 2 ? "x,y" : "x,y,z",
                               parameters.interface.exact_curvature,
                               constants);
    const auto  &f          = interface->get_volume_fractions();
    const auto  &kappa      = interface->get_curvature();
    double       sum_error2 = 0, sum_exact2 = 0, max_error = 0, max_exact = 0;
    unsigned int n = 0;
    for (unsigned int c = 0; c < f.size(); ++c)
      if (f[c] > 0 && f[c] < 1)
        {
          const Tensor<1, 2> x = interface->get_curvature_locations()[c];
          Point<dim>         p;
          p[0]                     = x[0];
          p[1]                     = x[1];
          const double exact_value = exact_curvature.value(p);
          const double error       = kappa[c] - exact_value;
          sum_error2 += error * error;
          sum_exact2 += exact_value * exact_value;
          max_error = std::max(max_error, std::abs(error));
          max_exact = std::max(max_exact, std::abs(exact_value));
          ++n;
        }
    const double l2   = n > 0 ? std::sqrt(sum_error2 / sum_exact2) : 0.;
    const double linf = n > 0 ? max_error / max_exact : 0.;
    pcout << "curvature_error_L2 = " << std::scientific << std::setprecision(6)
          << l2 << ", curvature_error_Linf = " << linf << std::defaultfloat
          << " (relative, " << n << " interface cells)" << std::endl;
    json.set("curvature_error_L2", l2).set("curvature_error_Linf", linf);
  }



  // The members defined in this file (the class itself is instantiated in
  // coupled_harvester.cc).
#define FERROSLOSH_INSTANTIATE(dim)                                         \
  template void CoupledHarvester<dim>::make_flow_mesh();                    \
  template const parallel::distributed::Triangulation<dim>                  \
               &CoupledHarvester<dim>::flow_mesh() const;                   \
  template void CoupledHarvester<dim>::setup_prescribed_velocity();         \
  template void CoupledHarvester<dim>::finish_interface_run();              \
  template void CoupledHarvester<dim>::report_curvature_error(JsonObject &) \
    const;                                                                  \
  template void CoupledHarvester<dim>::write_interface_graphics(            \
    const unsigned int,                                                     \
    const double);
  FERROSLOSH_INSTANTIATE(2)
  FERROSLOSH_INSTANTIATE(3)
#undef FERROSLOSH_INSTANTIATE
} // namespace ferroslosh
