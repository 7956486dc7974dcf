#!/usr/bin/python3
"""The coupled point's cost against its solver settings (issue 35).

  solver_speed.py HARVESTER [--cells N] [--cycles N1 N2] [--frequency F]
                  [--variants reference shipped ...] [--work DIR]
                  [--results NAME] [--list]

Runs prm/config1.prm (80^2, L = 1, 1.9 Hz, EMF over cycles 3-12 unless
--cells / --cycles say otherwise) once per variant, one after the other on
one core, and prints one table: the EMF RMS of both windings and their
deviation from the `reference` variant (the tight settings the scenes had
before issue 35: every Newton correction to 1e-10, an ILU per correction,
field re-solves from the last field with a degree-3 smoother), steps and
rejected steps, and the wall time split into flow assembly, flow Krylov,
flow preconditioner, field, interface and the rest, with the speed-up
against `reference`. The ratios are measured in one run of this script, on
one machine; compare them, not wall times of different runs.

The table goes to benchmarks/results/NAME.txt (default solver_speed), the
rows to NAME.csv, and error against wall time to NAME.png. Runs go to
--work (default a temporary folder); a variant whose summary.json is in
--work is not run again, so a killed study resumes with the same --work.
--list prints the variants and their settings.
"""
import argparse
import concurrent.futures
import csv
import datetime
import json
import os
import re
import subprocess
import sys
import tempfile

here = os.path.dirname(os.path.abspath(__file__))
root = os.path.normpath(os.path.join(here, "..", ".."))
results = os.path.join(root, "benchmarks", "results")

# The settings of each variant, on top of prm/config1.prm as shipped.
REFERENCE = [
    ("Flow", "Linear tolerance", "0"),
    ("Flow", "Preconditioner refresh", "every correction"),
    ("Flow", "Nonlinear tolerance", "0"),
    ("Magnetics", "Extrapolated start", "false"),
    ("Magnetics", "AMG smoother sweeps", "3"),
    ("Magnetics", "Correction tolerance", "1e-2"),
    ("Magnetics", "Adjoint refresh interval", "50"),
]
ONE_CORRECTION = [("Flow", "Acceleration predictor", "last"),
                  ("Flow", "Nonlinear iterations", "1"),
                  ("Flow", "Nonlinear tolerance", "0.5"),
                  ("Flow", "Maximum nonlinear iterations", "4")]
VARIANTS = {
    "reference": REFERENCE,
    "shipped": [],
    # One knob at a time from the reference.
    "linear_1e-5": REFERENCE[1:] + [("Flow", "Linear tolerance", "1e-5")],
    "ilu_per_step": [REFERENCE[0]] + REFERENCE[2:] +
    [("Flow", "Preconditioner refresh", "every step")],
    "field_extrapolated": REFERENCE[:3] + REFERENCE[4:] +
    [("Magnetics", "Extrapolated start", "true")],
    "field_correction_1e-1": REFERENCE[:5] +
    [("Magnetics", "Correction tolerance", "1e-1"),
     ("Magnetics", "Adjoint refresh interval", "10")],
    # From the shipped settings.
    "shipped_nonlinear_0.25": [("Flow", "Nonlinear tolerance", "0.25"),
                               ("Flow", "Maximum nonlinear iterations", "4")],
    "shipped_linear_1e-4": [("Flow", "Linear tolerance", "1e-4")],
    "shipped_correction_3e-1": [("Magnetics", "Correction tolerance",
                                 "3e-1")],
    "shipped_smoother_3_correction_1e-2": [
        ("Magnetics", "AMG smoother sweeps", "3"),
        ("Magnetics", "Correction tolerance", "1e-2"),
        ("Magnetics", "Adjoint refresh interval", "50")],
    "shipped_correction_1e-2": [("Magnetics", "Correction tolerance",
                                 "1e-2"),
                                ("Magnetics", "Adjoint refresh interval",
                                 "50")],
    "shipped_smoother_3": [("Magnetics", "AMG smoother sweeps", "3")],
    "shipped_courant_0.5": [("Time", "Courant number", "0.5")],
    "shipped_courant_0.125": [("Time", "Courant number", "0.125")],
    "shipped_subcycles_2": [("Time", "Interface subcycles", "2")],
    "shipped_subcycles_8": [("Time", "Interface subcycles", "8")],
    # From the first shipped settings of 2026-12-24 (field re-solves to
    # 1e-2, adjoints every 50 steps), as the 40^2 frontier ran them.
    "c1e-2_nonlinear_0.25": [
        ("Magnetics", "Correction tolerance", "1e-2"),
        ("Magnetics", "Adjoint refresh interval", "50"),
        ("Flow", "Nonlinear tolerance", "0.25"),
        ("Flow", "Maximum nonlinear iterations", "4")],
    "c1e-2_courant_0.5": [
        ("Magnetics", "Correction tolerance", "1e-2"),
        ("Magnetics", "Adjoint refresh interval", "50"),
        ("Time", "Courant number", "0.5")],
    "shipped_gmg": [("Magnetics", "Preconditioner", "geometric multigrid")],
    "shipped_gmg_degree_2": [
        ("Magnetics", "Preconditioner", "geometric multigrid"),
        ("Magnetics", "Multigrid smoother degree", "2")],
    # The field every n-th step (the flow holding the last Kelvin force).
    "shipped_field_interval_2": [("Magnetics", "Field update interval", "2")],
    "shipped_field_interval_4": [("Magnetics", "Field update interval", "4")],
    "shipped_field_interval_8": [("Magnetics", "Field update interval", "8")],
    # Field re-solves from the projection onto the last n fields.
    "shipped_projection_2": [("Magnetics", "Projection basis", "2")],
    "shipped_projection_4": [("Magnetics", "Projection basis", "4")],
    "shipped_projection_8": [("Magnetics", "Projection basis", "8")],
    "shipped_ilu_1": [("Flow", "ILU fill level", "1")],
    "shipped_ilu_0": [("Flow", "ILU fill level", "0")],
    "shipped_interval_4_nonlinear_0.25": [
        ("Magnetics", "Field update interval", "4"),
        ("Flow", "Nonlinear tolerance", "0.25"),
        ("Flow", "Maximum nonlinear iterations", "4")],
    # The Newton iterations from the last step's acceleration: two, or one
    # (a linearly implicit step) with a second where the acceleration
    # changed by more than half of itself.
    "shipped_last_predictor": [("Flow", "Acceleration predictor", "last")],
    "shipped_one_correction": ONE_CORRECTION,
    "shipped_one_correction_interval_2": ONE_CORRECTION + [
        ("Magnetics", "Field update interval", "2")],
    "shipped_one_correction_interval_4": ONE_CORRECTION + [
        ("Magnetics", "Field update interval", "4")],
    "shipped_one_correction_interval_4_linear_1e-3": ONE_CORRECTION + [
        ("Magnetics", "Field update interval", "4"),
        ("Flow", "Linear tolerance", "1e-3")],
    "shipped_one_correction_interval_4_linear_1e-2": ONE_CORRECTION + [
        ("Magnetics", "Field update interval", "4"),
        ("Flow", "Linear tolerance", "1e-2")],
    "shipped_one_correction_interval_4_ilu_1": ONE_CORRECTION + [
        ("Magnetics", "Field update interval", "4"),
        ("Flow", "ILU fill level", "1")],
    "shipped_one_correction_interval_4_ilu_0": ONE_CORRECTION + [
        ("Magnetics", "Field update interval", "4"),
        ("Flow", "ILU fill level", "0")],
    # The flow's system solved by a factorisation (refreshed when GMRES on
    # it takes more than 8 iterations), or one per correction.
    "shipped_lagged_direct": [("Flow", "Linear solver", "lagged direct")],
    "shipped_direct": [("Flow", "Linear solver", "direct")],
    "shipped_ilu_reuse_4": [("Flow", "ILU reuse steps", "4")],
    "shipped_20": [("Mesh", "Tank cells", "20, 20")],
    "shipped_40": [("Mesh", "Tank cells", "40, 40")],
}


def write_scene(path, folder, args, settings):
    sections = {}
    for section, entry, value in settings:
        sections.setdefault(section, []).append((entry, value))
    lines = ["include " + os.path.join(root, "prm", "config1.prm")]
    mesh = [(e, v) for e, v in sections.pop("Mesh", [])]
    if args.cells and not any(e == "Tank cells" for e, _ in mesh):
        mesh.append(("Tank cells", f"{args.cells}, {args.cells}"))
    if mesh:
        sections["Mesh"] = mesh
    excitation = sections.setdefault("Excitation", [])
    excitation.append(("RMS cycles", f"{args.cycles[0]}, {args.cycles[1]}"))
    if args.frequency:
        excitation.append(("Frequency", str(args.frequency)))
    sections.setdefault("Output", []).extend(
        [("Output directory", folder), ("Print timing", "true"),
         ("Write graphics", "false")])
    for section, entries in sections.items():
        lines.append(f"subsection {section}")
        lines += [f"  set {e} = {v}" for e, v in entries]
        lines.append("end")
    with open(path, "w") as f:
        f.write("\n".join(lines) + "\n")


def run_variant(harvester, work, name, args):
    folder = os.path.join(work, name)
    summary = os.path.join(folder, "summary.json")
    log = os.path.join(work, name + ".log")
    if not os.path.exists(summary):
        prm = os.path.join(work, name + ".prm")
        write_scene(prm, folder, args, VARIANTS[name])
        with open(log, "w") as out:
            process = subprocess.Popen([harvester, prm], stdout=out,
                                       stderr=subprocess.STDOUT)
            # This child's own CPU time (other variants may run beside it).
            _, status, usage = os.wait4(process.pid, 0)
            process.returncode = os.waitstatus_to_exitcode(status)
        if process.returncode != 0:
            print(f"{name}: failed (exit {process.returncode}), see {log}",
                  file=sys.stderr)
            return None
        with open(os.path.join(folder, "cpu_s"), "w") as f:
            f.write(f"{usage.ru_utime:.2f}\n")
    with open(summary) as f:
        s = json.load(f)
    with open(os.path.join(folder, "cpu_s")) as f:
        cpu = float(f.read())
    with open(log) as f:
        text = f.read()
    m = re.search(r"Flow wall time: assembly ([0-9.]+) s, solves ([0-9.]+) s "
                  r"\(of which ILU builds ([0-9.]+) s\)", text)
    assembly, solves, ilu = (float(x) for x in m.groups())
    w = s["wall_time_s"]
    field = sum(v for k, v in w.items() if k.startswith("magnetics"))
    interface = sum(v for k, v in w.items() if k.startswith("interface"))
    total = w["total"]
    flow = w["flow: step"]
    return dict(
        variant=name, H_mV=1e3 * s["emf"]["emf_rms_horizontal_V"],
        V_mV=1e3 * s["emf"]["emf_rms_vertical_V"],
        Hr_mV=1e3 * s["emf"].get("emf_rms_resampled_horizontal_V", 0),
        Vr_mV=1e3 * s["emf"].get("emf_rms_resampled_vertical_V", 0),
        field_solves=s["emf"]["field_solves"], steps=s["flow"]["steps"],
        rejected=s["flow"]["rejected_steps"],
        corrections=s["flow"]["solves"],
        krylov_per_solve=s["flow"]["krylov_iterations"] /
        max(s["flow"]["solves"], 1),
        ilu_builds=s["flow"]["preconditioner_builds"],
        field_cg_per_solve=s["emf"]["field_cg_iterations_per_solve"],
        assembly_s=assembly, krylov_s=solves - ilu, ilu_s=ilu,
        flow_other_s=flow - assembly - solves, field_s=field,
        interface_s=interface, other_s=total - flow - field - interface,
        total_s=total, cpu_s=cpu)


def main():
    parser = argparse.ArgumentParser(
        description=__doc__, formatter_class=argparse.RawTextHelpFormatter)
    parser.add_argument("harvester", nargs="?")
    parser.add_argument("--cells", type=int, default=0,
                        help="tank cells per direction (default: the "
                        "scene's 80)")
    parser.add_argument("--cycles", type=int, nargs=2, default=[3, 12])
    parser.add_argument("--frequency", type=float, default=0)
    parser.add_argument("--variants", nargs="+",
                        default=["reference", "shipped"])
    parser.add_argument("--work", default="")
    parser.add_argument("--results", default="solver_speed")
    parser.add_argument("--jobs", type=int, default=1,
                        help="variants run at the same time (default 1: "
                        "one after the other)")
    parser.add_argument("--baseline", default="reference",
                        help="the variant the deviations are taken from")
    parser.add_argument("--list", action="store_true")
    args = parser.parse_args()
    if args.list:
        for name, settings in VARIANTS.items():
            print(name + ": " + ("; ".join(f"{s}/{e} = {v}"
                                           for s, e, v in settings)
                                 or "prm/config1.prm as shipped"))
        return 0
    if not args.harvester:
        parser.error("HARVESTER is required")
    unknown = [v for v in args.variants if v not in VARIANTS]
    if unknown:
        parser.error("unknown variants " + ", ".join(unknown) +
                     " (--list shows them)")
    harvester = os.path.abspath(args.harvester)
    work = args.work or tempfile.mkdtemp(prefix="solver_speed_")
    os.makedirs(work, exist_ok=True)
    def run(name):
        print(f"running {name} ...", flush=True)
        return run_variant(harvester, work, name, args)

    # --jobs 2 runs the variants two at a time side by side, so that a
    # pair sees the same load on a shared machine.
    with concurrent.futures.ThreadPoolExecutor(args.jobs) as pool:
        rows = [row for row in pool.map(run, args.variants) if row]
    reference = next((r for r in rows if r["variant"] == args.baseline),
                     None)
    head = ("variant", "H_mV", "dH_%", "V_mV", "dV_%", "dHr_%", "dVr_%",
            "steps", "rej", "kry/cor", "ilu", "fld", "cg/fld", "assem",
            "krylov", "ilu_s", "field",
            "intf", "other", "total_s", "cpu_s", "speedup")
    lines = [
        f"# Config. 1 (prm/config1.prm), {args.cells or 80}^2 tank cells, "
        f"cycles {args.cycles[0]}-{args.cycles[1]}"
        + (f", {args.frequency} Hz" if args.frequency else ", 1.9 Hz")
        + f"; benchmarks/harvester/solver_speed.py, "
        f"{datetime.date.today()}, commit "
        + subprocess.run(["git", "-C", root, "rev-parse", "--short", "HEAD"],
                         capture_output=True, text=True).stdout.strip()
        + (", one run after the other on one core" if args.jobs == 1 else
           f", {args.jobs} runs at a time side by side, one core each"),
        f"# dH, dV: EMF RMS against `{args.baseline}`; dHr, dVr: the same "
        "for the EMF RMS of the linkage resampled at 32 times per cycle; "
        "kry/cor: Krylov iterations per Newton correction; ilu: ILU "
        "factorisations; fld: field re-solves; cg/fld: field CG "
        "iterations per re-solve; assem, krylov, ilu_s: the flow's "
        "assembly, Krylov and ILU wall time (s); field: all magnetics "
        "phases; intf: interface advection and curvature; other: the rest "
        f"(the flow's vector work, output, the EMF); speedup: {args.baseline} "
        "total / total",
        " ".join(f"{h:>8s}" if i else f"{h:24s}" for i, h in enumerate(head))
    ]
    for r in rows:
        dH = 100 * (r["H_mV"] / reference["H_mV"] - 1) if reference else 0
        dV = 100 * (r["V_mV"] / reference["V_mV"] - 1) if reference else 0
        dHr = 100 * (r["Hr_mV"] / reference["Hr_mV"] - 1) if reference else 0
        dVr = 100 * (r["Vr_mV"] / reference["Vr_mV"] - 1) if reference else 0
        speedup = reference["total_s"] / r["total_s"] if reference else 1
        r.update({"dH_%": dH, "dV_%": dV, "dHr_%": dHr, "dVr_%": dVr,
                  "speedup": speedup})
        lines.append(
            f"{r['variant']:24s} {r['H_mV']:8.4f} {dH:+8.3f} {r['V_mV']:8.4f}"
            f" {dV:+8.3f} {dHr:+8.3f} {dVr:+8.3f} {r['steps']:8d} "
            f"{r['rejected']:8d} {r['krylov_per_solve']:8.1f} "
            f"{r['ilu_builds']:8d} {r['field_solves']:8d} "
            f"{r['field_cg_per_solve']:8.2f} {r['assembly_s']:8.1f} "
            f"{r['krylov_s']:8.1f} {r['ilu_s']:8.1f} {r['field_s']:8.1f} "
            f"{r['interface_s']:8.1f} "
            f"{r['other_s'] + r['flow_other_s']:8.1f} {r['total_s']:8.1f} "
            f"{r['cpu_s']:8.1f} {speedup:8.2f}")
    text = "\n".join(lines)
    print(text)
    os.makedirs(results, exist_ok=True)
    with open(os.path.join(results, args.results + ".txt"), "a") as f:
        f.write(text + "\n\n")
    with open(os.path.join(results, args.results + ".csv"), "w",
              newline="") as f:
        writer = csv.DictWriter(f, fieldnames=list(rows[0].keys()))
        writer.writeheader()
        writer.writerows(rows)
    try:
        import matplotlib
        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
        if reference:
            fig, ax = plt.subplots(figsize=(6, 4))
            for r in rows:
                for key, marker in (("dH_%", "o"), ("dV_%", "s")):
                    ax.plot(r["cpu_s"], abs(r[key]) + 1e-3, marker,
                            color="C0" if key == "dH_%" else "C1")
                ax.annotate(r["variant"], (r["cpu_s"], abs(r["dH_%"]) +
                                           1e-3), fontsize=7)
            ax.set_xscale("log")
            ax.set_yscale("log")
            ax.set_xlabel("CPU time (s), one core")
            ax.set_ylabel("|EMF RMS - reference| + 0.001 (%)  (o: H, s: V)")
            ax.set_title("Config. 1: error against cost per setting")
            fig.tight_layout()
            fig.savefig(os.path.join(results, args.results + ".png"),
                        dpi=120)
    except ImportError:
        pass
    print(f"work folder: {work}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
