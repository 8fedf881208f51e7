#!/usr/bin/env python3
"""What carrying attributes costs the Python call (issue 27, part 4):
delmesh.make_delaunay on horse.ply and on a generated 10^6-face mesh, with
per-vertex normals, colours and texture coordinates (arrays, as a numpy
user holds them) against the same call without, same options; medians of
`repeat` interleaved runs, each one call in a fresh process (so that no run
inherits another's freed pages; the call alone is timed).

Two baselines: the call's defaults (provenance=True, which the attribute run
needs anyway) and provenance=False (the cheapest call without attributes).

    PYTHONPATH=build/python /usr/bin/python3 bench/python_attributes.py [--repeat 9]

Corner attributes (UV seams, as read from a textured OBJ) are measured in
C++ by bench/attributes_study.cpp."""

import argparse
import pathlib
import statistics
import subprocess
import sys
import time

import numpy as np

ROOT = pathlib.Path(__file__).resolve().parents[1]



def load(src):
    import delmesh
    if src.startswith("gen:"):
        _, family, faces = src.split(":")
        return delmesh.generate(family, target_faces=int(faces))
    return delmesh.read(src)[:2]


def vertex_attributes(V, F):
    """Area-weighted unit normals, colours in [0, 1] and planar UVs."""
    n = np.zeros_like(V)
    fn = np.cross(V[F[:, 1]] - V[F[:, 0]], V[F[:, 2]] - V[F[:, 0]])
    for k in range(3):
        np.add.at(n, F[:, k], fn)
    n /= np.linalg.norm(n, axis=1)[:, None]
    lo, hi = V.min(0), V.max(0)
    color = (V - lo) / (hi - lo)
    return {"normal": n, "color": color, "texcoord": color[:, :2].copy()}


MODES = {"swap": {}, "preserve_geometry": {"preserve_geometry": True},
         "feature_threshold 0.9": {"feature_threshold": 0.9}}
VARIANTS = {"on": {}, "off": {"provenance": False}, "with": "attributes"}


def one_call(mesh, mode, variant):
    """In a child process: one call, its seconds on stdout."""
    import delmesh
    V, F = load(mesh)
    extra = VARIANTS[variant]
    if extra == "attributes":
        extra = {"attributes": vertex_attributes(V, F)}
    t = time.perf_counter()
    delmesh.make_delaunay(V, F, **MODES[mode], **extra)
    print(time.perf_counter() - t)


def main():
    if len(sys.argv) == 5 and sys.argv[1] == "--one":
        one_call(*sys.argv[2:])
        return
    ap = argparse.ArgumentParser()
    ap.add_argument("--repeat", type=int, default=9)
    ap.add_argument("--meshes", nargs="*",
                    default=[str(ROOT.parent / "shared" / "meshes" / "horse.ply"),
                             "gen:torus-knot:1000000"])
    args = ap.parse_args()
    print("| input | mode | without (provenance on) s | without (provenance off) s | with s | "
          "with / without (on) | with / without (off) |")
    print("|---|---|---:|---:|---:|---:|---:|")
    for mesh in args.meshes:
        for mode in MODES:
            times = {v: [] for v in VARIANTS}
            for _ in range(args.repeat):
                for variant in VARIANTS:
                    out = subprocess.run([sys.executable, __file__, "--one", mesh, mode, variant],
                                         capture_output=True, text=True, check=True).stdout
                    times[variant].append(float(out))
            on, off, with_ = times["on"], times["off"], times["with"]
            a, b, c = (statistics.median(x) for x in (on, off, with_))
            name = pathlib.Path(mesh).name if not mesh.startswith("gen:") else mesh[4:]
            print(f"| {name} | {mode} | {a:.4f} | {b:.4f} | {c:.4f} | {c / a:.2f} | {c / b:.2f} |",
                  flush=True)


if __name__ == "__main__":
    main()
