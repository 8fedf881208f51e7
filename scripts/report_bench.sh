#!/usr/bin/env bash
# The report's cost on a large mesh (issue 30): `delmesh make` and `delmesh
# report` on a generated 10^6-face mesh (best of 3 each), the page's size,
# and the seconds until the page is interactive in headless Chromium.
#   scripts/report_bench.sh [BUILD_DIR] [FACES]
set -euo pipefail
cd "$(dirname "$0")/.."
build=${1:-build}
faces=${2:-1000000}
delmesh=$build/app/delmesh
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
"$delmesh" generate bumpy-torus --faces "$faces" -o "$work/mesh.ply"
best() {  # best wall-clock seconds of 3 runs of "$@"
  local best=""
  for _ in 1 2 3; do
    local t0 t1
    t0=$(date +%s.%N)
    "$@" >/dev/null
    t1=$(date +%s.%N)
    best=$(echo "$t0 $t1 $best" | awk '{d = $2 - $1; if ($3 == "" || d < $3) print d; else print $3}')
  done
  echo "$best"
}
make_s=$(best "$delmesh" make "$work/mesh.ply" -o "$work/out.ply" -q --force)
report_s=$(best "$delmesh" report "$work/mesh.ply" -o "$work/report.html" -q --force)
size=$(stat -c %s "$work/report.html")
echo "faces $faces: make ${make_s} s, report ${report_s} s (ratio $(echo "$report_s $make_s" | awk '{printf "%.2f", $1 / $2}')), page $((size / 1000000)) MB"
"$delmesh" report "$work/mesh.ply" -o "$work/report.html" -q --force --json |
  /usr/bin/python3 -c 'import json, sys; r = json.load(sys.stdin)["report"]; print("seconds", r["seconds"])'
for _ in 1 2 3; do node web/measure_ready.mjs "$work/report.html"; done
echo "load average: $(cut -d' ' -f1-3 /proc/loadavg)"
