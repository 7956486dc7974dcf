#!/usr/bin/python3
"""The Faltinsen sloshing case (prm/faltinsen.prm, Sec. 2.3.1.2) run with
OpenFOAM's interFoam and with ferroslosh's harvester on the same mesh, at
the same Courant number and maximum time step, both forced by the tank-frame
body force -x_b''(t); prints, for both, the wall time per simulated second
and the elevation error against the same linear solution (README.md).

  benchmarks/peer_openfoam/run.py HARVESTER [--end-time T] [--cells NX NY]
                                  [--only interfoam|ours] [--work DIR]
                                  [--results NAME]
                                  [--set Section/Entry=value ...]

The case (tank, fluids, excitation, probe, Courant number, maximum time
step) is read from prm/faltinsen.prm; --cells and --end-time override the
mesh and the end time; --set adds entries to ferroslosh's run only (its
solver settings, e.g. Flow/Nonlinear iterations=1). Writes benchmarks/results/NAME.txt (the table),
NAME_elevation.csv (both elevations and the linear one on a common time
grid) and NAME.png (if matplotlib is there); NAME defaults to
peer_openfoam. Needs the Debian packages openfoam and python3-numpy.
"""
import argparse
import json
import math
import os
import re
import shutil
import subprocess
import sys
import tempfile
import time

import numpy as np

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.normpath(os.path.join(HERE, "..", ".."))
SCENE_PRM = os.path.join(ROOT, "prm", "faltinsen.prm")
RESULTS = os.path.join(ROOT, "benchmarks", "results")
FOAM_DIR = "/usr/share/openfoam"
# The common grid both elevations are compared on (s): finer than a
# hundredth of the forcing period, coarser than either code's time step.
SAMPLE_INTERVAL = 0.005


# --------------------------------------------------------------------------
# The case


def read_prm(path):
    """The `set` entries of a deal.II parameter file, its includes (at top
    level, relative to its folder) read in place, as {"Subsection/Entry":
    "value"}: a later entry overrides an included one, as in deal.II."""
    entries, sections = {}, []
    with open(path) as file:
        for line in file:
            line = line.split("#", 1)[0].strip()
            if line.startswith("include ") and not sections:
                entries.update(read_prm(os.path.join(
                    os.path.dirname(path), line.split(None, 1)[1].strip())))
            elif line.startswith("subsection "):
                sections.append(line.split(None, 1)[1].strip())
            elif line == "end":
                sections.pop()
            elif line.startswith("set "):
                name, value = line[4:].split("=", 1)
                entries["/".join(sections + [name.strip()])] = value.strip()
    return entries


class Case:
    """The Faltinsen case: the values of prm/faltinsen.prm (SI units), with
    the mesh and the end time possibly overridden."""

    def __init__(self, prm, cells=None, end_time=None,
                 scene="prm/faltinsen.prm"):
        self.scene = scene
        number = lambda key: float(prm[key])
        self.length = number("Geometry/Tank length")
        self.height = number("Geometry/Tank height")
        self.depth = number("Geometry/Fill depth")
        self.liquid_density = number("Ferrofluid/Density")
        self.liquid_viscosity = number("Ferrofluid/Viscosity")
        self.gas_density = number("Gas/Density")
        self.gas_viscosity = number("Gas/Viscosity")
        self.amplitude = number("Excitation/Amplitude")
        self.frequency = number("Excitation/Frequency")
        self.courant = number("Time/Courant number")
        self.max_step = number("Time/Maximum time step")
        self.end_time = end_time if end_time else number("Time/End time")
        self.probe = float(prm["Flow/Probe positions"].split(",")[0])
        self.cells = cells if cells else [
            int(n) for n in prm["Mesh/Tank cells"].split(",")]
        # ferroslosh's default (Flow/Gravity); faltinsen.prm keeps it.
        self.gravity = float(prm.get("Flow/Gravity", 9.81))
        self.dx = self.length / self.cells[0]
        self.dy = self.height / self.cells[1]
        # The probe column as the scene picks it (sloshing_scene.cc): the
        # cell column containing the probe, x measured from the left wall.
        self.column = min(int((self.probe + self.length / 2) / self.dx),
                          self.cells[0] - 1)

    def omega(self):
        return 2 * math.pi * self.frequency

    def tank_acceleration(self, t):
        """x_b''(t) for x_b = A0 sin(omega t) (m/s^2); the tank-frame body
        force per unit mass is its negative."""
        return -self.amplitude * self.omega() ** 2 * np.sin(self.omega() * t)


def linear_elevation(case, t, n_odd_modes=2000):
    """Faltinsen's linear elevation above the mean level (m), from rest,
    averaged over the probe column: the series of
    source/sloshing/linear_sloshing.cc with the same column and modes.

    Each odd mode n obeys eta_n'' + w_n^2 eta_n = Q_n sin(w t), w_n^2 = g
    k_n tanh(k_n h), k_n = n pi / L, Q_n = (w_n^2 / g) c_n A w^2 with c_n =
    -4 L / (n pi)^2 the cosine coefficients of x; cos(k_n xi) is replaced by
    its mean over the column [xi_a, xi_a + dx]."""
    t = np.asarray(t, dtype=float)
    w = case.omega()
    xa, width = case.column * case.dx, case.dx
    eta = np.zeros_like(t)
    sin_wt = np.sin(w * t)
    for m in range(n_odd_modes):
        n = 2 * m + 1
        k = n * math.pi / case.length
        wn = math.sqrt(case.gravity * k * math.tanh(k * case.depth))
        c = -4 * case.length / (n * math.pi) ** 2
        q = wn ** 2 / case.gravity * c * case.amplitude * w ** 2
        average = (math.sin(k * (xa + width)) - math.sin(k * xa)) / (k * width)
        eta += q / (wn ** 2 - w ** 2) * average * (sin_wt - w / wn *
                                                   np.sin(wn * t))
    return eta


def relative_rms_error(case, t, elevation):
    """elevation_error_rms_rel of the scene: RMS over the samples of
    (elevation - depth - linear) over the maximum of |linear| there."""
    exact = linear_elevation(case, t)
    return (math.sqrt(np.mean((elevation - case.depth - exact) ** 2)) /
            np.max(np.abs(exact)))


# --------------------------------------------------------------------------
# interFoam


def foam_file(name, location, body, cls="dictionary"):
    return ("FoamFile\n{\n    version     2.0;\n    format      ascii;\n"
            f"    class       {cls};\n    location    \"{location}\";\n"
            f"    object      {name};\n}}\n\n{body.strip()}\n")


def write_interfoam_case(case, folder):
    """The interFoam case: a closed 2-D tank (one cell deep, empty front and
    back), water below y = depth, the tank acceleration applied by
    tabulatedAccelerationSource (it sets g = g0 - x_b'' before each
    momentum equation), the probe column as the cellZone `column`."""
    nx, ny = case.cells
    half = case.length / 2
    thickness = case.dx
    files = {}
    files["system/blockMeshDict"] = ("blockMeshDict", "system", f"""
convertToMeters 1;

vertices
(
    ({-half} 0 0) ({half} 0 0) ({half} {case.height} 0) ({-half} {case.height} 0)
    ({-half} 0 {thickness}) ({half} 0 {thickness})
    ({half} {case.height} {thickness}) ({-half} {case.height} {thickness})
);

blocks
(
    hex (0 1 2 3 4 5 6 7) ({nx} {ny} 1) simpleGrading (1 1 1)
);

boundary
(
    walls
    {{
        type wall;
        faces ((0 4 7 3) (1 2 6 5) (0 1 5 4) (3 7 6 2));
    }}
    frontAndBack
    {{
        type empty;
        faces ((0 3 2 1) (4 5 6 7));
    }}
);
""")
    # Cell centres below the fill depth are water; with the mesh lines on
    # y = depth that is exactly the flat initial fluid of ours.
    files["system/setFieldsDict"] = ("setFieldsDict", "system", f"""
defaultFieldValues (volScalarFieldValue alpha.water 0);

regions
(
    boxToCell
    {{
        box (-1 -1 -1) (1 {case.depth} 1);
        fieldValues (volScalarFieldValue alpha.water 1);
    }}
);
""")
    x0 = -half + case.column * case.dx
    files["system/topoSetDict"] = ("topoSetDict", "system", f"""
actions
(
    {{
        name    columnCells;
        type    cellSet;
        action  new;
        source  boxToCell;
        box     ({x0} -1 -1) ({x0 + case.dx} 1 1);
    }}
    {{
        name    column;
        type    cellZoneSet;
        action  new;
        source  setToCellZone;
        set     columnCells;
    }}
);
""")
    # Fields are written at the end only; the probe, the volume integral
    # of alpha.water over the column, every step.
    files["system/controlDict"] = ("controlDict", "system", f"""
application     interFoam;
startFrom       startTime;
startTime       0;
stopAt          endTime;
endTime         {case.end_time};
deltaT          {case.max_step / 10};
writeControl    adjustable;
writeInterval   {case.end_time};
purgeWrite      0;
writeFormat     binary;
writePrecision  10;
writeCompression off;
timeFormat      general;
timePrecision   10;
runTimeModifiable no;

adjustTimeStep  yes;
maxCo           {case.courant};
maxAlphaCo      {case.courant};
maxDeltaT       {case.max_step};

functions
{{
    column
    {{
        type            volFieldValue;
        libs            ("libfieldFunctionObjects.so");
        writeControl    timeStep;
        writeInterval   1;
        writeFields     false;
        log             false;
        regionType      cellZone;
        name            column;
        operation       volIntegrate;
        fields          (alpha.water);
        writePrecision  12;
    }}
}}
""")
    files["system/fvSchemes"] = ("fvSchemes", "system", """
ddtSchemes      { default Euler; }
gradSchemes     { default Gauss linear; }
divSchemes
{
    div(rhoPhi,U)    Gauss linearUpwind grad(U);
    div(phi,alpha)   Gauss vanLeer;
    div(phirb,alpha) Gauss linear;
    div(((rho*nuEff)*dev2(T(grad(U))))) Gauss linear;
}
laplacianSchemes     { default Gauss linear corrected; }
interpolationSchemes { default linear; }
snGradSchemes        { default corrected; }
""")
    files["system/fvSolution"] = ("fvSolution", "system", f"""
solvers
{{
    "alpha.water.*"
    {{
        nAlphaCorr      2;
        nAlphaSubCycles 1;
        cAlpha          1;
        MULESCorr       yes;
        nLimiterIter    5;
        solver          smoothSolver;
        smoother        symGaussSeidel;
        tolerance       1e-8;
        relTol          0;
    }}
    "pcorr.*"
    {{
        solver          PCG;
        preconditioner  DIC;
        tolerance       1e-5;
        relTol          0;
    }}
    p_rgh
    {{
        solver          PCG;
        preconditioner  DIC;
        tolerance       1e-7;
        relTol          0.05;
    }}
    p_rghFinal
    {{
        $p_rgh;
        relTol          0;
    }}
    U
    {{
        solver          smoothSolver;
        smoother        symGaussSeidel;
        tolerance       1e-6;
        relTol          0;
    }}
}}

PIMPLE
{{
    momentumPredictor        no;
    nOuterCorrectors         1;
    nCorrectors              3;
    nNonOrthogonalCorrectors 0;
    // Closed tank: the pressure is fixed at the top centre, as in ours.
    pRefPoint                (0 {case.height - case.dy / 2} {thickness / 2});
    pRefValue                0;
}}

relaxationFactors {{ equations {{ ".*" 1; }} }}
""")
    files["constant/g"] = ("g", "constant", f"""
dimensions      [0 1 -2 0 0 0 0];
value           (0 {-case.gravity} 0);
""", "uniformDimensionedVectorField")
    files["constant/transportProperties"] = ("transportProperties", "constant",
                                             f"""
phases (water air);

water
{{
    transportModel  Newtonian;
    nu              {case.liquid_viscosity / case.liquid_density:.10g};
    rho             {case.liquid_density};
}}

air
{{
    transportModel  Newtonian;
    nu              {case.gas_viscosity / case.gas_density:.10g};
    rho             {case.gas_density};
}}

sigma           0;
""")
    files["constant/turbulenceProperties"] = ("turbulenceProperties",
                                              "constant",
                                              "simulationType laminar;")
    files["constant/fvOptions"] = ("fvOptions", "constant", """
tankAcceleration
{
    type            tabulatedAccelerationSource;
    active          yes;
    tabulatedAccelerationSourceCoeffs
    {
        timeDataFileName "$FOAM_CASE/constant/acceleration";
    }
}
""")
    files["0/U"] = ("U", "0", """
dimensions      [0 1 -1 0 0 0 0];
internalField   uniform (0 0 0);
boundaryField
{
    walls        { type slip; }
    frontAndBack { type empty; }
}
""", "volVectorField")
    files["0/p_rgh"] = ("p_rgh", "0", """
dimensions      [1 -1 -2 0 0 0 0];
internalField   uniform 0;
boundaryField
{
    walls        { type fixedFluxPressure; value uniform 0; }
    frontAndBack { type empty; }
}
""", "volScalarField")
    files["0/alpha.water"] = ("alpha.water", "0", """
dimensions      [0 0 0 0 0 0 0];
internalField   uniform 0;
boundaryField
{
    walls        { type zeroGradient; }
    frontAndBack { type empty; }
}
""", "volScalarField")
    for path, (name, location, body, *cls) in files.items():
        os.makedirs(os.path.join(folder, os.path.dirname(path)), exist_ok=True)
        with open(os.path.join(folder, path), "w") as file:
            file.write(foam_file(name, location, body,
                                 cls[0] if cls else "dictionary"))
    # The tank motion for tabulatedAccelerationSource: rows (t ((a_x a_y
    # a_z) (Omega) (dOmega/dt))) with a = x_b''; spline-interpolated in
    # time, so 2e-4 s rows are far finer than needed.
    times = np.arange(0, case.end_time + 0.01 + 1e-12, 2e-4)
    with open(os.path.join(folder, "constant", "acceleration"), "w") as file:
        file.write(f"{len(times)}\n(\n")
        for t, a in zip(times, case.tank_acceleration(times)):
            file.write(f"({t:.6f} (({a:.12e} 0 0) (0 0 0) (0 0 0)))\n")
        file.write(")\n")


def foam_environment():
    """Debian's OpenFOAM runs from /usr/bin once WM_PROJECT_DIR says where
    its etc/ is (its etc/bashrc expects a source tree that it lacks)."""
    env = dict(os.environ)
    env["WM_PROJECT_DIR"] = FOAM_DIR
    env.setdefault("FOAM_SIGFPE", "true")
    return env


def run_logged(command, folder, log_name, env=None, check=True):
    """Runs command in folder with its output in log_name; returns the wall
    time (s), the CPU time (s) and the peak resident memory (MiB) of the
    process. A failing command ends the script, unless check is False."""
    # PWD as the folder: OpenFOAM warns when it differs from the cwd.
    env = dict(env if env is not None else os.environ, PWD=folder)
    start = time.perf_counter()
    with open(os.path.join(folder, log_name), "w") as log:
        process = subprocess.Popen(command, cwd=folder, stdout=log,
                                   stderr=subprocess.STDOUT, env=env)
        _, status, usage = os.wait4(process.pid, 0)
    elapsed = time.perf_counter() - start
    if check and os.waitstatus_to_exitcode(status) != 0:
        sys.exit(f"{' '.join(command)} failed "
                 f"({os.waitstatus_to_exitcode(status)}); see "
                 f"{os.path.join(folder, log_name)}")
    return elapsed, usage.ru_utime + usage.ru_stime, usage.ru_maxrss / 1024


def run_interfoam(case, folder):
    if os.path.exists(folder):
        shutil.rmtree(folder)
    write_interfoam_case(case, folder)
    env = foam_environment()
    meshing = 0.
    for tool in ("blockMesh", "topoSet", "setFields"):
        meshing += run_logged([tool], folder, f"log.{tool}", env)[0]
    solver, cpu, memory = run_logged(["interFoam"], folder, "log.interFoam",
                                     env)
    steps, courant = 0, 0.
    with open(os.path.join(folder, "log.interFoam")) as file:
        for line in file:
            # "Time = t" opens each step; the fvOption's own lines go on
            # with "accelerations: ...".
            if re.fullmatch(r"Time = \S+\s*", line):
                steps += 1
            elif line.startswith("Courant Number mean:"):
                courant = max(courant, float(line.split()[-1]))
    data = os.path.join(folder, "postProcessing", "column", "0",
                        "volFieldValue.dat")
    rows = [line.split() for line in open(data)
            if line.strip() and not line.startswith("#")]
    t = np.array([float(r[0]) for r in rows])
    # The volume integral over the column over the column's base area is
    # the column sum of alpha dy.
    elevation = np.array([float(r[1]) for r in rows]) / (case.dx * case.dx)
    if t[0] > 0:
        t = np.concatenate(([0.], t))
        elevation = np.concatenate(([case.depth], elevation))
    return dict(code="interFoam", steps=steps, wall=solver, cpu=cpu,
                memory=memory, courant_max=courant,
                wall_total=solver + meshing, t=t, elevation=elevation)


# --------------------------------------------------------------------------
# ours


def settings_block(settings):
    """prm subsections for a list of 'Section/Entry=value' strings."""
    lines = []
    for setting in settings:
        path, value = setting.split("=", 1)
        section, entry = path.rsplit("/", 1)
        sections = section.split("/")
        lines += [f"subsection {s}" for s in sections]
        lines.append(f"  set {entry.strip()} = {value.strip()}")
        lines += ["end"] * len(sections)
    return "\n".join(lines) + ("\n" if lines else "")


def run_ours(case, harvester, folder, settings=(), scene=SCENE_PRM):
    if os.path.exists(folder):
        shutil.rmtree(folder)
    os.makedirs(folder)
    out = os.path.join(folder, "out")
    with open(os.path.join(folder, "faltinsen.prm"), "w") as file:
        file.write(f"""# {os.path.relpath(scene, ROOT)} on {case.cells[0]} x {case.cells[1]} cells to
# t = {case.end_time} s (benchmarks/peer_openfoam/run.py).
include {scene}
subsection Mesh
  set Tank cells = {case.cells[0]}, {case.cells[1]}
end
subsection Time
  set End time = {case.end_time}
end
subsection Output
  set Write graphics   = false
  set Output directory = {out}
end
""" + settings_block(settings))
    env = dict(os.environ, DEAL_II_NUM_THREADS="1", OMP_NUM_THREADS="1")
    wall, cpu, memory = run_logged([os.path.abspath(harvester),
                                    "faltinsen.prm"], folder, "log.txt", env)
    with open(os.path.join(out, "summary.json")) as file:
        summary = json.load(file)
    rows = np.loadtxt(os.path.join(out, "probes.csv"), delimiter=",",
                      comments="#", skiprows=2)
    t, elevation, reference = rows[:, 0], rows[:, 1], rows[:, 2]
    # Our linear series against the one the scene wrote: the same reference.
    mismatch = np.max(np.abs(linear_elevation(case, t) + case.depth -
                             reference))
    # The scene's step limit Courant * min(dx, dy) / max |V| (vertex
    # velocities), at the largest speed of the run.
    courant = (summary["max_velocity_over_run"] * np.max(np.diff(t)) /
               min(case.dx, case.dy))
    return dict(code="ferroslosh", steps=summary["flow"]["steps"], wall=wall,
                cpu=cpu, memory=memory, courant_max=courant, wall_total=wall, t=t, elevation=elevation,
                scene_error=summary.get("elevation_error_rms_rel"),
                reference_mismatch=mismatch)


# --------------------------------------------------------------------------
# Report


def report(case, runs, name, settings=()):
    grid = np.arange(0, case.end_time + 1e-9, SAMPLE_INTERVAL)
    linear = linear_elevation(case, grid)
    load = os.getloadavg()[0]
    lines = [
        f"# Faltinsen sloshing case ({case.scene}, Sec. 2.3.1.2): "
        "ferroslosh against OpenFOAM v1912 interFoam "
        "(benchmarks/peer_openfoam/run.py)",
        f"# mesh {case.cells[0]} x {case.cells[1]}, t in [0, {case.end_time}]"
        f" s, Courant number {case.courant} (both), maximum time step "
        f"{case.max_step} s (both), probe column {case.column} (x in "
        f"[{-case.length / 2 + case.column * case.dx:.4f}, "
        f"{-case.length / 2 + (case.column + 1) * case.dx:.4f}] m)",
        "# one process, one thread each, one after the other, on a 2-core "
        f"machine shared with other jobs (1-min load {load:.1f} at the end)",
        "# wall_s: the solver process alone (interFoam without blockMesh, "
        "topoSet, setFields; ferroslosh's whole run); cpu_s: its CPU time; "
        "Co_max: the largest Courant number reached (interFoam's log; ours "
        "max|V| dt / min(dx, dy))",
        "# error_steps: elevation_error_rms_rel over the code's own steps; "
        f"error_grid: the same over a common {SAMPLE_INTERVAL} s grid "
        "(linear interpolation between steps); both against the same linear "
        "solution (2000 odd modes, averaged over the probe column)",
        f"# ferroslosh's settings added to {case.scene}: "
        + ("; ".join(settings) if settings else "none"),
        f"{'code':<11} {'mesh':>9} {'Courant':>7} {'Co_max':>6} {'steps':>6} "
        f"{'wall_s':>8} {'cpu_s':>8} {'wall_s_per_sim_s':>16} {'mem_MiB':>7} "
        f"{'error_steps':>11} {'error_grid':>10}",
    ]
    series = {}
    for run in runs:
        run["error_steps"] = relative_rms_error(case, run["t"],
                                                run["elevation"])
        series[run["code"]] = np.interp(grid, run["t"], run["elevation"])
        run["error_grid"] = (math.sqrt(np.mean(
            (series[run["code"]] - case.depth - linear) ** 2)) /
                             np.max(np.abs(linear)))
        lines.append(
            f"{run['code']:<11} {case.cells[0]:>4} x {case.cells[1]:<3} "
            f"{case.courant:>7} {run['courant_max']:>6.4f} {run['steps']:>6} "
            f"{run['wall']:>8.1f} {run['cpu']:>8.1f} "
            f"{run['wall'] / case.end_time:>16.2f} {run['memory']:>7.0f} "
            f"{run['error_steps']:>11.4e} {run['error_grid']:>10.4e}")
    for run in runs:
        if run["code"] == "interFoam":
            lines.append(f"# interFoam incl. blockMesh, topoSet, setFields: "
                         f"{run['wall_total']:.1f} s wall")
        else:
            lines.append(
                f"# ferroslosh summary.json elevation_error_rms_rel = "
                f"{run['scene_error']:.4e}; max |our linear - probes.csv "
                f"reference| = {run['reference_mismatch']:.1e} m")
    if len(runs) == 2:
        ours, foam = (runs[0], runs[1]) if runs[0]["code"] == "ferroslosh" \
            else (runs[1], runs[0])
        lines.append(
            f"# ratio ferroslosh / interFoam: wall time per simulated second "
            f"{ours['wall'] / foam['wall']:.2f}, CPU time "
            f"{ours['cpu'] / foam['cpu']:.2f}, error_grid "
            f"{ours['error_grid'] / foam['error_grid']:.2f}")
        lines.append(
            "# target (ours at least as accurate, less wall time per "
            "simulated second): accuracy "
            f"{'met' if ours['error_grid'] <= foam['error_grid'] else 'NOT met'}"
            f", wall time "
            f"{'met' if ours['wall'] < foam['wall'] else 'NOT met'}")
    lines.append(f"# max |linear| = {np.max(np.abs(linear)):.4e} m")
    text = "\n".join(lines) + "\n"
    print(text, end="")
    os.makedirs(RESULTS, exist_ok=True)
    with open(os.path.join(RESULTS, name + ".txt"), "w") as file:
        file.write(text)
    codes = list(series)
    with open(os.path.join(RESULTS, name + "_elevation.csv"), "w") as file:
        file.write("# free-surface elevation above the floor (m) in the "
                   f"probe column, every {SAMPLE_INTERVAL} s: each code "
                   "(interpolated between its steps) and the linear "
                   "solution\n")
        file.write(",".join(["t"] + codes + ["linear"]) + "\n")
        for i, t in enumerate(grid):
            file.write(",".join([f"{t:.4f}"] + [f"{series[c][i]:.8e}"
                                                for c in codes] +
                                [f"{case.depth + linear[i]:.8e}"]) + "\n")
    try:
        import matplotlib
        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
    except ImportError:
        return
    figure, axis = plt.subplots(figsize=(10, 4))
    axis.plot(grid, 1e3 * linear, "k-", lw=1.2, label="linear (Faltinsen)")
    for code, style in zip(codes, ("C0-", "C3--")):
        axis.plot(grid, 1e3 * (series[code] - case.depth), style, lw=0.9,
                  label=code)
    axis.set_xlabel("t (s)")
    axis.set_ylabel("elevation at x = %.3f m (mm)" % case.probe)
    axis.set_title(f"Faltinsen case, {case.cells[0]} x {case.cells[1]} "
                   f"cells, Courant number {case.courant}")
    axis.legend(loc="upper left")
    axis.grid(alpha=0.3)
    figure.tight_layout()
    figure.savefig(os.path.join(RESULTS, name + ".png"), dpi=110)


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("harvester", help="the ferroslosh harvester binary")
    parser.add_argument("--end-time", type=float, help="s (default: the prm's)")
    parser.add_argument("--cells", type=int, nargs=2, metavar=("NX", "NY"))
    parser.add_argument("--only", choices=("interfoam", "ours"))
    parser.add_argument("--scene", default=SCENE_PRM,
                        help="the Faltinsen scene (default prm/faltinsen.prm"
                        "; e.g. prm/faltinsen_light_gas.prm)")
    parser.add_argument("--work", help="folder for both runs (default: a "
                        "new one under /tmp, kept)")
    parser.add_argument("--results", default="peer_openfoam",
                        help="base name of the files in benchmarks/results")
    parser.add_argument("--set", nargs="+", default=[],
                        metavar="SECTION/ENTRY=VALUE",
                        help="entries added to ferroslosh's scene")
    args = parser.parse_args()
    scene = os.path.abspath(args.scene)
    case = Case(read_prm(scene), args.cells, args.end_time,
                os.path.relpath(scene, ROOT))
    work = args.work or tempfile.mkdtemp(prefix="peer_openfoam_")
    os.makedirs(work, exist_ok=True)
    print(f"work folder {work}", flush=True)
    runs = []
    if args.only != "ours":
        runs.append(run_interfoam(case, os.path.join(work, "interfoam")))
        print(f"interFoam: {runs[-1]['wall']:.1f} s", flush=True)
    if args.only != "interfoam":
        runs.append(run_ours(case, args.harvester, os.path.join(work, "ours"),
                             args.set, scene))
        print(f"ferroslosh: {runs[-1]['wall']:.1f} s", flush=True)
    report(case, runs, args.results, args.set)


if __name__ == "__main__":
    main()
