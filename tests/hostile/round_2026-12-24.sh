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
p "end_time = inf" $B/polydem-run "$(scene inf '[run]
end_time = inf
')" --out out
p "end_time = 1e400" $B/polydem-run "$(scene big '[run]
end_time = 1e400
')" --out out
p "seed = -1" $B/polydem-run "$(scene seedneg '[gas]
seed = -1
')" --out out
p "seed = 2^64" $B/polydem-run "$(scene seedbig '[gas]
seed = 18446744073709551616
')" --out out
p "n = 1e9 (memory)" $B/polydem-run "$(scene huge '[gas]
n = 1000000000
')" --out out
p "n = 2.5" $B/polydem-run "$(scene frac '[gas]
n = 2.5
')" --out out
p "n = \"20\" (string)" $B/polydem-run "$(scene str '[gas]
n = "20"
')" --out out
p "aspect = 0" $B/polydem-run "$(scene asp0 '[[particles]]
shape = "rectangle"
aspect = 0.0
')" --out out
p "particles = [] (none)" $B/polydem-run "$(scene nopart 'particles = []
')" --out out
p "shape = disc with aspect" $B/polydem-run "$(scene discasp '[[particles]]
shape = "disc"
aspect = 3.0
')" --out out
p "dt = -1" $B/polydem-run "$(scene dtneg '[integration]
dt = -1.0
')" --out out
p "dt = \"fast\"" $B/polydem-run "$(scene dtstr '[integration]
dt = "fast"
')" --out out
p "threads in scene 0" $B/polydem-run "$(scene thr0 '[integration]
threads = 0
')" --out out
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
