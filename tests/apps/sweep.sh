#!/usr/bin/env bash
# polydem-sweep end to end on two tiny scenes x three seeds:
#  - every figure is drawn (E, R, P(c), G, Q, S, largest cluster);
#  - every member finishes, and each ensemble row is the mean (and standard
#    error) of the members' energy.csv rows, recomputed here with awk;
#  - the same command again reruns nothing and leaves the ensembles as they were;
#  - a sweep killed with SIGKILL and started again ends with the same ensembles
#    (finished members kept, the others resumed or restarted);
#  - with MPI, mpirun -np 2 gives the same ensembles;
#  - bad sweep files and a folder holding another sweep are refused (exit 2).
# usage: sweep.sh POLYDEM_SWEEP SWEEP_DIR WORK_DIR
set -euo pipefail
sweep=$1 src=$2 work=$3
rm -rf "$work"
mkdir -p "$work"
fail() { echo "FAIL: $*"; exit 1; }
source "$(dirname "$0")/common.sh"
"$sweep" "$src/tiny.toml" --out "$work/a" --quiet > "$work/a.stdout" || fail "sweep exited $?"
[ "$(grep -c ',done,' "$work/a/members.csv")" -eq 6 ] || fail "not every member is done"
for s in tiny_a tiny_b; do
  # Mean and standard error of E/E0 (column 2) over the members, row by row.
  paste -d, "$work/a/$s"/seed_*/energy.csv | awk -F, -v n=3 -v w=8 'NR > 1 {
      m = 0; for (k = 0; k < n; k++) m += $(k * w + 2) / n
      v = 0; for (k = 0; k < n; k++) v += ($(k * w + 2) - m) ^ 2
      printf "%.9g,%.9g\n", m, sqrt(v / (n - 1) / n) }' > "$work/$s.expected"
  awk -F, 'NR > 1 { printf "%.9g,%.9g\n", $3, $4 }' "$work/a/$s/ensemble_energy.csv" > "$work/$s.got"
  paste -d, "$work/$s.expected" "$work/$s.got" | awk -F, '{ for (c = 1; c <= 2; c++) { d = $c - $(c + 2); if (d < 0) d = -d
      if (d > 1e-8 * ($c < 0 ? -$c : $c) + 1e-15) { print "row " NR ": " $0; exit 1 } } }' ||
    fail "$s: ensemble is not the mean of its members"
done
# S(t) too (the other series and distributions go through the same code).
for s in tiny_a tiny_b; do
  paste -d, "$work/a/$s"/seed_*/nematic.csv | awk -F, -v n=3 -v w=3 'NR > 1 {
      m = 0; for (k = 0; k < n; k++) m += $(k * w + 2) / n; printf "%.9g\n", m }' > "$work/$s.s.expected"
  awk -F, 'NR > 1 { printf "%.9g\n", $3 }' "$work/a/$s/ensemble_nematic.csv" > "$work/$s.s.got"
  paste -d, "$work/$s.s.expected" "$work/$s.s.got" | awk -F, '{ d = $1 - $2; if (d < 0) d = -d; if (d > 1e-8) exit 1 }' ||
    fail "$s: ensemble S(t) is not the mean of its members"
done
for f in fig5_energy fig6_rotation fig7_speeds_t0001.500 fig8_G_t0001.500 fig9_Q_t0001.500 fig10_nematic fig_largest_cluster; do
  [ -s "$work/a/$f.png" ] || fail "$f.png missing"
done
[ -s "$work/a/summary.txt" ] || fail "summary missing"
# The paper's claims: a verdict for every claim row, the same rows in the CSV.
grep -q "^| claim (Kanzaki" "$work/a/claims.md" || fail "claims.md missing or without its table"
rows=$(grep -c '^| .* | \*\*\(reproduced\|not reproduced\|open\|depends on reading\)\*\* |' "$work/a/claims.md" || true)
[ "$rows" -ge 4 ] || fail "claims.md has $rows judged claims, expected at least 4 (E, R, P(c) per scene)"
[ "$(($(wc -l < "$work/a/claims.csv") - 1))" -eq "$rows" ] || fail "claims.csv and claims.md disagree"
grep -q "the paper's claims (claims.md)" "$work/a/summary.txt" || fail "summary does not count the verdicts"
# Again: nothing reruns.
"$sweep" "$src/tiny.toml" --out "$work/a" --quiet > "$work/again.stdout"
[ "$(grep -c 'done earlier' "$work/again.stdout")" -eq 6 ] || fail "a finished member ran again"
# The sweep's manifest: which build started it, and that it was run again.
version=$("$sweep" --version)
cores=$(cores_words)
grep -q "^provenance = started [0-9-]*T[0-9:]*Z by $version; $cores, 1 thread(s) per member, 1 rank(s)$" "$work/a/polydem-manifest.txt" &&
  grep -q "^provenance = continued .* by $version; " "$work/a/polydem-manifest.txt" ||
  fail "the sweep's manifest does not record its starts: $(grep '^provenance' "$work/a/polydem-manifest.txt")"
grep -qF "made by $version on $cores (" "$work/a/summary.txt" || fail "the sweep's summary does not name the build"
# Killed and started again: the same ensembles.
( "$sweep" "$src/tiny.toml" --out "$work/k" --quiet > /dev/null 2>&1 & pid=$!; sleep 0.7; kill -9 $pid 2> /dev/null || true; wait $pid 2> /dev/null || true )
"$sweep" "$src/tiny.toml" --out "$work/k" --quiet > "$work/k.stdout" || fail "resumed sweep exited $?"
for s in tiny_a tiny_b; do
  cmp -s "$work/a/$s/ensemble_energy.csv" "$work/k/$s/ensemble_energy.csv" || fail "$s: killed and resumed sweep differs"
done
# MPI: two ranks, the same ensembles.
mpi=no
# (skipped for a build without MPI, and where mpirun is missing or cannot
# start two trivial processes here)
if grep -q "built with MPI" "$work/a/summary.txt" && command -v mpirun > /dev/null &&
   mpirun --allow-run-as-root --oversubscribe -np 2 true > /dev/null 2>&1; then
  if mpirun --allow-run-as-root --oversubscribe -np 2 "$sweep" "$src/tiny.toml" --out "$work/m" --quiet > "$work/m.stdout" 2>&1; then
    if grep -q "2 rank(s)" "$work/m.stdout"; then
      mpi=yes
      for s in tiny_a tiny_b; do
        cmp -s "$work/a/$s/ensemble_energy.csv" "$work/m/$s/ensemble_energy.csv" || fail "$s: 2 MPI ranks differ from 1"
      done
      # The ranks take the members one at a time: each member once, by one rank.
      runs=$(grep -E '^polydem-sweep \[[01]/2\]: tiny_[ab] seed [345]: ' "$work/m.stdout" | sed -E 's/^[^]]*\]: ([^:]*):.*/\1/' | sort)
      [ "$(printf '%s\n' "$runs" | wc -l)" -eq 6 ] && [ -z "$(printf '%s\n' "$runs" | uniq -d)" ] ||
        fail "2 MPI ranks: each of the 6 members should run once, ran: $(printf '%s\n' "$runs" | paste -sd, -)"
      # A bad sweep file under mpirun: refused with the message once, exit 2.
      printf 'scenes = ["%s/tiny_a.toml"]\nseeds = [1]\n[override]\nthreads = 2\n' "$src" > "$work/mbad.toml"
      set +e
      mpirun --allow-run-as-root --oversubscribe -np 2 "$sweep" "$work/mbad.toml" --out "$work/mbad" --quiet > "$work/mbad.out" 2>&1
      code=$?
      set -e
      [ $code -eq 2 ] && [ "$(grep -c 'override.threads: unknown key' "$work/mbad.out")" -eq 1 ] ||
        fail "a bad sweep on 2 ranks: exit $code, the message $(grep -c 'override.threads: unknown key' "$work/mbad.out") times (once expected)"
    fi
  else
    fail "mpirun -np 2 failed: $(tail -3 "$work/m.stdout")"
  fi
fi
# Bad input.
expect_refusal() {  # file-content expected-message
  printf '%s\n' "$1" > "$work/bad.toml"
  cp "$src"/tiny_?.toml "$work/"
  set +e
  "$sweep" "$work/bad.toml" --out "$work/bad" --quiet > "$work/bad.out" 2>&1
  code=$?
  set -e
  [ $code -eq 2 ] || fail "bad sweep ($1): exit $code, expected 2"
  grep -q "$2" "$work/bad.out" || fail "bad sweep ($1): message lacks '$2': $(cat "$work/bad.out")"
  [ ! -e "$work/bad/summary.txt" ] || fail "bad sweep ($1) wrote a summary"
}
expect_refusal 'seeds = [1]' "scenes: missing"
expect_refusal 'scenes = ["tiny_a.toml"]' "seeds: missing"
expect_refusal 'scenes = ["tiny_a.toml"]
seeds = [1, 1]' "given twice"
expect_refusal 'scenes = ["nowhere.toml"]
seeds = [1]' "cannot open the scene file"
expect_refusal 'scenes = ["tiny_a.toml"]
seeds = [1]
[override]
n = 1' "out of range"
expect_refusal 'scenes = ["tiny_a.toml"]
seeds = [1]
[override]
end_time = 0.5
times = [0.9]' "with the sweep's overrides"
expect_refusal 'scenes = ["tiny_a.toml"]
seeds = [1]
colour = 3' "unknown key"
cp "$src/tiny.toml" "$work/other.toml"; echo '# changed' >> "$work/other.toml"; cp "$src"/tiny_?.toml "$work/"
set +e; "$sweep" "$work/other.toml" --out "$work/a" --quiet > "$work/other.out" 2>&1; code=$?; set -e
[ $code -eq 2 ] && grep -q "holds another sweep" "$work/other.out" || fail "another sweep into the same folder was not refused"
# Failures of members and ranks: every member that can run does, the summary
# and the exit status name the others, and no rank is left waiting.
cp "$src"/tiny_?.toml "$work/"
printf 'name = "jams"\n[[particles]]\naspect = 5.0\n[gas]\nn = 2000\narea_fraction = 0.5\n' > "$work/jams.toml"
printf 'name = "one member cannot run"\nscenes = ["tiny_a.toml", "jams.toml"]\nseeds = [3, 4]\n' > "$work/jam_sweep.toml"
check_jam() {  # folder output-file
  [ "$(grep -c ',done,' "$1/members.csv")" -eq 2 ] || fail "jammed sweep: the good members did not all finish"
  [ "$(grep -c ',failed,' "$1/members.csv")" -eq 2 ] || fail "jammed sweep: members.csv does not mark the failed members"
  grep -q "jams seed 3: failed: .*gas.area_fraction = 0.5" "$1/summary.txt" || fail "jammed sweep: the summary does not say why: $(cat "$1/summary.txt")"
  [ -s "$1/tiny_a/ensemble_energy.csv" ] || fail "jammed sweep: the good scene was not averaged"
}
set +e
timeout 120 "$sweep" "$work/jam_sweep.toml" --out "$work/jam" --quiet > "$work/jam.out" 2>&1
code=$?
set -e
[ $code -eq 1 ] || fail "jammed sweep: exit $code, expected 1: $(tail -3 "$work/jam.out")"
check_jam "$work/jam"
mkdir -p "$work/foreign" && echo "mine" > "$work/foreign/notes.txt"
# A scene file named with quotes and shell syntax: its folder and its
# figures' titles are written as they are, and nothing runs.
hostile="q'\`touch PWNED1\` \$(touch PWNED2)"
cp "$src/tiny_a.toml" "$work/$hostile.toml"
printf 'scenes = ["%s.toml"]\nseeds = [3]\n[override]\nend_time = 0.3\ntimes = [0.3]\n' "$hostile" > "$work/hostile_sweep.toml"
(cd "$work" && "$sweep" hostile_sweep.toml --out "$work/hostile" --quiet > "$work/hostile.out" 2>&1) ||
  fail "the hostile sweep failed: $(tail -3 "$work/hostile.out")"
[ -z "$(find "$work" -name 'PWNED*')" ] || fail "a hostile scene file name ran a command"
[ -s "$work/hostile/fig5_energy.png" ] && [ -s "$work/hostile/$hostile/ensemble_energy.csv" ] || fail "the hostile sweep lacks its figures"
# A member's scene file edited after its members ran (aspect 3 -> 5): the
# rerun is refused before any member runs, naming the member, and the
# members already there are left as they were.
mkdir -p "$work/edit_src"
cp "$src/tiny_a.toml" "$work/edit_src/"
printf 'name = "edited"\nscenes = ["tiny_a.toml"]\nseeds = [3]\n' > "$work/edit_src/sweep.toml"
"$sweep" "$work/edit_src/sweep.toml" --out "$work/edit" --quiet > /dev/null || fail "the sweep to edit exited $?"
before=$(cat "$work/edit/tiny_a/seed_3/energy.csv")
sed -i 's/^aspect = 3.0/aspect = 5.0/' "$work/edit_src/tiny_a.toml"
set +e
"$sweep" "$work/edit_src/sweep.toml" --out "$work/edit" --quiet > "$work/edit.out" 2>&1
code=$?
set -e
[ $code -eq 2 ] && grep -q "its member tiny_a/seed_3 was run from another scene" "$work/edit.out" ||
  fail "a rerun after a member's scene file was edited: exit $code: $(tail -2 "$work/edit.out")"
[ "$(cat "$work/edit/tiny_a/seed_3/energy.csv")" = "$before" ] || fail "the refused rerun touched a member"
# A sweep into a run's folder, and a run into a sweep's, are refused.
set +e
"$sweep" "$src/tiny.toml" --out "$work/a/tiny_a/seed_3" --quiet > "$work/into_run.out" 2>&1
code=$?
set -e
[ $code -eq 2 ] && grep -q "holds a run (polydem-run), not a sweep" "$work/into_run.out" || fail "a sweep into a run's folder: exit $code"
mpi_faults=no
if [ "$mpi" = yes ]; then
  mpirun_2() { timeout 120 mpirun --allow-run-as-root --oversubscribe -np 2 "$@"; }
  set +e
  mpirun_2 "$sweep" "$work/jam_sweep.toml" --out "$work/mjam" --quiet > "$work/mjam.out" 2>&1
  code=$?
  set -e
  [ $code -eq 1 ] || fail "jammed sweep on 2 ranks: exit $code, expected 1: $(tail -3 "$work/mjam.out")"
  check_jam "$work/mjam"
  # Rank 0 refuses the folder before any member runs: both ranks end.
  set +e
  mpirun_2 "$sweep" "$src/tiny.toml" --out "$work/foreign" --quiet > "$work/mforeign.out" 2>&1
  code=$?
  set -e
  [ $code -ne 0 ] && [ $code -ne 124 ] || fail "a refused folder on 2 ranks: exit $code (124: a rank was left waiting)"
  grep -q "is not empty and has no polydem-manifest.txt" "$work/mforeign.out" || fail "a refused folder on 2 ranks: no message"
  [ "$(cat "$work/foreign/notes.txt")" = mine ] && [ "$(ls "$work/foreign")" = notes.txt ] || fail "the refused folder was changed"
  # Rank 0 fails in the last phase (a full disk at members.csv) while rank 1 waits.
  set +e
  POLYDEM_FAIL_OUTPUT=members.csv mpirun_2 -x POLYDEM_FAIL_OUTPUT "$sweep" "$src/tiny.toml" --out "$work/mlast" --quiet > "$work/mlast.out" 2>&1
  code=$?
  set -e
  [ $code -ne 0 ] && [ $code -ne 124 ] || fail "a failure in the last phase on 2 ranks: exit $code (124: a rank was left waiting)"
  grep -q "members.csv' failed (disk full" "$work/mlast.out" || fail "a failure in the last phase on 2 ranks: no message"
  [ ! -f "$work/mlast/summary.txt" ] || fail "a failure in the last phase left a summary"
  mpi_faults=yes
fi
echo "sweep: 6 members averaged correctly; nothing rerun; killed and resumed identical; MPI 2 ranks identical: $mpi; 8 bad inputs refused; an edited member scene refused; a member that cannot run reported (1 rank; 2 ranks, with a refused folder and a failure in the last phase: $mpi_faults)"
