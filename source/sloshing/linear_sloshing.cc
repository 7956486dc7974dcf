#include <ferroslosh/sloshing/linear_sloshing.h>

#include <cmath>

namespace ferroslosh
{
  LinearSloshing::LinearSloshing(const double       length,
                                 const double       depth,
                                 const double       amplitude,
                                 const double       frequency,
                                 const double       gravity,
                                 const double       column_start,
                                 const double       column_width,
                                 const unsigned int n_odd_modes)
    : omega(2 * M_PI * frequency)
  {
    for (unsigned int m = 0; m < n_odd_modes; ++m)
      {
        const double n  = 2 * m + 1;
        const double k  = n * M_PI / length;
        const double wn = std::sqrt(gravity * k * std::tanh(k * depth));
        const double c  = -4 * length / (n * n * M_PI * M_PI);
        const double q  = wn * wn / gravity * c * amplitude * omega * omega;
        const double average = column_width > 0 ?
                                 (std::sin(k * (column_start + column_width)) -
                                  std::sin(k * column_start)) /
                                   (k * column_width) :
                                 std::cos(k * column_start);
        omegas.push_back(wn);
        coefficients.push_back(q / (wn * wn - omega * omega) * average);
      }
  }



  double
  LinearSloshing::elevation(const double time) const
  {
    double eta = 0;
    for (unsigned int m = 0; m < omegas.size(); ++m)
      eta += coefficients[m] * (std::sin(omega * time) -
                                omega / omegas[m] * std::sin(omegas[m] * time));
    return eta;
  }



  double
  LinearSloshing::first_mode() const
  {
    return omegas.front();
  }
} // namespace ferroslosh
