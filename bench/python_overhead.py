#!/usr/bin/env python3
"""What the Python call adds to the C++ call (issue 27, part 4): make_delaunay
on horse.ply and on a generated 10^6-face mesh, arrays in and out, timed side
by side (median of `repeat` runs each, interleaved), and the peak memory of
one call per process (/usr/bin/time -v, maximum resident set size).

    PYTHONPATH=build/python /usr/bin/python3 bench/python_overhead.py \\
        --cxx build/python/delmesh_arrays_make [--repeat 7]

Run on a Release build (setup.sh's build/) for numbers worth writing down."""

import argparse
import os
import pathlib
import re
import statistics
import subprocess
import sys
import time

ROOT = pathlib.Path(__file__).resolve().parents[1]

PY_CALL = r"""
import resource, sys, time, delmesh
src, repeat, prov, threads = sys.argv[1], int(sys.argv[2]), sys.argv[3] == "1", int(sys.argv[4])
interruptible = sys.argv[5] == "1"
if src.startswith("gen:"):
    _, fam, faces = src.split(":")
    V, F = delmesh.generate(fam, target_faces=int(faces))
else:
    V, F = delmesh.read(src)
def resident_kib():
    with open("/proc/self/statm") as f:
        return int(f.read().split()[1]) * (resource.getpagesize() // 1024)
before = resident_kib()
times = []
for _ in range(repeat):
    t = time.perf_counter()
    V2, F2, info = delmesh.make_delaunay(V, F, threads=threads, provenance=prov,
                                       interruptible=interruptible)
    times.append(time.perf_counter() - t)
    del V2, F2, info
times.sort()
peak = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss
print(f"{times[len(times) // 2]:.6f} {len(F)} 0 {peak - before}")
"""


def peak_kb(cmd, env):
    r = subprocess.run(["/usr/bin/time", "-v", *cmd], capture_output=True, text=True, env=env,
                       check=True)
    return int(re.search(r"Maximum resident set size \(kbytes\): (\d+)", r.stderr).group(1))


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--cxx", default=str(ROOT / "build" / "python" / "delmesh_arrays_make"))
    ap.add_argument("--repeat", type=int, default=7)
    ap.add_argument("--threads", type=int, default=0)
    ap.add_argument("--same-callback", action="store_true",
                    help="give the C++ call a no-op on_pass where Python checks for Ctrl-C")
    ap.add_argument("--meshes", nargs="*",
                    default=[str(ROOT.parent / "shared" / "meshes" / "horse.ply"),
                             "gen:torus-knot:1000000"])
    args = ap.parse_args()
    env = dict(os.environ)
    py = [sys.executable, "-c", PY_CALL]
    print("| input | provenance | Ctrl-C | C++ s | Python s | Python / C++ | C++ call peak MB | Python call "
          "peak MB | ratio | C++ process MB | Python process MB | Python empty MB |")
    print("|---|---|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|")
    base = peak_kb([sys.executable, "-c", "import delmesh"], env) / 1024
    for mesh in args.meshes:
        for prov, intr in ((False, False), (False, True), (True, True)):
            cxx_t, py_t, cxx_m, py_m = [], [], [], []
            cxx_cmd = [args.cxx, mesh, "1", "--threads", str(args.threads)] + (
                ["--provenance"] if prov else [])
            cxx_cmd += ["--on-pass"] if intr and args.same_callback else []
            py_cmd = py + [mesh, "1", "1" if prov else "0", str(args.threads), "1" if intr else "0"]
            # Interleaved single runs, each in a fresh process for both
            # sides, so that machine load hits both alike.
            for _ in range(args.repeat):
                for cmd, t, m in ((cxx_cmd, cxx_t, cxx_m), (py_cmd, py_t, py_m)):
                    out = subprocess.run(cmd, capture_output=True, text=True, check=True,
                                         env=env).stdout.split()
                    t.append(float(out[0]))
                    m.append(int(out[3]) / 1024)
            c, p = statistics.median(cxx_t), statistics.median(py_t)
            cc, pc = statistics.median(cxx_m), statistics.median(py_m)
            cm, pm = peak_kb(cxx_cmd, env) / 1024, peak_kb(py_cmd, env) / 1024
            name = pathlib.Path(mesh).name if not mesh.startswith("gen:") else mesh[4:]
            print(f"| {name} | {'on' if prov else 'off'} | {'on' if intr else 'off'} | {c:.3f} | {p:.3f} | {p / c:.3f} | "
                  f"{cc:.1f} | {pc:.1f} | {pc / cc:.2f} | {cm:.1f} | {pm:.1f} | {base:.1f} |",
                  flush=True)


if __name__ == "__main__":
    main()
