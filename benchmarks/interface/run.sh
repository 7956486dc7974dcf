#!/usr/bin/env bash
# Build and run the interface benchmark: the curvature ladder and the cost
# per VOF step (interface_benchmark), then the shape-error ladders of the
# reversed vortex (T = 15 and T = 8, Youngs and ELVIRA, 32^2 ... 128^2) and
# of Zalesak's disk (100^2, 200^2) with the harvester. The table goes to
# benchmarks/results/interface.txt. About 3 minutes on one core.
set -eu
here=$(cd "$(dirname "$0")" && pwd)
root=$here/../..
build=${1:-$root/build}
cmake --build "$build" --target interface_benchmark harvester -j2
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT

ladder() { # scene normal end_time stream_function cells...
  local scene=$1 normal=$2 end=$3 psi=$4; shift 4
  for n in "$@"; do
    cat > "$work/run.prm" <<PRM
include $root/prm/$scene.prm
subsection Interface
  set Normal = $normal
  set Prescribed stream function = $psi
end
subsection Time
  set End time = $end
end
subsection Mesh
  set Tank cells = $n, $n
end
subsection Output
  set Write graphics   = false
  set Output directory = $work/out
end
PRM
    "$build/harvester" "$work/run.prm" > /dev/null
    /usr/bin/python3 - "$work/out/summary.json" "$scene" "$normal" "$end" "$n" <<'PY'
import json, sys
s = json.load(open(sys.argv[1])); scene, normal, end, n = sys.argv[2:]
i = s["interface"]
print(f"{scene:20s} {normal:7s} {end:>5s} {n:>5s}^2 {i['shape_error_L1']:12.4e} "
      f"{i['shape_error_L1'] / i['initial_volume']:10.3e} {i['volume_error_rel']:10.1e} "
      f"{i['f_min']:5.1f} {i['f_max']:5.1f} {i['steps']:6d} {s['wall_time_s']['total']:8.2f} "
      f"{s['peak_memory_MB_rank0']:8.1f}")
PY
  done
}

vortex() { echo "1/pi * cos(pi*x)^2 * cos(pi*y)^2 * cos(pi*t/$1)"; }
mkdir -p "$here/../results"
{
  echo "# benchmarks/interface, $(date -u +%Y-%m-%d), $(git -C "$here" rev-parse --short HEAD)"
  echo "# $(lscpu | grep 'Model name' | sed 's/  */ /g'), $(nproc) cores"
  "$build/benchmarks/interface_benchmark"
  echo
  echo "# (c) shape error sum |f - f_exact| |K| at the end (and relative to the fluid volume),"
  echo "#     volume error max_t |V(t) - V(0)| / V(0), wall time of the whole run (s), peak memory (MB)"
  printf "%-20s %-7s %5s %7s %12s %10s %10s %5s %5s %6s %8s %8s\n" scene normal T cells \
    shape_L1 relative volume f_min f_max steps wall_s mem_MB
  for normal in youngs elvira; do
    ladder vof_reversed_vortex $normal 15 "$(vortex 15)" 32 64 128
    ladder vof_reversed_vortex $normal 8 "$(vortex 8)" 32 64 128
    ladder vof_zalesak $normal 628 "-pi/628*(x^2 + y^2)" 100 200
  done
} | tee "$here/../results/interface.txt"
