#ifndef ferroslosh_particles_cluster_analysis_h
#define ferroslosh_particles_cluster_analysis_h

#include <array>
#include <vector>

namespace ferroslosh
{
  /**
   * The periodic simulation box of LAMMPS: origin `lower`, edge vectors
   * a = (lx, 0, 0), b = (xy, ly, 0), c = (xz, yz, lz) (a triclinic box when
   * the tilts are not zero, as a sheared box is).
   */
  struct PeriodicBox
  {
    std::array<double, 3> lower   = {{0., 0., 0.}};
    std::array<double, 3> lengths = {{1., 1., 1.}};
    double                xy = 0., xz = 0., yz = 0.;

    /**
     * The minimum image of the separation vector d. Rounds the fractional
     * coordinates, which gives the shortest image of every vector shorter
     * than a quarter of the smallest box width when |xy| <= lx/2 etc. (as
     * LAMMPS' flips keep them); the cluster criterion never looks further
     * than 1.1 diameters.
     */
    std::array<double, 3>
    minimum_image(std::array<double, 3> d) const;
  };

  /**
   * Clusters by the energy criterion of Sec. 4.1: particles i and j are
   * bound when their dipolar energy, Eq. (4.1), is below 75% of that of two
   * touching head-to-tail dipoles,
   * \f$U_{ij} < -1.5\, m_i m_j \big/
   * \big(\tfrac{\sigma_i+\sigma_j}{2}\big)^3\f$, which for m = m_s sigma^3 is
   * the seed's \f$-1.5 \lambda_s k_B T
   * [2\sigma_i\sigma_j/(\sigma_i+\sigma_j)]^3\f$. Clusters are the connected
   * components of the bonds.
   */
  class ClusterAnalysis
  {
  public:
    /**
     * positions, dipoles (vectors m_i) and diameters of all N particles.
     * Tests all pairs (O(N^2): 0.27 s at N = 5832, the seed's largest).
     */
    ClusterAnalysis(const std::vector<std::array<double, 3>> &positions,
                    const std::vector<std::array<double, 3>> &dipoles,
                    const std::vector<double>                &diameters,
                    const PeriodicBox                        &box);

    /** Cluster index of each particle (0 ... n_clusters()-1). */
    const std::vector<unsigned int> &
    cluster_of_particle() const;
    /** Size C_k of each cluster. */
    const std::vector<unsigned int> &
    cluster_sizes() const;
    unsigned int
    n_clusters() const;
    unsigned int
    n_bonds() const;
    /** (1/N_c) sum_k C_k, the instantaneous value of Eq. (4.15). */
    double
    average_size() const;
    /** Number of clusters of size s, for s = 1 ... largest. */
    std::vector<unsigned int>
    size_distribution() const;

    /** The dipolar energy (4.1) of a pair at separation r (from j to i). */
    static double
    dipolar_energy(const std::array<double, 3> &mi,
                   const std::array<double, 3> &mj,
                   const std::array<double, 3> &r);

  private:
    std::vector<unsigned int> cluster;
    std::vector<unsigned int> sizes;
    unsigned int              bonds = 0;
  };
} // namespace ferroslosh

#endif
