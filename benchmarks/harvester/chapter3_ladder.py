#!/usr/bin/python3
"""Mesh ladder of the chapter-3 set-ups (issue 37, item 5).

Runs prm/chapter3_config1.prm (at 1.9 Hz, horizontal winding) and
prm/chapter3_config2.prm (at 2.0 Hz, vertical winding), the frequencies of
the chapter-2 curves' peaks at 20^2, on tank meshes of 20^2, 40^2 and 80^2
(and any other given with --meshes) as shipped otherwise, one point at a
time on one core, and appends each finished point to
benchmarks/results/chapter3_mesh_ladder.csv. Resumable: a point already in
the table is skipped. The run folders go under --work (scratch); the table
is the result.

    benchmarks/harvester/chapter3_ladder.py --harvester build/harvester \
        --work /tmp/chapter3_ladder [--meshes 20,40,80] [--configs 1,2]
"""

import argparse
import csv
import json
import os
import subprocess
import time

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
TABLE = os.path.join(ROOT, "benchmarks", "results", "chapter3_mesh_ladder.csv")
FREQUENCY = {1: 1.9, 2: 2.0}
COLUMNS = ["config", "tank_cells", "frequency_Hz", "emf_rms_horizontal_V",
           "emf_rms_vertical_V", "peak_elevation_m", "steps", "cpu_time_s",
           "wall_time_s"]


def done_points():
    if not os.path.exists(TABLE):
        return set()
    with open(TABLE) as f:
        rows = csv.DictReader(line for line in f if not line.startswith("#"))
        return {(int(r["config"]), int(r["tank_cells"])) for r in rows}


def run_point(harvester, work, config, n):
    folder = os.path.join(work, "config%d_%d" % (config, n))
    os.makedirs(folder, exist_ok=True)
    scene = os.path.join(folder, "scene.prm")
    with open(scene, "w") as f:
        f.write("include %s/prm/chapter3_config%d.prm\n" % (ROOT, config))
        f.write("subsection Scene\n  set Name = chapter3_config%d_%d\nend\n" % (config, n))
        f.write("subsection Mesh\n  set Tank cells = %d, %d\nend\n" % (n, n))
        f.write("subsection Excitation\n  set Frequency = %g\nend\n" % FREQUENCY[config])
        f.write("subsection Output\n  set Output directory = %s\nend\n" % os.path.join(folder, "results"))
        f.write("subsection Checkpoint\n  set Resume = false\nend\n")
    start = time.time()
    before = os.times()
    with open(os.path.join(folder, "log.txt"), "w") as log:
        subprocess.run([harvester, scene], stdout=log, stderr=subprocess.STDOUT, check=True)
    after = os.times()
    wall = time.time() - start
    cpu = (after.children_user - before.children_user) + (after.children_system - before.children_system)
    with open(os.path.join(folder, "results", "summary.json")) as f:
        summary = json.load(f)
    emf = summary["emf"]
    return {"config": config, "tank_cells": n, "frequency_Hz": FREQUENCY[config],
            "emf_rms_horizontal_V": emf["emf_rms_horizontal_V"],
            "emf_rms_vertical_V": emf["emf_rms_vertical_V"],
            "peak_elevation_m": summary.get("peak_elevation_m", float("nan")),
            "steps": summary["flow"]["steps"], "cpu_time_s": round(cpu, 1),
            "wall_time_s": round(wall, 1)}


def main():
    parser = argparse.ArgumentParser(description=__doc__,
                                     formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--harvester", required=True)
    parser.add_argument("--work", required=True)
    parser.add_argument("--meshes", default="20,40,80")
    parser.add_argument("--configs", default="1,2")
    args = parser.parse_args()
    harvester = os.path.abspath(args.harvester)
    done = done_points()
    for config in [int(c) for c in args.configs.split(",")]:
        for n in [int(m) for m in args.meshes.split(",")]:
            if (config, n) in done:
                print("config %d, %d^2: in the table" % (config, n), flush=True)
                continue
            print("config %d, %d^2: running" % (config, n), flush=True)
            row = run_point(harvester, args.work, config, n)
            new = not os.path.exists(TABLE)
            with open(TABLE, "a") as f:
                if new:
                    f.write("# chapter-3 set-ups (prm/chapter3_config<n>.prm as shipped but the "
                            "tank mesh and the frequency): EMF RMS over cycles 3-12 (V), one core "
                            "each; benchmarks/harvester/chapter3_ladder.py\n")
                    f.write(",".join(COLUMNS) + "\n")
                f.write(",".join(str(row[c]) for c in COLUMNS) + "\n")
            print("  H %.5e V, V %.5e V, %d steps, %.0f s CPU" % (
                row["emf_rms_horizontal_V"], row["emf_rms_vertical_V"], row["steps"],
                row["cpu_time_s"]), flush=True)


if __name__ == "__main__":
    main()
