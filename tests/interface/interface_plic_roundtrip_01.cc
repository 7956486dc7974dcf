// The PLIC geometry of Eqs. (2.55)-(2.72): for normals all around the circle
// (every quadrant, the axes, nearly-axis-aligned ones) and volume fractions
// in every case (4-1) ... (4-4) and (3), the line constant from
// Plic::line_constant() must give back the volume fraction through
// Plic::cut_area() to round-off, on a square and on a 2:1 cell. Prints how
// many samples fell in each case and the largest round-trip error in units
// of 1e-12 (so the diff sees any error above 1e-18 ... 1e-6 x 1e-12).

#include <ferroslosh/interface/plic.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <string>

#include "../tests.h"

using namespace ferroslosh;
using dealii::deallog;

namespace
{
  // The case of Sec. 2.2.2.3 a line falls in, in the reflected cell.
  std::string
  plic_case(double nx, double ny, double alpha, double dx, double dy)
  {
    if (nx < 0)
      {
        alpha -= nx * dx;
        nx = -nx;
      }
    if (ny < 0)
      {
        alpha -= ny * dy;
        ny = -ny;
      }
    if (nx == 0 || ny == 0)
      return "(3)";
    const bool beyond_x = alpha > nx * dx, beyond_y = alpha > ny * dy;
    if (!beyond_x && !beyond_y)
      return "(4-1)";
    if (beyond_x && beyond_y)
      return "(4-2)";
    return beyond_x ? "(4-3)" : "(4-4)";
  }
} // namespace



int
main()
{
  initlog();
  const double fractions[] =
    {1e-9, 1e-3, 0.05, 0.2, 0.35, 0.5, 0.65, 0.8, 0.95, 0.999, 1 - 1e-9};
  for (const auto &[dx, dy] : {std::pair{1.0, 1.0}, std::pair{2.0, 1.0}})
    {
      std::map<std::string, unsigned int> count;
      double                              max_error = 0;
      unsigned int                        n_samples = 0;
      for (unsigned int k = 0; k < 72; ++k)
        {
          const double angle = 2 * M_PI * k / 72 + (k % 9 == 4 ? 1e-7 : 0);
          double       nx = std::cos(angle), ny = std::sin(angle);
          if (std::abs(nx) < 1e-15)
            nx = 0;
          if (std::abs(ny) < 1e-15)
            ny = 0;
          for (const double f : fractions)
            {
              const double alpha = Plic::line_constant(nx, ny, f, dx, dy);
              const double back =
                Plic::cut_area(nx, ny, alpha, dx, dy) / (dx * dy);
              max_error = std::max(max_error, std::abs(back - f));
              ++count[plic_case(nx, ny, alpha, dx, dy)];
              ++n_samples;
            }
        }
      deallog << "cell " << dx << " x " << dy << ": " << n_samples
              << " samples;";
      for (const auto &[name, n] : count)
        deallog << ' ' << name << ' ' << n;
      deallog << std::endl
              << "  max |f(alpha(f)) - f| = " << max_error / 1e-12 << " x 1e-12"
              << std::endl;
    }

  // The end points: f = 0 and 1 give the cell's corner values of alpha.
  deallog << "alpha(0) = " << Plic::line_constant(0.6, -0.8, 0., 1., 1.)
          << ", alpha(1) = " << Plic::line_constant(0.6, -0.8, 1., 1., 1.)
          << " (expected -0.8 and 0.6)" << std::endl;
}
