#ifndef ferroslosh_interface_plic_h
#define ferroslosh_interface_plic_h

#include <array>

namespace ferroslosh
{
  /**
   * The geometry of a piecewise linear interface (PLIC) in one rectangular
   * cell [0, dx] x [0, dy], Sec. 2.2.2.3, Eqs. (2.55)-(2.72). The fluid is
   * the part of the cell where
   * \f[ n_x x + n_y y \le \alpha , \f]
   * so that n points out of the fluid (n = -grad f, Youngs). Any signs of
   * n are accepted: the cell is reflected so that both components are
   * non-negative, which is the rotation of Fig. 2.4, and reflected back.
   * The normal does not need to be normalised; (0, 0) is not allowed.
   *
   * Edges are numbered as deal.II numbers faces: 0 = left (x = 0),
   * 1 = right (x = dx), 2 = bottom (y = 0), 3 = top (y = dy).
   */
  namespace Plic
  {
    /**
     * Area of the fluid below the line in [0, dx] x [0, dy], Eq. (2.56),
     * written per case as the triangle (4-1), the trapezoids (4-3), (4-4)
     * and the cell minus a triangle (4-2) so that no case subtracts nearly
     * equal numbers when a normal component is small.
     */
    double
    cut_area(const double nx,
             const double ny,
             const double alpha,
             const double dx,
             const double dy);

    /**
     * The line constant alpha for which cut_area() = f dx dy: the analytic
     * inversion of Eq. (2.56) in its four cases, Eqs. (2.58), (2.64),
     * (2.69), (2.71). Case (4-2) uses the root of (2.62) in the form
     * alpha = a + b - sqrt(2 (1 - f) a b), a = n_x dx, b = n_y dy, which is
     * (2.64) without its cancellation. f is clamped to [0, 1].
     */
    double
    line_constant(const double nx,
                  const double ny,
                  const double f,
                  const double dx,
                  const double dy);

    /**
     * The edge wet ratios f_w (Eqs. 2.59, 2.65, 2.66, 2.70, 2.72): the
     * fraction of each edge's length that lies in the fluid, in the face
     * order above.
     */
    std::array<double, 4>
    edge_wet_ratios(const double nx,
                    const double ny,
                    const double alpha,
                    const double dx,
                    const double dy);

    /**
     * Area of the fluid inside the sub-rectangle [x0, x1] x [y0, y1] of
     * the cell: the volume a strip of the donor cell carries across a face
     * (the geometric flux of Fig. 2.3).
     */
    double
    sub_rectangle_area(const double nx,
                       const double ny,
                       const double alpha,
                       const double x0,
                       const double x1,
                       const double y0,
                       const double y1);

    /**
     * End points (x0, y0, x1, y1) of the interface segment inside the cell.
     * Returns false (and leaves `ends` alone) if the line misses the cell.
     */
    bool
    segment(const double           nx,
            const double           ny,
            const double           alpha,
            const double           dx,
            const double           dy,
            std::array<double, 4> &ends);
  } // namespace Plic
} // namespace ferroslosh

#endif
