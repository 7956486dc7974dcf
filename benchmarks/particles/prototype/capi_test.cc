// capi_test.cc - drive Debian's LAMMPS (29 Sep 2021 Update 2) through the C
// library API only. Build (no MPI header):  g++ -O2 -o capi_test capi_test.cc
// -I/usr/include/lammps -llammps Build (MPI):            mpicxx -O2
// -DLAMMPS_LIB_MPI -o capi_test_mpi capi_test.cc -I/usr/include/lammps -llammps
// Usage: capi_test MODE [-var NAME VALUE ...]     (vars are handed to LAMMPS,
// read by in.ferro)
//   MODE = probe   : print version/packages/styles via the C API
//          torque  : (needs tilt 1) fix external callback adds F_ext and the
//          vorticity torque
//                    Gamma_R*Omega to atom->torque; reports <v_x>, slope
//                    d<v_x>/dy, <omega_z>
//          notorque: same without the torque (control)
//          mag     : equilibrium M_z/M_sat with block averages
// Env: NEQ, NSAMP, NEVERY, NBLOCK (mag) ; NRUN (torque) ; FEXT (torque,
// constant F_x added, default 0)
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>
#include <vector>
#if defined(LAMMPS_LIB_MPI)
#  include <mpi.h>
#endif
#include "library.h"

struct Ctx
{
  void  *lmp;
  double gammaR; // rotational friction (10/3 for d = m = 1, langevin damp 0.1)
  double omegaz; // flow vorticity Omega_z = -gdot/2 for V = (gdot*y, 0, 0)
  double fext;   // constant extra force along x (test of the force path)
  bool   add_torque;
  long   ncalls;
};

// signature for -DLAMMPS_SMALLBIG: (void*, bigint=int64_t, int nlocal, tagint*
// ids, double **x, double **f)
static void
ext_cb(void *ptr,
       int64_t /*step*/,
       int nlocal,
       int * /*ids*/,
       double ** /*x*/,
       double **fext)
{
  Ctx *c = static_cast<Ctx *>(ptr);
  c->ncalls++;
  for (int i = 0; i < nlocal; ++i)
    {
      fext[i][0] = c->fext;
      fext[i][1] = 0.0;
      fext[i][2] = 0.0;
    }
  if (c->add_torque)
    {
      // fix external only adds forces; torque is reached through the per-atom
      // "torque" array, which force_clear() zeroed this step and nve/sphere
      // integrates in final_integrate().
      double **tq = (double **)lammps_extract_atom(c->lmp, "torque");
      for (int i = 0; i < nlocal; ++i)
        tq[i][2] += c->gammaR * c->omegaz;
    }
}

static double
envd(const char *n, double d)
{
  const char *s = getenv(n);
  return s ? atof(s) : d;
}
static double
now()
{
  return std::chrono::duration<double>(
           std::chrono::steady_clock::now().time_since_epoch())
    .count();
}

int
main(int argc, char **argv)
{
  if (argc < 2)
    {
      fprintf(stderr,
              "usage: %s probe|torque|notorque|mag [-var k v ...]\n",
              argv[0]);
      return 1;
    }
  std::string         mode = argv[1];
  std::vector<char *> largs;
  largs.push_back((char *)"capi_test");
  largs.push_back((char *)"-log");
  largs.push_back((char *)"none");
  largs.push_back((char *)"-screen");
  largs.push_back((char *)(getenv("LMPSCREEN") ? getenv("LMPSCREEN") : "none"));
  for (int i = 2; i < argc; ++i)
    largs.push_back(argv[i]);
  void *lmp = nullptr;
#if defined(LAMMPS_LIB_MPI)
  MPI_Init(&argc, &argv);
  lmp = lammps_open((int)largs.size(), largs.data(), MPI_COMM_WORLD, nullptr);
  printf("opened with lammps_open(MPI_COMM_WORLD)\n");
#else
  lmp = lammps_open_no_mpi((int)largs.size(), largs.data(), nullptr);
  printf("opened with lammps_open_no_mpi\n");
#endif
  if (!lmp)
    {
      fprintf(stderr, "lammps_open failed\n");
      return 2;
    }
  printf("lammps_version = %d, has_mpi_support = %d, has_exceptions = %d\n",
         lammps_version(lmp),
         lammps_config_has_mpi_support(),
         lammps_config_has_exceptions());

  if (mode == "probe")
    {
      char buf[256];
      int  np = lammps_config_package_count();
      printf("packages (%d):", np);
      for (int i = 0; i < np; ++i)
        {
          lammps_config_package_name(i, buf, sizeof buf);
          printf(" %s", buf);
        }
      printf("\n");
      const char *q[][2] = {{"atom", "hybrid"},
                            {"atom", "dipole"},
                            {"atom", "sphere"},
                            {"pair", "lj/cut/dipole/long"},
                            {"pair", "lj/long/dipole/long"},
                            {"kspace", "pppm/dipole"},
                            {"kspace", "ewald/dipole"},
                            {"kspace", "ewald/disp"},
                            {"fix", "langevin"},
                            {"fix", "efield"},
                            {"fix", "external"},
                            {"fix", "deform"},
                            {"fix", "nve/sphere"},
                            {"fix", "addtorque"},
                            {"fix", "brownian/sphere"},
                            {"compute", "temp/deform"},
                            {"compute", "temp/sphere"},
                            {"compute", "cluster/atom"},
                            {"compute", "aggregate/atom"}};
      for (auto &p : q)
        printf("has_style(%s, %s) = %d\n",
               p[0],
               p[1],
               lammps_has_style(lmp, p[0], p[1]));
      lammps_close(lmp);
#if defined(LAMMPS_LIB_MPI)
      MPI_Finalize();
#endif
      return 0;
    }

  // set up the system from the input file with nrun 0 (variables come from argv
  // -var ...)
  lammps_command(lmp, "variable nrun index 0");
  double t0 = now();
  lammps_file(lmp, "in.ferro");
  if (lammps_has_error(lmp))
    {
      char b[512];
      lammps_get_last_error_message(lmp, b, 512);
      printf("ERROR %s\n", b);
    }
  double natoms = lammps_get_natoms(lmp);
  printf("natoms = %.0f, setup wall = %.2f s\n", natoms, now() - t0);
  int    nlocal = *(int *)lammps_extract_global(lmp, "nlocal");
  double mu0    = *(
    double *)lammps_extract_variable(lmp,
                                     "mu",
                                     nullptr); // equal-style -> malloc'd double
  printf("nlocal = %d, mu = %g\n", nlocal, mu0);

  Ctx ctx{lmp, 10.0 / 3.0, 0.0, envd("FEXT", 0.0), mode == "torque", 0};

  if (mode == "torque" || mode == "notorque")
    {
      double *gd = (double *)lammps_extract_variable(lmp, "gdot", nullptr);
      double  gdot =
        gd ? atof((char *)gd) : 0.1; // index-style variable -> returns char*
      ctx.omegaz = -0.5 * gdot;
      lammps_commands_string(lmp, "fix ext all external pf/callback 1 1\n");
      lammps_set_fix_external_callback(lmp, "ext", ext_cb, &ctx);
      int    nrun = (int)envd("NRUN", 1000), nevery = 10;
      double sw = 0, swz = 0, svx = 0, sslope = 0;
      long   ns = 0;
      double tr = now();
      // Pitfalls: (1) a fix added after a run is only activated by a run with
      // "pre yes" (Modify::init); (2) fix deform (erate) measures elapsed
      // strain from update->beginstep and its own init():
      //     chunked runs must carry "start S stop E" or the tilt restarts every
      //     chunk.
      int64_t s0      = *(int64_t *)lammps_extract_global(lmp, "ntimestep");
      int64_t s1      = s0 + nrun;
      double  xy_prev = 0;
      int     nflip   = 0;
      for (int k = 0; k < nrun / nevery; ++k)
        {
          char rcmd[160];
          snprintf(rcmd,
                   sizeof rcmd,
                   "run %d start %ld stop %ld pre %s post no",
                   nevery,
                   (long)s0,
                   (long)s1,
                   k == 0 ? "yes" : "no");
          lammps_command(lmp, rcmd);
          nlocal      = *(int *)lammps_extract_global(lmp, "nlocal");
          double **x  = (double **)lammps_extract_atom(lmp, "x");
          double **v  = (double **)lammps_extract_atom(lmp, "v");
          double **om = (double **)lammps_extract_atom(lmp, "omega");
          double   lo[3], hi[3], xy, yz, xz;
          int      pb[3], bc;
          lammps_extract_box(lmp, lo, hi, &xy, &yz, &xz, pb, &bc);
          if (xy < xy_prev - 1.0)
            nflip++;
          xy_prev = xy;
          if (k < nrun / nevery / 5)
            continue; // discard first 20 % as transient
          double sy = 0, syy = 0, sv = 0, syv = 0, so = 0;
          for (int i = 0; i < nlocal; ++i)
            {
              double y = x[i][1] - lo[1];
              sy += y;
              syy += y * y;
              sv += v[i][0];
              syv += y * v[i][0];
              so += om[i][2];
            }
          double n = nlocal;
          sslope += (syv / n - sy / n * sv / n) / (syy / n - sy / n * sy / n);
          svx += sv / n - gdot * sy / n; // mean of v_x - V(y)
          swz += so / n;
          sw += 1;
          ns++;
        }
      printf(
        "mode %s: gdot = %g, Omega_z = %g, Gamma_R = %g, F_ext,x = %g, callbacks = %ld, run wall = %.2f s\n",
        mode.c_str(),
        gdot,
        ctx.omegaz,
        ctx.gammaR,
        ctx.fext,
        ctx.ncalls,
        now() - tr);
      printf("  <omega_z> = %.4f (target %g with torque, 0 without)\n",
             swz / sw,
             ctx.omegaz);
      printf(
        "  <d v_x/d y> = %.4f (target %g), <v_x - gdot*y> = %.4f (target F/Gamma_T = %g)\n",
        sslope / sw,
        gdot,
        svx / sw,
        ctx.fext / 10.0);
      printf(
        "  thermo temp(temp/deform) = %.4f, final xy = %.4f, flips seen = %d, steps %ld..%ld\n",
        lammps_get_thermo(lmp, "temp"),
        xy_prev,
        nflip,
        (long)s0,
        (long)*(int64_t *)lammps_extract_global(lmp, "ntimestep"));
    }
  else if (mode == "mag")
    {
      int    neq = (int)envd("NEQ", 2000), nsamp = (int)envd("NSAMP", 10000);
      int    nevery = (int)envd("NEVERY", 10), nblock = (int)envd("NBLOCK", 10);
      char   cmd[128];
      double tr = now();
      snprintf(cmd, sizeof cmd, "run %d", neq);
      lammps_command(lmp, cmd);
      double              teq = now() - tr;
      std::vector<double> s;
      snprintf(cmd, sizeof cmd, "run %d pre no post no", nevery);
      for (int k = 0; k < nsamp / nevery; ++k)
        {
          lammps_command(lmp, cmd);
          nlocal      = *(int *)lammps_extract_global(lmp, "nlocal");
          double **mu = (double **)
            lammps_extract_atom(lmp, "mu"); // mu[i] = {mux, muy, muz, |mu|}
          double mz = 0;
          for (int i = 0; i < nlocal; ++i)
            mz += mu[i][2];
          s.push_back(mz / (natoms * mu0));
        }
      double tot = now() - tr;
      int    bl  = s.size() / nblock;
      double m = 0, m2 = 0;
      for (int b = 0; b < nblock; ++b)
        {
          double a = 0;
          for (int j = 0; j < bl; ++j)
            a += s[b * bl + j];
          a /= bl;
          m += a;
          m2 += a * a;
        }
      m /= nblock;
      double  se = sqrt((m2 / nblock - m * m) / (nblock - 1));
      double *al = (double *)lammps_extract_variable(lmp, "alpha", nullptr);
      printf(
        "mag: alpha = %s, neq = %d, nsamp = %d, every %d, %d blocks: Mz/Msat = %.4f +- %.4f ; wall eq %.1f s, total %.1f s\n",
        (char *)al,
        neq,
        nsamp,
        nevery,
        nblock,
        m,
        se,
        teq,
        tot);
      printf("  block means:");
      for (int b = 0; b < nblock; ++b)
        {
          double a = 0;
          for (int j = 0; j < bl; ++j)
            a += s[b * bl + j];
          printf(" %.4f", a / bl);
        }
      printf("\n");
    }
  lammps_close(lmp);
#if defined(LAMMPS_LIB_MPI)
  MPI_Finalize();
#endif
  return 0;
}
