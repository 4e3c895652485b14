#!/usr/bin/env bash
# Runs every row of bad_command_lines.md and checks exit code, message and
# that no complete-looking output was left. usage: bad_command_lines.sh RUN RESTITUTION TABLE WORK_DIR
set -uo pipefail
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
for _ in $(seq 200); do [ -f "$work/killed/checkpoint.prev.bin" ] && break; sleep 0.05; done
kill -9 $pid 2> /dev/null; wait $pid 2> /dev/null
[ -f "$work/killed/checkpoint.prev.bin" ] || { echo "fixture: no second checkpoint"; exit 1; }
# Copies of it whose checkpoints are random bytes, of the first format, cut in half.
for f in garbage v1 truncated; do cp -a "$work/killed" "$work/$f"; done
for g in checkpoint.bin checkpoint.prev.bin; do
  head -c 4096 /dev/urandom > "$work/garbage/$g"
  { printf 'PDMRUN01'; head -c 4096 /dev/urandom; } > "$work/v1/$g"
  size=$(stat -c %s "$work/truncated/$g")
  head -c $((size / 2)) "$work/truncated/$g" > "$work/half" && mv "$work/half" "$work/truncated/$g"
done

failures=0 rows=0
while IFS= read -r line; do
  [[ $line =~ ^\|\ ([0-9]+)\ \|\ \`([^\`]*)\`\ \|\ ([0-9]+)\ \|\ \`(.*)\`\ \|$ ]] || continue
  row=${BASH_REMATCH[1]} cmd=${BASH_REMATCH[2]} code=${BASH_REMATCH[3]} want=${BASH_REMATCH[4]}
  rows=$((rows + 1))
  tmp="$work/row$row" && mkdir -p "$tmp"
  cmd=${cmd//\{run\}/$run}; cmd=${cmd//\{restitution\}/$restitution}; cmd=${cmd//\{tmp\}/$tmp}
  cmd=${cmd//\{results\}/$work/results}; cmd=${cmd//\{foreign\}/$work/foreign}; cmd=${cmd//\{bad_toml\}/$work/bad.toml}; cmd=${cmd//\{bad_key\}/$work/badkey.toml}
  cmd=${cmd//\{garbage\}/$work/garbage}; cmd=${cmd//\{v1\}/$work/v1}; cmd=${cmd//\{truncated\}/$work/truncated}; cmd=${cmd//\{file\}/$work/file}
  (cd "$tmp" && eval "$cmd") > "$tmp/stdout" 2> "$tmp/stderr" < /dev/null
  got=$?
  problem=""
  [ "$got" -eq "$code" ] || problem="exit $got, expected $code"
  grep -qF -- "$want" "$tmp/stderr" || problem="$problem; stderr lacks '$want'"
  [ ! -f "$tmp/summary.txt" ] || problem="$problem; left a summary.txt"
  if [ -n "$problem" ]; then
    failures=$((failures + 1))
    echo "row $row FAILED ($cmd): $problem"; sed 's/^/    stderr: /' "$tmp/stderr" | head -5
  fi
done < "$table"
echo "$rows command lines tried, $failures failed"
[ "$rows" -ge 28 ] && [ "$failures" -eq 0 ]
