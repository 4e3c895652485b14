#!/usr/bin/env bash
# Kills polydem-run with SIGKILL at random moments (at least KILLS times),
# resumes it each time, and checks that every result file of the finished
# run is byte-identical to an uninterrupted run's, that no completion marker
# (summary.txt) ever appears before the end (a kill in the clean-up after it
# finds every result complete), and that no torn result file is
# left behind (every file present is complete or still named *.partial).
# The resumes alternate between 1 and 2 threads (--threads on --resume),
# which must change no result. A trajectory (trajectory.gsd) is compared
# too, and read back with gsd.hoomd against the state files.
# usage: kill_and_resume.sh POLYDEM_RUN SCENE WORK_DIR [KILLS]
set -euo pipefail
run=$1 scene=$2 work=$3 kills=${4:-20}
rm -rf "$work" && mkdir -p "$work"
"$run" "$scene" --out "$work/reference" --quiet > /dev/null

out="$work/interrupted"
RANDOM=12345  # the kill moments are random but the same every time
killed=0 fresh=0 resumed=0 statuses=0 after_end=0
start() {
  if [ -f "$out/checkpoint.bin" ]; then
    "$run" --resume --threads $((1 + resumed % 2)) --out "$out" --quiet > /dev/null 2>> "$work/stderr.txt" &
    resumed=$((resumed + 1))
  else
    "$run" "$scene" --out "$out" --force --quiet > /dev/null 2>> "$work/stderr.txt" &
    fresh=$((fresh + 1))
  fi
  pid=$!
}
# --status reads the checkpoint and writes nothing.
check_status() {
  before=$(ls -l --time-style=+%s.%N "$out" | md5sum)
  "$run" --status --out "$out" > "$work/status.txt" || { echo "FAIL: --status failed"; exit 1; }
  grep -q "^status of the run in" "$work/status.txt" && grep -q " steps, t = " "$work/status.txt" ||
    { echo "FAIL: --status printed:"; cat "$work/status.txt"; exit 1; }
  [ "$(ls -l --time-style=+%s.%N "$out" | md5sum)" = "$before" ] || { echo "FAIL: --status changed the folder"; exit 1; }
  statuses=$((statuses + 1))
}
# Kills the run started last: true if it was killed, false if it had ended
# first (a failed run stops the test).
kill_run() {
  if kill -9 "$pid" 2> /dev/null; then
    wait "$pid" 2> /dev/null || true
    killed=$((killed + 1))
    return 0
  fi
  wait "$pid" || { echo "FAIL: the run failed; stderr:"; cat "$work/stderr.txt"; exit 1; }
  return 1
}
while [ $killed -lt "$kills" ]; do
  start
  sleep "0.$((RANDOM % 40 + 5))"
  # A run that finished before the kill is started again from scratch below, to keep killing.
  if kill_run; then
    if [ -f "$out/summary.txt" ]; then
      # Killed in the clean-up after its summary (checkpoints and replaced
      # files are removed after it): the run had ended, so every result must
      # be complete and identical to the uninterrupted run's.
      for f in "$work/reference"/*.csv; do
        cmp -s "$f" "$out/$(basename "$f")" ||
          { echo "FAIL: summary.txt exists after a kill, but $(basename "$f") is not the finished run's"; exit 1; }
      done
      after_end=$((after_end + 1))
      rm -rf "$out"
      continue
    fi
    if [ -f "$out/checkpoint.bin" ] && [ $statuses -lt 3 ]; then check_status; fi
    # Every finished CSV ends with a newline (torn files would be *.partial).
    for f in "$out"/*.csv; do
      [ -e "$f" ] || continue
      if [ -n "$(tail -c 1 "$f")" ]; then echo "FAIL: torn file $f"; exit 1; fi
    done
  fi
  if [ -f "$out/summary.txt" ]; then rm -rf "$out"; fi
done
# The last run must be a resume, so that its record in provenance.txt can be
# checked (and --status tried, if no kill found a checkpoint): when the kills
# left no checkpoint (on a loaded host a fresh start may be killed before its
# first one), start afresh and kill it once one exists.
tries=0
while [ ! -f "$out/checkpoint.bin" ]; do
  tries=$((tries + 1))
  [ $tries -le 5 ] || { echo "FAIL: five fresh starts ended without a checkpoint"; exit 1; }
  start
  while [ ! -f "$out/checkpoint.bin" ] && [ ! -f "$out/summary.txt" ] && kill -0 "$pid" 2> /dev/null; do
    sleep 0.05
  done
  kill_run || true
  if [ -f "$out/summary.txt" ]; then rm -rf "$out"; fi
done
[ $statuses -ge 1 ] || check_status  # every kill came before a checkpoint
# Let it finish.
start
wait "$pid" || { echo "FAIL: the last resume failed; stderr:"; cat "$work/stderr.txt"; exit 1; }
[ -f "$out/summary.txt" ] || { echo "FAIL: no summary.txt at the end"; exit 1; }
[ ! -f "$out/checkpoint.bin" ] || { echo "FAIL: checkpoint.bin left after the end"; exit 1; }
# Each resume is recorded with the build that did it (the same one here).
[ "$(grep -c '^resumed .* by polydem ' "$out/provenance.txt")" -ge 1 ] && ! grep -q "another build" "$out/provenance.txt" ||
  { echo "FAIL: provenance.txt does not record the resumes: $(cat "$out/provenance.txt")"; exit 1; }
[ "$(sed -n 's/^provenance = //p' "$out/polydem-manifest.txt")" = "$(cat "$out/provenance.txt")" ] ||
  { echo "FAIL: the manifest's provenance differs from provenance.txt"; exit 1; }
n=0
for f in "$work/reference"/*.csv "$work/reference"/*.gsd; do
  [ -e "$f" ] || continue
  cmp -s "$f" "$out/$(basename "$f")" || { echo "FAIL: $(basename "$f") differs from the uninterrupted run"; exit 1; }
  n=$((n + 1))
done
# The trajectory, if the scene asks for one, read by Debian's gsd package
# (python3-gsd) against the state files; the checker's arguments from the
# scene (frames, end_time, the rectangles' aspect).
if grep -q '^\[trajectory\]' "$scene"; then
  [ -s "$out/trajectory.gsd" ] || { echo "FAIL: no trajectory.gsd"; exit 1; }
  grep -q '^file = trajectory.gsd$' "$out/polydem-manifest.txt" || { echo "FAIL: the manifest does not list trajectory.gsd"; exit 1; }
  frames=$(sed -n '/^\[trajectory\]/,/^\[/s/^frames = //p' "$scene")
  end=$(sed -n 's/^end_time = //p' "$scene")
  aspect=$(sed -n 's/^aspect = //p' "$scene")
  python=${POLYDEM_PYTHON:-/usr/bin/python3}
  "$python" "$(dirname "$0")/check_trajectory.py" "$out" "$frames" "$end" "$aspect" || exit 1
fi
echo "kills survived: $killed (fresh starts $fresh, resumes $resumed, $after_end in the clean-up after a finished run's summary); $n result files byte-identical to the uninterrupted run"
[ $killed -ge "$kills" ] || { echo "FAIL: only $killed kills"; exit 1; }
echo "--status read $statuses checkpoints without changing the folder"
