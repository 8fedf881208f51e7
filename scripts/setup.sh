#!/usr/bin/env bash
# One command for a fresh Debian 12 machine: install what is needed, build in
# Release with the Python module, install the module for /usr/bin/python3
# (under /usr/local), run the built-in demo (a coarse torus knot made Delaunay).
#   scripts/setup.sh             deps + build + demo
#   scripts/setup.sh --deps-only only the apt step
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/deps.sh
[ "${1:-}" = "--deps-only" ] && exit 0
# Debian's python3 looks in /usr/local/lib/python3.X/dist-packages (not in
# /usr/local/lib/python3/dist-packages, which is the /usr layout).
pyver=$(/usr/bin/python3 -c 'import sys; print(f"{sys.version_info[0]}.{sys.version_info[1]}")')
cmake -S . -B build -G Ninja -DCMAKE_BUILD_TYPE=Release -DDELMESH_BUILD_TESTS=OFF -DDELMESH_BUILD_BENCH=OFF \
  -DDELMESH_PYTHON=ON -DPython3_EXECUTABLE=/usr/bin/python3 \
  -DDELMESH_PYTHON_INSTALL_DIR="lib/python${pyver}/dist-packages"
cmake --build build -j"$(nproc)"
SUDO=""
[ "$(id -u)" -eq 0 ] || SUDO="sudo"
$SUDO cmake --install build --component python --prefix /usr/local
(cd / && /usr/bin/python3 -c 'import delmesh; print(f"import delmesh: {delmesh.__file__} ({delmesh.__version__})")')
echo
echo "== delmesh make (built-in demo) =="
build/app/delmesh make
echo
echo "Built build/app/delmesh; the demo wrote delmesh-demo.obj. Try: build/app/delmesh --help"
echo "Installed the Python module: /usr/bin/python3 -c 'import delmesh; help(delmesh)' (docs/python.md)"
