#!/usr/bin/env bash
# The main job end to end on data/scenes/quick.toml: every file the scene
# asks for is written, and what they hold is physical: the kinetic energy
# E + R never exceeds its start (no energy enters a free dissipative gas; R
# alone may grow as collisions turn translation into spin), R/E starts at equipartition
# (1/2 within sampling error: one rotational against two translational
# degrees of freedom), every
# P(c) integrates to 1 and has unit mean, the coarse-grained area fractions
# average to the scene's, and G(r) >= 0 with |Q(r)| <= 1. The scene runs
# with activity-aware stepping; run again with brute force, E/E0 and R/R0
# agree to 1e-6 at every sample, and brute force on 1 and 2 threads gives
# bit-identical CSV and VTK files. The ParaView series is read back with
# VTK (check_vtk_series.py); the snapshots' movie is made when ffmpeg is
# installed, and said to be missing in summary.txt when it is not.
# usage: quick_run.sh POLYDEM_RUN SCENE WORK_DIR
set -euo pipefail
run=$1 scene=$2 out=$3
rm -rf "$out"
"$run" "$scene" --out "$out" --quiet > "$out.stdout"
fail() { echo "FAIL: $*"; exit 1; }
source "$(dirname "$0")/common.sh"
for f in summary.txt scene.toml energy.csv clusters.csv nematic.csv energy.png speeds.png structure.png nematic.png \
         clusters.png speeds_t0000.000.csv speeds_t0004.000.csv structure_t0004.000.csv fields_t0004.000.csv \
         snapshot_t0000.000.png snapshot_t0004.000.svg particles_t0004.000.vtp particles.pvd; do
  [ -s "$out/$f" ] || fail "$f missing or empty"
done
ls "$out" | grep -q '\.partial$' && fail "a .partial file was left"
python=${POLYDEM_PYTHON:-/usr/bin/python3}
"$python" "$(dirname "$0")/check_vtk_series.py" "$out" 2 || fail "the ParaView series (particles.pvd)"
if command -v ffprobe > /dev/null; then
  frames=$(ffprobe -v error -count_frames -select_streams v:0 -show_entries stream=nb_read_frames,codec_name,width,height \
             -of csv=p=0 "$out/snapshots.mp4") || fail "snapshots.mp4 missing or unreadable"
  # Two snapshots, 0.5 s each at 25 frames per second: 25 frames of H.264.
  [[ "$frames" =~ ^h264,[0-9]*[02468],[0-9]*[02468],2[4-6]$ ]] || fail "snapshots.mp4: codec,width,height,frames = $frames"
  grep -q "^file = snapshots.mp4$" "$out/polydem-manifest.txt" || fail "the manifest does not list snapshots.mp4"
fi
# Which polydem made it: --version, and the folder's provenance.txt (in the
# summary too) naming the same build.
version=$("$run" --version) || fail "--version exited $?"
cores=$(cores_words)
[[ "$version" =~ ^polydem\ [0-9]+\.[0-9]+\.[0-9]+\ \(commit\ .+,\ .+,\ .+\)$ ]] || fail "--version printed '$version'"
grep -q '^started [0-9-]*T[0-9:]*Z by polydem ' "$out/provenance.txt" &&
  grep -qF " by $version; $cores, " "$out/provenance.txt" && grep -qF " x 1 rank(s), activity" "$out/provenance.txt" ||
  fail "provenance.txt does not name this build: $(cat "$out/provenance.txt")"
grep -qF "by $version" "$out/summary.txt" || fail "summary.txt does not name the build"
grep -q "^file = provenance.txt$" "$out/polydem-manifest.txt" || fail "the manifest does not list provenance.txt"
# The manifest carries the same lines (its provenance block).
[ "$(sed -n 's/^provenance = //p' "$out/polydem-manifest.txt")" = "$(cat "$out/provenance.txt")" ] ||
  fail "the manifest's provenance differs from provenance.txt: $(grep '^provenance' "$out/polydem-manifest.txt")"
# R/E at the start: 1/2 within three standard deviations of a sample of
# N = 200 Gaussian spins (relative spread sqrt(2/N) = 0.1).
awk -F, 'NR == 2 && ($2 != 1 || $6 < 0.35 || $6 > 0.65) { print "start: E/E0 " $2 ", R/E " $6; bad = 1 }
         NR == 2 { k0 = $4 + $5 }
         NR > 2 && $4 + $5 > k0 * (1 + 1e-9) { print "kinetic energy above its start at t = " $1; bad = 1 }
         { last = $2 }
         END { if (last >= 0.99) { print "no cooling: E/E0 = " last; bad = 1 }; exit bad }' "$out/energy.csv" || fail "energy.csv"
for f in "$out"/speeds_t*.csv; do
  awk -F, 'NR == 2 { w = 2 * $1 } NR > 1 { s += $2 * w; m += $1 * $2 * w } END {
             if (s < 0.97 || s > 1.0000001 || m < 0.95 || m > 1.05) { print FILENAME ": integral " s ", mean " m; exit 1 } }' "$f" \
    || fail "$f"
done
phi=$(awk -F, 'NR > 1 { s += $5; n++ } END { printf "%.6f", s / n }' "$out/fields_t0004.000.csv")
awk -v p="$phi" 'BEGIN { if (p < 0.0699 || p > 0.0701) exit 1 }' || fail "mean area fraction $phi, scene 0.07"
awk -F, 'NR > 1 && ($2 < 0 || $3 > 1.0000001 || $3 < -1.0000001) { print; exit 1 }' "$out/structure_t0004.000.csv" \
  || fail "G < 0 or |Q| > 1"
# The summary's first sample below E/E0 = 1e-1 is energy.csv's (or absent with none).
first=$(awk -F, 'NR > 1 && $2 <= 0.1 { print $1; exit }' "$out/energy.csv")
said=$(sed -n 's/.*E\/E0 <= 1e-1 at t = \([^ ]*\) s.*/\1/p' "$out/summary.txt")
awk -v a="$first" -v b="$said" 'BEGIN { if ((a == "") != (b == "") || (a != "" && (a - b > 1e-3 * a || b - a > 1e-3 * a))) exit 1 }' ||
  fail "summary says E/E0 <= 1e-1 first at t = '$said' s, energy.csv at '$first' s"
# The latest half-decade's exponent is the least-squares slope of log E on
# log t over [t_end / sqrt(10), t_end] in energy.csv.
said=$(sed -n 's/.*half-decade, latest first: \[[^]]*\] s \([^ ]*\) +-.*/\1/p' "$out/summary.txt")
fit=$(awk -F, 'NR > 1 { t[NR] = $1; e[NR] = $2; end = $1 }
  END { lo = end / sqrt(10); for (k in t) if (t[k] >= lo && t[k] <= end && t[k] > 0 && e[k] > 0) {
          x = log(t[k]); y = log(e[k]); n++; sx += x; sy += y; sxx += x * x; sxy += x * y }
        if (n >= 3) printf "%.6f", (n * sxy - sx * sy) / (n * sxx - sx * sx) }' "$out/energy.csv")
awk -v a="$said" -v b="$fit" 'BEGIN { if (a == "" || b == "" || a - b > 0.006 * (b < 0 ? -b : b) + 1e-3 || b - a > 0.006 * (b < 0 ? -b : b) + 1e-3) exit 1 }' ||
  fail "summary's latest half-decade exponent '$said', energy.csv's '$fit'"
# Brute force: the same physics as activity-aware stepping (round-off
# apart, grown by the collisions), and bit-identical on 1 and 2 threads.
"$run" "$scene" --out "$out-brute" --stepping brute_force --quiet > /dev/null
paste -d, "$out/energy.csv" "$out-brute/energy.csv" |
  awk -F, 'NR > 1 { n = NF / 2; for (c = 2; c <= 3; c++) { d = $c - $(n + c); if (d < 0) d = -d; if (d > m) m = d } }
           END { if (m > 1e-6) { print "activity vs brute force: largest E/E0 or R/R0 difference " m; exit 1 } }' ||
  fail "activity-aware and brute-force stepping disagree"
# (a team even for these 200 particles: team_min_particles = 0)
sed '/^\[integration\]/a team_min_particles = 0' "$scene" > "$out-team.toml"
grep -q '^team_min_particles = 0' "$out-team.toml" || fail "could not write the team's scene"
"$run" "$out-team.toml" --out "$out-2threads" --stepping brute_force --threads 2 --quiet > /dev/null
for f in "$out-brute"/*.csv "$out-brute"/*.vtp "$out-brute"/particles.pvd; do
  cmp -s "$f" "$out-2threads/$(basename "$f")" || fail "$(basename "$f") differs between 1 and 2 threads"
done
rm -rf "$out-2threads" "$out-brute" "$out-team.toml"
# Linear sampling: samples at k end_time / samples, each on the step nearest.
# (Run without ffmpeg on the PATH: the summary says why there is no movie.)
printf '[gas]\nn = 40\n[run]\nend_time = 2.0\nsamples = 8\nsampling = "linear"\n[observe]\nquantities = ["energy", "snapshots"]\ntimes = [0.0, 2.0]\n' > "$out-linear.toml"
mkdir -p "$out-path" && ln -sf "$(command -v gnuplot)" "$out-path/gnuplot"
PATH="$out-path" "$run" "$out-linear.toml" --out "$out-linear" --quiet > /dev/null || fail "the linearly sampled run failed"
grep -q "^  snapshots.mp4 not made: ffmpeg is not installed" "$out-linear/summary.txt" || fail "no word of the missing movie in summary.txt"
grep -q "^state = finished$" "$out-linear/polydem-manifest.txt" || fail "a run without ffmpeg is not 'finished'"
[ ! -e "$out-linear/snapshots.mp4" ] || fail "a snapshots.mp4 without ffmpeg"
rm -rf "$out-path"
dt=$(grep -o 'dt = [0-9.e+-]*' "$out-linear/summary.txt" | awk '{print $3}')
awk -F, -v dt="$dt" 'NR > 1 { want = 0.25 * (NR - 2); d = $1 - want; if (d < 0) d = -d; if (d > 0.51 * dt) bad = 1; rows++ }
     END { exit bad || rows != 9 }' "$out-linear/energy.csv" || fail "linear sampling: times are not k * 0.25 s ($(cut -d, -f1 "$out-linear/energy.csv" | tr '\n' ' '))"
rm -rf "$out-linear" "$out-linear.toml"
echo "quick run: all files present; activity = brute force to 1e-6; 1 and 2 threads bit-identical; linear sampling on its times; E + R decays; P(c) normalised; area fraction $phi"
