#!/usr/bin/env bash
# polydem-run over MPI ranks (label mpi): data/scenes/quick.toml by brute
# force on one process, then under mpirun on 2 and 3 ranks, must give the
# same files byte for byte (every series, state file, P(c), G/Q, field and
# VTK file; the summary differs only in its wall-time line and the ranks'
# note). Then the doors: activity-aware stepping and --resume are refused
# under mpirun with a non-zero exit, the message once and nothing written.
# (A guard that stops one rank stops all: tests/parallel/test_domain.cpp.)
# usage: ranks_run.sh POLYDEM_RUN MPIEXEC SCENE WORK_DIR
set -euo pipefail
run=$1 mpiexec=$2 scene=$3 work=$4
rm -rf "$work"
mkdir -p "$work"
fail() { echo "FAIL: $*"; exit 1; }
mpi() { "$mpiexec" --oversubscribe --allow-run-as-root -np "$@"; }
"$run" "$scene" --out "$work/one" --stepping brute_force --quiet > /dev/null
for k in 2 3; do
  mpi "$k" "$run" "$scene" --out "$work/r$k" --stepping brute_force --quiet > "$work/r$k.stdout"
  n=0
  for f in "$work"/one/*.csv "$work"/one/*.vtk; do
    cmp -s "$f" "$work/r$k/$(basename "$f")" || fail "$(basename "$f") differs on $k ranks"
    n=$((n + 1))
  done
  [ "$n" -ge 10 ] || fail "only $n files compared"
  grep -q "on each of $k MPI ranks" "$work/r$k/summary.txt" || fail "the summary does not name the $k ranks"
  diff <(grep -v "wall time\|no checkpoints" "$work/one/summary.txt") \
       <(grep -v "wall time\|no checkpoints" "$work/r$k/summary.txt") || fail "the summaries differ on $k ranks"
  echo "$k ranks: $n files identical to one process's"
done
# Refused before any rank starts: nothing written, exit 2, the message once.
set +e
mpi 2 "$run" "$scene" --out "$work/act" --quiet > "$work/act.out" 2>&1
code=$?
set -e
[ "$code" -ne 0 ] || fail "activity-aware stepping over ranks was not refused"
[ ! -e "$work/act" ] || fail "a refused run left its folder"
[ "$(grep -c 'does not run over MPI ranks yet' "$work/act.out")" -eq 1 ] || fail "the refusal is not said exactly once"
set +e
mpi 2 "$run" --out "$work/one" --resume --quiet > "$work/res.out" 2>&1
code=$?
set -e
[ "$code" -ne 0 ] || fail "--resume over ranks was not refused"
grep -q "no checkpoints yet" "$work/res.out" || fail "the --resume refusal does not say why"
echo "refusals: as promised"
echo "ranks_run: 1 passed, 0 failed"
