#ifndef ferroslosh_magnetic_verification_h
#define ferroslosh_magnetic_verification_h

#include <ferroslosh/core/harvester_mesh.h>
#include <ferroslosh/coupling/harvester_parameters.h>
#include <ferroslosh/magnetic/magnetic_problem.h>

#include <deal.II/base/mpi.h>
#include <deal.II/base/point.h>
#include <deal.II/base/tensor.h>

#include <deal.II/distributed/tria.h>

#include <memory>
#include <string>
#include <vector>

namespace ferroslosh
{
  /**
   * Verification of the magnetic problem against closed-form solutions,
   * shared by the tests (tests/magnetic) and the benchmark
   * (benchmarks/magnetics). See doc/verification.md.
   */
  namespace verification
  {
    /**
     * The field H (A/m) at p of a rectangle [centre - size/2, centre +
     * size/2], infinite along z, uniformly magnetized with M = B0/mu0: the
     * field of the pole-face charges sigma = M.n on its four sides, each a
     * uniformly charged segment whose 2-D field is
     * \f$ \mathbf H = \frac{\sigma}{2\pi}\int \frac{\mathbf x-\mathbf s}
     * {|\mathbf x-\mathbf s|^2}\,ds \f$ (atan and log terms). Outside the
     * magnet B = mu0 H; inside B = mu0 H + B0. Not defined on the sides.
     */
    Tensor<1, 2>
    rectangle_magnet_field(const Point<2>     &centre,
                           const Tensor<1, 2> &size,
                           const Tensor<1, 2> &remanent_flux_density,
                           const Point<2>     &p);

    /**
     * A scene's static magnetic solve without the driver's output: the mesh,
     * the initial fluid and the solved MagneticProblem, for studies.
     */
    template <int dim>
    class StaticMagneticSolve
    {
    public:
      StaticMagneticSolve(const MPI_Comm             mpi_communicator,
                          const HarvesterParameters &parameters);

      parallel::distributed::Triangulation<dim>   triangulation;
      const HarvesterLayout<dim>                  layout;
      const TankBlock<dim>                        tank;
      std::vector<double>                         volume_fraction;
      std::unique_ptr<MagneticProblem<dim>>       problem;
      typename MagneticProblem<dim>::SolverReport report;
      /** Wall times (s): mesh, DoFs + assembly, AMG set-up, CG solve. */
      double mesh_time, setup_time, preconditioner_time, solve_time;
    };

    /** The result of one verification case at one resolution. */
    struct CaseResult
    {
      unsigned int            tank_cells;
      types::global_dof_index n_dofs;
      unsigned int            iterations;
      /** Relative error (definition per case, doc/verification.md). */
      double error;
      /** A second error measure where the case has one, else 0. */
      double second_error;
      /** Wall time of mesh + set-up + assembly + AMG + solve (s). */
      double wall_time;
    };

    /**
     * (a) One bar magnet (1.27 x 2.45 cm, B0 = 0.38 T along x) beside the
     * empty tank: relative L2 error of B on two lines outside the magnet
     * against rectangle_magnet_field() (`error`), and the max-norm error
     * (`second_error`).
     */
    CaseResult
    bar_magnet_case(const MPI_Comm     mpi_communicator,
                    const unsigned int tank_cells,
                    const double       domain_factor = 10);

    /**
     * (b) A disk of chi = 3.52, radius R, at the centre of the tank in a
     * uniform applied field H0 = (1000, 0) A/m: inside, H = 2/(2 + chi) H0.
     * `error`: relative deviation of the mean of H_x over 81 points in
     * r < R/2; `second_error`: the largest relative deviation among them.
     */
    CaseResult
    disk_in_uniform_field_case(const MPI_Comm     mpi_communicator,
                               const unsigned int tank_cells,
                               const double       radius    = 0.04,
                               const std::string &averaging = "harmonic");

    /**
     * (c) A flat layer of chi = 3.52 and depth 16 cells of the 80 x 80 tank,
     * in an oblique applied field: just below and just above the surface,
     * `error` = |(1 + chi) H_n(below) / H_n(above) - 1| and `second_error` =
     * |H_t(below) / H_t(above) - 1|, the largest over three points on the
     * surface.
     */
    CaseResult
    flat_layer_case(const MPI_Comm     mpi_communicator,
                    const unsigned int tank_cells);

    /**
     * The Kelvin force on a weakly magnetizable layer (chi = 1e-3, so that it
     * hardly changes the field) filling the bottom 2.54 cm of the tank, with
     * the bar magnet of bar_magnet_case() beside it. Since curl H = 0,
     * int mu0 chi (H.grad)H dA = mu0 chi / 2 oint |H|^2 n ds over the layer's
     * boundary, evaluated with the closed-form field. `error`: relative
     * error of the computed total force vector; `second_error`: of its x
     * component alone.
     */
    CaseResult
    kelvin_force_case(const MPI_Comm     mpi_communicator,
                      const unsigned int tank_cells);

    /** The prm text of a scene with `lines` appended (set overrides). */
    std::string
    scene_text(const std::string &lines);
  } // namespace verification
} // namespace ferroslosh

#endif
