#!/usr/bin/env bash
# Restart pieces of a particle run (Checkpoint/Interval in MD steps): LAMMPS'
# restart file and the samples so far in <Output directory>/checkpoint/.
# - Ideal dipoles in shear (N = 216, 2000 + 20000 steps, a restart every 4000):
#   the run stopped after the restart of step 12000 (<Checkpoint/Stop after
#   step>, as a killed batch job) and run again resumes there, removes its
#   checkpoint and writes magnetization.csv, clusters.csv,
#   velocity_profile.csv and the final snapshot (positions, dipoles and
#   velocities to 17 digits) equal to the uninterrupted run's with the same
#   interval (every restart begins a segment from the restart file with its
#   own seeds, so the resumed run repeats it exactly).
# - The same without shear (orthogonal box: atoms that left the box since
#   the last reneighbouring are remapped by read_restart).
# - The same with the dipolar sums (ewald/disp, lambda = 1.32, sheared
#   triclinic box with flips): the long-range solver and fix deform continue
#   exactly.
# - The same on 2 ranks (stopped and resumed on 2).
# - A 1-rank restart resumed on 2 ranks: the same process on another path;
#   M_x, M_y, the spin and the streaming profile stay within 3 standard
#   errors of the linear response and of gamma.
# - A checkpoint of another run (an entry changed) is refused, exit 1; with
#   <Checkpoint/Resume> = false the run starts afresh.
# - A ladder stopped after its points' restarts writes no tables and
#   finishes them when run again.
set -u
harvester=$1
prm=$2
mpiexec=$3
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
cd "$work" || exit 1
scene() { # name, extra lines
  cat > "$1.prm" <<PRM
include $prm
subsection Particles
  set Number of particles = 216
  set Equilibration steps = 2000
  set Sampling steps      = 20000
  set Cluster interval    = 2000
end
subsection Output
  set Output directory = $work/$1
  set Write graphics   = true
end
$2
PRM
}
every="subsection Checkpoint
  set Interval = 4000
end"
stop="subsection Checkpoint
  set Interval = 4000
  set Stop after step = 12000
end"
dipolar="subsection Particles
  set Dipolar coupling    = 1.32
  set Dipolar solver      = ewald/disp
  set Real-space cutoff   = 5
  set Equilibration steps = 500
  set Sampling steps      = 1500
  set Cluster interval    = 500
end
subsection Checkpoint
  set Interval = 500"
fail=0
check() { # description, command...
  local what=$1; shift
  if "$@" > check.log 2>&1; then echo "ok   $what"; else echo "FAIL $what"; cat check.log; fail=1; fi
}
same_files() { # dir1 dir2
  for f in magnetization.csv clusters.csv velocity_profile.csv particles-0001.vtp; do
    cmp "$1/$f" "$2/$f" || return 1
  done
}
mpirun2=($mpiexec --allow-run-as-root --oversubscribe -np 2)

# Ideal dipoles on one rank.
scene full "$every"
scene part "$stop"
"$harvester" full.prm > full.log 2>&1 || { echo "FAIL uninterrupted run"; cat full.log; exit 1; }
"$harvester" part.prm > stop.log 2>&1
check "stops after the restart of step 12000" grep -q "Stopped after the restart of step 12000" stop.log
check "the stopped run left its checkpoint and no results" \
  bash -c "[ -f part/checkpoint/state.bin ] && [ ! -e part/summary.json ] && [ ! -e part/magnetization.csv ]"
"$harvester" part.prm > resume.log 2>&1
check "resumes at step 12000 with its 1000 samples" grep -q "Resumed from the restart of step 12000 (t\* = 24.000, 1000 samples)" resume.log
check "the finished run removed its checkpoint" bash -c "[ ! -e part/checkpoint ] && [ -f part/summary.json ]"
check "the resumed run's samples equal the uninterrupted run's" same_files full part

# Without shear.
unsheared="subsection Particles
  set Shear rate = 0
end"
scene ufull "$unsheared
$every"
scene upart "$unsheared
$stop"
"$harvester" ufull.prm > ufull.log 2>&1 || { echo "FAIL uninterrupted unsheared run"; cat ufull.log; exit 1; }
"$harvester" upart.prm > ustop.log 2>&1
"$harvester" upart.prm > uresume.log 2>&1
check "unsheared: resumes at step 12000" grep -q "Resumed from the restart of step 12000" uresume.log
check "unsheared: the resumed run's samples and state equal the uninterrupted run's" same_files ufull upart

# The dipolar sums in the sheared box.
scene dfull "$dipolar
end"
scene dpart "$dipolar
  set Stop after step = 1000
end"
"$harvester" dfull.prm > dfull.log 2>&1 || { echo "FAIL uninterrupted dipolar run"; cat dfull.log; exit 1; }
"$harvester" dpart.prm > dstop.log 2>&1
"$harvester" dpart.prm > dresume.log 2>&1
check "dipolar: resumes at step 1000" grep -q "Resumed from the restart of step 1000" dresume.log
check "dipolar: the resumed run's samples equal the uninterrupted run's" same_files dfull dpart

# Two ranks, stopped and resumed on two.
scene full2 "$every"
scene part2 "$stop"
"${mpirun2[@]}" "$harvester" full2.prm > full2.log 2>&1 || { echo "FAIL uninterrupted 2-rank run"; cat full2.log; exit 1; }
"${mpirun2[@]}" "$harvester" part2.prm > stop2.log 2>&1
"${mpirun2[@]}" "$harvester" part2.prm > resume2.log 2>&1
check "2 ranks: resumes at step 12000" grep -q "Resumed from the restart of step 12000" resume2.log
check "2 ranks: the resumed run's samples and state equal the uninterrupted run's" same_files full2 part2

# One rank's restart resumed on two.
scene wide "$stop"
"$harvester" wide.prm > wide_stop.log 2>&1
"${mpirun2[@]}" "$harvester" wide.prm > wide.log 2>&1
check "a 1-rank restart resumes on 2 ranks" grep -q "Resumed from the restart of step 12000" wide.log
check "2 ranks after the resume: 2000 samples" bash -c "[ \$(grep -c '^[0-9]' wide/magnetization.csv) -eq 2000 ]"
check "2 ranks after the resume: M_x, M_y, spin and profile within 3 standard errors" \
  bash -c "[ \$(grep -c 'within 3 standard errors' wide.log) -eq 4 ] && ! grep -q 'NOT within' wide.log"

# Another run's checkpoint; starting afresh.
scene other "$stop"
"$harvester" other.prm > other_stop.log 2>&1
cat >> other.prm <<PRM
subsection Particles
  set Langevin parameter = 0.3
end
PRM
"$harvester" other.prm > other.log 2>&1
status=$?
check "a checkpoint of another run is refused (exit 1)" \
  bash -c "[ $status -eq 1 ] && grep -q 'belongs to another particle run: <Particles/Langevin parameter> was 0.25 there and is 0.3 here' other.log && [ ! -e other/summary.json ]"
scene fresh "$stop"
"$harvester" fresh.prm > fresh_stop.log 2>&1
cat > fresh2.prm <<PRM
include fresh.prm
subsection Checkpoint
  set Stop after step = 0
  set Resume = false
end
PRM
"$harvester" fresh2.prm > fresh.log 2>&1
check "Resume = false starts afresh and ends as the uninterrupted run" \
  bash -c "! grep -q Resumed fresh.log && [ ! -e fresh/checkpoint ]"
check "Resume = false: the samples of the uninterrupted run" same_files full fresh

# A ladder stopped after its points' restarts.
scene ladder "$stop
subsection Particles
  set Ladder entry  = Langevin parameter
  set Ladder values = 0.25, 0.5
end"
"$harvester" ladder.prm > ladder_stop.log 2>&1
check "a stopped ladder reports its 2 stopped points and writes no table" \
  bash -c "grep -q '^2 point(s) stopped' ladder_stop.log && [ ! -e ladder/ladder.csv ]"
"$harvester" ladder.prm > ladder.log 2>&1
check "run again, the ladder finishes both points from their restarts" \
  bash -c "[ -f ladder/ladder.csv ] && [ \$(grep -c 'Resumed from the restart of step 12000' ladder/langevin_parameter_*/log.txt | grep -c ':1') -eq 2 ]"
check "the ladder's alpha = 0.25 point equals the single uninterrupted run" \
  same_files full ladder/langevin_parameter_0.25
[ $fail -eq 0 ] && echo "particle restart: ok"
exit $fail
