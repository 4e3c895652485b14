#!/usr/bin/env bash
# Runs every row of bad_command_lines.md and checks exit code, message and
# that no complete-looking output was left. usage: bad_command_lines.sh RUN RESTITUTION TABLE WORK_DIR
set -uo pipefail
run=$1 restitution=$2 table=$3 work=$4
rm -rf "$work" && mkdir -p "$work"
# Fixtures.
mkdir -p "$work/results" && echo done > "$work/results/summary.txt" && echo "time_s" > "$work/results/energy.csv"
printf '[gas]\nn = \n' > "$work/bad.toml"
printf 'name = "x"\n[gas]\nparticles = 3\n' > "$work/badkey.toml"
mkdir -p "$work/garbage" && head -c 4096 /dev/urandom > "$work/garbage/checkpoint.bin"
# A checkpoint of the first format: its magic number, then anything.
mkdir -p "$work/v1" && { printf 'PDMRUN01'; head -c 4096 /dev/urandom; } > "$work/v1/checkpoint.bin"
echo "plain file" > "$work/file"
# A real checkpoint cut in half: run the kill-test scene briefly.
mkdir -p "$work/truncated"
printf '[gas]\nn = 50\n[run]\nend_time = 50.0\ncheckpoint_every = 0.01\n[observe]\nquantities = ["energy"]\n' > "$work/ck.toml"
"$run" "$work/ck.toml" --out "$work/truncated" --force --quiet > /dev/null 2>&1 &
pid=$!
for _ in $(seq 100); do [ -f "$work/truncated/checkpoint.bin" ] && break; sleep 0.05; done
kill -9 $pid 2> /dev/null; wait $pid 2> /dev/null
size=$(stat -c %s "$work/truncated/checkpoint.bin")
head -c $((size / 2)) "$work/truncated/checkpoint.bin" > "$work/half" && mv "$work/half" "$work/truncated/checkpoint.bin"

failures=0 rows=0
while IFS= read -r line; do
  [[ $line =~ ^\|\ ([0-9]+)\ \|\ \`([^\`]*)\`\ \|\ ([0-9]+)\ \|\ \`(.*)\`\ \|$ ]] || continue
  row=${BASH_REMATCH[1]} cmd=${BASH_REMATCH[2]} code=${BASH_REMATCH[3]} want=${BASH_REMATCH[4]}
  rows=$((rows + 1))
  tmp="$work/row$row" && mkdir -p "$tmp"
  cmd=${cmd//\{run\}/$run}; cmd=${cmd//\{restitution\}/$restitution}; cmd=${cmd//\{tmp\}/$tmp}
  cmd=${cmd//\{results\}/$work/results}; cmd=${cmd//\{bad_toml\}/$work/bad.toml}; cmd=${cmd//\{bad_key\}/$work/badkey.toml}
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
