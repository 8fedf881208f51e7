#!/usr/bin/env bash
# One command for a fresh Debian 12 machine: install what is needed, build in
# Release, run the built-in demo (a coarse torus knot made Delaunay).
#   scripts/setup.sh             deps + build + demo
#   scripts/setup.sh --deps-only only the apt step
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/deps.sh
[ "${1:-}" = "--deps-only" ] && exit 0
cmake -S . -B build -G Ninja -DCMAKE_BUILD_TYPE=Release -DDELMESH_BUILD_TESTS=OFF -DDELMESH_BUILD_BENCH=OFF
cmake --build build -j"$(nproc)"
echo
echo "== delmesh make (built-in demo) =="
build/app/delmesh make
echo
echo "Built build/app/delmesh; the demo wrote delmesh-demo.obj. Try: build/app/delmesh --help"
