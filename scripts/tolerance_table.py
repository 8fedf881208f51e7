#!/usr/bin/env python3
"""The docs/results.md section on make --preserve-geometry --tolerance D:
vertices added against D on jittered planes and on corpus meshes, with the
Hausdorff distance `delmesh distance` measures. scripts/results.sh appends it.

    scripts/tolerance_table.py DELMESH MESHES_DIR COMMIT
"""
import json
import random
import subprocess
import sys
import tempfile
from pathlib import Path

TOLERANCES = [0, 1e-9, 1e-6, 1e-4, 1e-2]
JITTERS = [0, 1e-15, 1e-12, 1e-9, 1e-6, 1e-3]
SEEDS = [1, 2, 3]
POINTS = 400
SIZES = [44, 84, 164]
UNBOUNDED = ["--max-vertices", "1000000", "--max-operations", "20000000"]
CORPUS = ["fandisk.off", "3holes.off", "plane_holes.obj", "spot.obj", "horse.ply",
          "armadillo.obj", "camelhead.off"]


def run(args):
    return subprocess.run(args, capture_output=True, text=True, check=False)


def make(delmesh, src, dst, tolerance, extra=()):
    r = run([delmesh, "make", str(src), "-o", str(dst), "--preserve-geometry",
             "--tolerance", repr(tolerance), "--stats", "-", "--quiet", *extra])
    if r.returncode not in (0, 3):
        sys.exit(f"make {src} failed ({r.returncode}): {r.stderr}")
    return json.loads(r.stdout)


def hausdorff_pct(delmesh, a, b):
    r = run([delmesh, "distance", str(a), str(b), "--json"])
    if r.returncode != 0:
        sys.exit(f"distance {a} {b} failed: {r.stderr}")
    return json.loads(r.stdout)["hausdorff_pct"]


def jittered(src, dst, sigma, seed):
    rng = random.Random(seed)
    out = []
    for line in src.read_text().splitlines():
        t = line.split()
        if t and t[0] == "v":
            x, y, z = map(float, t[1:4])
            out.append(f"v {x!r} {y!r} {z + (rng.gauss(0, sigma) if sigma else 0.0)!r}")
        else:
            out.append(line)
    dst.write_text("\n".join(out) + "\n")


def cell(stats):
    n = f"{stats['vertices_added']:,}".replace(",", " ")
    return n if stats["status"] == "converged" else n + "*"


def main():
    delmesh, meshes, commit = sys.argv[1], Path(sys.argv[2]), sys.argv[3]
    tmp = Path(tempfile.mkdtemp())
    lines = [
        "",
        "## Tolerance: vertices against D",
        "",
        f"`make --preserve-geometry --tolerance D` at {commit} (`scripts/tolerance_table.py`):",
        "an NLD crease is swapped where the accumulated bound on the surface's",
        "move stays within D (a fraction of the bounding-box diagonal), split",
        "otherwise. D = 0 is the exact mode. `*`: stopped at the growth bound",
        "(`max_vertices_reached`, exit 3; the output is still within D).",
        "",
        f"Jittered planes: `planar-random --resolution {POINTS}` (seeds "
        + " / ".join(map(str, SEEDS)) + "), every z moved by a normal deviate of the jitter;",
        "vertices added:",
        "",
        "| jitter | " + " | ".join(f"D = {d:g}" for d in TOLERANCES) + " |",
        "|---:|" + "---:|" * len(TOLERANCES),
    ]
    for sigma in JITTERS:
        cells = []
        for d in TOLERANCES:
            per_seed = []
            for seed in SEEDS:
                flat = tmp / f"flat{seed}.obj"
                if not flat.exists():
                    r = run([delmesh, "generate", "planar-random", "-o", str(flat), "--seed",
                             str(seed), "--resolution", str(POINTS)])
                    if r.returncode != 0:
                        sys.exit(r.stderr)
                src = tmp / f"j{seed}_{sigma:g}.obj"
                if not src.exists():
                    jittered(flat, src, sigma, seed + 1000)
                per_seed.append(cell(make(delmesh, src, tmp / "out.obj", d)))
            cells.append(" / ".join(per_seed))
        lines.append(f"| {sigma:g} | " + " | ".join(cells) + " |")
    lines += [
        "",
        "The exact mode (D = 0) on smaller jittered planes, run to the end (`--max-vertices",
        f"{UNBOUNDED[1]} --max-operations {UNBOUNDED[3]}`): vertices added, seeds "
        + " / ".join(map(str, SEEDS)) + ". Every face is its own plane and every edge a",
        "crease, so the count does not depend on the jitter's size, and it grows about as",
        "the square of the size (`docs/design.md`, \"Nearly flat input\").",
        "",
        "| points | " + " | ".join(f"jitter {j:g}" for j in JITTERS) + " |",
        "|---:|" + "---:|" * len(JITTERS),
    ]
    for points in SIZES:
        cells = []
        for sigma in JITTERS:
            per_seed = []
            for seed in SEEDS:
                flat = tmp / f"flat{seed}_{points}.obj"
                if not flat.exists():
                    r = run([delmesh, "generate", "planar-random", "-o", str(flat), "--seed",
                             str(seed), "--resolution", str(points)])
                    if r.returncode != 0:
                        sys.exit(r.stderr)
                src = tmp / f"j{seed}_{points}_{sigma:g}.obj"
                jittered(flat, src, sigma, seed + 1000)
                per_seed.append(cell(make(delmesh, src, tmp / "out.obj", 0, UNBOUNDED)))
            cells.append(" / ".join(per_seed))
        lines.append(f"| {points} | " + " | ".join(cells) + " |")
    lines += [
        "",
        "Corpus meshes: vertices added, and the Hausdorff distance to the input that",
        "`delmesh distance` measures (in % of the diagonal; D in % is 100 D):",
        "",
        "| mesh | " + " | ".join(f"D = {d:g}" for d in TOLERANCES) + " |",
        "|---|" + "---:|" * len(TOLERANCES),
    ]
    for name in CORPUS:
        src = meshes / name
        if not src.exists():
            continue
        cells = []
        for d in TOLERANCES:
            out = tmp / ("out" + src.suffix)
            stats = make(delmesh, src, out, d)
            cells.append(f"{cell(stats)} ({hausdorff_pct(delmesh, src, out):.2g} %)")
        lines.append(f"| {name} | " + " | ".join(cells) + " |")
    print("\n".join(lines))


if __name__ == "__main__":
    main()
