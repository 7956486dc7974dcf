#!/usr/bin/env bash
# The same scene serially and on two MPI ranks: field_line.csv must agree to
# 1e-8 relative (each column's differences against its largest magnitude).
set -eu
harvester=$1
prm=$2
mpiexec=${3:-mpirun}
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
here=$(cd "$(dirname "$0")" && pwd)
cat > "$work/serial.prm" <<PRM
include $prm
subsection Output
  set Output directory = $work/serial
  set Write graphics = false
end
PRM
sed "s|$work/serial|$work/parallel|" "$work/serial.prm" > "$work/parallel.prm"
"$harvester" "$work/serial.prm" > "$work/serial.log"
OMPI_MCA_rmaps_base_oversubscribe=1 OMPI_ALLOW_RUN_AS_ROOT=1 \
  OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1 "$mpiexec" -np 2 "$harvester" "$work/parallel.prm" > "$work/parallel.log"
/usr/bin/python3 "$here/compare_csv.py" "$work/serial/field_line.csv" "$work/parallel/field_line.csv" 1e-8
