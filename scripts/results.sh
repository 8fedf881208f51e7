#!/usr/bin/env bash
# Regenerates docs/results.md: `delmesh table` on every mesh in ../shared/meshes
# (Table 1's columns plus the Metro-style error) next to the paper's rows, then
# (scripts/results_extra.py) the geometry-preserving mode against the reference
# implementations, the feature-threshold trade-off (and docs/feature_tradeoff.svg)
# and the boundary split point, and (scripts/tolerance_table.py) vertices against
# make --tolerance. A few minutes on 2 cores; runs one job at a time.
#   scripts/results.sh [BUILD_DIR]     (default: build, as made by scripts/setup.sh)
set -euo pipefail
cd "$(dirname "$0")/.."
build=${1:-build}
meshes=../shared/meshes
[ -d "$meshes" ] || { echo "results: $meshes not found" >&2; exit 2; }
if [ ! -x "$build/app/delmesh" ]; then
  cmake -S . -B "$build" -G Ninja -DCMAKE_BUILD_TYPE=Release -DDELMESH_BUILD_TESTS=OFF -DDELMESH_BUILD_BENCH=OFF
  cmake --build "$build" -j"$(nproc)" --target delmesh_app
fi
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
# cow.obj has a pinched vertex and is refused (exit 2); every other mesh is reported.
files=$(cd "$meshes" && ls *.obj *.off *.ply coarse/*.off | grep -v '^cow.obj$')
# Geometry alone, as the paper's Table 1 (make keeps seams fixed otherwise).
(cd "$meshes" && "$OLDPWD/$build/app/delmesh" table $files --format json --surface-report --drop-attributes) > "$tmp/table.json"
python3 scripts/results_extra.py run "$build/app/delmesh" "$meshes" "$tmp" > "$tmp/extra.json"
python3 scripts/results_extra.py svg "$tmp/extra.json" docs/feature_tradeoff.svg
python3 scripts/results.py "$tmp/table.json" "$(git rev-parse --short HEAD)" "$tmp/extra.json" > "$tmp/results.md"
python3 scripts/tolerance_table.py "$build/app/delmesh" "$meshes" "$(git rev-parse --short HEAD)" >> "$tmp/results.md"
mv "$tmp/results.md" docs/results.md
echo "wrote docs/results.md and docs/feature_tradeoff.svg"
