#include <ferroslosh/core/output_writer.h>
#include <ferroslosh/particles/magnetization_theory.h>
#include <ferroslosh/particles/particle_study.h>

#include <algorithm>
#include <cmath>
#include <iomanip>
#include <iostream>
#include <sstream>

#include "particle_study_implementation.h"

// ParticleStudy's report: the block averages of every observable, the
// theory's magnetization, the tables on the screen and summary.json.

namespace ferroslosh
{
  namespace
  {
    ParticleStudy::Estimate
    block_estimate(const std::vector<double> &blocks)
    {
      ParticleStudy::Estimate e;
      const unsigned int      n = blocks.size();
      if (n == 0)
        return e;
      for (const double b : blocks)
        e.mean += b;
      e.mean /= n;
      if (n < 2)
        return e;
      double variance = 0;
      for (const double b : blocks)
        variance += (b - e.mean) * (b - e.mean);
      e.standard_error = std::sqrt(variance / (n - 1) / n);
      return e;
    }
  } // namespace

  using namespace internal;



  struct ParticleStudy::Implementation::Estimates
  {
    /** Standard errors of the block means; t_trans and t_rot the
     * temperatures, m_theta / m_perp / m_abs M along h, across it and
     * |M|. */
    Estimate mx, my, mz, spin, slope, t_trans, t_rot, m_theta, m_perp, m_abs;
    Estimate cluster_size;
    double   bonds = 0, m_sat = 0, langevin_law = 0, mmf2 = 0;
    unsigned int n_samples = 0, block_size = 0;
  };



  ParticleStudy::Implementation::Estimates
  ParticleStudy::Implementation::estimate() const
  {
    // Block means of every observable over the sampling phase.
    const unsigned int               n_samples  = samples.size();
    const unsigned int               block_size = n_samples / p.n_blocks;
    std::vector<std::vector<double>> blocks(n_observables + 3);
    for (unsigned int b = 0; b < p.n_blocks; ++b)
      {
        std::array<double, n_observables> mean = {};
        for (unsigned int k = b * block_size; k < (b + 1) * block_size; ++k)
          for (unsigned int o = 0; o < n_observables; ++o)
            mean[o] += samples[k][o] / block_size;
        for (unsigned int o = 0; o < n_observables; ++o)
          blocks[o].push_back(mean[o]);
        blocks[n_observables].push_back(mean[0] * direction[0] +
                                        mean[1] * direction[1]);
        blocks[n_observables + 1].push_back(mean[0] * direction[1] -
                                            mean[1] * direction[0]);
        blocks[n_observables + 2].push_back(
          std::sqrt(mean[0] * mean[0] + mean[1] * mean[1] + mean[2] * mean[2]));
      }
    std::vector<Estimate> b;
    for (const auto &observable : blocks)
      b.push_back(block_estimate(observable));
    Estimates e;
    e.n_samples  = n_samples;
    e.block_size = block_size;
    e.mx         = b[0];
    e.my         = b[1];
    e.mz         = b[2];
    e.spin       = b[3];
    e.slope      = b[4];
    e.t_trans    = b[5];
    e.t_rot      = b[6];
    e.m_theta    = b[7];
    e.m_perp     = b[8];
    e.m_abs      = b[9];

    // Theory for the same system: ideal dipoles (Langevin) and MMF2.
    using namespace MagnetizationTheory;
    const std::vector<Species> species = {{p.n_small / volume, p.dipole(0)},
                                          {p.n_large / volume, p.dipole(1)}};
    e.m_sat                            = saturation_magnetization(species);
    e.langevin_law =
      langevin_magnetization(species, p.field_strength, p.temperature) /
      e.m_sat;
    e.mmf2 =
      mmf2_magnetization(species, p.field_strength, p.temperature) / e.m_sat;

    // Clusters: C_avg (4.15) over the analyses, blocked like M.
    std::vector<double> c_avg;
    for (const auto &row : cluster_rows)
      c_avg.push_back(row[2]);
    std::vector<double> c_blocks;
    if (c_avg.size() >= 2 * p.n_blocks)
      {
        const unsigned int cb = c_avg.size() / p.n_blocks;
        for (unsigned int b = 0; b < p.n_blocks; ++b)
          {
            double m = 0;
            for (unsigned int k = b * cb; k < (b + 1) * cb; ++k)
              m += c_avg[k] / cb;
            c_blocks.push_back(m);
          }
      }
    else
      c_blocks = c_avg;
    e.cluster_size = block_estimate(c_blocks);
    for (const auto &row : cluster_rows)
      e.bonds += row[3] / cluster_rows.size();
    return e;
  }



  void
  ParticleStudy::Implementation::print_estimates(const Estimates &e) const
  {
    const Estimate &mx = e.mx, &my = e.my, &mz = e.mz, &spin = e.spin,
                   &slope = e.slope, &t_trans = e.t_trans, &t_rot = e.t_rot,
                   &m_theta = e.m_theta, &m_perp = e.m_perp, &m_abs = e.m_abs;
    const double m_sat = e.m_sat, langevin_law = e.langevin_law, mmf2 = e.mmf2;
    const bool   ideal =
      p.dipolar_solver == ParticleParameters::DipolarSolver::none;
    const bool sheared = p.shear_rate > 0;
    if (root)
      {
        const unsigned int n_samples = e.n_samples;
        const double t_block = e.block_size * p.sample_interval * p.time_step;
        out << "Sampled " << n_samples
            << " states over t* = " << fixed(p.sampling_steps * p.time_step, 2)
            << " in " << p.n_blocks << " blocks of t* = " << fixed(t_block, 2)
            << " (errors: standard errors of the block means)" << std::endl
            << "Magnetization over M_sat = " << fixed(m_sat, 6)
            << " (M* = M/M_sat x M_sat*):" << std::endl
            << "  M_x = " << with_error(mx) << ", M_y = " << with_error(my)
            << ", M_z = " << with_error(mz) << std::endl
            << "  M_theta = " << with_error(m_theta)
            << ", M_(theta-pi/2) = " << with_error(m_perp)
            << ", |M| = " << with_error(m_abs) << std::endl
            << "  Langevin law (ideal dipoles) " << fixed(langevin_law)
            << ", MMF2 " << fixed(mmf2) << std::endl;
        const auto verdict = [&](const std::string &what,
                                 const Estimate    &measured,
                                 const double       expected) {
          const double deviation = (measured.mean - expected) /
                                   std::max(measured.standard_error, 1e-300);
          out << "  " << what << ": expected " << fixed(expected)
              << ", measured " << with_error(measured) << ", "
              << fixed(deviation, 1) << " standard errors: "
              << (std::abs(deviation) <= 3 ? "within" : "NOT within")
              << " 3 standard errors" << std::endl;
        };
        if (ideal && !sheared)
          verdict("M_theta against the Langevin law L(alpha)",
                  m_theta,
                  langevin_law);
        if (!ideal && !sheared)
          out << "  M_theta against MMF2: "
              << fixed(100. * (m_theta.mean - mmf2) / mmf2, 2) << " % ("
              << (std::abs(m_theta.mean - mmf2) <= 0.03 * mmf2 ? "within" :
                                                                 "NOT within")
              << " 3%)" << std::endl;
        if (ideal && sheared && p.n_large == 0)
          {
            // A sheared paramagnet in linear response: dM/dt = Omega x M -
            // (M - chi H)/tau with tau = Gamma_R/(2T) (rotational diffusion),
            // chi H = alpha/3 M_sat; steady state with w = Omega_z tau.
            const double w =
              -0.5 * p.shear_rate * p.rotational(0) / (2. * p.temperature);
            const double m0  = p.langevin_parameter / 3.;
            const double det = 1. + w * w;
            out << "  Linear response of ideal dipoles in shear (Omega_z tau "
                << "= " << fixed(w) << ", alpha/3 = " << fixed(m0)
                << "):" << std::endl;
            verdict("M_x", mx, m0 * (direction[0] - w * direction[1]) / det);
            verdict("M_y", my, m0 * (direction[1] + w * direction[0]) / det);
          }
        out << "Spin <omega_z> = " << with_error(spin)
            << " (flow vorticity Omega_z = -gamma/2 = "
            << fixed(-0.5 * p.shear_rate) << ")" << std::endl;
        if (ideal && p.n_large == 0)
          {
            // Steady state of free dipoles: Gamma_R <omega - Omega> is the
            // mean field torque m x H = alpha T (M x h)/M_sat along z.
            const double field_torque =
              p.langevin_parameter * p.temperature *
              (mx.mean * direction[1] - my.mean * direction[0]);
            verdict("<omega_z> against Omega_z + <m x H>_z / Gamma_R",
                    spin,
                    -0.5 * p.shear_rate + field_torque / p.rotational(0));
          }
        out << "Streaming profile d<v_x>/dy = " << with_error(slope)
            << " (gamma = " << fixed(p.shear_rate) << ")" << std::endl;
        if (sheared)
          verdict("d<v_x>/dy against gamma", slope, p.shear_rate);
        out << "Temperatures: translational (peculiar) " << with_error(t_trans)
            << ", rotational (relative to Omega) " << with_error(t_rot)
            << " (T* = " << fixed(p.temperature) << ")" << std::endl
            << "Clusters (" << cluster_rows.size()
            << " analyses): C_avg = " << with_error(e.cluster_size)
            << ", bonds per particle " << fixed(e.bonds / p.n_particles)
            << std::endl;
        if (output.print_timing)
          out << "Wall time: equilibration " << fixed(wall_equilibration, 1)
              << " s, sampling " << fixed(wall_sampling, 1)
              << " s (cluster analysis " << fixed(wall_analysis, 1) << " s); "
              << fixed(1e3 * (wall_equilibration + wall_sampling) /
                         std::max<uint64_t>(total_steps, 1),
                       3)
              << " ms per step" << std::endl;
      }
  }



  void
  ParticleStudy::Implementation::write_profiles()
  {
    writer.write_text_file("magnetization.csv", magnetization_csv.str());
    std::ostringstream c;
    c << "# cluster analysis (energy criterion of Sec. 4.1) every <Cluster "
         "interval> steps\nstep,t,n_clusters,C_avg,bonds\n"
      << std::fixed << std::setprecision(6);
    for (const auto &row : cluster_rows)
      c << uint64_t(row[0]) << ',' << row[0] * p.time_step << ','
        << uint64_t(row[1]) << ',' << row[2] << ',' << uint64_t(row[3]) << '\n';
    writer.write_text_file("clusters.csv", c.str());
    std::ostringstream d;
    d << "# size distribution averaged over the analyses: clusters of size "
         "s per analysis, and the fraction of particles in them\n"
         "size,clusters,particle_fraction\n"
      << std::fixed << std::setprecision(6);
    for (unsigned int k = 0; k < size_histogram.size(); ++k)
      d << k + 1 << ',' << size_histogram[k] / cluster_rows.size() << ','
        << (k + 1) * size_histogram[k] / cluster_rows.size() / p.n_particles
        << '\n';
    writer.write_text_file("cluster_sizes.csv", d.str());
    std::ostringstream v;
    v << "# streaming velocity profile: y* (bin centre from the box bottom), "
         "<v_x>, gamma y\ny,vx,gamma_y\n"
      << std::fixed << std::setprecision(6);
    const double ly = box().lengths[1];
    for (unsigned int k = 0; k < n_bins; ++k)
      {
        const double y = (k + 0.5) * ly / n_bins;
        v << y << ','
          << (bin_count[k] > 0 ? bin_velocity[k] / bin_count[k] : 0.) << ','
          << p.shear_rate * y << '\n';
      }
    writer.write_text_file("velocity_profile.csv", v.str());
  }



  void
  ParticleStudy::Implementation::write_summary(const Estimates &e)
  {
    const auto json = [](const Estimate &x) {
      return JsonObject()
        .set("mean", x.mean)
        .set("standard_error", x.standard_error);
    };
    JsonObject system;
    system.set("n_particles", p.n_particles)
      .set("n_small", p.n_small)
      .set("n_large", p.n_large)
      .set("box_length", p.box_length)
      .set("volume_fraction", p.volume_fraction)
      .set("large_volume_fraction_actual",
           p.n_large * std::pow(p.size_ratio, 3) * pi / 6. / volume)
      .set("lambda_s", p.dipolar_coupling)
      .set("lambda_l", p.dipolar_coupling * std::pow(p.size_ratio, 3))
      .set("alpha", p.langevin_parameter)
      .set("field_strength_H", p.field_strength)
      .set("field_angle_deg", p.field_angle)
      .set("shear_rate", p.shear_rate)
      .set("dipolar_solver", option_name(p.dipolar_solver))
      .set("time_step", p.time_step)
      .set("equilibration_steps", p.equilibration_steps)
      .set("sampling_steps", p.sampling_steps);
    JsonObject magnetization;
    magnetization.set("M_sat_reduced", e.m_sat)
      .set("Mx", json(e.mx))
      .set("My", json(e.my))
      .set("Mz", json(e.mz))
      .set("M_theta", json(e.m_theta))
      .set("M_theta_minus_pi_half", json(e.m_perp))
      .set("M_magnitude", json(e.m_abs))
      .set("langevin_law", e.langevin_law)
      .set("mmf2", e.mmf2);
    JsonObject summary;
    summary.set("scene", scene_name)
      .set("physics", "particles")
      .set("mpi_ranks", Utilities::MPI::n_mpi_processes(mpi_communicator))
      .set("system", system)
      .set("magnetization_over_M_sat", magnetization)
      .set("spin_omega_z", json(e.spin))
      .set("velocity_slope", json(e.slope))
      .set("temperature_translational", json(e.t_trans))
      .set("temperature_rotational", json(e.t_rot))
      .set("cluster_average_size", json(e.cluster_size))
      .set("cluster_analyses", static_cast<unsigned int>(cluster_rows.size()))
      .set("wall_time_s",
           JsonObject()
             .set("equilibration", wall_equilibration)
             .set("sampling", wall_sampling)
             .set("cluster_analysis", wall_analysis))
      .set("ms_per_step",
           1e3 * (wall_equilibration + wall_sampling) /
             std::max<uint64_t>(total_steps, 1));
    writer.write_text_file("summary.json", summary.str() + "\n");
    if (root)
      out << "Wrote " << writer.directory()
          << "/{magnetization,clusters,cluster_sizes,velocity_profile}.csv, "
             "summary.json"
          << (output.write_graphics ? ", particles.pvd" : "") << std::endl;
  }



  ParticleStudy::Result
  ParticleStudy::Implementation::report()
  {
    const Estimates e = estimate();
    print_estimates(e);
    write_profiles();
    write_summary(e);
    Result result;
    result.m_x                     = e.mx;
    result.m_y                     = e.my;
    result.m_theta                 = e.m_theta;
    result.m_perpendicular         = e.m_perp;
    result.m_magnitude             = e.m_abs;
    result.spin                    = e.spin;
    result.cluster_size            = e.cluster_size;
    result.langevin_law            = e.langevin_law;
    result.mmf2                    = e.mmf2;
    result.wall_time_before_resume = wall_before;
    result.ms_per_step = 1e3 * (wall_equilibration + wall_sampling) /
                         std::max<uint64_t>(total_steps, 1);
    return result;
  }
} // namespace ferroslosh
