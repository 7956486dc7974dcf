#include <ferroslosh/core/output_writer.h>
#include <ferroslosh/particles/particle_ladder.h>

#include <deal.II/base/timer.h>
#include <deal.II/base/utilities.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <limits>
#include <sstream>

namespace ferroslosh
{
  namespace
  {
    /** Columns of point.csv and ladder.csv. */
    const char *point_header =
      "value,replica,Mx,Mx_se,My,My_se,M_theta,M_theta_se,"
      "M_theta_minus_pi_half,M_theta_minus_pi_half_se,M_magnitude,"
      "M_magnitude_se,spin_omega_z,spin_omega_z_se,C_avg,C_avg_se,"
      "langevin_law,mmf2,ms_per_step,wall_time_s";

    /** The estimates of a point in the column order of point_header. */
    std::vector<ParticleStudy::Estimate *>
    estimates(ParticleStudy::Result &r)
    {
      return {&r.m_x,
              &r.m_y,
              &r.m_theta,
              &r.m_perpendicular,
              &r.m_magnitude,
              &r.spin,
              &r.cluster_size};
    }

    /** "Field angle" -> "field_angle". */
    std::string
    slug(const std::string &entry)
    {
      std::string s = entry;
      for (char &c : s)
        c = (c == ' ') ?
              '_' :
              static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
      return s;
    }
  } // namespace



  ParticleLadder::ParticleLadder(const MPI_Comm            mpi_communicator,
                                 const ParticleParameters &parameters,
                                 const std::string        &scene_name,
                                 const OutputParameters   &output,
                                 std::ostream             &screen)
    : mpi_communicator(mpi_communicator)
    , parameters(parameters)
    , scene_name(scene_name)
    , output(output)
    , screen(screen)
    , entry(parameters.ladder_entry)
    , values(parameters.ladder_values)
  {
    // Replicas of a single run: a ladder of one alpha.
    if (entry == ParticleParameters::LadderEntry::none)
      {
        entry  = ParticleParameters::LadderEntry::langevin_parameter;
        values = {parameters.langevin_parameter};
      }
  }



  std::string
  ParticleLadder::point_directory(const double       value,
                                  const unsigned int replica) const
  {
    std::string name = slug(option_name(entry)) + "_" + number_to_string(value);
    if (parameters.replicas > 1)
      name += "_r" + std::to_string(replica);
    return output.directory + "/" + name;
  }



  bool
  ParticleLadder::read_point(const double       value,
                             const unsigned int replica,
                             Point             &point) const
  {
    std::ifstream in(point_directory(value, replica) + "/point.csv");
    std::string   header, line;
    if (!std::getline(in, header) || header != point_header ||
        !std::getline(in, line))
      return false;
    std::vector<double> v;
    for (const auto &item : Utilities::split_string_list(line, ','))
      v.push_back(std::strtod(item.c_str(), nullptr));
    if (v.size() != 20 || std::abs(v[0] - value) > 1e-12 * (1 + value) ||
        static_cast<unsigned int>(v[1]) != replica)
      return false;
    point.value         = v[0];
    point.replica       = replica;
    unsigned int column = 2;
    for (ParticleStudy::Estimate *e : estimates(point.result))
      {
        e->mean           = v[column++];
        e->standard_error = v[column++];
      }
    point.result.langevin_law = v[16];
    point.result.mmf2         = v[17];
    point.result.ms_per_step  = v[18];
    point.wall_time           = v[19];
    return true;
  }



  ParticleLadder::Point
  ParticleLadder::run_point(const MPI_Comm     communicator,
                            const double       value,
                            const unsigned int replica) const
  {
    const ParticleParameters point_parameters =
      parameters.ladder_point(entry, value, replica);
    OutputParameters point_output = output;
    point_output.directory        = point_directory(value, replica);

    // Each point's screen output goes to its log.txt.
    const bool    root = Utilities::MPI::this_mpi_process(communicator) == 0;
    std::ofstream log;
    if (root)
      {
        std::filesystem::create_directories(point_output.directory);
        log.open(point_output.directory + "/log.txt");
      }
    Timer wall_clock;
    Point point;
    point.value   = value;
    point.replica = replica;
    point.result  = ParticleStudy(communicator,
                                 point_parameters,
                                 scene_name,
                                 point_output,
                                 log)
                     .run();
    point.wall_time =
      wall_clock.wall_time() + point.result.wall_time_before_resume;
    // A point stopped after its restart (Checkpoint/Stop after step) stays
    // without point.csv: the next run continues it.
    if (point.result.stopped)
      return point;

    // Written last: its presence marks the point as done.
    std::ostringstream csv;
    csv << point_header << '\n'
        << std::setprecision(12) << point.value << ',' << replica;
    for (ParticleStudy::Estimate *e : estimates(point.result))
      csv << ',' << e->mean << ',' << e->standard_error;
    csv << ',' << point.result.langevin_law << ',' << point.result.mmf2 << ','
        << point.result.ms_per_step << ',' << point.wall_time << '\n';
    OutputWriter(communicator, point_output.directory)
      .write_text_file("point.csv", csv.str());
    return point;
  }



  void
  ParticleLadder::run()
  {
    const unsigned int rank =
      Utilities::MPI::this_mpi_process(mpi_communicator);
    const unsigned int n_ranks =
      Utilities::MPI::n_mpi_processes(mpi_communicator);
    const bool root = rank == 0;
    OutputWriter(mpi_communicator, output.directory).create_directory();

    // All points, value-major; what an earlier (killed) run finished stays
    // done.
    std::vector<Point>        points;
    std::vector<unsigned int> pending;
    for (const double value : values)
      for (unsigned int r = 0; r < parameters.replicas; ++r)
        {
          Point point;
          point.value   = value;
          point.replica = r;
          if (!read_point(value, r, point))
            {
              // A stopped point's checkpoint must be its own: refused here,
              // on every rank, rather than inside one group.
              ParticleStudy::check_checkpoint(parameters.ladder_point(entry,
                                                                      value,
                                                                      r),
                                              point_directory(value, r));
              pending.push_back(points.size());
            }
          points.push_back(point);
        }

    // Groups of ranks, one point at a time each; round robin over the
    // pending points (they cost about the same).
    const unsigned int n_groups = std::max(
      1u,
      std::min<unsigned int>(n_ranks,
                             static_cast<unsigned int>(pending.size())));
    const unsigned int group = rank % n_groups;
    if (root)
      {
        screen << "ferroslosh: particle ladder <" << scene_name << ">: <"
               << option_name(entry) << "> = ";
        for (unsigned int i = 0; i < values.size(); ++i)
          screen << (i > 0 ? ", " : "") << values[i];
        screen << ", " << parameters.replicas
               << " replica(s) each: " << points.size() << " points, "
               << points.size() - pending.size() << " already done, "
               << pending.size() << " to run on " << n_ranks
               << " MPI rank(s) in " << n_groups << " group(s); each in "
               << output.directory << "/" << slug(option_name(entry))
               << "_<value>" << (parameters.replicas > 1 ? "_r<k>" : "") << "/"
               << std::endl;
      }
    MPI_Comm group_communicator;
    MPI_Comm_split(mpi_communicator, group, rank, &group_communicator);
    const bool group_root =
      Utilities::MPI::this_mpi_process(group_communicator) == 0;
    unsigned int n_stopped = 0;
    for (unsigned int j = group; j < pending.size(); j += n_groups)
      {
        Point &point = points[pending[j]];
        point = run_point(group_communicator, point.value, point.replica);
        if (point.result.stopped)
          {
            if (group_root)
              ++n_stopped;
            continue;
          }
        if (group_root)
          screen << "  " << option_name(entry) << " = " << point.value
                 << ", replica " << point.replica << " done (" << std::fixed
                 << std::setprecision(0) << point.wall_time
                 << " s): M_theta/M_sat = " << std::setprecision(4)
                 << point.result.m_theta.mean << " +- "
                 << point.result.m_theta.standard_error << std::defaultfloat
                 << std::endl;
      }
    MPI_Comm_free(&group_communicator);
    n_stopped = Utilities::MPI::sum(n_stopped, mpi_communicator);
    if (n_stopped > 0)
      {
        if (root)
          screen << n_stopped
                 << " point(s) stopped after their restart (<Checkpoint/Stop "
                    "after step>); running the ladder again continues them. "
                    "No ladder tables yet."
                 << std::endl;
        return;
      }

    if (root)
      {
        // The other groups' points from their point.csv.
        for (const unsigned int i : pending)
          AssertThrow(read_point(points[i].value, points[i].replica, points[i]),
                      ExcMessage(
                        "The point.csv of " +
                        point_directory(points[i].value, points[i].replica) +
                        " is missing after the ladder ran."));
        write_tables(points, pending.size());
      }
    MPI_Barrier(mpi_communicator);
  }



  void
  ParticleLadder::write_tables(const std::vector<Point> &points,
                               const unsigned int        n_computed) const
  {
    OutputWriter       writer(MPI_COMM_SELF, output.directory);
    std::ostringstream csv;
    csv << "# particle ladder <" << scene_name << "> over <Particles/"
        << option_name(entry)
        << ">: magnetization over M_sat with block standard errors, spin, "
           "C_avg, theory, cost\n"
        << point_header << '\n'
        << std::setprecision(10);
    for (Point p : points)
      {
        csv << p.value << ',' << p.replica;
        for (ParticleStudy::Estimate *e : estimates(p.result))
          csv << ',' << e->mean << ',' << e->standard_error;
        csv << ',' << p.result.langevin_law << ',' << p.result.mmf2 << ','
            << p.result.ms_per_step << ',' << p.wall_time << '\n';
      }
    writer.write_text_file("ladder.csv", csv.str());

    // Per value: the replica mean of each estimate, the standard error from
    // the replicas' spread (R >= 2) and the block errors combined,
    // sqrt(sum se^2)/R.
    const unsigned int R = parameters.replicas;
    std::ostringstream mean_csv;
    mean_csv << "# particle ladder <" << scene_name << ">: per value of <"
             << option_name(entry) << "> the mean over " << R
             << " replica(s); _se_replicas from their spread, _se_blocks the "
                "block errors combined\n"
             << "value,replicas";
    const char *names[] = {"Mx",
                           "My",
                           "M_theta",
                           "M_theta_minus_pi_half",
                           "M_magnitude",
                           "spin_omega_z",
                           "C_avg"};
    for (const char *n : names)
      mean_csv << ',' << n << ',' << n << "_se_replicas," << n << "_se_blocks";
    mean_csv << ",langevin_law,mmf2,M_theta_minus_mmf2_percent\n"
             << std::setprecision(10);
    JsonObject per_value;
    screen << "Ladder over <" << option_name(entry) << "> (" << R
           << " replica(s) per value; M over M_sat):" << std::endl;
    for (unsigned int v = 0; v < values.size(); ++v)
      {
        std::vector<Point> replicas(points.begin() + v * R,
                                    points.begin() + (v + 1) * R);
        mean_csv << values[v] << ',' << R;
        JsonObject value_json;
        double     m_theta = 0, m_theta_blocks = 0, m_theta_replicas = 0;
        for (unsigned int k = 0; k < 7; ++k)
          {
            double mean = 0, blocks = 0;
            for (Point &p : replicas)
              {
                mean += estimates(p.result)[k]->mean / R;
                blocks += std::pow(estimates(p.result)[k]->standard_error, 2);
              }
            double spread = 0;
            for (Point &p : replicas)
              spread += std::pow(estimates(p.result)[k]->mean - mean, 2);
            const double se_replicas =
              R > 1 ? std::sqrt(spread / (R - 1) / R) :
                      std::numeric_limits<double>::quiet_NaN();
            const double se_blocks = std::sqrt(blocks) / R;
            mean_csv << ',' << mean << ',' << se_replicas << ',' << se_blocks;
            value_json.set(names[k],
                           JsonObject()
                             .set("mean", mean)
                             .set("standard_error_replicas", se_replicas)
                             .set("standard_error_blocks", se_blocks));
            if (k == 2)
              {
                m_theta          = mean;
                m_theta_blocks   = se_blocks;
                m_theta_replicas = se_replicas;
              }
          }
        const double langevin_law = replicas[0].result.langevin_law;
        const double mmf2         = replicas[0].result.mmf2;
        mean_csv << ',' << langevin_law << ',' << mmf2 << ','
                 << 100. * (m_theta - mmf2) / mmf2 << '\n';
        value_json.set("langevin_law", langevin_law).set("mmf2", mmf2);
        per_value.set(number_to_string(values[v]), value_json);
        screen << "  " << option_name(entry) << " = " << values[v]
               << ": M_theta = " << std::fixed << std::setprecision(4)
               << m_theta << " +- " << m_theta_blocks << " (blocks)";
        if (R > 1)
          screen << " +- " << m_theta_replicas << " (replicas)";
        if (parameters.dipolar_solver ==
            ParticleParameters::DipolarSolver::none)
          {
            // Ideal dipoles: the exact answer is the Langevin law.
            const double deviation =
              (m_theta - langevin_law) / std::max(m_theta_blocks, 1e-300);
            screen << ": Langevin law " << std::setprecision(4) << langevin_law
                   << ", " << std::showpos << std::setprecision(1) << deviation
                   << std::noshowpos << " block standard errors, "
                   << (std::abs(deviation) <= 3 ? "within" : "NOT within")
                   << " 3";
          }
        else
          screen << ": MMF2 " << std::setprecision(4) << mmf2 << ", "
                 << std::showpos << std::setprecision(2)
                 << 100. * (m_theta - mmf2) / mmf2 << std::noshowpos
                 << " %; Langevin law " << std::setprecision(4) << langevin_law;
        screen << std::defaultfloat << std::endl;
      }
    writer.write_text_file("ladder_mean.csv", mean_csv.str());

    JsonObject summary;
    summary.set("scene", scene_name)
      .set("physics", "particles")
      .set("ladder_entry", option_name(entry))
      .set("ladder_values", values)
      .set("replicas", R)
      .set("mpi_ranks", Utilities::MPI::n_mpi_processes(mpi_communicator))
      .set("points_computed_this_run", n_computed)
      .set("points_reused",
           static_cast<unsigned int>(points.size()) - n_computed)
      .set("per_value", per_value);
    writer.write_text_file("summary.json", summary.str() + "\n");
    screen << "Wrote " << output.directory
           << "/ladder.csv, ladder_mean.csv, summary.json" << std::endl;
  }
} // namespace ferroslosh
