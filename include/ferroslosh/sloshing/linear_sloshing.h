#ifndef ferroslosh_sloshing_linear_sloshing_h
#define ferroslosh_sloshing_linear_sloshing_h

#include <vector>

namespace ferroslosh
{
  /**
   * Linear sloshing in a rectangular tank of length L and depth h shaken by
   * x_b = A sin(w t), for the start our scenes use: the fluid at rest in the
   * tank frame and the body force -x_b'' from t = 0 (doc/sloshing.md).
   * The elevation is the sum over the odd modes n of
   * \f[ \eta_n(t) = \frac{Q_n}{\omega_n^2 - \omega^2}
   *     \left(\sin\omega t - \frac{\omega}{\omega_n}\sin\omega_n t\right)
   *     \cos k_n \xi , \quad Q_n = \frac{\omega_n^2}{g} c_n A \omega^2 ,
   *     c_n = -\frac{4 L}{(n\pi)^2} , \f]
   * xi = x + L/2, averaged over a column [xi_0, xi_0 + dx] as the column
   * sums of f measure it.
   */
  class LinearSloshing
  {
  public:
    LinearSloshing(const double       length,
                   const double       depth,
                   const double       amplitude,
                   const double       frequency,
                   const double       gravity,
                   const double       column_start,
                   const double       column_width,
                   const unsigned int n_odd_modes = 2000);

    /** Elevation above the still surface (m) at time t. */
    double
    elevation(const double time) const;

    /** omega_1 (rad/s). */
    double
    first_mode() const;

  private:
    double              omega;
    std::vector<double> omegas, coefficients;
  };
} // namespace ferroslosh

#endif
