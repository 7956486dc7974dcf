#ifndef ferroslosh_sloshing_capillary_wave_h
#define ferroslosh_sloshing_capillary_wave_h

#include <array>
#include <complex>

namespace ferroslosh
{
  /**
   * The Faddeeva function w(z) = exp(-z^2) erfc(-i z) for complex z, by
   * Weideman's rational series (SIAM J. Numer. Anal. 31, 1994) with 64
   * terms in the upper half plane and w(z) = 2 exp(-z^2) - w(-z) below it.
   * Relative accuracy about 1e-13 where it matters here.
   */
  std::complex<double>
  faddeeva(const std::complex<double> z);

  /**
   * Prosperetti's initial-value solution (Phys. Fluids 24, 1981) for a
   * small-amplitude capillary wave A(t) cos(k x) between two fluids of the
   * same kinematic viscosity nu, started from rest with A(0) = A0: Eqs.
   * (2.91)-(2.93) of the dissertation, written for any wave number k (the
   * dissertation's form is k = 1: nu there is nu k^2 here).
   */
  class CapillaryWave
  {
  public:
    CapillaryWave(const double rho_1,
                  const double rho_2,
                  const double nu,
                  const double sigma,
                  const double wave_number,
                  const double initial_amplitude);

    /** A(t). */
    double
    amplitude(const double time) const;

    /** The inviscid frequency omega_0 = sqrt(sigma k^3 / (rho_1 + rho_2)). */
    double
    inviscid_frequency() const;

    /** The roots z_i of (2.92). */
    const std::array<std::complex<double>, 4> &
    roots() const;

  private:
    double                              a0, nu_k2, omega_0, beta;
    std::array<std::complex<double>, 4> z;
    std::array<std::complex<double>, 4> weight;
  };
} // namespace ferroslosh

#endif
