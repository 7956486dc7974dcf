#include <ferroslosh/core/checkpoint.h>
#include <ferroslosh/core/output_writer.h>
#include <ferroslosh/particles/cluster_analysis.h>
#include <ferroslosh/particles/magnetization_theory.h>
#include <ferroslosh/particles/particle_study.h>

#include <deal.II/base/timer.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <library.h>
#include <random>
#include <sstream>

#include "particle_study_implementation.h"

// ParticleStudy: the system, its interactions and the run; the restarts are
// in particle_study_checkpoint.cc, the block averages and the summary in
// particle_study_report.cc.

namespace ferroslosh
{
  namespace internal
  {
    // The signature of FixExternalFnPtr in the LAMMPS_SMALLBIG build
    // Debian ships (bigint = int64_t, tagint = int); the assignment in
    // ParticleStudy::run() checks it at compile time.
    void
    rotational_bath_callback(void *context,
                             int64_t /*step*/,
                             int nlocal,
                             int * /*ids*/,
                             double ** /*x*/,
                             double **external_force)
    {
      auto &bath = *static_cast<RotationalBath *>(context);
      // fix external keeps its force array between calls: no extra force.
      for (int i = 0; i < nlocal; ++i)
        external_force[i][0] = external_force[i][1] = external_force[i][2] = 0.;
      auto **torque =
        static_cast<double **>(lammps_extract_atom(bath.lammps, "torque"));
      auto **omega =
        static_cast<double **>(lammps_extract_atom(bath.lammps, "omega"));
      auto *type = static_cast<int *>(lammps_extract_atom(bath.lammps, "type"));
      const std::array<double, 3> vorticity = {{0., 0., bath.vorticity_z}};
      for (int i = 0; i < nlocal; ++i)
        {
          const double gamma = bath.friction[type[i]];
          const double sigma = bath.noise[type[i]];
          for (unsigned int d = 0; d < 3; ++d)
            torque[i][d] += -gamma * (omega[i][d] - vorticity[d]) +
                            sigma * bath.normal(bath.generator);
        }
    }



    void
    require_on_all_ranks(const MPI_Comm     communicator,
                         const bool         ok,
                         const std::string &message)
    {
      if (Utilities::MPI::min(ok ? 1 : 0, communicator) == 0)
        AssertThrow(false, ExcMessage(message));
    }



    std::string
    fixed(const double value, const unsigned int digits)
    {
      std::ostringstream s;
      s << std::fixed << std::setprecision(digits) << value;
      return s.str();
    }

    std::string
    with_error(const ParticleStudy::Estimate &e, const unsigned int digits)
    {
      return fixed(e.mean, digits) + " +- " + fixed(e.standard_error, digits);
    }
  } // namespace internal

  using namespace internal;



  ParticleStudy::Implementation::Implementation(
    const MPI_Comm            mpi_communicator,
    const ParticleParameters &parameters,
    const std::string        &scene_name,
    const OutputParameters   &output,
    std::ostream             &screen)
    : mpi_communicator(mpi_communicator)
    , p(parameters)
    , scene_name(scene_name)
    , output(output)
    , root(Utilities::MPI::this_mpi_process(mpi_communicator) == 0)
    , out(screen)
    , writer(mpi_communicator, output.directory)
  {
    const double theta = p.field_angle * pi / 180.;
    direction          = {{std::cos(theta), std::sin(theta)}};
    // Round-off in cos(90 deg) would print as -0.0000 in the tables.
    for (double &c : direction)
      if (std::abs(c) < 1e-14)
        c = 0;
  }



  ParticleStudy::Implementation::~Implementation()
  {
    if (lammps != nullptr)
      lammps_close(lammps);
  }



  void
  ParticleStudy::Implementation::command(const std::string &text)
  {
    lammps_command(lammps, text.c_str());
  }



  void
  ParticleStudy::Implementation::open_lammps()
  {
    // LAMMPS' messages (and, as this build has no exceptions, the message
    // of any error it stops on) go to log.lammps in the output directory.
    const std::string        log = writer.directory() + "/log.lammps";
    std::vector<std::string> arguments =
      {"ferroslosh", "-log", log, "-screen", "none", "-nocite"};
    std::vector<char *> argv;
    for (auto &a : arguments)
      argv.push_back(a.data());
    lammps = lammps_open(argv.size(), argv.data(), mpi_communicator, nullptr);
    AssertThrow(lammps != nullptr,
                ExcMessage("LAMMPS could not be opened (lammps_open)."));
    if (root)
      out << "LAMMPS " << lammps_version(lammps) << " in-process on "
          << Utilities::MPI::n_mpi_processes(mpi_communicator)
          << " rank(s); its log: " << log << std::endl;
  }



  void
  ParticleStudy::Implementation::create_system()
  {
    const bool   sheared = p.shear_rate > 0;
    const double n       = p.lattice_cells;
    const double a       = p.box_length / n;
    const double T       = p.temperature;
    const auto   num     = [](const double x) { return number_to_string(x); };

    command("units lj");
    command("dimension 3");
    command("atom_style hybrid sphere dipole");
    command("atom_modify map array");
    command("boundary p p p");
    // Simple cubic start: density 1/a^3 gives the lattice spacing a.
    command("lattice sc " + num(1. / (a * a * a)));
    const std::string cells = "0 " + std::to_string(p.lattice_cells);
    command(sheared ? "region box prism " + cells + " " + cells + " " + cells +
                        " 0 0 0" :
                      "region box block " + cells + " " + cells + " " + cells);
    command("create_box 2 box");
    command("create_atoms 1 box");
    const std::string seed = std::to_string(p.random_seed);
    if (p.n_large > 0)
      command("set type 1 type/subset 2 " + std::to_string(p.n_large) + " " +
              seed);
    for (unsigned int species = 0; species < 2; ++species)
      {
        const std::string t = std::to_string(species + 1);
        command("mass " + t + " " + num(p.mass(species)));
        if ((species == 0 ? p.n_small : p.n_large) == 0)
          continue;
        command("set type " + t + " diameter " + num(p.diameter(species)));
        command("set type " + t + " mass " + num(p.mass(species)));
        command("set type " + t + " dipole/random " +
                std::to_string(p.random_seed + 17 * (species + 1)) + " " +
                num(p.dipole(species)));
      }
    command("velocity all create " + num(T) + " " + seed +
            " mom yes rot yes dist gaussian");
    if (sheared)
      command("velocity all ramp vx 0.0 " + num(p.shear_rate * p.box_length) +
              " y 0.0 " + num(p.box_length) + " sum yes units box");
  }



  void
  ParticleStudy::Implementation::set_up_interactions()
  {
    // After create_system(), or after read_restart (which restores the box
    // and the atoms with their velocities, spins and dipoles, but not the
    // styles' settings, the fixes or the computes).
    const double sigma = p.size_ratio;
    const auto   num   = [](const double x) { return number_to_string(x); };

    // WCA (4.3) between all pairs, plus the real-space part of the dipolar
    // sums; the reciprocal part from the kspace style (metallic boundaries:
    // LAMMPS' dipolar Ewald/PPPM have no surface term).
    const std::string rc = num(p.real_space_cutoff);
    using DipolarSolver  = ParticleParameters::DipolarSolver;
    if (p.dipolar_solver == DipolarSolver::pppm_dipole)
      command("pair_style lj/cut/dipole/long " + num(wca_factor) + " " + rc);
    else if (p.dipolar_solver == DipolarSolver::ewald_disp)
      command("pair_style lj/long/dipole/long cut long " + num(wca_factor) +
              " " + rc);
    else
      command("pair_style lj/cut " + num(wca_factor * sigma));
    for (unsigned int i = 0; i < 2; ++i)
      for (unsigned int j = i; j < 2; ++j)
        {
          const double contact = 0.5 * (p.diameter(i) + p.diameter(j));
          command("pair_coeff " + std::to_string(i + 1) + " " +
                  std::to_string(j + 1) + " 1.0 " + num(contact) + " " +
                  num(wca_factor * contact));
        }
    command("pair_modify shift yes");
    if (p.dipolar_solver == DipolarSolver::pppm_dipole)
      command("kspace_style pppm/dipole " + num(p.solver_accuracy));
    else if (p.dipolar_solver == DipolarSolver::ewald_disp)
      command("kspace_style ewald/disp " + num(p.solver_accuracy));
    command("neighbor 0.3 bin");
    command("neigh_modify delay 0 every 1 check yes");
    command("timestep " + num(p.time_step));
    command("thermo_style custom step temp pe xy cpu");
    command("thermo_modify norm yes flush yes");
    command("thermo 1000");

    bath.lammps      = lammps;
    bath.vorticity_z = p.vorticity_torque ? -0.5 * p.shear_rate : 0.;
    for (unsigned int species = 0; species < 2; ++species)
      {
        bath.friction[species + 1] = p.rotational(species);
        bath.noise[species + 1] =
          std::sqrt(2. * p.rotational(species) * p.temperature / p.time_step);
      }
    saturation_sum      = p.n_small * p.dipole(0) + p.n_large * p.dipole(1);
    const PeriodicBox b = box();
    volume              = b.lengths[0] * b.lengths[1] * b.lengths[2];
  }



  void
  ParticleStudy::Implementation::begin_segment(const uint64_t first_step)
  {
    // The run is a chain of segments that begin at step 0 and at every
    // restart, from the restart file (save_checkpoint()). Each segment
    // defines every fix afresh, seeds the noise from the step it starts at
    // (LAMMPS' generator states are not in its restart file) and starts
    // LAMMPS' run at that step with its full set-up. A run resumed from the
    // restart of a step thus repeats the uninterrupted run to the bit on
    // the same number of ranks; on another number it continues the same
    // stochastic process on another path.
    const bool   sheared = p.shear_rate > 0;
    const double T       = p.temperature;
    const auto   num     = [](const double x) { return number_to_string(x); };
    if (fixes_defined)
      {
        command("unfix integrate");
        command("unfix translational_bath");
        if (p.langevin_parameter > 0)
          command("unfix field");
        command("unfix rotational_bath");
        if (sheared)
          command("unfix shear");
      }
    // The seed of LAMMPS' generator: positive and at most 9e8 after LAMMPS
    // adds the rank to it; at step 0 the one of the runs before restarts
    // existed.
    const uint64_t translational_seed =
      1 + (p.random_seed + 97ull * first_step) % (900000000ull - 65536);

    command("fix integrate all nve/sphere update dipole");
    // Translational bath: Gamma_T = M / (damp ratio_type) in LAMMPS.
    const double damp = p.mass(0) / p.translational(0);
    const double ratio_large =
      p.mass(1) / (damp * p.translational(1)); // Gamma_Tl = M_l/(damp r)
    command("fix translational_bath all langevin " + num(T) + " " + num(T) +
            " " + num(damp) + " " + std::to_string(translational_seed) +
            " scale 2 " + num(ratio_large));
    if (p.langevin_parameter > 0)
      command("fix field all efield " + num(p.field_strength * direction[0]) +
              " " + num(p.field_strength * direction[1]) + " 0.0");
    command("fix rotational_bath all external pf/callback 1 1");
    if (sheared)
      {
        // fix deform shears the box it finds when the segment's run starts.
        command("fix shear all deform 1 xy erate " + num(p.shear_rate) +
                " remap v flip yes");
        if (!fixes_defined)
          {
            command("compute peculiar all temp/deform");
            command("thermo_modify temp peculiar");
          }
        command("fix_modify translational_bath temp peculiar");
      }
    fixes_defined = true;

    bath.generator.seed(p.random_seed +
                        1000003ull *
                          Utilities::MPI::this_mpi_process(mpi_communicator) +
                        15485863ull * first_step);
    bath.normal.reset();
    const FixExternalFnPtr callback = &rotational_bath_callback;
    lammps_set_fix_external_callback(lammps,
                                     "rotational_bath",
                                     callback,
                                     &bath);
    run_start = first_step;
    first_run = true;
  }



  PeriodicBox
  ParticleStudy::Implementation::box() const
  {
    double lo[3], hi[3], xy, yz, xz;
    int    periodic[3], changed;
    lammps_extract_box(lammps, lo, hi, &xy, &yz, &xz, periodic, &changed);
    PeriodicBox b;
    for (unsigned int d = 0; d < 3; ++d)
      {
        b.lower[d]   = lo[d];
        b.lengths[d] = hi[d] - lo[d];
      }
    b.xy = xy;
    b.xz = xz;
    b.yz = yz;
    return b;
  }



  void
  ParticleStudy::Implementation::run_steps(const unsigned int n_steps)
  {
    // One run from the segment's first step (0, or the step of its
    // restart) to the end, in pieces: `start/stop` keep fix deform's strain
    // continuous (it shears the box it finds at `start`), and `pre yes` on
    // the segment's first piece initialises every fix
    // (doc/particles_research.md).
    std::ostringstream c;
    c << "run " << n_steps << " start " << run_start << " stop " << total_steps
      << " pre " << (first_run ? "yes" : "no") << " post no";
    command(c.str());
    first_run = false;
    step += n_steps;
  }



  void
  ParticleStudy::Implementation::sample()
  {
    const int nlocal =
      *static_cast<int *>(lammps_extract_global(lammps, "nlocal"));
    auto **x    = static_cast<double **>(lammps_extract_atom(lammps, "x"));
    auto **v    = static_cast<double **>(lammps_extract_atom(lammps, "v"));
    auto **mu   = static_cast<double **>(lammps_extract_atom(lammps, "mu"));
    auto **om   = static_cast<double **>(lammps_extract_atom(lammps, "omega"));
    auto  *type = static_cast<int *>(lammps_extract_atom(lammps, "type"));
    const PeriodicBox b     = box();
    const double      gamma = p.shear_rate;

    // Local sums: m (3), omega_z, y, y^2, v_x, y v_x, peculiar kinetic
    // energy 2x, rotational 2x, count; then the velocity bins.
    std::vector<double> s(11 + 2 * n_bins, 0.);
    for (int i = 0; i < nlocal; ++i)
      {
        const unsigned int species = type[i] - 1;
        const double       y       = x[i][1] - b.lower[1];
        for (unsigned int d = 0; d < 3; ++d)
          s[d] += mu[i][d];
        s[3] += om[i][2];
        s[4] += y;
        s[5] += y * y;
        s[6] += v[i][0];
        s[7] += y * v[i][0];
        const double u[3] = {v[i][0] - gamma * y, v[i][1], v[i][2]};
        s[8] += p.mass(species) * (u[0] * u[0] + u[1] * u[1] + u[2] * u[2]);
        const double w[3] = {om[i][0], om[i][1], om[i][2] - bath.vorticity_z};
        s[9] += p.moment_of_inertia(species) *
                (w[0] * w[0] + w[1] * w[1] + w[2] * w[2]);
        s[10] += 1;
        const unsigned int bin =
          std::min<unsigned int>(n_bins - 1,
                                 static_cast<unsigned int>(
                                   std::max(0., y / b.lengths[1] * n_bins)));
        s[11 + bin] += v[i][0];
        s[11 + n_bins + bin] += 1;
      }
    std::vector<double> t(s.size());
    MPI_Allreduce(s.data(),
                  t.data(),
                  s.size(),
                  MPI_DOUBLE,
                  MPI_SUM,
                  mpi_communicator);
    const double N = t[10];
    const double slope =
      (t[7] / N - t[4] / N * t[6] / N) / (t[5] / N - t[4] / N * t[4] / N);
    std::array<double, n_observables> o = {{t[0] / saturation_sum,
                                            t[1] / saturation_sum,
                                            t[2] / saturation_sum,
                                            t[3] / N,
                                            slope,
                                            t[8] / (3. * N),
                                            t[9] / (3. * N)}};
    samples.push_back(o);
    for (unsigned int k = 0; k < n_bins; ++k)
      {
        bin_velocity[k] += t[11 + k];
        bin_count[k] += t[11 + n_bins + k];
      }
    magnetization_csv << step << ',' << std::fixed << std::setprecision(4)
                      << step * p.time_step << std::setprecision(6) << ','
                      << o[0] << ',' << o[1] << ',' << o[2] << ','
                      << o[0] * direction[0] + o[1] * direction[1] << ','
                      << o[0] * direction[1] - o[1] * direction[0] << ','
                      << o[3] << '\n';
  }



  void
  ParticleStudy::Implementation::gather(
    std::vector<std::array<double, 3>> &positions,
    std::vector<std::array<double, 3>> &dipoles,
    std::vector<std::array<double, 3>> &velocities,
    std::vector<int>                   &types)
  {
    const unsigned int  n = p.n_particles;
    std::vector<double> buffer(3 * n);
    char x_name[] = "x", mu_name[] = "mu", v_name[] = "v", type_name[] = "type";
    const auto unpack = [&](std::vector<std::array<double, 3>> &to) {
      to.resize(n);
      for (unsigned int i = 0; i < n; ++i)
        to[i] = {{buffer[3 * i], buffer[3 * i + 1], buffer[3 * i + 2]}};
    };
    lammps_gather_atoms(lammps, x_name, 1, 3, buffer.data());
    unpack(positions);
    lammps_gather_atoms(lammps, mu_name, 1, 3, buffer.data());
    unpack(dipoles);
    lammps_gather_atoms(lammps, v_name, 1, 3, buffer.data());
    unpack(velocities);
    types.resize(n);
    lammps_gather_atoms(lammps, type_name, 0, 1, types.data());
  }



  void
  ParticleStudy::Implementation::analyse_clusters()
  {
    const auto                         start = std::chrono::steady_clock::now();
    std::vector<std::array<double, 3>> x, mu, v;
    std::vector<int>                   type;
    gather(x, mu, v, type);
    std::vector<double> diameter(type.size());
    for (unsigned int i = 0; i < type.size(); ++i)
      diameter[i] = p.diameter(type[i] - 1);
    const ClusterAnalysis clusters(x, mu, diameter, box());
    cluster_rows.push_back({{double(step),
                             double(clusters.n_clusters()),
                             clusters.average_size(),
                             double(clusters.n_bonds())}});
    const auto distribution = clusters.size_distribution();
    if (size_histogram.size() < distribution.size())
      size_histogram.resize(distribution.size(), 0.);
    for (unsigned int s = 0; s < distribution.size(); ++s)
      size_histogram[s] += distribution[s];
    wall_analysis +=
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start)
        .count();
  }



  void
  ParticleStudy::Implementation::write_snapshot()
  {
    if (!output.write_graphics)
      return;
    std::vector<std::array<double, 3>> x, mu, v;
    std::vector<int>                   type;
    gather(x, mu, v, type);
    std::vector<double> diameter(type.size());
    for (unsigned int i = 0; i < type.size(); ++i)
      diameter[i] = p.diameter(type[i] - 1);
    const PeriodicBox     b = box();
    const ClusterAnalysis clusters(x, mu, diameter, b);
    if (!root)
      return;

    // VTK XML polydata: one vertex per particle; ParaView's Glyph filter
    // shows the dipoles as arrows and the diameters as sphere sizes.
    const unsigned int n = x.size();
    // All digits: the snapshot is the exact state (the restart test
    // compares them).
    std::ostringstream f;
    f << std::setprecision(17);
    f << "<?xml version=\"1.0\"?>\n<VTKFile type=\"PolyData\" "
         "version=\"0.1\" byte_order=\"LittleEndian\">\n<PolyData>\n"
      << "<Piece NumberOfPoints=\"" << n << "\" NumberOfVerts=\"" << n
      << "\" NumberOfLines=\"0\" NumberOfStrips=\"0\" NumberOfPolys=\"0\">\n"
      << "<PointData Scalars=\"species\" Vectors=\"dipole\">\n";
    const auto vectors = [&](const char                               *name,
                             const std::vector<std::array<double, 3>> &data) {
      f << "<DataArray type=\"Float64\" Name=\"" << name
        << "\" NumberOfComponents=\"3\" format=\"ascii\">\n";
      for (const auto &a : data)
        f << a[0] << ' ' << a[1] << ' ' << a[2] << '\n';
      f << "</DataArray>\n";
    };
    vectors("dipole", mu);
    vectors("velocity", v);
    f << "<DataArray type=\"Int32\" Name=\"species\" format=\"ascii\">\n";
    for (const int t : type)
      f << t - 1 << '\n';
    f << "</DataArray>\n<DataArray type=\"Float64\" Name=\"diameter\" "
         "format=\"ascii\">\n";
    for (const double d : diameter)
      f << d << '\n';
    f << "</DataArray>\n<DataArray type=\"Int32\" Name=\"cluster_size\" "
         "format=\"ascii\">\n";
    for (unsigned int i = 0; i < n; ++i)
      f << clusters.cluster_sizes()[clusters.cluster_of_particle()[i]] << '\n';
    f << "</DataArray>\n</PointData>\n<Points>\n";
    // Positions wrapped into the (possibly tilted) box.
    std::vector<std::array<double, 3>> wrapped(n);
    for (unsigned int i = 0; i < n; ++i)
      {
        std::array<double, 3> d = {{x[i][0] - b.lower[0] - 0.5 * b.lengths[0],
                                    x[i][1] - b.lower[1] - 0.5 * b.lengths[1],
                                    x[i][2] - b.lower[2] - 0.5 * b.lengths[2]}};
        d                       = b.minimum_image(d);
        for (unsigned int c = 0; c < 3; ++c)
          wrapped[i][c] = d[c] + b.lower[c] + 0.5 * b.lengths[c];
      }
    vectors("positions", wrapped);
    f << "</Points>\n<Verts>\n<DataArray type=\"Int32\" "
         "Name=\"connectivity\" format=\"ascii\">\n";
    for (unsigned int i = 0; i < n; ++i)
      f << i << '\n';
    f << "</DataArray>\n<DataArray type=\"Int32\" Name=\"offsets\" "
         "format=\"ascii\">\n";
    for (unsigned int i = 0; i < n; ++i)
      f << i + 1 << '\n';
    f << "</DataArray>\n</Verts>\n</Piece>\n</PolyData>\n</VTKFile>\n";

    std::ostringstream name;
    name << "particles-" << std::setw(4) << std::setfill('0') << n_snapshots++
         << ".vtp";
    writer.write_text_file(name.str(), f.str());
    snapshot_records.emplace_back(step * p.time_step, name.str());
    writer.write_pvd("particles.pvd", snapshot_records);
  }



  ParticleStudy::ParticleStudy(const MPI_Comm            mpi_communicator,
                               const ParticleParameters &parameters,
                               const std::string        &scene_name,
                               const OutputParameters   &output,
                               std::ostream             &screen)
    : implementation(std::make_unique<Implementation>(mpi_communicator,
                                                      parameters,
                                                      scene_name,
                                                      output,
                                                      screen))
  {
  }



  ParticleStudy::~ParticleStudy() = default;



  ParticleStudy::Result
  ParticleStudy::run()
  {
    Implementation &s = *implementation;
    const auto     &p = s.p;
    if (s.root)
      {
        s.out << "ferroslosh: scene <" << s.scene_name
              << ">, physics: particles (3-D molecular dynamics), on "
              << Utilities::MPI::n_mpi_processes(s.mpi_communicator)
              << " MPI rank(s)" << std::endl;
        s.out << "Particles: N = " << p.n_particles << " (small " << p.n_small
              << ", large " << p.n_large << ", size ratio "
              << (p.n_large > 0 ? number_to_string(p.size_ratio) : "-")
              << ") in a cubic box L* = " << fixed(p.box_length) << std::endl
              << "  phi = " << p.volume_fraction
              << ", lambda_s = " << p.dipolar_coupling
              << ", alpha = " << p.langevin_parameter
              << " (H* = " << fixed(p.field_strength)
              << "), theta = " << p.field_angle
              << " deg, gamma* = " << p.shear_rate << ", T* = " << p.temperature
              << std::endl
              << "  Gamma_T* = " << p.translational_friction
              << ", Gamma_R* = " << fixed(p.rotational_friction);
        if (p.n_large > 0)
          s.out << "; large: Gamma_T* = " << p.large_translational_friction
                << ", Gamma_R* = " << fixed(p.large_rotational_friction);
        s.out << std::endl
              << "  dipolar solver " << option_name(p.dipolar_solver);
        if (p.dipolar_solver != ParticleParameters::DipolarSolver::none)
          s.out << " (accuracy " << p.solver_accuracy << ", real-space cutoff "
                << p.real_space_cutoff << ")";
        s.out << ", dt* = " << p.time_step << ", " << p.equilibration_steps
              << " + " << p.sampling_steps << " steps" << std::endl;
        if (!p.vorticity_torque)
          s.out << "  control experiment: rotational drag toward zero spin, "
                   "without the flow's vorticity (<Vorticity torque> = false)"
                << std::endl;
      }
    s.writer.create_directory();
    s.open_lammps();
    s.total_steps = uint64_t(p.equilibration_steps) + p.sampling_steps;
    if (!p.resume)
      Checkpoint::remove(s.mpi_communicator, s.writer.directory());
    const bool resumed = s.load_checkpoint();
    if (!resumed)
      {
        s.create_system();
        s.set_up_interactions();
      }
    s.begin_segment(s.step);
    if (!resumed)
      {
        s.magnetization_csv
          << "# M (over M_sat = sum |m_i|) along x, y, z, theta, theta - pi/2 "
             "and the mean spin omega_z, every <Sample interval> steps\n"
          << "step,t,Mx,My,Mz,M_theta,M_theta_minus_pi_half,omega_z\n";
        s.write_snapshot();
      }
    const auto clock   = [] { return std::chrono::steady_clock::now(); };
    const auto seconds = [](const auto a, const auto b) {
      return std::chrono::duration<double>(b - a).count();
    };
    const uint64_t neq      = p.equilibration_steps;
    const uint64_t interval = p.checkpoint_interval;
    const auto     t0       = clock();
    const auto elapsed = [&] { return s.wall_before + seconds(t0, clock()); };
    while (s.step < s.total_steps)
      {
        uint64_t next = s.total_steps;
        if (s.step < neq)
          next = std::min(next, neq);
        else
          {
            const uint64_t since = s.step - neq;
            next                 = std::min(
              {next,
                               s.step + p.sample_interval - since % p.sample_interval,
                               s.step + p.cluster_interval - since % p.cluster_interval});
          }
        if (p.snapshot_interval > 0)
          next = std::min<uint64_t>(next,
                                    s.step + p.snapshot_interval -
                                      s.step % p.snapshot_interval);
        if (interval > 0)
          next = std::min(next, s.step + interval - s.step % interval);
        s.run_steps(next - s.step);
        if (s.step == neq)
          s.wall_equilibration = elapsed();
        if (s.step > neq)
          {
            const uint64_t since = s.step - neq;
            if (since % p.sample_interval == 0)
              s.sample();
            if (since % p.cluster_interval == 0)
              s.analyse_clusters();
          }
        if (p.snapshot_interval > 0 && s.step % p.snapshot_interval == 0 &&
            s.step < s.total_steps)
          s.write_snapshot();
        if (interval > 0 && s.step % interval == 0 && s.step < s.total_steps)
          {
            s.save_checkpoint(elapsed());
            if (s.step == p.stop_after_step)
              {
                if (s.root)
                  s.out << "Stopped after the restart of step " << s.step
                        << " (<Checkpoint/Stop after step>); run the scene "
                           "again to continue."
                        << std::endl;
                Result result;
                result.stopped = true;
                return result;
              }
          }
      }
    s.wall_sampling = elapsed() - s.wall_equilibration;
    s.write_snapshot();
    const Result result = s.report();
    Checkpoint::remove(s.mpi_communicator, s.writer.directory());
    return result;
  }
} // namespace ferroslosh
