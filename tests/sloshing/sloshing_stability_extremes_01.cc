// Stability at the extremes of chapter 3, the highest viscosity of Fig. 3.12
// (48 mPa s): benchmarks/sloshing/inputs/stability_high_viscosity.prm, checked
// as stability_extremes.h states.

#include <deal.II/base/mpi.h>

#include "stability_extremes.h"

int
main(int argc, char *argv[])
{
  dealii::Utilities::MPI::MPI_InitFinalize mpi(argc, argv, 1);
  initlog();
  check_stability_extreme("stability_high_viscosity");
}
