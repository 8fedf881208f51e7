#!/usr/bin/env bash
# The report's cost on large meshes (issue 30): for each generated family at
# FACES faces, `delmesh make` and `delmesh report` (best of 3 each), the
# page's size, and the seconds until the page is interactive in headless
# Chromium (best of 2; web/measure_ready.mjs). One Markdown row per mesh.
#   scripts/report_bench.sh [BUILD_DIR] [FACES] [FAMILY...]
#   default: build 1000000 bumpy-torus torus-knot noisy-sphere planar-random
set -euo pipefail
cd "$(dirname "$0")/.."
build=${1:-build}
faces=${2:-1000000}
shift $(( $# < 2 ? $# : 2 ))
families=("$@")
[ ${#families[@]} -gt 0 ] || families=(bumpy-torus torus-knot noisy-sphere planar-random)
delmesh=$build/app/delmesh
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
best() {  # best wall-clock seconds of $1 runs of the rest
  local runs=$1 best=""
  shift
  for _ in $(seq "$runs"); do
    local t0 t1
    t0=$(date +%s.%N)
    "$@" >/dev/null
    t1=$(date +%s.%N)
    best=$(echo "$t0 $t1 $best" | awk '{d = $2 - $1; if ($3 == "" || d < $3) print d; else print $3}')
  done
  echo "$best"
}
echo "| mesh | faces | make (s) | report (s) | report / make | make_delaunay in report (s) | layers (s) | writing (s) | page (MB) | interactive (s) |"
echo "|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|"
for family in "${families[@]}"; do
  mesh=$work/$family.ply
  "$delmesh" generate "$family" --faces "$faces" -o "$mesh" 2>/dev/null
  make_s=$(best 3 "$delmesh" make "$mesh" -o "$work/out.ply" -q --force)
  report_s=$(best 3 "$delmesh" report "$mesh" -o "$work/report.html" -q --force)
  parts=$("$delmesh" report "$mesh" -o "$work/report.html" -q --force --json |
    /usr/bin/python3 -c 'import json, sys; r = json.load(sys.stdin)["report"]; s = r["seconds"]; print(r["input"]["faces"], "%.3f %.3f %.3f" % (s["make"], s["layers"], s["write"]))')
  read -r n make_in layers write <<< "$parts"
  size=$(stat -c %s "$work/report.html")
  ready=""
  for _ in 1 2; do
    r=$(node web/measure_ready.mjs "$work/report.html" |
      /usr/bin/python3 -c 'import json, sys; print(json.load(sys.stdin)["ready_seconds"])')
    ready=$(echo "$r $ready" | awk '{if ($2 == "" || $1 < $2) print $1; else print $2}')
  done
  echo "| $family | $n | $(printf %.2f "$make_s") | $(printf %.2f "$report_s") | $(echo "$report_s $make_s" | awk '{printf "%.1f", $1 / $2}') | $make_in | $layers | $write | $((size / 1000000)) | $ready |"
done
echo
echo "load average: $(cut -d' ' -f1-3 /proc/loadavg)"
