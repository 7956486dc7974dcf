// Helpers of the VOF cells shared by the files that implement
// InterfaceTracker (interface_tracker.cc, interface_surface_tension.cc).
// Internal: not installed, not part of the interface.
#ifndef ferroslosh_source_interface_vof_cells_h
#define ferroslosh_source_interface_vof_cells_h

namespace ferroslosh
{
  namespace internal
  {
    /**
     * Volume fractions this close to 0 or 1 are snapped to it by the
     * redistribution (their content moved to neighbouring interface cells),
     * and count as empty or full in the height functions.
     */
    constexpr double snap_tolerance = 1e-12;

    inline bool
    is_partial(const double f)
    {
      return f > 0 && f < 1;
    }
  } // namespace internal
} // namespace ferroslosh

#endif
