#!/usr/bin/python3
"""The coupled model at the design extremes of chapter 3 (issue 37, item 6).

Each case is prm/chapter3_config<n>.prm with one entry at the end of its
study's range, run at one frequency: the first linear mode f_1 of Eq. (3.1)
for the case's geometry and fluid (where the resonance is searched), on a
small tank mesh (--mesh, default 20). A case that stops (an error, a
non-finite flow, a step that collapses) is retried once with safer step
settings (Courant number and maximum step halved, <Time/Step rejection> on);
the table says which ran and why a case failed. Each finished case is
appended to benchmarks/results/chapter3_extremes_<mesh>.csv; a case already
there is skipped (resumable).

    benchmarks/harvester/chapter3_extremes.py --harvester build/harvester \
        --work /tmp/chapter3_extremes [--mesh 20] [--cases d_m_1cm,...]
"""

import argparse
import json
import math
import os
import subprocess
import time

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))

# name: (config, {section: {entry: value}}, geometry overrides for Eq. 3.1)
CASES = {
    "d_m_1cm_config1": (1, {"Magnets": {"Distance to tank": "0.01"}}, {}),
    "d_m_1cm_config2": (2, {"Magnets": {"Distance to tank": "0.01"}}, {}),
    "chi_20_config1": (1, {"Ferrofluid": {"Susceptibility": "20"}}, {}),
    "chi_20_config2": (2, {"Ferrofluid": {"Susceptibility": "20"}}, {}),
    "D_11.43cm_config1": (1, {"Geometry": {"Fill depth": "0.1143"}}, {"D": 0.1143}),
    "L_t_2.54cm_config1": (1, {"Geometry": {"Tank length": "0.0254"},
                               "Mesh": {"Tank cell length": "0.0015875"},
                               "Flow": {"Probe positions": "-0.01, 0.01"}},
                           {"L": 0.0254}),
    "a_0_2_config1": (1, {"Excitation": {"Acceleration amplitude": "2"}}, {}),
    "eta_0.012mPas_config1": (1, {"Ferrofluid": {"Viscosity": "1.2e-5"}}, {}),
    "eta_48mPas_config1": (1, {"Ferrofluid": {"Viscosity": "0.048"}}, {}),
}
SAFER = {"Time": {"Courant number": "0.125", "Maximum time step": "2e-3",
                  "Step rejection": "0.5"}}
COLUMNS = ["case", "config", "tank_cells", "frequency_Hz", "status", "settings",
           "emf_rms_horizontal_V", "emf_rms_vertical_V", "peak_elevation_m",
           "volume_error_rel", "f_min", "f_max", "steps", "rejected_steps",
           "cpu_time_s", "cause"]


def first_mode(L=0.127, D=0.025, sigma=0.02415, rho=1420.0, g=9.81):
    """f_1 of Eq. (3.1) with surface tension (Hz)."""
    k = math.pi / L
    return math.sqrt((g * k + sigma / rho * k ** 3) * math.tanh(k * D)) / (2 * math.pi)


def write_scene(path, config, sets, mesh, frequency, output):
    with open(path, "w") as f:
        f.write("include %s/prm/chapter3_config%d.prm\n" % (ROOT, config))
        sets = {s: dict(e) for s, e in sets.items()}
        sets.setdefault("Mesh", {}).setdefault("Tank cells", "%d, %d" % (mesh, mesh))
        sets.setdefault("Excitation", {})["Frequency"] = "%.4f" % frequency
        sets.setdefault("Output", {})["Output directory"] = output
        sets.setdefault("Checkpoint", {})["Resume"] = "false"
        for section, entries in sets.items():
            f.write("subsection %s\n" % section)
            for entry, value in entries.items():
                f.write("  set %s = %s\n" % (entry, value))
            f.write("end\n")


def run(harvester, folder, config, sets, mesh, frequency):
    os.makedirs(folder, exist_ok=True)
    scene = os.path.join(folder, "scene.prm")
    output = os.path.join(folder, "results")
    write_scene(scene, config, sets, mesh, frequency, output)
    before = os.times()
    with open(os.path.join(folder, "log.txt"), "w") as log:
        code = subprocess.run([harvester, scene], stdout=log,
                              stderr=subprocess.STDOUT).returncode
    after = os.times()
    cpu = (after.children_user - before.children_user) + \
        (after.children_system - before.children_system)
    summary_file = os.path.join(output, "summary.json")
    if code != 0 or not os.path.exists(summary_file):
        lines = open(os.path.join(folder, "log.txt")).read().strip().splitlines()
        cause = next((l for l in reversed(lines) if "diverged" in l or "exceeds" in l
                      or "rror" in l), lines[-1] if lines else "no output")
        return None, cpu, cause.strip().replace(",", ";")[:200]
    with open(summary_file) as f:
        return json.load(f), cpu, ""


def main():
    parser = argparse.ArgumentParser(description=__doc__,
                                     formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--harvester", required=True)
    parser.add_argument("--work", required=True)
    parser.add_argument("--mesh", type=int, default=20)
    parser.add_argument("--cases", default=",".join(CASES))
    args = parser.parse_args()
    table = os.path.join(ROOT, "benchmarks", "results",
                         "chapter3_extremes_%d.csv" % args.mesh)
    done = set()
    if os.path.exists(table):
        done = {l.split(",")[0] for l in open(table) if not l.startswith(("#", "case"))}
    harvester = os.path.abspath(args.harvester)
    for name in args.cases.split(","):
        if name in done:
            print("%s: in the table" % name, flush=True)
            continue
        config, sets, geometry = CASES[name]
        fluid = {}
        if "Ferrofluid" in sets:
            for key, arg in (("Surface tension", "sigma"), ("Density", "rho")):
                if key in sets["Ferrofluid"]:
                    fluid[arg] = float(sets["Ferrofluid"][key])
        frequency = first_mode(**geometry, **fluid)
        print("%s: config %d at %.4f Hz, %d^2" % (name, config, frequency, args.mesh),
              flush=True)
        status, settings, cause, cpu_total = "failed", "shipped", "", 0.0
        summary, cpu, cause = run(harvester, os.path.join(args.work, name), config,
                                  sets, args.mesh, frequency)
        cpu_total += cpu
        if summary is None:
            print("  failed (%s); retried with safer step settings" % cause, flush=True)
            safer = {s: dict(e) for s, e in sets.items()}
            for s, e in SAFER.items():
                safer.setdefault(s, {}).update(e)
            settings = "safer (Courant 0.125; max step 2e-3 s; step rejection 0.5)"
            first_cause = cause
            summary, cpu, cause = run(harvester, os.path.join(args.work, name + "_safer"),
                                      config, safer, args.mesh, frequency)
            cpu_total += cpu
            cause = ("shipped: " + first_cause + (" | safer: " + cause if cause else ""))
        row = {"case": name, "config": config, "tank_cells": args.mesh,
               "frequency_Hz": "%.4f" % frequency, "settings": settings,
               "cpu_time_s": "%.0f" % cpu_total, "cause": cause}
        if summary is not None:
            emf = summary["emf"]
            flow = summary["flow"]
            finite = all(math.isfinite(v) for v in (emf["emf_rms_horizontal_V"],
                                                    emf["emf_rms_vertical_V"]))
            row.update({"status": "finished" if finite else "non-finite EMF",
                        "emf_rms_horizontal_V": emf["emf_rms_horizontal_V"],
                        "emf_rms_vertical_V": emf["emf_rms_vertical_V"],
                        "peak_elevation_m": summary.get("peak_elevation_m", ""),
                        "volume_error_rel": summary["volume_error_rel"],
                        "f_min": summary["f_min"], "f_max": summary["f_max"],
                        "steps": flow["steps"], "rejected_steps": flow["rejected_steps"]})
        else:
            row["status"] = "failed"
        new = not os.path.exists(table)
        with open(table, "a") as f:
            if new:
                f.write("# chapter-3 design extremes, coupled model (prm/chapter3_config<n>.prm "
                        "with one entry at its range's end), one frequency (f_1 of Eq. 3.1), "
                        "EMF RMS over cycles 3-12 (V); "
                        "benchmarks/harvester/chapter3_extremes.py\n")
                f.write(",".join(COLUMNS) + "\n")
            f.write(",".join(str(row.get(c, "")) for c in COLUMNS) + "\n")
        print("  %s (%s), %s s CPU" % (row["status"], settings, row["cpu_time_s"]),
              flush=True)


if __name__ == "__main__":
    main()
