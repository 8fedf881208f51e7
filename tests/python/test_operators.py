"""The operators on numpy arrays: Laplacian signs on Delaunay output, the
heat method on input and output, mass, Voronoi areas, distance."""

import json

import numpy as np
import pytest
import scipy.sparse

import delmesh
from conftest import interrupted_run
import pathlib
import sys

sys.path.insert(0, str(pathlib.Path(__file__).resolve().parents[2] / "python" / "examples"))
from heat_geodesics import heat_geodesic  # noqa: E402


def off_diagonal(L):
    C = L.tocoo()
    keep = C.row != C.col
    return C.row[keep], C.col[keep], C.data[keep]


def test_laplacian_of_the_output_has_no_negative_weight():
    for family in delmesh.families:
        V, F = delmesh.generate(family)
        V2, F2, _ = delmesh.make_delaunay(V, F)
        L = delmesh.cotan_laplacian(V2, F2)
        assert isinstance(L, scipy.sparse.csr_matrix) and L.shape == (len(V2), len(V2))
        _, _, w = off_diagonal(L)
        assert np.all(w <= 0), family  # weight = -L_ij >= 0, signs decided exactly
        assert abs(L - L.T).max() == 0
        assert np.abs(np.asarray(L.sum(axis=1))).max() <= 1e-12 * abs(L).max()
        # The input had negative weights (positive entries), the same count
        # the exact check finds NLD edges (boundary edges: obtuse angles).
        _, _, w_in = off_diagonal(delmesh.cotan_laplacian(V, F))
        c = delmesh.check(V, F)
        assert np.count_nonzero(w_in > 0) // 2 == c["nld_interior_edges"] + c["obtuse_boundary_edges"]


def test_output_laplacian_corpus(meshes):
    for name in ["spot.obj", "3holes.off", "knot_vcg_simplified.ply", "fandisk.off"]:
        if not (meshes / name).exists():
            continue
        V, F = delmesh.read(meshes / name)
        V2, F2, info = delmesh.make_delaunay(V, F, preserve_geometry=True)
        assert info["converged"]
        _, _, w = off_diagonal(delmesh.cotan_laplacian(V2, F2))
        assert np.all(w <= 0), name


def test_intrinsic_laplacian_has_no_negative_weight():
    V, F = delmesh.generate("noisy-sphere")
    _, _, w = off_diagonal(delmesh.cotan_laplacian(V, F, intrinsic=True))
    assert np.all(w <= 0)
    _, _, w_ext = off_diagonal(delmesh.cotan_laplacian(V, F))
    assert np.any(w_ext > 0)


def test_mass_and_voronoi_areas_sum_to_the_area():
    V, F = delmesh.generate("bumpy-torus")
    V2, F2, info = delmesh.make_delaunay(V, F)
    M = delmesh.mass_matrix(V2, F2)
    assert M.shape == (len(V2), len(V2)) and M.nnz == len(V2)
    assert M.diagonal().sum() == pytest.approx(info["area"]["after"], rel=1e-12)
    A = delmesh.voronoi_areas(V2, F2)
    assert np.all(A > 0)
    assert A.sum() == pytest.approx(info["area"]["after"], rel=1e-9)


def test_voronoi_areas_are_the_full_diagrams_to_the_bit(cli, request, tmp_path):
    # voronoi_areas makes no walk (VoronoiOptions::areas_only); `delmesh
    # voronoi --areas` builds the whole diagram. Same file, same areas: JSON
    # holds shortest round-trip doubles, so equality is bit for bit. Inputs
    # and Delaunay outputs, corpus meshes, and one scaled by 2^300 (the
    # diagram is then built on scaled positions).
    paths = []
    for family in ("torus-knot", "thin-slab", "planar-random", "hemisphere"):
        V, F = delmesh.generate(family)
        V2, F2, _ = delmesh.make_delaunay(V, F)
        for name, (W, G) in ((family, (V, F)), (family + "-delaunay", (V2, F2))):
            paths.append(tmp_path / f"{name}.ply")
            delmesh.write(paths[-1], W, G)
    V, F = delmesh.generate("bumpy-torus")
    paths.append(tmp_path / "huge.ply")
    delmesh.write(paths[-1], np.ldexp(np.asarray(V), 300), F)
    try:
        meshes = request.getfixturevalue("meshes")
    except pytest.skip.Exception:  # the generated meshes alone, then
        meshes = None
    for name in ("bob_small.ply", "decimated-knight.off", "spot.obj", "camelhead.off"):
        if meshes is not None and (meshes / name).exists():
            paths.append(meshes / name)
    for path in paths:
        V, F = delmesh.read(path)[:2]
        A = delmesh.voronoi_areas(V, F)
        areas = tmp_path / "areas.json"
        cli("voronoi", path, "-o", "/dev/null", "--areas", areas, "--force")
        full = np.array(json.loads(areas.read_text()), dtype=np.float64)
        assert A.dtype == np.float64 and A.shape == full.shape, path
        assert np.array_equal(A.view(np.uint64), full.view(np.uint64)), path


def test_flat_faces_and_extreme_scales_from_positions():
    # Caps 1e-9 high: the faces vanished (no entry, no mass) when the
    # Laplacian worked from rounded lengths; the NLD side is check's.
    h = 1e-9
    V = np.array([[0, 0, 0], [1, 0, 0], [0.5, h, 0], [0.5, -h, 0]], dtype=float)
    F = np.array([[0, 1, 2], [1, 0, 3]])
    L = delmesh.cotan_laplacian(V, F)
    assert L.nnz == 14
    assert -L[0, 1] == pytest.approx((h * h - 0.25) / h, rel=1e-15)
    _, _, w = off_diagonal(L)
    assert np.count_nonzero(w > 0) // 2 == delmesh.check(V, F)["nld_interior_edges"] == 1
    assert delmesh.mass_matrix(V, F).diagonal().sum() == pytest.approx(h, rel=1e-15)
    # A Delaunay strip 1e-8 wide: weights h/2 along it (were -0), mass its area.
    n, h = 5, 1e-8
    V = np.array([[i, 0, 0] for i in range(n)] + [[i, h, 0] for i in range(n)], dtype=float)
    F = np.array([f for i in range(n - 1) for f in ([i, i + 1, n + i + 1], [i, n + i + 1, n + i])])
    L = delmesh.cotan_laplacian(V, F)
    assert -L[0, 1] == pytest.approx(h / 2, rel=1e-15)
    assert delmesh.mass_matrix(V, F).diagonal().sum() == pytest.approx((n - 1) * h, rel=1e-15)
    # Areas beyond the double range are refused, not returned as inf or 0.
    F = np.array([[0, 2, 1], [0, 1, 3], [0, 3, 2], [1, 2, 3]])
    for s in (1e155, 1e-165):
        V = s * np.array([[0, 0, 0], [1, 0, 0], [0, 1, 0], [0, 0, 1]], dtype=float)
        with pytest.raises(delmesh.InputError, match="beyond the double range"):
            delmesh.mass_matrix(V, F)
        with pytest.raises(delmesh.InputError, match="beyond the double range"):
            delmesh.voronoi_areas(V, F)
        assert delmesh.cotan_laplacian(V, F).nnz == 16


def test_heat_method_on_a_plane_recovers_euclidean_distance():
    """Planar mesh: the geodesic distance is the Euclidean one. The Delaunay
    output's heat-method distance is close to it; the sliver-ridden input's
    is worse."""
    V, F = delmesh.generate("planar-random", resolution=400, seed=3)
    source = int(np.argmin(np.linalg.norm(V[:, :2] - 0.5, axis=1)))
    V2, F2, info = delmesh.make_delaunay(V, F)
    assert np.array_equal(V2[: len(V)], V)

    def error(V, F):
        d = heat_geodesic(V, F, delmesh.cotan_laplacian(V, F), delmesh.mass_matrix(V, F), source)
        exact = np.linalg.norm(V - V[source], axis=1)
        return np.abs(d - exact)[: len(V)].max()

    e_in, e_out = error(V, F), error(V2, F2)
    assert e_out < 0.05
    assert e_out < e_in


def test_heat_method_intrinsic_equals_extrinsic_on_a_delaunay_mesh():
    V, F = delmesh.generate("hemisphere")
    V2, F2, _ = delmesh.make_delaunay(V, F)
    Le, Li = delmesh.cotan_laplacian(V2, F2), delmesh.cotan_laplacian(V2, F2, intrinsic=True)
    # A Delaunay mesh is its own intrinsic Delaunay triangulation.
    assert abs(Le - Li).max() <= 1e-12 * abs(Le).max()


def test_distance_of_a_mesh_to_its_delaunay_version():
    V, F = delmesh.generate("torus-knot")
    d0 = delmesh.distance(V, F, V, F, samples=2000)
    assert d0["hausdorff"] <= 1e-12 * d0["bbox_diagonal"]
    V2, F2, _ = delmesh.make_delaunay(V, F, preserve_geometry=True)
    d = delmesh.distance(V, F, V2, F2, samples=2000)
    assert d["hausdorff_pct"] < 1e-9  # the surface is preserved
    V3, F3, _ = delmesh.make_delaunay(V, F)
    assert delmesh.distance(V, F, V3, F3, samples=2000)["hausdorff"] > 0


def test_distance_from_a_point_has_no_percentages():
    P = np.zeros((3, 3))
    L = np.array([[0.0, 0, 0], [1, 0, 0], [2, 0, 0]])
    F = np.array([[0, 1, 2]])
    d = delmesh.distance(P, F, L, F)
    assert d["hausdorff"] == 2.0 and d["bbox_diagonal"] == 0.0
    assert d["hausdorff_pct"] is None and d["mean_pct"] is None and d["rms_pct"] is None
    assert delmesh.distance(L, F, P, F)["hausdorff_pct"] == 100.0


def test_ctrl_c_stops_distance_between_rounds_of_samples():
    V, F = delmesh.generate("noisy-sphere", target_faces=20000)
    elapsed, full = interrupted_run(lambda: delmesh.distance(V, F, V, F, samples=3000000))
    assert elapsed < 0.25 * full + 0.5 + 0.2 * full
    assert elapsed < full
    with pytest.raises(delmesh.InputError, match=r"samples must be an integer in \[0, 1000000000\]"):
        delmesh.distance(V, F, V, F, samples=10**9 + 1)
