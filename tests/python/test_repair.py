"""repair(): a mesh damaged on purpose comes back manifold, oriented and
accepted by make_delaunay, with the report naming exactly the damage done."""

import doctest
import json
import math
from collections import Counter

import numpy as np
import pytest

import delmesh

# A unit cube, faces counter-clockwise seen from outside (outward normals).
CUBE_V = np.array([[x, y, z] for z in (0.0, 1.0) for y in (0.0, 1.0) for x in (0.0, 1.0)])
CUBE_QUADS = [[0, 2, 3, 1], [4, 5, 7, 6], [0, 1, 5, 4], [2, 6, 7, 3], [0, 4, 6, 2], [1, 3, 7, 5]]


def fan(q):
    return [[q[0], q[1], q[2]], [q[0], q[2], q[3]]]


def signed_volume(V, F):
    a, b, c = V[F[:, 0]], V[F[:, 1]], V[F[:, 2]]
    return float(np.einsum("ij,ij->i", a, np.cross(b, c)).sum()) / 6


def assert_manifold_oriented(V, F):
    """Every edge has two faces that use it in opposite directions, and every
    vertex's faces form one fan (what HalfedgeMesh needs of a closed mesh)."""
    directed = Counter((int(f[i]), int(f[(i + 1) % 3])) for f in F for i in range(3))
    assert all(n == 1 for n in directed.values()), "a directed edge twice: not oriented"
    assert all((b, a) in directed for (a, b) in directed), "an edge with one face"
    for v in np.unique(F):
        # The link of v: the edges opposite v in its faces, walked as a cycle.
        nxt = {}
        for f in F[(F == v).any(axis=1)]:
            i = list(f).index(v)
            nxt[int(f[(i + 1) % 3])] = int(f[(i + 2) % 3])
        start = next(iter(nxt))
        seen, u = 1, nxt[start]
        while u != start:
            seen, u = seen + 1, nxt[u]
        assert seen == len(nxt), f"vertex {v} is pinched: {len(nxt)} faces, one fan of {seen}"


def damaged():
    """Two cubes sharing a vertex (cube A's corner 7 is cube B's corner 0),
    faces 2 and 5 of cube A reversed, face 0 repeated at the end, and one
    side of cube B given as a (slightly non-planar) quad (polygon 0: face m)."""
    VB = CUBE_V[1:] + 1.0  # cube B's corners 1..7; its corner 0 is A's vertex 7
    # Jittered, so that bit-identical rows mean something (no float32 trip).
    V = np.vstack([CUBE_V, VB]) + np.random.default_rng(3).normal(scale=1e-3, size=(15, 3))
    b = lambda i: 7 if i == 0 else 7 + i  # cube B's corner i as a row of V
    FA = [t for q in CUBE_QUADS for t in fan(q)]
    FB = [[b(i) for i in t] for q in CUBE_QUADS[1:] for t in fan(q)]
    F = FA + FB
    for t in (2, 5):
        F[t] = F[t][::-1]
    F.append(list(F[0]))
    polygons = [[b(i) for i in CUBE_QUADS[0]]]
    return V, np.array(F), polygons


def kinds(info):
    return {k: v for k, v in info.items() if isinstance(v, dict) and "count" in v}


def test_damaged_mesh_comes_back_valid_with_the_damage_named():
    V, F, polygons = damaged()
    m = len(F)
    rng = np.random.default_rng(7)
    attrs = {"temperature": rng.random((len(V), 1)), "normal": rng.normal(size=(len(V), 3))}
    V2, F2, info = delmesh.repair(V, F, polygons=polygons, attributes=attrs)

    assert V2.dtype == np.float64 and F2.dtype == np.int32
    assert_manifold_oriented(V2, F2)
    # The report names exactly what was done to it, nothing else.
    named = {k: v for k, v in kinds(info).items() if v["count"]}
    assert named == {
        "flipped_faces": {"count": 2, "faces": [2, 5]},
        "duplicate_faces": {"count": 1, "faces": [m - 1]},
        "triangulated": {"count": 1, "faces": [m]},
        "split_vertices": {"count": 1, "vertices": [7]},
    }
    for k, v in kinds(info).items():
        key = next(x for x in v if x != "count")
        assert key == ("edges" if k.endswith("edges") else
                       "vertices" if k in ("welded", "split_vertices", "removed_vertices")
                       else "faces")
        assert len(v[key]) == v["count"]
    assert info["changed"] is True
    assert info["components"] == 2 and info["closed_components"] == 2

    # Input vertices keep their rows bit for bit; the one copy comes after.
    assert np.array_equal(V2[: len(V)], V) and len(V2) == len(V) + 1
    vo, fo = info["vertex_origin"], info["face_origin"]
    assert vo.dtype == np.int64 and fo.dtype == np.int64
    assert np.array_equal(vo, np.r_[np.arange(len(V)), 7])
    assert np.array_equal(V2, V[vo])
    # Each output triangle is (part of) its input face; the duplicate is gone.
    assert len(fo) == len(F2) == 24
    faces = [list(f) for f in F] + polygons
    for t, f in zip(F2, fo):
        assert set(vo[t]) <= set(faces[f]) and len(set(vo[t])) == 3
    assert set(fo) == set(range(m + 1)) - {m - 1}
    # Outward: each cube's volume is +1.
    for c in (fo < 12, fo >= 12):
        assert signed_volume(V2, F2[c]) == pytest.approx(1.0, rel=0.02)
    # Attributes follow vertex_origin.
    out = info["attributes"]
    assert isinstance(out, delmesh.Attributes)
    for name, a in attrs.items():
        assert np.array_equal(out[name], a[vo])
    # What make_delaunay accepts (it refuses non-manifold and misoriented input).
    _, _, made = delmesh.make_delaunay(V2, F2)
    assert made["converged"]
    delmesh.check(V2, F2)


def test_report_matches_the_cli(cli, tmp_path):
    V, F, _ = damaged()  # the readers do not keep polygons yet: triangles only
    path = tmp_path / "damaged.off"
    lines = ["OFF", f"{len(V)} {len(F)} 0"]
    lines += [" ".join(repr(float(x)) for x in p) for p in V]
    lines += ["3 " + " ".join(str(int(i)) for i in f) for f in F]
    path.write_text("\n".join(lines) + "\n")
    r = cli("repair", path, tmp_path / "out.off", "--json", "--origins", "-q")
    expected = json.loads(r.stdout)["repair"]
    _, _, info = delmesh.repair(V, F)
    got = {k: v for k, v in info.items() if k != "attributes"}
    got["vertex_origin"] = got["vertex_origin"].tolist()
    got["face_origin"] = got["face_origin"].tolist()
    assert got == expected
    assert info["duplicate_faces"]["faces"] == [len(F) - 1]


def test_clean_mesh_is_unchanged():
    F = np.array([t for q in CUBE_QUADS for t in fan(q)], dtype=np.int32)
    V2, F2, info = delmesh.repair(CUBE_V, F)
    assert info["changed"] is False and info["attributes"] is None
    assert all(v["count"] == 0 for v in kinds(info).values())
    assert np.array_equal(V2, CUBE_V) and np.array_equal(F2, F)
    assert np.array_equal(info["face_origin"], np.arange(len(F)))


def test_weld_compact_and_small_components():
    # The cube with its vertex 3 also at row 8 (used by face 1), an unused
    # vertex (row 9) and a lone triangle far off (rows 10..12, face 12).
    F = [t for q in CUBE_QUADS for t in fan(q)]
    F[1] = [8 if i == 3 else i for i in F[1]]
    F.append([10, 11, 12])
    V = np.vstack([CUBE_V, CUBE_V[3], [[5.0, 5, 5]], [[9.0, 0, 0], [10, 0, 0], [9, 1, 0]]])
    t = np.arange(len(V), dtype=np.float64) + 0.5
    V2, F2, info = delmesh.repair(V, np.array(F), min_component_faces=2, compact=True,
                                  attributes={"t": t})
    assert info["welded"] == {"count": 1, "vertices": [[8, 3]]}
    assert info["dropped_component_faces"] == {"count": 1, "faces": [12]}
    assert info["removed_vertices"]["vertices"] == [8, 9, 10, 11, 12]
    assert np.array_equal(info["vertex_origin"], np.arange(8))
    assert np.array_equal(V2, CUBE_V)
    assert np.array_equal(info["attributes"]["t"][:, 0], t[:8])
    assert_manifold_oriented(V2, F2)
    assert info["components"] == 1 and info["closed_components"] == 1


def test_keep_orientation_of_a_closed_inward_mesh():
    F = np.array([t[::-1] for q in CUBE_QUADS for t in fan(q)])
    _, F2, info = delmesh.repair(CUBE_V, F, orient_outward=False)
    assert info["flipped_faces"]["count"] == 0 and np.array_equal(F2, F)
    _, F2, info = delmesh.repair(CUBE_V, F)
    assert info["flipped_faces"]["faces"] == list(range(12))
    assert signed_volume(CUBE_V, F2) == pytest.approx(1.0)


def test_a_three_vertex_polygon_is_a_triangle():
    F = np.array([t for q in CUBE_QUADS for t in fan(q)])
    V2, F2, info = delmesh.repair(CUBE_V, F[:-1], polygons=[F[-1]])
    assert info["changed"] is False and info["triangulated"]["count"] == 0
    assert np.array_equal(F2, F) and np.array_equal(info["face_origin"], np.arange(12))


def test_polygons_with_corner_attributes_refused():
    V, F, polygons = damaged()
    a = delmesh.Attributes()
    a.face_material = np.zeros(len(F), dtype=np.uint32)
    a.materials = ["m"]
    with pytest.raises(delmesh.InputError, match="polygons=None"):
        delmesh.repair(V, F, polygons=polygons, attributes=a)


@pytest.mark.parametrize("F, polygons, message", [
    ([[0, 1, 2], [0, 2, 9]], None, "vertex 9 of 8"),
    ([[0, 1, 2], [0, 2, -1]], None, "face 1 has the vertex index -1"),
    ([[0, 1, 2]], [[0, 1, 2, 8]], "face 1 .polygon 0. uses vertex 8 of 8"),
    ([[0, 1, 2]], [[0, 1, 3, 2], [0, -1, 2, 3]], "face 2 .polygon 1. uses vertex -1"),
    ([[0, 1, 2]], [[0, 1]], "face 1 .polygon 0. has 2 vertices"),
    ([[0, 1, 2]], [[0, 1.5, 2, 3]], "not a sequence of integers"),
    ([[0, 1, 2]], ["0123"], "not a sequence of integers"),
    ([[0, 1, 2]], 5, "polygons is not a sequence of faces: int"),
])
def test_bad_input_raises_input_error(F, polygons, message):
    with pytest.raises(delmesh.InputError, match=message):
        delmesh.repair(CUBE_V, np.array(F), polygons=polygons)


def test_bad_vertices_and_options():
    V = CUBE_V.copy()
    V[3, 1] = np.nan
    F = np.array([[0, 1, 2]])
    with pytest.raises(delmesh.InputError, match="vertex 3 .* non-finite"):
        delmesh.repair(V, F)
    with pytest.raises(delmesh.InputError, match="weld tolerance"):
        delmesh.repair(CUBE_V, F, weld_tolerance=float("inf"))
    with pytest.raises(ValueError):  # InputError is a ValueError
        delmesh.repair(CUBE_V, np.array([[0, 1]]))
    with pytest.raises(delmesh.InputError, match="attribute"):
        delmesh.repair(CUBE_V, F, attributes={"t": np.zeros(3)})


def test_docstring_example():
    runner = doctest.DocTestRunner()
    for t in doctest.DocTestFinder().find(delmesh.repair, "repair", globs={"delmesh": delmesh}):
        runner.run(t)
    assert runner.tries > 0 and runner.failures == 0


@pytest.mark.parametrize("case", ["repeated_vertex", "duplicate_face", "non_manifold_edge",
                                  "badly_oriented", "zero_area"])
def test_what_make_delaunay_refuses_repair_fixes(case):
    from test_errors import BAD_MESHES  # the meshes whose refusal says "repair fixes this"

    V, F = BAD_MESHES[case]
    with pytest.raises(delmesh.InputError):
        delmesh.make_delaunay(V, F)
    V2, F2, info = delmesh.repair(V, F)
    assert info["changed"] and len(F2) > 0
    assert np.array_equal(V2[: len(V)], V)
    delmesh.make_delaunay(V2, F2)  # raises if repair left it invalid


def test_bad_corpus_as_the_cli_repairs_it(cli, meshes, tmp_path):
    """Every file of meshes/bad/ both read: the same report, origins and
    mesh (bit for bit) as `delmesh repair`."""
    compared = 0
    for path in sorted((meshes / "bad").iterdir()):
        try:
            V, F = delmesh.read(path)
        except (delmesh.InputError, delmesh.IoError):
            continue  # a reader's refusal (polygons too, until the readers keep them)
        out = tmp_path / (path.stem + ".ply")
        r = cli("repair", path, out, "--json", "--origins", "-q", check=False)
        if r.returncode == 2:
            with pytest.raises(delmesh.InputError):
                delmesh.repair(V, F)
            continue
        assert r.returncode == 0, r.stderr
        expected = json.loads(r.stdout)["repair"]
        V2, F2, info = delmesh.repair(V, F)
        got = {k: v for k, v in info.items() if k != "attributes"}
        got["vertex_origin"] = got["vertex_origin"].tolist()
        got["face_origin"] = got["face_origin"].tolist()
        assert got == expected, path.name
        if len(F2):
            Vc, Fc = delmesh.read(out)
            assert np.array_equal(V2, Vc) and np.array_equal(F2, Fc), path.name
        compared += 1
    assert compared >= 8


def faces_of(path):
    """(V, faces) of a plain OBJ or OFF polygon file, faces in file order."""
    words = [line.split() for line in path.read_text().splitlines()]
    words = [w for w in words if w and not w[0].startswith("#")]
    if path.suffix == ".off":
        n, m = int(words[1][0]), int(words[1][1])
        V = np.array(words[2:2 + n], dtype=np.float64)
        return V, [[int(i) for i in w[1:1 + int(w[0])]] for w in words[2 + n:2 + n + m]]
    V = np.array([w[1:4] for w in words if w[0] == "v"], dtype=np.float64)
    return V, [[int(i.split("/")[0]) - 1 for i in w[1:]] for w in words if w[0] == "f"]


PENTAGONAL_PRISM = 2.5 * math.sin(0.4 * math.pi)  # a unit-circumradius pentagon, height 1


@pytest.mark.parametrize("name, volume", [("quad_mesh_cube.off", 1.0),
                                          ("mixed_tri_quad_pentagon.obj", PENTAGONAL_PRISM)])
def test_a_polygon_file_as_one_mixed_face_list(meshes, name, volume):
    V, faces = faces_of(meshes / "bad" / name)
    V2, F2, info = delmesh.repair(V, np.zeros((0, 3), dtype=int), polygons=faces)
    # With F empty, face k of the report is the file's face k.
    assert info["triangulated"]["faces"] == [k for k, f in enumerate(faces) if len(f) > 3]
    assert len(F2) == sum(len(f) - 2 for f in faces)
    assert info["components"] == 1 and info["closed_components"] == 1
    assert np.array_equal(V2, V)
    assert_manifold_oriented(V2, F2)
    assert signed_volume(V2, F2) == pytest.approx(volume)
    for t, f in zip(F2, info["face_origin"]):
        assert set(t) <= set(faces[f])


def test_corner_attributes_and_materials_follow_their_faces():
    V, F, a = delmesh.generate_textured("cube")
    F = F.copy()
    F[[0, 7]] = F[[0, 7]][:, ::-1]  # two faces reversed: repair turns them back
    corners = a.corner["texcoord"]["corners"].copy()
    corners[[0, 7]] = corners[[0, 7]][:, ::-1]  # their corners with them
    a.corner["texcoord"] = dict(a.corner["texcoord"], corners=corners)
    V2, F2, info = delmesh.repair(V, F, attributes=a)
    assert info["flipped_faces"]["faces"] == [0, 7]
    out = info["attributes"]
    c2, fo = out.corner["texcoord"]["corners"], info["face_origin"]
    assert np.array_equal(out.corner["texcoord"]["values"], a.corner["texcoord"]["values"])
    for t, f in enumerate(fo):
        # Each corner keeps its entry: the same vertex -> entry map as the input face.
        assert dict(zip(F2[t], c2[t])) == dict(zip(F[f], corners[f]))
    assert np.array_equal(out.face_material, a.face_material[fo])
    assert out.materials == a.materials
