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
  nodejs chromium
)
# npm: Debian's package, unless the nodejs installed (e.g. NodeSource's)
# brings its own, which Debian's would conflict with.
command -v npm >/dev/null || packages+=(npm)
# The report page's viewer (three.js) and the browser test's driver
# (playwright-core), pinned by web/package-lock.json; skipped when in place.
web_deps() {
  local dir
  dir="$(dirname "$0")/../web"
  if [ -f "$dir/node_modules/.package-lock.json" ] &&
     cmp -s <(grep -v '"name"' "$dir/package-lock.json" | sed -n '/"node_modules\//,$p') \
            <(grep -v '"name"' "$dir/node_modules/.package-lock.json" | sed -n '/"node_modules\//,$p'); then
    echo "deps: web/node_modules up to date"
  else
    echo "deps: npm ci in web/"
    (cd "$dir" && npm ci --no-audit --no-fund)
  fi
}
missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -eq 0 ]; then
  echo "deps: all ${#packages[@]} packages present"
  web_deps
  exit 0
fi
echo "deps: installing ${missing[*]}"
SUDO=""
[ "$(id -u)" -eq 0 ] || SUDO="sudo"
export DEBIAN_FRONTEND=noninteractive
$SUDO apt-get update -qq
$SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}"
web_deps
