#!/usr/bin/env bash
# A/B comparison of two builds of a benchmark program on this machine, in
# one run: the old and the new binary alternate, `rounds` times each, and
# every variant line ("<name>  <rate> particle-steps/s ... state <hash>",
# or "<name> <rate> simulated s per wall s ...")
# is summarised as the median rate of each, the ratio new/old and whether
# the state hashes agree.
#
# Usage: apps/bench/ab.sh OLD_BINARY NEW_BINARY ROUNDS [benchmark arguments...]
# e.g.   apps/bench/ab.sh /tmp/old/build/apps/bench/bench_gas build/apps/bench/bench_gas 5 3000 2000 1
set -euo pipefail
old=$1 new=$2 rounds=$3
shift 3
out=$(mktemp -d)
trap 'rm -rf "$out"' EXIT
for ((r = 1; r <= rounds; ++r)); do
  for side in old new; do
    bin=$old
    [ "$side" = new ] && bin=$new
    "$bin" "$@" > "$out/$side.$r.txt" 2>&1
  done
done
# name|side|rate|hash, one row per variant line and round.
for f in "$out"/*.txt; do
  side=$(basename "$f" | cut -d. -f1)
  awk -v side="$side" '
    /^CPUs alone/ { next }
    match($0, /[0-9.]+(e[+-][0-9]+)? (particle-steps\/s|simulated s per wall s)/) {
      name = substr($0, 1, RSTART - 1); sub(/[ \t]+$/, "", name)
      split(substr($0, RSTART, RLENGTH), w, " ")
      hash = "-"; if (match($0, /state [0-9a-f]+/)) hash = substr($0, RSTART + 6, RLENGTH - 6)
      print name "|" side "|" w[1] "|" hash
    }' "$f"
done > "$out/rows"
printf '%-52s %12s %12s %7s  %s\n' variant "old median" "new median" new/old "state hashes"
cut -d'|' -f1 "$out/rows" | awk '!seen[$0]++' | while IFS= read -r name; do
  med() { grep -F "$name|$1|" "$out/rows" | awk -F'|' -v n="$name" '$1 == n {print $3}' | sort -g |
          awk '{v[NR] = $1} END {if (NR == 0) print "nan"; else if (NR % 2) print v[(NR + 1) / 2]; else print (v[NR / 2] + v[NR / 2 + 1]) / 2}'; }
  hashes() { awk -F'|' -v n="$name" -v s="$1" '$1 == n && $2 == s {print $4}' "$out/rows" | sort -u | tr '\n' ' '; }
  o=$(med old) n=$(med new)
  ho=$(hashes old) hn=$(hashes new)
  same=$([ "$ho" = "$hn" ] && echo "same ($ho)" || echo "DIFFER: old $ho/ new $hn")
  printf '%-52s %12.4g %12.4g %7.3f  %s\n' "$name" "$o" "$n" "$(awk -v a="$n" -v b="$o" 'BEGIN {print a / b}')" "$same"
done
