// The channel of the Poiseuille tests: a square of 2 x n cells, periodic in
// x (colorized boundary ids 0 and 1), no-slip walls at the bottom and top.

#ifndef ferroslosh_tests_periodic_channel_h
#define ferroslosh_tests_periodic_channel_h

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

#endif
