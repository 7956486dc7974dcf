#ifndef ferroslosh_magnetic_fluid_magnetization_h
#define ferroslosh_magnetic_fluid_magnetization_h

#include <ferroslosh/core/parameters.h>

#include <deal.II/base/numbers.h>
#include <deal.II/base/tensor.h>

namespace ferroslosh
{
  /** The permeability of free space mu_0 (H/m). */
  constexpr double vacuum_permeability = 4e-7 * dealii::numbers::PI;

  /**
   * The ferrofluid's own magnetization and field in a tank cell, Eqs.
   * (2.33)-(2.34): the cell holds the volume fraction f of fluid with
   * susceptibility chi_1, mixed to chi_bar (<Magnetics/Susceptibility
   * averaging>), and the field problem gives the cell's mixture field
   * H_bar. The fluid's share of the magnetization chi_bar H_bar, carried by
   * the fraction f, is M_1 = (chi_bar / f) H_bar, and its field is
   * H_1 = M_1 / chi_1. Every use of the relation (the graphics, the Picard
   * update of a nonlinear law, the Kelvin force and its interface
   * potential, and their one-way forms with the magnets' field) goes
   * through this one place.
   */
  struct FluidMagnetization
  {
    /** Volume fraction f, mixture susceptibility chi_bar, and the fluid's
     * chi_1. */
    double f = 0, chi_bar = 0, chi_1 = 0;

    /** The cell holds magnetizable fluid (f > 0 and chi_1 > 0); the
     * relations below need it. */
    bool
    has_fluid() const
    {
      return f > 0 && chi_1 > 0;
    }

    /** M_1 = (chi_bar / f) H_bar. */
    template <int dim>
    dealii::Tensor<1, dim>
    magnetization(const dealii::Tensor<1, dim> &H_bar) const
    {
      return chi_bar / f * H_bar;
    }

    /** H_1 = M_1 / chi_1. */
    template <int dim>
    dealii::Tensor<1, dim>
    field(const dealii::Tensor<1, dim> &H_bar) const
    {
      return magnetization(H_bar) / chi_1;
    }

    /** |H_1| = chi_bar |H_bar| / (f chi_1). */
    double
    field_norm(const double H_bar_norm) const
    {
      return chi_bar * H_bar_norm / (f * chi_1);
    }

    /** H_1 / H_bar = chi_bar / (f chi_1). */
    double
    field_factor() const
    {
      return chi_bar / (f * chi_1);
    }

    /** The Kelvin force density of the fluid in the cell, f mu0 (M_1 .
     * grad) H_1 = [mu0 chi_bar^2 / (f chi_1)] (H_bar . grad) H_bar (chi_1
     * held fixed over the cell): the factor in brackets. */
    double
    kelvin_factor() const
    {
      return vacuum_permeability * chi_bar * chi_bar / (f * chi_1);
    }

    /**
     * One-way coupling: the magnets' field H0 alone, not changed by the
     * fluid, magnetizes it to M = chi H0 (chi of the law at |H0|). The
     * Kelvin force density f mu0 (M . grad) H0 = [f mu0 chi] (H0 . grad)
     * H0: the factor in brackets.
     */
    static double
    one_way_kelvin_factor(const double f, const double chi)
    {
      return vacuum_permeability * chi * f;
    }

    /** One-way coupling: the interface's Kelvin potential phi_K = mu0 chi
     * |H0|^2 / 2. */
    static double
    one_way_kelvin_potential(const double chi, const double H0_squared)
    {
      return 0.5 * vacuum_permeability * chi * H0_squared;
    }
  };
} // namespace ferroslosh

#endif
