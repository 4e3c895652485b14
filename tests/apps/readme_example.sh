#!/usr/bin/env bash
# The README's example program (extracted from README.md at configure time)
# runs and prints physics: the gas cools (0 < E/E0 < 1) through collisions,
# and the face-on impact rebounds with 0 < e_n < 1 and keeps the energy that
# momentum conservation and e_n's definition give for equal bodies, one at
# rest, meeting centrally without spin: (1 + e_n^2) / 2 (to 1e-5).
# usage: readme_example.sh PROGRAM
set -euo pipefail
out=$("$1")
echo "$out"
echo "$out" | awk '
  /^t = / { for (i = 1; i <= NF; ++i) { if ($i == "E/E0") e = $(i + 2); if ($i == "collisions") c = $(i - 1) }
            gas = 1; if (!(e > 0 && e < 1 && c > 0)) { print "gas: E/E0 " e ", collisions " c; bad = 1 } }
  /^face on:/ { en = $5; sub(",", "", en); kept = $8; imp = 1
            if ($9 != "(rebound)") { print "impact outcome " $9; bad = 1 }
            d = kept - (1 + en * en) / 2; if (d < 0) d = -d
            if (!(en > 0 && en < 1) || d > 1e-5) { print "impact: e_n " en ", kept " kept ", (1 + e_n^2)/2 = " (1 + en * en) / 2; bad = 1 } }
  END { if (!gas || !imp) { print "a line is missing"; bad = 1 }; exit bad }'
