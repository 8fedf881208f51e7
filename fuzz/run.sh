#!/usr/bin/env bash
# Builds the fuzz targets with clang in their own build folder and runs each:
# fuzz_read_mesh (the readers), fuzz_make_delaunay (make_delaunay on grids,
# flips and near-ties the bytes build, on the generator families and on raw
# face lists), fuzz_repair (repair on triangle and polygon soups, then
# make_delaunay on its output) and fuzz_arrays (the array entry points the
# Python module calls, delmesh/arrays.h, on arrays of any length, NaNs, huge
# values and bad indices).
#
#   fuzz/run.sh [SECONDS]      fuzzing time of fuzz_read_mesh and
#                              fuzz_make_delaunay, default 60; fuzz_repair and
#                              fuzz_arrays get a third of it each
#
# Environment: DELMESH_FUZZ_BUILD (build folder, default <repo>/build-fuzz),
# DELMESH_SHARED (default <repo>/../shared), DELMESH_FUZZ_JOBS (compile jobs,
# default 2), DELMESH_FUZZ_SEED (libFuzzer's -seed; default 1 when CI is set,
# so that CI's run is the one rehearsed, else a random one) and
# DELMESH_FUZZ_RUNS_READ / _MAKE / _REPAIR / _ARRAYS (the most executions
# per target; default 400000 / 3000 / 1500 / 3000 when CI is set: below
# what 60 s and 20 s reach on the 2 shared cores under load, seed 1, so that
# CI and its rehearsal both end at the count and run the same inputs; else
# no limit). A run ends at its
# time or its executions, whichever comes first. Seeds: the small files of shared/meshes (bad/ and every mesh
# under 100 KB), each prefixed with the format byte, plus a few generated
# ones; for fuzz_make_delaunay, every grid kind, diagonal rule and scaling
# and every generator family under option sets, with edits, and a few
# hand-made meshes; for fuzz_repair, grids with each kind of damage and a few
# hand-made soups. New inputs go to <build>/fuzz-corpus (and
# fuzz-corpus-make, fuzz-corpus-repair); crashes to <build>/fuzz-artifacts.
# Exits non-zero if the fuzzer finds a crash, a leak, a timeout or an
# exception other than delmesh::Error.
set -euo pipefail

seconds=${1:-60}
here=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)
root=$(dirname "$here")
build=${DELMESH_FUZZ_BUILD:-$root/build-fuzz}
shared=${DELMESH_SHARED:-$root/../shared}
jobs=${DELMESH_FUZZ_JOBS:-2}
if [[ -n "${CI:-}" ]]; then
  seed=${DELMESH_FUZZ_SEED:-1}
  runs_read=${DELMESH_FUZZ_RUNS_READ:-400000}
  runs_make=${DELMESH_FUZZ_RUNS_MAKE:-3000}
  runs_repair=${DELMESH_FUZZ_RUNS_REPAIR:-1500}
  runs_arrays=${DELMESH_FUZZ_RUNS_ARRAYS:-3000}
else
  seed=${DELMESH_FUZZ_SEED:-0}  # 0: libFuzzer picks one
  runs_read=${DELMESH_FUZZ_RUNS_READ:--1}
  runs_make=${DELMESH_FUZZ_RUNS_MAKE:--1}
  runs_repair=${DELMESH_FUZZ_RUNS_REPAIR:--1}
  runs_arrays=${DELMESH_FUZZ_RUNS_ARRAYS:--1}
fi

launcher=()  # as in scripts/test.sh
if command -v ccache >/dev/null; then
  export CCACHE_BASEDIR="$root" CCACHE_NOHASHDIR=1
  launcher=(-DCMAKE_CXX_COMPILER_LAUNCHER=ccache -DCMAKE_C_COMPILER_LAUNCHER=ccache)
fi
CC=clang CXX=clang++ cmake -S "$root" -B "$build" -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo "${launcher[@]}" \
  -DDELMESH_BUILD_FUZZ=ON -DDELMESH_ENABLE_ASSERTS=ON -DDELMESH_BUILD_TESTS=OFF -DDELMESH_BUILD_APP=OFF \
  -DDELMESH_BUILD_BENCH=OFF >/dev/null
cmake --build "$build" --target fuzz_read_mesh fuzz_make_delaunay fuzz_repair fuzz_arrays -j "$jobs"

seeds=$build/fuzz-seeds
corpus=$build/fuzz-corpus
artifacts=$build/fuzz-artifacts
rm -rf "$seeds"
mkdir -p "$seeds" "$corpus" "$artifacts"

# The target reads the format from the first byte: 0 obj, 1 off, 2 ply, 3 stl;
# plus 4 for ReadOptions::polygons (the polygon-* seeds below).
format_byte() {
  case "${1,,}" in
    *.obj) printf '\x00' ;;
    *.off) printf '\x01' ;;
    *.ply) printf '\x02' ;;
    *.stl) printf '\x03' ;;
    *) return 1 ;;
  esac
}

n=0
if [[ -d "$shared/meshes" ]]; then
  while IFS= read -r -d '' file; do
    # (not captured with $(...), which would drop the NUL byte of obj)
    if format_byte "$file" >/dev/null; then
      { format_byte "$file"; cat "$file"; } >"$seeds/shared-$n"
      if [[ "$file" == */bad/* ]]; then  # polygon mode too (quads, a pentagon)
        { printf "\\x0$(($(format_byte "$file" | od -An -tu1) + 4))"; cat "$file"; } >"$seeds/polygon-$n"
      fi
      n=$((n + 1))
    fi
  done < <(find "$shared/meshes" -type f \( -path '*/bad/*' -o -size -100k \) -print0)
else
  echo "note: $shared/meshes not found; generated seeds only" >&2
fi

# Generated seeds for what the shared corpus lacks.
tet_obj='v 0 0 0\nv 1 0 0\nv 0 1 0\nv 0 0 1\nf 1/1/1 3//1 2/1\nf -4 -3 -1\nf 1 4 3\nf 2 3 4\n'
printf "\x00$tet_obj" >"$seeds/gen-obj"
printf '\x01OFF 4 4 0\n0 0 0\n1 0 0\n0 1 0\n0 0 1\n3 0 2 1\n3 0 1 3\n3 0 3 2\n3 1 2 3\n' >"$seeds/gen-off"
printf '\x02ply\nformat ascii 1.0\nelement vertex 4\nproperty float x\nproperty float y\nproperty float z\nelement tristrips 1\nproperty list int int vertex_indices\nend_header\n0 0 0\n1 0 0\n0 1 0\n0 0 1\n7 0 1 2 3 -1 3 0\n' >"$seeds/gen-ply-strips"
{
  printf '\x02ply\nformat binary_big_endian 1.0\nelement vertex 3\nproperty double x\nproperty double y\nproperty double z\nelement face 1\nproperty list uchar int vertex_indices\nend_header\n'
  printf '\x3f\xf0\x00\x00\x00\x00\x00\x00%.0s' 1 2 3 4 5 6 7 8 9
  printf '\x03\x00\x00\x00\x00\x00\x00\x00\x01\x00\x00\x00\x02'
} >"$seeds/gen-ply-be"
printf '\x03solid t\nfacet normal 0 0 1\nouter loop\nvertex 0 0 0\nvertex 1 0 0\nvertex 0 1 0\nendloop\nendfacet\nendsolid t\n' >"$seeds/gen-stl-ascii"
{
  printf '\x03solid but binary'
  head -c 63 /dev/zero | tr '\0' ' '
  printf '\x01\x00\x00\x00'
  head -c 12 /dev/zero
  printf '\x00\x00\x80\x3f\x00\x00\x00\x00\x00\x00\x00\x00'
  printf '\x00\x00\x00\x00\x00\x00\x80\x3f\x00\x00\x00\x00'
  printf '\x00\x00\x00\x00\x00\x00\x00\x00\x00\x00\x80\x3f'
  printf '\x00\x00'
} >"$seeds/gen-stl-binary"
echo "seeds: $(ls "$seeds" | wc -l) files; fuzzing for $seconds s"

"$build/fuzz/fuzz_read_mesh" -max_total_time="$seconds" -seed="$seed" -runs="$runs_read" \
  -timeout=10 -rss_limit_mb=2048 \
  -max_len=16384 -dict="$here/mesh.dict" -artifact_prefix="$artifacts/" -print_final_stats=1 \
  "$corpus" "$seeds"

# fuzz_make_delaunay: bytes 0-1 the options, byte 2 the source (see the target).
make_seeds=$build/fuzz-seeds-make
make_corpus=$build/fuzz-corpus-make
rm -rf "$make_seeds"
mkdir -p "$make_seeds" "$make_corpus"
bytes() { for x in "$@"; do printf "\\x$(printf %02x "$x")"; done; }
# Edits after a grid or a family: a flip, a co-circular and a coplanar tie, ulps,
# a snap, a near-collinear vertex, an axis-plane tie, another flip.
edits=(0 0 5 2 0 9 35 0 17 4 0 3 5 0 8 6 0 2 7 0 11 1 0 40)
for family in 0 1 2 3 4 5 6 7; do
  for options in 0 1 4 5 12 36 200; do
    { bytes "$options" 0 $((128 + family)) 3 0; bytes "${edits[@]}"; } >"$make_seeds/gen-$family-$options"
  done
done
# Grids: every kind (square, height field, cylinder, torus) x diagonal rule x
# scaling, with option sets, budgets and noise levels going round.
grid_options=(0 1 4 5 8 12 16 36 68 129 132 2)
grid_options2=(0 0 0 136 0 0 20 0 0 40 56 0)
i=0
for source in $(seq 0 63); do
  o=${grid_options[$((i % 12))]} o2=${grid_options2[$((i % 12))]}
  { bytes "$o" "$o2" "$source" $((3 + i % 13)) $((2 + i % 7)) $(((i * 5) % 32)) "$i" $((i % 3 == 0 ? 200 : 60))
    bytes "${edits[@]}"; } >"$make_seeds/grid-$source"
  i=$((i + 1))
done
for options in 0 4 8; do
  { bytes "$options" 0 $((0xc0 + 1)); bytes 0 0 0 0 16 0 0 0 0 16 0 0 0 0 16 0; bytes 0 2 1 0 1 3 0 3 2 1 2 3; } \
    >"$make_seeds/tetrahedron-$options"
  { bytes "$options" 0 $((0xc0 + 3)); bytes 16 0 0 0 240 0 0 0 0 16 0 0 0 240 0 0 0 0 16 0 0 0 240 0
    bytes 0 2 4 2 1 4 1 3 4 3 0 4 2 0 5 1 2 5 3 1 5 0 3 5; } >"$make_seeds/octahedron-$options"
done
for options in 0 1 4 5; do
  { bytes "$options" 0 $((0xc0 + 2)); bytes 0 0 0 0 16 0 0 0 16 16 0 0 0 16 0 0 8 8 0 0; bytes 0 1 4 1 2 4 2 3 4 3 0 4; } \
    >"$make_seeds/square-fan-$options"
done
echo "fuzz_make_delaunay: $(ls "$make_seeds" | wc -l) seeds; fuzzing for $seconds s"
"$build/fuzz/fuzz_make_delaunay" -max_total_time="$seconds" -seed="$seed" -runs="$runs_make" \
  -timeout=10 -rss_limit_mb=2048 \
  -max_len=4096 -artifact_prefix="$artifacts/" -print_final_stats=1 "$make_corpus" "$make_seeds"

# The two newer targets get a third of the time each, so that the four
# together stay within about three times SECONDS.
short=$(((seconds + 2) / 3))

# fuzz_repair: byte 0 the repair options, byte 1 the source (see the target).
repair_seeds=$build/fuzz-seeds-repair
repair_corpus=$build/fuzz-corpus-repair
rm -rf "$repair_seeds"
mkdir -p "$repair_seeds" "$repair_corpus"
# Grids (flat, height field, torus) with each damage kind, then all of them.
for source in 0 1 2 3; do
  for kind in $(seq 0 12); do
    options=$(((kind * 37 + source * 11) % 128))
    { bytes "$options" "$source" 4 3 "$kind"; bytes "$kind" 5 9 $((kind + 16)) 12 2 $((kind + 48)) 3 7; } \
      >"$repair_seeds/grid-$source-$kind"
  done
  { bytes 64 "$source" 5 5 9; for kind in $(seq 0 12); do bytes $((kind + 16 * (kind % 3))) $((kind * 7)) $((kind * 13)); done; } \
    >"$repair_seeds/grid-$source-all"
done
# Raw soups: a cube of quads (polygons), a bow-tie (pinched vertex), three
# faces at an edge, a triangle twice (once flipped), a zero-area face, a
# pentagon that crosses itself. Coordinates are int8 / 16.
{ bytes 0 $((0x80 + 5)); bytes 0 0 0 16 0 0 16 16 0 0 16 0 0 0 16 16 0 16 16 16 16 0 16 16
  bytes 1 0 3 2 1 1 4 5 6 7 1 0 1 5 4 1 1 2 6 5 1 2 3 7 6 1 3 0 4 7; } >"$repair_seeds/cube-quads"
{ bytes 0 $((0x80 + 2)); bytes 0 0 0 16 0 0 0 16 0 240 0 0 0 240 0; bytes 0 0 1 2 0 0 3 4; } >"$repair_seeds/bow-tie"
{ bytes 0 $((0x80 + 2)); bytes 0 0 0 16 0 0 0 16 0 0 240 0 0 0 16; bytes 0 0 1 2 0 1 0 3 0 0 1 4; } >"$repair_seeds/three-at-an-edge"
{ bytes 3 $((0x80 + 0)); bytes 0 0 0 16 0 0 0 16 0; bytes 0 0 1 2 0 0 2 1; } >"$repair_seeds/twice-flipped"
{ bytes 4 $((0x80 + 1)); bytes 0 0 0 16 0 0 0 16 0 8 0 0; bytes 0 0 1 2 0 0 3 1; } >"$repair_seeds/zero-area"
{ bytes 8 $((0x80 + 2)); bytes 0 0 0 16 0 0 16 16 0 0 16 0 8 8 8; bytes 2 0 2 1 3 4; } >"$repair_seeds/crossed-pentagon"
echo "fuzz_repair: $(ls "$repair_seeds" | wc -l) seeds; fuzzing for $short s"
"$build/fuzz/fuzz_repair" -max_total_time="$short" -seed="$seed" -runs="$runs_repair" \
  -timeout=10 -rss_limit_mb=2048 \
  -max_len=2048 -artifact_prefix="$artifacts/" -print_final_stats=1 "$repair_corpus" "$repair_seeds"

# fuzz_arrays: byte 0 the function, byte 1 the number of doubles (see the target).
arrays_seeds=$build/fuzz-seeds-arrays
arrays_corpus=$build/fuzz-corpus-arrays
rm -rf "$arrays_seeds"
mkdir -p "$arrays_seeds" "$arrays_corpus"
for what in 0 1 2 3 4 5 8 10 16 24 40 64; do
  # a tetrahedron; the same with a NaN, a huge value, an index out of range
  { bytes "$what" 12 0 8 0 0 0 0 0 0 8 0 0 0; bytes 0 1 2 0 2 3 0 3 1 1 3 2; } >"$arrays_seeds/tet-$what"
  { bytes "$what" 12 0 8 0 0 0 224 0 0 8 0 0 0; bytes 0 1 2 0 2 3 0 3 1 1 3 2; } >"$arrays_seeds/nan-$what"
  { bytes "$what" 12 0 8 0 0 0 0 0 0 200 0 0 0; bytes 0 1 2 0 2 3 0 3 1 1 3 2; } >"$arrays_seeds/huge-$what"
  { bytes "$what" 11 0 8 0 0 0 0 0 0 8 0 0; bytes 0 1 2 0 2 255 255 255 255 255 0 3 1 1 3 2; } \
    >"$arrays_seeds/range-$what"
done
echo "fuzz_arrays: $(ls "$arrays_seeds" | wc -l) seeds; fuzzing for $short s"
"$build/fuzz/fuzz_arrays" -max_total_time="$short" -seed="$seed" -runs="$runs_arrays" \
  -timeout=10 -rss_limit_mb=2048 \
  -max_len=2048 -artifact_prefix="$artifacts/" -print_final_stats=1 "$arrays_corpus" "$arrays_seeds"
