// The magnetic part of the harvester scene of CoupledHarvester (Scene/Physics
// = magnetics, flow, interface[, surface tension]): the field on the whole
// domain, the Kelvin force it hands the flow and the coil EMF, in the step
// order of Fig. 2.10 (the time loop is in time_loop.cc).

#include <ferroslosh/coupling/coupled_harvester.h>
#include <ferroslosh/interface/interface_tracker.h>
#include <ferroslosh/magnetic/magnetic_problem.h>

#include <algorithm>
#include <cstdint>
#include <iomanip>
#include <sstream>

namespace ferroslosh
{
  template <int dim>
  void
  CoupledHarvester<dim>::setup_coupled_field(
    const std::vector<double> &volume_fraction,
    const double               rms_start,
    const double               rms_end)
  {
    // The domain mesh was made with the flow's (make_flow_mesh()).
    setup_magnetics();
    using Coupling              = SceneParameters::Coupling;
    const Coupling     coupling = parameters.scene.coupling;
    const std::string &law =
      option_name(parameters.magnetics.magnetization_law);
    const bool nonlinear = parameters.magnetics.magnetization_law !=
                           MagneticParameters::MagnetizationLaw::linear;
    typename MagneticProblem<dim>::PicardReport report{1, 0., 0, 0.};
    {
      // One-way coupling keeps the field of the magnets alone (no fluid).
      TimerOutput::Scope scope(timer, "magnetics: first solve");
      if (coupling == Coupling::one_way || !nonlinear)
        {
          magnetics->assemble_system(coupling == Coupling::one_way ?
                                       std::vector<double>(tank.n_cells(), 0.) :
                                       volume_fraction);
          magnetics->build_preconditioner();
          const auto cg        = magnetics->solve();
          report.cg_iterations = cg.iterations;
        }
      else
        report = magnetics->solve_nonlinear(volume_fraction);
    }
    pcout << "Magnetic solve (" << option_name(coupling)
          << " coupling): " << report.cg_iterations << " CG iterations";
    if (nonlinear && coupling != Coupling::one_way)
      pcout << ", " << report.iterations << " Picard iterations (" << law
            << " law), last relative change of chi " << std::scientific
            << std::setprecision(1) << report.change << std::defaultfloat;
    pcout << std::endl;
    if (coupling == Coupling::one_way)
      {
        const auto moments          = magnetics->cell_field_moments();
        magnet_field.field_integral = moments.field_integral;
        magnet_field.field_gradient = moments.field_gradient_mean;
        magnet_field.flux_integral =
          magnetics->flux_integrals(layout.coil_region).flux_density;
        run_summary.magnet_flux_linkage =
          coil_linkages(magnet_field.flux_integral);
        // M = chi(|H0|) H0: the law at each cell's mean field of the
        // magnets, fixed for the run (chi itself for the linear law).
        magnet_field.susceptibility.resize(tank.n_cells());
        for (unsigned int c = 0; c < tank.n_cells(); ++c)
          magnet_field.susceptibility[c] = parameters.magnetics.susceptibility(
            magnet_field.field_integral[c].norm() / tank.cell_volume(),
            parameters.materials.susceptibility);
        if (parameters.flow.kelvin_force_form ==
            SloshingParameters::KelvinForceForm::interface)
          {
            // The cell mean of H0.
            magnet_field.kelvin_potential.resize(tank.n_cells());
            for (unsigned int c = 0; c < tank.n_cells(); ++c)
              magnet_field.kelvin_potential[c] =
                FluidMagnetization::one_way_kelvin_potential(
                  magnet_field.susceptibility[c],
                  (magnet_field.field_integral[c] *
                   magnet_field.field_integral[c]) /
                    (tank.cell_volume() * tank.cell_volume()));
          }
      }
    coil_emf = std::make_unique<CoilEmf>(rms_start, rms_end);
  }



  template <int dim>
  void
  CoupledHarvester<dim>::transfer_volume_fraction_to_field(
    const std::vector<double> &volume_fraction,
    const bool                 solve)
  {
    if (parameters.scene.coupling == SceneParameters::Coupling::one_way)
      return;
    if (!solve)
      {
        // The matrix of the new susceptibility (with a nonlinear law at
        // the chi_1 of the last re-solve), the field left as it is.
        TimerOutput::Scope scope(timer, "magnetics: update");
        magnetics->update_volume_fraction(volume_fraction);
        return;
      }
    if (parameters.magnetics.magnetization_law !=
        MagneticParameters::MagnetizationLaw::linear)
      {
        // Picard iterations on chi_1 from the last step's, each an update
        // and a warm solve, timed phase by phase.
        const auto report = magnetics->resolve(volume_fraction, &timer);
        field_counters.solves += report.iterations;
        field_counters.iterations += report.cg_iterations;
        ++field_counters.resolves;
        field_counters.max_picard =
          std::max(field_counters.max_picard, report.iterations);
        return;
      }
    {
      TimerOutput::Scope scope(timer, "magnetics: update");
      magnetics->update_volume_fraction(volume_fraction);
    }
    {
      TimerOutput::Scope scope(timer, "magnetics: AMG");
      magnetics->prepare_preconditioner();
    }
    TimerOutput::Scope scope(timer, "magnetics: solve");
    const auto         report =
      magnetics->solve(parameters.magnetics.extrapolated_start);
    ++field_counters.solves;
    ++field_counters.resolves;
    field_counters.iterations += report.iterations;
  }



  template <int dim>
  void
  CoupledHarvester<dim>::transfer_magnetic_force_to_fluid(
    const std::vector<double>   &volume_fraction,
    std::vector<Tensor<1, dim>> &force,
    std::vector<double>         &potential)
  {
    using Coupling          = SceneParameters::Coupling;
    const Coupling coupling = parameters.scene.coupling;
    force.clear();
    potential.clear();
    if (coupling == Coupling::none)
      return;
    TimerOutput::Scope scope(timer, "magnetics: force");
    if (parameters.flow.kelvin_force_form ==
        SloshingParameters::KelvinForceForm::interface)
      {
        // -phi_K grad H(f), phi_K = mu0 chi_1 |H_1|^2 / 2 (the flow solver
        // adds it to the surface tension's coefficient of grad H).
        // One-way: the magnets' field H0, computed once.
        potential =
          coupling == Coupling::two_way ?
            magnetics->cell_kelvin_potentials(interface->get_normals()) :
            magnet_field.kelvin_potential;
        return;
      }
    if (coupling == Coupling::two_way)
      force = magnetics->cell_kelvin_forces();
    else
      {
        // M = chi H0 where the fluid is, with field_gradient the cell mean
        // of (H0 . grad) H0.
        force.resize(tank.n_cells());
        for (unsigned int c = 0; c < tank.n_cells(); ++c)
          force[c] = FluidMagnetization::one_way_kelvin_factor(
                       volume_fraction[c],
                       magnet_field.susceptibility[c]) *
                     magnet_field.field_gradient[c];
      }
  }



  template <int dim>
  void
  CoupledHarvester<dim>::record_coil_flux(
    const double               time,
    const std::vector<double> &volume_fraction)
  {
    // The adjoints of the flux functionals, recomputed every `refresh`
    // steps as the fluid (and so the matrix) moves on.
    const unsigned int refresh = parameters.magnetics.adjoint_refresh_interval;
    if (refresh > 0 &&
        parameters.scene.coupling != SceneParameters::Coupling::one_way &&
        coil_emf->n_samples() % refresh == 0)
      {
        TimerOutput::Scope scope(timer, "magnetics: adjoints");
        magnetics->compute_flux_adjoints(layout.coil_region);
      }
    TimerOutput::Scope scope(timer, "magnetics: flux");
    // The flux integral and its part mu0 int M.
    Tensor<1, dim> flux, magnetization;
    if (parameters.scene.coupling == SceneParameters::Coupling::one_way)
      {
        // The magnets' own flux plus mu0 chi int f H0 of the fluid's
        // magnetization; tank cells lie inside the coil region.
        for (unsigned int c = 0; c < tank.n_cells(); ++c)
          magnetization += vacuum_permeability *
                           magnet_field.susceptibility[c] * volume_fraction[c] *
                           magnet_field.field_integral[c];
        flux = magnet_field.flux_integral + magnetization;
      }
    else
      {
        const auto integrals = magnetics->flux_integrals(layout.coil_region);
        flux                 = integrals.flux_density;
        magnetization        = integrals.magnetization_part;
        // The adjoints belong to the coil region: correct the integrals
        // just computed rather than computing them again.
        if (refresh > 0)
          flux += magnetics->flux_correction();
      }
    coil_emf->add(time, coil_linkages(flux));
    if (coil_emf->n_samples() == 1)
      {
        run_summary.initial_flux_linkage = coil_linkages(flux);
        run_summary.initial_magnetization_linkage =
          coil_linkages(magnetization);
        pcout << std::scientific << std::setprecision(6)
              << "Flux linkage at t = " << time << " s: horizontal "
              << 1e3 * run_summary.initial_flux_linkage[CoilEmf::horizontal]
              << " mWb, vertical "
              << 1e3 * run_summary.initial_flux_linkage[CoilEmf::vertical]
              << " mWb" << std::defaultfloat << std::endl;
      }
  }



  template <int dim>
  void
  CoupledHarvester<dim>::write_coil_records()
  {
    writer.write_text_file("emf.csv", coil_emf->emf_csv());
    writer.write_text_file("flux_linkage.csv", coil_emf->linkage_csv());
  }



  template <int dim>
  void
  CoupledHarvester<dim>::finish_coil_emf()
  {
    write_coil_records();
    const auto rms         = coil_emf->rms();
    run_summary.emf_rms    = rms;
    const auto   peak      = coil_emf->peak();
    const auto   window    = parameters.flow.rms_cycle_window();
    const double frequency = parameters.flow.excitation_frequency;
    const double mean_solve_its =
      field_counters.solves > 0 ?
        double(field_counters.iterations) / field_counters.solves :
        0.;
    pcout << std::scientific << std::setprecision(6)
          << "emf_rms_horizontal = " << rms[CoilEmf::horizontal]
          << " V, emf_rms_vertical = " << rms[CoilEmf::vertical]
          << " V (cycles " << window.first << " to " << window.second << " at "
          << std::defaultfloat << frequency << " Hz";
    if (parameters.flow.settling_time > 0)
      pcout << " from t = " << parameters.flow.settling_time << " s";
    pcout << ")" << std::endl;
    if (parameters.magnetics.field_update_interval > 1)
      pcout << "Field re-solves: " << field_counters.resolves << " of "
            << state.step << " steps (<Magnetics/Field update interval> = "
            << parameters.magnetics.field_update_interval << ")" << std::endl;
    const unsigned int    samples = parameters.flow.emf_samples_per_cycle;
    std::array<double, 2> resampled{};
    if (samples > 0)
      {
        // 64 bits: up to 1e5 samples per cycle times any number of cycles.
        resampled = coil_emf->rms_resampled(std::uint64_t(samples) *
                                            (window.second - window.first));
        run_summary.emf_rms_resampled = resampled;
        pcout << std::scientific << std::setprecision(6)
              << "emf_rms_resampled_horizontal = "
              << resampled[CoilEmf::horizontal]
              << " V, emf_rms_resampled_vertical = "
              << resampled[CoilEmf::vertical] << " V (the linkage at "
              << samples << " times per cycle)" << std::defaultfloat
              << std::endl;
      }
    JsonObject emf;
    emf.set("coupling", option_name(parameters.scene.coupling))
      .set("frequency_Hz", frequency)
      .set("acceleration_amplitude_m_per_s2",
           parameters.flow.excitation_amplitude *
             std::pow(2 * numbers::PI * frequency, 2))
      .set("settling_time_s", parameters.flow.settling_time)
      .set("rms_window_s",
           std::vector<double>{parameters.flow.rms_time_window().first,
                               parameters.flow.rms_time_window().second})
      .set("emf_rms_horizontal_V", rms[CoilEmf::horizontal])
      .set("emf_rms_vertical_V", rms[CoilEmf::vertical])
      .set("emf_peak_horizontal_V", peak[CoilEmf::horizontal])
      .set("emf_peak_vertical_V", peak[CoilEmf::vertical])
      .set("field_solves", field_counters.solves)
      .set("field_cg_iterations_per_solve", mean_solve_its)
      .set("field_amg_builds", magnetics->n_preconditioner_builds());
    if (samples > 0)
      emf.set("emf_samples_per_cycle", samples)
        .set("emf_rms_resampled_horizontal_V", resampled[CoilEmf::horizontal])
        .set("emf_rms_resampled_vertical_V", resampled[CoilEmf::vertical]);
    if (parameters.magnetics.adjoint_refresh_interval > 0 &&
        parameters.scene.coupling != SceneParameters::Coupling::one_way)
      emf.set("field_adjoint_cg_iterations", magnetics->n_adjoint_iterations());
    if (parameters.magnetics.magnetization_law !=
          MagneticParameters::MagnetizationLaw::linear &&
        parameters.scene.coupling != SceneParameters::Coupling::one_way)
      {
        const double mean_picard =
          field_counters.resolves > 0 ?
            double(field_counters.solves) / field_counters.resolves :
            0.;
        pcout << "Nonlinear field re-solves (" << std::defaultfloat
              << option_name(parameters.magnetics.magnetization_law)
              << " law): " << field_counters.resolves << ", " << std::fixed
              << std::setprecision(2) << mean_picard
              << " Picard iterations on average, " << field_counters.max_picard
              << " at most" << std::defaultfloat << std::endl;
        emf
          .set("magnetization_law",
               option_name(parameters.magnetics.magnetization_law))
          .set("field_resolves", field_counters.resolves)
          .set("picard_iterations_per_resolve", mean_picard)
          .set("picard_iterations_max", field_counters.max_picard);
      }
    results.set("emf", emf);
  }



  // Explicit instantiations of the members defined here.
  template void
  CoupledHarvester<2>::setup_coupled_field(const std::vector<double> &,
                                           const double,
                                           const double);
  template void
  CoupledHarvester<2>::transfer_volume_fraction_to_field(
    const std::vector<double> &,
    const bool);
  template void
  CoupledHarvester<2>::transfer_magnetic_force_to_fluid(
    const std::vector<double> &,
    std::vector<Tensor<1, 2>> &,
    std::vector<double> &);
  template void
  CoupledHarvester<2>::record_coil_flux(const double,
                                        const std::vector<double> &);
  template void
  CoupledHarvester<2>::write_coil_records();
  template void
  CoupledHarvester<2>::finish_coil_emf();
  template void
  CoupledHarvester<3>::setup_coupled_field(const std::vector<double> &,
                                           const double,
                                           const double);
  template void
  CoupledHarvester<3>::transfer_volume_fraction_to_field(
    const std::vector<double> &,
    const bool);
  template void
  CoupledHarvester<3>::transfer_magnetic_force_to_fluid(
    const std::vector<double> &,
    std::vector<Tensor<1, 3>> &,
    std::vector<double> &);
  template void
  CoupledHarvester<3>::record_coil_flux(const double,
                                        const std::vector<double> &);
  template void
  CoupledHarvester<3>::write_coil_records();
  template void
  CoupledHarvester<3>::finish_coil_emf();
} // namespace ferroslosh
