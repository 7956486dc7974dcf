// The channel of the Poiseuille tests: a square of 2 x n cells, periodic in
// x (colorized boundary ids 0 and 1), no-slip walls at the bottom and top,
// and the flow's parameters that drive it: a body acceleration of 0.01
// m/s^2 along x, no gravity.

#ifndef ferroslosh_tests_periodic_channel_h
#define ferroslosh_tests_periodic_channel_h

#include <ferroslosh/sloshing/sloshing_parameters.h>

#include <deal.II/grid/grid_generator.h>
#include <deal.II/grid/grid_tools.h>

#include <deal.II/distributed/tria.h>

inline void
make_periodic_channel(
  dealii::parallel::distributed::Triangulation<2> &triangulation,
  const dealii::Point<2>                          &lower,
  const dealii::Point<2>                          &upper,
  const unsigned int                               n_across)
{
  using namespace dealii;
  GridGenerator::subdivided_hyper_rectangle(triangulation,
                                            {2, n_across},
                                            lower,
                                            upper,
                                            true);
  std::vector<GridTools::PeriodicFacePair<
    parallel::distributed::Triangulation<2>::cell_iterator>>
    pairs;
  GridTools::collect_periodic_faces(triangulation, 0, 1, 0, pairs);
  triangulation.add_periodicity(pairs);
}

inline ferroslosh::SloshingParameters
channel_flow_parameters()
{
  ferroslosh::SloshingParameters parameters;
  parameters.boundary_conditions =
    ferroslosh::SloshingParameters::BoundaryConditions::periodic_x_no_slip_y;
  parameters.body_acceleration = "0.01, 0";
  parameters.gravity           = 0;
  return parameters;
}

#endif
