#!/usr/bin/env python3
"""The extra sections of docs/results.md: geometry-preserving mode, the feature
threshold trade-off (Figures 8 and 9) and the boundary split point.

usage: results_extra.py run DELMESH MESH_DIR TMP_DIR > extra.json
       results_extra.py svg extra.json OUT.svg

`run` calls the CLI (make, check, distance, table) with the meshes' paths
relative to MESH_DIR and prints every measured number as JSON; results.py turns
that into Markdown with sections(), and `svg` draws docs/feature_tradeoff.svg.
Nothing here is typed in except the reference implementations' ratios and
times, quoted from issue 3.
"""
import json
import os
import statistics
import subprocess
import sys

# Issue 3, section 3: output/input vertex ratios of two public geometry-preserving
# implementations, run on the corpus (in this order), and their times on horse.ply.
PRESERVE_MESHES = [
    "fandisk.off", "3holes.off", "horse.ply", "spot.obj", "armadillo.obj",
    "decimated-knight.off", "coarse/igea_coarse.off", "fertility.off",
    "coarse/horse_coarse.off", "coarse/knot_coarse.off",
]
REF_SHELL = dict(zip(PRESERVE_MESHES, ["1.016", "1.19", "1.28", "1.43", "1.46", "2.33", "2.58", "2.64", "3.69", "6.24"]))
REF_LIU = dict(zip(PRESERVE_MESHES, ["1.011", "1.10", "1.12", "1.19", "1.21", "1.53", "1.62", "1.67", "2.13", "3.61"]))
REF_TIME_MS = {"horse.ply": (21.0, 147.0)}  # (power-of-two shell splitter, Liu et al. 2015)

RULES = ["lens", "shell"]
TIMING_RUNS = 11  # the machine is shared: 5 left single slow runs in the median
DISTANCE_SAMPLES = 100000  # face samples per mesh; vertex and edge samples come on top

FEATURE_MESHES = ["coarse/knot_coarse.off", "coarse/horse_coarse.off", "coarse/igea_coarse.off"]
# The paper's Figures 8(c) and 9(c), T = 0.9: vertices added and Metro error (%).
PAPER_FIG_T09 = {"coarse/knot_coarse.off": ("coarse knot", 5088 - 400, "0.365"),
                 "coarse/igea_coarse.off": ("coarse isis", 230, "0.65")}
THRESHOLDS = ["off", "0.5", "0.7", "0.9", "0.95", "0.99", "1"]


# --------------------------------------------------------------------------- runs

def log(msg):
    print(f"results: {msg}", file=sys.stderr, flush=True)


def run(cmd, cwd):
    p = subprocess.run(cmd, cwd=cwd, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    return p.returncode, p.stdout


def out_name(tmp, mesh, tag):
    base, ext = os.path.splitext(mesh.replace("/", "_"))
    return os.path.join(tmp, f"{base}.{tag}{ext}")


def corpus(mesh_dir):
    names = sorted(n for n in os.listdir(mesh_dir) if n.endswith((".obj", ".off", ".ply")))
    names += sorted("coarse/" + n for n in os.listdir(os.path.join(mesh_dir, "coarse")) if n.endswith(".off"))
    return [n for n in names if n != "cow.obj"]  # cow.obj has a pinched vertex: refused (exit 2)


def preserve(exe, mesh_dir, tmp, mesh, rule):
    out = out_name(tmp, mesh, "pg-" + rule)
    runs = []
    for _ in range(TIMING_RUNS):
        rc, s = run([exe, "make", mesh, "-o", out, "--preserve-geometry", "--split-rule", rule,
                     "--stats", "-", "--quiet"], mesh_dir)
        st = json.loads(s)
        runs.append((rc, st))
    rc, st = runs[-1]
    kept = None  # the lens rule without pruning, once (vertices only)
    if rule == "lens":
        krc, ks = run([exe, "make", mesh, "-o", out, "--preserve-geometry", "--split-rule", rule,
                       "--no-prune", "--stats", "-", "--quiet"], mesh_dir)
        kept = json.loads(ks)["vertices_added"] if krc == 0 else None
    crc, c = run([exe, "check", out, "--json"], mesh_dir)
    drc, d = run([exe, "distance", mesh, out, "--json", "--samples", str(DISTANCE_SAMPLES)], mesh_dir)
    d = json.loads(d) if drc == 0 else {}
    c = json.loads(c) if c.strip() else {}
    os.remove(out)
    return {
        "mesh": mesh, "rule": rule, "make_rc": rc, "converged": st["converged"], "mode": st["mode"],
        "input_vertices": st["input"]["vertices"], "output_vertices": st["output"]["vertices"],
        "vertices_added": st["vertices_added"], "split_points": st["split_points"],
        "vertices_removed": st.get("vertices_removed", 0), "added_unpruned": kept,
        "swaps": st["swaps"], "boundary_splits": st["refined"]["boundary"],
        "ms": statistics.median(r[1]["seconds"]["delaunay"] for r in runs) * 1000.0,
        "verify_ms": statistics.median(r[1]["seconds"]["verify"] for r in runs) * 1000.0,
        "all_rc": [r[0] for r in runs],
        "same_output": len({r[1]["output"]["vertices"] for r in runs}) == 1,
        "check_rc": crc, "check_delaunay": c.get("delaunay"),
        "distance_rc": drc, "hausdorff_pct": d.get("hausdorff_pct"),
    }


def feature(exe, mesh_dir, tmp, mesh, t):
    out = out_name(tmp, mesh, "ft")
    opt = [] if t == "off" else ["--feature-threshold", t]
    rc, s = run([exe, "make", mesh, "-o", out] + opt + ["--measure-error", "--stats", "-", "--quiet"], mesh_dir)
    st = json.loads(s)
    os.remove(out)
    return {
        "mesh": mesh, "T": t, "make_rc": rc, "converged": st["converged"],
        "vertices_added": st["vertices_added"], "swaps": st["swaps"],
        "surface_swaps": st.get("surface_swaps"), "surface_swaps_exhausted": st.get("surface_swaps_exhausted"),
        "hausdorff_pct": st["error"]["hausdorff_pct"], "mean_pct": st["error"]["mean_pct"],
    }


def boundary_meshes(exe, mesh_dir, meshes):
    found = []
    for m in meshes:
        rc, s = run([exe, "check", m, "--json"], mesh_dir)
        if s.strip() and json.loads(s)["boundary_edges"] > 0:
            found.append(m)
    return found


def obj_vertices(path):
    with open(path) as f:
        return [tuple(map(float, l.split()[1:4])) for l in f if l.startswith("v ")]


def boundary(exe, mesh_dir, tmp, mesh):
    """Default make with both boundary split points; outputs as OBJ to compare the new vertices."""
    res = {"mesh": mesh}
    verts = {}
    for how in ("interval", "bisector"):
        out = os.path.join(tmp, f"boundary.{how}.obj")
        rc, s = run([exe, "make", mesh, "-o", out, "--boundary-split", how, "--stats", "-", "--quiet"], mesh_dir)
        st = json.loads(s)
        verts[how] = obj_vertices(out)
        os.remove(out)
        res[how] = {"make_rc": rc, "converged": st["converged"], "boundary_split": st["options"]["boundary_split"],
                    "vertices_added": st["vertices_added"], "boundary_splits": st["refined"]["boundary"],
                    "before": st["angles"]["before"], "after": st["angles"]["after"]}
        n_in = st["input"]["vertices"]
    a, b = verts["interval"][n_in:], verts["bisector"][n_in:]
    lo = [min(v[k] for v in verts["interval"][:n_in]) for k in range(3)]
    hi = [max(v[k] for v in verts["interval"][:n_in]) for k in range(3)]
    diag = sum((h - l) ** 2 for h, l in zip(hi, lo)) ** 0.5
    if len(a) == len(b):  # same splits in the same order: compare the points one by one
        d = [sum((p - q) ** 2 for p, q in zip(u, v)) ** 0.5 for u, v in zip(a, b)]
        res["points_differ"] = sum(1 for x in d if x > 0)
        res["max_point_distance_pct"] = 100.0 * max(d, default=0.0) / diag
    return res


def collect(exe, mesh_dir, tmp):
    exe = os.path.abspath(exe)
    meshes = corpus(mesh_dir)
    data = {"preserve": [], "feature": [], "boundary": []}
    order = PRESERVE_MESHES + [m for m in meshes if m not in PRESERVE_MESHES]
    out = out_name(tmp, PRESERVE_MESHES[0], "pg-default")
    rc, s = run([exe, "make", PRESERVE_MESHES[0], "-o", out, "--preserve-geometry", "--stats", "-", "--quiet"], mesh_dir)
    data["default_split_rule"] = json.loads(s)["options"]["split_rule"]
    os.remove(out)
    for m in order:
        log(f"preserve-geometry {m}")
        for rule in RULES:
            data["preserve"].append(preserve(exe, mesh_dir, tmp, m, rule))
    for m in FEATURE_MESHES:
        log(f"feature threshold {m}")
        for t in THRESHOLDS:
            data["feature"].append(feature(exe, mesh_dir, tmp, m, t))
    bm = boundary_meshes(exe, mesh_dir, meshes)
    log(f"boundary split on {' '.join(bm)}")
    data["boundary_meshes"] = bm
    data["boundary"] = [boundary(exe, mesh_dir, tmp, m) for m in bm]
    return data


# ----------------------------------------------------------------------- Markdown

def ratio(r):
    return r["output_vertices"] / r["input_vertices"]


def versus(ours, ref):
    """'yes' / 'tie' / 'no': ours against a reference ratio, at the reference's precision."""
    d = len(ref.split(".")[1])
    a, b = round(ours, d), float(ref)
    return "yes" if a < b - 1e-12 else ("tie" if abs(a - b) < 1e-12 else "no")


def mark(v):
    return {"yes": "✓", "tie": "=", "no": "✗"}[v]


def fmt_pct(x):
    return "n/a" if x is None else f"{x:.1e}"


def preserve_section(data):
    by = {(r["mesh"], r["rule"]): r for r in data["preserve"]}
    out = []
    w = out.append
    w("## Geometry-preserving mode\n")
    w("`delmesh make --preserve-geometry --split-rule lens|shell` (issue 3, section 3): swaps only "
      "where the four vertices are exactly coplanar, every other NLD edge and obtuse boundary edge "
      "is split on itself. *Ratio* = output / input vertices (four decimals here, so that a ratio just below a reference's printed interval shows as such). *ms* = `seconds.delaunay` (the "
      f"algorithm, in one process started per run, including the region labelling, the statistics before and after and the final exact scan of every edge), median of {TIMING_RUNS} runs on this "
      "shared 2-core machine. *H* = symmetric Hausdorff distance to the input "
      f"(`delmesh distance --json --samples {DISTANCE_SAMPLES}`, `hausdorff_pct`, % of the bounding-box "
      "diagonal). *ok* = `make` exited 0 and `delmesh check` on the output exited 0 (Delaunay mesh). "
      "Reference ratios and times are those quoted in issue 3 (power-of-two shell splitter, "
      "CGAL-based; Liu et al. 2015 reimplementation), measured there, not here. "
      "✓ = our ratio is lower than the reference's, = = equal at the reference's printed precision, "
      "✗ = higher.\n")
    w("| Mesh | V in | lens ratio | lens ms | shell ratio | shell ms | ref. shell | ref. Liu | lens vs shell / Liu "
      "| shell vs shell / Liu | H lens | H shell | ok |")
    w("|---|---:|---:|---:|---:|---:|---:|---:|:---:|:---:|---:|---:|:---:|")
    losses = {"lens": [], "shell": []}
    for m in PRESERVE_MESHES:
        L, S = by[(m, "lens")], by[(m, "shell")]
        vs = {}
        for rule, r in (("lens", L), ("shell", S)):
            vs[rule] = (versus(ratio(r), REF_SHELL[m]), versus(ratio(r), REF_LIU[m]))
            for name, v in zip(("shell splitter", "Liu et al."), vs[rule]):
                if v != "yes":
                    losses[rule].append((m, name, ratio(r), REF_SHELL[m] if name == "shell splitter" else REF_LIU[m], v))
        w(f"| {m} | {L['input_vertices']} | {ratio(L):.4f} | {L['ms']:.1f} | {ratio(S):.4f} | {S['ms']:.1f} | "
          f"{REF_SHELL[m]} | {REF_LIU[m]} | {mark(vs['lens'][0])} / {mark(vs['lens'][1])} | "
          f"{mark(vs['shell'][0])} / {mark(vs['shell'][1])} | {fmt_pct(L['hausdorff_pct'])} | "
          f"{fmt_pct(S['hausdorff_pct'])} | {'yes' if ok(L) and ok(S) else 'NO'} |")
    w("")
    # Times against the references (only horse.ply has reference times),
    # printed in whole milliseconds: [t - 0.5, t + 0.5) is a tie.
    def speed(ms, t):
        if ms < t - 0.5:
            return "faster than"
        return "as fast as" if ms < t + 0.5 else "slower than"

    timing = []
    for m, (t_shell, t_liu) in REF_TIME_MS.items():
        L, S = by[(m, "lens")], by[(m, "shell")]
        timing.append(
            f"On {m} the references took {t_shell:.0f} ms (shell splitter) and {t_liu:.0f} ms (Liu et al.); "
            f"ours took {L['ms']:.1f} ms with the lens rule (of which {L['verify_ms']:.1f} ms is "
            f"`seconds.verify`: the statistics and the exact scans before and after, and queueing what the first finds; regions are found during the refinement) and {S['ms']:.1f} ms with the shell rule "
            f"({S['verify_ms']:.1f} ms verify): "
            + ", ".join(f"{rule} {speed(r['ms'], t_shell)} the shell splitter and "
                        f"{speed(r['ms'], t_liu)} Liu et al's"
                        for rule, r in (("lens", L), ("shell", S)))
            + " (judged as the ratios are: a time within the reference's printed precision, "
            "whole milliseconds, is a tie)"
            + ". (Reference times come from the issue, measured on the machine it was filed "
            "from, not from a run here. Times depend much on the machine: at commit 71c0a7d, on "
            "an earlier machine with cheap page faults, the lens rule took 19.0 ms on horse.ply, "
            "with the same output; docs/design.md, 'Page faults', describes what they cost on "
            "the machine of docs/benchmarks.md.)")
    # Where we do not beat the references.
    w("**Where ours does not beat the references.** " + where_not(losses) + " " + " ".join(timing) + "\n")
    totals = {rule: sum(by[(m, rule)]["vertices_added"] for m in PRESERVE_MESHES) for rule in RULES}
    better = min(RULES, key=lambda k: totals[k])
    unpruned = sum(by[(m, "lens")]["added_unpruned"] or 0 for m in PRESERVE_MESHES)
    w(f"Over these ten meshes the lens rule adds {totals['lens']} vertices and the shell rule "
      f"{totals['shell']}; `{better}` adds fewer; the default (no `--split-rule`) is "
      f"`{data['default_split_rule']}`. Without pruning (`--no-prune`: every vertex the splits "
      f"added is kept) the lens rule adds {unpruned}: "
      + ", ".join(f"{m} {by[(m, 'lens')]['added_unpruned']} → {by[(m, 'lens')]['vertices_added']}"
                  for m in PRESERVE_MESHES)
      + " (docs/design.md, 'Pruning').\n")
    w("### Every other corpus mesh\n")
    w("No reference numbers exist for these (the shell splitter crashes on every mesh with boundary). "
      "*B-splits* = boundary edges split (Definition 4).\n")
    w("| Mesh | V in | lens ratio | lens ms | shell ratio | shell ms | B-splits lens / shell | H lens | H shell | ok |")
    w("|---|---:|---:|---:|---:|---:|---:|---:|---:|:---:|")
    others = sorted({r["mesh"] for r in data["preserve"]} - set(PRESERVE_MESHES))
    for m in others:
        L, S = by[(m, "lens")], by[(m, "shell")]
        w(f"| {m} | {L['input_vertices']} | {ratio(L):.3f} | {L['ms']:.1f} | {ratio(S):.3f} | {S['ms']:.1f} | "
          f"{L['boundary_splits']} / {S['boundary_splits']} | {fmt_pct(L['hausdorff_pct'])} | "
          f"{fmt_pct(S['hausdorff_pct'])} | {'yes' if ok(L) and ok(S) else 'NO'} |")
    allr = data["preserve"]
    bad = [f"{r['mesh']} ({r['rule']})" for r in allr if not ok(r)]
    hmax = max((r["hausdorff_pct"] for r in allr if r["hausdorff_pct"] is not None), default=float("nan"))
    lens_wins = sum(1 for m in {r["mesh"] for r in allr} if by[(m, "lens")]["output_vertices"] <= by[(m, "shell")]["output_vertices"])
    w("")
    w(f"Over all {len(allr) // 2} meshes: " + ("every run exited 0 and every output passes `delmesh check`"
                                               if not bad else "NOT all outputs pass: " + ", ".join(bad))
      + f"; the largest Hausdorff distance to the input is {hmax:.1e} % of the diagonal (rounding only); "
      f"the lens rule adds no more vertices than the shell rule on {lens_wins} of {len(allr) // 2} meshes.\n")
    return "\n".join(out)


def ok(r):
    return (r["make_rc"] == 0 and all(c == 0 for c in r["all_rc"]) and r["converged"]
            and r["check_rc"] == 0 and r["check_delaunay"] is True and r["mode"] == "preserve-geometry")


def where_not(losses):
    """One sentence per rule: per reference, the meshes where ours is not lower (ties, losses)."""
    parts = []
    for rule in RULES:
        per_ref = []
        for name in ("shell splitter", "Liu et al."):
            the = "the " if name == "shell splitter" else ""
            ls = [x for x in losses[rule] if x[1] == name]
            if not ls:
                per_ref.append(f"fewer vertices than {the}{name} on all {len(PRESERVE_MESHES)} meshes")
                continue
            lost = [x for x in ls if x[4] == "no"]
            tied = [x for x in ls if x[4] == "tie"]
            s = ""
            if lost:
                s += (f"more vertices than {the}{name} on {len(lost)} of {len(PRESERVE_MESHES)} ("
                      + ", ".join(f"{m} {r:.3f} vs {ref}" for m, _, r, ref, _ in lost) + ")")
            if tied:
                s += ((" and " if lost else "") + f"a tie at {the}{name}'s precision on "
                      + ", ".join(f"{m} ({r:.3f} vs {ref})" for m, _, r, ref, _ in tied))
            per_ref.append(s)
        parts.append(f"The {rule} rule gets " + "; ".join(per_ref) + ".")
    return " ".join(parts)


def feature_section(data):
    out = []
    w = out.append
    w("## Feature threshold: vertices against error\n")
    w("`delmesh make --feature-threshold T --measure-error` on the coarse models (issue 3, section 4; "
      "the paper's Figures 8 and 9 show T = 0.9). *off* = no `--feature-threshold` (plain Algorithm 1). "
      "*Swaps* counts every swap, *surface swaps* those that move the surface (not exactly coplanar); "
      "*exhausted* = the budget of surface-moving swaps ran out. Error in % of the input's bounding-box "
      "diagonal, symmetric, Metro-style.\n")
    w("![Vertices added against Hausdorff error, one line per mesh, points labelled by T](feature_tradeoff.svg)\n")
    w("| Mesh | T | V added | Swaps | Surface swaps | Exhausted | Hausdorff % | Mean % | Converged |")
    w("|---|---|---:|---:|---:|:---:|---:|---:|:---:|")
    for r in data["feature"]:
        ss = "n/a" if r["surface_swaps"] is None else r["surface_swaps"]
        ex = "n/a" if r["surface_swaps_exhausted"] is None else ("yes" if r["surface_swaps_exhausted"] else "no")
        conv = "yes" if r["converged"] and r["make_rc"] == 0 else f"NO (exit {r['make_rc']})"
        w(f"| {r['mesh']} | {r['T']} | {r['vertices_added']} | {r['swaps']} | {ss} | {ex} | "
          f"{r['hausdorff_pct']:.3g} | {r['mean_pct']:.3g} | {conv} |")
    w("")
    notes = []
    for m in FEATURE_MESHES:
        rs = {r["T"]: r for r in data["feature"] if r["mesh"] == m}
        off, t9, t1 = rs["off"], rs["0.9"], rs["1"]
        mono = all(rs[a]["vertices_added"] <= rs[b]["vertices_added"] for a, b in zip(THRESHOLDS, THRESHOLDS[1:]))
        notes.append(f"{m}: {off['hausdorff_pct']:.2f} % with no threshold, {t9['hausdorff_pct']:.2f} % at 0.9 "
                     f"(+{t9['vertices_added']} vertices), {t1['hausdorff_pct']:.1g} % at 1 "
                     f"(+{t1['vertices_added']}); vertices added "
                     + ("grow monotonically with T" if mono else "do not grow monotonically with T"))
    allconv = all(r["converged"] and r["make_rc"] == 0 for r in data["feature"])
    w(("Every threshold terminates and converges. " if allconv else "Not every run converged. ")
      + "; ".join(notes) + ".\n")
    cmp = []
    for m, (name, added, err) in PAPER_FIG_T09.items():
        r = next(r for r in data["feature"] if r["mesh"] == m and r["T"] == "0.9")
        cmp.append(f"{name}: paper +{added} vertices at {err} %, ours ({m}) +{r['vertices_added']} at "
                   f"{r['hausdorff_pct']:.3g} %")
    w("The paper at T = 0.9 (Figures 8 and 9, on its own coarse models, which differ from ours): "
      + "; ".join(cmp) + ". Our crease splits use the lens rule (the points that make both halves "
      "Delaunay), not the paper's crossing point.\n")
    return "\n".join(out)


def boundary_section(data):
    out = []
    w = out.append
    iv = {r["mesh"]: r["interval"] for r in data["boundary"]}
    bi = {r["mesh"]: r["bisector"] for r in data["boundary"]}
    pts = {r["mesh"]: r for r in data["boundary"]}
    w("## Boundary split point: interval (default) vs the paper's bisector\n")
    w("Default `make` (swap mode) with `--boundary-split interval` and `--boundary-split bisector` on "
      "every corpus mesh with boundary edges (found with `delmesh check --json`: "
      f"{', '.join(data['boundary_meshes'])}). Angles in degrees after the run; *% small* < 30°, "
      "*% large* > 120°. Each cell: interval / bisector; the better value in bold where they differ.\n")
    w("| Mesh | B-splits | V added | Max angle | % Small | % Large | Min angle | Converged |")
    w("|---|---:|---:|---:|---:|---:|---:|:---:|")

    def cell(a, b, fmt, lower_better):
        sa, sb = format(a, fmt), format(b, fmt)
        if sa == sb:
            return f"{sa} / {sb}"
        if (a < b) == lower_better:
            return f"**{sa}** / {sb}"
        return f"{sa} / **{sb}**"

    score = {"interval": 0, "bisector": 0}
    differ = []
    for m in data["boundary_meshes"]:
        a, b = iv[m], bi[m]
        cells = [
            (a["vertices_added"], b["vertices_added"], "d", True),
            (a["after"]["max"], b["after"]["max"], ".2f", True),
            (a["after"]["pct_below_30"], b["after"]["pct_below_30"], ".2f", True),
            (a["after"]["pct_above_120"], b["after"]["pct_above_120"], ".2f", True),
            (a["after"]["min"], b["after"]["min"], ".2f", False),
        ]
        for x, y, f, lo in cells:
            if format(x, f) != format(y, f):
                score["interval" if (x < y) == lo else "bisector"] += 1
        if any(format(x, f) != format(y, f) for x, y, f, _ in cells):
            differ.append(m)
        conv = "yes" if a["converged"] and b["converged"] and a["make_rc"] == 0 and b["make_rc"] == 0 else "NO"
        w(f"| {m} | {a['boundary_splits']} / {b['boundary_splits']} | " + " | ".join(cell(*c) for c in cells)
          + f" | {conv} |")
    w("")
    nosplit = [m for m in data["boundary_meshes"] if iv[m]["boundary_splits"] == 0 and bi[m]["boundary_splits"] == 0]
    txt = []
    if nosplit:
        txt.append(f"{', '.join(nosplit)}: no boundary split with either point (no obtuse boundary edge is "
                   "left to split), so the runs are the same.")
    for m in data["boundary_meshes"]:
        if m in nosplit:
            continue
        a, b, p = iv[m], bi[m], pts[m]
        s = (f"{m}: {a['boundary_splits']} boundary splits with the interval point, {b['boundary_splits']} "
             "with the bisector")
        if "points_differ" in p:
            s += (f"; {p['points_differ']} of the {a['vertices_added']} new points differ, by at most "
                  f"{p['max_point_distance_pct']:.2g} % of the bounding-box diagonal")
        if m not in differ:
            s += "; the angle statistics agree to two decimals"
        else:
            s += (f"; max angle after {a['after']['max']:.2f} / {b['after']['max']:.2f}, "
                  f"% small {a['after']['pct_below_30']:.2f} / {b['after']['pct_below_30']:.2f}, "
                  f"min angle {a['after']['min']:.2f} / {b['after']['min']:.2f}")
        txt.append(s + ".")
    same_pts = [m for m in data["boundary_meshes"] if pts[m].get("max_point_distance_pct", 1.0) < 1e-9
                and iv[m]["boundary_splits"] > 0]
    if same_pts:
        txt.append(f"On {', '.join(same_pts)} the two rules put every new point at the same place up to "
                   "rounding: where no neighbouring boundary edge narrows the interval, its middle is the "
                   "bisector; they differ only where it is narrowed.")
    txt.append(f"Counting the cells of the table where the two differ, the interval point is better in "
               f"{score['interval']} and the bisector in {score['bisector']}.")
    w(" ".join(txt) + "\n")
    return "\n".join(out)


def sections(data):
    return "\n".join([preserve_section(data), feature_section(data), boundary_section(data)])


# --------------------------------------------------------------------------- SVG

def nice_ticks(lo, hi, n=5):
    import math
    span = hi - lo if hi > lo else 1.0
    raw = span / n
    mag = 10 ** math.floor(math.log10(raw))
    step = min((s * mag for s in (1, 2, 2.5, 5, 10) if s * mag >= raw), default=10 * mag)
    start = math.floor(lo / step) * step
    ticks = []
    t = start
    while t <= hi + 1e-9 * step:
        ticks.append(round(t, 10))
        t += step
    if ticks[-1] < hi:
        ticks.append(round(t, 10))
    return ticks


def esc(s):
    return str(s).replace("&", "&amp;").replace("<", "&lt;").replace(">", "&gt;")


def write_svg(data, path):
    """Vertices added (x) against Hausdorff error in % (y): one polyline per mesh, points labelled by T."""
    W, H = 760, 480
    ml, mr, mt, mb = 70, 180, 40, 55
    pw, ph = W - ml - mr, H - mt - mb
    series = [(m, [r for r in data["feature"] if r["mesh"] == m]) for m in FEATURE_MESHES]
    xs = [r["vertices_added"] for _, rs in series for r in rs]
    ys = [r["hausdorff_pct"] for _, rs in series for r in rs]
    xt = nice_ticks(0, max(xs))
    yt = nice_ticks(0, max(ys))
    x0, x1, y0, y1 = xt[0], xt[-1], yt[0], yt[-1]

    def X(v):
        return ml + (v - x0) / (x1 - x0) * pw

    def Y(v):
        return mt + ph - (v - y0) / (y1 - y0) * ph

    colours = ["#1f77b4", "#d62728", "#2ca02c", "#9467bd", "#ff7f0e"]
    s = [f'<svg xmlns="http://www.w3.org/2000/svg" width="{W}" height="{H}" viewBox="0 0 {W} {H}" '
         'font-family="sans-serif" font-size="12">',
         f'<rect width="{W}" height="{H}" fill="white"/>',
         f'<text x="{ml + pw / 2}" y="22" text-anchor="middle" font-size="14">'
         'Feature threshold T: vertices added against Hausdorff error</text>']
    for t in xt:
        s.append(f'<line x1="{X(t):.1f}" y1="{mt}" x2="{X(t):.1f}" y2="{mt + ph}" stroke="#e5e5e5"/>')
        s.append(f'<text x="{X(t):.1f}" y="{mt + ph + 18}" text-anchor="middle">{t:g}</text>')
    for t in yt:
        s.append(f'<line x1="{ml}" y1="{Y(t):.1f}" x2="{ml + pw}" y2="{Y(t):.1f}" stroke="#e5e5e5"/>')
        s.append(f'<text x="{ml - 8}" y="{Y(t) + 4:.1f}" text-anchor="end">{t:g}</text>')
    s.append(f'<rect x="{ml}" y="{mt}" width="{pw}" height="{ph}" fill="none" stroke="black"/>')
    s.append(f'<text x="{ml + pw / 2}" y="{H - 12}" text-anchor="middle">vertices added</text>')
    s.append(f'<text transform="translate(18 {mt + ph / 2}) rotate(-90)" text-anchor="middle">'
             'Hausdorff error (% of bbox diagonal)</text>')
    # Labels: try a few positions around each point and take the first that overlaps no label or point
    # placed so far (boxes estimated from the font size: 11 px text, ~6.5 px per character).
    points = [(X(r["vertices_added"]), Y(r["hausdorff_pct"])) for _, rs in series for r in rs]
    placed = []

    def free(box):
        x0_, y0_, x1_, y1_ = box
        if x0_ < ml + 2 or x1_ > ml + pw - 2 or y0_ < mt + 2 or y1_ > mt + ph - 2:
            return False
        if any(not (x1_ < a or b < x0_ or y1_ < c or d < y0_) for a, c, b, d in placed):
            return False
        return not any(x0_ - 3 < px < x1_ + 3 and y0_ - 3 < py < y1_ + 3 for px, py in points)

    for i, (m, rs) in enumerate(series):
        c = colours[i % len(colours)]
        pts = " ".join(f"{X(r['vertices_added']):.1f},{Y(r['hausdorff_pct']):.1f}" for r in rs)
        s.append(f'<polyline points="{pts}" fill="none" stroke="{c}" stroke-width="1.8"/>')
        for r in rs:
            px, py = X(r["vertices_added"]), Y(r["hausdorff_pct"])
            s.append(f'<circle cx="{px:.1f}" cy="{py:.1f}" r="3.5" fill="{c}"/>')
            w_ = 6.5 * len(r["T"])
            cands = [(px + 6, py - 6), (px + 6, py + 15), (px - 6 - w_, py - 6), (px - 6 - w_, py + 15),
                     (px + 6, py + 4), (px - 6 - w_, py + 4), (px + 6, py - 18), (px + 6, py + 27),
                     (px - 6 - w_, py - 18), (px - 6 - w_, py + 27), (px + 18, py - 6), (px + 18, py + 15),
                     (px + 30, py - 6), (px + 30, py + 15)]
            tx, ty = next(((x, y) for x, y in cands if free((x, y - 10, x + w_, y + 1))), cands[0])
            placed.append((tx, ty - 10, tx + w_, ty + 1))
            s.append(f'<text x="{tx:.1f}" y="{ty:.1f}" fill="{c}" font-size="11">{esc(r["T"])}</text>')
        ly = mt + 20 + 22 * i
        s.append(f'<line x1="{ml + pw + 15}" y1="{ly}" x2="{ml + pw + 40}" y2="{ly}" stroke="{c}" stroke-width="2"/>')
        s.append(f'<text x="{ml + pw + 46}" y="{ly + 4}">{esc(m.split("/")[-1])}</text>')
    s.append(f'<text x="{ml + pw + 15}" y="{mt + 20 + 22 * len(series) + 10}" font-size="11" fill="#555">'
             'labels: T (off = no threshold)</text>')
    s.append("</svg>")
    with open(path, "w") as f:
        f.write("\n".join(s) + "\n")


def main():
    if len(sys.argv) == 5 and sys.argv[1] == "run":
        json.dump(collect(sys.argv[2], sys.argv[3], sys.argv[4]), sys.stdout, indent=1)
        print()
    elif len(sys.argv) == 4 and sys.argv[1] == "svg":
        write_svg(json.load(open(sys.argv[2])), sys.argv[3])
    else:
        sys.exit(__doc__)


if __name__ == "__main__":
    main()
