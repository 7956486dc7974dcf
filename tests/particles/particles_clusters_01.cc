// The cluster criterion of Sec. 4.1 (ClusterAnalysis) on hand-built
// configurations whose answer is known exactly: head-to-tail chains at and
// just beyond the 75% threshold (spacing 1.1 bonds, 1.11 does not), side by
// side pairs (never bound), a ring of 8, a chain through the periodic face
// of a tilted (sheared) box next to a decoy that is a neighbour only if the
// tilt is ignored, a small-large pair with the seed's form of the threshold,
// and the minimum image of the tilted box against a brute-force search.

#include <ferroslosh/particles/cluster_analysis.h>

#include <cmath>
#include <string>

#include "../tests.h"

using namespace ferroslosh;
using Vector = std::array<double, 3>;

namespace
{
  const double pi = 3.14159265358979323846;

  PeriodicBox
  cube(const double length, const double xy = 0)
  {
    PeriodicBox box;
    box.lengths = {{length, length, length}};
    box.xy      = xy;
    return box;
  }

  void
  report(const std::string         &name,
         const std::vector<Vector> &x,
         const std::vector<Vector> &m,
         const std::vector<double> &diameters,
         const PeriodicBox         &box)
  {
    const ClusterAnalysis c(x, m, diameters, box);
    dealii::deallog << name << ": " << c.n_bonds() << " bonds, "
                    << c.n_clusters() << " clusters, sizes";
    for (const unsigned int s : c.cluster_sizes())
      dealii::deallog << ' ' << s;
    dealii::deallog << ", C_avg " << c.average_size() << ", distribution";
    for (const unsigned int n : c.size_distribution())
      dealii::deallog << ' ' << n;
    dealii::deallog << std::endl;
  }

  void
  chain(const double         spacing,
        std::vector<Vector> &x,
        std::vector<Vector> &m,
        const unsigned int   n,
        const Vector         start,
        const double         moment)
  {
    for (unsigned int i = 0; i < n; ++i)
      {
        x.push_back({{start[0] + i * spacing, start[1], start[2]}});
        m.push_back({{moment, 0., 0.}});
      }
  }
} // namespace

int
main()
{
  initlog(6);
  const double mu = std::sqrt(3.); // lambda = 3, T = 1

  for (const double spacing : {1.0, 1.1, 1.11, 2.0})
    {
      std::vector<Vector> x, m;
      chain(spacing, x, m, 5, {{2., 5., 5.}}, mu);
      report("head-to-tail chain of 5, spacing " + std::to_string(spacing),
             x,
             m,
             std::vector<double>(5, 1.),
             cube(20.));
    }

  {
    // Side by side: parallel (U = +m^2/r^3) and antiparallel (U = -m^2/r^3,
    // above -1.5 m^2 at contact): never bound.
    const std::vector<Vector> x = {{{5., 5., 5.}}, {{5., 6., 5.}}};
    report("side by side, parallel",
           x,
           {{{mu, 0., 0.}}, {{mu, 0., 0.}}},
           {1., 1.},
           cube(20.));
    report("side by side, antiparallel",
           x,
           {{{mu, 0., 0.}}, {{-mu, 0., 0.}}},
           {1., 1.},
           cube(20.));
  }

  {
    // A ring of 8 touching particles with tangential dipoles: neighbours
    // have U = m^2 (cos(pi/4) - 3 cos^2(pi/8)) = -1.85 m^2, so 8 bonds.
    const unsigned int  n      = 8;
    const double        radius = 0.5 / std::sin(pi / n);
    std::vector<Vector> x, m;
    for (unsigned int i = 0; i < n; ++i)
      {
        const double phi = 2 * pi * i / n;
        x.push_back(
          {{10. + radius * std::cos(phi), 10. + radius * std::sin(phi), 10.}});
        m.push_back({{-mu * std::sin(phi), mu * std::cos(phi), 0.}});
      }
    report("ring of 8", x, m, std::vector<double>(n, 1.), cube(20.));
  }

  {
    // A chain along y through the top face of a box tilted by xy = 3: the
    // particle above y = 10 is stored at its image (x - 3, y - 10). The
    // decoy at (5, 0.5) would continue the chain if the tilt were ignored.
    const double        tilt = 3.;
    std::vector<Vector> x    = {{{5., 7.5, 5.}},
                                {{5., 8.5, 5.}},
                                {{5., 9.5, 5.}},
                                {{5. - tilt, 0.5, 5.}},
                                {{5. - tilt, 1.5, 5.}},
                                {{5., 0.5, 5.}}};
    std::vector<Vector> m(6, {{0., mu, 0.}});
    report("chain of 5 through the face of a tilted box, and a decoy",
           x,
           m,
           std::vector<double>(6, 1.),
           cube(10., tilt));
    report("the same without the tilt (the decoy now joins)",
           x,
           m,
           std::vector<double>(6, 1.),
           cube(10., 0.));
  }

  {
    // A small and a large particle (size ratio 1.6, m_l = m_s 1.6^3) head to
    // tail at contact 1.3, 1.1 x contact and 1.11 x contact.
    const double sigma = 1.6, contact = 0.5 * (1. + sigma);
    for (const double f : {1.0, 1.1, 1.11})
      report("small-large pair at " + std::to_string(f) + " x contact",
             {{{5., 5., 5.}}, {{5. + f * contact, 5., 5.}}},
             {{{mu, 0., 0.}}, {{mu * sigma * sigma * sigma, 0., 0.}}},
             {1., sigma},
             cube(20.));
    // The threshold -1.5 m_s m_l / contact^3 is the seed's
    // -1.5 lambda_s T [2 sigma_i sigma_j / (sigma_i + sigma_j)]^3:
    const double ours =
      -1.5 * mu * mu * sigma * sigma * sigma / (contact * contact * contact);
    const double seed = -1.5 * 3. * std::pow(2. * sigma / (1. + sigma), 3);
    dealii::deallog << "threshold of the pair: " << ours
                    << ", the seed's form: " << seed << std::endl;
  }

  {
    // Chain of 5, ring of 8 and 3 free particles in one box.
    std::vector<Vector> x, m;
    chain(1.0, x, m, 5, {{2., 2., 2.}}, mu);
    const double radius = 0.5 / std::sin(pi / 8);
    for (unsigned int i = 0; i < 8; ++i)
      {
        const double phi = 2 * pi * i / 8;
        x.push_back(
          {{10. + radius * std::cos(phi), 10. + radius * std::sin(phi), 10.}});
        m.push_back({{-mu * std::sin(phi), mu * std::cos(phi), 0.}});
      }
    for (unsigned int i = 0; i < 3; ++i)
      {
        x.push_back({{15., 3. + 3. * i, 15.}});
        m.push_back({{0., 0., mu}});
      }
    report("chain 5 + ring 8 + 3 free",
           x,
           m,
           std::vector<double>(x.size(), 1.),
           cube(20.));
  }

  {
    // Minimum image in a tilted box against all images within two periods.
    const PeriodicBox box       = cube(10., 4.2);
    double            worst     = 0;
    unsigned int      n_vectors = 0;
    for (int i = -30; i <= 30; ++i)
      for (int j = -30; j <= 30; ++j)
        for (int k = -3; k <= 3; ++k)
          {
            const Vector d     = {{0.7 * i + 0.03 * j, 0.65 * j, 0.9 * k}};
            Vector       best  = d;
            double       best2 = 1e300;
            for (int a = -3; a <= 3; ++a)
              for (int b = -3; b <= 3; ++b)
                for (int c = -3; c <= 3; ++c)
                  {
                    const Vector e  = {{d[0] + 10. * a + 4.2 * b,
                                        d[1] + 10. * b,
                                        d[2] + 10. * c}};
                    const double e2 = e[0] * e[0] + e[1] * e[1] + e[2] * e[2];
                    if (e2 < best2)
                      {
                        best2 = e2;
                        best  = e;
                      }
                  }
            if (best2 > 2.5 * 2.5) // a quarter of the box width and below
              continue;
            const Vector r = box.minimum_image(d);
            ++n_vectors;
            for (unsigned int c = 0; c < 3; ++c)
              worst = std::max(worst, std::abs(r[c] - best[c]));
          }
    dealii::deallog << "minimum image (xy = 0.42 L) of " << n_vectors
                    << " vectors shorter than L/4: largest difference from "
                       "the brute-force image "
                    << worst << std::endl;
  }
}
