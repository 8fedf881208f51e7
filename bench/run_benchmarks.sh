#!/usr/bin/env bash
# Whole-run benchmark of delmesh; writes docs/benchmarks.md.
#
#  1. builds Release in build-bench/ (its own build folder, at most -j2);
#  2. runs delmesh_bench (Google Benchmark) with JSON output;
#  3. times `delmesh make IN -o OUT --quiet` against `delmesh convert IN OUT`
#     with hyperfine on the large corpus meshes and a generated 10^6-face mesh;
#  4. measures the peak RSS of both with /usr/bin/time -v (median of 5 runs);
#  5. counts instructions (callgrind) of make_delaunay against the bare FIFO
#     floor (delmesh_floor_study) and of `delmesh make` against `delmesh
#     convert`, one thread: the ratios that the load of a shared machine does
#     not move;
#  6. turns it all into docs/benchmarks.md (bench/report.py).
#
# Usage: bench/run_benchmarks.sh [--quick] [--skip-build] [--no-micro] [--no-cli] [--no-counts]
#   --quick       fewer repetitions and hyperfine runs, no 10^6-face cases (a smoke run)
#   --skip-build  use the binaries already in the build folder
#   --no-micro    reuse the Google Benchmark JSON of an earlier run
#   --no-cli      skip hyperfine and peak memory (e.g. while the CLI is not built)
#   --no-counts   skip the instruction counts (step 5; they need valgrind)
# Environment: DELMESH_SHARED (default ../shared beside the repository),
#   DELMESH_BENCH_BUILD (default build-bench), DELMESH_BENCH_OUT (default
#   docs/benchmarks.md), HYPERFINE_RUNS (default 30; with 10, the noise on this
#   shared machine moved one make/convert ratio from 1.32 to 1.71).
#
# The machine is shared: timings are noisy. Compare medians and ratios that
# were measured side by side, never single times.
set -euo pipefail

root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
build=${DELMESH_BENCH_BUILD:-$root/build-bench}
shared=${DELMESH_SHARED:-$root/../shared}
doc=${DELMESH_BENCH_OUT:-$root/docs/benchmarks.md}
runs=${HYPERFINE_RUNS:-30}
peak_runs=5  # peak RSS: the median of this many runs (odd)
repetitions=5
quick=0 skip_build=0 micro=1 cli=1 counts=1
for arg in "$@"; do
  case $arg in
    --quick) quick=1 ;;
    --skip-build) skip_build=1 ;;
    --no-micro) micro=0 ;;
    --no-cli) cli=0 ;;
    --no-counts) counts=0 ;;
    -h|--help) sed -n '2,27p' "$0"; exit 0 ;;
    *) echo "run_benchmarks.sh: unknown argument $arg" >&2; exit 2 ;;
  esac
done
if ((quick)); then
  runs=3
  repetitions=1
fi

results=$build/bench-results
work=$(mktemp -d "${TMPDIR:-/tmp}/delmesh-bench-run.XXXXXX")
trap 'rm -rf "$work"' EXIT
mkdir -p "$results"
export DELMESH_SHARED=$shared

log() { printf '\n== %s\n' "$*" >&2; }

# --- 1. build -----------------------------------------------------------
if ((!skip_build)); then
  log "building Release in $build"
  cmake -S "$root" -B "$build" -G Ninja -DCMAKE_BUILD_TYPE=Release \
    -DDELMESH_BUILD_TESTS=OFF -DDELMESH_BUILD_FUZZ=OFF -DDELMESH_BUILD_BENCH=ON >/dev/null
  cmake --build "$build" -j2 --target delmesh_bench delmesh_floor_study
  if ((cli)) && ! cmake --build "$build" -j2 --target delmesh_app; then
    echo "run_benchmarks.sh: the CLI does not build yet; skipping the CLI measurements" >&2
    cli=0
  fi
fi
bench_exe=$build/bench/delmesh_bench
cli_exe=$build/app/delmesh
if ((cli)) && [[ ! -x $cli_exe ]]; then
  echo "run_benchmarks.sh: no $cli_exe; skipping the CLI measurements" >&2
  cli=0
fi

# --- 2. Google Benchmark ------------------------------------------------
if ((micro)); then
  log "delmesh_bench ($repetitions repetitions)"
  filter=.
  ((quick)) && filter=-1M  # a negative filter: no 10^6-face cases
  echo "micro $(cat /proc/loadavg)" >"$results/loadavg-micro.txt"
  "$bench_exe" --benchmark_filter="$filter" --benchmark_repetitions=$repetitions \
    --benchmark_out="$results/micro.json" --benchmark_out_format=json
fi

# --- 3. and 4. the CLI: hyperfine and peak memory -----------------------
: >"$results/cli.tsv"
: >"$results/loadavg-cli.txt"
rm -f "$results"/hyperfine-*.json
if ((cli)); then
  # The process's fixed cost, to set the per-face figures against.
  /usr/bin/time -v -o "$work/time.txt" "$cli_exe" --version >/dev/null 2>&1 || true
  kb=$(sed -n 's/^[[:space:]]*Maximum resident set size (kbytes): //p' "$work/time.txt")
  printf '(baseline)\t-\tversion\t%s\t0\n' "${kb:-0}" >>"$results/cli.tsv"
  inputs=()
  for f in igea.ply horse.ply armadillo.obj stanford-bunny.obj; do
    [[ -f $shared/meshes/$f ]] && inputs+=("$shared/meshes/$f")
  done
  if ((!quick)); then
    # Kept beside the results, so that the report can count its faces.
    gen=$results/inputs/torus-knot-1M.ply
    mkdir -p "$results/inputs"
    log "generating $gen"
    if "$cli_exe" generate torus-knot -o "$gen" --faces 1000000; then
      inputs+=("$gen")
    else
      echo "run_benchmarks.sh: delmesh generate failed; no generated CLI case" >&2
    fi
  fi
  for in in "${inputs[@]}"; do
    name=$(basename "$in")
    ext=${name##*.}
    out_make=$work/make-out.$ext
    out_convert=$work/convert-out.$ext
    log "hyperfine: $name"
    echo "$name $(cat /proc/loadavg)" >>"$results/loadavg-cli.txt"
    hyperfine -N --warmup 2 --runs "$runs" --style basic \
      --export-json "$results/hyperfine-$name.json" \
      -n make "$cli_exe make $in -o $out_make --quiet" \
      -n convert "$cli_exe convert $in $out_convert"
    for cmd in make convert; do
      if [[ $cmd == make ]]; then
        argv=("$cli_exe" make "$in" -o "$out_make" --quiet)
      else
        argv=("$cli_exe" convert "$in" "$out_convert")
      fi
      # The median of a few runs: one run's peak moved by 1-2 % from run to
      # run (stanford-bunny.obj's make: 10 064 to 10 312 KiB in ten runs),
      # as much as the margin of a target.
      status=0
      peaks=()
      for ((k = 0; k < peak_runs; k++)); do
        /usr/bin/time -v -o "$work/time.txt" "${argv[@]}" >/dev/null 2>&1 || status=$?
        peaks+=("$(sed -n 's/^[[:space:]]*Maximum resident set size (kbytes): //p' "$work/time.txt")")
      done
      kb=$(printf '%s\n' "${peaks[@]}" | sort -n | sed -n "$(((peak_runs + 1) / 2))p")
      printf '%s\t%s\t%s\t%s\t%s\n' "$name" "$in" "$cmd" "${kb:-0}" "$status" >>"$results/cli.tsv"
    done
  done
fi

# --- 5. instruction counts ----------------------------------------------
: >"$results/counts.tsv"
floor_exe=$build/bench/delmesh_floor_study
if ((counts)) && command -v valgrind >/dev/null && [[ -x $floor_exe ]]; then
  # Instructions of one run, under callgrind (a single thread, so the count
  # does not depend on the load or the thread count).
  count() { valgrind --tool=callgrind --callgrind-out-file=/dev/null "$@" 2>&1 | sed -n 's/.*Collected : //p'; }
  floor_inputs=()
  for f in igea.ply horse.ply armadillo.obj stanford-bunny.obj beetle.off knot_orig.ply; do
    [[ -f $shared/meshes/$f ]] && floor_inputs+=("$shared/meshes/$f")
  done
  if [[ -x $cli_exe ]]; then
    mkdir -p "$results/inputs"
    sizes=(100000)
    ((quick)) || sizes+=(1000000)
    for family in torus-knot planar-random bumpy-torus; do
      for n in "${sizes[@]}"; do
        [[ $family != torus-knot && $n == 1000000 ]] && continue  # the slowest under callgrind
        g=$results/inputs/$family-$((n / 1000))k.ply
        [[ $n == 1000000 ]] && g=$results/inputs/$family-1M.ply
        [[ -f $g ]] || "$cli_exe" generate "$family" -o "$g" --faces "$n" >/dev/null
        floor_inputs+=("$g")
      done
    done
  fi
  for in in "${floor_inputs[@]}"; do
    log "instruction counts: $(basename "$in")"
    none=$(count "$floor_exe" --only none "$in")
    fifo=$(count "$floor_exe" --only fifo "$in")
    make=$(count "$floor_exe" --only make "$in")
    stats=$(count "$floor_exe" --only make --stats "$in")
    printf 'floor\t%s\t%s\t%s\t%s\t%s\n' "$(basename "$in")" "$none" "$fifo" "$make" "$stats" \
      >>"$results/counts.tsv"
  done
  if [[ -x $cli_exe ]]; then
    for in in "${floor_inputs[@]}"; do
      case $(basename "$in") in horse.ply|torus-knot-1M.ply|torus-knot-100k.ply) ;; *) continue ;; esac
      log "instruction counts, CLI: $(basename "$in")"
      ext=${in##*.}
      make=$(count "$cli_exe" make "$in" -o "$work/count-make.$ext" --quiet --threads 1)
      convert=$(count "$cli_exe" convert "$in" "$work/count-convert.$ext")
      printf 'cli\t%s\t%s\t%s\n' "$(basename "$in")" "$make" "$convert" >>"$results/counts.tsv"
    done
  fi
fi

# --- 6. the report ------------------------------------------------------
log "writing $doc"
mkdir -p "$(dirname "$doc")"
python3 "$root/bench/report.py" --root "$root" --build "$build" --results "$results" \
  --output "$doc" $( ((quick)) && echo --quick)
echo "wrote $doc" >&2
