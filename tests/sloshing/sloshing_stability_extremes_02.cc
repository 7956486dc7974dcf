// Stability at the extremes of chapter 3, the lowest viscosity of Fig. 3.12
// (0.012 mPa s): benchmarks/sloshing/inputs/stability_low_viscosity.prm,
// with generalized alpha and the energy-stable momentum form, checked as
// stability_extremes.h states. With the advective form the same run
// diverges after t = 1 s (doc/sloshing.md).

#include <deal.II/base/mpi.h>

#include "stability_extremes.h"

int
main(int argc, char *argv[])
{
  dealii::Utilities::MPI::MPI_InitFinalize mpi(argc, argv, 1);
  initlog();
  check_stability_extreme("stability_low_viscosity");
}
