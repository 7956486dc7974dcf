#include <ferroslosh/core/initial_fluid.h>

#include <deal.II/base/function_parser.h>

#include <algorithm>
#include <array>

namespace ferroslosh
{
  namespace
  {
    /** Area of the part of a triangle where the linear function is < 0. */
    double
    negative_area(const std::array<Point<2>, 3> &x,
                  const std::array<double, 3>   &phi)
    {
      // Clip the triangle by the half plane phi < 0 (Sutherland-Hodgman).
      std::vector<Point<2>> polygon;
      for (unsigned int i = 0; i < 3; ++i)
        {
          const unsigned int j = (i + 1) % 3;
          if (phi[i] < 0)
            polygon.push_back(x[i]);
          if ((phi[i] < 0) != (phi[j] < 0))
            {
              const double t = phi[i] / (phi[i] - phi[j]);
              polygon.push_back(x[i] + t * (x[j] - x[i]));
            }
        }
      double area = 0;
      for (unsigned int i = 0; i < polygon.size(); ++i)
        {
          const auto &a = polygon[i];
          const auto &b = polygon[(i + 1) % polygon.size()];
          area += a[0] * b[1] - a[1] * b[0];
        }
      return 0.5 * std::abs(area);
    }



    template <int dim>
    double
    fraction_recursive(const Function<dim>    &level_set,
                       const BoundingBox<dim> &box,
                       const unsigned int      depth,
                       const unsigned int      max_depth)
    {
      const unsigned int    n_vertices = 1u << dim;
      std::array<double, 8> phi{};
      unsigned int          n_negative = 0;
      for (unsigned int v = 0; v < n_vertices; ++v)
        {
          phi[v] = level_set.value(box.vertex(v));
          n_negative += (phi[v] < 0);
        }
      const double centre_value = level_set.value(box.center());
      n_negative += (centre_value < 0);

      // Always look twice finer than the cell, to catch small features.
      const bool uniform = (n_negative == 0 || n_negative == n_vertices + 1);
      if (uniform && depth >= 2)
        return n_negative == 0 ? 0. : 1.;

      if (depth == max_depth)
        {
          if constexpr (dim == 2)
            {
              // Vertices 0..3 of a BoundingBox<2>: (0,0), (1,0), (0,1), (1,1).
              const std::array<Point<2>, 4> x = {
                {box.vertex(0), box.vertex(1), box.vertex(2), box.vertex(3)}};
              const double area =
                negative_area({{x[0], x[1], x[3]}},
                              {{phi[0], phi[1], phi[3]}}) +
                negative_area({{x[0], x[3], x[2]}}, {{phi[0], phi[3], phi[2]}});
              return area / box.volume();
            }
          else
            return centre_value < 0 ? 1. : 0.;
        }

      double sum = 0;
      for (unsigned int c = 0; c < n_vertices; ++c)
        sum +=
          fraction_recursive(level_set, box.child(c), depth + 1, max_depth);
      return sum / n_vertices;
    }
  } // namespace



  template <int dim>
  double
  volume_fraction_below_zero(const Function<dim>    &level_set,
                             const BoundingBox<dim> &box,
                             const unsigned int      max_depth)
  {
    return fraction_recursive(level_set, box, 0, max_depth);
  }



  template <int dim>
  std::vector<double>
  initial_volume_fractions(const TankBlock<dim>     &tank,
                           const GeometryParameters &geometry)
  {
    std::vector<double> fraction(tank.n_cells(), 0.);
    if (geometry.initial_fluid == GeometryParameters::InitialFluid::flat)
      {
        const double surface = tank.box().lower_bound(1) + geometry.fill_depth;
        for (unsigned int i = 0; i < fraction.size(); ++i)
          {
            const auto box = tank.cell_box(i);
            fraction[i] =
              std::clamp((surface - box.lower_bound(1)) / box.side_length(1),
                         0.,
                         1.);
          }
      }
    else if (geometry.initial_fluid ==
             GeometryParameters::InitialFluid::level_set)
      {
        FunctionParser<dim> level_set(1);
        const std::string   variables = (dim == 2) ? "x,y" : "x,y,z";
        try
          {
            level_set.initialize(variables,
                                 geometry.level_set,
                                 std::map<std::string, double>{
                                   {"pi", numbers::PI}});
            level_set.value(tank.box().center());
          }
        catch (const ExceptionBase &)
          {
            throw InputError(
              "The entry <Geometry/Level set> = <" + geometry.level_set +
              "> is not a valid muParser expression of " + variables + ".");
          }
        for (unsigned int i = 0; i < fraction.size(); ++i)
          fraction[i] = volume_fraction_below_zero(level_set, tank.cell_box(i));
      }
    return fraction;
  }



  template std::vector<double>
  initial_volume_fractions(const TankBlock<2> &, const GeometryParameters &);
  template std::vector<double>
  initial_volume_fractions(const TankBlock<3> &, const GeometryParameters &);
  template double
  volume_fraction_below_zero(const Function<2> &,
                             const BoundingBox<2> &,
                             const unsigned int);
  template double
  volume_fraction_below_zero(const Function<3> &,
                             const BoundingBox<3> &,
                             const unsigned int);
} // namespace ferroslosh
