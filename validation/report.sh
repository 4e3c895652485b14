#!/usr/bin/env bash
# The validation report: the tables the validation cases write
# (BUILD/validation-NAME.md and their companions NAME.md.*.md) collected, in
# a fixed order, into one Markdown file.
#
#   report.sh collect BUILD OUT   writes OUT (the committed copy is
#                                 docs/VALIDATION_REPORT.md: the target
#                                 validation_report writes it)
#   report.sh check BUILD FILE    fails unless FILE holds the same tables as
#                                 BUILD's, row by row, with the columns that
#                                 time the run (wall time, ns per call,
#                                 speed-ups) left out: they vary from run to
#                                 run, everything else is reproducible.
set -euo pipefail
mode=${1:-} build=${2:-} file=${3:-}
[ -n "$mode" ] && [ -n "$build" ] && [ -n "$file" ] || { echo "usage: report.sh collect|check BUILD FILE" >&2; exit 2; }

# The cases of ctest -L validation -LE slow, in reading order.
cases=(overlap_box2d restitution_face restitution_vertex restitution_oblique restitution_extreme
       haff viscoelastic rotation paper_rectangles activity)

# A section with its figures: the PNGs are copied to IMAGES (when given) and
# the links point at images/validation/ beside the report.
section() {
  local md=$1 images=$2
  while IFS= read -r line; do
    if [[ $line =~ ^!\[(.*)\]\((validation-[^\)]*\.png)\)$ ]]; then
      local png=${BASH_REMATCH[2]}
      [ -n "$images" ] && [ -s "$build/$png" ] && cp "$build/$png" "$images/$png"
      echo "![${BASH_REMATCH[1]}](images/validation/$png)"
    else
      echo "$line"
    fi
  done < "$md"
}

collect() {
  local images=${1:-}
  echo "# Validation report"
  echo
  echo "What the validation cases measured, generated from their own tables by"
  echo "\`cmake --build build --target validation_report\` after \`ctest --test-dir build -L validation -LE slow\`"
  echo "(\`validation.report_in_step\` fails when this copy no longer matches what ctest produces)."
  echo "Each section is one ctest case; each row gives the expected value or reference, the measured one,"
  echo "the tolerance and the verdict. Wall times are of one run on a shared 2-core machine and vary;"
  echo "every other number is reproducible. What each case checks and why: [VALIDATION.md](VALIDATION.md)."
  for c in "${cases[@]}"; do
    local main="$build/validation-$c.md"
    [ -s "$main" ] || { echo "report.sh: $main is missing: run ctest --test-dir $build -L validation -LE slow first" >&2; exit 1; }
    echo
    echo "<!-- case: $c -->"
    echo
    section "$main" "$images"
    for extra in "$build/validation-$c.md".*.md; do
      [ -e "$extra" ] || continue
      echo
      section "$extra" "$images"
    done
  done
}

# Table rows with the timing columns blanked; one line per row.
masked_rows() {
  sed 's/\\|/\x01/g' | awk -F'|' '
    /^\|/ {
      if (!in_table) {  # a header row: find the timing columns
        in_table = 1; split("", timing)
        for (i = 2; i < NF; ++i) if ($i ~ /wall|ns\/call|ratio to polydem|speed-up/) timing[i] = 1
        print; next
      }
      line = "|"
      for (i = 2; i < NF; ++i) line = line ((i in timing) ? " (time) " : $i) "|"
      print line; next
    }
    { in_table = 0 }'
}

case $mode in
  collect)
    images=$(dirname "$file")/images/validation
    mkdir -p "$images"
    rm -f "$images"/validation-*.png  # only what this report shows
    collect "$images" > "$file.partial"
    mv "$file.partial" "$file"
    echo "report.sh: wrote $file (${#cases[@]} cases)"
    ;;
  check)
    [ -s "$file" ] || { echo "report.sh: $file is missing" >&2; exit 1; }
    fresh=$(mktemp)
    trap 'rm -f "$fresh"' EXIT
    collect > "$fresh"
    if ! diff <(masked_rows < "$file") <(masked_rows < "$fresh") > "$fresh.diff"; then
      echo "report.sh: $file no longer matches the validation tables in $build (timing columns aside):" >&2
      head -40 "$fresh.diff" >&2
      rm -f "$fresh.diff"
      echo "regenerate it: cmake --build $build --target validation_report, and commit it" >&2
      exit 1
    fi
    rm -f "$fresh.diff"
    echo "report.sh: $file matches the $build tables, $(masked_rows < "$file" | wc -l) rows (timing columns aside)"
    ;;
  *) echo "report.sh: unknown mode '$mode'; allowed: collect, check" >&2; exit 2 ;;
esac
