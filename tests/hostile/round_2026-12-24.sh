#!/usr/bin/env bash
# A hostile round (2026-12-24), programs side: each probe prints the exit code, the first line of
# stderr and whether a summary.txt was left. Not a test: its findings became tests.
# Run: bash tests/hostile/round_2026-12-24.sh [BUILD_DIR]
B=$(cd "${1:-build}/apps" && pwd)
W=$(mktemp -d /tmp/hostile.XXXX)
cd "$W"
base='[gas]
n = 20
[run]
end_time = 0.01
'
p() {  # name, then the command
  local name=$1; shift
  rm -rf "$W/out"
  timeout 60 "$@" > "$W/o.txt" 2> "$W/e.txt" < /dev/null
  local rc=$?
  local left=no; [ -e "$W/out/summary.txt" ] && left=yes
  printf '%-42s | exit %3s | summary %-3s | %s\n' "$name" "$rc" "$left" "$(grep -v '^$' "$W/e.txt" | head -1 | cut -c1-170)"
}
scene() { printf '%s' "$2" > "$W/$1.toml"; echo "$W/$1.toml"; }
p "scene with UTF-8 BOM" $B/polydem-run "$(scene bom "$(printf '\xef\xbb\xbf')$base")" --out out
p "scene with CRLF" $B/polydem-run "$(scene crlf "$(printf '[gas]\r\nn = 20\r\n[run]\r\nend_time = 0.01\r\n')")" --out out
p "scene with NUL byte" $B/polydem-run "$(scene nul "$(printf '[gas]\nn = 20')$(printf '\x01')")" --out out
p "scene is a directory" $B/polydem-run "$W" --out out
mkfifo "$W/fifo.toml"; p "scene is a FIFO (nobody writes)" $B/polydem-run "$W/fifo.toml" --out out
p "scene is /dev/zero" $B/polydem-run /dev/zero --out out
ln -s loop1.toml "$W/loop2.toml"; ln -s loop2.toml "$W/loop1.toml"; p "scene is a symlink loop" $B/polydem-run "$W/loop1.toml" --out out
p "key repeated" $B/polydem-run "$(scene dup "$base
[gas]
n = 30
")" --out out
# Scene-file probes: name | file | text (\n: a line break).
while IFS='|' read -r name file text; do
  p "$name" $B/polydem-run "$(scene "$file" "$(printf '%b' "$text")")" --out out
done <<'PROBES'
end_time = inf|inf|[run]\nend_time = inf
end_time = 1e400|big|[run]\nend_time = 1e400
seed = -1|seedneg|[gas]\nseed = -1
seed = 2^64|seedbig|[gas]\nseed = 18446744073709551616
n = 1e9 (memory)|huge|[gas]\nn = 1000000000
n = 2.5|frac|[gas]\nn = 2.5
n = "20" (string)|str|[gas]\nn = "20"
aspect = 0|asp0|[[particles]]\nshape = "rectangle"\naspect = 0.0
particles = [] (none)|nopart|particles = []
shape = disc with aspect|discasp|[[particles]]\nshape = "disc"\naspect = 3.0
dt = -1|dtneg|[integration]\ndt = -1.0
dt = "fast"|dtstr|[integration]\ndt = "fast"
threads in scene 0|thr0|[integration]\nthreads = 0
PROBES
p "--out with newline in name" $B/polydem-run --out "$(printf 'out\nx')"
p "--out /dev/null" $B/polydem-run --out /dev/null
p "--threads 1.5" $B/polydem-run --threads 1.5 --out out
p "--threads '' (empty)" $B/polydem-run --threads '' --out out
p "--status on a file" $B/polydem-run --status --out "$W/bom.toml"
p "two scene files" $B/polydem-run "$W/bom.toml" "$W/crlf.toml" --out out
p "restitution --gamma 1,,2" $B/polydem-restitution --gamma "1,,2"
p "restitution --samples 1e9" $B/polydem-restitution --samples 1000000000
p "restitution --shape-a disc:-1" $B/polydem-restitution --shape-a disc:-1
p "restitution --shape-a rect:" $B/polydem-restitution --shape-a rect:
p "restitution --time-limit 1e300" $B/polydem-restitution --time-limit 1e300
printf 'scenes = []\nseeds = [1]\n' > "$W/sw_empty.toml"
p "sweep scenes = []" $B/polydem-sweep "$W/sw_empty.toml" --out out
printf 'scenes = ["%s"]\nseeds = []\n' "$W/crlf.toml" > "$W/sw_noseeds.toml"
p "sweep seeds = []" $B/polydem-sweep "$W/sw_noseeds.toml" --out out
printf 'scenes = ["%s", "%s"]\nseeds = [1]\n' "$W/crlf.toml" "$W/crlf.toml" > "$W/sw_twice.toml"
p "sweep scene listed twice" $B/polydem-sweep "$W/sw_twice.toml" --out out
printf 'scenes = ["%s"]\nseeds = [1, 1]\n' "$W/crlf.toml" > "$W/sw_seedtwice.toml"
p "sweep seed listed twice" $B/polydem-sweep "$W/sw_seedtwice.toml" --out out
printf 'scenes = ["%s"]\nseeds = [%s]\n' "$W/crlf.toml" "$(seq -s, 1 200000)" > "$W/sw_many.toml"
p "sweep 200000 seeds" $B/polydem-sweep "$W/sw_many.toml" --out out
printf 'scenes = ["../../../../etc/passwd"]\nseeds = [1]\n' > "$W/sw_passwd.toml"
p "sweep scene /etc/passwd" $B/polydem-sweep "$W/sw_passwd.toml" --out out
rm -rf "$W"
