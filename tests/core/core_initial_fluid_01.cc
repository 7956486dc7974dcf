// Initial volume fractions: a flat layer (exact by construction), a disk, an
// inclined layer and a layer whose surface is a cosine, given as level sets;
// the fluid volume from the sub-cell integration against the exact area, and
// the range of f (0 <= f <= 1).

#include <ferroslosh/core/harvester_mesh.h>
#include <ferroslosh/core/initial_fluid.h>

#include <deal.II/base/mpi.h>

#include <algorithm>
#include <cmath>

#include "../tests.h"

using namespace ferroslosh;

int
main(int argc, char *argv[])
{
  Utilities::MPI::MPI_InitFinalize mpi(argc, argv, 1);
  initlog(8);
  const double       L = 0.127, H = 0.127;
  const TankBlock<2> tank(Point<2>(-L / 2, -H / 2),
                          Point<2>(L / 2, H / 2),
                          {80, 80});
  struct Case
  {
    std::string                      name;
    GeometryParameters::InitialFluid fluid;
    std::string                      level_set;
    double                           exact_area;
  };
  const double            D = 0.025, R = 0.03, slope = 0.2, a = 0.004;
  const std::vector<Case> cases = {
    {"flat layer D = 2.5 cm",
     GeometryParameters::InitialFluid::flat,
     "",
     L * D},
    {"disk R = 3 cm",
     GeometryParameters::InitialFluid::level_set,
     "sqrt(x^2+y^2) - 0.03",
     numbers::PI * R * R},
    {"inclined layer, slope 0.2",
     GeometryParameters::InitialFluid::level_set,
     "y - (-0.0635 + 0.025 + 0.2*x)",
     L * D},
    {"cosine surface, amplitude 4 mm",
     GeometryParameters::InitialFluid::level_set,
     "y - (-0.0635 + 0.025 + 0.004*cos(pi*x/0.127 + pi/2))",
     L * D + a * 0.127 / numbers::PI * (std::sin(numbers::PI) - std::sin(0.))}};
  (void)slope;
  for (const auto &c : cases)
    {
      GeometryParameters geometry;
      geometry.initial_fluid = c.fluid;
      geometry.fill_depth    = D;
      geometry.level_set     = c.level_set;
      const auto f           = initial_volume_fractions(tank, geometry);
      double     area        = 0;
      for (const double v : f)
        area += v * tank.cell_volume();
      const auto [min, max] = std::minmax_element(f.begin(), f.end());
      deallog << c.name << ": relative area error "
              << (std::abs(area - c.exact_area) / c.exact_area < 1e-7 ?
                    "below 1e-7" :
                    "ABOVE 1e-7: " + std::to_string(area / c.exact_area - 1))
              << ", f in [" << *min << ", " << *max << "]" << std::endl;
    }
}
