#!/usr/bin/env bash
# The long soak (issue 25): tests/delaunay/soak_test.cpp with many runs per
# mode and several seeds; prints the per-mode figures docs/reliability.md
# keeps. Needs a built build-test (scripts/test.sh --quick, or the
# delaunay_tests target). Exits 1 if any run failed.
#   scripts/soak.sh [RUNS_PER_MODE [SEED...]]   defaults: 400, seeds 1 2 3
set -euo pipefail
cd "$(dirname "$0")/.."
runs=${1:-400}
shift || true
seeds=("$@")
[ ${#seeds[@]} -eq 0 ] && seeds=(1 2 3)
bin=build-test/tests/delaunay/delaunay_tests
[ -x "$bin" ] || { echo "soak.sh: $bin missing: build the delaunay_tests target first" >&2; exit 2; }
log=$(mktemp)
trap 'rm -f "$log"' EXIT
status=0
for seed in "${seeds[@]}"; do
  echo "== seed $seed, $runs runs per mode"
  start=$(date +%s)
  rc=0
  DELMESH_SOAK_RUNS=$runs DELMESH_SOAK_SEED=$seed "$bin" --gtest_filter='Soak.*' >"$log" 2>&1 || rc=$?
  grep -E '^soak|Failure|FAILED|seed [0-9]+ faces' "$log" || true
  [ "$rc" = 0 ] || status=1
  echo "   $(( $(date +%s) - start )) s, exit $rc"
done
exit $status
