#ifndef ferroslosh_particles_magnetization_theory_h
#define ferroslosh_particles_magnetization_theory_h

#include <vector>

namespace ferroslosh
{
  namespace MagnetizationTheory
  {
    /** The Langevin function L(a) = coth a - 1/a (appendix A.1, Eq. 2), with
     * its series below |a| = 1e-3. */
    double
    langevin(const double a);

    /** L'(a) = 1/a^2 - 1/sinh^2 a. */
    double
    langevin_derivative(const double a);

    /** One species of point dipoles: number density n* = N/V*, dipole m*. */
    struct Species
    {
      double number_density;
      double dipole;
    };

    /**
     * Magnetization M* = sum_i n_i m_i L(m_i H_e / T) of ideal dipoles in the
     * field H_e (reduced units of Eq. 4.8).
     */
    double
    langevin_magnetization(const std::vector<Species> &species,
                           const double                field,
                           const double                temperature);

    /** Saturation magnetization sum_i n_i m_i. */
    double
    saturation_magnetization(const std::vector<Species> &species);

    /**
     * The second-order modified mean-field theory (MMF2, Ivanov & Kuznetsova
     * 2001) for a polydisperse system: M = M_L(H_e) with
     * \f$H_e = H + \frac{4\pi}{3} M_L(H) + \frac{(4\pi)^2}{144} M_L(H)
     * \frac{dM_L}{dH}(H)\f$. For one species this is
     * \f$\alpha_e = \alpha + \chi_L L(\alpha) + \frac{\chi_L^2}{16}
     * L(\alpha) L'(\alpha)\f$ with \f$\chi_L = 8\lambda\phi\f$.
     */
    double
    mmf2_magnetization(const std::vector<Species> &species,
                       const double                field,
                       const double                temperature);
  } // namespace MagnetizationTheory
} // namespace ferroslosh

#endif
