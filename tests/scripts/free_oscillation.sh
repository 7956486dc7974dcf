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
#   kinematic update;
# - with no-slip walls and <Mesh/Wall refinement> = 1 (1.5 s) a clean damped
#   cosine: decay rate in [0.05, 0.2] 1/s (measured 0.094 1/s; EFH3's
#   Stokes layer on the side walls and the floor gives 0.061 1/s, the bulk
#   0.010 1/s) and less than 1 % of the amplitude left by the fit
#   (measured 0.5 %). With the VOF's fluxes from the vertex means alone the
#   wave grew (-0.11 1/s, 6 % left); unrefined, 1.9 % is left.
set -u
harvester=$1
prm=$2
frequency=$3
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
cd "$work" || exit 1
fail=0
for velocity in extrapolated last wall; do
  if [ $velocity = wall ]; then
    extra='subsection Mesh\n  set Wall refinement = 1\nend\nsubsection Flow\n  set Boundary conditions = no-slip\nend\nsubsection Time\n  set End time = 1.5\nend'
  else
    extra="subsection Flow\n  set Interface velocity = $velocity\nend"
  fi
  cat > $velocity.prm <<PRM
include $prm
subsection Mesh
  set Tank cells = 20, 20
end
subsection Time
  set End time = 2
end
$(printf '%b' "$extra")
subsection Output
  set Output directory = $work/$velocity
  set Print timing     = false
end
PRM
  if ! "$harvester" $velocity.prm > $velocity.log 2>&1; then
    echo "FAIL the $velocity run"; cat $velocity.log; exit 1
  fi
  /usr/bin/python3 "$frequency" $velocity/probes.csv > $velocity.fit || { cat $velocity.fit; exit 1; }
  read -r f decay residual <<< "$(sed 's/.*frequency = \([^ ]*\) Hz, decay rate = \([^ ]*\) 1\/s, fit residual = \([^ ]*\) .*/\1 \2 \3/' $velocity.fit)"
  echo "$velocity: frequency $f Hz, decay rate $decay 1/s, fit residual $residual"
  if [ $velocity = extrapolated ]; then
    verdict=$(/usr/bin/python3 -c "print(abs($f / 1.839 - 1) < 0.01 and $decay > -0.01)")
  elif [ $velocity = wall ]; then
    verdict=$(/usr/bin/python3 -c "print(0.05 < $decay < 0.2 and $residual < 0.01)")
  else
    verdict=$(/usr/bin/python3 -c "print($decay < -0.03)")
  fi
  if [ "$verdict" = True ]; then echo "ok   $velocity"; else echo "FAIL $velocity"; fail=1; fi
done
exit $fail
