#!/usr/bin/env bash
# Copy the resumable record of a design study or sweep from its scratch
# output folder into benchmarks/results/ (doc/design_study.md, "Runs, ranks
# and resuming"):
#
#   benchmarks/harvester/keep_study_record.sh SCRATCH RECORD [LOG]
#
# SCRATCH: the run's <Output/Output directory>; RECORD: the folder under
# benchmarks/results/ to create or update; LOG: the run's screen output,
# copied to RECORD/log.txt, or appended under a dated line when that exists
# (pass LOG once per run: a second copy appends it again). Copies every
# point.csv (f<frequency>/point.csv and
# v<value>/f<frequency>/point.csv), the values' value.csv and curve.csv and
# the study's or sweep's study.csv, study.png, sweep.csv, sweep.png and
# summary.json where they exist; nothing else of the point folders. Points
# already in RECORD are overwritten by the scratch copy (the same point).
# The record's README.txt is left to the caller.
set -eu
if [ $# -lt 2 ] || [ ! -d "$1" ]; then
  echo "usage: $0 SCRATCH RECORD [LOG] (SCRATCH must be a folder)" >&2
  exit 1
fi
scratch=$1
record=$2
log=${3:-}
mkdir -p "$record"
n=0
while IFS= read -r -d '' file; do
  relative=${file#"$scratch"/}
  mkdir -p "$record/$(dirname "$relative")"
  cp "$file" "$record/$relative"
  case "$relative" in */point.csv) n=$((n + 1)) ;; esac
done < <(find "$scratch" \( -name point.csv -o -name value.csv -o \
  -name curve.csv -o -path "$scratch/study.csv" -o -path "$scratch/study.png" \
  -o -path "$scratch/sweep.csv" -o -path "$scratch/sweep.png" \
  -o -path "$scratch/summary.json" \) -print0)
if [ -n "$log" ]; then
  if [ -f "$record/log.txt" ]; then
    { echo "# --- continued: $(date -u '+%Y-%m-%d %H:%M') UTC ---"; cat "$log"; } >> "$record/log.txt"
  else
    cp "$log" "$record/log.txt"
  fi
fi
echo "$n point(s) copied to $record; $(find "$record" -name point.csv | wc -l) in the record"
