#!/usr/bin/env bash
# Chained runs: a run writes its state at every snapshot time
# (state_tTTTT.TTT.csv); another run starts from that file with other
# parameters. Checked: the second run keeps a byte-identical copy of the file
# (start_state.csv) and its scene.toml names it; it starts with the kinetic
# energy the first run had when it wrote the file (to 1e-12); its own
# scene.toml runs again from its folder to the same results (bit-identical
# energy.csv); its first row counts the start's touching pairs; and --force over a run whose own state file is the start
# works (the file is read before the old results are moved aside).
# usage: chained_run.sh POLYDEM_RUN QUICK_SCENE WORK_DIR
set -euo pipefail
run=$1 scene=$2 work=$3
fail() { echo "FAIL: $*"; exit 1; }
rm -rf "$work" && mkdir -p "$work"
"$run" "$scene" --out "$work/a" --quiet > /dev/null
src=$work/a/state_t0004.000.csv
[ -s "$src" ] && [ -s "$work/a/state_t0000.000.csv" ] || fail "the first run wrote no state file at its snapshot times"
# The quick scene's species, started from its last state at a hundredth of its damping.
cat > "$work/next.toml" <<TOML
name = "chained: the quick scene from t = 4 s, gamma_N 10 1/s"
[[particles]]
shape = "rectangle"
aspect = 3.0
[gas]
start = "a/state_t0004.000.csv"
[contact]
preset = "paper"
gamma_n = 10.0
[run]
end_time = 1.0
samples = 20
[observe]
quantities = ["energy", "snapshots"]
times = [1.0]
TOML
"$run" "$work/next.toml" --out "$work/b" --quiet > /dev/null
cmp -s "$src" "$work/b/start_state.csv" || fail "b/start_state.csv differs from the file it started from"
grep -q '^start = "start_state.csv"$' "$work/b/scene.toml" || fail "b/scene.toml does not name start_state.csv"
grep -q 'started from the state in start_state.csv' "$work/b/summary.txt" || fail "b's summary does not say where it started"
# Kinetic energy per particle (E + R) at b's start against a's state file's.
e_file=$(awk -F, '/^id,/ { on = 1; next } on { n++ } END { print n }' "$src")
[ "$e_file" -eq 200 ] || fail "a's state file holds $e_file particles, not 200"
e_a=$(awk -F, 'NR > 1 { e = $4 } END { printf "%.17g", e }' "$work/a/energy.csv")
e_b=$(awk -F, 'NR == 2 { printf "%.17g", $4 }' "$work/b/energy.csv")
awk -v a="$e_a" -v b="$e_b" 'BEGIN { d = a - b; if (d < 0) d = -d; exit !(d <= 1e-12 * a) }' ||
  fail "b starts with E = $e_b J per particle, a ended with $e_a"
# The touching pairs at b's start are counted in its first row (t = 0),
# as a's last row counted them (its last step's forces, at the predicted
# positions: within a few pairs).
c_a=$(awk -F, 'NR > 1 { c = $7 } END { print c }' "$work/a/energy.csv")
c_b=$(awk -F, 'NR == 2 { print $7 }' "$work/b/energy.csv")
[ "$c_a" -gt 0 ] || fail "a ended with no touching pairs: the check below tests nothing"
awk -v a="$c_a" -v b="$c_b" 'BEGIN { d = a - b; if (d < 0) d = -d; exit !(b > 0 && d <= 0.1 * a + 2) }' ||
  fail "b's first row counts $c_b touching pairs at t = 0; a's last row $c_a"
# b's scene.toml runs again, from b's folder, to the same results.
"$run" "$work/b/scene.toml" --out "$work/b2" --quiet > /dev/null
cmp -s "$work/b/energy.csv" "$work/b2/energy.csv" || fail "b's scene.toml does not rerun b"
# --force over b, starting from b's own last state.
cp "$work/b/state_t0001.000.csv" "$work/b_last.csv"
sed 's#^start = .*#start = "b/state_t0001.000.csv"#' "$work/next.toml" > "$work/again.toml"
"$run" "$work/again.toml" --out "$work/b" --force --quiet > /dev/null
cmp -s "$work/b_last.csv" "$work/b/start_state.csv" || fail "--force over b did not start from b's own state"
echo "chained_run: a -> b (gamma_N 1e3 -> 10), b rerun from its folder, b replaced from its own state: all as promised"
