#!/usr/bin/env bash
# Installs the Debian 12 packages delmesh needs to build, test and benchmark.
# Skips apt entirely when everything is already installed.
set -euo pipefail
packages=(
  build-essential cmake ninja-build git python3
  libeigen3-dev libgmp-dev libfmt-dev libtbb-dev libfast-float-dev
  libcli11-dev nlohmann-json3-dev libgtest-dev libbenchmark-dev libspectra-dev libcgal-dev
  clang libclang-rt-14-dev hyperfine time ccache
  pybind11-dev python3-dev python3-numpy python3-scipy python3-meshio python3-pytest
)
missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -eq 0 ]; then
  echo "deps: all ${#packages[@]} packages present"
  exit 0
fi
echo "deps: installing ${missing[*]}"
SUDO=""
[ "$(id -u)" -eq 0 ] || SUDO="sudo"
export DEBIAN_FRONTEND=noninteractive
$SUDO apt-get update -qq
$SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}"
