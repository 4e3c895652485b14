#!/usr/bin/env bash
# One gas over MPI ranks against the host's ceiling, measured in the same
# run: the paper's dilute gas (bench_ranks, brute force or activity-aware,
# one thread per rank) on 1 rank alone, two 1-rank runs side by side (the ceiling: what
# two cores give two independent runs here), and 2 ranks; REPEATS times,
# medians. Efficiency = (2-rank speed / 1-rank speed) / ceiling.
#   apps/bench/ranks.sh BENCH_RANKS N|SCENE.toml STEPS [REPEATS] [GAMMA_N] [WARM-UP STEPS] [STEPPING] [STATE FILE]
#                       [SETTLE STEPS] [BALANCER on|off]
# (with a state file, every run starts from it: the first writes it after
# the warm-up when it does not exist; then each run steps SETTLE steps
# untimed before the timed ones; BALANCER off keeps the first split;
# bench_ranks)
# (the warm-up is not timed; one that holds a list build lets the ranks'
# measured work set the cuts: DomainParams::work_imbalance_limit)
set -euo pipefail
bench=$1 n=$2 steps=$3 repeats=${4:-3} gamma=${5:-1} warm=${6:-100} stepping=${7:-brute_force} state=${8:--}
settle=${9:-0} balancer=${10:-on}
mpi() { mpirun --allow-run-as-root --bind-to none -np "$@"; }
rate() { sed -n 's/.* \([0-9.e+]*\) particle-steps\/s.*/\1/p'; }
tmp=$(mktemp -d)
# The state first, on 2 ranks, so that no timed run includes the warm-up.
if [ "$state" != - ] && [ ! -f "$state" ]; then mpi 2 "$bench" "$n" 1 1 "$gamma" "$warm" "$stepping" "$state" > /dev/null; fi
one=() two=() ceil=() eff=()
for r in $(seq "$repeats"); do
  a=$(mpi 1 "$bench" "$n" "$steps" 1 "$gamma" "$warm" "$stepping" "$state" "$settle" "$balancer" | tee -a "$tmp/log" | rate)
  mpi 1 "$bench" "$n" "$steps" 1 "$gamma" "$warm" "$stepping" "$state" "$settle" "$balancer" > "$tmp/b1" & p1=$!
  mpi 1 "$bench" "$n" "$steps" 1 "$gamma" "$warm" "$stepping" "$state" "$settle" "$balancer" > "$tmp/b2" & p2=$!
  wait $p1 $p2
  b1=$(rate < "$tmp/b1") b2=$(rate < "$tmp/b2")
  cat "$tmp/b1" "$tmp/b2" >> "$tmp/log"
  c=$(mpi 2 "$bench" "$n" "$steps" 1 "$gamma" "$warm" "$stepping" "$state" "$settle" "$balancer" | tee -a "$tmp/log" | rate)
  one+=("$a") two+=("$c")
  ceil+=("$(awk -v a="$a" -v x="$b1" -v y="$b2" 'BEGIN { print (x + y) / a }')")
  eff+=("$(awk -v a="$a" -v c="$c" -v x="$b1" -v y="$b2" 'BEGIN { print (c / a) / ((x + y) / a) }')")
  echo "repeat $r: 1 rank $a, side by side $b1 + $b2, 2 ranks $c particle-steps/s"
done
median() { printf '%s\n' "$@" | sort -g | awk '{ v[NR] = $1 } END { print (NR % 2) ? v[(NR + 1) / 2] : (v[NR / 2] + v[NR / 2 + 1]) / 2 }'; }
echo "N = $n, $steps steps after $warm (state $state, settle $settle, balancer $balancer), $repeats repeats (medians):"
echo "  1 rank $(median "${one[@]}") particle-steps/s; 2 ranks $(median "${two[@]}") ($(awk -v a="$(median "${one[@]}")" -v c="$(median "${two[@]}")" 'BEGIN { printf "%.2f", c / a }')x)"
echo "  host ceiling (two 1-rank runs side by side over one alone) $(median "${ceil[@]}")x"
echo "  2 ranks' efficiency against the ceiling $(median "${eff[@]}")"
grep "ranks 2" "$tmp/log" | tail -1 | sed 's/^/  last 2-rank run: /'
rm -rf "$tmp"
