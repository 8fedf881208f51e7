#!/usr/bin/env bash
# Byte-identity harness (issue 26): runs a delmesh binary on every input and
# writes the sha256 of every output, so that two binaries (or two runs, or two
# --threads counts) can be compared.
#
#   scripts/golden.sh [--keep] [--extra "ARGS"] BINARY OUTDIR [extra make args...]
#   scripts/golden.sh --compare A/manifest.txt B/manifest.txt
#
# Inputs: every mesh of ../shared/meshes (and coarse/; not bad/), and every
# `delmesh generate` family at its default size with seeds 1-20 ("gen/"), plus
# every family but the tetrahedron at --faces 120000 with seeds 1-2 ("large/":
# the only inputs big enough for make's two-thread first pass, which needs
# 100000 edges and 16384 NLD ones; torus-knot, cylinder, planar-random and
# bumpy-torus have them). BINARY generates the inputs; their hashes are in
# the manifest too.
# Runs per input: make, make --preserve-geometry, make --feature-threshold 0.9
# (these three get the extra args, e.g. "--threads 3"), idt --json, voronoi
# (--areas, --json), laplacian and laplacian --intrinsic (--mass, --json), and
# voronoi on make's output. Left out: voronoi on the large/ inputs themselves
# (not Delaunay meshes; on large/planar-random they spend the walks' whole budget). No
# corpus mesh is skipped or shrunk. A run of a release build takes about 4.5
# minutes on 2 busy cores.
#
# OUTDIR/manifest.txt: "sha256  name" per output, sorted by name; a name is
# the output's path under OUTDIR/out. The JSON outputs (stats, --json reports,
# areas) are hashed without what is not part of the result: "seconds"
# (timings), file paths ("path", "input_path", "output_path", "output",
# "areas", "mass" where they are strings), "version", "threads", and
# "parallel_swaps" (so that manifests of the two-thread design before issue
# 26 compare with any --threads; tests/delaunay/threads_test.cpp checks that
# it does not change with the thread count). Exit statuses go to
# exit_codes.txt (hashed too), stderr to stderr.log and each run's seconds to
# times.txt (neither hashed). The outputs are deleted once hashed unless
# --keep is given (a few GB).
# --compare prints every name whose hash differs or that one side lacks, and
# exits 1 if there is any.
set -euo pipefail

usage() {
  sed -n '6,7p' "$0" | sed 's/^# *//' >&2
  exit 2
}

if [ "${1:-}" = "--compare" ]; then
  [ $# -eq 3 ] || usage
  a=$2 b=$3
  python3 - "$a" "$b" <<'EOF'
import sys
def load(p):
    m = {}
    with open(p) as f:
        for line in f:
            h, name = line.rstrip("\n").split("  ", 1)
            m[name] = h
    return m
a, b = load(sys.argv[1]), load(sys.argv[2])
diff = sorted(n for n in a.keys() & b.keys() if a[n] != b[n])
only_a = sorted(a.keys() - b.keys())
only_b = sorted(b.keys() - a.keys())
for n in diff: print(f"differs: {n}")
for n in only_a: print(f"only in {sys.argv[1]}: {n}")
for n in only_b: print(f"only in {sys.argv[2]}: {n}")
print(f"{len(a)} vs {len(b)} entries: {len(diff)} differ, "
      f"{len(only_a)} only in A, {len(only_b)} only in B")
sys.exit(1 if diff or only_a or only_b else 0)
EOF
  exit $?
fi

# --keep and --extra anywhere; the first two other arguments are BINARY and
# OUTDIR, the rest go to make.
keep=0
extra=()
pos=()
while [ $# -gt 0 ]; do
  case "$1" in
    --keep) keep=1; shift ;;
    --extra) [ $# -ge 2 ] || usage; read -r -a more <<<"$2"; extra+=("${more[@]}"); shift 2 ;;
    -h|--help) usage ;;
    *) if [ ${#pos[@]} -lt 2 ]; then pos+=("$1"); else extra+=("$1"); fi; shift ;;
  esac
done
[ ${#pos[@]} -eq 2 ] || usage
bin=$(realpath "${pos[0]}")
outdir=${pos[1]}
[ -x "$bin" ] || { echo "golden.sh: $bin is not executable" >&2; exit 2; }
meshes=$(realpath "$(dirname "$0")/../../shared/meshes" 2>/dev/null || true)
[ -d "$meshes" ] || meshes=/work/shared/meshes
[ -d "$meshes" ] || { echo "golden.sh: no ../shared/meshes" >&2; exit 2; }

mkdir -p "$outdir"
outdir=$(realpath "$outdir")
rm -rf "$outdir/out" "$outdir/manifest.txt" "$outdir/exit_codes.txt" "$outdir/stderr.log" \
  "$outdir/hashes.txt" "$outdir/times.txt"
mkdir -p "$outdir/out"
cd "$outdir/out"
start=$(date +%s)
codes=$outdir/exit_codes.txt
hashes=$outdir/hashes.txt  # of the non-JSON outputs, hashed (and deleted) as they come
: >"$codes"
: >"$hashes"

# run NAME CMD...: runs CMD (stdout to NAME if NAME ends in .json), records the status.
run() {
  local name=$1 rc=0
  shift
  echo "== $name: $*" >>"$outdir/stderr.log"
  local t0=${EPOCHREALTIME/./}
  if [[ $name == *.json ]]; then
    timeout 900 "$@" >"$name" 2>>"$outdir/stderr.log" || rc=$?
  else
    timeout 900 "$@" >/dev/null 2>>"$outdir/stderr.log" || rc=$?
  fi
  echo "$rc  $name" >>"$codes"
  local us=$((${EPOCHREALTIME/./} - t0))
  printf '%d.%06d  %s\n' $((us / 1000000)) $((us % 1000000)) "$name" >>"$outdir/times.txt"
}

# hash_files DIR: hashes DIR's non-JSON files, deleting them unless --keep.
hash_files() {
  local f files=()
  for f in "$1"/*; do
    [ -f "$f" ] && [[ $f != *.json ]] && files+=("$f")
  done
  [ ${#files[@]} -gt 0 ] || return 0
  sha256sum "${files[@]}" | sed "s|  \./|  |" >>"$hashes"
  [ "$keep" = 1 ] || rm -f "${files[@]}"
}

# one NAME INPUT [raw_voronoi]: every run on one input, into the folder NAME;
# raw_voronoi=0: voronoi on make's output only.
one() {
  local d=$1 in=$2 raw_voronoi=${3:-1}
  mkdir -p "$d"
  run "$d/make.obj" "$bin" make -q "$in" -o "$d/make.obj" --stats "$d/make.json" "${extra[@]}"
  run "$d/preserve.obj" "$bin" make -q --preserve-geometry "$in" -o "$d/preserve.obj" \
    --stats "$d/preserve.json" "${extra[@]}"
  run "$d/ft09.obj" "$bin" make -q --feature-threshold 0.9 "$in" -o "$d/ft09.obj" \
    --stats "$d/ft09.json" "${extra[@]}"
  run "$d/idt.json" "$bin" idt --json "$in"
  if [ "$raw_voronoi" = 1 ]; then
    run "$d/voronoi.json" "$bin" voronoi "$in" -o "$d/voronoi.obj" --areas "$d/voronoi_areas.json" \
      --json
  fi
  run "$d/laplacian.json" "$bin" laplacian "$in" -o "$d/laplacian.mtx" --mass "$d/mass.mtx" --json
  run "$d/laplacian_intrinsic.json" "$bin" laplacian --intrinsic "$in" -o "$d/laplacian_intrinsic.mtx" \
    --mass "$d/mass_intrinsic.mtx" --json
  if [ -f "$d/make.obj" ]; then
    run "$d/make_voronoi.json" "$bin" voronoi "$d/make.obj" -o "$d/make_voronoi.obj" \
      --areas "$d/make_voronoi_areas.json" --json
  fi
  hash_files "$d"
}

count=0
while IFS= read -r m; do
  rel=${m#"$meshes"/}
  one "./corpus/${rel//\//_}" "$m"
  count=$((count + 1))
done < <(find "$meshes" -path "$meshes/bad" -prune -o -type f \( -iname '*.obj' -o -iname '*.off' \
  -o -iname '*.ply' -o -iname '*.stl' \) -print | LC_ALL=C sort)

gen_one() {  # gen_one NAME FAMILY SEED RAW_VORONOI [generate args...]
  local d=$1 fam=$2 seed=$3 raw=$4
  shift 4
  mkdir -p "$d"
  run "$d/input.obj" "$bin" generate "$fam" --seed "$seed" "$@" -o "$d/input.obj"
  one "$d" "$d/input.obj" "$raw"
  count=$((count + 1))
}

families=$("$bin" generate --list)
for fam in $families; do
  for seed in $(seq 1 20); do gen_one "./gen/$fam/s$seed" "$fam" "$seed" 1; done
done
for fam in $families; do
  [ "$fam" = tetrahedron ] && continue
  for seed in 1 2; do gen_one "./large/$fam/s$seed" "$fam" "$seed" 0 --faces 120000; done
done

# The JSON outputs, without timings, paths and thread-dependent counts.
python3 - "$outdir" "$keep" <<'EOF'
import hashlib, json, os, sys
outdir, keep = sys.argv[1], sys.argv[2] == "1"
DROP = {"seconds", "version", "parallel_swaps", "threads"}
PATHS = {"path", "input_path", "output_path", "output", "areas", "mass"}
def strip(x):
    if isinstance(x, dict):
        return {k: strip(v) for k, v in x.items()
                if k not in DROP and not (k in PATHS and isinstance(v, str))}
    if isinstance(x, list):
        return [strip(v) for v in x]
    return x
lines = []
with open(os.path.join(outdir, "hashes.txt")) as f:
    for line in f:
        h, name = line.rstrip("\n").split("  ", 1)
        lines.append((name, h))
root = os.path.join(outdir, "out")
for d, _, files in os.walk(root):
    for fn in files:
        if not fn.endswith(".json"):
            continue
        p = os.path.join(d, fn)
        name = os.path.relpath(p, root)
        with open(p, "rb") as f:
            raw = f.read()
        try:
            text = json.dumps(strip(json.loads(raw)), indent=1).encode()
        except ValueError:
            text = raw  # not JSON (a crash, an empty file): hash as it is
        lines.append((name, hashlib.sha256(text).hexdigest()))
        if not keep:
            os.remove(p)
with open(os.path.join(outdir, "exit_codes.txt"), "rb") as f:
    lines.append(("exit_codes.txt", hashlib.sha256(f.read()).hexdigest()))
lines.sort()
with open(os.path.join(outdir, "manifest.txt"), "w") as f:
    for name, h in lines:
        f.write(f"{h}  {name}\n")
EOF
rm -f "$hashes"
[ "$keep" = 1 ] || find "$outdir/out" -depth -type d -empty -delete
{
  echo "binary: $bin"
  echo "extra make args: ${extra[*]:-}"
  echo "inputs: $count"
  echo "seconds: $(($(date +%s) - start))"
} >"$outdir/info.txt"
cat "$outdir/info.txt"
echo "$(wc -l <"$outdir/manifest.txt") outputs hashed in $outdir/manifest.txt;" \
  "nonzero exits: $(awk '$1 != 0' "$codes" | wc -l)"
