"""read, write, generate, attributes and meshio."""

import numpy as np
import pytest

import delmesh


@pytest.mark.parametrize("ext", ["obj", "off", "ply"])
def test_write_read_round_trip_is_exact(tmp_path, ext):
    V, F = delmesh.generate("noisy-sphere")
    path = tmp_path / f"m.{ext}"
    delmesh.write(path, V, F)
    V2, F2 = delmesh.read(path)
    assert V2.tobytes() == V.tobytes() and np.array_equal(F2, F)


def test_read_matches_the_cli(meshes, cli, tmp_path):
    path = meshes / "horse.ply"
    if not path.exists():
        pytest.skip("horse.ply absent")
    out = tmp_path / "h.off"
    cli("convert", path, out)
    V, F = delmesh.read(path)
    Vc, Fc = delmesh.read(out)
    assert V.tobytes() == Vc.tobytes() and F.tobytes() == Fc.tobytes()


def test_generate_every_family_is_deterministic():
    assert "torus-knot" in delmesh.families and len(delmesh.families) == 8
    for family in delmesh.families:
        a, b = delmesh.generate(family, seed=5), delmesh.generate(family, seed=5)
        assert a[0].tobytes() == b[0].tobytes() and np.array_equal(a[1], b[1])
        assert a[1].max() < len(a[0])
    V, F = delmesh.generate("torus-knot", target_faces=10000)
    assert abs(len(F) - 10000) < 500


def test_arrays_own_their_memory():
    V, F = delmesh.generate("cylinder")
    V2, F2, info = delmesh.make_delaunay(V, F)
    del info
    assert V2.flags.c_contiguous and F2.flags.c_contiguous and V2.flags.writeable
    V2 += 1  # writable, and survives its creator
    assert np.all(np.isfinite(V2))


def test_meshio_round_trip(tmp_path):
    meshio = pytest.importorskip("meshio")
    V, F = delmesh.generate("hemisphere")
    q = np.linalg.norm(V, axis=1)
    m = delmesh.to_meshio(V, F, {"quality": q[:, None]})
    path = tmp_path / "m.vtk"
    meshio.write(path, m)
    V2, F2, attrs = delmesh.from_meshio(meshio.read(path))
    assert V2.tobytes() == V.tobytes() and np.array_equal(F2, F)
    assert np.array_equal(attrs["quality"], q[:, None])
    Vt, Ft, textured = delmesh.generate_textured("cube")
    with pytest.warns(UserWarning, match=r"dropped: corner attribute 'texcoord', face materials \(3 names\)"):
        mt = delmesh.to_meshio(Vt, Ft, textured)
    assert sorted(mt.point_data) == sorted(textured)  # the per-vertex ones stay
    # uint8 colours keep their type through meshio, so a run keeps 0..255.
    C = (np.arange(len(V) * 3) % 256).astype(np.uint8).reshape(-1, 3)
    Vc, Fc, ac = delmesh.from_meshio(meshio.Mesh(V, [("triangle", F)], point_data={"color": C}))
    assert ac["color"].dtype == np.uint8 and np.array_equal(ac["color"], C)
    V3, F3, info = delmesh.make_delaunay(Vc, Fc, attributes=ac)
    out = info["attributes"]["color"]
    assert np.array_equal(out[: len(V)], C) and out.max() > 1 and out.min() >= 0
    quad = meshio.Mesh(V, [("quad", np.array([[0, 1, 2, 3]]))])
    with pytest.raises(delmesh.InputError, match="quad"):
        delmesh.from_meshio(quad)


def test_attributes_round_trip(tmp_path):
    V, F = delmesh.generate("noisy-sphere")
    n = V / np.linalg.norm(V, axis=1)[:, None]
    col = np.round(255 * np.abs(n))
    path = tmp_path / "a.ply"
    delmesh.write(path, V, F, attributes={"normal": n, "color": col, "quality": V[:, 2]})
    V2, F2, a = delmesh.read(path, attributes=True)
    assert np.array_equal(a["normal"], n) and np.array_equal(a["quality"][:, 0], V[:, 2])
    assert np.array_equal(a["color"], col)
    assert a.info["normal"]["kind"] == "normal"


def test_attributes_carried_through_make():
    V, F = delmesh.generate("hemisphere")
    attrs = {"normal": V / np.linalg.norm(V, axis=1)[:, None], "height": V[:, 2]}
    V2, F2, info = delmesh.make_delaunay(V, F, preserve_geometry=True, attributes=attrs)
    out = info["attributes"]
    assert set(out) == {"normal", "height"}
    assert out["normal"].shape == (len(V2), 3)
    # Input vertices keep their values bit for bit; added ones interpolate a
    # linear function exactly (to rounding) where the surface is preserved.
    assert np.array_equal(out["normal"][: len(V)], attrs["normal"])
    assert np.array_equal(out["height"][: len(V), 0], V[:, 2])
    assert np.allclose(out["height"][:, 0], V2[:, 2], atol=1e-12)
    assert np.allclose(np.linalg.norm(out["normal"], axis=1), 1.0, atol=1e-12)


def test_plain_uint8_colours_keep_their_range():
    # A dict of uint8 colours (as trimesh holds them): added vertices get
    # colours in 0..255, not clamped to [0, 1].
    V, F = delmesh.generate("torus-knot")
    col = np.random.default_rng(3).integers(0, 256, (len(V), 3)).astype(np.uint8)
    V2, F2, info = delmesh.make_delaunay(V, F, attributes={"color": col})
    assert len(V2) > len(V)
    out = info["attributes"]
    assert out.info["color"]["type"] == "uint8"
    assert np.array_equal(out["color"][: len(V)], col)
    added = out["color"][len(V):]
    assert added.max() > 1 and np.array_equal(added, np.round(added))
    assert added.min() >= 0 and added.max() <= 255


@pytest.mark.parametrize("family", ["uv-sphere", "uv-torus", "cube"])
def test_textured_mesh_keeps_its_seams_and_round_trips(tmp_path, family):
    V, F, attrs = delmesh.generate_textured(family, seed=2)
    uv = attrs.corner["texcoord"]
    assert uv["corners"].shape == F.shape
    V2, F2, info = delmesh.make_delaunay(V, F, preserve_geometry=True, attributes=attrs)
    out = info["attributes"]
    uv2 = out.corner["texcoord"]
    assert uv2["corners"].shape == F2.shape
    # Every corner of the output at an input vertex has one of the UVs that
    # vertex had in the input: the seams are on the same sides.
    before = {}
    for f in range(len(F)):
        for c in range(3):
            before.setdefault(int(F[f, c]), set()).add(tuple(uv["values"][uv["corners"][f, c]]))
    for f in range(len(F2)):
        for c in range(3):
            v = int(F2[f, c])
            if v < len(V):
                assert tuple(uv2["values"][uv2["corners"][f, c]]) in before[v]
    # Normals and colours of input vertices bit for bit.
    for name in attrs:
        assert np.array_equal(out[name][: len(V)], attrs[name]), name
    path = tmp_path / "t.obj"
    delmesh.write(path, V2, F2, attributes=out)
    V3, F3, back = delmesh.read(path, attributes=True)
    assert V3.tobytes() == V2.tobytes() and np.array_equal(F3, F2)
    assert np.array_equal(back.corner["texcoord"]["values"][back.corner["texcoord"]["corners"]],
                          uv2["values"][uv2["corners"]])


@pytest.mark.parametrize("dtype", [">i4", ">u4", "<i4", "<u4", ">i8", ">u8", ">i2", ">u2"])
def test_faces_of_either_byte_order_give_the_same_results(dtype):
    # Big-endian PLY files read by plyfile or meshio give byte-swapped arrays;
    # 4-byte ones were read in place as native (a review: wrong rows, or a
    # misleading "out of range").
    V, F = delmesh.generate("torus-knot", target_faces=500)
    native = delmesh.voronoi_areas(V, F)
    swapped = F.astype(dtype)
    assert swapped.dtype.byteorder in "<>=|"
    np.testing.assert_array_equal(delmesh.voronoi_areas(V, swapped), native)
    V2, F2, _ = delmesh.make_delaunay(V, swapped)
    V3, F3, _ = delmesh.make_delaunay(V, F)
    np.testing.assert_array_equal(F2, F3)
    np.testing.assert_array_equal(V2, V3)


@pytest.mark.parametrize("bad", [np.nan, np.inf, -np.inf])
def test_write_refuses_non_finite_coordinates_and_writes_nothing(tmp_path, bad):
    V, F = delmesh.generate("tetrahedron")
    V = V.copy()
    V[2, 1] = bad
    for ext in ("obj", "off", "ply", "stl"):
        path = tmp_path / f"bad.{ext}"
        with pytest.raises(delmesh.InputError, match="not all finite"):
            delmesh.write(path, V, F)
        assert not path.exists()


def test_read_issues_the_readers_remarks_as_warnings(tmp_path):
    path = tmp_path / "grouped.obj"
    path.write_text("g part\nv 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n")
    with pytest.warns(delmesh.ReadWarning, match="group"):
        V, F = delmesh.read(path)
    assert F.shape == (1, 3)


def test_file_names_that_are_not_utf8_read_and_name_the_file_in_errors(tmp_path):
    """From a review of batch use: in a data set with Latin-1 file names
    (Linux allows any bytes), a file with a reader remark raised
    UnicodeDecodeError after reading it, and a malformed or missing one
    raised its error with an empty message. The bytes that are not UTF-8
    are shown as escapes."""
    import os

    folder = os.fsencode(tmp_path)
    grouped = os.path.join(folder, b"grouped\xe9.obj")
    with open(grouped, "wb") as f:
        f.write(b"g part\nv 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n")
    for path in (grouped, os.fsdecode(grouped)):
        with pytest.warns(delmesh.ReadWarning, match=r"grouped\\xe9\.obj.*group"):
            V, F = delmesh.read(path)
        assert F.shape == (1, 3)
    bad = os.path.join(folder, b"bad\xe9.obj")
    with open(bad, "wb") as f:
        f.write(b"v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3 3\n")
    with pytest.raises(delmesh.InputError, match=r"bad\\xe9\.obj.*4 vertices"):
        delmesh.read(bad)
    with pytest.raises(delmesh.IoError, match=r"missing\\xe9\.obj"):
        delmesh.read(os.path.join(folder, b"missing\xe9.obj"))
    out = os.path.join(folder, b"out\xe9.off")
    assert delmesh.write(out, V, F) == []
    assert os.path.exists(out)


def test_a_ply_whose_comment_and_property_names_are_not_utf8_reads_and_writes_them_back(tmp_path):
    """From a review of batch use: a PLY file with a Latin-1 comment (old
    European exports) or property name raised UnicodeDecodeError from read,
    with or without attributes, so that it could not be read at all. They
    come as surrogate escapes, as os.fsdecode makes file names, and a write
    gives back the same bytes."""
    path = tmp_path / "latin1.ply"
    path.write_bytes(b"ply\nformat ascii 1.0\ncomment cr\xe9\xe9 par\nelement vertex 3\n"
                     b"property float x\nproperty float y\nproperty float z\n"
                     b"property float qualit\xe9\nelement face 1\n"
                     b"property list uchar int vertex_indices\nend_header\n"
                     b"0 0 0 1\n1 0 0 2\n0 1 0 3\n3 0 1 2\n")
    V, F = delmesh.read(path)
    assert F.shape == (1, 3)
    V, F, attrs = delmesh.read(path, attributes=True)
    name = b"qualit\xe9".decode("utf-8", "surrogateescape")
    comment = b"comment cr\xe9\xe9 par".decode("utf-8", "surrogateescape")
    assert list(attrs) == [name]
    assert attrs.comments == [comment]
    np.testing.assert_array_equal(attrs[name].ravel(), [1, 2, 3])
    out = tmp_path / "out.ply"
    delmesh.write(out, V, F, attributes=attrs, ply_ascii=True)
    written = out.read_bytes()
    assert b"\ncomment cr\xe9\xe9 par\n" in written
    assert b"\nproperty float qualit\xe9\n" in written
    V2, F2, again = delmesh.read(out, attributes=True)
    assert list(again) == [name]
    np.testing.assert_array_equal(again[name], attrs[name])


def test_a_lone_surrogate_in_a_name_or_comment_is_an_input_error(tmp_path):
    """From the day's review: a lone surrogate (not an escaped byte) in an
    attribute name or a comment raised UnicodeEncodeError, not delmesh's
    InputError, and nothing may be written."""
    V, F = delmesh.generate("tetrahedron")
    out = tmp_path / "out.ply"
    with pytest.raises(delmesh.InputError, match="lone surrogate"):
        delmesh.write(out, V, F, attributes={"q\ud800": np.ones(len(V))})
    assert not out.exists()
    path = tmp_path / "t.ply"
    delmesh.write(path, V, F)
    V2, F2, attrs = delmesh.read(path, attributes=True)
    attrs.comments = ["bad \udfff"]
    with pytest.raises(delmesh.InputError, match="lone surrogate"):
        delmesh.write(out, V2, F2, attributes=attrs, ply_ascii=True)
    assert not out.exists()


def test_64_bit_integer_attributes_float64_cannot_hold_are_refused_not_rounded():
    V, F = delmesh.generate("tetrahedron")
    ids = np.array([2**53 + 1, 2**60, 3, 4], dtype=np.int64)
    with pytest.raises(delmesh.InputError, match="2\\^53\\+1|9007199254740993"):
        delmesh.make_delaunay(V, F, attributes={"id": ids})
    with pytest.raises(delmesh.InputError, match="no exact float64"):
        delmesh.make_delaunay(V, F, attributes={"id": ids.astype(np.uint64)})
    # Those float64 holds exactly pass, 2^60 among them.
    small = np.array([2**53, -(2**53), 2**60, 4], dtype=np.int64)
    V2, F2, info = delmesh.make_delaunay(V, F, attributes={"id": small})
    np.testing.assert_array_equal(info["attributes"]["id"][:4, 0], small.astype(np.float64))


def test_ply_comments_survive_read_and_write(tmp_path):
    V, F = delmesh.generate("tetrahedron")
    src = tmp_path / "c.ply"
    delmesh.write(src, V, F, ply_ascii=True)
    text = src.read_text().replace("end_header", "comment TextureFile skin.png\nend_header", 1)
    src.write_text(text)
    V1, F1, attrs = delmesh.read(src, attributes=True)
    assert "comment TextureFile skin.png" in attrs.comments
    out = tmp_path / "d.ply"
    delmesh.write(out, V1, F1, attributes=attrs)
    _, _, again = delmesh.read(out, attributes=True)
    assert again.comments.count("comment TextureFile skin.png") == 1


def test_from_meshio_names_the_data_it_drops():
    meshio = pytest.importorskip("meshio")
    V, F = delmesh.generate("tetrahedron")
    m = meshio.Mesh(V, [("triangle", F)], cell_data={"id": [np.arange(len(F))]})
    with pytest.warns(UserWarning, match="dropped: cell_data 'id'"):
        delmesh.from_meshio(m)
