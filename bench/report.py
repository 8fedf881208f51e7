#!/usr/bin/env python3
"""Turns the results of bench/run_benchmarks.sh into docs/benchmarks.md.

Reads, from the results folder: micro.json (Google Benchmark), hyperfine-*.json
(hyperfine), cli.tsv (peak RSS of the CLI: name, path, command, kbytes, exit
status) and loadavg-{micro,cli}.txt. Standard library only.
"""

import argparse
import datetime
import glob
import json
import os
import re
import statistics
import subprocess
import sys

# Targets from the issue, and reference points measured earlier on this machine.
TARGET_EDGES_PER_S = 10e6  # make_delaunay, meshes over 100k edges
TARGET_EDGES_MIN = 100_000
TARGET_MAKE_OVER_CONVERT = 1.3  # issue 29 (was 1.5)
TARGET_BYTES_PER_FACE = 120  # issue 29 (was 150)
TARGET_OVER_FIFO = 1.5  # issue 29: make_delaunay / fifo_flips, meshes over 10^4 edges
TARGET_FIFO_EDGES_MIN = 10_000
REFERENCES = [
    ("bare FIFO flip loop, no refinement (150k-edge mesh)", "19 M edges/s"),
    ("fastest public extrinsic flipper (150k-edge mesh)", "27 M edges/s"),
    ("libigl intrinsic flips (150k-edge mesh)", "2.5 M edges/s"),
    ("geometry-central (150k-edge mesh)", "3.8 M edges/s"),
    ("the paper's bone model, 150k edges", "6.3 s (0.024 M edges/s)"),
]
KINDS = ["read", "build", "make_delaunay", "fifo_flips", "preserve_geometry", "preserve_no_prune", "write_obj",
         "write_ply"]
KEPT_MARKER = ("<!-- Below: sections written by hand or by other scripts "
               "(scripts/report_bench.sh, scripts/intrinsic.sh); bench/report.py keeps them. -->")
TO_MS = {"ns": 1e-6, "us": 1e-3, "ms": 1.0, "s": 1e3}


def run(cmd, cwd=None):
    try:
        return subprocess.run(cmd, cwd=cwd, capture_output=True, text=True, check=True).stdout.strip()
    except (OSError, subprocess.CalledProcessError):
        return ""


def machine_info(root, build):
    info = {}
    info["nproc"] = run(["nproc"]) or str(os.cpu_count())
    model = ""
    try:
        with open("/proc/cpuinfo") as f:
            for line in f:
                if line.startswith("model name"):
                    model = line.split(":", 1)[1].strip()
                    break
    except OSError:
        pass
    info["cpu"] = model or "unknown"
    try:
        with open("/proc/meminfo") as f:
            kb = int(f.readline().split()[1])
        info["memory"] = f"{kb / 2**20:.1f} GiB"
    except (OSError, ValueError, IndexError):
        info["memory"] = "unknown"
    cache = {}
    try:
        with open(os.path.join(build, "CMakeCache.txt")) as f:
            for line in f:
                m = re.match(r"^([A-Za-z_]+):[A-Z]+=(.*)$", line.strip())
                if m:
                    cache[m.group(1)] = m.group(2)
    except OSError:
        pass
    cxx = cache.get("CMAKE_CXX_COMPILER", "c++")
    info["compiler"] = (run([cxx, "--version"]).splitlines() or ["unknown"])[0]
    build_type = cache.get("CMAKE_BUILD_TYPE", "")
    flags = cache.get(f"CMAKE_CXX_FLAGS_{build_type.upper()}", "") if build_type else ""
    extra = cache.get("CMAKE_CXX_FLAGS", "")
    info["build"] = f"{build_type} ({' '.join(x for x in (extra, flags) if x)})"
    commit = run(["git", "rev-parse", "--short=12", "HEAD"], cwd=root) or "unknown"
    dirty = run(["git", "status", "--porcelain", "--untracked-files=no"], cwd=root)
    info["commit"] = commit + (" (with uncommitted changes)" if dirty else "")
    info["subject"] = run(["git", "log", "-1", "--format=%s"], cwd=root)
    info["date"] = datetime.datetime.now(datetime.timezone.utc).strftime("%Y-%m-%d %H:%M UTC")
    info["kernel"] = run(["uname", "-sr"])
    return info


def load_micro(path):
    """{(kind, case): row} with medians over repetitions, plus skipped benchmarks."""
    if not os.path.exists(path):
        return None, {}, []
    with open(path) as f:
        data = json.load(f)
    groups = {}
    skipped = []
    for b in data.get("benchmarks", []):
        if b.get("run_type", "iteration") != "iteration":
            continue
        name = b.get("run_name", b["name"]).removesuffix("/manual_time")
        if b.get("error_occurred"):
            skipped.append((name, b.get("error_message", "")))
            continue
        groups.setdefault(name, []).append(b)
    rows = {}
    standard = {"name", "run_name", "run_type", "repetitions", "repetition_index", "threads",
                "iterations", "real_time", "cpu_time", "time_unit", "family_index",
                "per_family_instance_index", "aggregate_name", "aggregate_unit",
                "error_occurred", "error_message"}
    for name, runs in groups.items():
        kind, _, case = name.partition("/")
        row = {"kind": kind, "case": case, "repetitions": len(runs),
               "iterations": statistics.median(r["iterations"] for r in runs)}
        row["ms"] = statistics.median(r["real_time"] * TO_MS[r["time_unit"]] for r in runs)
        row["ms_min"] = min(r["real_time"] * TO_MS[r["time_unit"]] for r in runs)
        row["ms_max"] = max(r["real_time"] * TO_MS[r["time_unit"]] for r in runs)
        for key in runs[0]:
            if key not in standard and isinstance(runs[0][key], (int, float)):
                row[key] = statistics.median(r[key] for r in runs if key in r)
        rows[(kind, case)] = row
    skipped_unique = sorted(set(skipped))
    return data.get("context", {}), rows, skipped_unique


def load_hyperfine(results):
    out = {}
    for path in sorted(glob.glob(os.path.join(results, "hyperfine-*.json"))):
        name = os.path.basename(path)[len("hyperfine-"):-len(".json")]
        with open(path) as f:
            data = json.load(f)
        cmds = {}
        for r in data.get("results", []):
            label = r.get("command", "")
            key = "make" if label == "make" or " make " in label else "convert"
            times = r.get("times") or []
            median = r.get("median", statistics.median(times) if times else float("nan"))
            cmds[key] = {"median": median, "min": r.get("min"), "max": r.get("max"),
                         "user": r.get("user", 0.0), "system": r.get("system", 0.0),
                         "runs": len(times), "exit_codes": r.get("exit_codes") or []}
        out[name] = cmds
    return out


def load_rss(results):
    out = {}
    path = os.path.join(results, "cli.tsv")
    if not os.path.exists(path):
        return out
    with open(path) as f:
        for line in f:
            parts = line.rstrip("\n").split("\t")
            if len(parts) != 5:
                continue
            name, file, cmd, kb, status = parts
            out.setdefault(name, {"path": file})[cmd] = {"kb": int(kb or 0), "status": int(status)}
    return out


BASELINE = "(baseline)"  # cli.tsv row: peak RSS of `delmesh --version`


def cpu_of(cmd):
    """Mean user + system seconds of a hyperfine command."""
    return (cmd.get("user") or 0.0) + (cmd.get("system") or 0.0)


def count_faces(path):
    """Faces in a mesh file, from its header (PLY, OFF) or its face lines (OBJ)."""
    try:
        ext = os.path.splitext(path)[1].lower()
        if ext == ".ply":
            with open(path, "rb") as f:
                for raw in f:
                    line = raw.decode("latin-1").strip()
                    if line.startswith("element face"):
                        return int(line.split()[2])
                    if line == "end_header":
                        break
        elif ext == ".off":
            with open(path) as f:
                tokens = []
                for line in f:
                    line = line.split("#", 1)[0].strip()
                    if not line:
                        continue
                    tokens += line.split()
                    if tokens[0].upper().endswith("OFF"):
                        tokens = tokens[1:]
                    if len(tokens) >= 2:
                        return int(tokens[1])
        elif ext == ".obj":
            with open(path, "rb") as f:
                return sum(1 for line in f if line.startswith(b"f "))
    except (OSError, ValueError, IndexError):
        pass
    return 0


def fmt_ms(ms):
    if ms >= 1000:
        return f"{ms / 1000:.2f} s"
    if ms >= 10:
        return f"{ms:.1f} ms"
    return f"{ms:.2f} ms"


def fmt_int(x):
    return f"{int(round(x)):,}".replace(",", " ")


def mark(ok):
    return "met" if ok else "**not met**"


def case_order(rows, kind):
    """Corpus meshes by input size (largest first), then the generated ones."""
    items = [r for (k, _), r in rows.items() if k == kind]
    generated = re.compile(r".*-\d+[kM](\.obj|\.ply)?$")
    corpus = sorted((r for r in items if not generated.match(r["case"])),
                    key=lambda r: -r.get("faces", 0))
    gen = sorted((r for r in items if generated.match(r["case"])),
                 key=lambda r: (r["case"].rsplit("-", 1)[0], r.get("faces", 0), r["case"]))
    return corpus + gen


def load_counts(results):
    """counts.tsv of run_benchmarks.sh step 5: floor rows (mesh, none, fifo,
    make, make with statistics) and cli rows (mesh, make, convert)."""
    floors, cli = [], []
    try:
        with open(os.path.join(results, "counts.tsv")) as f:
            for line in f:
                p = line.rstrip("\n").split("\t")
                try:
                    if p[0] == "floor" and len(p) == 6:
                        floors.append((p[1], *[int(x.replace(",", "")) for x in p[2:]]))
                    elif p[0] == "cli" and len(p) == 4:
                        cli.append((p[1], *[int(x.replace(",", "")) for x in p[2:]]))
                except ValueError:
                    continue  # a run that failed: no count
    except OSError:
        pass
    return floors, cli


def main():
    ap = argparse.ArgumentParser(description=__doc__)
    ap.add_argument("--root", required=True)
    ap.add_argument("--build", required=True)
    ap.add_argument("--results", required=True)
    ap.add_argument("--output", required=True)
    ap.add_argument("--quick", action="store_true")
    args = ap.parse_args()

    info = machine_info(args.root, args.build)
    context, rows, skipped = load_micro(os.path.join(args.results, "micro.json"))
    hf = load_hyperfine(args.results)
    rss = load_rss(args.results)
    count_floors, count_cli = load_counts(args.results)
    baseline_kb = rss.pop(BASELINE, {}).get("version", {}).get("kb", 0)
    loadavg = []
    for part in ("micro", "cli"):
        try:
            with open(os.path.join(args.results, f"loadavg-{part}.txt")) as f:
                loadavg += [line.split()[:4] for line in f if line.strip()]
        except OSError:
            pass

    def faces_of(name, path):
        r = rows.get(("read", name)) or rows.get(("build", name))
        if r and r.get("faces"):
            return int(r["faces"])
        return count_faces(path)

    L = []
    w = L.append
    w("# Benchmarks")
    w("")
    w("Written by `bench/run_benchmarks.sh` (with `bench/report.py`); rerun the script rather "
      "than editing this file." + (" **Quick run** (`--quick`): fewer repetitions and runs, no "
                                   "10^6-face micro-benchmarks." if args.quick else ""))
    w("")
    w("The machine is shared with other builds and tests, so single timings are noisy: the "
      "tables give medians over repetitions, and make/convert ratios come from runs made side by "
      "side. When the load average (below) is above the number of cores, a run also waits for a "
      "core and its wall time grows; the CPU-time columns do not, so they are given beside the "
      "wall times.")
    w("")
    w("## Machine and build")
    w("")
    w("| | |")
    w("|---|---|")
    w(f"| date | {info['date']} |")
    w(f"| commit | `{info['commit']}` {info['subject']} |")
    w(f"| CPU | {info['cpu']} |")
    w(f"| nproc | {info['nproc']} |")
    w(f"| memory | {info['memory']} |")
    w(f"| kernel | {info['kernel']} |")
    w(f"| compiler | {info['compiler']} |")
    w(f"| build | {info['build']} |")
    if context:
        w(f"| Google Benchmark | {context.get('library_build_type', '?')} build of the library "
          f"(Debian package); CPU scaling "
          f"{'on' if context.get('cpu_scaling_enabled') else 'off or unknown'} |")
    if loadavg:
        w("| load average (1, 5, 15 min) at the start of | " +
          "; ".join(f"{x[0]}: {' '.join(x[1:4])}" for x in loadavg) + " |")
    w("")

    # --- targets -----------------------------------------------------------
    w("## Targets")
    w("")
    w("| target | case | measured | |")
    w("|---|---|---|---|")
    big = [r for r in case_order(rows, "make_delaunay") if r.get("edges", 0) > TARGET_EDGES_MIN]
    for r in big:
        eps = r.get("edges_per_s", 0)
        eps_cpu = r["edges"] / r["cpu_s"] if r.get("cpu_s") else 0
        status = mark(eps >= TARGET_EDGES_PER_S)
        if eps < TARGET_EDGES_PER_S <= eps_cpu:
            status = "met by CPU time only"
        floor = rows.get(("fifo_flips", r["case"]), {}).get("edges_per_s", 0)
        if eps < TARGET_EDGES_PER_S and 0 < floor < TARGET_EDGES_PER_S:
            status += f"; so is the bare FIFO floor ({floor / 1e6:.2f} M edges/s, below)"
        w(f"| make_delaunay >= 10 M input edges/s (meshes over 100k edges) | {r['case']} "
          f"({fmt_int(r['edges'])} edges) | {eps / 1e6:.2f} M edges/s wall, "
          f"{eps_cpu / 1e6:.2f} by CPU time | {status} |")
    for r in case_order(rows, "make_delaunay"):
        f = rows.get(("fifo_flips", r["case"]))
        if not f or r.get("edges", 0) <= TARGET_FIFO_EDGES_MIN or not f.get("ms"):
            continue
        ratio = r["ms"] / f["ms"]
        w(f"| make_delaunay within {TARGET_OVER_FIFO}x of `fifo_flips/` (meshes over 10^4 edges) "
          f"| {r['case']} ({fmt_int(r['edges'])} edges) | {ratio:.2f}x ({fmt_ms(r['ms'])} vs "
          f"{fmt_ms(f['ms'])}) | {mark(ratio <= TARGET_OVER_FIFO)} |")
    for name, cmds in hf.items():
        if "make" in cmds and "convert" in cmds and cmds["convert"]["median"] > 0:
            ratio = cmds["make"]["median"] / cmds["convert"]["median"]
            cpu_ratio = cpu_of(cmds["make"]) / cpu_of(cmds["convert"]) if cpu_of(cmds["convert"]) else 0
            status = mark(ratio <= TARGET_MAKE_OVER_CONVERT)
            if ratio > TARGET_MAKE_OVER_CONVERT >= cpu_ratio:
                status = "met by CPU time only"
            w(f"| `delmesh make` within {TARGET_MAKE_OVER_CONVERT}x of `delmesh convert` | {name} | {ratio:.2f}x wall, "
              f"{cpu_ratio:.2f}x CPU | {status} |")
    for name, entry in rss.items():
        faces = faces_of(name, entry["path"])
        if "make" in entry and faces:
            bpf = entry["make"]["kb"] * 1024 / faces
            floor = ""
            if "convert" in entry:
                cpf = entry["convert"]["kb"] * 1024 / faces
                floor = f"; `convert` {cpf:.0f} B/face"
                if baseline_kb:
                    floor += f", the process alone ({baseline_kb} KiB) {baseline_kb * 1024 / faces:.0f}"
            w(f"| peak memory of `delmesh make` <= {TARGET_BYTES_PER_FACE} bytes per input face | {name} "
              f"({fmt_int(faces)} faces) | {bpf:.0f} B/face{floor} | {mark(bpf <= TARGET_BYTES_PER_FACE)} |")
    if not hf:
        w(f"| `delmesh make` within {TARGET_MAKE_OVER_CONVERT}x of `delmesh convert` | | not measured (no CLI) | |")
    if not rss:
        w(f"| peak memory <= {TARGET_BYTES_PER_FACE} bytes per input face | | not measured (no CLI) | |")
    w("")
    w("Reference points for make_delaunay, measured earlier on this machine:")
    w("")
    w("| reference | throughput |")
    w("|---|---|")
    for what, value in REFERENCES:
        w(f"| {what} | {value} |")
    w("")

    # --- make_delaunay -------------------------------------------------------
    if rows:
        w("## make_delaunay")
        w("")
        w("`make_delaunay` with default options (boundary split, no feature preservation), on a "
          "copy of the built mesh made outside the timed region. M edges/s counts input edges. "
          "Swap, refine and verify are the report's phase timings (verify: the first exact scan "
          "and the final check; without statistics, the library's default since issue 29, the "
          "check re-tests only the edges the run changed; scans run on two threads). CPU is the process CPU "
          "time of the call (all threads), so M edges/s by CPU is a lower bound for an idle "
          "machine, and the wall figure is too when the load average is above the core count.")
        w("")
        w("| mesh | vertices | edges | median | CPU | M edges/s | M edges/s by CPU | swaps | passes "
          "| vertices added | swap | refine | verify | reps |")
        w("|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|")
        for r in case_order(rows, "make_delaunay"):
            conv = "" if r.get("converged", 1) >= 1 else " (not converged)"
            cpu_rate = r.get("edges", 0) / r["cpu_s"] / 1e6 if r.get("cpu_s") else 0
            w(f"| {r['case']}{conv} | {fmt_int(r.get('vertices', 0))} | {fmt_int(r.get('edges', 0))} "
              f"| {fmt_ms(r['ms'])} | {fmt_ms(r.get('cpu_s', 0) * 1e3)} "
              f"| {r.get('edges_per_s', 0) / 1e6:.2f} | {cpu_rate:.2f} "
              f"| {fmt_int(r.get('swaps', 0))} | {fmt_int(r.get('passes', 0))} "
              f"| {fmt_int(r.get('vertices_added', 0))} | {fmt_ms(r.get('s_swap', 0) * 1e3)} "
              f"| {fmt_ms(r.get('s_refine', 0) * 1e3)} | {fmt_ms(r.get('s_verify', 0) * 1e3)} "
              f"| {r['repetitions']} |")
        w("")

        fifo = [r for r in case_order(rows, "fifo_flips") if ("make_delaunay", r["case"]) in rows]
        if fifo:
            w("### The floor: a bare FIFO flip loop")
            w("")
            w("What the issue's reference figure (19 M edges/s on a 150k-edge mesh) describes, run "
              "on the same meshes: one thread, a first-in-first-out queue of every interior edge, "
              "the rounded cotangent test (no exact fallback), no priority, no refinement, no final "
              "scan (`fifo_flips/` in bench/benchmarks.cpp). It is not a Delaunay tool, but no flip "
              "algorithm does less per swap, so its rate bounds what any can reach on a mesh that "
              "needs that many swaps. Ratio: make_delaunay's median over the loop's.")
            w("")
            w("| mesh | edges | FIFO swaps | FIFO swaps per edge | FIFO median | FIFO M edges/s "
              "| make_delaunay M edges/s | ratio |")
            w("|---|---:|---:|---:|---:|---:|---:|---:|")
            for r in fifo:
                md = rows[("make_delaunay", r["case"])]
                edges = r.get("edges", 0)
                per_edge = r.get("swaps", 0) / edges if edges else 0
                ratio = md["ms"] / r["ms"] if r["ms"] else 0
                w(f"| {r['case']} | {fmt_int(edges)} | {fmt_int(r.get('swaps', 0))} "
                  f"| {per_edge:.2f} | {fmt_ms(r['ms'])} | {r.get('edges_per_s', 0) / 1e6:.2f} "
                  f"| {md.get('edges_per_s', 0) / 1e6:.2f} | {ratio:.2f} |")
            w("")

        if count_floors:
            w("### The floor by instruction count")
            w("")
            w("Instructions (callgrind, millions) of one call on one thread, the process's setup "
              "(reading and building the mesh: `delmesh_floor_study --only none`) subtracted: "
              "`make_delaunay` with default options (no statistics, exact, every edge's verdict "
              "certified at the end), the same with `statistics = true` (the angle and area "
              "passes fused into its scans, as before issue 29), and the FIFO loop above. Unlike "
              "the wall times, these do not move with the load of the machine, but they count a "
              "cache miss as one instruction: the FIFO loop's sequential order misses less than "
              "the priority order (Section 4.2.1) that Algorithm 1 follows.")
            w("")
            w("| mesh | FIFO | make_delaunay | ratio | with statistics | ratio |")
            w("|---|---:|---:|---:|---:|---:|")
            for name, none, fifo, make, stats in count_floors:
                f, m, s = (fifo - none) / 1e6, (make - none) / 1e6, (stats - none) / 1e6
                w(f"| {name} | {f:.1f} | {m:.1f} | {m / f:.2f} | {s:.1f} | {s / f:.2f} |")
            w("")
        if count_cli:
            w("### `delmesh make` against `delmesh convert` by instruction count")
            w("")
            w("Whole processes, one thread (`make --threads 1 --quiet`; `convert` reads, checks, "
              "builds and writes the same mesh). With the FIFO loop's count in place of "
              "make_delaunay's (the table above), make could not go below the last column.")
            w("")
            w("| mesh | make (M) | convert (M) | ratio | floor: convert + FIFO |")
            w("|---|---:|---:|---:|---:|")
            fifo_of = {name: fifo - none for name, none, fifo, _m, _s in count_floors}
            for name, make, convert in count_cli:
                floor = (f"{(convert + fifo_of[name]) / convert:.2f}" if name in fifo_of else "")
                w(f"| {name} | {make / 1e6:.0f} | {convert / 1e6:.0f} | {make / convert:.2f} "
                  f"| {floor} |")
            w("")

        pres = case_order(rows, "preserve_geometry")
        if pres:
            w("## preserve_geometry")
            w("")
            w("`make_delaunay` with `preserve_geometry` (the lens rule), same harness. Issue 3's "
              "reference points on horse.ply, measured when the issue was filed: 21 ms (power-of-two "
              "shell splitter, CGAL-based) and 147 ms (Liu et al. 2015 reimplementation).")
            w("")
            unpruned = {r["case"]: r for r in case_order(rows, "preserve_no_prune")}
            w("*Without pruning*: the same run with `prune = false` (`preserve_no_prune/`), every "
              "vertex the splits added kept (docs/design.md, 'Pruning').")
            w("")
            w("| mesh | vertices | median | CPU | vertices added | flips | refine | verify | reps "
              "| without pruning: median | added |")
            w("|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|")
            for r in pres:
                conv = "" if r.get("converged", 1) >= 1 else " (not converged)"
                u = unpruned.get(r["case"])
                tail = (f"| {fmt_ms(u['ms'])} | {fmt_int(u.get('vertices_added', 0))} |" if u
                        else "| | |")
                w(f"| {r['case']}{conv} | {fmt_int(r.get('vertices', 0))} | {fmt_ms(r['ms'])} "
                  f"| {fmt_ms(r.get('cpu_s', 0) * 1e3)} | {fmt_int(r.get('vertices_added', 0))} "
                  f"| {fmt_int(r.get('swaps', 0))} | {fmt_ms(r.get('s_refine', 0) * 1e3)} "
                  f"| {fmt_ms(r.get('s_verify', 0) * 1e3)} | {r['repetitions']} " + tail)
            w("")

        def rate_table(kind, title, note, with_bytes):
            items = case_order(rows, kind)
            if not items:
                return
            w(f"## {title}")
            w("")
            w(note)
            w("")
            head = "| mesh | faces | median | CPU | M faces/s |" + (" MB/s |" if with_bytes else "")
            w(head)
            w("|---|---:|---:|---:|---:|" + ("---:|" if with_bytes else ""))
            for r in items:
                line = (f"| {r['case']} | {fmt_int(r.get('faces', 0))} | {fmt_ms(r['ms'])} "
                        f"| {fmt_ms(r.get('cpu_s', 0) * 1e3)} | {r.get('faces_per_s', 0) / 1e6:.2f} |")
                if with_bytes:
                    line += f" {r.get('bytes_per_second', 0) / 1e6:.0f} |"
                w(line)
            w("")

        rate_table("read", "read_mesh",
                   "`read_mesh` from the page cache: corpus files in their own format, generated "
                   "meshes as OBJ and binary PLY written by `write_mesh`. MB/s counts file bytes.",
                   True)
        rate_table("build", "HalfedgeMesh::from_triangles",
                   "Connectivity from the triangle list, all manifold checks included.", False)
        rate_table("write_obj", "write_mesh, OBJ",
                   "To a file in the temporary folder (temporary file and rename included). "
                   "MB/s counts bytes written.", True)
        rate_table("write_ply", "write_mesh, binary PLY",
                   "Binary little-endian PLY with double coordinates, as `write_mesh` writes by "
                   "default.", True)
    else:
        w("(No Google Benchmark results: run without `--no-micro`.)")
        w("")

    if skipped:
        w("Skipped benchmarks:")
        w("")
        for name, msg in skipped:
            w(f"- `{name}`: {msg}")
        w("")

    # --- CLI ------------------------------------------------------------------
    w("## CLI: `delmesh make` against `delmesh convert`")
    w("")
    if hf:
        w("hyperfine, 2 warm-up runs, then the runs counted below, both commands on the same "
          "input one after the other (`make IN -o OUT --quiet`, `convert IN OUT`, OUT in the "
          "input's format). The ratio is of the medians. CPU is hyperfine's mean user + system "
          "time (all threads), which does not grow while a run waits for a core.")
        w("")
        w("| input | faces | make median | convert median | make / convert | make range "
          "| make CPU | convert CPU | CPU ratio | runs |")
        w("|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|")
        for name, cmds in hf.items():
            if "make" not in cmds or "convert" not in cmds:
                continue
            m, c = cmds["make"], cmds["convert"]
            faces = faces_of(name, rss.get(name, {}).get("path", ""))
            ratio = m["median"] / c["median"] if c["median"] else float("nan")
            w(f"| {name} | {fmt_int(faces)} | {fmt_ms(m['median'] * 1e3)} | {fmt_ms(c['median'] * 1e3)} "
              f"| {ratio:.2f}x | {fmt_ms(m['min'] * 1e3)} - {fmt_ms(m['max'] * 1e3)} "
              f"| {fmt_ms(cpu_of(m) * 1e3)} | {fmt_ms(cpu_of(c) * 1e3)} "
              f"| {cpu_of(m) / cpu_of(c) if cpu_of(c) else 0:.2f}x | {m['runs']} |")
        w("")
    else:
        w("Not measured in this run (the CLI was not built, or `--no-cli`).")
        w("")
    if rss:
        w("### Peak memory")
        w("")
        w("Maximum resident set size from `/usr/bin/time -v` (the median of 5 runs each), per input face. "
          "It includes the process's fixed cost (code, libraries, allocator: "
          f"{baseline_kb / 1024:.1f} MiB for `delmesh --version`), which weighs most on small "
          "inputs; the column \"above baseline\" leaves it out.")
        w("")
        w("| input | faces | make peak | make B/face | above baseline | convert peak | convert B/face "
          "| make exit |")
        w("|---|---:|---:|---:|---:|---:|---:|---:|")
        for name, entry in rss.items():
            faces = faces_of(name, entry["path"])
            mk, cv = entry.get("make"), entry.get("convert")

            def cell(x):
                if not x or not faces:
                    return "-", "-"
                return f"{x['kb'] / 1024:.1f} MiB", f"{x['kb'] * 1024 / faces:.0f}"

            mp, mb = cell(mk)
            cp, cb = cell(cv)
            net = f"{(mk['kb'] - baseline_kb) * 1024 / faces:.0f}" if mk and faces and baseline_kb else "-"
            w(f"| {name} | {fmt_int(faces)} | {mp} | {mb} | {net} | {cp} | {cb} | "
              f"{mk['status'] if mk else '-'} |")
        w("")

    w("## Reproducing")
    w("")
    w("```sh")
    w("bench/run_benchmarks.sh            # build-bench/, about 10 minutes, writes this file")
    w("bench/run_benchmarks.sh --quick    # a smoke run")
    w("build-bench/bench/delmesh_bench --benchmark_filter='make_delaunay/.*' --benchmark_repetitions=5")
    w("```")
    w("")
    w("Raw results stay in `build-bench/bench-results/` (micro.json, hyperfine-*.json, cli.tsv, "
      "counts.tsv).")
    w("")
    # Sections written by hand or by other scripts (the report page, the
    # intrinsic floor, earlier issues' studies) follow this marker; they are
    # kept as they are.
    kept = ""
    try:
        with open(args.output) as f:
            old = f.read()
        at = old.find(KEPT_MARKER)
        if at >= 0:
            kept = old[at:]
    except OSError:
        pass
    with open(args.output, "w") as f:
        f.write("\n".join(L))
        f.write("\n" + (kept or KEPT_MARKER + "\n"))
    return 0


if __name__ == "__main__":
    sys.exit(main())
