#!/usr/bin/env bash
# Every tests/inputs/bad_*.prm must stop the harvester before any work:
# exit status non-zero, a message on stderr naming an entry or file, and no
# output directory written.
set -u
harvester=$1
inputs=$2
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
cd "$work" || exit 1
failed=0
for prm in "$inputs"/bad_*.prm; do
  name=$(basename "$prm" .prm)
  "$harvester" "$prm" > stdout.txt 2> stderr.txt
  status=$?
  if [ "$status" -eq 0 ]; then
    echo "FAIL $name: exit status 0"; failed=1
  elif ! grep -q "error in the input" stderr.txt; then
    echo "FAIL $name: no input-error message on stderr:"; cat stderr.txt; failed=1
  elif [ -e results ]; then
    echo "FAIL $name: wrote results/ before stopping"; failed=1
  else
    echo "ok   $name: $(head -c 160 stderr.txt | tr '\n' ' ')"
  fi
  rm -rf results
done
exit $failed
