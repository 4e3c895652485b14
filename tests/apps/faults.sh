#!/usr/bin/env bash
# Faults a careless or hostile user, a second writer or a full disk bring to
# polydem-run, and what each must get:
#  1. checkpoints with a byte flipped in each part (magic, length, checksum,
#     scene hash, run id, stored scene, tables, System state, end marker):
#     --resume refuses the damaged one, resumes from the previous generation
#     and ends byte-identical to an uninterrupted run; both damaged: refused;
#  2. two writers: a second run, --force or --resume on a folder in use is
#     refused, and the first run finishes unharmed;
#  3. a full disk at each kind of output (POLYDEM_FAIL_OUTPUT): a non-zero
#     exit naming the file, no summary.txt unless the run finished (exit 3,
#     the summary naming what is missing), the manifest never torn;
#  4. --force keeps the old results (moved aside) until the new ones exist,
#     and never touches a file it did not write;
#  5. --status says finished, running now, or not running;
#  6. hostile names: quotes, backquotes, $(...) and a newline-free but
#     shell-ish scene name and output folder run no command and round-trip.
# usage: faults.sh POLYDEM_RUN WORK_DIR
set -uo pipefail
source "$(dirname "$0")/common.sh"
run=$1 work=$2
rm -rf "$work" && mkdir -p "$work"
fail() { echo "FAIL: $*"; exit 1; }
cases=0

scene="$work/scene.toml"
cat > "$scene" << 'EOF'
name = "faults: 60 rectangles"
[[particles]]
aspect = 3.0
[gas]
n = 60
seed = 3
[run]
end_time = 6.0
samples = 20
checkpoint_every = 0.01
[observe]
quantities = ["energy", "speeds", "clusters", "structure", "nematic", "fields", "snapshots"]
times = [0.0, 3.0]
field_cells = 8
EOF
"$run" "$scene" --out "$work/reference" --quiet > /dev/null || fail "reference run failed"

# A stopped run with two checkpoint generations (killed once both exist).
stopped="$work/stopped"
"$run" "$scene" --out "$stopped" --quiet > /dev/null 2>&1 &
pid=$!
stop_and_kill $pid has_checkpoints "$stopped" 2
[ -f "$stopped/checkpoint.prev.bin" ] && [ -f "$stopped/checkpoint.bin" ] || fail "no two checkpoint generations"
size=$(stat -c %s "$stopped/checkpoint.bin")

flip() {  # file offset: xor the byte there with 0x5a
  python3 - "$1" "$2" << 'EOF'
import sys
p, k = sys.argv[1], int(sys.argv[2])
b = bytearray(open(p, 'rb').read())
b[k] ^= 0x5a
open(p, 'wb').write(bytes(b))
EOF
}

# 1. One byte flipped in each part of the newest checkpoint.
for offset in 0 7 8 15 16 23 24 31 32 39 48 100 $((size / 3)) $((size / 2)) $((size - 20)) $((size - 1)); do
  d="$work/flip_$offset"
  cp -a "$stopped" "$d"
  flip "$d/checkpoint.bin" "$offset"
  "$run" --resume --out "$d" --quiet > /dev/null 2> "$d.err"
  code=$?
  [ $code -eq 0 ] || fail "byte $offset flipped: exit $code: $(cat "$d.err")"
  grep -q "resuming from the previous checkpoint" "$d.err" || fail "byte $offset flipped: resumed without a word: $(cat "$d.err")"
  for f in energy.csv clusters.csv nematic.csv speeds_t0003.000.csv; do
    cmp -s "$work/reference/$f" "$d/$f" || fail "byte $offset flipped: $f differs from the uninterrupted run"
  done
  cases=$((cases + 1))
done
# Both generations damaged: refused, nothing written.
d="$work/flip_both" && cp -a "$stopped" "$d"
flip "$d/checkpoint.bin" 60 && flip "$d/checkpoint.prev.bin" 60
before=$(ls -l --time-style=+%s.%N "$d" | md5sum)
"$run" --resume --out "$d" --quiet > /dev/null 2> "$d.err"
code=$?
[ $code -eq 2 ] && grep -q "checksum does not match" "$d.err" || fail "both generations damaged: exit $code: $(cat "$d.err")"
[ ! -f "$d/summary.txt" ] || fail "both generations damaged: a summary was written"
cases=$((cases + 1))
echo "checkpoints: $((cases - 1)) single flips resumed from the previous generation, identical; both damaged refused"

# 2. Two writers on one folder.
busy="$work/busy"
"$run" "$scene" --out "$busy" --quiet > /dev/null 2> "$work/busy.err" &
pid=$!
for _ in $(seq 400); do [ -f "$busy/checkpoint.bin" ] && break; sleep 0.01; done
# Held still (its lock held) while the others try, so that it cannot finish
# first on a loaded machine.
kill -STOP $pid
for args in "$scene --out $busy" "$scene --force --out $busy" "--resume --out $busy"; do
  # shellcheck disable=SC2086
  "$run" $args --quiet > /dev/null 2> "$work/second.err"
  code=$?
  [ $code -eq 2 ] && grep -q "another polydem program is writing into this folder now\|already holds results" "$work/second.err" ||
    fail "a second writer ($args) got exit $code: $(cat "$work/second.err")"
  cases=$((cases + 1))
done
"$run" --status --out "$busy" > "$work/status.txt" 2>&1 || true
kill -CONT $pid
wait $pid || fail "the first run failed beside a second writer: $(cat "$work/busy.err")"
cmp -s "$work/reference/energy.csv" "$busy/energy.csv" || fail "the first run's results changed beside a second writer"
echo "two writers: 3 second writers refused, the first run identical"

# 3. A full disk at each kind of output.
kinds=0
for what in scene.toml checkpoint energy.csv clusters.csv nematic.csv speeds_ structure_ fields_ snapshot_t0003.000.png \
            snapshot_t0000.000.svg particles_ particles.pvd energy.png speeds.png summary.txt polydem-manifest.txt \
            $(command -v ffmpeg > /dev/null && echo snapshots.mp4); do
  d="$work/full_$what"
  POLYDEM_FAIL_OUTPUT="$what" "$run" "$scene" --out "$d" --quiet > "$d.out" 2> "$d.err"
  code=$?
  [ $code -ne 0 ] || fail "full disk at $what: exit 0"
  grep -q "disk full" "$d.err" || [ $code -eq 3 ] || fail "full disk at $what: no clear message: $(cat "$d.err")"
  if [ $code -eq 3 ]; then  # finished, but a picture is missing: said so
    grep -q "INCOMPLETE" "$d/summary.txt" && grep -q "state = incomplete" "$d/polydem-manifest.txt" ||
      fail "full disk at $what: exit 3 without INCOMPLETE in the summary and manifest"
    grep -q "not written: $what" "$d.err" || fail "full disk at $what: stderr does not name it: $(cat "$d.err")"
  else
    [ ! -f "$d/summary.txt" ] || fail "full disk at $what: exit $code with a summary.txt"
  fi
  if [ -f "$d/polydem-manifest.txt" ]; then
    grep -q "^kind = run$" "$d/polydem-manifest.txt" || fail "full disk at $what: the manifest is torn"
  fi
  cases=$((cases + 1)) kinds=$((kinds + 1))
done
echo "full disk: $kinds kinds of output, each a non-zero exit with its message"

# 4. --force keeps the old results until the new ones exist.
keep="$work/keep"
cp -a "$work/reference" "$keep"
echo "mine" > "$keep/notes.txt"
POLYDEM_FAIL_OUTPUT=energy.csv "$run" "$scene" --out "$keep" --force --quiet > /dev/null 2>&1 && fail "the failing --force run exited 0"
cmp -s "$work/reference/energy.csv" "$keep/.polydem-replaced/energy.csv" || fail "--force lost the old energy.csv before the new one existed"
[ "$(cat "$keep/notes.txt")" = mine ] || fail "--force touched a file it did not write"
"$run" "$scene" --out "$keep" --force --quiet > /dev/null || fail "the second --force run failed"
[ ! -e "$keep/.polydem-replaced" ] || fail "the old results were not dropped once the new ones existed"
[ "$(cat "$keep/notes.txt")" = mine ] || fail "--force touched a file it did not write"
cmp -s "$work/reference/energy.csv" "$keep/energy.csv" || fail "--force results differ"
cases=$((cases + 2))
echo "--force: old results kept aside until the new run finished; a file of the user's untouched"

# 5. --status.
"$run" --status --out "$work/reference" > "$work/st.txt" || fail "--status on a finished run failed"
grep -q "is finished" "$work/st.txt" || fail "--status on a finished run: $(head -2 "$work/st.txt")"
"$run" --status --out "$stopped" > "$work/st.txt" || fail "--status on a stopped run failed"
grep -q "not running" "$work/st.txt" || fail "--status on a killed run: $(head -2 "$work/st.txt")"
! grep -q "resumed" "$work/st.txt" || fail "--status on a run never resumed counts a resume: $(grep resumed "$work/st.txt")"
grep -q "running now" "$work/status.txt" || fail "--status while running: $(head -2 "$work/status.txt")"
cases=$((cases + 4))

# 6. Hostile names.
hostile="$work/it's \`touch PWNED1\` \$(touch PWNED2); -q"
sed 's/^name = .*$/name = "q\x27\\" `touch PWNED3` $(touch PWNED4); \\\\ Größe ☃"/' "$scene" > "$work/hostile.toml"
(cd "$work" && "$run" "$work/hostile.toml" --out "$hostile" --quiet > /dev/null 2> "$work/hostile.err") ||
  fail "the hostile run failed: $(cat "$work/hostile.err")"
for k in 1 2 3 4; do
  [ -z "$(find "$work" -name "PWNED$k")" ] || fail "a hostile name ran a command (PWNED$k)"
done
for f in energy.png speeds.png structure.png clusters.png nematic.png summary.txt; do
  [ -s "$hostile/$f" ] || fail "the hostile run lacks $f"
done
"$run" "$hostile/scene.toml" --print-scene > "$work/again.toml" || fail "the hostile scene.toml does not parse back"
grep -qF 'Größe ☃' "$work/again.toml" || fail "the hostile name did not round-trip"
# A folder named like an option reaches no helper program as one.
(cd "$work" && "$run" "$scene" --out=-q --quiet > /dev/null 2> "$work/dash.err") || fail "--out=-q failed: $(cat "$work/dash.err")"
[ -s "$work/-q/energy.png" ] || fail "--out=-q: no energy.png"
cases=$((cases + 2))
echo "hostile names: no command ran, every plot drawn, the name round-trips"
echo "$cases passed, 0 failed"
