#!/usr/bin/env python3
"""The harvester benchmarks of issue 5 (doc/harvester.md).

  run.py HARVESTER cost       [--cells N] [--cycles N1 N2] [--frequency F]
      one frequency point of Config. 1: steps, wall time per phase
      (interface, magnetics, flow, output) in total and per step
  run.py HARVESTER throughput [--cells N] [--points K]
      a K-point sweep (one cycle each) on 1 and on 2 ranks: wall time and
      the throughput ratio
  run.py HARVESTER curves     [--cells N] [--configs 1 2 3 4]
                              [--frequencies 1.2:0.1:2.4]
      the EMF-frequency curves of both windings of each configuration
      (sweeps over cycles 3-12), overlaid in one plot
  run.py HARVESTER findings   [--cells N] [--frequency F] [--beta B] [--jobs 2]
      the findings of Sec. 2.3.2 at one frequency: each configuration
      two-way and one-way, and Config. 1 without surface tension (single
      runs over cycles 3-12, --jobs of them at a time; a rerun with the same
      --work skips finished runs)
  run.py HARVESTER ladder     [--cells 40 80 160] [--courant 0.5 0.25 0.125]
                              [--frequency F]
      Config. 1 at one frequency over the mesh and Courant ladders: EMF RMS
      of both windings against the finest run, wall time

Each mode prints its table and appends it to
benchmarks/results/harvester.txt (with the date, commit and CPU); the
curves also go to benchmarks/results/harvester_curves_*.csv and .png.
Runs go to a work folder (--work, default a temporary one); a killed
`curves` run resumes per point when given the same --work.
"""
import argparse
import datetime
import json
import os
import shutil
import subprocess
import sys
import tempfile
import time

here = os.path.dirname(os.path.abspath(__file__))
root = os.path.normpath(os.path.join(here, "..", ".."))
results = os.path.join(root, "benchmarks", "results")


def write_prm(path, lines):
    with open(path, "w") as f:
        f.write("\n".join(lines) + "\n")


# Entries every scene of this run gets (--subcycles), set by main().
COMMON = []


def scene(config, out, cells, extra=()):
    return ["include %s/prm/config%d.prm" % (root, config)] + COMMON + [
            "subsection Mesh", "  set Tank cells = %d, %d" % (cells, cells),
            "end",
            "subsection Output", "  set Output directory = %s" % out,
            "  set Write graphics = false", "  set Print timing = true",
            "end"] + list(extra)


ENTRIES = {"frequency": "Frequency", "frequencies": "Frequencies",
           "rms_cycles": "RMS cycles"}


def excitation(**entries):
    lines = ["subsection Excitation"]
    for key, value in entries.items():
        lines.append("  set %s = %s" % (ENTRIES[key], value))
    return lines + ["end"]


def run(command, log):
    start = time.time()
    with open(log, "w") as f:
        subprocess.run(command, stdout=f, stderr=subprocess.STDOUT,
                       check=True)
    return time.time() - start


def header():
    commit = subprocess.run(["git", "-C", root, "rev-parse", "--short",
                             "HEAD"], capture_output=True,
                            text=True).stdout.strip()
    cpu = ""
    try:
        for line in open("/proc/cpuinfo"):
            if line.startswith("model name"):
                cpu = line.split(":", 1)[1].strip()
                break
    except OSError:
        pass
    return "# benchmarks/harvester, %s, %s, %s, %d cores" % (
        datetime.date.today().isoformat(), commit, cpu, os.cpu_count())


def record(text):
    print(text, flush=True)
    os.makedirs(results, exist_ok=True)
    with open(os.path.join(results, "harvester.txt"), "a") as f:
        f.write(header() + "\n" + text + "\n\n")


def phases(wall):
    sums = {"interface": 0.0, "magnetics": 0.0, "flow": 0.0, "output": 0.0,
            "other": 0.0}
    for key, value in wall.items():
        if key == "total":
            continue
        for name in ("interface", "magnetics", "flow", "output"):
            if key.startswith(name):
                sums[name] += value
                break
        else:
            sums["other"] += value
    return sums


def subcycles_label(args):
    return (", %d interface subcycles" % args.subcycles if args.subcycles
            else "")


def cost(args, work):
    out = os.path.join(work, "cost")
    prm = os.path.join(work, "cost.prm")
    write_prm(prm, scene(1, out, args.cells) + excitation(
        frequency=args.frequency,
        rms_cycles="%d, %d" % tuple(args.cycles)))
    wall = run([args.harvester, prm], os.path.join(work, "cost.log"))
    s = json.load(open(os.path.join(out, "summary.json")))
    steps = s["flow"]["steps"]
    p = phases(s["wall_time_s"])
    total = s["wall_time_s"]["total"]
    step_phases = p["interface"] + p["magnetics"] + p["flow"]
    lines = ["(c) one point of Config. 1 at %d^2 tank cells, %.4g Hz, cycles "
             "%d-%d%s: %d steps, %.1f s simulated, wall %.1f s (%.3f s per "
             "step)"
             % (args.cells, args.frequency, args.cycles[0], args.cycles[1],
                subcycles_label(args), steps, s["flow"]["end_time_s"], wall,
                total / steps),
             "phase        |  total s | per step s | share of the step",
             ]
    for name in ("interface", "magnetics", "flow", "output", "other"):
        lines.append("%-12s | %8.2f | %10.4f | %5.1f %%" % (
            name, p[name], p[name] / steps,
            100 * p[name] / step_phases if name in ("interface", "magnetics",
                                                    "flow") else 0))
    emf = s.get("emf", {})
    lines.append("EMF RMS horizontal %.5g V, vertical %.5g V; %d field "
                 "solves, %.1f CG iterations each; flow %d DoFs" % (
                     emf.get("emf_rms_horizontal_V", float("nan")),
                     emf.get("emf_rms_vertical_V", float("nan")),
                     emf.get("field_solves", 0),
                     emf.get("field_cg_iterations_per_solve", 0),
                     s["flow"]["dofs"]))
    cycles = args.cycles[1]
    lines.append("extrapolated to 12 cycles at this step size: %.0f s" % (
        total / steps * steps * 12.0 / cycles))
    record("\n".join(lines))


def mpirun(n):
    return ["mpirun", "--allow-run-as-root", "--oversubscribe", "-np",
            str(n)]


def throughput(args, work):
    frequencies = ", ".join("%.2f" % (1.6 + 0.1 * i)
                            for i in range(args.points))
    lines = ["(d) sweep throughput: %d points (%s Hz) of Config. 1 at %d^2, "
             "one cycle each" % (args.points, frequencies, args.cells),
             "ranks | wall s | points per hour | vs 1 rank"]
    base = None
    for ranks in (1, 2):
        out = os.path.join(work, "sweep%d" % ranks)
        prm = os.path.join(work, "sweep%d.prm" % ranks)
        write_prm(prm, scene(1, out, args.cells) + excitation(
            frequencies=frequencies, rms_cycles="0, 1"))
        wall = run(mpirun(ranks) + [args.harvester, prm],
                   os.path.join(work, "sweep%d.log" % ranks))
        base = base or wall
        lines.append("%5d | %6.1f | %15.1f | %.2f x" % (
            ranks, wall, 3600 * args.points / wall, base / wall))
    record("\n".join(lines))


def curves(args, work):
    files = []
    lines = ["(a) EMF RMS (mV) over cycles 3-12 against frequency, %d^2 tank "
             "cells%s" % (args.cells, subcycles_label(args))]
    for config in args.configs:
        out = os.path.join(work, "config%d" % config)
        prm = os.path.join(work, "config%d.prm" % config)
        write_prm(prm, scene(config, out, args.cells) + excitation(
            frequencies=args.frequencies))
        run(mpirun(args.ranks) + [args.harvester, prm],
            os.path.join(work, "config%d.log" % config))
        target = os.path.join(results, "harvester_curves_config%d_%d.csv" % (
            config, args.cells))
        shutil.copy(os.path.join(out, "sweep.csv"), target)
        files.append(target)
        s = json.load(open(os.path.join(out, "summary.json")))
        lines.append("config %d: %dH peaks at %.3f Hz (%.2f mV), %dV at "
                     "%.3f Hz (%.2f mV)" % (
                         config, config,
                         s["resonance_frequency_horizontal_Hz"],
                         1e3 * s["max_emf_rms_horizontal_V"], config,
                         s["resonance_frequency_vertical_Hz"],
                         1e3 * s["max_emf_rms_vertical_V"]))
    subprocess.run(["/usr/bin/python3", os.path.join(root, "contrib",
                                                     "plot_sweep.py")] + files)
    png = os.path.join(results, "sweep.png")
    if os.path.exists(png):
        os.replace(png, os.path.join(results, "harvester_curves_%d.png" %
                                     args.cells))
    record("\n".join(lines))


def findings(args, work):
    runs = []
    for config in args.configs:
        for coupling in ("two-way", "one-way"):
            runs.append((config, coupling, True))
    runs.append((1, "two-way", False))
    extra = ["subsection Flow", "  set Integration parameter = %g" % args.beta,
             "end"] if args.beta else []
    jobs = []
    for config, coupling, tension in runs:
        name = "config%d_%s%s" % (config, coupling,
                                  "" if tension else "_no_surface_tension")
        out = os.path.join(work, name)
        physics = ("magnetics, flow, interface, surface tension" if tension
                   else "magnetics, flow, interface")
        prm = os.path.join(work, name + ".prm")
        write_prm(prm, scene(config, out, args.cells, extra + [
            "subsection Scene", "  set Coupling = %s" % coupling,
            "  set Physics = %s" % physics, "end"]) +
            excitation(frequency=args.frequency,
                       rms_cycles="%d, %d" % tuple(args.cycles)))
        jobs.append((name, out, prm))
    pending = [j for j in jobs
               if not os.path.exists(os.path.join(j[1], "summary.json"))]
    running = []
    while pending or running:
        while pending and len(running) < args.jobs:
            name, out, prm = pending.pop(0)
            log = open(os.path.join(work, name + ".log"), "w")
            running.append((name, subprocess.Popen(
                [args.harvester, prm], stdout=log, stderr=subprocess.STDOUT)))
        time.sleep(2)
        for entry in list(running):
            if entry[1].poll() is not None:
                running.remove(entry)
                print("%s finished (exit %d)" % (entry[0], entry[1].returncode),
                      flush=True)
    emf = {}
    for name, out, _ in jobs:
        path = os.path.join(out, "summary.json")
        if os.path.exists(path):
            s = json.load(open(path))
            emf[name] = (1e3 * s["emf"]["emf_rms_horizontal_V"],
                         1e3 * s["emf"]["emf_rms_vertical_V"],
                         s.get("peak_elevation_m", float("nan")),
                         s["wall_time_s"]["total"])
    nan = (float("nan"),) * 4
    lines = ["(e) findings at %.4g Hz, %d^2 tank cells, cycles %d-%d%s: EMF "
             "RMS (mV)" % (args.frequency, args.cells, args.cycles[0],
                           args.cycles[1],
                           ", integration parameter %g" % args.beta
                           if args.beta else ""),
             "winding | two-way | one-way | one-way / two-way"]
    for config in args.configs:
        two = emf.get("config%d_two-way" % config, nan)
        one = emf.get("config%d_one-way" % config, nan)
        for w, label in ((0, "H"), (1, "V")):
            lines.append("%d%s | %7.3f | %7.3f | %5.2f x" % (
                config, label, two[w], one[w], one[w] / two[w]))
    ranking = sorted(((emf.get("config%d_two-way" % c, nan)[w],
                       "%d%s" % (c, "HV"[w])) for c in args.configs
                      for w in (0, 1)), reverse=True)
    lines.append("two-way ranking: " + " > ".join(n for _, n in ranking))
    base = emf.get("config1_two-way", nan)
    plain = emf.get("config1_two-way_no_surface_tension", nan)
    lines.append("Config. 1 without surface tension: H %.3f mV (%+.2f %%), "
                 "V %.3f mV (%+.2f %%), peak elevation %.2f mm (with: %.2f mm)"
                 % (plain[0], 100 * (plain[0] / base[0] - 1), plain[1],
                    100 * (plain[1] / base[1] - 1), 1e3 * plain[2],
                    1e3 * base[2]))
    lines.append("wall s per run: " + ", ".join(
        "%s %.0f" % (n, v[3]) for n, v in emf.items()))
    record("\n".join(lines))


def ladder(args, work):
    rows = []
    for cells in args.cells_ladder:
        for courant in args.courant:
            # Every setting that changes the run is in its name: a rerun
            # with the same --work reuses only identical runs.
            name = "l%d_%g_f%g_c%d-%d%s" % (
                cells, courant, args.frequency, args.cycles[0],
                args.cycles[1],
                "_n%d" % args.subcycles if args.subcycles else "")
            out = os.path.join(work, name)
            prm = os.path.join(work, name + ".prm")
            write_prm(prm, scene(1, out, cells, [
                "subsection Time", "  set Courant number = %g" % courant,
                "end"]) + excitation(frequency=args.frequency,
                                     rms_cycles="%d, %d" % tuple(args.cycles)))
            if os.path.exists(os.path.join(out, "summary.json")):
                wall = json.load(open(os.path.join(
                    out, "summary.json")))["wall_time_s"]["total"]
            else:
                wall = run([args.harvester, prm],
                           os.path.join(work, name + ".log"))
            emf = json.load(open(os.path.join(out, "summary.json")))["emf"]
            rows.append((cells, courant, emf["emf_rms_horizontal_V"],
                         emf["emf_rms_vertical_V"], wall))
            print(rows[-1], flush=True)
    finest = rows[-1]
    lines = ["(b) Config. 1 at %.4g Hz%s, EMF RMS over cycles %d-%d against "
             "the finest run (%d^2, Courant %g)" % (
                 args.frequency, subcycles_label(args), args.cycles[0],
                 args.cycles[1], finest[0], finest[1]),
             "cells | Courant | EMF H mV | vs finest | EMF V mV | vs finest "
             "| wall s"]
    for c, k, h, v, w in rows:
        lines.append("%5d | %7g | %8.3f | %+8.2f %% | %8.3f | %+8.2f %% | "
                     "%6.0f" % (c, k, 1e3 * h, 100 * (h / finest[2] - 1),
                                1e3 * v, 100 * (v / finest[3] - 1), w))
    record("\n".join(lines))


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("harvester")
    parser.add_argument("mode", choices=["cost", "throughput", "curves",
                                         "ladder", "findings"])
    parser.add_argument("--cells", type=int, default=None)
    parser.add_argument("--cycles", type=int, nargs=2, default=[3, 12])
    parser.add_argument("--frequency", type=float, default=1.9)
    parser.add_argument("--points", type=int, default=4)
    parser.add_argument("--configs", type=int, nargs="+",
                        default=[1, 2, 3, 4])
    parser.add_argument("--frequencies", default="1.2:0.1:2.4")
    parser.add_argument("--ranks", type=int, default=2)
    parser.add_argument("--cells-ladder", type=int, nargs="+",
                        default=[40, 80, 160])
    parser.add_argument("--courant", type=float, nargs="+",
                        default=[0.5, 0.25, 0.125])
    parser.add_argument("--beta", type=float, default=None)
    parser.add_argument("--jobs", type=int, default=2)
    parser.add_argument("--subcycles", type=int, default=None,
                        help="<Time/Interface subcycles> of every run "
                        "(default: the scene's)")
    parser.add_argument("--work", default=None)
    args = parser.parse_args()
    if args.subcycles:
        COMMON.extend(["subsection Time", "  set Interface subcycles = %d" %
                       args.subcycles, "end"])
    if args.cells is None:
        args.cells = {"cost": 80, "throughput": 20, "curves": 20,
                      "findings": 20}.get(
            args.mode, 80)
    work = args.work or tempfile.mkdtemp(prefix="harvester_bench_")
    os.makedirs(work, exist_ok=True)
    {"cost": cost, "throughput": throughput, "curves": curves,
     "ladder": ladder, "findings": findings}[args.mode](args, work)


if __name__ == "__main__":
    main()
