#ifndef ferroslosh_core_parameter_bounds_h
#define ferroslosh_core_parameter_bounds_h

// Shared by the .cc files that declare the parameters (not installed).

namespace ferroslosh
{
  namespace
  {
    /** The bounds of the Patterns of lengths (m): a positive length, and
     * far beyond any tank, coil or magnet this code is meant for. */
    const double minimum_length = 1e-4;
    const double maximum_length = 1e3;
  } // namespace
} // namespace ferroslosh

#endif
