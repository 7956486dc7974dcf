#!/usr/bin/env python3
"""Stability at the extremes of chapter 3 (issue 4): the harvester tank
shaken at 2 m/s^2 at its first-mode frequency for 10 s, with EFH3 under
air (1420 : 1.2), once with the lowest viscosity of Fig. 3.12 (0.012
mPa s) and once with the highest (48 mPa s). Droplets may form; what must
hold is a finite solution, the fluid volume to 1e-12 and 0 <= f <= 1.
These are checked from each run's summary.json; the numbers themselves
depend on round-off over 10 s of breaking waves and are printed, not
compared.

usage: stability_extremes.py HARVESTER INPUT_DIR
"""
import glob
import json
import math
import os
import subprocess
import sys
import tempfile

harvester, inputs = sys.argv[1], sys.argv[2]
failed = False
with tempfile.TemporaryDirectory() as work:
    for prm in sorted(glob.glob(os.path.join(inputs, "stability_*.prm"))):
        name = os.path.basename(prm)[:-4]
        run = subprocess.run([harvester, prm], cwd=work, capture_output=True,
                             text=True)
        summary = os.path.join(work, "results", name, "summary.json")
        if run.returncode != 0 or not os.path.exists(summary):
            print("FAIL %s: exit status %d\n%s" % (name, run.returncode,
                                                   run.stderr[-2000:]))
            failed = True
            continue
        with open(summary) as f:
            s = json.load(f)
        checks = {
            # Breaking crests reach several m/s at 20^2 (the fastest nodes
            # are the gas next to them); what must hold is a finite field.
            "finite velocity": math.isfinite(s["max_velocity_over_run"]),
            "volume conserved to 1e-12": s["volume_error_rel"] <= 1e-12,
            "0 <= f <= 1": s["f_min"] >= 0 and s["f_max"] <= 1,
            "reached the end time": abs(s["flow"]["end_time_s"] - 10) < 1e-9,
        }
        for what, ok in checks.items():
            print("%s %s: %s" % ("ok  " if ok else "FAIL", name, what))
            failed = failed or not ok
        sys.stderr.write("%s: max |V| over the run %.3g m/s, volume error "
                         "%.2g, %d steps\n" % (name, s["max_velocity_over_run"],
                                              s["volume_error_rel"],
                                              s["flow"]["steps"]))
sys.exit(1 if failed else 0)
