"""make_delaunay, check and intrinsic_delaunay against the CLI and the
definition of a Delaunay mesh."""

import json
import math
import threading
import time

import numpy as np
import pytest

import delmesh
from conftest import interrupted_run

CORPUS = ["spot.obj", "torus.obj", "3holes.off", "plane_holes.obj", "bob_small.ply",
          "knot_vcg_simplified.ply", "coarse/horse_coarse.off", "hand_lowres.obj", "fandisk.off"]


def test_generated_mesh_becomes_delaunay():
    V, F = delmesh.generate("torus-knot")
    assert not delmesh.check(V, F)["is_delaunay"]
    V2, F2, info = delmesh.make_delaunay(V, F)
    assert info["converged"] and info["status"] == "converged"
    c = delmesh.check(V2, F2)
    assert c["is_delaunay"] and c["nld_interior_edges"] == 0
    # Input vertices keep their indices and exact coordinates.
    assert np.array_equal(V2[: len(V)], V)
    assert V2.dtype == np.float64 and F2.dtype == np.int32
    assert info["output"]["vertices"] == len(V2) and info["output"]["faces"] == len(F2)
    assert info["vertices_added"] == len(V2) - len(V)


@pytest.mark.parametrize("name", CORPUS)
@pytest.mark.parametrize("mode", [[], ["--preserve-geometry"], ["--feature-threshold", "0.5"]])
def test_equals_the_cli_byte_for_byte(meshes, cli, tmp_path, name, mode):
    path = meshes / name
    if not path.exists():
        pytest.skip(f"{name} absent")
    out, stats = tmp_path / "out.ply", tmp_path / "stats.json"
    cli("make", path, "-o", out, "--stats", stats, "--quiet", *mode)
    # The CLI carries the file's attributes (UV seams are fixed edges), so
    # the Python call gets them too.
    V, F, attrs = delmesh.read(path, attributes=True)
    kw = {"attributes": attrs}
    if mode and mode[0] == "--preserve-geometry":
        kw["preserve_geometry"] = True
    elif mode:
        kw["feature_threshold"] = float(mode[1])
    V2, F2, info = delmesh.make_delaunay(V, F, **kw)
    Vc, Fc = delmesh.read(out)  # binary PLY of doubles: exact
    assert V2.tobytes() == Vc.tobytes()
    assert F2.tobytes() == Fc.tobytes()
    s = json.loads(stats.read_text())
    for key in ["status", "converged", "mode", "input", "output", "swaps", "parallel_swaps",
                "passes", "vertices_added", "vertices_removed", "refined", "nld_edges", "angles",
                "area"]:
        assert info[key] == s[key], key
    for key in ["split_points", "surface_swaps"]:
        assert info.get(key) == s.get(key), key
    for key in s["options"]:
        if key in info["options"]:
            assert info["options"][key] == s["options"][key], key


def test_provenance_places_added_vertices():
    V, F = delmesh.generate("hemisphere")
    V2, F2, info = delmesh.make_delaunay(V, F, preserve_geometry=True)
    p = info["provenance"]
    added = len(V2) - len(V)
    assert added > 0 and len(p["vertex"]) >= added
    on_face = p["on"] == p["on_names"].index("input_face")
    on_edge = p["on"] == p["on_names"].index("input_edge")
    assert np.all(on_face | on_edge)  # geometry preserved: every record names the input
    # The recorded weights put each vertex where it is, to rounding.
    frm = np.where(p["from"] >= 0, p["from"], 0)
    pos = np.einsum("ki,kij->kj", p["weights"], V2[frm])
    assert np.allclose(pos, V2[p["vertex"]], atol=1e-12)
    faces = F[p["face"][on_face]]
    assert np.array_equal(faces, p["from"][on_face])
    _, _, off = delmesh.make_delaunay(V, F, provenance=False)
    assert "provenance" not in off


def test_threads_do_not_change_the_result():
    V, F = delmesh.generate("bumpy-torus", target_faces=20000)
    a = delmesh.make_delaunay(V, F, threads=1)
    b = delmesh.make_delaunay(V, F, threads=0)
    assert a[0].tobytes() == b[0].tobytes() and a[1].tobytes() == b[1].tobytes()


def test_statistics_false_skips_them_and_changes_nothing_else():
    V, F = delmesh.generate("torus-knot")
    a = delmesh.make_delaunay(V, F)
    b = delmesh.make_delaunay(V, F, statistics=False)
    assert a[0].tobytes() == b[0].tobytes() and a[1].tobytes() == b[1].tobytes()
    assert b[2]["angles"] is None and b[2]["area"] is None
    assert a[2]["angles"]["after"]["min"] > 0 and a[2]["area"]["before"] > 0
    for key in ("status", "swaps", "passes", "vertices_added", "nld_edges", "refined"):
        assert a[2][key] == b[2][key], key


def test_inputs_convert_and_are_not_modified():
    V, F = delmesh.generate("cylinder")
    V0, F0 = V.copy(), F.copy()
    ref = delmesh.make_delaunay(V, F)
    for v, f in [(V.astype(np.float32).astype(np.float64), F), (np.asfortranarray(V), F),
                 (V, F.astype(np.int64)), (V, F.astype(np.uint32)), (V, F.tolist()),
                 (V[::1], np.asfortranarray(F))]:
        r = delmesh.make_delaunay(v, f)
        if v.tobytes() == V.tobytes():
            assert r[0].tobytes() == ref[0].tobytes() and r[1].tobytes() == ref[1].tobytes()
    assert np.array_equal(V, V0) and np.array_equal(F, F0)


def test_boundary_keep_and_check():
    V, F = delmesh.generate("hemisphere")
    V2, F2, info = delmesh.make_delaunay(V, F, boundary="keep")
    assert info["refined"]["boundary"] == 0
    assert delmesh.check(V2, F2, boundary="keep")["is_delaunay"]
    assert not delmesh.check(V2, F2)["is_delaunay"]  # obtuse boundary edges kept


def test_intrinsic_delaunay_keeps_the_metric():
    V, F = delmesh.generate("noisy-sphere")
    F2, L, info = delmesh.intrinsic_delaunay(V, F)
    assert info["converged"] and info["flips"] > 0
    assert F2.shape == F.shape and L.shape == F.shape
    # Heron on the side lengths: the area does not change.
    a, b, c = L.T
    s = (a + b + c) / 2
    area = np.sqrt(np.maximum(s * (s - a) * (s - b) * (s - c), 0)).sum()
    tri = V[F]
    area0 = 0.5 * np.linalg.norm(np.cross(tri[:, 1] - tri[:, 0], tri[:, 2] - tri[:, 0]), axis=1).sum()
    assert area == pytest.approx(area0, rel=1e-9)
    assert info["area"] == pytest.approx(area0, rel=1e-9)
    sec = info["seconds"]
    assert all(sec[k] >= 0 for k in ("setup", "flips", "verify", "total"))
    assert sec["setup"] + sec["flips"] + sec["verify"] <= sec["total"] * (1 + 1e-12)


def test_gil_is_released():
    V, F = delmesh.generate("torus-knot", target_faces=300000)
    ticks = []
    done = threading.Event()

    def tick():
        while not done.is_set():
            ticks.append(time.perf_counter())
            time.sleep(0.005)

    t = threading.Thread(target=tick)
    t.start()
    start = time.perf_counter()
    delmesh.make_delaunay(V, F, threads=1)
    end = time.perf_counter()
    done.set()
    t.join()
    during = [x for x in ticks if start < x < end]
    # The other thread ran during the call (under the GIL it would not tick
    # at all between the call's start and its end).
    assert end - start > 0.05
    assert len(during) >= 3


def test_ctrl_c_interrupts_at_a_pass_boundary():
    V, F = delmesh.generate("torus-knot", target_faces=3000000)
    elapsed, full = interrupted_run(lambda: delmesh.make_delaunay(V, F, threads=1, provenance=False))
    assert elapsed < 0.25 * full + 1.0 + 0.2 * full  # the next report, a second at most
    assert elapsed < full
    # The interpreter is fine afterwards.
    assert delmesh.check(*delmesh.generate("tetrahedron"))["interior_edges"] == 6


def test_check_names_the_worst_edge_by_its_vertices_as_the_cli(cli, tmp_path):
    # The edge index was the library's own mesh's, which the caller never
    # sees (a review); now the vertex pair of `delmesh check --json`.
    V, F = delmesh.generate("torus-knot", target_faces=500)
    path = tmp_path / "knot.obj"
    delmesh.write(path, V, F)
    c = delmesh.check(V, F)
    assert not c["is_delaunay"]
    a, b = c["worst_edge"]
    assert any({a, b} <= set(f) for f in F.tolist())
    r = cli("check", "--json", path, check=False)
    assert json.loads(r.stdout)["worst_edge"] == [a, b]
    V2, F2, _ = delmesh.make_delaunay(V, F)
    assert delmesh.check(V2, F2)["worst_edge"] is None


def test_folds_of_a_rounded_plane_make_no_zero_area_face():
    # planar-random on a grid of 1/64 folds 9 edges; a swap there could make
    # a face of zero area (make stopped, split_not_representable), which no
    # run makes now: the edge is split instead.
    V, F = delmesh.generate("planar-random", seed=29, target_faces=60)
    V = np.round(np.asarray(V) * 64) / 64
    V2, F2, info = delmesh.make_delaunay(V, F)
    assert info["converged"], info["status"]
    assert info["refined"]["exposed2"] > 0
    corners = V2[F2]
    cross = np.cross(corners[:, 1] - corners[:, 0], corners[:, 2] - corners[:, 0])
    assert np.all(np.any(cross != 0, axis=1))  # rounded; folds_test.cpp decides exactly
    assert delmesh.check(V2, F2)["is_delaunay"]


def test_an_unsplittable_edge_is_named_with_its_reason_as_by_the_cli(cli, tmp_path):
    # A thin slab rounded to eighths and nudged by a few ulps (near-ties), as
    # in cli_make.UnsplittableLongEdgeIsNotCalledShort: a 2-exposed crossing
    # falls within rounding of one end of an edge 0.25 long. (planar-random
    # on a grid of 1/64 stopped here too, on a swap into a zero-area face,
    # which is no longer made.)
    V, F = delmesh.generate("thin-slab", seed=1, target_faces=40)
    V = np.sign(V) * np.floor(np.abs(V) * 8 + 0.5) / 8  # std::round: halves away from 0
    flat = V.reshape(-1)
    for i in range(flat.size):
        ulps = i * 7 % 9 - 4
        for _ in range(abs(ulps)):
            flat[i] = np.nextafter(flat[i], np.inf if ulps > 0 else -np.inf)
    path = tmp_path / "slab.ply"
    delmesh.write(path, V, F)
    V, F = delmesh.read(path)[:2]
    V2, _, info = delmesh.make_delaunay(V, F)
    assert info["status"] == "split_not_representable"
    a, b = info["unsplittable_edge"]
    assert np.linalg.norm(V2[a] - V2[b]) > 1e-3  # not a short edge
    stats = tmp_path / "stats.json"
    r = cli("make", path, "-o", tmp_path / "out.ply", "--stats", stats, "-q", check=False)
    assert r.returncode == 3, r.stderr
    j = json.loads(stats.read_text())
    assert info["unsplittable_reason"] == j["unsplittable_reason"] != "none"
    assert list(info["unsplittable_edge"]) == j["unsplittable_edge"]
    assert "ulps" not in r.stderr
