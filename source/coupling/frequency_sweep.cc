#include <ferroslosh/core/output_writer.h>
#include <ferroslosh/coupling/coupled_harvester.h>
#include <ferroslosh/coupling/frequency_sweep.h>

#include <deal.II/base/timer.h>
#include <deal.II/base/utilities.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <exception>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <limits>
#include <numeric>
#include <sstream>

namespace ferroslosh
{
  namespace
  {
    /** Columns of sweep.csv; point.csv adds cpu_time_s. point.csv files
     * written before 2026-12-23 end with wall_time_s, those before
     * 2026-12-25 with emf_rms_resampled_vertical_V. */
    const char *point_header =
      "frequency_Hz,emf_rms_horizontal_V,emf_rms_vertical_V,"
      "peak_elevation_m,steps,wall_time_s,emf_rms_resampled_horizontal_V,"
      "emf_rms_resampled_vertical_V";
  } // namespace



  FrequencySweep::FrequencySweep(const MPI_Comm             mpi_communicator,
                                 const HarvesterParameters &parameters)
    : mpi_communicator(mpi_communicator)
    , parameters(parameters)
    , frequencies(parameters.flow.excitation_frequencies())
  {
  }



  std::string
  FrequencySweep::point_directory(const std::string &sweep_directory,
                                  const double       frequency)
  {
    std::ostringstream name;
    name << sweep_directory << "/f" << std::fixed << std::setprecision(4)
         << frequency;
    return name.str();
  }



  bool
  FrequencySweep::read_point(const std::string &sweep_directory,
                             const double       frequency,
                             Point             &point)
  {
    std::ifstream in(point_directory(sweep_directory, frequency) +
                     "/point.csv");
    std::string   header, line;
    if (!std::getline(in, header) || !std::getline(in, line))
      return false;
    std::vector<double> values;
    for (const auto &item : Utilities::split_string_list(line, ','))
      values.push_back(std::strtod(item.c_str(), nullptr));
    if ((values.size() != 6 && values.size() != 8 && values.size() != 9) ||
        std::abs(values[0] - frequency) > 1e-9)
      return false;
    point                    = Point();
    point.frequency          = values[0];
    point.emf_rms_horizontal = values[1];
    point.emf_rms_vertical   = values[2];
    point.peak_elevation     = values[3];
    point.steps              = static_cast<unsigned int>(values[4]);
    point.wall_time          = values[5];
    if (values.size() >= 8)
      {
        point.emf_rms_resampled_horizontal = values[6];
        point.emf_rms_resampled_vertical   = values[7];
      }
    if (values.size() == 9)
      point.cpu_time = values[8];
    return true;
  }



  FrequencySweep::Point
  FrequencySweep::run_point(const MPI_Comm             communicator,
                            const HarvesterParameters &parameters,
                            const double               frequency)
  {
    HarvesterParameters point_parameters = parameters;
    point_parameters.flow.set_excitation_frequency(frequency);
    point_parameters.output.directory =
      point_directory(parameters.output.directory, frequency);

    // Each point's screen output goes to its log.txt.
    const bool    root = Utilities::MPI::this_mpi_process(communicator) == 0;
    std::ofstream log;
    if (root)
      {
        std::filesystem::create_directories(point_parameters.output.directory);
        log.open(point_parameters.output.directory + "/log.txt");
      }
    Timer wall_clock;
    Point point;
    point.frequency = frequency;
    // A failed point's harvester is destroyed before its error leaves:
    // deal.II's TimerOutput would warn on stderr if destroyed during the
    // unwinding.
    std::exception_ptr failure;
    {
      CoupledHarvester<2> harvester(communicator, point_parameters, log);
      try
        {
          harvester.run();
        }
      catch (...)
        {
          failure = std::current_exception();
        }
      const auto &summary      = harvester.get_run_summary();
      point.emf_rms_horizontal = summary.emf_rms[CoilEmf::horizontal];
      point.emf_rms_vertical   = summary.emf_rms[CoilEmf::vertical];
      point.emf_rms_resampled_horizontal =
        summary.emf_rms_resampled[CoilEmf::horizontal];
      point.emf_rms_resampled_vertical =
        summary.emf_rms_resampled[CoilEmf::vertical];
      point.peak_elevation = summary.peak_elevation;
      point.steps          = summary.steps;
      point.stopped        = summary.stopped;
      // A resumed point's wall time includes its earlier segments.
      point.wall_time = summary.wall_time_before_resume;
    }
    if (failure)
      std::rethrow_exception(failure);
    point.wall_time += wall_clock.wall_time();
    point.cpu_time = wall_clock.cpu_time();
    if (point.stopped)
      return point;

    // Written last: its presence marks the point as done.
    std::ostringstream csv;
    csv << point_header << ",cpu_time_s\n"
        << std::scientific << std::setprecision(12) << point.frequency << ','
        << point.emf_rms_horizontal << ',' << point.emf_rms_vertical << ','
        << point.peak_elevation << ',' << point.steps << ',' << std::fixed
        << std::setprecision(3) << point.wall_time << ',' << std::scientific
        << std::setprecision(12) << point.emf_rms_resampled_horizontal << ','
        << point.emf_rms_resampled_vertical << ',' << std::fixed
        << std::setprecision(3) << point.cpu_time << '\n';
    OutputWriter(communicator, point_parameters.output.directory)
      .write_text_file("point.csv", csv.str());
    return point;
  }



  unsigned int
  FrequencySweep::run()
  {
    const unsigned int rank =
      Utilities::MPI::this_mpi_process(mpi_communicator);
    const unsigned int n_ranks =
      Utilities::MPI::n_mpi_processes(mpi_communicator);
    const bool root = rank == 0;
    AssertThrow(parameters.scene.dimension == 2,
                ExcMessage("A frequency sweep runs 2-D scenes."));
    OutputWriter(mpi_communicator, parameters.output.directory)
      .create_directory();

    // What an earlier (killed) sweep finished stays done.
    std::vector<Point>        points(frequencies.size());
    std::vector<unsigned int> pending;
    for (unsigned int i = 0; i < frequencies.size(); ++i)
      if (!read_point(parameters.output.directory, frequencies[i], points[i]))
        pending.push_back(i);
    if (root)
      std::cout << "ferroslosh: sweep <" << parameters.scene.name << "> of "
                << frequencies.size() << " frequencies (" << frequencies.front()
                << " to " << frequencies.back() << " Hz), "
                << frequencies.size() - pending.size() << " already done, "
                << pending.size() << " to run on " << n_ranks
                << " MPI rank(s); each in " << parameters.output.directory
                << "/f<frequency>/" << std::endl;

    // One rank per point, as in a serial sweep; with more ranks than
    // points a point runs distributed over a group of ranks. A run lasts
    // N2 cycles, so its cost goes as 1/f: the longest first, each to the
    // least loaded group (the same on every rank).
    const unsigned int n_groups = std::max(
      1u,
      std::min<unsigned int>(n_ranks,
                             static_cast<unsigned int>(pending.size())));
    const unsigned int group = rank % n_groups;
    MPI_Comm           group_communicator;
    MPI_Comm_split(mpi_communicator, group, rank, &group_communicator);
    std::sort(pending.begin(),
              pending.end(),
              [&](const unsigned int a, const unsigned int b) {
                return frequencies[a] < frequencies[b];
              });
    std::vector<double>       load(n_groups, 0.);
    std::vector<unsigned int> mine;
    for (const unsigned int i : pending)
      {
        const unsigned int target = static_cast<unsigned int>(
          std::min_element(load.begin(), load.end()) - load.begin());
        load[target] += 1. / frequencies[i];
        if (target == group)
          mine.push_back(i);
      }
    unsigned int n_failed = 0, n_stopped = 0;
    for (const unsigned int i : mine)
      {
        // A point that fails (a diverged flow) is reported and left without
        // its point.csv, so that a rerun tries it again; the others go on.
        try
          {
            points[i] =
              run_point(group_communicator, parameters, frequencies[i]);
          }
        catch (const std::exception &e)
          {
            ++n_failed;
            OutputWriter(group_communicator,
                         point_directory(parameters.output.directory,
                                         frequencies[i]))
              .write_text_file("failed.txt", std::string(e.what()) + "\n");
            if (Utilities::MPI::this_mpi_process(group_communicator) == 0)
              std::cerr << "harvester: the sweep point at " << frequencies[i]
                        << " Hz failed (its failed.txt has the message); the "
                           "sweep goes on."
                        << std::endl;
            continue;
          }
        if (points[i].stopped)
          {
            ++n_stopped;
            continue;
          }
        // Progress in a serial sweep; in parallel the table at the end.
        if (n_ranks == 1)
          std::cout << "  f = " << std::fixed << std::setprecision(4)
                    << frequencies[i] << " Hz done: " << points[i].steps
                    << " steps" << std::endl;
      }
    MPI_Comm_free(&group_communicator);
    MPI_Barrier(mpi_communicator);
    n_failed  = Utilities::MPI::sum(n_failed, mpi_communicator);
    n_stopped = Utilities::MPI::sum(n_stopped, mpi_communicator);
    if (root && n_failed > 0)
      std::cout << n_failed << " point(s) failed; running the sweep again "
                << "retries them." << std::endl;
    // A stopped point has no result yet: the sweep's files wait for it
    // rather than list it as NaN (an earlier sweep.csv stays as it was).
    if (n_stopped > 0)
      {
        if (root)
          std::cout << n_stopped << " point(s) stopped after their checkpoint "
                    << "(<Checkpoint/Stop after step>); running the sweep "
                    << "again continues them. No sweep.csv, sweep.png or "
                    << "summary.json yet." << std::endl;
        return n_failed;
      }

    if (root)
      {
        // Failed points stay in the table as NaN.
        for (const unsigned int i : pending)
          if (!read_point(parameters.output.directory,
                          frequencies[i],
                          points[i]))
            {
              const double nan    = std::numeric_limits<double>::quiet_NaN();
              points[i]           = Point();
              points[i].frequency = frequencies[i];
              points[i].emf_rms_horizontal = points[i].emf_rms_vertical = nan;
              points[i].peak_elevation = points[i].wall_time = nan;
            }
        write_sweep(points, pending.size());
      }
    MPI_Barrier(mpi_communicator);
    return n_failed;
  }



  void
  FrequencySweep::write_sweep(const std::vector<Point> &points,
                              const unsigned int        n_computed) const
  {
    OutputWriter       writer(MPI_COMM_SELF, parameters.output.directory);
    std::ostringstream csv;
    csv << "# frequency sweep <" << parameters.scene.name
        << ">: EMF RMS of both windings over cycles "
        << parameters.flow.rms_cycles
        << " (V), peak free-surface elevation (m), steps, wall time (s), EMF "
        << "RMS of both windings from the linkage resampled "
        << parameters.flow.emf_samples_per_cycle
        << " times per cycle (V; NaN when 0)\n"
        << point_header << '\n';
    for (const auto &p : points)
      csv << std::scientific << std::setprecision(10) << p.frequency << ','
          << p.emf_rms_horizontal << ',' << p.emf_rms_vertical << ','
          << p.peak_elevation << ',' << p.steps << ',' << std::fixed
          << std::setprecision(3) << p.wall_time << ',' << std::scientific
          << std::setprecision(10) << p.emf_rms_resampled_horizontal << ','
          << p.emf_rms_resampled_vertical << '\n';
    writer.write_text_file("sweep.csv", csv.str());
    for (const auto &p : points)
      std::cout << "  f = " << std::fixed << std::setprecision(4) << p.frequency
                << " Hz: EMF RMS horizontal " << std::scientific
                << std::setprecision(4) << p.emf_rms_horizontal
                << " V, vertical " << p.emf_rms_vertical << " V (resampled "
                << p.emf_rms_resampled_horizontal << " / "
                << p.emf_rms_resampled_vertical << " V), peak elevation "
                << p.peak_elevation << " m" << std::endl;

    // The resonance of each winding: the frequency of its largest EMF.
    JsonObject summary;
    summary.set("scene", parameters.scene.name)
      .set("coupling", option_name(parameters.scene.coupling))
      .set("frequencies_Hz", frequencies)
      .set("points_computed_this_run", n_computed)
      .set("points_reused",
           static_cast<unsigned int>(points.size()) - n_computed);
    // The point of the largest finite value of a column (failed points are
    // NaN); the first point if none is finite (its frequency is then not
    // written as a resonance).
    const auto largest = [&](double Point::*column) -> const Point & {
      unsigned int best = 0;
      for (unsigned int i = 1; i < points.size(); ++i)
        if (std::isfinite(points[i].*column) &&
            (!std::isfinite(points[best].*column) ||
             points[i].*column > points[best].*column))
          best = i;
      return points[best];
    };
    const char *names[2]              = {"horizontal", "vertical"};
    double Point::*const per_step[2]  = {&Point::emf_rms_horizontal,
                                         &Point::emf_rms_vertical};
    double Point::*const resampled[2] = {&Point::emf_rms_resampled_horizontal,
                                         &Point::emf_rms_resampled_vertical};
    const unsigned int   samples      = parameters.flow.emf_samples_per_cycle;
    if (samples > 0)
      summary.set("emf_samples_per_cycle", samples);
    std::cout << "Sweep:";
    for (unsigned int w = 0; w < 2; ++w)
      {
        const Point &best = largest(per_step[w]);
        summary
          .set(std::string("resonance_frequency_") + names[w] + "_Hz",
               std::isfinite(best.*per_step[w]) ?
                 best.frequency :
                 std::numeric_limits<double>::quiet_NaN())
          .set(std::string("max_emf_rms_") + names[w] + "_V",
               best.*per_step[w]);
        if (samples > 0)
          {
            const Point &best_resampled = largest(resampled[w]);
            summary
              .set(std::string("resonance_frequency_resampled_") + names[w] +
                     "_Hz",
                   std::isfinite(best_resampled.*resampled[w]) ?
                     best_resampled.frequency :
                     std::numeric_limits<double>::quiet_NaN())
              .set(std::string("max_emf_rms_resampled_") + names[w] + "_V",
                   best_resampled.*resampled[w]);
          }
        std::cout << (w == 0 ? " " : ", ") << names[w] << " winding peaks at "
                  << std::fixed << std::setprecision(4) << best.frequency
                  << " Hz (" << std::scientific << std::setprecision(4)
                  << best.*per_step[w] << " V)";
      }
    std::cout << std::endl;
    writer.write_text_file("summary.json", summary.str() + "\n");

    // sweep.png with the plotting script next to the executable's source
    // tree, if python3 with matplotlib is there.
    const std::filesystem::path script =
      std::filesystem::path(FERROSLOSH_SOURCE_DIR) / "contrib" /
      "plot_sweep.py";
    const std::string arguments = " '" + script.string() + "' '" +
                                  parameters.output.directory + "/sweep.csv'";
    // Debian's python3 first: another python3 on the PATH may lack
    // matplotlib.
    const std::string command = "(/usr/bin/python3" + arguments +
                                " || python3" + arguments +
                                ") > /dev/null 2>&1";
    if (std::filesystem::exists(script) && std::system(command.c_str()) == 0)
      std::cout << "Wrote " << parameters.output.directory
                << "/sweep.csv, sweep.png, summary.json" << std::endl;
    else
      std::cout << "Wrote " << parameters.output.directory
                << "/sweep.csv, summary.json (sweep.png needs python3 with "
                   "matplotlib: contrib/setup)"
                << std::endl;
  }
} // namespace ferroslosh
