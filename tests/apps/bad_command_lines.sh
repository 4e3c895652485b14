#!/usr/bin/env bash
# Runs every row of bad_command_lines.md and checks exit code, message and
# that no complete-looking output was left. usage: bad_command_lines.sh RUN RESTITUTION TABLE WORK_DIR
set -uo pipefail
source "$(dirname "$0")/common.sh"
run=$1 restitution=$2 table=$3 work=$4
rm -rf "$work" && mkdir -p "$work"
# Fixtures.
mkdir -p "$work/foreign" && echo done > "$work/foreign/summary.txt" && echo "time_s" > "$work/foreign/energy.csv"
printf '[gas]\nn = \n' > "$work/bad.toml"
printf 'name = "x"\n[gas]\nparticles = 3\n' > "$work/badkey.toml"
echo "plain file" > "$work/file"
# A finished run.
printf '[gas]\nn = 20\n[run]\nend_time = 0.2\n[observe]\nquantities = ["energy"]\n' > "$work/short.toml"
"$run" "$work/short.toml" --out "$work/results" --quiet > /dev/null 2>&1 || { echo "fixture: the short run failed"; exit 1; }
# A stopped run with two checkpoint generations: the kill-test scene, killed.
printf '[gas]\nn = 50\n[run]\nend_time = 50.0\ncheckpoint_every = 0.01\n[observe]\nquantities = ["energy"]\n' > "$work/ck.toml"
"$run" "$work/ck.toml" --out "$work/killed" --quiet > /dev/null 2>&1 &
pid=$!
stop_and_kill $pid has_checkpoints "$work/killed" 2
[ -f "$work/killed/checkpoint.prev.bin" ] || { echo "fixture: no second checkpoint"; exit 1; }
# Copies of it whose checkpoints are random bytes, of the first format, cut in half.
for f in garbage v1 truncated; do cp -a "$work/killed" "$work/$f"; done
for g in checkpoint.bin checkpoint.prev.bin; do
  head -c 4096 /dev/urandom > "$work/garbage/$g"
  { printf 'PDMRUN01'; head -c 4096 /dev/urandom; } > "$work/v1/$g"
  size=$(stat -c %s "$work/truncated/$g")
  head -c $((size / 2)) "$work/truncated/$g" > "$work/half" && mv "$work/half" "$work/truncated/$g"
done
# A folder of another run with that run's checkpoint copied in.
cp -a "$work/killed" "$work/foreign_ckpt"
"$run" "$work/ck.toml" --out "$work/other" --quiet > /dev/null 2>&1 &
pid=$!
stop_and_kill $pid has_checkpoints "$work/other"
cp "$work/other/checkpoint.bin" "$work/foreign_ckpt/checkpoint.bin"
cp "$work/other/checkpoint.bin" "$work/foreign_ckpt/checkpoint.prev.bin"
# A stopped run whose scene.toml was edited afterwards.
cp -a "$work/killed" "$work/edited" && sed -i 's/^n = 50$/n = 60/' "$work/edited/scene.toml"
# Folders of a sweep, of a sweep's member, with a damaged manifest, and with a
# manifest that names a file outside the folder.
mkdir -p "$work/sweepdir" && printf 'format = 1\nkind = sweep\nstate = finished\n' > "$work/sweepdir/polydem-manifest.txt"
cp -a "$work/killed" "$work/member" && sed -i 's/^sweep_member = no$/sweep_member = yes/' "$work/member/polydem-manifest.txt"
cp -a "$work/results" "$work/damaged" && sed -i 's/^state = finished$/state = happy/' "$work/damaged/polydem-manifest.txt"
cp -a "$work/results" "$work/evil" && echo "file = ../victim.txt" >> "$work/evil/polydem-manifest.txt"
echo "not polydem's" > "$work/victim.txt"
# A scene nested 50000 deep, and a folder another process holds locked.
{ printf 'x = '; head -c 50000 /dev/zero | tr '\0' '['; } > "$work/deep.toml"
# A trajectory no disk holds: 10^6 particles x 10^5 frames (about 5.6 TB).
printf '[gas]\nn = 1000000\n[run]\nend_time = 1000.0\n[trajectory]\nframes = 100000\n' > "$work/huge_trajectory.toml"
# The same from a start file of 4 x 10^5 discs (the scene's own gas.n is 300):
# the estimate counts the file's particles (about 2.2 TB).
{ printf '# polydem state file, format 1\n# box = periodic\n# box_lower_m = 0,0\n# box_size_m = 1300,1300\n'
  echo 'id,species,variant,x_m,y_m,angle_rad,vx_m_per_s,vy_m_per_s,spin_rad_per_s'
  awk 'BEGIN { for (k = 0; k < 400000; k++) printf "%d,0,0,%.1f,%.1f,0,0.1,0,0\n", k, 1 + 2 * (k % 640), 1 + 2 * int(k / 640) }'
} > "$work/many.csv"
printf '[[particles]]\nshape = "disc"\n[gas]\nstart = "%s"\n[run]\nend_time = 1000.0\n[trajectory]\nframes = 100000\n' \
  "$work/many.csv" > "$work/huge_start_trajectory.toml"
cp -a "$work/killed" "$work/locked"
# The holder's output goes nowhere: a sleep left holding ctest's pipe kept
# the test open until it ended (120 s, whatever the rows took).
flock "$work/locked/.polydem.lock" sleep 120 > /dev/null 2>&1 < /dev/null &
holder=$!
trap 'kill $holder 2> /dev/null' EXIT
sleep 0.2

failures=0 rows=0
while IFS= read -r line; do
  [[ $line =~ ^\|\ ([0-9]+)\ \|\ \`([^\`]*)\`\ \|\ ([0-9]+)\ \|\ \`(.*)\`\ \|$ ]] || continue
  row=${BASH_REMATCH[1]} cmd=${BASH_REMATCH[2]} code=${BASH_REMATCH[3]} want=${BASH_REMATCH[4]}
  rows=$((rows + 1))
  tmp="$work/row$row" && mkdir -p "$tmp"
  cmd=${cmd//\{run\}/$run}; cmd=${cmd//\{restitution\}/$restitution}; cmd=${cmd//\{tmp\}/$tmp}
  cmd=${cmd//\{results\}/$work/results}; cmd=${cmd//\{foreign\}/$work/foreign}; cmd=${cmd//\{bad_toml\}/$work/bad.toml}; cmd=${cmd//\{bad_key\}/$work/badkey.toml}
  cmd=${cmd//\{garbage\}/$work/garbage}; cmd=${cmd//\{v1\}/$work/v1}; cmd=${cmd//\{truncated\}/$work/truncated}; cmd=${cmd//\{file\}/$work/file}
  for f in killed foreign_ckpt edited sweepdir member damaged evil locked; do cmd=${cmd//\{$f\}/$work/$f}; done
  cmd=${cmd//\{deep\}/$work/deep.toml}
  cmd=${cmd//\{huge_trajectory\}/$work/huge_trajectory.toml}
  cmd=${cmd//\{huge_start_trajectory\}/$work/huge_start_trajectory.toml}
  (cd "$tmp" && eval "$cmd") > "$work/row$row.stdout" 2> "$work/row$row.stderr" < /dev/null
  got=$?
  problem=""
  [ "$got" -eq "$code" ] || problem="exit $got, expected $code"
  grep -qF -- "$want" "$work/row$row.stderr" || problem="$problem; stderr lacks '$want'"
  [ ! -f "$tmp/summary.txt" ] || problem="$problem; left a summary.txt"
  if [ -n "$problem" ]; then
    failures=$((failures + 1))
    echo "row $row FAILED ($cmd): $problem"; sed 's/^/    stderr: /' "$work/row$row.stderr" | head -5
  fi
done < "$table"
# Nothing outside polydem's own files was touched.
[ "$(cat "$work/victim.txt")" = "not polydem's" ] || { echo "victim.txt was changed"; failures=$((failures + 1)); }
[ -f "$work/foreign/summary.txt" ] && [ -f "$work/foreign/energy.csv" ] || { echo "a foreign folder was changed"; failures=$((failures + 1)); }
echo "$rows command lines tried, $failures failed"
[ "$rows" -ge 50 ] && [ "$failures" -eq 0 ]
