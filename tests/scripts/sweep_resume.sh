#!/usr/bin/env bash
# A killed sweep resumes without recomputing: run a two-point sweep, remove
# one point's point.csv (as if the run had been killed before it finished)
# and run the same command again. The rerun must report one point done and
# one to run, recompute only that one (the other's log.txt is untouched) and
# write the same sweep.csv; the finished point's point.csv, cut to the six
# columns of the files written before 2026-12-23, still counts as done and
# has no resampled RMS (NaN). Then a run that stops that point after its
# checkpoint must leave the sweep's files alone.
set -eu
harvester=$1
prm=$2
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
cat > "$work/sweep.prm" <<PRM
include $prm
subsection Output
  set Output directory = $work/out
  set Write graphics = false
end
PRM
cd "$work"
"$harvester" sweep.prm > first.log
cp out/sweep.csv first_sweep.csv
points=(out/f*)
kept=${points[0]}
removed=${points[1]}
stamp=$(stat -c %Y.%s "$kept/log.txt")
sleep 1
rm "$removed/point.csv"
cut -d, -f1-6 "$kept/point.csv" > old_point.csv
mv old_point.csv "$kept/point.csv"
"$harvester" sweep.prm > second.log
fail=0
grep -q "1 already done, 1 to run" second.log || { echo "FAIL: the rerun did not skip the finished point"; cat second.log; fail=1; }
[ "$(stat -c %Y.%s "$kept/log.txt")" = "$stamp" ] || { echo "FAIL: the finished point was recomputed"; fail=1; }
# Wall times (column 6) differ; the others must be identical, but for the
# resampled RMS (7, 8) of the point read from its six-column point.csv.
cut -d, -f1-5 first_sweep.csv > a.csv
cut -d, -f1-5 out/sweep.csv > b.csv
cmp -s a.csv b.csv || { echo "FAIL: sweep.csv differs after resuming"; diff a.csv b.csv; fail=1; }
first_kept=$(sed -n 3p first_sweep.csv | cut -d, -f7-)
first_removed=$(sed -n 4p first_sweep.csv | cut -d, -f7-)
[ -n "$first_kept" ] && [ -n "$first_removed" ] && ! grep -qi nan <<< "$first_kept$first_removed" || { echo "FAIL: the first sweep has no resampled RMS"; cat first_sweep.csv; fail=1; }
[ "$(sed -n 4p out/sweep.csv | cut -d, -f7-)" = "$first_removed" ] || { echo "FAIL: the recomputed point's resampled RMS differs"; cat out/sweep.csv; fail=1; }
[ "$(sed -n 3p out/sweep.csv | cut -d, -f7- | tr A-Z a-z | tr -d -)" = "nan,nan" ] || { echo "FAIL: the six-column point.csv was not read as done with a NaN resampled RMS"; cat out/sweep.csv; fail=1; }
# A point stopped after its checkpoint is no result: the sweep's files
# must stay as the finished sweep wrote them (no NaN row).
rm "$removed/point.csv"
stamp=$(stat -c %Y.%s out/sweep.csv)
sleep 1
cat > stop.prm <<PRM
include sweep.prm
subsection Checkpoint
  set Interval        = 10
  set Stop after step = 10
end
PRM
"$harvester" stop.prm > third.log
grep -q "1 point(s) stopped after their checkpoint" third.log || { echo "FAIL: the stopped point was not reported"; cat third.log; fail=1; }
[ -f "$removed/checkpoint/state.bin" ] && [ ! -e "$removed/point.csv" ] || { echo "FAIL: the stopped point did not stop at its checkpoint"; fail=1; }
[ "$(stat -c %Y.%s out/sweep.csv)" = "$stamp" ] || { echo "FAIL: a sweep with a stopped point rewrote sweep.csv"; cat out/sweep.csv; fail=1; }
[ $fail -eq 0 ] && echo "sweep resume: ok"
exit $fail
