#!/usr/bin/env bash
# Builds and runs the whole test suite:
#   1. warnings as errors, optimized with assertions on, every test (ctest);
#   2. the Debian package of that build: cpack, apt-get install, use, remove
#      (scripts/package_test.sh; skipped without root or passwordless sudo);
#   3. the same tests under AddressSanitizer + UndefinedBehaviorSanitizer;
#   4. the libFuzzer targets (the readers; from_triangles and make_delaunay), briefly.
#   scripts/test.sh [--quick]   --quick: step 1 only
# Corpus tests read ../shared/meshes when it exists and skip otherwise.
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/deps.sh
jobs=$(nproc)
quick=0
[ "${1:-}" = "--quick" ] && quick=1

stage() { echo; echo "==== $* ===="; }

# ccache makes recompiling unchanged sources (a fresh clone, another build
# folder) a cache hit; paths are taken relative to the checkout so that clones
# in other folders share the cache.
launcher=()
if command -v ccache >/dev/null; then
  export CCACHE_BASEDIR="$PWD" CCACHE_NOHASHDIR=1
  launcher=(-DCMAKE_CXX_COMPILER_LAUNCHER=ccache -DCMAKE_C_COMPILER_LAUNCHER=ccache)
fi

stage "build (RelWithDebInfo, -Werror, assertions on)"
cmake -S . -B build-test -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo -DDELMESH_WERROR=ON \
  -DDELMESH_ENABLE_ASSERTS=ON -DDELMESH_BUILD_BENCH=ON -DDELMESH_PYTHON=ON "${launcher[@]}"
cmake --build build-test -j"$jobs"
stage "tests"
ctest --test-dir build-test -j"$jobs" --output-on-failure --timeout 900

[ "$quick" = 1 ] && exit 0

stage "Debian package (cpack -G DEB in build-test, apt-get install, use, remove)"
scripts/package_test.sh build-test

stage "build with AddressSanitizer + UndefinedBehaviorSanitizer"
cmake -S . -B build-asan -G Ninja -DCMAKE_BUILD_TYPE=Debug -DDELMESH_WERROR=ON \
  -DDELMESH_SANITIZE=address,undefined -DDELMESH_BUILD_BENCH=OFF "${launcher[@]}"
cmake --build build-asan -j"$jobs"
stage "tests under ASan + UBSan"
ASAN_OPTIONS=detect_leaks=1:abort_on_error=1 UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1 \
  ctest --test-dir build-asan -j"$jobs" --output-on-failure --timeout 1800 -E '^browser\.'
# (the browser test ran in the first stage: Chromium's own run under the
# sanitizers' slowdown would add minutes and test nothing new in delmesh)

stage "fuzzing the readers, make_delaunay, repair and the arrays entry"
if [ -x fuzz/run.sh ]; then
  fuzz/run.sh "${DELMESH_FUZZ_SECONDS:-60}"
else
  echo "fuzz/run.sh missing"; exit 1
fi
echo
echo "All test stages passed."
