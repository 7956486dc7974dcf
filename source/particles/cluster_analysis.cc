#include <ferroslosh/particles/cluster_analysis.h>

#include <algorithm>
#include <cmath>
#include <numeric>

namespace ferroslosh
{
  std::array<double, 3>
  PeriodicBox::minimum_image(std::array<double, 3> d) const
  {
    // Fractional coordinates of d in the basis a, b, c (upper triangular
    // h matrix), rounded to the nearest image, z first as it enters y and x.
    const double sz = std::round(d[2] / lengths[2]);
    d[0] -= sz * xz;
    d[1] -= sz * yz;
    d[2] -= sz * lengths[2];
    const double sy = std::round(d[1] / lengths[1]);
    d[0] -= sy * xy;
    d[1] -= sy * lengths[1];
    const double sx = std::round(d[0] / lengths[0]);
    d[0] -= sx * lengths[0];
    return d;
  }



  double
  ClusterAnalysis::dipolar_energy(const std::array<double, 3> &mi,
                                  const std::array<double, 3> &mj,
                                  const std::array<double, 3> &r)
  {
    const double r2  = r[0] * r[0] + r[1] * r[1] + r[2] * r[2];
    const double rr  = std::sqrt(r2);
    const double mm  = mi[0] * mj[0] + mi[1] * mj[1] + mi[2] * mj[2];
    const double mir = mi[0] * r[0] + mi[1] * r[1] + mi[2] * r[2];
    const double mjr = mj[0] * r[0] + mj[1] * r[1] + mj[2] * r[2];
    return mm / (r2 * rr) - 3. * mir * mjr / (r2 * r2 * rr);
  }



  namespace
  {
    unsigned int
    find_root(std::vector<unsigned int> &parent, unsigned int i)
    {
      while (parent[i] != i)
        {
          parent[i] = parent[parent[i]];
          i         = parent[i];
        }
      return i;
    }

    double
    norm(const std::array<double, 3> &v)
    {
      return std::sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]);
    }
  } // namespace



  ClusterAnalysis::ClusterAnalysis(
    const std::vector<std::array<double, 3>> &positions,
    const std::vector<std::array<double, 3>> &dipoles,
    const std::vector<double>                &diameters,
    const PeriodicBox                        &box)
  {
    const unsigned int        n = positions.size();
    std::vector<unsigned int> parent(n);
    std::iota(parent.begin(), parent.end(), 0u);
    std::vector<double> moment(n);
    for (unsigned int i = 0; i < n; ++i)
      moment[i] = norm(dipoles[i]);

    for (unsigned int i = 0; i < n; ++i)
      for (unsigned int j = i + 1; j < n; ++j)
        {
          const double contact = 0.5 * (diameters[i] + diameters[j]);
          // |U| <= 2 m_i m_j / r^3, so a bond needs r^3 <= (4/3) contact^3.
          const double reach2 = std::pow(4. / 3., 2. / 3.) * contact * contact;
          const auto   r =
            box.minimum_image({{positions[i][0] - positions[j][0],
                                positions[i][1] - positions[j][1],
                                positions[i][2] - positions[j][2]}});
          if (r[0] * r[0] + r[1] * r[1] + r[2] * r[2] > reach2)
            continue;
          const double threshold =
            -1.5 * moment[i] * moment[j] / (contact * contact * contact);
          if (dipolar_energy(dipoles[i], dipoles[j], r) < threshold)
            {
              ++bonds;
              const unsigned int a = find_root(parent, i),
                                 b = find_root(parent, j);
              if (a != b)
                parent[std::max(a, b)] = std::min(a, b);
            }
        }

    // Number the clusters in the order of their first particle.
    cluster.assign(n, 0);
    std::vector<unsigned int> index_of_root(n, n);
    for (unsigned int i = 0; i < n; ++i)
      {
        const unsigned int root = find_root(parent, i);
        if (index_of_root[root] == n)
          {
            index_of_root[root] = sizes.size();
            sizes.push_back(0);
          }
        cluster[i] = index_of_root[root];
        ++sizes[cluster[i]];
      }
  }



  const std::vector<unsigned int> &
  ClusterAnalysis::cluster_of_particle() const
  {
    return cluster;
  }


  const std::vector<unsigned int> &
  ClusterAnalysis::cluster_sizes() const
  {
    return sizes;
  }


  unsigned int
  ClusterAnalysis::n_clusters() const
  {
    return sizes.size();
  }


  unsigned int
  ClusterAnalysis::n_bonds() const
  {
    return bonds;
  }


  double
  ClusterAnalysis::average_size() const
  {
    return sizes.empty() ? 0. : double(cluster.size()) / sizes.size();
  }


  std::vector<unsigned int>
  ClusterAnalysis::size_distribution() const
  {
    const unsigned int largest =
      sizes.empty() ? 0 : *std::max_element(sizes.begin(), sizes.end());
    std::vector<unsigned int> count(largest, 0);
    for (const unsigned int s : sizes)
      ++count[s - 1];
    return count;
  }
} // namespace ferroslosh
