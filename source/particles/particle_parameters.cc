#include <ferroslosh/core/parameters.h>
#include <ferroslosh/particles/particle_parameters.h>

#include <algorithm>
#include <cmath>
#include <sstream>

namespace ferroslosh
{
  namespace
  {
    const double pi = 3.14159265358979323846;

    /** 2^(1/6): the WCA cutoff of Eq. (4.3) in units of the pair diameter. */
    const double wca_factor = 1.12246204830937298;

    void
    require_in(const std::string &entry,
               const double       value,
               const double       lower,
               const bool         lower_open,
               const double       upper,
               const bool         upper_open,
               const std::string &unit = "")
    {
      const bool ok = (lower_open ? value > lower : value >= lower) &&
                      (upper_open ? value < upper : value <= upper);
      if (!ok)
        throw_out_of_range(entry,
                           number_to_string(value),
                           std::string(lower_open ? "(" : "[") +
                             number_to_string(lower) + ", " +
                             number_to_string(upper) +
                             (upper_open ? ")" : "]") +
                             (unit.empty() ? "" : " " + unit));
    }

    /** The largest count of steps: LAMMPS counts them in an int. */
    const int maximum_steps = 2000000000;
  } // namespace



  const std::vector<std::string> &
  option_names(ParticleParameters::DipolarSolver)
  {
    static const std::vector<std::string> names = {"pppm/dipole",
                                                   "ewald/disp",
                                                   "none"};
    return names;
  }



  const std::vector<std::string> &
  option_names(ParticleParameters::LadderEntry)
  {
    static const std::vector<std::string> names = {
      "",
      "Langevin parameter",
      "Shear rate",
      "Field angle",
      "Volume fraction",
      "Large particle volume fraction",
      "Dipolar coupling"};
    return names;
  }



  namespace
  {
    /** Particles: the system (sizes, fractions, couplings, field, shear,
     * friction, temperature). */
    void
    declare_system_entries(ParameterHandler &prm, const ParticleParameters &d)
    {
      prm.declare_entry("Number of particles",
                        std::to_string(d.n_particles),
                        Patterns::Integer(8, 64000),
                        "N = N_s + N_l, a cube n^3 with 2 <= n <= 40 (the run "
                        "starts from a simple cubic lattice); the split into "
                        "species follows from the volume fractions.");
      prm.declare_entry("Volume fraction",
                        number_to_string(d.volume_fraction),
                        Patterns::Double(1e-6, 0.4),
                        "Total volume fraction phi = phi_s + phi_l of Eq. "
                        "(4.12), in [1e-6, 0.4]; sets the cubic box.");
      prm.declare_entry("Large particle volume fraction",
                        number_to_string(d.large_volume_fraction),
                        Patterns::Double(0, 0.4),
                        "phi_l of Eq. (4.12), in [0, phi]; 0 is a monodisperse "
                        "system of small particles, phi one of large ones.");
      prm.declare_entry("Size ratio",
                        number_to_string(d.size_ratio),
                        Patterns::Double(1, 5),
                        "sigma_l / sigma_s, in [1, 5]; m_l = m_s sigma^3, "
                        "M_l = M_s sigma^3, I_l = I_s sigma^5 (Sec. 4.1).");
      prm.declare_entry("Dipolar coupling",
                        number_to_string(d.dipolar_coupling),
                        Patterns::Double(1e-6, 20),
                        "lambda_s = m_s*^2 / T* of Eq. (4.13), in [1e-6, 20]; "
                        "lambda_l = lambda_s sigma^3.");
      prm.declare_entry("Langevin parameter",
                        number_to_string(d.langevin_parameter),
                        Patterns::Double(0, 1000),
                        "alpha = m_s* H* / T* of Eq. (4.13), in [0, 1000].");
      prm.declare_entry("Field angle",
                        number_to_string(d.field_angle),
                        Patterns::Double(0, 360),
                        "theta of H = H (cos theta, sin theta, 0), in degrees, "
                        "[0, 360]; 90 is the flow-gradient direction y.");
      prm.declare_entry("Shear rate",
                        number_to_string(d.shear_rate),
                        Patterns::Double(0, 10),
                        "gamma* of the shear flow V = (gamma y, 0, 0), in [0, "
                        "10]; > 0 needs <Dipolar solver> = ewald/disp or none "
                        "(the box deforms into a triclinic one).");
      prm.declare_entry("Translational friction",
                        number_to_string(d.translational_friction),
                        Patterns::Double(1e-6),
                        "Gamma_Ts* of the small particles, Eq. (4.9), >= 1e-6 "
                        "(Eq. 4.16: 241 for water at 300 K, 10 in Sec. 4.2).");
      prm.declare_entry("Rotational friction",
                        number_to_string(d.rotational_friction),
                        Patterns::Double(1e-6),
                        "Gamma_Rs* of the small particles, >= 1e-6 (Eq. 4.16: "
                        "Gamma_Ts*/3).");
      prm.declare_entry("Large translational friction",
                        number_to_string(d.large_translational_friction),
                        Patterns::Double(1e-6),
                        "Gamma_Tl*, >= 1e-6 (Eq. 4.16: sigma Gamma_Ts*).");
      prm.declare_entry("Large rotational friction",
                        number_to_string(d.large_rotational_friction),
                        Patterns::Double(1e-6),
                        "Gamma_Rl*, >= 1e-6 (Eq. 4.16: sigma^3 Gamma_Rs*).");
      prm.declare_entry("Temperature",
                        number_to_string(d.temperature),
                        Patterns::Double(1e-6, 100),
                        "T* = k_B T / epsilon, in [1e-6, 100].");
    }



    /** Particles: the run (steps, sampling, output, dipolar solver,
     * ladders and replicas). */
    void
    declare_run_entries(ParameterHandler &prm, const ParticleParameters &d)
    {
      prm.declare_entry("Time step",
                        number_to_string(d.time_step),
                        Patterns::Double(0),
                        "dt*, > 0 and below min(M_i*/Gamma_Ti*, "
                        "I_i*/Gamma_Ri*) over the species present (the "
                        "friction relaxation times).");
      prm.declare_entry("Equilibration steps",
                        std::to_string(d.equilibration_steps),
                        Patterns::Integer(0, maximum_steps),
                        "Steps run before sampling, in [0, 2e9] with the "
                        "sampling steps.");
      prm.declare_entry("Sampling steps",
                        std::to_string(d.sampling_steps),
                        Patterns::Integer(0, maximum_steps),
                        "Steps sampled, >= <Sample interval> x <Number of "
                        "blocks>, and with the equilibration steps at most "
                        "2e9.");
      prm.declare_entry("Sample interval",
                        std::to_string(d.sample_interval),
                        Patterns::Integer(1, maximum_steps),
                        "M, the spin and the velocity profile are sampled "
                        "every this many steps, in [1, 2e9].");
      prm.declare_entry("Number of blocks",
                        std::to_string(d.n_blocks),
                        Patterns::Integer(2, maximum_steps),
                        "The sampling phase is cut into this many blocks; the "
                        "standard errors are those of the block means, in [2, "
                        "2e9].");
      prm.declare_entry("Cluster interval",
                        std::to_string(d.cluster_interval),
                        Patterns::Integer(1, maximum_steps),
                        "Cluster analysis every this many sampling steps, "
                        "in [1, 2e9].");
      prm.declare_entry("Snapshot interval",
                        std::to_string(d.snapshot_interval),
                        Patterns::Integer(0, maximum_steps),
                        "Particle snapshots (particles-NNNN.vtp) every this "
                        "many steps with <Output/Write graphics>, in [0, 2e9]; "
                        "0: the first and the last state only.");
      prm.declare_entry(
        "Random seed",
        std::to_string(d.random_seed),
        Patterns::Integer(1, 900000000),
        "Seed of the lattice species, the random dipoles, the "
        "velocities and the Brownian noise, in [1, 900000000].");
      prm.declare_entry(
        "Dipolar solver",
        option_name(d.dipolar_solver),
        option_pattern<ParticleParameters::DipolarSolver>(),
        "Long-range dipolar sums with metallic (tin-foil) "
        "boundaries: pppm/dipole (fast, orthogonal box only), "
        "ewald/disp (accepts the sheared box); none: no "
        "dipole-dipole interaction (ideal dipoles, for tests).");
      prm.declare_entry(
        "Solver accuracy",
        number_to_string(d.solver_accuracy),
        Patterns::Double(1e-12, 1e-2),
        "Absolute rms error of the dipolar forces in reduced "
        "units (LAMMPS' kspace accuracy), in [1e-12, 1e-2]. The "
        "dissertation's 1e-4 m_s*^2 is 3e-4 at lambda = 3; "
        "1e-4 is stricter.");
      prm.declare_entry("Real-space cutoff",
                        number_to_string(d.real_space_cutoff),
                        Patterns::Double(1),
                        "Real-space cutoff of the dipolar sums in sigma_s, "
                        "above the WCA range 2^(1/6) sigma_l and at most half "
                        "the box (doc/particles.md has the cutoffs the studies "
                        "use).");
      prm.declare_entry("Vorticity torque",
                        d.vorticity_torque ? "true" : "false",
                        Patterns::Bool(),
                        "true: the rotational drag is -Gamma_R (omega - Omega) "
                        "with the flow's vorticity Omega = (0, 0, -gamma/2), "
                        "Eq. (4.11). false: -Gamma_R omega, what stock LAMMPS' "
                        "fix langevin ... omega yes does; only for the control "
                        "experiment that shows what the vorticity term does.");
      prm.declare_entry("Ladder entry",
                        option_name(d.ladder_entry),
                        option_pattern<ParticleParameters::LadderEntry>(),
                        "Run a ladder of independent points instead of one "
                        "run: the entry of this section that takes the values "
                        "of <Ladder values> (empty: a single run). Each point "
                        "runs in <Output directory>/<entry>_<value>[_r<k>]/; "
                        "mpirun -np N spreads the points over the ranks "
                        "(doc/particles.md).");
      prm.declare_entry("Ladder values",
                        "",
                        Patterns::List(Patterns::Double(), 0),
                        "The values of <Ladder entry>, comma-separated; each "
                        "must be a valid value of that entry.");
      prm.declare_entry("Replicas",
                        std::to_string(d.replicas),
                        Patterns::Integer(1, 1000),
                        "Independent replicas of each point (a single run or "
                        "each ladder value), in [1, 1000]: replica k runs with "
                        "<Random seed> + 7919 k. Their spread gives a standard "
                        "error independent of the block averages.");
    }
  } // namespace



  void
  ParticleParameters::declare_parameters(ParameterHandler &prm)
  {
    const ParticleParameters defaults;
    prm.enter_subsection("Particles");
    declare_system_entries(prm, defaults);
    declare_run_entries(prm, defaults);
    prm.leave_subsection();
  }



  void
  ParticleParameters::parse_parameters(ParameterHandler &prm)
  {
    prm.enter_subsection("Particles");
    // The Patterns hold the counts in [0, 2e9].
    const auto get_count = [&prm](const std::string &entry) {
      return static_cast<unsigned int>(prm.get_integer(entry));
    };
    n_particles            = get_count("Number of particles");
    volume_fraction        = prm.get_double("Volume fraction");
    large_volume_fraction  = prm.get_double("Large particle volume fraction");
    size_ratio             = prm.get_double("Size ratio");
    dipolar_coupling       = prm.get_double("Dipolar coupling");
    langevin_parameter     = prm.get_double("Langevin parameter");
    field_angle            = prm.get_double("Field angle");
    shear_rate             = prm.get_double("Shear rate");
    translational_friction = prm.get_double("Translational friction");
    rotational_friction    = prm.get_double("Rotational friction");
    large_translational_friction =
      prm.get_double("Large translational friction");
    large_rotational_friction = prm.get_double("Large rotational friction");
    temperature               = prm.get_double("Temperature");
    time_step                 = prm.get_double("Time step");
    equilibration_steps       = get_count("Equilibration steps");
    sampling_steps            = get_count("Sampling steps");
    sample_interval           = get_count("Sample interval");
    n_blocks                  = get_count("Number of blocks");
    cluster_interval          = get_count("Cluster interval");
    snapshot_interval         = get_count("Snapshot interval");
    random_seed               = get_count("Random seed");
    dipolar_solver =
      get_option<DipolarSolver>(prm, "Particles", "Dipolar solver");
    solver_accuracy   = prm.get_double("Solver accuracy");
    real_space_cutoff = prm.get_double("Real-space cutoff");
    vorticity_torque  = prm.get_bool("Vorticity torque");
    ladder_entry = get_option<LadderEntry>(prm, "Particles", "Ladder entry");
    ladder_values.clear();
    const std::string values = prm.get("Ladder values");
    for (const auto &item : Utilities::split_string_list(values, ','))
      ladder_values.push_back(Utilities::string_to_double(item));
    replicas = prm.get_integer("Replicas");

    if ((ladder_entry == LadderEntry::none) != ladder_values.empty())
      throw InputError("The entries <Particles/Ladder entry> and "
                       "<Particles/Ladder values> go together: give both "
                       "(a ladder) or neither (a single run).");
    // Every point of a ladder is checked now, before any run starts: each
    // value against the Pattern of its entry (set and restored here), then
    // with the other entries.
    const auto fail = [this](const double value, const std::string &why) {
      throw InputError("The value " + number_to_string(value) +
                       " of <Particles/Ladder values> is not valid for "
                       "<Particles/" +
                       option_name(ladder_entry) + ">: " + why);
    };
    if (ladder_entry != LadderEntry::none)
      {
        const std::string &entry = option_name(ladder_entry);
        const std::string  kept  = prm.get(entry);
        for (const double value : ladder_values)
          try
            {
              prm.set(entry, number_to_string(value));
            }
          catch (const ExceptionBase &e)
            {
              std::ostringstream message;
              e.print_info(message);
              fail(value, Utilities::trim(message.str()));
            }
        prm.set(entry, kept);
      }
    prm.leave_subsection();
    check_and_derive();

    for (const double value : ladder_values)
      try
        {
          ladder_point(ladder_entry, value, replicas - 1);
        }
      catch (const InputError &e)
        {
          fail(value, e.what());
        }
  }



  ParticleParameters
  ParticleParameters::ladder_point(const LadderEntry  entry,
                                   const double       value,
                                   const unsigned int replica) const
  {
    ParticleParameters point = *this;
    point.ladder_entry       = LadderEntry::none;
    point.ladder_values.clear();
    point.replicas = 1;
    switch (entry)
      {
        case LadderEntry::none:
          break;
        case LadderEntry::langevin_parameter:
          point.langevin_parameter = value;
          break;
        case LadderEntry::shear_rate:
          point.shear_rate = value;
          break;
        case LadderEntry::field_angle:
          point.field_angle = value;
          break;
        case LadderEntry::volume_fraction:
          point.volume_fraction = value;
          break;
        case LadderEntry::large_particle_volume_fraction:
          point.large_volume_fraction = value;
          break;
        case LadderEntry::dipolar_coupling:
          point.dipolar_coupling = value;
          break;
      }
    point.random_seed = random_seed + 7919 * replica;
    point.check_and_derive();
    return point;
  }



  void
  ParticleParameters::check_and_derive()
  {
    const std::string s = "Particles/";
    lattice_cells =
      static_cast<unsigned int>(std::lround(std::cbrt(double(n_particles))));
    if (lattice_cells < 2 || lattice_cells > 40 ||
        lattice_cells * lattice_cells * lattice_cells != n_particles)
      throw_out_of_range(s + "Number of particles",
                         std::to_string(n_particles),
                         "a cube n^3 with 2 <= n <= 40 (8, 27, ..., 1000, "
                         "2197, 5832, ..., 64000)");
    // The ranges of single entries are the Patterns' (each ladder value was
    // checked against its entry's); what relates entries is checked here.
    require_in(s + "Large particle volume fraction",
               large_volume_fraction,
               0,
               false,
               volume_fraction,
               false);
    if (sampling_steps < double(sample_interval) * n_blocks)
      throw_out_of_range(s + "Sampling steps",
                         std::to_string(sampling_steps),
                         "[<Sample interval> x <Number of blocks>, inf) = [" +
                           std::to_string(sample_interval * n_blocks) +
                           ", inf)");
    if (double(equilibration_steps) + sampling_steps > 2e9)
      throw_out_of_range(s + "Sampling steps",
                         std::to_string(sampling_steps),
                         "[0, 2e9 - <Equilibration steps>]");
    // The seed of the last replica, <Random seed> + 7919 (<Replicas> - 1).
    if (random_seed < 1 || random_seed > 900000000)
      throw_out_of_range(s + "Random seed",
                         std::to_string(random_seed),
                         "[1, 900000000]");

    // Species counts from the volume fractions: N_l / N = phi_l / (phi_l +
    // phi_s sigma^3), Eq. (4.12) with N_s / N_l = phi_s / (phi_l sigma^-3).
    const double sigma3 = size_ratio * size_ratio * size_ratio;
    const double phi_s  = volume_fraction - large_volume_fraction;
    const double large_share =
      large_volume_fraction / (large_volume_fraction + phi_s * sigma3);
    n_large = static_cast<unsigned int>(std::lround(large_share * n_particles));
    n_small = n_particles - n_large;
    if (large_volume_fraction > 0 && n_large == 0)
      throw_out_of_range(s + "Large particle volume fraction",
                         number_to_string(large_volume_fraction),
                         "0 or large enough for at least one of the " +
                           std::to_string(n_particles) + " particles");
    if (phi_s > 0 && n_small == 0)
      throw_out_of_range(s + "Large particle volume fraction",
                         number_to_string(large_volume_fraction),
                         "phi or small enough to leave at least one small "
                         "particle");
    const double particle_volume = (n_small + n_large * sigma3) * pi / 6.;
    box_length                   = std::cbrt(particle_volume / volume_fraction);

    const double largest = (n_large > 0 ? size_ratio : 1.);
    if (box_length / lattice_cells < largest)
      throw InputError(
        "The entries <Particles/Volume fraction> = " +
        number_to_string(volume_fraction) +
        " and <Particles/Size ratio> = " + number_to_string(size_ratio) +
        " give a simple cubic start with spacing " +
        number_to_string(box_length / lattice_cells) +
        " below the largest diameter " + number_to_string(largest) +
        ": the particles would overlap; lower the volume fraction.");

    if (dipolar_solver == DipolarSolver::pppm_dipole && shear_rate > 0)
      throw InputError("The entry <Particles/Dipolar solver> = pppm/dipole "
                       "cannot run with <Particles/Shear rate> > 0: "
                       "LAMMPS' PPPM for dipoles refuses the triclinic "
                       "(sheared) box; use ewald/disp.");
    if (dipolar_solver != DipolarSolver::none)
      require_in(s + "Real-space cutoff",
                 real_space_cutoff,
                 wca_factor * largest,
                 true,
                 0.5 * box_length,
                 false,
                 "sigma_s (the WCA range of the largest pair up to half the "
                 "box length " +
                   number_to_string(box_length) + ")");

    dipole_small   = std::sqrt(dipolar_coupling * temperature);
    dipole_large   = dipole_small * sigma3;
    field_strength = langevin_parameter * temperature / dipole_small;

    double relaxation = 1e300;
    for (unsigned int species = 0; species < 2; ++species)
      if ((species == 0 ? n_small : n_large) > 0)
        relaxation =
          std::min({relaxation,
                    mass(species) / translational(species),
                    moment_of_inertia(species) / rotational(species)});
    require_in(s + "Time step",
               time_step,
               0,
               true,
               relaxation,
               true,
               "(below the shortest friction relaxation time M/Gamma_T, "
               "I/Gamma_R of the species present)");
  }



  double
  ParticleParameters::diameter(const unsigned int species) const
  {
    return species == 0 ? 1. : size_ratio;
  }


  double
  ParticleParameters::mass(const unsigned int species) const
  {
    const double d = diameter(species);
    return d * d * d;
  }


  double
  ParticleParameters::moment_of_inertia(const unsigned int species) const
  {
    // I = M sigma^2 / 10 (Sec. 4.1): I_l = I_s sigma^5.
    const double d = diameter(species);
    return 0.1 * mass(species) * d * d;
  }


  double
  ParticleParameters::dipole(const unsigned int species) const
  {
    return species == 0 ? dipole_small : dipole_large;
  }


  double
  ParticleParameters::translational(const unsigned int species) const
  {
    return species == 0 ? translational_friction : large_translational_friction;
  }


  double
  ParticleParameters::rotational(const unsigned int species) const
  {
    return species == 0 ? rotational_friction : large_rotational_friction;
  }
} // namespace ferroslosh
