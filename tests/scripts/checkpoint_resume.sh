#!/usr/bin/env bash
# Checkpoint and resume of a single coupled run (Config. 1 at 20^2, two
# cycles at 1.9 Hz): the run stopped after the checkpoint of step 80
# (<Checkpoint/Stop after step>, as a killed batch job) and run again must
# resume at step 80, remove its checkpoint at the end and give the EMF,
# flux-linkage and probe histories of the uninterrupted run to round-off
# (1e-8 of each column's largest value; measured 1e-10: the restored field
# matrix is assembled in one update instead of step by step). On 2 ranks the
# same; and a 2-rank checkpoint refuses to resume on 1 rank. The flow
# solver's counters in summary.json (solves, iterations, ...) are those of the
# uninterrupted run, and so is the step log (steps.csv, <Time/Step log>).
set -u
harvester=$1
prm=$2
mpiexec=$3
compare=$(dirname "$0")/compare_csv.py
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
cd "$work" || exit 1
scene() { # name, extra lines
  cat > "$1.prm" <<PRM
include $prm
subsection Output
  set Output directory = $work/$1
  set Write graphics = false
end
subsection Time
  set Step log = true
end
$2
PRM
}
checkpoint="subsection Checkpoint
  set Interval = 40
  set Stop after step = 80
end"
fail=0
check() { # description, command...
  local what=$1; shift
  if "$@" > check.log 2>&1; then echo "ok   $what"; else echo "FAIL $what"; cat check.log; fail=1; fi
}
for ranks in 1 2; do
  run=()
  [ "$ranks" -gt 1 ] && run=($mpiexec --allow-run-as-root --oversubscribe -np $ranks)
  scene full_$ranks ""
  scene part_$ranks "$checkpoint"
  "${run[@]}" "$harvester" full_$ranks.prm > full_$ranks.log 2>&1 || { echo "FAIL uninterrupted run"; cat full_$ranks.log; exit 1; }
  "${run[@]}" "$harvester" part_$ranks.prm > stop_$ranks.log 2>&1
  check "$ranks rank(s): stops after the checkpoint of step 80" grep -q "Stopped after the checkpoint of step 80" stop_$ranks.log
  check "$ranks rank(s): the stopped run wrote its checkpoint and no summary" \
    bash -c "[ -f part_$ranks/checkpoint/state.bin ] && [ ! -e part_$ranks/summary.json ]"
  if [ "$ranks" -eq 2 ]; then
    "$harvester" part_$ranks.prm > wrong_ranks.log 2>&1
    check "a 2-rank checkpoint is refused on 1 rank" grep -q "written by 2 MPI rank(s)" wrong_ranks.log
  fi
  "${run[@]}" "$harvester" part_$ranks.prm > resume_$ranks.log 2>&1
  check "$ranks rank(s): resumes at step 80" grep -q "Resumed from the checkpoint of step 80" resume_$ranks.log
  check "$ranks rank(s): the finished run removed its checkpoint" bash -c "[ ! -e part_$ranks/checkpoint ] && [ -f part_$ranks/summary.json ]"
  for f in emf flux_linkage probes steps; do
    check "$ranks rank(s): $f.csv equals the uninterrupted run's" \
      /usr/bin/python3 "$compare" full_$ranks/$f.csv part_$ranks/$f.csv 1e-8
  done
  check "$ranks rank(s): the flow solver's counters continue over the resume" \
    /usr/bin/python3 -c "import json, sys
full, part = (json.load(open(d + '/summary.json'))['flow'] for d in ('full_$ranks', 'part_$ranks'))
keys = ('solves', 'factorizations', 'krylov_iterations', 'direct_fallbacks', 'preconditioner_builds')
print([(k, full[k], part[k]) for k in keys])
sys.exit(any(full[k] != part[k] for k in keys))"
done
[ $fail -eq 0 ] && echo "checkpoint resume: ok"
exit $fail
