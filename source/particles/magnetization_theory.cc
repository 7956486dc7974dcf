#include <ferroslosh/particles/magnetization_theory.h>

#include <cmath>

namespace ferroslosh
{
  namespace MagnetizationTheory
  {
    namespace
    {
      const double pi = 3.14159265358979323846;
    }


    double
    langevin(const double a)
    {
      if (std::abs(a) < 1e-3)
        return a / 3. - a * a * a / 45.;
      return 1. / std::tanh(a) - 1. / a;
    }


    double
    langevin_derivative(const double a)
    {
      if (std::abs(a) < 1e-3)
        return 1. / 3. - a * a / 15.;
      if (std::abs(a) > 300.)
        return 1. / (a * a);
      const double s = std::sinh(a);
      return 1. / (a * a) - 1. / (s * s);
    }


    double
    langevin_magnetization(const std::vector<Species> &species,
                           const double                field,
                           const double                temperature)
    {
      double m = 0;
      for (const auto &s : species)
        m += s.number_density * s.dipole *
             langevin(s.dipole * field / temperature);
      return m;
    }


    double
    saturation_magnetization(const std::vector<Species> &species)
    {
      double m = 0;
      for (const auto &s : species)
        m += s.number_density * s.dipole;
      return m;
    }


    double
    mmf2_magnetization(const std::vector<Species> &species,
                       const double                field,
                       const double                temperature)
    {
      double derivative = 0;
      for (const auto &s : species)
        derivative += s.number_density * s.dipole * s.dipole / temperature *
                      langevin_derivative(s.dipole * field / temperature);
      const double m_l = langevin_magnetization(species, field, temperature);
      const double effective_field =
        field + 4. * pi / 3. * m_l + 16. * pi * pi / 144. * m_l * derivative;
      return langevin_magnetization(species, effective_field, temperature);
    }
  } // namespace MagnetizationTheory
} // namespace ferroslosh
