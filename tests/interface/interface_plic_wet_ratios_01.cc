// Edge wet ratios (Eqs. 2.59, 2.65, 2.66, 2.70, 2.72) and segments against
// cuts computed by hand, one per case, also with reflected normals. Edges in
// the order left, right, bottom, top.

#include <ferroslosh/interface/plic.h>

#include "../tests.h"

using namespace ferroslosh;
using dealii::deallog;

namespace
{
  void
  check(const std::string &name,
        const double       nx,
        const double       ny,
        const double       f,
        const double       dx,
        const double       dy)
  {
    const double alpha  = Plic::line_constant(nx, ny, f, dx, dy);
    const auto   ratios = Plic::edge_wet_ratios(nx, ny, alpha, dx, dy);
    deallog << name << ": alpha = " << alpha << ", wet ratios " << ratios[0]
            << ' ' << ratios[1] << ' ' << ratios[2] << ' ' << ratios[3];
    std::array<double, 4> ends;
    if (Plic::segment(nx, ny, alpha, dx, dy, ends))
      deallog << ", segment (" << ends[0] << ", " << ends[1] << ") - ("
              << ends[2] << ", " << ends[3] << ")";
    deallog << std::endl;
  }
} // namespace



int
main()
{
  initlog();
  // (4-1): n = (1, 1), f = 1/8 on the unit square: the triangle with legs
  // 0.5, alpha = 0.5: left 0.5, right 0, bottom 0.5, top 0.
  check("(4-1) n=(1,1) f=1/8", 1, 1, 0.125, 1, 1);
  // (4-2): f = 7/8: alpha = 1.5: left 1, right 0.5, bottom 1, top 0.5.
  check("(4-2) n=(1,1) f=7/8", 1, 1, 0.875, 1, 1);
  // (4-3) after the rotation of Fig. 2.4: n = (1, 2), f = 1/2: alpha = 1.5,
  // the line x + 2y = 1.5: left 0.75, right 0.25, bottom 1, top 0.
  check("(4-3) n=(1,2) f=1/2", 1, 2, 0.5, 1, 1);
  // The same reflected, n = (-1, -2): fluid in the upper right: left 0.25,
  // right 0.75, bottom 0, top 1.
  check("(4-3) n=(-1,-2) f=1/2", -1, -2, 0.5, 1, 1);
  // (4-4): n = (2, 1) on a 2 x 1 cell, f = 0.5: a = 4, b = 1, alpha =
  // 0.5 * 4 + 0.5 = 2.5, the line 2x + y = 2.5: left 1, right 0, bottom
  // 1.25/2 = 0.625, top 0.75/2 = 0.375.
  check("(4-4) n=(2,1) 2x1 f=1/2", 2, 1, 0.5, 2, 1);
  // (3): n = (1, 0), a vertical line x = 0.6 on a 2 x 1 cell with f = 0.3:
  // left 1, right 0, bottom 0.3, top 0.3.
  check("(3) n=(1,0) 2x1 f=0.3", 1, 0, 0.3, 2, 1);
  // (3) with the fluid above: n = (0, -1), f = 0.25: y >= 0.75: left 0.25,
  // right 0.25, bottom 0, top 1.
  check("(3) n=(0,-1) f=1/4", 0, -1, 0.25, 1, 1);
  // Full and empty cells, cases (1) and (2).
  check("(1) f=1", 0.6, 0.8, 1, 1, 1);
  check("(2) f=0", 0.6, 0.8, 0, 1, 1);
  // The strip of Fig. 2.3: the fluid of the (4-1) cell within 0.25 of its
  // left edge: the trapezoid 0.25 * (0.5 + 0.25) / 2 = 0.09375.
  deallog << "strip [0, 0.25] x [0, 1] of (4-1): "
          << Plic::sub_rectangle_area(1, 1, 0.5, 0, 0.25, 0, 1)
          << " (expected 0.09375)" << std::endl;
}
