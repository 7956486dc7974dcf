#include <ferroslosh/core/checkpoint.h>
#include <ferroslosh/particles/particle_study.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <library.h>
#include <sstream>

#include "particle_study_implementation.h"

// ParticleStudy's restarts: LAMMPS' restart file with the samples and the
// counters in the checkpoint, and the check that it belongs to the run.

namespace ferroslosh
{
  namespace
  {
    /**
     * Everything that determines a particle run's trajectory and its
     * measurements, as "<entry> = value" lines: a restart from a run that
     * differs in any of them is refused, naming the entry.
     */
    std::string
    fingerprint(const ParticleParameters &p)
    {
      std::ostringstream f;
      f << std::setprecision(17);
      const auto line = [&f](const char *entry, const auto &value) {
        f << entry << " = " << value << '\n';
      };
      line("Number of particles", p.n_particles);
      line("Volume fraction", p.volume_fraction);
      line("Large particle volume fraction", p.large_volume_fraction);
      line("Size ratio", p.size_ratio);
      line("Dipolar coupling", p.dipolar_coupling);
      line("Langevin parameter", p.langevin_parameter);
      line("Field angle", p.field_angle);
      line("Shear rate", p.shear_rate);
      line("Translational friction", p.translational_friction);
      line("Rotational friction", p.rotational_friction);
      line("Large translational friction", p.large_translational_friction);
      line("Large rotational friction", p.large_rotational_friction);
      line("Temperature", p.temperature);
      line("Time step", p.time_step);
      line("Equilibration steps", p.equilibration_steps);
      line("Sampling steps", p.sampling_steps);
      line("Sample interval", p.sample_interval);
      line("Number of blocks", p.n_blocks);
      line("Cluster interval", p.cluster_interval);
      line("Snapshot interval", p.snapshot_interval);
      line("Random seed", p.random_seed);
      line("Dipolar solver", option_name(p.dipolar_solver));
      line("Solver accuracy", p.solver_accuracy);
      line("Real-space cutoff", p.real_space_cutoff);
      line("Vorticity torque", p.vorticity_torque ? "true" : "false");
      return f.str();
    }
  } // namespace



  namespace internal
  {
    bool
    read_particle_checkpoint(const ParticleParameters &p,
                             const std::string        &directory,
                             Archive                  &shared)
    {
      if (!p.resume || !Checkpoint::read_shared(directory, shared))
        return false;
      const std::string written  = shared.get_string(),
                        expected = fingerprint(p);
      if (written == expected)
        return true;
      std::istringstream a(written), b(expected);
      std::string        there, here;
      while (std::getline(a, there) && std::getline(b, here) && there == here)
        ;
      // The value of an "<entry> = value" line, numbers in 12 digits.
      const auto value = [](const std::string &line) {
        const auto        equals = line.find(" = ");
        const std::string text =
          equals == std::string::npos ? line : line.substr(equals + 3);
        char        *end    = nullptr;
        const double number = std::strtod(text.c_str(), &end);
        if (text.empty() || *end != '\0')
          return text;
        std::ostringstream short_form;
        short_form << std::setprecision(12) << number;
        return short_form.str();
      };
      const std::string entry = here.substr(0, here.find(" = "));
      throw InputError("The checkpoint in <" + directory +
                       "/checkpoint> belongs to another particle run: "
                       "<Particles/" +
                       entry + "> was " + value(there) + " there and is " +
                       value(here) +
                       " here. Remove the folder, or set <Checkpoint/"
                       "Resume> = false, to start afresh.");
    }
  } // namespace internal

  using namespace internal;



  void
  ParticleStudy::Implementation::save_checkpoint(const double elapsed)
  {
    // LAMMPS writes its restart file (one file, from its first rank); it
    // goes into the checkpoint's state with the samples, so that the pair
    // is replaced in one rename (Checkpoint::write).
    const std::string restart = writer.directory() + "/lammps.restart.new";
    // `noinit`: the system is initialised by the run just done; the init
    // would repeat the kspace set-up (~1.5 s with pppm/dipole at N = 1000)
    // that the segment's `pre yes` does anyway. It also skips the wrapping
    // of the atoms into the box: read_restart remaps them.
    command("write_restart " + restart + " noinit");
    Archive            shared;
    std::ostringstream bytes;
    if (root)
      {
        std::ifstream in(restart, std::ios::binary);
        bytes << in.rdbuf();
      }
    require_on_all_ranks(mpi_communicator,
                         !root || !bytes.str().empty(),
                         "LAMMPS did not write its restart file <" + restart +
                           "> (see log.lammps).");
    if (root)
      {
        const auto flatten = [](const auto &rows) {
          std::vector<double> flat;
          for (const auto &row : rows)
            flat.insert(flat.end(), row.begin(), row.end());
          return flat;
        };
        std::vector<double> snapshot_times;
        std::string         snapshot_files;
        for (const auto &[time, file] : snapshot_records)
          {
            snapshot_times.push_back(time);
            snapshot_files += file + '\n';
          }
        shared.put(fingerprint(p))
          .put(std::uint64_t(step))
          .put(elapsed)
          .put(wall_equilibration)
          .put(wall_analysis)
          .put(flatten(samples))
          .put(std::vector<double>(bin_velocity.begin(), bin_velocity.end()))
          .put(std::vector<double>(bin_count.begin(), bin_count.end()))
          .put(flatten(cluster_rows))
          .put(size_histogram)
          .put(std::uint64_t(n_snapshots))
          .put(snapshot_times)
          .put(snapshot_files)
          .put(magnetization_csv.str())
          .put(bytes.str());
      }
    Checkpoint::write(mpi_communicator, writer.directory(), shared, Archive());
    // The next segment starts from the restart file just written, exactly
    // as a run resumed from it does: read_restart maps the atoms into the
    // box (through the box coordinates of a tilted box, which changes the
    // last bits) and orders them; from the same state with the same seeds
    // the two runs are then one on the same number of ranks.
    command("clear");
    read_restart(restart);
    begin_segment(step);
    if (root)
      {
        std::filesystem::remove(restart);
        out << "  restart written at step " << step
            << " (t* = " << fixed(step * p.time_step, 3) << ") to "
            << writer.directory() << "/checkpoint/" << std::endl;
      }
  }



  bool
  ParticleStudy::Implementation::load_checkpoint()
  {
    Archive shared;
    if (!read_particle_checkpoint(p, writer.directory(), shared))
      return false;
    const std::string folder = writer.directory() + "/checkpoint";
    const std::string corrupt =
      "The checkpoint in <" + folder +
      "> is incomplete or from another version of ferroslosh; remove the "
      "folder, or set <Checkpoint/Resume> = false, to start afresh.";
    step                 = shared.get_integer();
    wall_before          = shared.get_double();
    wall_equilibration   = shared.get_double();
    wall_analysis        = shared.get_double();
    const auto unflatten = [&corrupt](const std::vector<double> &flat,
                                      auto                      &rows) {
      using Row = typename std::decay_t<decltype(rows)>::value_type;
      const std::size_t width = std::tuple_size<Row>::value;
      AssertThrow(flat.size() % width == 0, ExcMessage(corrupt));
      rows.resize(flat.size() / width);
      for (std::size_t r = 0; r < rows.size(); ++r)
        std::copy_n(flat.begin() + r * width, width, rows[r].begin());
    };
    unflatten(shared.get_vector(), samples);
    const std::vector<double> velocity = shared.get_vector(),
                              count    = shared.get_vector();
    AssertThrow(velocity.size() == n_bins && count.size() == n_bins,
                ExcMessage(corrupt));
    std::copy(velocity.begin(), velocity.end(), bin_velocity.begin());
    std::copy(count.begin(), count.end(), bin_count.begin());
    unflatten(shared.get_vector(), cluster_rows);
    size_histogram                  = shared.get_vector();
    n_snapshots                     = shared.get_integer();
    const std::vector<double> times = shared.get_vector();
    std::vector<std::string>  files;
    std::istringstream        names(shared.get_string());
    for (std::string name; std::getline(names, name);)
      files.push_back(name);
    AssertThrow(times.size() == files.size(), ExcMessage(corrupt));
    snapshot_records.clear();
    for (std::size_t i = 0; i < times.size(); ++i)
      snapshot_records.emplace_back(times[i], files[i]);
    magnetization_csv.str(shared.get_string());
    magnetization_csv.seekp(0, std::ios_base::end);

    // LAMMPS reads the restart file from its first rank.
    const std::string restart = writer.directory() + "/lammps.restart.resume";
    const std::string bytes   = shared.get_string();
    bool              written = true;
    if (root)
      {
        std::ofstream f(restart, std::ios::binary);
        f.write(bytes.data(), bytes.size());
        written = static_cast<bool>(f);
      }
    require_on_all_ranks(mpi_communicator,
                         written,
                         "Could not write <" + restart + ">.");
    read_restart(restart);
    if (root)
      {
        std::filesystem::remove(restart);
        out << "Resumed from the restart of step " << step
            << " (t* = " << fixed(step * p.time_step, 3) << ", "
            << samples.size() << " samples) in " << folder << "/" << std::endl;
      }
    return true;
  }



  void
  ParticleStudy::Implementation::read_restart(const std::string &file)
  {
    // Into an empty LAMMPS (a new process, or after `clear`): the box and
    // the atoms; then the interactions, and the fixes of the next segment.
    command("atom_modify map array");
    // `remap`: the restart was written without wrapping the atoms that
    // left the box since the last reneighbouring (write_restart noinit).
    command("read_restart " + file + " remap");
    MPI_Barrier(mpi_communicator);
    fixes_defined = false;
    set_up_interactions();
  }



  void
  ParticleStudy::check_checkpoint(const ParticleParameters &p,
                                  const std::string        &directory)
  {
    Archive shared;
    read_particle_checkpoint(p, directory, shared);
  }



} // namespace ferroslosh
