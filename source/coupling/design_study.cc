#include <ferroslosh/core/output_writer.h>
#include <ferroslosh/coupling/coil_emf.h>
#include <ferroslosh/coupling/design_study.h>

#include <deal.II/base/timer.h>
#include <deal.II/base/utilities.h>

#include <algorithm>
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
    const double nan = std::numeric_limits<double>::quiet_NaN();

    const char *winding_names[2] = {"horizontal", "vertical"};

    /** Columns of value.csv and study.csv (study.csv adds the folder). */
    const char *result_header =
      "value,resonance_frequency_horizontal_Hz,emf_max_horizontal_V,"
      "resonance_frequency_vertical_Hz,emf_max_vertical_V,peak_elevation_m,"
      "points,steps,wall_time_s,status";

    /** The columns of sweep.csv (FrequencySweep), for each value's curve. */
    const char *curve_header =
      "frequency_Hz,emf_rms_horizontal_V,emf_rms_vertical_V,"
      "peak_elevation_m,steps,wall_time_s,emf_rms_resampled_horizontal_V,"
      "emf_rms_resampled_vertical_V";

    /** A duration as h:mm:ss. */
    std::string
    clock_time(const double seconds)
    {
      const long         s = std::lround(std::max(seconds, 0.));
      std::ostringstream text;
      text << s / 3600 << ':' << std::setw(2) << std::setfill('0')
           << (s / 60) % 60 << ':' << std::setw(2) << s % 60;
      return text.str();
    }

    double
    emf_of(const FrequencySweep::Point &point, const unsigned int winding)
    {
      return winding == CoilEmf::horizontal ? point.emf_rms_horizontal :
                                              point.emf_rms_vertical;
    }
  } // namespace



  DesignStudy::DesignStudy(const MPI_Comm     mpi_communicator,
                           const std::string &filename)
    : mpi_communicator(mpi_communicator)
    , filename(filename)
    , parameters(HarvesterParameters::read(filename))
  {
    const StudyParameters &study = parameters.study;
    if (!study.enabled())
      throw InputError("The scene <" + filename +
                       "> is no design study: <Study/Entry> is empty.");
    if (parameters.scene.dimension != 2)
      throw InputError("A design study (<Study/Entry> = <" + study.entry +
                       ">) runs 2-D scenes: <Scene/Dimension> = 2.");
    if (parameters.geometry.initial_fluid !=
        GeometryParameters::InitialFluid::flat)
      throw InputError("A design study (<Study/Entry> = <" + study.entry +
                       ">) centres its scan on Eq. (3.1) for the fill depth: "
                       "<Geometry/Initial fluid> = flat.");

    const std::vector<double> numbers = study.numeric_values();
    for (unsigned int i = 0; i < study.values.size(); ++i)
      {
        Value value;
        value.text       = study.values[i];
        value.number     = numbers[i];
        value.parameters = value_parameters(value.text);
        value.parameters.output.directory =
          value_directory(parameters.output.directory, value.text);

        const auto               &p = value.parameters;
        ResonanceSearch::Settings settings;
        settings.centre_frequency =
          ResonanceSearch::linear_first_mode_frequency(
            p.geometry.tank_length,
            p.geometry.fill_depth,
            p.flow.gravity,
            p.materials.surface_tension,
            p.materials.ferrofluid_density);
        settings.relative_span   = study.scan_span;
        settings.n_scan_points   = study.scan_points;
        settings.tolerance       = study.tolerance;
        settings.candidate_ratio = study.candidate_ratio;
        if (study.winding != StudyParameters::Winding::vertical)
          value.windings.push_back(CoilEmf::horizontal);
        if (study.winding != StudyParameters::Winding::horizontal)
          value.windings.push_back(CoilEmf::vertical);
        for (unsigned int w = 0; w < value.windings.size(); ++w)
          value.searches.emplace_back(settings);
        values.push_back(value);
      }
  }



  std::string
  DesignStudy::value_directory(const std::string &study_directory,
                               const std::string &value)
  {
    return study_directory + "/v" + value;
  }



  HarvesterParameters
  DesignStudy::value_parameters(const std::string &value) const
  {
    const std::string &entry = parameters.study.entry;
    ParameterHandler   prm;
    HarvesterParameters::declare_parameters(prm);
    read_parameter_file(prm, filename);

    // StudyParameters::parse_parameters() has checked the entry and each
    // value against the entry's Pattern when the scene was read.
    const auto parts = Utilities::split_string_list(entry, '/');
    for (unsigned int i = 0; i + 1 < parts.size(); ++i)
      prm.enter_subsection(parts[i]);
    prm.set(parts.back(), value);
    for (unsigned int i = 0; i + 1 < parts.size(); ++i)
      prm.leave_subsection();

    HarvesterParameters value_parameters;
    try
      {
        value_parameters.parse_parameters(prm);
      }
    catch (const InputError &e)
      {
        throw InputError("With <" + entry + "> = <" + value +
                         "> (from <Study/Values>): " + e.what());
      }
    return value_parameters;
  }



  void
  DesignStudy::add_point(Value &value, const FrequencySweep::Point &point) const
  {
    value.points[point.frequency] = point;
    for (unsigned int s = 0; s < value.searches.size(); ++s)
      value.searches[s].add_result(point.frequency,
                                   emf_of(point, value.windings[s]));
  }



  std::vector<std::pair<unsigned int, double>>
  DesignStudy::pending_points()
  {
    std::vector<std::pair<unsigned int, double>> pending;
    for (unsigned int k = 0; k < values.size(); ++k)
      {
        Value &value = values[k];
        if (value.done)
          continue;
        std::vector<double> wanted;
        while (true)
          {
            // What the searches ask for now; the points an earlier run
            // finished are read, which may move the searches on.
            wanted.clear();
            for (const auto &search : value.searches)
              for (const double f : search.next_frequencies())
                if (std::find(wanted.begin(), wanted.end(), f) == wanted.end())
                  wanted.push_back(f);
            std::sort(wanted.begin(), wanted.end());
            bool read = false;
            for (const double f : wanted)
              {
                FrequencySweep::Point point;
                if (FrequencySweep::read_point(
                      value.parameters.output.directory,
                      f,
                      point))
                  {
                    point.frequency = f;
                    add_point(value, point);
                    read = true;
                  }
              }
            if (!read)
              break;
          }
        if (wanted.empty())
          finish_value(value);
        else
          for (const double f : wanted)
            pending.emplace_back(k, f);
      }
    return pending;
  }



  unsigned int
  DesignStudy::run_batch(
    const std::vector<std::pair<unsigned int, double>> &batch)
  {
    const unsigned int rank =
      Utilities::MPI::this_mpi_process(mpi_communicator);
    const unsigned int n_ranks =
      Utilities::MPI::n_mpi_processes(mpi_communicator);

    // Each point on one rank, as in a serial study. A run lasts N2 cycles,
    // so its cost goes as 1/f: the lowest frequencies first, each to the
    // least loaded rank (the same on every rank).
    std::vector<unsigned int> order(batch.size());
    for (unsigned int i = 0; i < order.size(); ++i)
      order[i] = i;
    std::stable_sort(order.begin(),
                     order.end(),
                     [&](const unsigned int a, const unsigned int b) {
                       return batch[a].second < batch[b].second;
                     });
    std::vector<double>       load(n_ranks, 0.);
    std::vector<unsigned int> owner(batch.size());
    for (const unsigned int i : order)
      {
        owner[i] = static_cast<unsigned int>(
          std::min_element(load.begin(), load.end()) - load.begin());
        load[owner[i]] += 1. / batch[i].second;
      }

    // Per point: the seven results of point.csv but the frequency, and its
    // state (1 finished, 2 failed, 3 stopped after its checkpoint); only its
    // rank's entries are nonzero, so that a sum gives them to every rank.
    const unsigned int  n_fields = 8;
    std::vector<double> data(n_fields * batch.size(), 0.);
    for (const unsigned int i : order)
      if (owner[i] == rank)
        {
          const Value &value     = values[batch[i].first];
          const double frequency = batch[i].second;
          double      *d         = &data[n_fields * i];
          try
            {
              const FrequencySweep::Point point =
                FrequencySweep::run_point(MPI_COMM_SELF,
                                          value.parameters,
                                          frequency);
              d[0] = point.emf_rms_horizontal;
              d[1] = point.emf_rms_vertical;
              d[2] = point.peak_elevation;
              d[3] = point.steps;
              d[4] = point.wall_time;
              d[5] = point.emf_rms_resampled_horizontal;
              d[6] = point.emf_rms_resampled_vertical;
              d[7] = point.stopped ? 3 : 1;
            }
          catch (const std::exception &e)
            {
              // Left without its point.csv: a rerun tries it again.
              const std::string directory = FrequencySweep::point_directory(
                value.parameters.output.directory,
                frequency);
              OutputWriter(MPI_COMM_SELF, directory)
                .write_text_file("failed.txt", std::string(e.what()) + "\n");
              std::cerr << "harvester: the study's point <"
                        << parameters.study.entry << "> = " << value.text
                        << ", f = " << frequency
                        << " Hz failed (its failed.txt has the message); the "
                           "study goes on."
                        << std::endl;
              d[0] = d[1] = d[2] = d[4] = d[5] = d[6] = nan;
              d[7]                                    = 2;
            }
        }
    const int ierr = MPI_Allreduce(MPI_IN_PLACE,
                                   data.data(),
                                   static_cast<int>(data.size()),
                                   MPI_DOUBLE,
                                   MPI_SUM,
                                   mpi_communicator);
    AssertThrowMPI(ierr);

    unsigned int n_stopped = 0;
    for (unsigned int i = 0; i < batch.size(); ++i)
      {
        const double *d     = &data[n_fields * i];
        Value        &value = values[batch[i].first];
        if (d[7] == 3)
          {
            ++n_stopped;
            continue;
          }
        FrequencySweep::Point point;
        point.frequency                    = batch[i].second;
        point.emf_rms_horizontal           = d[0];
        point.emf_rms_vertical             = d[1];
        point.peak_elevation               = d[2];
        point.steps                        = static_cast<unsigned int>(d[3]);
        point.wall_time                    = d[4];
        point.emf_rms_resampled_horizontal = d[5];
        point.emf_rms_resampled_vertical   = d[6];
        if (d[7] == 2)
          ++value.n_failed;
        add_point(value, point);
      }
    n_points_run += batch.size() - n_stopped;
    return n_stopped;
  }



  void
  DesignStudy::finish_value(Value &value) const
  {
    Result &result = value.result;
    for (unsigned int w = 0; w < 2; ++w)
      {
        result.resonance[w] = nan;
        result.emf_max[w]   = nan;
        for (const auto &[f, point] : value.points)
          if (std::isfinite(emf_of(point, w)) &&
              !(emf_of(point, w) <= result.emf_max[w]))
            result.emf_max[w] = emf_of(point, w);
      }
    for (unsigned int s = 0; s < value.searches.size(); ++s)
      {
        const ResonanceSearch &search = value.searches[s];
        const unsigned int     w      = value.windings[s];
        result.resonance[w]           = search.resonance_frequency();
        result.emf_max[w]             = search.maximum_response();
        if (s == 0)
          result.peak_elevation =
            value.points.at(search.maximum_frequency()).peak_elevation;
        if (search.peak_at_scan_end())
          result.status = "peak at scan end";
      }
    result.n_points  = value.points.size();
    result.steps     = 0;
    result.wall_time = 0;
    for (const auto &[f, point] : value.points)
      {
        result.steps += point.steps;
        result.wall_time += point.wall_time;
      }
    if (value.n_failed > 0)
      result.status = std::to_string(value.n_failed) + " failed";
    value.done = true;

    const std::string     &directory = value.parameters.output.directory;
    OutputWriter           writer(mpi_communicator, directory);
    std::ostringstream     curve;
    const StudyParameters &study = parameters.study;
    curve << "# frequency sweep <" << study.entry << " = " << value.text
          << ">: the points of the resonance search of the design study <"
          << parameters.scene.name
          << ">; columns as in sweep.csv (doc/design_study.md)\n"
          << curve_header << '\n';
    for (const auto &[f, p] : value.points)
      curve << std::scientific << std::setprecision(10) << p.frequency << ','
            << p.emf_rms_horizontal << ',' << p.emf_rms_vertical << ','
            << p.peak_elevation << ',' << p.steps << ',' << std::fixed
            << std::setprecision(3) << p.wall_time << ',' << std::scientific
            << std::setprecision(10) << p.emf_rms_resampled_horizontal << ','
            << p.emf_rms_resampled_vertical << '\n';
    writer.write_text_file("curve.csv", curve.str());

    // Written last, and only without failed points: its presence marks the
    // value as done.
    if (value.n_failed > 0)
      return;
    std::ostringstream row;
    row << result_header << '\n'
        << value.text << std::scientific << std::setprecision(12) << ','
        << result.resonance[0] << ',' << result.emf_max[0] << ','
        << result.resonance[1] << ',' << result.emf_max[1] << ','
        << result.peak_elevation << ',' << result.n_points << ','
        << result.steps << ',' << std::fixed << std::setprecision(3)
        << result.wall_time << ',' << result.status << '\n';
    writer.write_text_file("value.csv", row.str());
  }



  bool
  DesignStudy::read_value(Value &value) const
  {
    std::ifstream in(value.parameters.output.directory + "/value.csv");
    std::string   header, line;
    if (!std::getline(in, header) || !std::getline(in, line) ||
        header != result_header)
      return false;
    const auto items = Utilities::split_string_list(line, ',');
    if (items.size() != 10 || items[0] != value.text)
      return false;
    std::vector<double> numbers;
    for (unsigned int i = 1; i < 9; ++i)
      numbers.push_back(std::strtod(items[i].c_str(), nullptr));
    Result &result        = value.result;
    result.resonance[0]   = numbers[0];
    result.emf_max[0]     = numbers[1];
    result.resonance[1]   = numbers[2];
    result.emf_max[1]     = numbers[3];
    result.peak_elevation = numbers[4];
    result.n_points       = static_cast<unsigned int>(numbers[5]);
    result.steps          = static_cast<unsigned int>(numbers[6]);
    result.wall_time      = numbers[7];
    result.status         = items[9];
    value.done            = true;
    return true;
  }



  unsigned int
  DesignStudy::run()
  {
    const bool root = Utilities::MPI::this_mpi_process(mpi_communicator) == 0;
    const unsigned int n_ranks =
      Utilities::MPI::n_mpi_processes(mpi_communicator);
    const StudyParameters &study = parameters.study;
    OutputWriter(mpi_communicator, parameters.output.directory)
      .create_directory();

    unsigned int n_done = 0;
    for (auto &value : values)
      n_done += read_value(value) ? 1 : 0;
    if (root)
      {
        std::ostringstream header;
        header << "ferroslosh: design study <" << parameters.scene.name
               << "> of <" << study.entry << "> over " << values.size()
               << " values (" << study.values.front() << " to "
               << study.values.back() << "), " << n_done << " already done, on "
               << n_ranks
               << " MPI rank(s); each value's resonance searched by a scan "
                  "of "
               << study.scan_points << " points over (1 -/+ " << study.scan_span
               << ") f_1 of Eq. (3.1), refined to " << study.tolerance
               << " Hz, winding: " << option_name(study.winding)
               << "; points in " << parameters.output.directory
               << "/v<value>/f<frequency>/";
        std::cout << header.str() << std::endl;
      }

    Timer        wall_clock;
    unsigned int n_batches = 0;
    while (true)
      {
        const auto batch = pending_points();
        if (batch.empty())
          break;
        ++n_batches;
        const unsigned int n_stopped = run_batch(batch);
        if (n_stopped > 0)
          {
            if (root)
              std::cout << n_stopped
                        << " point(s) stopped after their checkpoint "
                           "(<Checkpoint/Stop after step>); running the "
                           "study again continues them. No study.csv yet."
                        << std::endl;
            return 0;
          }
        // The progress line: what is left is a guess (the refinement's
        // stages depend on the points).
        unsigned int n_left = 0, n_values_left = 0;
        for (const auto &value : values)
          if (!value.done)
            {
              ++n_values_left;
              unsigned int left = 0;
              for (const auto &search : value.searches)
                left = std::max(left, search.n_evaluations_left());
              n_left += left;
            }
        if (root)
          {
            std::cout << "  batch " << n_batches << ": " << batch.size()
                      << " point(s) run; " << n_values_left
                      << " value(s) left, about " << n_left
                      << " point(s) to go";
            if (parameters.output.print_timing)
              std::cout << "; " << clock_time(wall_clock.wall_time())
                        << " elapsed, ETA "
                        << clock_time(wall_clock.wall_time() / n_points_run *
                                      n_left);
            std::cout << std::endl;
          }
      }

    unsigned int n_failed = 0;
    for (const auto &value : values)
      n_failed += value.n_failed;
    if (root)
      {
        write_study();
        if (n_failed > 0)
          std::cout << n_failed << " point(s) failed; running the study "
                    << "again retries them." << std::endl;
      }
    MPI_Barrier(mpi_communicator);
    return n_failed;
  }



  void
  DesignStudy::write_study() const
  {
    const StudyParameters &study = parameters.study;
    std::ostringstream     csv;
    csv << "# design study <" << parameters.scene.name << ">: <" << study.entry
        << "> (its unit) against the resonant frequency (Hz; "
        << "NaN for a winding not searched) and the largest EMF RMS (V) of "
        << "each winding, the peak elevation (m) at the largest EMF of the "
        << "first winding searched, the points, steps and wall time (s) of "
        << "its search, its status and folder (doc/design_study.md)\n"
        << result_header << ",folder\n";
    for (const auto &value : values)
      {
        const Result &r = value.result;
        csv << std::scientific << std::setprecision(10) << value.number << ','
            << r.resonance[0] << ',' << r.emf_max[0] << ',' << r.resonance[1]
            << ',' << r.emf_max[1] << ',' << r.peak_elevation << ','
            << r.n_points << ',' << r.steps << ',' << std::fixed
            << std::setprecision(3) << r.wall_time << ',' << r.status << ",v"
            << value.text << '\n';
      }
    OutputWriter(MPI_COMM_SELF, parameters.output.directory)
      .write_text_file("study.csv", csv.str());

    // summary.json: the same columns as lists, one item per value.
    std::vector<double>      numbers, points;
    std::vector<double>      resonance[2], emf_max[2], elevation;
    std::vector<std::string> status;
    for (const auto &value : values)
      {
        numbers.push_back(value.number);
        for (unsigned int w = 0; w < 2; ++w)
          {
            resonance[w].push_back(value.result.resonance[w]);
            emf_max[w].push_back(value.result.emf_max[w]);
          }
        elevation.push_back(value.result.peak_elevation);
        points.push_back(value.result.n_points);
        status.push_back(value.result.status);
      }
    JsonObject summary;
    summary.set("scene", parameters.scene.name)
      .set("study_entry", study.entry)
      .set("values", numbers)
      .set("winding", option_name(study.winding))
      .set("frequency_tolerance_Hz", study.tolerance);
    for (unsigned int w = 0; w < 2; ++w)
      summary
        .set(std::string("resonance_frequency_") + winding_names[w] + "_Hz",
             resonance[w])
        .set(std::string("emf_max_") + winding_names[w] + "_V", emf_max[w]);
    summary.set("peak_elevation_m", elevation)
      .set("points", points)
      .set("status", status)
      .set("points_computed_this_run", n_points_run);
    OutputWriter(MPI_COMM_SELF, parameters.output.directory)
      .write_text_file("summary.json", summary.str() + "\n");

    std::ostringstream table;
    table << "Study <" << study.entry << ">:\n";
    for (const auto &value : values)
      {
        const Result &r = value.result;
        table << "  " << value.text << ':';
        for (unsigned int w = 0; w < 2; ++w)
          table << ' ' << winding_names[w] << " f_res " << std::fixed
                << std::setprecision(4) << r.resonance[w] << " Hz, eps_max "
                << std::scientific << std::setprecision(4) << r.emf_max[w]
                << " V;";
        table << " peak elevation " << r.peak_elevation << " m, " << r.n_points
              << " points, " << r.steps << " steps, " << r.status << '\n';
      }
    std::cout << table.str() << std::flush;

    // study.png with the plotting script of the source tree, if python3
    // with matplotlib is there (Debian's first: another python3 on the
    // PATH may lack matplotlib).
    const std::filesystem::path script =
      std::filesystem::path(FERROSLOSH_SOURCE_DIR) / "contrib" /
      "plot_study.py";
    const std::string arguments = " '" + script.string() + "' '" +
                                  parameters.output.directory + "/study.csv'";
    const std::string command = "(/usr/bin/python3" + arguments +
                                " || python3" + arguments +
                                ") > /dev/null 2>&1";
    if (std::filesystem::exists(script) && std::system(command.c_str()) == 0)
      std::cout << "Wrote " << parameters.output.directory
                << "/study.csv, study.png, summary.json" << std::endl;
    else
      std::cout << "Wrote " << parameters.output.directory
                << "/study.csv, summary.json (study.png needs python3 with "
                   "matplotlib: contrib/setup)"
                << std::endl;
  }
} // namespace ferroslosh
