#!/usr/bin/env bash
# Checkpoint and resume of a single coupled run (Config. 1 at 20^2, two
# cycles at 1.9 Hz): the run stopped after the checkpoint of step 80
# (<Checkpoint/Stop after step>, as a killed batch job) and run again must
# resume at step 80, remove its checkpoint at the end and give the EMF,
# flux-linkage and probe histories of the uninterrupted run to round-off
# (1e-8 of each column's largest value; measured 0: the checkpoint holds the
# field matrix's entries, not only the volume fractions it was updated to). On 2 ranks the
# same; and a 2-rank checkpoint refuses to resume on 1 rank. The flow
# solver's counters in summary.json (solves, iterations, ...) are those of the
# uninterrupted run, and so is the step log (steps.csv, <Time/Step log>).
# Variant 1r: 1 rank with <Time/Step rejection> = 0.04 (3 steps rejected,
# the first at step 193), stopped after step 200, while the bound on the
# steps after a rejection is in force: the resumed run must reject the same
# steps (that bound is checkpointed).
# Variant 1n: 1 rank with the Langevin law (M_sat = 3.5e4 A/m: 4-6 Picard
# iterations per field re-solve), stopped after step 80: the resumed run
# must continue from the checkpointed chi_1 of every tank cell (and of the
# AMG's build), with the same Picard iterations as the uninterrupted run.
# Variant 1a: 1 rank with adjoint-corrected fluxes (<Magnetics/Adjoint
# refresh interval> = 30, Correction tolerance 1e-2), stopped after step 80,
# between two refreshes: the resumed run must correct with the checkpointed
# adjoints and refresh them from there, as the uninterrupted run does, and
# count the adjoints' CG iterations of the whole run.
# Variant 1f: 1 rank with <Magnetics/Field update interval> = 7, stopped
# after step 40, five steps after the field's re-solve of step 35: the
# resumed run must keep the checkpointed field over step 41 (its Kelvin
# force with the new volume fractions), re-solve and sample the flux on
# step 42 and then on the steps the uninterrupted run does (a seventh of
# them, the window's start at step 132 and the end time among them).
# Variant 1g: 1r and 1f together, stopped after step 200: the retries of a
# rejected step that re-solved the field re-solve it too.
# Variant 1u: 1 rank with <Flow/ILU reuse steps> = 8, stopped after step 80:
# the ILU is refactorised before the steps 1, 9, 17, ... (and where it went
# stale), so the resumed run, which starts without it, must refactorise at
# step 81 as the uninterrupted run does, and the writing of checkpoints must
# not change the run; the ILU must be kept over steps (fewer builds than
# steps).
# Variant 1p: 1 rank with <Magnetics/Projection basis> = 4, stopped after
# step 80: the re-solves after the resume must start from the projection
# onto the checkpointed last four fields, and take fewer CG iterations per
# re-solve than variant 1's. (A resume that loses those fields, tried by
# removing their restore, was off by 6e-7 of the EMF at step 81 and 1.4e-5
# over its history at Correction tolerance 1e-3.)
# Variant 1c: 1 rank with <Magnetics/Preconditioner> = condensed exterior,
# stopped after step 80: the resumed run must rebuild the tank's
# factorisation from the checkpointed fractions of its last build and
# extend the tank's potential into the exterior as the uninterrupted run
# does (the checkpoint's field is extended first).
# Variant 1e: another end time. The run to the end of cycle 1 (<RMS cycles>
# = 0, 1) stopped after step 80 (t = 0.32 s) and resumed as the scene
# (cycles 1 to 2: its window starts after the checkpoint) must continue to
# the scene's end time; stopped again after step 160 (t = 0.63 s), a resume
# with the end of cycle 1 (before the checkpoint) is refused, naming the
# entry, exiting non-zero and keeping the checkpoint; resumed as the scene
# once more it must give the uninterrupted run's histories and counters.
# A run over cycles 0 to 2 stopped after step 160 (past cycle 1, on which it
# did not land) is refused as the scene (window from cycle 1), naming the
# entry and keeping its checkpoint.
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
checkpoint() { # the step to stop after
  printf 'subsection Checkpoint\n  set Interval = 40\n  set Stop after step = %s\nend\n' "$1"
}
fail=0
check() { # description, command...
  local what=$1; shift
  if "$@" > check.log 2>&1; then echo "ok   $what"; else echo "FAIL $what"; cat check.log; fail=1; fi
}
rejection="subsection Time
  set Step rejection = 0.04
end"
langevin="subsection Magnetics
  set Magnetization law        = langevin
  set Saturation magnetization = 3.5e4
end"
adjoints="subsection Magnetics
  set Adjoint refresh interval = 30
  set Correction tolerance     = 1e-2
end"
interval="subsection Magnetics
  set Field update interval = 7
end"
reuse="subsection Flow
  set ILU reuse steps = 8
end"
projection="subsection Magnetics
  set Projection basis = 4
end"
condensed="subsection Magnetics
  set Preconditioner = condensed exterior
end"
for variant in 1 2 1r 1n 1a 1f 1g 1u 1p 1c; do
  ranks=${variant%%[a-z]*}
  extra=""
  stop=80
  case $variant in
    *r) extra=$rejection; stop=200 ;;
    *n) extra=$langevin ;;
    *a) extra=$adjoints ;;
    *f) extra=$interval; stop=40 ;;
    *u) extra=$reuse ;;
    *p) extra=$projection ;;
    *c) extra=$condensed ;;
    *g) extra="$rejection
$interval"; stop=200 ;;
  esac
  run=()
  [ "$ranks" -gt 1 ] && run=($mpiexec --allow-run-as-root --oversubscribe -np $ranks)
  scene full_$variant "$extra"
  scene part_$variant "$(checkpoint $stop)
$extra"
  "${run[@]}" "$harvester" full_$variant.prm > full_$variant.log 2>&1 || { echo "FAIL uninterrupted run"; cat full_$variant.log; exit 1; }
  "${run[@]}" "$harvester" part_$variant.prm > stop_$variant.log 2>&1
  check "$variant: stops after the checkpoint of step $stop" grep -q "Stopped after the checkpoint of step $stop" stop_$variant.log
  check "$variant: the stopped run wrote its checkpoint and no summary" \
    bash -c "[ -f part_$variant/checkpoint/state.bin ] && [ ! -e part_$variant/summary.json ]"
  if [ "$variant" = 2 ]; then
    "$harvester" part_$variant.prm > wrong_ranks.log 2>&1
    check "a 2-rank checkpoint is refused on 1 rank" grep -q "written by 2 MPI rank(s)" wrong_ranks.log
    check "the refusal prints the error alone (no TimerOutput warning)" \
      bash -c "! grep -q 'TimerOutput objects' wrong_ranks.log"
  fi
  "${run[@]}" "$harvester" part_$variant.prm > resume_$variant.log 2>&1
  check "$variant: resumes at step $stop" grep -q "Resumed from the checkpoint of step $stop" resume_$variant.log
  check "$variant: the finished run removed its checkpoint" bash -c "[ ! -e part_$variant/checkpoint ] && [ -f part_$variant/summary.json ]"
  for f in emf flux_linkage probes steps; do
    check "$variant: $f.csv equals the uninterrupted run's" \
      /usr/bin/python3 "$compare" full_$variant/$f.csv part_$variant/$f.csv 1e-8
  done
  check "$variant: the resumed run counts the wall time before its resume" \
    /usr/bin/python3 -c "import json, sys
part = json.load(open('part_$variant/summary.json'))
sys.exit(not part.get('wall_time_before_resume_s', 0) > 0)"
  check "$variant: the flow solver's counters continue over the resume" \
    /usr/bin/python3 -c "import json, sys
full, part = (json.load(open(d + '/summary.json'))['flow'] for d in ('full_$variant', 'part_$variant'))
keys = ('solves', 'factorizations', 'krylov_iterations', 'direct_fallbacks', 'preconditioner_builds', 'rejected_steps', 'steps')
print([(k, full[k], part[k]) for k in keys])
sys.exit(any(full[k] != part[k] for k in keys))"
  if [ "$variant" = 1n ]; then
    check "1n: the Picard iterations continue over the resume" /usr/bin/python3 -c "import json, sys
full, part = (json.load(open(d + '/summary.json'))['emf'] for d in ('full_1n', 'part_1n'))
keys = ('field_resolves', 'field_solves', 'picard_iterations_max')
print([(k, full[k], part[k]) for k in keys])
sys.exit(full['picard_iterations_max'] < 2 or any(full[k] != part[k] for k in keys))"
  fi
  if [ "$variant" = 1a ]; then
    check "1a: the adjoints' CG iterations continue over the resume" /usr/bin/python3 -c "import json, sys
full, part = (json.load(open(d + '/summary.json'))['emf']['field_adjoint_cg_iterations'] for d in ('full_1a', 'part_1a'))
print(full, part)
sys.exit(full == 0 or full != part)"
  fi
  if [ "$variant" = 1p ]; then
    check "1p: the projected start takes fewer field CG iterations per re-solve than variant 1's" \
      /usr/bin/python3 -c "import json, sys
cg = [json.load(open(d + '/summary.json'))['emf']['field_cg_iterations_per_solve'] for d in ('full_1', 'full_1p')]
print(cg); sys.exit(0 if cg[1] < cg[0] else 1)"
  fi
  if [ "$variant" = 1u ]; then
    check "1u: the ILU is kept over steps" /usr/bin/python3 -c "import json, sys
flow = json.load(open('full_1u/summary.json'))['flow']
print(flow['preconditioner_builds'], flow['steps'])
sys.exit(not 0 < flow['preconditioner_builds'] < flow['steps'])"
  fi
  if [ "$variant" = 1f ] || [ "$variant" = 1g ]; then
    check "$variant: the field is re-solved on a seventh of the steps, resumed or not" \
      /usr/bin/python3 -c "import re, sys
counts = [re.search(r'Field re-solves: (\d+) of (\d+) steps', open(f).read()).groups() for f in ('full_$variant.log', 'resume_$variant.log')]
print(counts)
updates, steps = map(int, counts[0])
sys.exit(counts[0] != counts[1] or not steps // 7 <= updates <= steps // 7 + 12)"
  fi
  if [ "$variant" = 1g ]; then
    check "1g: the run rejects steps" /usr/bin/python3 -c "import json, sys
sys.exit(json.load(open('full_1g/summary.json'))['flow']['rejected_steps'] == 0)"
  fi
  if [ "$variant" = 1r ]; then
    check "1r: the run rejects steps" /usr/bin/python3 -c "import json, sys
sys.exit(json.load(open('full_1r/summary.json'))['flow']['rejected_steps'] == 0)"
  fi
done
refused() { # run name, what, message pattern: exits non-zero, keeps the checkpoint
  "$harvester" $1.prm > $1_refused.log 2>&1
  local status=$?
  check "1e: $2 is refused, the checkpoint kept" \
    bash -c "[ $status -ne 0 ] && grep -q '$3' $1_refused.log && [ -f $1/checkpoint/state.bin ]"
  check "1e: $2 prints the error alone (no TimerOutput warning)" \
    bash -c "! grep -q 'TimerOutput objects' $1_refused.log"
}
cycle1="subsection Excitation
  set RMS cycles = 0, 1
end"
scene ext "$(checkpoint 80)
$cycle1"
"$harvester" ext.prm > ext_stop1.log 2>&1
check "1e: the run to cycle 1 stops after step 80" grep -q "Stopped after the checkpoint of step 80" ext_stop1.log
scene ext "$(checkpoint 160)"
"$harvester" ext.prm > ext_stop2.log 2>&1
check "1e: resumed and continued to the scene's end time" \
  grep -q "Resumed from the checkpoint of step 80, t = .* s, continued to the end time 1.0526316 s (the run that wrote it ended at 0.52631579 s)" ext_stop2.log
check "1e: stops after step 160" grep -q "Stopped after the checkpoint of step 160" ext_stop2.log
scene ext "$cycle1"
refused ext "a resume past the end time" \
  'not before this scene.s end time 0.5263157[0-9]* s (<Excitation/RMS cycles>)'
scene ext ""
"$harvester" ext.prm > ext_resume.log 2>&1
check "1e: resumes at step 160" grep -q "Resumed from the checkpoint of step 160, t = [0-9.]* s$" ext_resume.log
for f in emf flux_linkage probes steps; do
  check "1e: $f.csv equals the uninterrupted run's" \
    /usr/bin/python3 "$compare" full_1/$f.csv ext/$f.csv 1e-8
done
check "1e: the flow solver's counters are the uninterrupted run's" \
  /usr/bin/python3 -c "import json, sys
full, part = (json.load(open(d + '/summary.json'))['flow'] for d in ('full_1', 'ext'))
sys.exit(any(full[k] != part[k] for k in ('solves', 'krylov_iterations', 'steps')))"
scene start "$(checkpoint 160)
subsection Excitation
  set RMS cycles = 0, 2
end"
"$harvester" start.prm > start_stop.log 2>&1
check "1e: the run over cycles 0-2 stops after step 160" grep -q "Stopped after the checkpoint of step 160" start_stop.log
scene start ""
refused start "a window start before the checkpoint, not landed on," \
  'past this scene.s EMF RMS window start 0.5263157[0-9]* s (<Excitation/RMS cycles>), on which'
[ $fail -eq 0 ] && echo "checkpoint resume: ok"
exit $fail
