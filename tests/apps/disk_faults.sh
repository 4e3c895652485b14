#!/usr/bin/env bash
# Faults of the output folder while polydem-run writes into it:
#  1. the folder vanishes mid-run: a clear error, a non-zero exit;
#  2. the disk fills (a 256 KiB tmpfs; skipped with code 77 where mounting
#     is not allowed): a clear error, a non-zero exit, and every file left
#     complete (CSVs end with a newline, PNGs with their IEND chunk), no
#     summary.txt.
# usage: disk_faults.sh POLYDEM_RUN SCENE BIG_SCENE WORK_DIR
#   SCENE with frequent checkpoints; BIG_SCENE writing more than 256 KiB
set -uo pipefail
run=$1 scene=$2 big=$3 work=$4
rm -rf "$work" && mkdir -p "$work"
fail() { echo "FAIL: $*"; exit 1; }

# 1. vanished folder
out="$work/vanishing"
"$run" "$scene" --out "$out" --quiet > /dev/null 2> "$work/vanish.err" &
pid=$!
# Until its first checkpoint (a loaded machine may take seconds to get there).
for _ in $(seq 6000); do
  [ -f "$out/checkpoint.bin" ] && break
  kill -0 $pid 2> /dev/null || break
  sleep 0.02
done
[ -f "$out/checkpoint.bin" ] || fail "the run wrote no checkpoint within 120 s (or ended first)"
rm -rf "$out"
wait $pid
code=$?
[ $code -ne 0 ] || fail "the run ended with 0 after its folder vanished"
grep -qE "cannot (write|rename)" "$work/vanish.err" || fail "no clear message: $(cat "$work/vanish.err")"
echo "vanished folder: exit $code, $(head -c 160 "$work/vanish.err")"

# 2. full disk
disk="$work/disk"
mkdir -p "$disk"
if ! mount -t tmpfs -o size=256k tmpfs "$disk" 2> /dev/null; then
  echo "full disk: skipped (cannot mount a tmpfs here)"
  exit 77
fi
trap 'umount "$disk" 2> /dev/null' EXIT
"$run" "$big" --out "$disk/results" --quiet > /dev/null 2> "$work/full.err"
code=$?
[ $code -ne 0 ] || fail "the run ended with 0 on a full disk"
grep -qE "disk full|cannot write|No space" "$work/full.err" || fail "no clear message: $(cat "$work/full.err")"
[ ! -f "$disk/results/summary.txt" ] || fail "summary.txt written on a full disk"
for f in "$disk"/results/*.csv; do
  [ -e "$f" ] || continue
  [ -z "$(tail -c 1 "$f")" ] || fail "torn $f"
done
for f in "$disk"/results/*.png; do
  [ -e "$f" ] || continue
  tail -c 8 "$f" | od -An -c | grep -q "I   E   N   D" || fail "torn $f"
done
echo "full disk: exit $code, $(head -c 160 "$work/full.err"); files left: $(ls "$disk/results" | wc -l), all complete"
