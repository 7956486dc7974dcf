#!/usr/bin/python3
"""The speed/accuracy frontier of the Faltinsen case (issue 35, target 4):
the elevation error against linear theory versus the CPU time per simulated
second, for the meshes and solver knobs a user can set in ferroslosh and for
interFoam on the same meshes.

  benchmarks/peer_openfoam/frontier.py HARVESTER [--scene PRM] [--name NAME]
                                       [--work DIR] [--only LABEL ...]
                                       [--list] [--plot-only]

Each variant is one run of benchmarks/peer_openfoam/run.py's two codes (the
same case files, forcing, probe and error measure). A finished variant is
appended to benchmarks/results/NAME.csv at once and skipped when the script
runs again, so a killed study resumes where it stopped; the table NAME.txt
and the plot NAME.png are rewritten from the CSV after every variant. NAME
defaults to faltinsen_frontier (faltinsen_light_gas_frontier for
prm/faltinsen_light_gas.prm). Run it with the other core idle, or compare
only the CPU times of one invocation.
"""
import argparse
import csv
import datetime
import math
import os
import subprocess
import sys
import tempfile

import numpy as np

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, HERE)
import run as peer  # noqa: E402  (benchmarks/peer_openfoam/run.py)

# Two Newton corrections per step from a zero acceleration (the scene's
# numerics before 2026-12-24), and one correction per step from the last
# step's acceleration, more (up to four) where it changed by more than half
# of itself (prm/faltinsen.prm since).
TWO_CORRECTIONS = ("Flow/Acceleration predictor=zero",
                   "Flow/Nonlinear iterations=2",
                   "Flow/Nonlinear tolerance=0")
ONE_CORRECTION = ("Flow/Acceleration predictor=last",
                  "Flow/Nonlinear iterations=1",
                  "Flow/Nonlinear tolerance=0.5",
                  "Flow/Maximum nonlinear iterations=4")


def step(max_step, subcycles):
    return (f"Time/Maximum time step={max_step}",
            f"Time/Interface subcycles={subcycles}")


# (label, code, cells, ferroslosh's entries or interFoam's (Courant number,
# maximum step)). Every ferroslosh variant sets its Newton corrections and
# steps, so that it does not depend on what the scene ships; the rest (ILU,
# tolerances) is the scene's.
ONE_8 = ONE_CORRECTION + step(8e-3, 4)
VARIANTS = [
    ("two_corrections_step_2e-3", "ours", (50, 40),
     TWO_CORRECTIONS + step(2e-3, 1)),
    ("one_correction_step_2e-3", "ours", (50, 40),
     ONE_CORRECTION + step(2e-3, 1)),
    ("two_corrections_step_8e-3", "ours", (50, 40),
     TWO_CORRECTIONS + step(8e-3, 4)),
    ("one_correction_step_4e-3", "ours", (50, 40),
     ONE_CORRECTION + step(4e-3, 2)),
    ("one_correction_step_8e-3", "ours", (50, 40), ONE_8),
    ("one_correction_step_1.6e-2", "ours", (50, 40),
     ONE_CORRECTION + step(1.6e-2, 8)),
    ("one_correction_step_8e-3_ilu_1", "ours", (50, 40),
     ONE_8 + ("Flow/ILU fill level=1",)),
    ("one_correction_step_8e-3_reuse_4", "ours", (50, 40),
     ONE_8 + ("Flow/ILU reuse steps=4",)),
    ("one_correction_step_8e-3_reuse_4_ilu_1", "ours", (50, 40),
     ONE_8 + ("Flow/ILU reuse steps=4", "Flow/ILU fill level=1")),
    ("one_correction_step_8e-3_linear_1e-3", "ours", (50, 40),
     ONE_8 + ("Flow/Linear tolerance=1e-3",)),
    ("one_correction_step_8e-3_linear_1e-7", "ours", (50, 40),
     ONE_8 + ("Flow/Linear tolerance=1e-7",)),
    ("one_correction_step_8e-3_courant_0.125", "ours", (50, 40),
     ONE_8 + ("Time/Courant number=0.125",)),
    ("two_corrections_step_2e-3", "ours", (25, 20),
     TWO_CORRECTIONS + step(2e-3, 1)),
    ("one_correction_step_8e-3", "ours", (25, 20), ONE_8),
    ("two_corrections_step_2e-3", "ours", (100, 80),
     TWO_CORRECTIONS + step(2e-3, 1)),
    ("one_correction_step_8e-3", "ours", (100, 80), ONE_8),
    ("one_correction_step_2e-3", "ours", (100, 80),
     ONE_CORRECTION + step(2e-3, 1)),
    ("one_correction_step_4e-3", "ours", (100, 80),
     ONE_CORRECTION + step(4e-3, 2)),
    ("courant_0.25", "interfoam", (25, 20), (0.25, 2e-3)),
    ("courant_0.25", "interfoam", (50, 40), (0.25, 2e-3)),
    ("courant_0.25", "interfoam", (100, 80), (0.25, 2e-3)),
    ("courant_0.5", "interfoam", (50, 40), (0.5, 8e-3)),
    ("courant_0.5", "interfoam", (100, 80), (0.5, 8e-3)),
]

FIELDS = ["label", "code", "mesh", "settings", "steps", "cpu_s", "wall_s",
          "cpu_s_per_sim_s", "error_grid", "error_steps", "courant_max",
          "memory_MiB", "date", "commit"]


def key(label, code, cells):
    return f"{code}:{label}:{cells[0]}x{cells[1]}"


def commit():
    try:
        return subprocess.run(["git", "-C", peer.ROOT, "rev-parse", "--short",
                               "HEAD"], capture_output=True, text=True,
                              check=True).stdout.strip()
    except (OSError, subprocess.CalledProcessError):
        return "unknown"


def error_grid(case, run):
    grid = np.arange(0, case.end_time + 1e-9, peer.SAMPLE_INTERVAL)
    linear = peer.linear_elevation(case, grid)
    series = np.interp(grid, run["t"], run["elevation"])
    return (math.sqrt(np.mean((series - case.depth - linear) ** 2)) /
            np.max(np.abs(linear)))


def run_variant(args, scene, label, code, cells, settings, folder):
    case = peer.Case(peer.read_prm(scene), list(cells), None,
                     os.path.relpath(scene, peer.ROOT))
    if code == "interfoam":
        courant, max_step = settings
        case.courant = courant
        if max_step:
            case.max_step = max_step
        result = peer.run_interfoam(case, folder)
        described = f"maxCo = maxAlphaCo = {case.courant}, maxDeltaT = " \
                    f"{case.max_step}"
    else:
        result = peer.run_ours(case, args.harvester, folder, settings, scene)
        described = "; ".join(settings) if settings else "as shipped"
    return dict(label=label, code=code, mesh=f"{cells[0]}x{cells[1]}",
                settings=described, steps=result["steps"],
                cpu_s=f"{result['cpu']:.2f}", wall_s=f"{result['wall']:.2f}",
                cpu_s_per_sim_s=f"{result['cpu'] / case.end_time:.3f}",
                error_grid=f"{error_grid(case, result):.5e}",
                error_steps=f"{peer.relative_rms_error(case, result['t'], result['elevation']):.5e}",
                courant_max=f"{result['courant_max']:.4f}",
                memory_MiB=f"{result['memory']:.0f}",
                date=datetime.date.today().isoformat(), commit=commit())


def read_rows(path):
    if not os.path.exists(path):
        return []
    with open(path) as file:
        return list(csv.DictReader(row for row in file
                                   if not row.startswith("#")))


def write_table(rows, path, scene):
    lines = [f"# Speed/accuracy frontier of {os.path.relpath(scene, peer.ROOT)}"
             " over 10 s (benchmarks/peer_openfoam/frontier.py): error_grid ="
             " RMS over a 0.005 s grid of (elevation - linear) / max|linear|"
             " at the left-wall probe column; cpu/sim: CPU seconds per"
             " simulated second of the solver process, one core",
             f"{'code':<10} {'mesh':>7} {'label':<40} {'steps':>6} "
             f"{'cpu_s':>8} {'cpu/sim':>8} {'error_%':>8} {'Co_max':>6}"]
    for row in sorted(rows, key=lambda r: (r["code"], int(r["mesh"].split("x")[0]), float(r["cpu_s"]))):
        lines.append(f"{row['code']:<10} {row['mesh']:>7} {row['label']:<40} "
                     f"{row['steps']:>6} {float(row['cpu_s']):>8.1f} "
                     f"{float(row['cpu_s_per_sim_s']):>8.2f} "
                     f"{100 * float(row['error_grid']):>8.3f} "
                     f"{float(row['courant_max']):>6.3f}")
    with open(path, "w") as file:
        file.write("\n".join(lines) + "\n")
    print("\n".join(lines))


def plot(rows, path, scene):
    try:
        import matplotlib
        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
        from matplotlib.lines import Line2D
    except ImportError:
        return
    figure, axis = plt.subplots(figsize=(10, 6))
    markers = {"25x20": "v", "50x40": "o", "100x80": "s"}
    labels = sorted({(r["code"], r["label"]) for r in rows})
    colours = {}
    for code, label in labels:
        foam = len([c for c in colours if c[0] == "interfoam"])
        colours[(code, label)] = ("k", "0.55", "0.3")[foam % 3] \
            if code == "interfoam" else \
            plt.cm.tab20(len([c for c in colours if c[0] == "ours"]) % 20)
    handles = []
    for code, label in labels:
        chosen = [r for r in rows if (r["code"], r["label"]) == (code, label)]
        colour = colours[(code, label)]
        for row in chosen:
            axis.plot(float(row["cpu_s_per_sim_s"]),
                      100 * float(row["error_grid"]),
                      markers.get(row["mesh"], "o"), color=colour, ms=8,
                      mfc="none" if code == "interfoam" else colour)
        # A label's mesh ladder, joined.
        ladder = sorted((int(r["mesh"].split("x")[0]),
                         float(r["cpu_s_per_sim_s"]),
                         100 * float(r["error_grid"])) for r in chosen)
        if len(ladder) > 1:
            axis.plot([l[1] for l in ladder], [l[2] for l in ladder], "-",
                      color=colour, lw=0.8, alpha=0.7)
        handles.append(Line2D([], [], color=colour, marker="o", ls="-",
                              mfc="none" if code == "interfoam" else colour,
                              label=("interFoam " if code == "interfoam"
                                     else "") + label))
    handles += [Line2D([], [], color="grey", marker=m, ls="", label=mesh)
                for mesh, m in markers.items()]
    axis.legend(handles=handles, fontsize=7, loc="center left",
                bbox_to_anchor=(1.01, 0.5))
    axis.set_xscale("log")
    axis.set_yscale("log")
    axis.set_xlabel("CPU time per simulated second (s/s), one core")
    axis.set_ylabel("elevation error against linear theory (%)")
    axis.set_title(f"{os.path.relpath(scene, peer.ROOT)}, 10 s: ferroslosh "
                   "(filled, one colour per setting) and interFoam (open)",
                   fontsize=9)
    axis.grid(alpha=0.3, which="both")
    figure.tight_layout()
    figure.savefig(path, dpi=110)


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("harvester", help="the ferroslosh harvester binary")
    parser.add_argument("--scene", default=peer.SCENE_PRM)
    parser.add_argument("--name", help="base name under benchmarks/results")
    parser.add_argument("--work", help="folder of the runs (default: a new "
                        "one under /tmp)")
    parser.add_argument("--only", nargs="+", help="labels to run")
    parser.add_argument("--list", action="store_true")
    parser.add_argument("--plot-only", action="store_true")
    args = parser.parse_args()
    scene = os.path.abspath(args.scene)
    name = args.name or os.path.splitext(os.path.basename(scene))[0] + \
        "_frontier"
    base = os.path.join(peer.RESULTS, name)
    rows = read_rows(base + ".csv")
    done = {key(r["label"], r["code"], [int(n) for n in r["mesh"].split("x")])
            for r in rows}
    if args.list:
        for label, code, cells, settings in VARIANTS:
            state = "done" if key(label, code, cells) in done else "to run"
            print(f"{code:<10} {cells[0]:>3}x{cells[1]:<3} {label:<40} {state}")
        return
    work = args.work or tempfile.mkdtemp(prefix="faltinsen_frontier_")
    for label, code, cells, settings in ([] if args.plot_only else VARIANTS):
        if key(label, code, cells) in done or \
                (args.only and label not in args.only):
            continue
        print(f"-- {code} {cells[0]}x{cells[1]} {label}", flush=True)
        folder = os.path.join(work, f"{code}_{label}_{cells[0]}x{cells[1]}")
        row = run_variant(args, scene, label, code, cells, settings, folder)
        new = not os.path.exists(base + ".csv")
        with open(base + ".csv", "a", newline="") as file:
            writer = csv.DictWriter(file, FIELDS)
            if new:
                file.write("# benchmarks/peer_openfoam/frontier.py; one row "
                           "per run, appended as each finishes\n")
                writer.writeheader()
            writer.writerow(row)
        rows.append(row)
        write_table(rows, base + ".txt", scene)
        plot(rows, base + ".png", scene)
    write_table(rows, base + ".txt", scene)
    plot(rows, base + ".png", scene)


if __name__ == "__main__":
    main()
