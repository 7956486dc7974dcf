#!/usr/bin/env bash
# Settling before the shaker starts (doc/harvester.md, "Settling before the
# shaker starts"): Config. 1 at 20^2 with the numerics of
# config1_80_curve.prm, 1.9 Hz, cycles 3-12, for Settling time 0, 2 and 5 s,
# and the at-rest runs (5 s at rest, then one cycle) at chi = 3.52, 1, 0.3,
# with the interface Kelvin form, with half the time step, and at 40^2.
# Prints the EMF RMS of the shaken runs, and per second of the rest the
# half-amplitude of the wall probe and the vertical EMF RMS.
#
#   benchmarks/harvester/settling.sh [BUILD_DIR [OUT_DIR]]
#
# About 40 minutes on one core.
set -eu
here=$(cd "$(dirname "$0")" && pwd)
build=${1:-$here/../../build}
out=${2:-$PWD/settling_runs}
mkdir -p "$out"
run() { # name, extra prm text
  {
    echo "include $here/config1_80_curve.prm"
    printf 'subsection Mesh\n  set Tank cells = 20, 20\nend\n'
    printf 'subsection Excitation\n  set Frequencies =\n  set Frequency = 1.9\nend\n'
    printf 'subsection Checkpoint\n  set Interval = 0\nend\n'
    printf 'subsection Output\n  set Output directory = %s\nend\n' "$out/$1"
    printf '%b' "$2"
  } > "$out/$1.prm"
  "$build/harvester" "$out/$1.prm" > "$out/$1.log" 2>&1
}
rest='subsection Excitation\n  set Settling time = 5\n  set RMS cycles = 0, 1\nend\n'
for T in 0 2 5; do
  run s$T "subsection Excitation\n  set Settling time = $T\nend\n"
  grep emf_rms "$out/s$T.log"
done
run rest "$rest"
run rest_chi1 "$rest"'subsection Ferrofluid\n  set Susceptibility = 1\nend\n'
run rest_chi0.3 "$rest"'subsection Ferrofluid\n  set Susceptibility = 0.3\nend\n'
run rest_interface "$rest"'subsection Flow\n  set Kelvin force form = interface\nend\n'
run rest_dt "$rest"'subsection Time\n  set Maximum time step = 0.002\nend\n'
run rest_40 "$rest"'subsection Mesh\n  set Tank cells = 40, 40\nend\n'
/usr/bin/python3 - "$out" "$here/window_rms.py" <<'PY'
import csv, os, subprocess, sys
out, rms = sys.argv[1], sys.argv[2]
for run in ["rest", "rest_chi1", "rest_chi0.3", "rest_interface", "rest_dt",
            "rest_40"]:
    d = os.path.join(out, run)
    rows = [r for r in csv.reader(open(os.path.join(d, "probes.csv")))
            if r and not r[0].startswith("#")][1:]
    data = [(float(r[0]), float(r[1])) for r in rows if float(r[0]) <= 5]
    amp, emf = [], []
    for a in range(5):
        seg = [h for t, h in data if max(a, 0.3) <= t < a + 1]
        amp.append("%.2f" % (500 * (max(seg) - min(seg))))
        line = subprocess.run(["/usr/bin/python3", rms, d, "1", str(a),
                               str(a + 1)], capture_output=True,
                              text=True).stdout
        emf.append(line.split(" V ")[1].split(" mV")[0])
    print("%s: wall probe half-amplitude per second (mm) %s, vertical EMF "
          "RMS (mV) %s" % (run, " ".join(amp), " ".join(emf)))
PY
