#!/usr/bin/python3
"""The harvester tank sloshing without magnets, run with OpenFOAM's
interFoam and with ferroslosh's harvester on the same mesh and at the same
Courant number: how many steps 12 excitation cycles take each code, and
where the speeds that set the step are (liquid, the band next to it, or the
gas beyond).

  benchmarks/peer_openfoam/tank_steps.py HARVESTER [--cells N]
                                         [--frequency F] [--cycles C]
                                         [--only interfoam|ours] [--work DIR]
                                         [--results NAME]

The case is prm/config1.prm without its magnets and without surface tension
(interFoam's sigma = 0): the 12.7 cm tank, 2.5 cm of EFH3 (1420 kg/m^3,
12 mPa s) under air (1.2 kg/m^3), no-slip walls, the tank-frame body force
a0 sin(omega t) with a0 = 0.5 m/s^2, Courant number 0.25 and the maximum
step 4 ms in both. Without the Kelvin force the layer sloshes harder than in
the harvester (its liquid reaches about 1 m/s), so this measures the
hydrodynamics' own step count, not the harvester's. Writes
benchmarks/results/NAME.txt (NAME defaults to peer_tank_steps_N).
"""
import argparse
import math
import os
import re
import shutil
import sys
import tempfile

import numpy as np

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import run as peer  # noqa: E402  (the Faltinsen script's interFoam case)

ROOT = peer.ROOT
ACCELERATION = 0.5
# interFoam writes its fields this often (s), for the split of the speeds.
FIELD_INTERVAL = 0.1


def make_case(cells, frequency, cycles):
    omega = 2 * math.pi * frequency
    # The entries of run.Case; x_b = A0 sin(omega t) with A0 omega^2 = a0.
    return peer.Case({
        "Geometry/Tank length": "0.127", "Geometry/Tank height": "0.127",
        "Geometry/Fill depth": "0.025", "Ferrofluid/Density": "1420",
        "Ferrofluid/Viscosity": "0.012", "Gas/Density": "1.2",
        "Gas/Viscosity": "1.8e-5",
        "Excitation/Amplitude": repr(ACCELERATION / omega ** 2),
        "Excitation/Frequency": repr(frequency),
        "Time/Courant number": "0.25", "Time/Maximum time step": "4e-3",
        "Time/End time": repr(cycles / frequency),
        "Flow/Probe positions": "-0.0625",
        "Mesh/Tank cells": "%d, %d" % (cells, cells)})


def read_field(path):
    """The internalField of an ASCII OpenFOAM field (scalar or vector)."""
    text = open(path).read()
    text = text[text.index("internalField"):]
    match = re.search(r"\n(\d+)\n\(", text)
    count, body = int(match.group(1)), text[match.end():]
    if body.lstrip().startswith("("):
        rows = re.findall(r"\(([^()]*)\)", body)[:count]
        return np.array([[float(x) for x in row.split()] for row in rows])
    return np.array([float(x) for x in body.split(")")[0].split()[:count]])


def speed_split(folder, n):
    """(t, max |U| in the liquid alpha > 0.5, in the band within one cell
    of alpha > 0.01, anywhere) at every written time."""
    rows = []
    for name in os.listdir(folder):
        if not re.fullmatch(r"[0-9.e-]+", name) or float(name) == 0:
            continue
        speed = np.linalg.norm(read_field(os.path.join(folder, name, "U")),
                               axis=1).reshape(n, n)
        alpha = read_field(os.path.join(folder, name,
                                        "alpha.water")).reshape(n, n)
        wet = alpha > 0.01
        band = wet.copy()
        band[1:, :] |= wet[:-1, :]
        band[:-1, :] |= wet[1:, :]
        band[:, 1:] |= wet[:, :-1]
        band[:, :-1] |= wet[:, 1:]
        rows.append((float(name), speed[alpha > 0.5].max(),
                     speed[band].max(), speed.max()))
    return np.array(sorted(rows))


def interfoam_record(folder, wall, memory):
    """Steps, CPU time (the last ExecutionTime of the log) and the speeds
    of a finished interFoam run."""
    times, cpu = [], float("nan")
    for line in open(os.path.join(folder, "log.interFoam")):
        if re.fullmatch(r"Time = \S+\s*", line):
            times.append(float(line.split()[2]))
        elif line.startswith("ExecutionTime ="):
            cpu = float(line.split()[2])
    return dict(code="interFoam", t=np.array(times), wall=wall, cpu=cpu,
                memory=memory, diverged=None)


def run_interfoam(case, folder, reuse):
    log = os.path.join(folder, "log.interFoam")
    # interFoam's log ends with "End" when the run finished.
    if reuse and os.path.exists(log) and open(log).read().rstrip().endswith(
            "End"):
        record = interfoam_record(folder, float("nan"), float("nan"))
        record["split"] = speed_split(folder, case.cells[0])
        return record
    if os.path.exists(folder):
        shutil.rmtree(folder)
    peer.write_interfoam_case(case, folder)
    # The harvester scenes' no-slip walls; ASCII fields every 0.1 s.
    path = os.path.join(folder, "0", "U")
    text = open(path).read().replace("type slip;", "type noSlip;")
    open(path, "w").write(text)
    path = os.path.join(folder, "system", "controlDict")
    text = open(path).read()
    text = text.replace("writeFormat     binary", "writeFormat     ascii")
    text = re.sub(r"writeInterval   [0-9.e+-]+;\npurgeWrite",
                  "writeInterval   %g;\npurgeWrite" % FIELD_INTERVAL, text)
    open(path, "w").write(text)
    env = peer.foam_environment()
    for tool in ("blockMesh", "setFields"):
        peer.run_logged([tool], folder, "log." + tool, env)
    wall, _, memory = peer.run_logged(["interFoam"], folder,
                                      "log.interFoam", env)
    record = interfoam_record(folder, wall, memory)
    record["split"] = speed_split(folder, case.cells[0])
    return record


def ours_record(folder, wall, cpu, memory):
    """Steps (probes.csv has a row per step, written at every progress
    report) and, for a run that diverged, the time it diverged at."""
    rows = np.loadtxt(os.path.join(folder, "out", "probes.csv"),
                      delimiter=",", comments="#", skiprows=2, ndmin=2)
    diverged = None
    for line in open(os.path.join(folder, "log.txt")):
        match = re.search(r"diverged at t = ([0-9.e+-]+) s", line)
        if match:
            diverged = float(match.group(1))
    return dict(code="ferroslosh", t=rows[:, 0], wall=wall, cpu=cpu,
                memory=memory, split=None, diverged=diverged)


def run_ours(case, harvester, folder, reuse):
    log = os.path.join(folder, "log.txt")
    if reuse and os.path.exists(log) and (
            os.path.exists(os.path.join(folder, "out", "summary.json")) or
            "diverged at t =" in open(log).read()):
        return ours_record(folder, float("nan"), float("nan"),
                           float("nan"))
    if os.path.exists(folder):
        shutil.rmtree(folder)
    os.makedirs(folder)
    out = os.path.join(folder, "out")
    with open(os.path.join(folder, "tank.prm"), "w") as file:
        file.write(f"""# prm/config1.prm without magnets and surface tension
# (benchmarks/peer_openfoam/tank_steps.py).
include {os.path.join(ROOT, "prm", "config1.prm")}
subsection Scene
  set Name    = tank_sloshing
  set Physics = flow, interface
end
subsection Magnets
  set Arrangement = none
end
subsection Mesh
  set Tank cells      = {case.cells[0]}, {case.cells[1]}
  # interFoam's uniform mesh: the scenes' wall cells unsplit.
  set Wall refinement = 0
end
subsection Excitation
  set Frequency = {case.frequency!r}
end
subsection Time
  set End time = {case.end_time!r}
end
subsection Output
  set Output directory = {out}
end
""")
    env = dict(os.environ, DEAL_II_NUM_THREADS="1", OMP_NUM_THREADS="1")
    # A run that diverges is reported as such, not as a failure of the
    # comparison.
    wall, cpu, memory = peer.run_logged(
        [os.path.abspath(harvester), "tank.prm"], folder, "log.txt", env,
        check=False)
    return ours_record(folder, wall, cpu, memory)


def report(case, runs, name, cycles):
    period = 1 / case.frequency
    lines = ["# The harvester tank without magnets (prm/config1.prm's tank, "
             "fluids and excitation, sigma = 0): interFoam against ferroslosh "
             "(benchmarks/peer_openfoam/tank_steps.py)",
             "# %d x %d cells, %g Hz, a0 = %g m/s^2, %d cycles, Courant 0.25, "
             "maximum step 4 ms, no-slip walls; load %.1f" % (
                 case.cells[0], case.cells[1], case.frequency, ACCELERATION,
                 cycles, os.getloadavg()[0]),
             "code | steps | wall s | CPU s | CPU ms per step | peak MiB"]
    for r in runs:
        lines.append("%s | %d | %.1f | %.1f | %.2f | %.0f%s" % (
            r["code"], len(r["t"]), r["wall"], r["cpu"],
            1e3 * r["cpu"] / len(r["t"]), r["memory"],
            "" if r["diverged"] is None else
            " | diverged at t = %.4f s (steps to the last record, t = %.4f "
            "s)" % (r["diverged"], r["t"][-1])))
    lines.append("(nan: not measured, the run was reused from its folder)")
    lines.append("steps per cycle: cycle | " +
                 " | ".join(r["code"] for r in runs))
    for c in range(cycles):
        counts = [np.count_nonzero((r["t"] > c * period * (1 + 1e-12)) &
                                   (r["t"] <= (c + 1) * period * (1 + 1e-12)))
                  for r in runs]
        lines.append("%2d | " % c + " | ".join("%5d" % n for n in counts))
    for r in runs:
        if r["split"] is None or not len(r["split"]):
            continue
        lines.append("%s, max |U| (m/s) per cycle from fields every %g s: "
                     "cycle | liquid (alpha > 0.5) | band (one cell from "
                     "alpha > 0.01) | anywhere" % (r["code"], FIELD_INTERVAL))
        s = r["split"]
        for c in range(cycles):
            m = (s[:, 0] > c * period) & (s[:, 0] <= (c + 1) * period + 1e-9)
            if m.any():
                lines.append("%2d | %.3f | %.3f | %.3f" % (
                    c, s[m, 1].max(), s[m, 2].max(), s[m, 3].max()))
    text = "\n".join(lines)
    print(text)
    os.makedirs(peer.RESULTS, exist_ok=True)
    with open(os.path.join(peer.RESULTS, name + ".txt"), "w") as file:
        file.write(text + "\n")


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("harvester", help="the ferroslosh harvester binary")
    parser.add_argument("--cells", type=int, default=40)
    parser.add_argument("--frequency", type=float, default=1.9)
    parser.add_argument("--cycles", type=int, default=12)
    parser.add_argument("--only", choices=("interfoam", "ours"))
    parser.add_argument("--work")
    parser.add_argument("--results")
    parser.add_argument("--reuse", action="store_true",
                        help="report the runs already in the work folder "
                        "(finished or diverged) instead of running them "
                        "again; their wall and CPU times are then what the "
                        "logs hold")
    args = parser.parse_args()
    case = make_case(args.cells, args.frequency, args.cycles)
    work = args.work or tempfile.mkdtemp(prefix="tank_steps_")
    os.makedirs(work, exist_ok=True)
    print("work folder", work, flush=True)
    runs = []
    if args.only != "ours":
        runs.append(run_interfoam(case, os.path.join(work, "interfoam"),
                                  args.reuse))
        print("interFoam: %.1f s" % runs[-1]["wall"], flush=True)
    if args.only != "interfoam":
        runs.append(run_ours(case, args.harvester, os.path.join(work, "ours"),
                             args.reuse))
        print("ferroslosh: %.1f s" % runs[-1]["wall"], flush=True)
    report(case, runs, args.results or "peer_tank_steps_%d" % args.cells,
           args.cycles)


if __name__ == "__main__":
    main()
