#!/usr/bin/env bash
# Packages an already-built tree with `cpack -G DEB`, installs the package with
# apt-get, uses what it installed (the program, the man page, the CMake
# package, the Python module when built) and removes it again, also on failure.
#   scripts/package_test.sh [BUILD_DIR]      default: build-test (scripts/test.sh)
# Changes nothing it did not add: skips, with a message and exit 0, when it
# cannot install (not root and no passwordless sudo, no dpkg-deb or apt-get),
# when a delmesh package is already installed, when a file of the package is
# already on the system, or when apt would have to install other packages too.
set -euo pipefail
cd "$(dirname "$0")/.."
build=${1:-build-test}
skip() { echo "package test skipped: $*"; exit 0; }

for tool in dpkg-deb dpkg-query apt-get cpack; do
  command -v "$tool" >/dev/null || skip "$tool not found"
done
if [ "$(id -u)" -eq 0 ]; then
  as_root=()
elif command -v sudo >/dev/null && sudo -n true 2>/dev/null; then
  as_root=(sudo -n)
else
  skip "installing needs root or passwordless sudo"
fi
[ -f "$build/CMakeCache.txt" ] || { echo "no build tree in $build" >&2; exit 1; }

# One run at a time on a machine (several checkouts may run their tests).
if command -v flock >/dev/null && exec 9>>/tmp/delmesh-package-test.lock; then
  flock -w 1800 9 || { echo "package test: another run holds /tmp/delmesh-package-test.lock" >&2; exit 1; }
fi

status=$(dpkg-query -W -f='${db:Status-Abbrev}' delmesh 2>/dev/null || true)
case "$status" in
  "" | "un "*) ;;
  *) skip "a delmesh package is already on this machine (dpkg status '$status'); it is left alone" ;;
esac

rm -f "$build"/delmesh_*.deb
(cd "$build" && cpack -G DEB) > "$build/cpack.log" 2>&1 || { cat "$build/cpack.log"; exit 1; }
debs=("$build"/delmesh_*_*.deb)
if [ ${#debs[@]} -ne 1 ] || [ ! -f "${debs[0]}" ]; then
  echo "cpack made no single delmesh_*.deb in $build" >&2; exit 1
fi
deb=$(realpath "${debs[0]}")
echo "built $(basename "$deb") ($(du -h "$deb" | cut -f1))"

files=$(dpkg-deb --fsys-tarfile "$deb" | tar -t | grep -v '/$' | sed 's|^\./|/|')
present=()
for f in $files; do
  if [ -e "$f" ] || [ -L "$f" ]; then present+=("$f"); fi
done
[ ${#present[@]} -eq 0 ] || skip "would overwrite files that are not ours: ${present[*]}"
extra=$(apt-get install --simulate --no-install-recommends "$deb" 2>/dev/null | awk '/^Inst / && $2 != "delmesh" { print $2 }')
[ -z "$extra" ] || skip "apt would also install ${extra//$'\n'/ }: install them first"

work=$(mktemp -d)
installed=0
cleanup() {
  local rc=$?
  if [ "$installed" = 1 ]; then
    if "${as_root[@]}" dpkg --purge delmesh > "$work/purge.log" 2>&1; then
      echo "removed the delmesh package"
      for f in $files; do
        if [ -e "$f" ]; then echo "left behind after the purge: $f" >&2; rc=1; fi
      done
    else
      cat "$work/purge.log"; echo "could not remove the delmesh package: dpkg --purge delmesh" >&2; rc=1
    fi
  fi
  rm -rf "$work"
  echo "package stage: ${SECONDS} s"
  exit "$rc"
}
trap cleanup EXIT
trap 'exit 130' INT TERM

installed=1
"${as_root[@]}" env DEBIAN_FRONTEND=noninteractive \
  apt-get install -y -q --no-install-recommends -o DPkg::Lock::Timeout=600 "$deb" > "$work/install.log" 2>&1 \
  || { cat "$work/install.log"; exit 1; }
echo "installed $(dpkg-query -W -f='${Package} ${Version}' delmesh)"

fail() { echo "package test FAILED: $*" >&2; exit 1; }
version=$(sed -n 's/^CMAKE_PROJECT_VERSION:STATIC=//p' "$build/CMakeCache.txt")
[ "$(/usr/bin/delmesh --version)" = "delmesh $version" ] || fail "/usr/bin/delmesh --version is not 'delmesh $version'"

# The installed program on a generated mesh: the output must be a Delaunay mesh.
/usr/bin/delmesh generate noisy-sphere --seed 3 -o "$work/in.obj" || fail "delmesh generate: exit $?"
/usr/bin/delmesh make "$work/in.obj" -o "$work/out.obj" -q || fail "delmesh make: exit $?"
[ -s "$work/out.obj" ] || fail "delmesh make wrote no $work/out.obj"
/usr/bin/delmesh check "$work/out.obj" > /dev/null || fail "delmesh check of make's output: exit $?"
echo "delmesh make and check from /usr/bin: ok"

man_page=/usr/share/man/man1/delmesh.1.gz
if [ ! -e "$man_page" ] && grep -qs '^path-exclude=*/usr/share/man' /etc/dpkg/dpkg.cfg /etc/dpkg/dpkg.cfg.d/*; then
  echo "dpkg excludes /usr/share/man on this machine (a slim image): man page not checked"
else
  if command -v man >/dev/null; then
    man_path=$(man -w delmesh 2>/dev/null || true)
    [ "$man_path" = "$man_page" ] || fail "man -w delmesh gives '$man_path', not $man_page"
  fi
  # Into a file first: `gzip -dc | grep -q` fails under pipefail whenever grep
  # exits at its match before gzip has written the rest (SIGPIPE), a race.
  gzip -dc "$man_page" > "$work/delmesh.1" || fail "gzip -dc $man_page: exit $?"
  for c in $(/usr/bin/delmesh --help | awk '/^Subcommands:$/ { on = 1; next } on && /^  [^ ]/ { print $1 } on && /^$/ { exit }'); do
    grep -q "^\.SS \"delmesh $c\"" "$work/delmesh.1" || fail "$man_page has no 'delmesh $c' section"
  done
  echo "man page $man_page: ok"
fi

# A consumer project finds the installed CMake package in /usr.
launcher=()
command -v ccache >/dev/null && launcher=(-DCMAKE_CXX_COMPILER_LAUNCHER=ccache)
env -u CMAKE_PREFIX_PATH cmake -S tests/package/consumer -B "$work/consumer" -G Ninja \
  -DCMAKE_BUILD_TYPE=Release -DCMAKE_PREFIX_PATH=/usr "${launcher[@]}" > "$work/consumer.log" 2>&1 \
  || { cat "$work/consumer.log"; fail "configuring tests/package/consumer"; }
found=$(sed -n 's/^delmesh_DIR:PATH=//p' "$work/consumer/CMakeCache.txt")
[ "$found" = /usr/lib/cmake/delmesh ] || fail "the consumer found delmesh in '$found'"
cmake --build "$work/consumer" > "$work/consumer.log" 2>&1 || { cat "$work/consumer.log"; fail "building the consumer"; }
(cd "$work" && "$work/consumer/consumer") || fail "the consumer returned $?"
echo "find_package(delmesh) from /usr: ok"

if grep -q '^DELMESH_PYTHON:BOOL=ON$' "$build/CMakeCache.txt"; then
  # A module under /usr/local (scripts/setup.sh puts one there) or in the
  # user's site comes first on sys.path: say so, and check the package's alone.
  first=$(cd "$work" && env -u PYTHONPATH /usr/bin/python3 -c 'import delmesh; print(delmesh.__file__)' 2>&1) \
    || fail "python3 -c 'import delmesh': $first"
  case "$first" in
    /usr/lib/python3/dist-packages/delmesh/*) ;;
    *) echo "note: python3 imports delmesh from $first before the package's; checking the package's alone" ;;
  esac
  # The module's own example (its docstring), run from the installed copy.
  module=$(cd "$work" && env -u PYTHONPATH /usr/bin/python3 -c '
import sys
sys.path = [p for p in sys.path if p.startswith("/usr/lib/")]
import delmesh
V, F = delmesh.generate("torus-knot")
V2, F2, info = delmesh.make_delaunay(V, F)
assert info["converged"] and delmesh.check(V2, F2)["is_delaunay"], "not a Delaunay mesh"
print(delmesh.__file__)') || fail "python3: import delmesh and make_delaunay"
  case "$module" in
    /usr/lib/python3/dist-packages/delmesh/*) echo "import delmesh and make_delaunay from $module: ok" ;;
    *) fail "import delmesh found $module, not the package's" ;;
  esac
else
  echo "Python module not built (DELMESH_PYTHON off): import not checked"
fi
echo "package test passed"
