#!/bin/sh
# The time-step study of the strongly damped gas (docs/TIME_STEP.md): every
# sweep in data/sweeps/dt_study/ (an integrator at one dt; each the rods
# d = 1 and d = 5, 3 seeds), then the comparison of each with the t_c/200
# runs (Gear and Verlet; Euler, first order, is not run there), written to
# OUT/dt_study.md and OUT/dt_study.csv.
#
# Usage: validation/dt_study.sh BUILD OUT [RANKS [SWEEPS REFERENCE_K TIMES]]
#   BUILD  the build folder (holding apps/polydem-sweep)
#   OUT    where the sweeps' folders go (created; a killed study resumes:
#          the sweeps pick up their finished members and checkpoints)
#   RANKS  MPI ranks per sweep (default 1: no mpirun)
#   SWEEPS, REFERENCE_K, TIMES  another study: its folder of INTEGRATOR_tcK
#          sweeps, the K of its references and its comparison times [s]
#          (e.g. data/sweeps/dt_study_metre 50 5,15,50,100,150; default
#          data/sweeps/dt_study 200 0.1,0.3,1,2,5)
# Variants run cheapest last, the references (smallest dt) first, so that a
# study cut short still has what the others are compared with.
set -eu
build=$1
out=$2
ranks=${3:-1}
here=$(cd "$(dirname "$0")" && pwd)
sweeps=${4:-"$here/../data/sweeps/dt_study"}
ref_k=${5:-200}
times=${6:-0.1,0.3,1,2,5}
[ -d "$sweeps" ] || { echo "dt_study: SWEEPS '$sweeps' is not a folder" >&2; exit 2; }
mkdir -p "$out"
for k in 200 100 50 25 20 15 10; do
  for integ in verlet gear euler; do
    v="${integ}_tc$k"
    [ -f "$sweeps/$v.toml" ] || continue
    echo "dt_study: $v"
    if [ "$ranks" -gt 1 ]; then
      mpirun --allow-run-as-root --oversubscribe -np "$ranks" "$build/apps/polydem-sweep" --quiet \
        --out "$out/$v" "$sweeps/$v.toml" || echo "dt_study: $v exited with $?"
    else
      "$build/apps/polydem-sweep" --quiet --out "$out/$v" "$sweeps/$v.toml" || echo "dt_study: $v exited with $?"
    fi
  done
done
python3 "$here/dt_study.py" "$out" "$ref_k" --times "$times"
