// InterfaceTracker::liquid_bodies(), the droplet count of the harvester
// scenes, on a hand-made field of a 10 x 6 tank (cells of 0.1 x 0.1 m):
// - a layer (rows 0-1, full) with a wave cell on top of it: one body;
// - a droplet of two half-full cells in row 4, apart from the layer: a
//   second body of volume 2 x 0.5 x 0.01 m^2;
// - a wisp cell of f = 1e-4 (flotsam below the threshold 1e-3): no body;
// - a cell at each end of row 3 (columns 0 and 9): two bodies in a walled
//   tank, one across the seam when periodic in x;
// - a cell touching the droplet only by a corner: a body of its own.
// Each count and volume is known exactly.

#include <ferroslosh/interface/interface_tracker.h>

#include "../tests.h"

using namespace ferroslosh;
using dealii::deallog;

int
main()
{
  initlog();
  const TankBlock<2>  tank(Point<2>(0., 0.), Point<2>(1., 0.6), {10, 6});
  std::vector<double> f(60, 0.);
  const auto          cell = [&](const unsigned int i,
                        const unsigned int j) -> double          &{
    return f[i + 10 * j];
  };
  for (unsigned int i = 0; i < 10; ++i)
    cell(i, 0) = cell(i, 1) = 1.;
  cell(5, 2) = 0.3;               // a crest, part of the layer
  cell(3, 4) = cell(4, 4) = 0.5;  // a droplet
  cell(7, 5)              = 1e-4; // flotsam
  cell(0, 3) = cell(9, 3) = 0.25; // at both walls (or across the seam)
  cell(5, 5)              = 0.2;  // by a corner of the droplet

  for (const bool periodic : {false, true})
    {
      InterfaceTracker<2> tracker(tank);
      tracker.set_periodic_x(periodic);
      tracker.set_volume_fractions(f);
      const auto bodies = tracker.liquid_bodies();
      deallog << (periodic ? "periodic" : "walled") << ": " << bodies.n_bodies
              << " bodies (exact " << (periodic ? 4 : 5) << "), the largest "
              << bodies.largest_volume << " m^2 (exact 0.203), detached "
              << bodies.detached_volume << " m^2 (exact 0.017)" << std::endl;
      const auto all = tracker.liquid_bodies(1e-5);
      deallog << "  threshold 1e-5: " << all.n_bodies << " bodies (exact "
              << (periodic ? 5 : 6) << "), detached " << all.detached_volume
              << " m^2 (exact 0.017001)" << std::endl;
    }
}
