#!/usr/bin/env bash
# polydem-run over MPI ranks (label mpi): data/scenes/quick.toml on one
# process, then under mpirun on 2 and 3 ranks, must give the
# same files byte for byte (every series, state file, P(c), G/Q, field,
# VTK file and the trajectory, trajectory.gsd; the summary differs only in its wall-time line, the ranks'
# note and its provenance line, which names the ranks), by brute force and by activity-aware stepping. Then the doors: a
# bad scene, a gas that cannot be placed (found by rank 0 alone: the others
# build parts) and a --resume with nothing to resume are refused under mpirun
# with a non-zero exit, the message once and nothing written.
# (A guard that stops one rank stops all: tests/parallel/test_domain.cpp.)
# Last, checkpoints: a run on 3 ranks (activity-aware) whose one rank is
# killed (SIGKILL) ends, and resumed on 2 ranks it writes the files of the
# uninterrupted run of one process; one killed on 2 ranks (brute force)
# resumes on one process alike.
# usage: ranks_run.sh POLYDEM_RUN MPIEXEC SCENE WORK_DIR
set -euo pipefail
run=$1 mpiexec=$2 scene=$3 work=$4
rm -rf "$work"
mkdir -p "$work"
fail() { echo "FAIL: $*"; exit 1; }
# The scene with a trajectory (trajectory.gsd, compared like the rest),
# cut to 1 s (the comparisons) and 2 s (the kills, which need two
# checkpoints before the end): every step of a run over ranks waits for
# the others a few times, and on a loaded machine each wait costs about
# half a millisecond (docs/PARALLEL.md), so the test runs few steps.
{ cat "$3"; printf '\n[trajectory]\nframes = 20\nsampling = "linear"\ndouble_precision = true\n'; } > "$work/full.toml"
cut() { sed -e "s/^end_time = .*/end_time = $1/" -e "s/^times = .*/times = [0.0, $1]/" "$work/full.toml"; }
cut 1.0 > "$work/scene.toml"
cut 2.0 > "$work/long.toml"
grep -q "^end_time = 1.0" "$work/scene.toml" && grep -q "^times = \[0.0, 1.0\]" "$work/scene.toml" || fail "the scene was not cut to 1 s"
scene=$work/scene.toml
mpi() { "$mpiexec" --oversubscribe --allow-run-as-root -np "$@"; }
# Both steppers: brute force, and activity-aware stepping (its sleepers and
# wake-ups decided by each particle's owner and carried by the ghosts).
for stepping in brute_force activity; do
  "$run" "$scene" --out "$work/one_$stepping" --stepping "$stepping" --quiet > /dev/null
  for k in 2 3; do
    d="$work/r${k}_$stepping"
    mpi "$k" "$run" "$scene" --out "$d" --stepping "$stepping" --quiet > "$d.stdout"
    n=0
    for f in "$work/one_$stepping"/*.csv "$work/one_$stepping"/*.vtp "$work/one_$stepping"/*.pvd "$work/one_$stepping"/*.gsd; do
      cmp -s "$f" "$d/$(basename "$f")" || fail "$(basename "$f") differs on $k ranks ($stepping)"
      n=$((n + 1))
    done
    [ "$n" -ge 10 ] || fail "only $n files compared"
    grep -q "on each of $k MPI ranks" "$d/summary.txt" || fail "the summary does not name the $k ranks"
    grep -q "^started .* x $k rank(s), $stepping$" "$d/provenance.txt" || fail "provenance.txt does not name the $k ranks: $(cat "$d/provenance.txt")"
    diff <(grep -v "wall time\|no checkpoints\|^  started .* by polydem " "$work/one_$stepping/summary.txt") \
         <(grep -v "wall time\|no checkpoints\|^  started .* by polydem " "$d/summary.txt") || fail "the summaries differ on $k ranks ($stepping)"
    echo "$k ranks, $stepping: $n files identical to one process's"
  done
done
# From a state file in which pairs touch (the one-process run's end): the
# start's contacts count as on one process (the first row of energy.csv).
sed -e "s|^\[gas\]|[gas]\nstart = \"$work/one_brute_force/state_t0001.000.csv\"|" \
    -e '/^n = /d' -e '/^area_fraction = /d' -e '/^seed = /d' -e '/^velocity_sigma/d' -e '/^spin_sigma/d' \
    "$scene" > "$work/from_state.toml"
"$run" "$work/from_state.toml" --out "$work/one_from_state" --quiet > /dev/null
[ "$(awk -F, 'NR == 2 {print $7}' "$work/one_from_state/energy.csv")" -gt 0 ] || fail "no pair touches at the start file's time"
mpi 2 "$run" "$work/from_state.toml" --out "$work/r2_from_state" --quiet > /dev/null
for f in "$work/one_from_state"/*.csv; do
  cmp -s "$f" "$work/r2_from_state/$(basename "$f")" || fail "$(basename "$f") from a state file differs on 2 ranks"
done
echo "2 ranks from a state file with touching pairs: files identical to one process's"
# Refused before any rank starts: nothing written, exit 2, the message once.
# refused NAME RANKS WORDS: the scene $work/NAME.toml on RANKS ranks.
refused() {
  local name=$1 k=$2 words=$3 code
  set +e
  mpi "$k" "$run" "$work/$name.toml" --out "$work/$name" --quiet > "$work/$name.out" 2>&1
  code=$?
  set -e
  [ "$code" -eq 2 ] || fail "$name.toml over $k ranks was not refused with exit 2 (exit $code)"
  [ ! -e "$work/$name" ] || fail "the refused run of $name.toml left its folder"
  [ "$(grep -c "$words" "$work/$name.out")" -eq 1 ] || fail "the refusal of $name.toml is not said exactly once"
}
sed -e 's/^dt = .*/dt = -1.0/' "$scene" > "$work/bad.toml"
refused bad 2 'integration.dt'
# A gas that cannot be placed: rank 0 alone places it (the others build
# parts with no particles) and finds it; every rank stops, alike.
sed -e 's/^area_fraction = .*/area_fraction = 0.5/' "$scene" > "$work/jammed.toml"
refused jammed 3 'random placement failed'
set +e
mpi 2 "$run" --out "$work/one_brute_force" --resume --quiet > "$work/res.out" 2>&1
code=$?
set -e
[ "$code" -ne 0 ] || fail "--resume of a finished run over ranks was not refused"
[ "$(grep -c 'Nothing to resume' "$work/res.out")" -eq 1 ] || fail "the --resume refusal is not said exactly once"
# Checkpoints every 0.3 s of wall time.
sed -e 's/^checkpoint_every = .*/checkpoint_every = 0.3/' "$work/long.toml" > "$work/ck.toml"
for stepping in brute_force activity; do
  "$run" "$work/ck.toml" --out "$work/ck_one_$stepping" --stepping "$stepping" --quiet > /dev/null
done
# kill_a_rank K DIR STEPPING: runs ck.toml on K ranks into DIR, kills one
# rank (not mpirun) once two checkpoints exist, and expects the job to end.
kill_a_rank() {
  local k=$1 dir=$2 stepping=$3
  mpi "$k" "$run" "$work/ck.toml" --out "$dir" --stepping "$stepping" --quiet > "$dir.out" 2>&1 &
  local job=$!
  for _ in $(seq 400); do
    [ -f "$dir/checkpoint.bin" ] && [ -f "$dir/checkpoint.prev.bin" ] && break
    sleep 0.05
  done
  local victim
  victim=$(pgrep -f "^$run $work/ck.toml --out $dir" | tail -1)
  [ -n "$victim" ] || fail "no rank to kill (the run on $k ranks finished first?)"
  kill -9 "$victim"
  set +e
  timeout 60 tail --pid="$job" -f /dev/null
  wait "$job"
  local code=$?
  set -e
  [ "$code" -ne 0 ] || fail "the job on $k ranks went on after a rank was killed"
  [ ! -e "$dir/summary.txt" ] || fail "the killed run on $k ranks wrote a summary"
}
kill_a_rank 3 "$work/ck3" activity
mpi 2 "$run" --out "$work/ck3" --resume --quiet > "$work/ck3.resume" 2>&1 || fail "the resume on 2 ranks failed"
kill_a_rank 2 "$work/ck2" brute_force
"$run" --out "$work/ck2" --resume --quiet > "$work/ck2.resume" 2>&1 || fail "the resume on one process failed"
for d in ck3:activity ck2:brute_force; do
  stepping=${d#*:} d=${d%:*}
  n=0
  for f in "$work/ck_one_$stepping"/*.csv "$work/ck_one_$stepping"/*.vtp "$work/ck_one_$stepping"/*.pvd "$work/ck_one_$stepping"/*.gsd; do
    cmp -s "$f" "$work/$d/$(basename "$f")" || fail "$(basename "$f") differs after the kill and resume of $d"
    n=$((n + 1))
  done
  grep -q "resumed 1 time" "$work/$d/summary.txt" || fail "$d's summary does not say it was resumed"
  echo "$d ($stepping): killed, resumed, $n files identical to the uninterrupted run of one process"
done
echo "refusals: as promised"
echo "ranks_run: 1 passed, 0 failed"
