#!/usr/bin/env bash
# The sloshing ladders of issue 4: every scene over meshes and time steps
# (the finest levels in full mode), the error measure the scene reports against
# its reference, the steps and the wall time, with the observed order
# between successive levels. Results: benchmarks/results/sloshing_<mode>.txt.
#
#   benchmarks/sloshing/run.sh [build] [quick|full|steps]
#
# steps (about 15 minutes): the time-step ladders alone.
# quick (default, about 1.5-2 h on one free core): the coarse levels
# that fit a session; full adds the finest level of each ladder (100 x 80
# Faltinsen over 10 s alone takes about 40 minutes, the 128^2 capillary
# wave about 30).
set -eu
here=$(cd "$(dirname "$0")" && pwd)
root=$here/../..
build=${1:-$root/build}
mode=${2:-quick}
cmake --build "$build" --target harvester -j2
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT

# run SCENE NX NY MAX_DT END [extra prm lines]: prints one table row.
run() {
  local scene=$1 nx=$2 ny=$3 dt=$4 end=$5 extra=${6:-}
  cat > "$work/run.prm" <<PRM
include $root/prm/$scene.prm
subsection Mesh
  set Tank cells = $nx, $ny
end
subsection Time
  set End time          = $end
  set Maximum time step = $dt
end
subsection Output
  set Write graphics   = false
  set Output directory = $work/out
end
$extra
PRM
  "$build/harvester" "$work/run.prm" > "$work/log.txt"
  local label=$scene
  case "$extra" in *"surface tension"*) label=${scene}_st ;; esac
  /usr/bin/python3 - "$work/out" "$label" "$nx" "$ny" "$dt" "$end" "$here" <<'PY'
import json, os, subprocess, sys
out, scene, nx, ny, dt, end, here = sys.argv[1:]
s = json.load(open(os.path.join(out, "summary.json")))
if "elevation_error_rms_rel" in s:
    name, value = "elevation_error_rms_rel", s["elevation_error_rms_rel"]
elif "amplitude_error_rms_rel" in s:
    name, value = "amplitude_error_rms_rel", s["amplitude_error_rms_rel"]
elif scene.startswith("free_oscillation"):
    r = subprocess.run([sys.executable, os.path.join(here, "frequency.py"),
                        os.path.join(out, "probes.csv")], capture_output=True,
                       text=True).stdout.split()
    name, value = "frequency_Hz", float(r[2])
elif scene == "large_sloshing":
    name, value = "peak_elevation_m", s["peak_elevation_m"]
elif scene == "laplace_droplet":
    name, value = "spurious_velocity", s["max_velocity"] * 0.8 ** 0.5
else:
    name, value = "max_velocity", s["max_velocity"]
print(f"{scene:17s} {nx:>4s} x {ny:<4s} {dt:>8s} {end:>6s} {name:24s} {value:12.5e} "
      f"{s['flow']['steps']:7d} {s['wall_time_s']['total']:9.1f}", flush=True)
PY
}

# Time-step ladders at the coarse meshes: three steps each (the capillary
# wave's step is also bounded by its capillary limit). The quick rows
# already hold the middle one, so quick runs only the outer two.
time_step_ladders() {
  local pick='{print $1, $3}'
  [ "$mode" = steps ] && pick='{print $1, $2, $3}'
  for dt in $(echo 0.02 0.01 0.005 | awk "$pick"); do run laplace_droplet 16 16 $dt 2; done
  for dt in $(echo 0.02 0.01 0.005 | awk "$pick"); do run capillary_wave 32 32 $dt 25; done
  for dt in $(echo 4e-3 2e-3 1e-3 | awk "$pick"); do run free_oscillation 20 20 $dt 3; done
  # large_sloshing is not in the quick rows: all three.
  for dt in 4e-3 2e-3 1e-3; do run large_sloshing 38 24 $dt 10; done
}

mkdir -p "$here/../results"
{
  echo "# benchmarks/sloshing ($mode), $(date -u +%Y-%m-%d), $(git -C "$here" rev-parse --short HEAD)"
  echo "# $(lscpu | grep 'Model name' | sed 's/  */ /g'), $(nproc) cores, load $(cut -d' ' -f1 /proc/loadavg)"
  printf "%-17s %11s %8s %6s %-24s %12s %7s %9s\n" scene cells max_dt end measure value steps wall_s
  if [ "$mode" = steps ]; then
    time_step_ladders
  else
    for n in 20 40; do run hydrostatic $n $n 5e-3 2; done
    for n in 16 32; do run laplace_droplet $n $n 0.01 2; done
    for n in 32 64; do run capillary_wave $n $n 0.01 25; done
    for n in 20 40; do run free_oscillation $n $n 2e-3 3; done
    run free_oscillation 40 40 2e-3 3 "subsection Scene
  set Physics = flow, interface, surface tension
end"
    for n in 25x20 50x40; do run faltinsen ${n%x*} ${n#*x} 2e-3 10; done
    run faltinsen 50 40 1e-3 4
    run faltinsen 50 40 2e-3 4
    run faltinsen 50 40 4e-3 4
    for n in 25x20 50x40; do run faltinsen_light_gas ${n%x*} ${n#*x} 2e-3 10; done
    time_step_ladders
  fi
  if [ "$mode" = full ]; then
    run hydrostatic 80 80 5e-3 2
    run laplace_droplet 64 64 0.01 2
    run capillary_wave 128 128 0.01 25
    run free_oscillation 80 80 2e-3 3
    run free_oscillation 80 80 2e-3 3 "subsection Scene
  set Physics = flow, interface, surface tension
end"
    run faltinsen 100 80 2e-3 10
    run faltinsen_light_gas 100 80 2e-3 10
    run large_sloshing 57 35 2e-3 10
    run large_sloshing 114 70 2e-3 10
  fi
} | tee "$here/../results/sloshing_$mode.txt"

# Observed orders between successive meshes of one scene, time step and
# end time (error measures against a reference; for the frequency the
# error against Eq. (3.1): 1.839 Hz without, 1.840 Hz with surface
# tension).
/usr/bin/python3 - "$here/../results/sloshing_$mode.txt" <<'PY' | tee -a "$here/../results/sloshing_$mode.txt"
import math, sys
rows = [l.split() for l in open(sys.argv[1]) if l.strip() and not l.startswith(("#", "scene"))]
groups = {}
for r in rows:
    if len(r) < 10:
        continue
    scene, nx, dt, end, name, value = r[0], int(r[1]), r[4], r[5], r[6], float(r[7])
    if name in ("max_velocity", "peak_elevation_m"):
        continue
    exact = 1.840 if scene.endswith("_st") else 1.839
    error = abs(value - exact) / exact if name == "frequency_Hz" else abs(value)
    groups.setdefault((scene, dt, end, name), []).append((nx, error))
print("# observed orders p = log(e_coarse / e_fine) / log(n_fine / n_coarse)")
for (scene, dt, end, name), levels in groups.items():
    for (n1, e1), (n2, e2) in zip(levels, levels[1:]):
        if n2 > n1 and e1 > 0 and e2 > 0:
            p = math.log(e1 / e2) / math.log(n2 / n1)
            print(f"# {scene:17s} {name:24s} dt {dt:>6s} end {end:>4s}: {n1} -> {n2} cells, p = {p:.2f}")
# The same over the time steps of one mesh (large_sloshing has no reference:
# its rows give the spread between steps, not an order).
steps = {}
for r in rows:
    if len(r) < 10 or r[6] in ("max_velocity", "peak_elevation_m"):
        continue
    scene, nx, dt, end, name, value = r[0], int(r[1]), float(r[4]), r[5], r[6], float(r[7])
    exact = 1.840 if scene.endswith("_st") else 1.839
    error = abs(value - exact) / exact if name == "frequency_Hz" else abs(value)
    steps.setdefault((scene, nx, end, name), {})[dt] = error
print("# observed temporal orders p = log(e_large / e_small) / log(dt_large / dt_small)")
for (scene, nx, end, name), levels in steps.items():
    dts = sorted(levels, reverse=True)
    for d1, d2 in zip(dts, dts[1:]):
        e1, e2 = levels[d1], levels[d2]
        if e1 > 0 and e2 > 0:
            p = math.log(e1 / e2) / math.log(d1 / d2)
            print(f"# {scene:17s} {name:24s} {nx} cells end {end:>4s}: dt {d1:g} -> {d2:g}, p = {p:.2f}")
PY
