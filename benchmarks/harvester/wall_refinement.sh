#!/usr/bin/env bash
# The cost of <Mesh/Wall refinement> (doc/harvester.md, "The no-slip wall
# resolved"): the shipped Config. 1 scene at 1.9 Hz over its first cycle
# (RMS cycles 0, 1) with L = 0, 1, 2, one after the other in the same run,
# at the tank cells given (default 80). Prints per run the flow cells, the
# steps, the wall time, the flow's and the field's share and the EMF RMS,
# and the wall time per step against L = 0.
#
#   benchmarks/harvester/wall_refinement.sh [CELLS [BUILD_DIR [OUT_DIR]]]
#
# About 15 minutes at 80^2 on one core.
set -eu
here=$(cd "$(dirname "$0")" && pwd)
cells=${1:-80}
build=${2:-$here/../../build}
out=${3:-$PWD/wall_refinement_runs}
mkdir -p "$out"
for L in 0 1 2; do
  name=c${cells}_L$L
  {
    echo "include $here/../../prm/config1.prm"
    printf 'subsection Mesh\n  set Tank cells = %s, %s\n  set Wall refinement = %s\nend\n' "$cells" "$cells" "$L"
    printf 'subsection Excitation\n  set RMS cycles = 0, 1\nend\n'
    printf 'subsection Output\n  set Output directory = %s\n  set Print timing = true\nend\n' "$out/$name"
  } > "$out/$name.prm"
  "$build/harvester" "$out/$name.prm" > "$out/$name.log" 2>&1
done
/usr/bin/python3 - "$out" "$cells" <<'PY'
import json, os, sys
out, cells = sys.argv[1], sys.argv[2]
rows = []
for L in (0, 1, 2):
    name = f"c{cells}_L{L}"
    s = json.load(open(os.path.join(out, name, "summary.json")))
    log = open(os.path.join(out, name + ".log")).read()
    flow_cells = int(log.split("Mesh: the tank alone, ")[1].split()[0])
    rows.append((L, flow_cells, s))
base = rows[0][2]["wall_time_s"]["total"] / rows[0][2]["flow"]["steps"]
print(f"Config. 1, 1.9 Hz, cycle 0-1, {cells}^2 tank cells")
for L, n, s in rows:
    t, steps = s["wall_time_s"], s["flow"]["steps"]
    total = t["total"]
    per = total / steps
    flow = sum(v for k, v in t.items() if k.startswith("flow"))
    field = sum(v for k, v in t.items() if k.startswith("magnetics"))
    print(f"L = {L}: {n} flow cells, {steps} steps, {total:.1f} s "
          f"({per:.3f} s per step, x{per / base:.2f}), flow "
          f"{100 * flow / total:.0f} %, field {100 * field / total:.0f} %, "
          f"EMF RMS H {1e3 * s['emf']['emf_rms_horizontal_V']:.3f} mV, V "
          f"{1e3 * s['emf']['emf_rms_vertical_V']:.3f} mV")
PY
