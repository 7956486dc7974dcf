#!/usr/bin/python3
"""What the design-study records show so far (issue 37, item 4).

Reads the study records under benchmarks/results/
(study_<parameter>_config<n>_<cells>/, finished or partial) and prints, per
study and value, the points run, whether the value's search has finished
(its value.csv), and its resonance: from value.csv when finished (f_res
and eps_max of the searched winding), otherwise the point with the largest
EMF RMS of that winding so far (a lower bound of eps_max, its frequency a
first guess of f_res), with the other winding's EMF RMS at that point.

    benchmarks/harvester/study_findings.py [--results DIR] [--output FILE]

A partial value's figures move as its refinement runs; the table marks
them `partial`.
"""
import argparse
import glob
import math
import os
import re
import sys

from study_cost import read_rows


def value_of(folder):
    return float(os.path.basename(folder)[1:])


def searched_winding(record):
    """The winding a study's points were searched for: from summary.json if
    the study finished, else from its first value.csv, else horizontal for
    Config. 1 and vertical for Config. 2 (the chapter-3 scenes)."""
    for path in glob.glob(os.path.join(record, "v*", "value.csv")):
        row = read_rows(path)[0]
        for winding in ("horizontal", "vertical"):
            f = row.get(f"resonance_frequency_{winding}_Hz", "nan")
            if f not in ("", "nan") and not math.isnan(float(f)):
                return winding
    return "horizontal" if record.rstrip("/").split("_")[-2] == "config1" else "vertical"


def study_rows(record):
    winding = searched_winding(record)
    other = "vertical" if winding == "horizontal" else "horizontal"
    rows = []
    for folder in sorted(glob.glob(os.path.join(record, "v*")), key=value_of):
        points = []
        for path in glob.glob(os.path.join(folder, "f*", "point.csv")):
            for row in read_rows(path):
                points.append(row)
        if not points:
            continue
        done = os.path.exists(os.path.join(folder, "value.csv"))
        if done:
            row = read_rows(os.path.join(folder, "value.csv"))[0]
            f_res = float(row[f"resonance_frequency_{winding}_Hz"])
            eps = float(row[f"emf_max_{winding}_V"])
            eps_other = float(row[f"emf_max_{other}_V"])
        else:
            best = max(points, key=lambda p: float(p[f"emf_rms_{winding}_V"]))
            f_res = float(best["frequency_Hz"])
            eps = float(best[f"emf_rms_{winding}_V"])
            eps_other = float(best[f"emf_rms_{other}_V"])
        rows.append((value_of(folder), len(points), "finished" if done else "partial", f_res, eps, eps_other))
    return winding, rows


def main():
    here = os.path.dirname(os.path.abspath(__file__))
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--results", default=os.path.join(here, "..", "results"))
    parser.add_argument("--output", default=None, help="also write the table to this file")
    args = parser.parse_args()

    lines = ["# What the design-study records show (benchmarks/harvester/study_findings.py): per value the points run,",
             "# the search's state, and f_res (Hz) and eps_max (mV) of the searched winding: from value.csv once the",
             "# value is finished, else the best point so far (a lower bound of eps_max); eps_other: the other winding's",
             "# EMF RMS (finished: its largest over the value's points; partial: at the best point)."]
    records = sorted(d for d in glob.glob(os.path.join(args.results, "study_*"))
                     if re.search(r"_config\d+_\d+$", d.rstrip("/")))
    if not records:
        sys.exit("study_findings.py: no study records under " + args.results)
    for record in records:
        winding, rows = study_rows(record)
        if not rows:
            continue
        lines.append("")
        lines.append(f"# {os.path.basename(record)}: searched winding {winding}")
        lines.append(f"{'value':>12s} {'points':>6s} {'search':>9s} {'f_res_Hz':>9s} {'eps_max_mV':>11s} "
                     f"{'eps_other_mV':>13s}")
        for value, n, state, f_res, eps, eps_other in rows:
            lines.append(f"{value:12.6g} {n:6d} {state:>9s} {f_res:9.4f} {1e3 * eps:11.3f} {1e3 * eps_other:13.3f}")
    text = "\n".join(lines) + "\n"
    sys.stdout.write(text)
    if args.output:
        with open(args.output, "w") as f:
            f.write(text)


if __name__ == "__main__":
    main()
