// benchmarks/interface: (a) the curvature of circles by height functions at
// R/dx = 4, 6.4, 12.8, 25.6, 51.2 (relative L2 and Linf errors, observed
// order), averaged over 8 off-grid centres; (b) the cost of one VOF step
// (reconstruction, both sweeps, redistribution, curvature) per tank cell on
// the reversed vortex at 128^2, on one core, with the velocity evaluation
// timed apart. The shape-error ladders run the harvester (run.sh).

#include <ferroslosh/core/initial_fluid.h>
#include <ferroslosh/interface/interface_tracker.h>

#include <deal.II/base/function_parser.h>
#include <deal.II/base/mpi.h>

#include <chrono>
#include <cmath>
#include <cstdio>

using namespace ferroslosh;

namespace
{
  double
  seconds_since(const std::chrono::steady_clock::time_point start)
  {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() -
                                         start)
      .count();
  }



  void
  curvature_ladder(const InterfaceParameters::Curvature method)
  {
    std::printf("# (a) circle curvature, %s (Youngs normals), "
                "R = 0.16 in the unit box,\n#     8 centres off the grid; "
                "errors |kappa R - 1| over all interface cells\n",
                option_name(method).c_str());
    std::printf("%8s %6s %12s %12s %12s %8s %8s  %s\n",
                "R/dx",
                "cells",
                "L2 (mean)",
                "Linf (mean)",
                "Linf (max)",
                "ord L2",
                "ord Linf",
                "heights/mean/parab.h/parab.c/none");
    const double radius      = 0.16;
    double       previous_l2 = 0, previous_linf = 0;
    for (const unsigned int n : {25u, 40u, 80u, 160u, 320u})
      {
        const TankBlock<2> tank(Point<2>(-0.5, -0.5),
                                Point<2>(0.5, 0.5),
                                {n, n});
        double             l2_mean = 0, linf_mean = 0, linf_max = 0;
        unsigned int       counts[5] = {0, 0, 0, 0, 0};
        const unsigned int n_centres = 8;
        for (unsigned int k = 0; k < n_centres; ++k)
          {
            const double       cx = 0.37 * k / n_centres / n + 0.0123;
            const double       cy = 0.61 * k / n_centres / n - 0.0217;
            GeometryParameters geometry;
            geometry.initial_fluid =
              GeometryParameters::InitialFluid::level_set;
            geometry.level_set = "sqrt((x - " + number_to_string(cx) +
                                 ")^2 + (y - " + number_to_string(cy) +
                                 ")^2) - " + number_to_string(radius);
            InterfaceTracker<2> tracker(tank,
                                        InterfaceParameters::Normal::youngs,
                                        method);
            tracker.set_volume_fractions(
              initial_volume_fractions(tank, geometry));
            const auto statistics = tracker.compute_curvature();
            counts[0] += statistics.height_function;
            counts[1] += statistics.averaged;
            counts[2] += statistics.parabola_heights;
            counts[3] += statistics.parabola_centres;
            counts[4] += statistics.failed;
            const auto  &f    = tracker.get_volume_fractions();
            double       sum2 = 0, linf = 0;
            unsigned int cells = 0;
            for (unsigned int c = 0; c < f.size(); ++c)
              if (f[c] > 0 && f[c] < 1)
                {
                  const double e = tracker.get_curvature()[c] * radius - 1;
                  sum2 += e * e;
                  linf = std::max(linf, std::abs(e));
                  ++cells;
                }
            l2_mean += std::sqrt(sum2 / cells) / n_centres;
            linf_mean += linf / n_centres;
            linf_max = std::max(linf_max, linf);
          }
        char order_l2[16] = "-", order_linf[16] = "-";
        if (previous_l2 > 0)
          {
            std::snprintf(order_l2,
                          sizeof(order_l2),
                          "%.2f",
                          std::log(previous_l2 / l2_mean) /
                            std::log(n / (n == 40 ? 25. : n / 2.)));
            std::snprintf(order_linf,
                          sizeof(order_linf),
                          "%.2f",
                          std::log(previous_linf / linf_mean) /
                            std::log(n / (n == 40 ? 25. : n / 2.)));
          }
        std::printf("%8.1f %6u %11.3e %11.3e %11.3e %8s %8s  %u/%u/%u/%u/%u\n",
                    radius * n,
                    n,
                    l2_mean,
                    linf_mean,
                    linf_max,
                    order_l2,
                    order_linf,
                    counts[0],
                    counts[1],
                    counts[2],
                    counts[3],
                    counts[4]);
        previous_l2   = l2_mean;
        previous_linf = linf_mean;
      }
  }



  void
  step_cost(const InterfaceParameters::Normal normal)
  {
    const unsigned int n = 128;
    const TankBlock<2> tank(Point<2>(-0.5, -0.5), Point<2>(0.5, 0.5), {n, n});
    GeometryParameters geometry;
    geometry.initial_fluid = GeometryParameters::InitialFluid::level_set;
    geometry.level_set     = "sqrt(x^2 + (y - 0.25)^2) - 0.15";
    InterfaceTracker<2> tracker(tank, normal);
    tracker.set_volume_fractions(initial_volume_fractions(tank, geometry));
    FunctionParser<2> psi(1);
    psi.initialize("x,y,t",
                   "1/pi*cos(pi*x)^2*cos(pi*y)^2*cos(pi*t/15)",
                   {{"pi", M_PI}},
                   true);
    auto               faces         = tracker.make_face_velocities();
    const double       dt            = 0.5 / n; // Courant 0.5 at |u| = 1
    const unsigned int steps         = 1000; // t from 0 to 3.9: the stretching
    double             velocity_time = 0, step_time = 0;
    unsigned int       interface_cells = 0;
    for (unsigned int s = 0; s < steps; ++s)
      {
        auto start = std::chrono::steady_clock::now();
        psi.set_time((s + 0.5) * dt);
        tracker.interpolate_stream_function(psi, faces);
        velocity_time += seconds_since(start);
        start = std::chrono::steady_clock::now();
        tracker.advance(faces, dt);
        interface_cells = tracker.compute_curvature().interface_cells;
        step_time += seconds_since(start);
      }
    std::printf("%8s %6u^2 %8u %14.1f %14.1f %16.3f\n",
                option_name(normal).c_str(),
                n,
                interface_cells,
                1e9 * step_time / steps / tank.n_cells(),
                1e9 * velocity_time / steps / tank.n_cells(),
                1e3 * step_time / steps);
  }
} // namespace



int
main(int argc, char *argv[])
{
  Utilities::MPI::MPI_InitFinalize mpi(argc, argv, 1);
  curvature_ladder(InterfaceParameters::Curvature::height_function);
  curvature_ladder(InterfaceParameters::Curvature::corrected_height_function);
  std::printf("\n# (b) cost of one VOF step on one core, reversed vortex, "
              "1000 steps from t = 0 (Courant 0.5)\n");
  std::printf("%8s %8s %8s %14s %14s %16s\n",
              "normal",
              "cells",
              "if.cells",
              "step ns/cell",
              "psi ns/cell",
              "step ms");
  step_cost(InterfaceParameters::Normal::youngs);
  step_cost(InterfaceParameters::Normal::elvira);
}
