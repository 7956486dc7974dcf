#include <ferroslosh/sloshing/capillary_wave.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <vector>

namespace ferroslosh
{
  namespace
  {
    constexpr unsigned int n_terms = 64;

    /** Weideman's coefficients a_1 ... a_N: the cosine coefficients of
     * f(theta) = exp(-t^2)(L^2 + t^2), t = L tan(theta / 2), on the 2M
     * equispaced angles theta_k = k pi / M (M = 2N). */
    struct WeidemanCoefficients
    {
      double              L;
      std::vector<double> a;
      WeidemanCoefficients()
        : L(std::sqrt(n_terms / std::sqrt(2.)))
        , a(n_terms + 1, 0.)
      {
        const int M = 2 * n_terms;
        for (unsigned int n = 1; n <= n_terms; ++n)
          {
            double sum = 0;
            for (int k = -M + 1; k <= M - 1; ++k)
              {
                const double theta = k * M_PI / M;
                const double t     = L * std::tan(0.5 * theta);
                sum += std::exp(-t * t) * (L * L + t * t) * std::cos(n * theta);
              }
            a[n] = sum / (2 * M);
          }
      }
    };
  } // namespace



  std::complex<double>
  faddeeva(const std::complex<double> z)
  {
    static const WeidemanCoefficients coefficients;
    const std::complex<double>        i(0, 1);
    if (z.imag() < 0)
      return 2. * std::exp(-z * z) - faddeeva(-z);
    const double               L = coefficients.L;
    const std::complex<double> Z = (L + i * z) / (L - i * z);
    // Horner: sum_{n=1}^{N} a_n Z^(n-1).
    std::complex<double> p = 0;
    for (unsigned int n = n_terms; n >= 1; --n)
      p = p * Z + coefficients.a[n];
    return 2. * p / ((L - i * z) * (L - i * z)) +
           1. / (std::sqrt(M_PI) * (L - i * z));
  }



  CapillaryWave::CapillaryWave(const double rho_1,
                               const double rho_2,
                               const double nu,
                               const double sigma,
                               const double k,
                               const double initial_amplitude)
    : a0(initial_amplitude)
    , nu_k2(nu * k * k)
    , omega_0(std::sqrt(sigma * k * k * k / (rho_1 + rho_2)))
    , beta(rho_1 * rho_2 / ((rho_1 + rho_2) * (rho_1 + rho_2)))
  {
    // (2.92) with nu -> nu k^2: z^4 + c3 z^3 + c2 z^2 + c1 z + c0 = 0,
    // solved by the Durand-Kerner iteration.
    const double s  = std::sqrt(nu_k2);
    const double c3 = -4 * beta * s, c2 = 2 * (1 - 6 * beta) * nu_k2,
                 c1       = 4 * (1 - 3 * beta) * nu_k2 * s,
                 c0       = (1 - 4 * beta) * nu_k2 * nu_k2 + omega_0 * omega_0;
    const auto polynomial = [&](const std::complex<double> x) {
      return (((x + c3) * x + c2) * x + c1) * x + c0;
    };
    const double radius =
      1 + std::max({std::abs(c3), std::abs(c2), std::abs(c1), std::abs(c0)});
    for (unsigned int r = 0; r < 4; ++r)
      z[r] = std::polar(0.5 * radius, 0.4 + r * M_PI / 2);
    for (unsigned int iteration = 0; iteration < 500; ++iteration)
      {
        double change = 0;
        for (unsigned int r = 0; r < 4; ++r)
          {
            std::complex<double> denominator = 1;
            for (unsigned int q = 0; q < 4; ++q)
              if (q != r)
                denominator *= z[r] - z[q];
            const std::complex<double> step = polynomial(z[r]) / denominator;
            z[r] -= step;
            change = std::max(change, std::abs(step));
          }
        if (change < 1e-15 * radius)
          break;
      }
    for (unsigned int r = 0; r < 4; ++r)
      if (!(std::abs(polynomial(z[r])) < 1e-10 * radius * radius * radius))
        throw std::runtime_error("CapillaryWave: the roots of (2.92) did "
                                 "not converge.");
    // (2.91): weights z_i / Z_i omega_0^2 A0 / (z_i^2 - nu k^2).
    for (unsigned int r = 0; r < 4; ++r)
      {
        std::complex<double> Z = 1;
        for (unsigned int q = 0; q < 4; ++q)
          if (q != r)
            Z *= z[q] - z[r];
        weight[r] = z[r] / Z * omega_0 * omega_0 * a0 / (z[r] * z[r] - nu_k2);
      }
  }



  double
  CapillaryWave::amplitude(const double time) const
  {
    const double ratio =
      4 * (1 - 4 * beta) * nu_k2 * nu_k2 /
      (8 * (1 - 4 * beta) * nu_k2 * nu_k2 + omega_0 * omega_0);
    double value = ratio * a0 * std::erfc(std::sqrt(nu_k2 * time));
    // exp(z^2 t) erfc(z sqrt t) = w(i z sqrt t), and exp(-nu k^2 t).
    const std::complex<double> i(0, 1);
    std::complex<double>       sum = 0;
    for (unsigned int r = 0; r < 4; ++r)
      sum += weight[r] * faddeeva(i * z[r] * std::sqrt(time));
    return value + std::exp(-nu_k2 * time) * sum.real();
  }



  double
  CapillaryWave::inviscid_frequency() const
  {
    return omega_0;
  }



  const std::array<std::complex<double>, 4> &
  CapillaryWave::roots() const
  {
    return z;
  }
} // namespace ferroslosh
