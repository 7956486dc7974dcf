#!/usr/bin/python3
"""The cost of the chapter-3 design studies (issue 37, "Benchmark").

Reads the records of the design studies under benchmarks/results/
(study_<parameter>_config<n>_<cells>/, finished or partial) and prints,
per study and per configuration and mesh, the points run, the steps, the
wall hours of one core and the cost per point and per step; for a partial
study also the points still to run and its expected total, taken from the
points per value of its finished values (or of the finished studies of
the same mesh and configuration).

    benchmarks/harvester/study_cost.py [--results DIR] [--output FILE]

The wall times are those each point's run reported (one MPI rank each),
with the load beside it and any time the study was paused; the steps are
load-independent. Points written since 2026-12-25 also hold the CPU time
of their process (cpu_time_s): 'cpu_h' sums it over those points
('cpu_pts' of them), which a pause does not inflate. Compare the figures
of one table, not across machines.
"""
import argparse
import csv
import glob
import os
import re
import sys


def read_rows(path):
    with open(path) as f:
        lines = [line for line in f if not line.startswith("#")]
    return list(csv.DictReader(lines))


def study_record(folder):
    name = os.path.basename(folder.rstrip("/"))
    match = re.match(r"study_(.+)_config(\d+)_(\d+)$", name)
    if not match:
        return None
    parameter, config, cells = match.group(1), int(match.group(2)), int(match.group(3))
    points = []
    for path in glob.glob(os.path.join(folder, "v*", "f*", "point.csv")):
        for row in read_rows(path):
            cpu = row.get("cpu_time_s")
            points.append((float(row["steps"]), float(row["wall_time_s"]),
                           float(cpu) if cpu not in (None, "", "nan") else None))
    values = {}
    for path in glob.glob(os.path.join(folder, "v*", "value.csv")):
        for row in read_rows(path):
            values[os.path.basename(os.path.dirname(path))] = int(float(row["points"]))
    n_values = len(glob.glob(os.path.join(folder, "v*")))
    summary = os.path.join(folder, "summary.json")
    finished = os.path.exists(summary)
    return {
        "name": name,
        "parameter": parameter,
        "config": config,
        "cells": cells,
        "points": len(points),
        "steps": sum(p[0] for p in points),
        "wall_s": sum(p[1] for p in points),
        "cpu_points": sum(1 for p in points if p[2] is not None),
        "cpu_s": sum(p[2] for p in points if p[2] is not None),
        "values_done": len(values),
        "values": n_values,
        "points_per_value": (sum(values.values()) / len(values)) if values else None,
        "finished": finished,
    }


def main():
    here = os.path.dirname(os.path.abspath(__file__))
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--results", default=os.path.join(here, "..", "results"))
    parser.add_argument("--output", default=None, help="also write the table to this file")
    args = parser.parse_args()

    records = [r for r in (study_record(d) for d in sorted(glob.glob(os.path.join(args.results, "study_*"))))
               if r and r["points"] > 0]
    if not records:
        sys.exit("study_cost.py: no study records (study_<parameter>_config<n>_<cells>/) under " + args.results)

    # Points per value of finished values, per (config, cells): the estimate for values not yet finished.
    pooled = {}
    for r in records:
        if r["points_per_value"] is not None:
            key = (r["config"], r["cells"])
            n, total = pooled.get(key, (0, 0.))
            pooled[key] = (n + r["values_done"], total + r["points_per_value"] * r["values_done"])

    lines = []
    lines.append("# The cost of the design studies (benchmarks/harvester/study_cost.py): per study, the points run so far,")
    lines.append("# their steps and one-core wall hours, the mean wall seconds per point and milliseconds per step; "
                 "'expected'")
    lines.append("# is the study's total points (values x points per finished value; pooled over the studies of its "
                 "configuration")
    lines.append("# and mesh while none of its values has finished) and its wall hours at its mean cost per point.")
    lines.append("# The wall times are those each point recorded: they include the load beside it and any time its")
    lines.append("# study was paused (kill -STOP); the steps are not load-dependent. cpu_h: the CPU hours of the cpu_pts")
    lines.append("# points that recorded theirs (point.csv since 2026-12-25).")
    header = (f"{'study':40s} {'cfg':>3s} {'mesh':>5s} {'status':>8s} {'values':>7s} {'points':>6s} {'steps':>8s} "
              f"{'wall_h':>7s} {'s/point':>8s} {'ms/step':>8s} {'expected':>8s} {'exp_h':>6s} {'cpu_pts':>7s} {'cpu_h':>6s}")
    lines.append(header)
    totals = {}
    for r in records:
        per_point = r["wall_s"] / r["points"]
        per_step = 1e3 * r["wall_s"] / r["steps"] if r["steps"] else float("nan")
        ppv = r["points_per_value"]
        if ppv is None and (r["config"], r["cells"]) in pooled:
            n, total = pooled[(r["config"], r["cells"])]
            ppv = total / n
        expected = max(r["points"], round(ppv * r["values"])) if ppv else float("nan")
        if r["finished"]:
            expected = r["points"]
        expected_h = expected * per_point / 3600.
        status = "finished" if r["finished"] else "partial"
        lines.append(f"{r['parameter']:40s} {r['config']:3d} {r['cells']:3d}^2 {status:>8s} "
                     f"{r['values_done']:3d}/{r['values']:<3d} {r['points']:6d} {r['steps']:8.0f} "
                     f"{r['wall_s'] / 3600.:7.2f} {per_point:8.1f} {per_step:8.1f} {expected:8.0f} {expected_h:6.1f} "
                     f"{r['cpu_points']:7d} {r['cpu_s'] / 3600.:6.2f}")
        key = (r["config"], r["cells"])
        t = totals.setdefault(key, [0, 0., 0., 0., 0])
        t[0] += r["points"]
        t[1] += r["steps"]
        t[2] += r["wall_s"]
        t[3] += expected_h
        t[4] += 1
    lines.append("")
    lines.append("# per configuration and mesh: the studies with a record, their points, steps and wall hours so far, "
                 "and the hours expected for those studies in full")
    lines.append(f"{'config':>6s} {'mesh':>5s} {'studies':>7s} {'points':>6s} {'steps':>8s} {'wall_h':>7s} "
                 f"{'s/point':>8s} {'exp_h':>6s}")
    for (config, cells), t in sorted(totals.items()):
        lines.append(f"{config:6d} {cells:3d}^2 {t[4]:7d} {t[0]:6d} {t[1]:8.0f} {t[2] / 3600.:7.2f} "
                     f"{t[2] / t[0]:8.1f} {t[3]:6.1f}")
    text = "\n".join(lines) + "\n"
    sys.stdout.write(text)
    if args.output:
        with open(args.output, "w") as f:
            f.write(text)


if __name__ == "__main__":
    main()
