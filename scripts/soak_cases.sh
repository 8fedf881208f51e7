#!/usr/bin/env bash
# The forked soak (issue 28; scripts/soak.sh is the gtest one): delmesh_soak (bench/soak.cpp) over generated meshes, every family,
# random seeds, noise, near-ties and wild scales, through make_delaunay
# (default, preserve_geometry, a feature threshold) and repair on damaged
# meshes; each case in a child process with a time limit. Not in CI: it
# takes minutes. Numbers go to docs/reliability.md by hand.
#
#   scripts/soak_cases.sh [CASES] [SEED]     default 10000 cases, seed 1
#
# Environment: DELMESH_SOAK_BUILD (build folder, default <repo>/build-soak),
# DELMESH_SOAK_TIMEOUT (seconds per case, default 60), DELMESH_SOAK_MODES
# (default make,preserve,feature,repair). Exits non-zero if a case failed its
# checks, crashed or ran over the limit.
set -euo pipefail
cases=${1:-10000}
seed=${2:-1}
here=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)
root=$(dirname "$here")
build=${DELMESH_SOAK_BUILD:-$root/build-soak}
launcher=()
if command -v ccache >/dev/null; then
  export CCACHE_BASEDIR="$root" CCACHE_NOHASHDIR=1
  launcher=(-DCMAKE_CXX_COMPILER_LAUNCHER=ccache)
fi
cmake -S "$root" -B "$build" -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo "${launcher[@]}" \
  -DDELMESH_ENABLE_ASSERTS=ON -DDELMESH_BUILD_BENCH=ON -DDELMESH_BUILD_TESTS=OFF >/dev/null
cmake --build "$build" --target delmesh_soak -j "${DELMESH_SOAK_JOBS:-2}"
nice -n 10 "$build/bench/delmesh_soak" --cases "$cases" --seed "$seed" \
  --timeout "${DELMESH_SOAK_TIMEOUT:-60}" --modes "${DELMESH_SOAK_MODES:-make,preserve,feature,repair}"
