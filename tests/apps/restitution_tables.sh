#!/usr/bin/env bash
# polydem-restitution's tables as a user reads them: no NaN or inf in any
# output (an undefined e_t is an empty CSV field and "-" in text and
# Markdown), the CSV's numbers parse back, and the physics of the two limits:
# without damping a face-on impact of two rectangles gives back all its energy
# (e_n = 1 and E_T/E_T0 = 1 to 2e-6: 1e-6 measured at the default dt = 1e-6 s; the area law is not exactly conservative, docs/MODEL.md); with damping e_n < 1, and the lab and
# centre-of-mass energy ratios agree for equal bodies hitting head on.
# Usage: restitution_tables.sh POLYDEM_RESTITUTION WORK_DIR
set -euo pipefail
app=$1 work=$2
rm -rf "$work" && mkdir -p "$work"
"$app" --gamma 0,10 --config face-long,vertex-face --csv "$work/t.csv" --md "$work/t.md" > "$work/t.txt"
fail() { echo "restitution_tables: $*" >&2; exit 1; }
for f in t.txt t.csv t.md; do
  if grep -qiE '(^|[^a-z])(nan|inf)([^a-z]|$)' "$work/$f"; then fail "$f holds a NaN or inf: $(grep -iE 'nan|inf' "$work/$f" | head -1)"; fi
done
[ "$(wc -l < "$work/t.csv")" -eq 5 ] || fail "t.csv should hold a header and 4 rows"
awk -F, 'NR > 1 {
  for (i = 1; i <= NF; ++i) if ($i != "" && $i !~ /^"/ && $i !~ /^[a-z-]+$/ && ($i + 0 != $i + 0)) { print "field " i " unreadable: " $i; bad = 1 }
  en = $4 + 0; er = $6 + 0; ecm = $17 + 0
  if ($1 == 0 && $3 == "face-long" && (en < 1 - 2e-6 || en > 1 + 2e-6 || er < 1 - 2e-6 || er > 1 + 2e-6)) { print "elastic face-on: e_n " en ", E_T/E_T0 " er; bad = 1 }
  if ($1 == 10 && !(en > 0 && en < 1)) { print "damped " $3 ": e_n " en " not in (0, 1)"; bad = 1 }
  if ($1 == 10 && $3 == "face-long" && (ecm - er > 1e-12 || er - ecm > 1e-12)) { print "head-on: lab " er " vs cm " ecm; bad = 1 }
  if ($5 != "" && $3 != "random") { print $3 ": e_t " $5 " should be undefined (no tangential velocity)"; bad = 1 }
} END { exit bad }' "$work/t.csv" || fail "a row breaks the physics above (t.csv)"
grep -q '| - |' "$work/t.md" || fail "t.md does not mark the undefined e_t with -"
echo "restitution_tables: 4 rows, no NaN, elastic and damped limits hold"
