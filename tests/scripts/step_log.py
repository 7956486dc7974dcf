#!/usr/bin/env python3
"""Time/Step log: steps.csv of a sloshing run against the run's summary.

  step_log.py HARVESTER PRM

Runs PRM (a flow scene with an interface; the test uses
tests/harvester/tank_sloshing_subcycles_01.prm) with <Time/Step log> = true
and checks that steps.csv has one line per step (numbered 1 ... N, N the
summary's steps), that its steps add up to the times it lists and to the
end time, that its largest node speed and largest VOF Courant number are
the summary's max_velocity_over_run and flow.max_interface_courant, and that
every fastest node lies in the tank. Prints one line per check and exits
non-zero if one fails.
"""
import json
import math
import os
import subprocess
import sys
import tempfile


def main():
    harvester = os.path.abspath(sys.argv[1])
    prm = os.path.abspath(sys.argv[2])
    failures = 0

    def check(what, condition, detail=""):
        nonlocal failures
        print(("ok   " if condition else "FAIL ") + what +
              ("" if condition else ": " + detail))
        failures += 0 if condition else 1

    with tempfile.TemporaryDirectory() as work:
        out = os.path.join(work, "out")
        with open(os.path.join(work, "run.prm"), "w") as f:
            f.write(f"include {prm}\n"
                    "subsection Time\n  set Step log = true\nend\n"
                    "subsection Output\n"
                    f"  set Output directory = {out}\n"
                    "  set Write graphics = false\nend\n")
        run = subprocess.run([harvester, "run.prm"], cwd=work,
                             capture_output=True, text=True)
        if run.returncode != 0:
            print("FAIL the run: exit", run.returncode)
            print(run.stdout[-2000:], run.stderr[-2000:])
            return 1
        summary = json.load(open(os.path.join(out, "summary.json")))
        lines = [l for l in open(os.path.join(out, "steps.csv"))
                 if not l.startswith("#")]
        header = lines[0].strip().split(",")
        rows = [dict(zip(header, map(float, l.split(",")))) for l in lines[1:]]
        steps = summary["flow"]["steps"]
        check(f"one line per step ({steps})",
              [int(r["step"]) for r in rows] == list(range(1, steps + 1)),
              f"{len(rows)} lines")
        time, worst = 0.0, 0.0
        for r in rows:
            time += r["dt"]
            worst = max(worst, abs(time - r["t"]))
        check("the steps add up to the listed times (to 1e-9 s)",
              worst < 1e-9, f"largest difference {worst:.3e} s")
        end = summary["flow"]["end_time_s"]
        check("the last line is at the end time",
              math.isclose(rows[-1]["t"], end, rel_tol=1e-9),
              f"{rows[-1]['t']} against {end}")
        fastest = max(r["max_speed"] for r in rows)
        check("the largest speed is max_velocity_over_run",
              math.isclose(fastest, summary["max_velocity_over_run"],
                           rel_tol=1e-5),
              f"{fastest} against {summary['max_velocity_over_run']}")
        courant = max(r["interface_courant"] for r in rows)
        check("the largest Courant number is flow.max_interface_courant",
              math.isclose(courant, summary["flow"]["max_interface_courant"],
                           rel_tol=1e-5),
              f"{courant} against {summary['flow']['max_interface_courant']}")
        inside = all(-0.0635 - 1e-9 <= r["x"] <= 0.0635 + 1e-9 and
                     -0.0635 - 1e-9 <= r["y"] <= 0.0635 + 1e-9 for r in rows)
        check("every fastest node lies in the 12.7 cm tank", inside)
        check("Newton corrections are finite and below 1",
              all(0 <= r["newton_correction"] < 1 for r in rows))
        print(f"steps {steps}, largest speed {fastest:.4f} m/s, "
              f"largest VOF Courant number {courant:.4f}")
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
