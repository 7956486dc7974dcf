#!/usr/bin/env bash
# The first sloshing mode of the harvester tank (prm/free_oscillation.prm,
# slip walls) at 20^2 over 2 s, its frequency and decay rate fitted by
# benchmarks/sloshing/frequency.py to the antisymmetric wall elevation:
# - the frequency within 1 % of Eq. (3.1), 1.839 Hz (measured 1.8245 Hz,
#   -0.79 %; 1.8341 Hz at 40^2);
# - with the extrapolated advection velocity the wave does not grow (decay
#   rate > -0.01 1/s; measured +0.005 1/s, the bulk viscous decay 2 nu k^2
#   of EFH3 is 0.010 1/s);
# - with <Flow/Interface velocity> = last it grows at about dt omega^2 / 4 =
#   0.067 1/s (measured 0.061 1/s): the check that catches a first-order
#   kinematic update.
set -u
harvester=$1
prm=$2
frequency=$3
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
cd "$work" || exit 1
fail=0
for velocity in extrapolated last; do
  cat > $velocity.prm <<PRM
include $prm
subsection Mesh
  set Tank cells = 20, 20
end
subsection Time
  set End time = 2
end
subsection Flow
  set Interface velocity = $velocity
end
subsection Output
  set Output directory = $work/$velocity
  set Print timing     = false
end
PRM
  if ! "$harvester" $velocity.prm > $velocity.log 2>&1; then
    echo "FAIL the $velocity run"; cat $velocity.log; exit 1
  fi
  /usr/bin/python3 "$frequency" $velocity/probes.csv > $velocity.fit || { cat $velocity.fit; exit 1; }
  read -r f decay <<< "$(sed 's/.*frequency = \([^ ]*\) Hz, decay rate = \([^ ]*\) .*/\1 \2/' $velocity.fit)"
  echo "$velocity: frequency $f Hz, decay rate $decay 1/s"
  if [ $velocity = extrapolated ]; then
    verdict=$(/usr/bin/python3 -c "print(abs($f / 1.839 - 1) < 0.01 and $decay > -0.01)")
  else
    verdict=$(/usr/bin/python3 -c "print($decay < -0.03)")
  fi
  if [ "$verdict" = True ]; then echo "ok   $velocity"; else echo "FAIL $velocity"; fail=1; fi
done
exit $fail
