#ifndef ferroslosh_core_initial_fluid_h
#define ferroslosh_core_initial_fluid_h

#include <ferroslosh/core/harvester_mesh.h>
#include <ferroslosh/core/parameters.h>

#include <deal.II/base/function.h>

#include <vector>

namespace ferroslosh
{
  /**
   * Volume fraction f of the fluid in every tank cell (in TankBlock order)
   * for the initial fluid of `geometry`: a flat layer of depth D (exact), a
   * muParser level set (the fluid where it is negative), or none.
   */
  template <int dim>
  std::vector<double>
  initial_volume_fractions(const TankBlock<dim>     &tank,
                           const GeometryParameters &geometry);

  /**
   * The fraction of `box` where `level_set` < 0, by adaptive sub-cell
   * integration: sub-boxes whose corner and centre values change sign are
   * split up to `max_depth` times; at the finest level the level set is
   * replaced by its linear interpolant on two triangles (2-D) and the cut
   * area computed exactly, so the error is O((h / 2^max_depth)^2) per cut
   * sub-cell. In 3-D the finest sub-boxes count by their centre's sign.
   */
  template <int dim>
  double
  volume_fraction_below_zero(const Function<dim>    &level_set,
                             const BoundingBox<dim> &box,
                             const unsigned int      max_depth = 10);
} // namespace ferroslosh

#endif
