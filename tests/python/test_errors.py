"""Every bad input raises delmesh.InputError (a ValueError) with the CLI's
message, and the interpreter survives."""

import numpy as np
import pytest

import delmesh

V_OK = np.array([[-1.0, 0, 0], [1, 0, 0], [0, 0.5, 0], [0, -0.5, 0]])
F_OK = np.array([[0, 1, 2], [1, 0, 3]], dtype=np.int32)


def write_off(path, V, F):
    lines = ["OFF", f"{len(V)} {len(F)} 0"]
    lines += [" ".join(repr(float(x)) for x in p) for p in V]
    lines += ["3 " + " ".join(str(int(i)) for i in f) for f in F]
    path.write_text("\n".join(lines) + "\n")


def cli_message(cli, tmp_path, V, F, command="check"):
    """What `delmesh check` says of the mesh in an OFF file, without the
    file name the CLI puts first."""
    path = tmp_path / "bad.off"
    write_off(path, V, F)
    r = cli(command, path, check=False)
    assert r.returncode == 2, r.stderr
    line = r.stderr.strip().splitlines()[-1]
    prefix = f"delmesh: error: {path}: "
    assert line.startswith(prefix), line
    msg = line[len(prefix):]
    # Every mesh here is one repair fixes; the CLI says so, naming a command
    # (arrays go through delmesh.repair instead).
    hint = "; `delmesh repair` fixes this"
    assert msg.endswith(hint), msg
    msg = msg[: -len(hint)]
    return msg.replace(" (faces and vertices counting from 0, in file order)", "")


BAD_MESHES = {
    "nan": (np.array([[-1.0, 0, 0], [1, 0, 0], [0, np.nan, 0], [0, -0.5, 0]]), F_OK),
    "inf": (np.array([[-1.0, 0, 0], [1, 0, 0], [0, 0.5, 0], [0, -np.inf, 0]]), F_OK),
    "out_of_range": (V_OK, np.array([[0, 1, 2], [1, 0, 7]])),
    "repeated_vertex": (V_OK, np.array([[0, 1, 2], [1, 1, 3]])),
    "duplicate_face": (V_OK, np.array([[0, 1, 2], [0, 1, 2]])),
    "non_manifold_edge": (np.vstack([V_OK, [[0, 0, 1.0]]]), np.array([[0, 1, 2], [1, 0, 3], [0, 1, 4]])),
    "badly_oriented": (V_OK, np.array([[0, 1, 2], [0, 1, 3]])),
    "zero_area": (np.array([[0.0, 0, 0], [1, 0, 0], [2, 0, 0], [0, 1, 0]]), np.array([[0, 1, 2], [0, 3, 1]])),
}


# The CLI's readers stop these at the file line; arrays have none, so they
# get the library's message, which names the same vertex or face.
READER_CAUGHT = {
    "nan": "vertex 2 (counting from 0) has a non-finite coordinate",
    "inf": "vertex 3 (counting from 0) has a non-finite coordinate",
    "out_of_range": "face 1 (1, 0, 7): vertex index 7 out of range (the mesh has 4 vertices)",
}
FUNCTIONS = ["make_delaunay", "check", "intrinsic_delaunay", "cotan_laplacian", "mass_matrix",
             "voronoi_areas"]


@pytest.mark.parametrize("case", sorted(set(BAD_MESHES) - set(READER_CAUGHT)))
@pytest.mark.parametrize("fn", FUNCTIONS)
def test_bad_mesh_raises_the_cli_message(cli, tmp_path, case, fn):
    V, F = BAD_MESHES[case]
    with pytest.raises(delmesh.InputError) as e:
        getattr(delmesh, fn)(V, F)
    assert isinstance(e.value, ValueError)
    assert str(e.value) == cli_message(cli, tmp_path, V, F)


@pytest.mark.parametrize("case", sorted(READER_CAUGHT))
@pytest.mark.parametrize("fn", FUNCTIONS)
def test_bad_values_raise_the_library_message(case, fn):
    V, F = BAD_MESHES[case]
    with pytest.raises(delmesh.InputError) as e:
        getattr(delmesh, fn)(V, F)
    assert str(e.value) == READER_CAUGHT[case]


@pytest.mark.parametrize("V,F,match", [
    (V_OK[:, :2], F_OK, r"V has shape \(4, 2\); expected \(n, 3\)"),
    (V_OK.ravel(), F_OK, r"V has shape \(12,\); expected \(n, 3\)"),
    (V_OK, F_OK[:, :2], r"F has shape \(2, 2\); expected \(m, 3\)"),
    (V_OK.astype(str), F_OK, "V has dtype <U"),
    (V_OK.astype(complex), F_OK, "V has dtype complex128"),
    (V_OK, F_OK.astype(float), "F has dtype float64; expected an integer type"),
    (V_OK, np.array([[0, 1, 2], [1, 0, -1]], dtype=np.int32), "negative vertex index -1"),
    (V_OK, np.array([[0, 1, 2], [1, 0, -1]], dtype=np.int64), "vertex index -1, out of range"),
    (V_OK, np.array([[0, 1, 2], [1, 0, 2**40]]), "out of range"),
    (V_OK, np.zeros((0, 3), dtype=np.int32), "the mesh has no faces"),
    (object(), F_OK, "V"),
    # Ragged rows: numpy makes no array of them (this F crashed the interpreter).
    ([[-1.0, 0, 0], [1, 0]], F_OK, "V is not an array"),
    (V_OK, [[0, 1, 2], [1, 0]], "F is not an array"),
])
def test_bad_arrays(V, F, match):
    with pytest.raises(delmesh.InputError, match=match):
        delmesh.make_delaunay(V, F)


@pytest.mark.parametrize("kw,match", [
    ({"boundary": "cut"}, "boundary 'cut'"),
    ({"threads": -1}, "threads -1 is negative"),
    ({"tolerance": 0.1}, "a tolerance applies only with preserve_geometry"),
    ({"feature_threshold": float("nan")}, "NaN"),
    ({"feature_threshold": 0.5, "preserve_geometry": True}, "exclude each other"),
    ({"split_rule": "x"}, "split_rule 'x'"),
    # Out of range or of the wrong kind: one line naming the option (the
    # extension's signature and the arrays were ~1 100 characters).
    ({"max_operations": -1}, "max_operations must be an integer"),
    ({"max_passes": -1}, "max_passes must be an integer"),
    ({"max_vertices": 1.5}, "max_vertices must be an integer"),
    ({"threads": 2**31}, "threads must be an integer"),
    ({"boundary": None}, "boundary must be a string"),
    ({"split_rule": 3}, "split_rule must be a string"),
])
def test_bad_options(kw, match):
    with pytest.raises(delmesh.InputError, match=match):
        delmesh.make_delaunay(V_OK, F_OK, **kw)


def test_io_errors(tmp_path):
    with pytest.raises(delmesh.IoError):
        delmesh.read(tmp_path / "missing.obj")
    bad = tmp_path / "bad.obj"
    bad.write_text("v 0 0 0\nv 1 0 0\nf 1 2 3\n")
    with pytest.raises(delmesh.InputError, match="bad.obj"):
        delmesh.read(bad)
    with pytest.raises(delmesh.InputError, match="unknown mesh format"):
        delmesh.write(tmp_path / "x.xyz", V_OK, F_OK)
    with pytest.raises(delmesh.InputError):
        delmesh.generate("no-such-family")
    for family in ("uv-sphere", "uv-torus", "cube"):
        with pytest.raises(delmesh.InputError, match="generate_textured"):
            delmesh.generate(family)
        delmesh.generate_textured(family)


@pytest.mark.parametrize("value", [np.nan, np.inf, -np.inf])
def test_non_finite_attribute_values(tmp_path, value):
    """The readers refuse a non-finite attribute value; so must the arrays, or
    make_delaunay would carry it and write would make a file that cannot be
    read back."""
    q = np.ones((len(V_OK), 1))
    q[2, 0] = value
    with pytest.raises(delmesh.InputError, match="attribute q: row 2"):
        delmesh.make_delaunay(V_OK, F_OK, attributes={"q": q})
    path = tmp_path / "q.ply"
    with pytest.raises(delmesh.InputError, match="attribute q: row 2"):
        delmesh.write(path, V_OK, F_OK, attributes={"q": q})
    assert not path.exists()


@pytest.mark.parametrize("call,match", [
    (lambda: delmesh.repair(V_OK, F_OK, min_component_faces=-1), "min_component_faces"),
    (lambda: delmesh.distance(V_OK, F_OK, V_OK, F_OK, samples=-5), "samples"),
    (lambda: delmesh.distance(V_OK, F_OK, V_OK, F_OK, seed=-1), "seed"),
    (lambda: delmesh.intrinsic_delaunay(V_OK, F_OK, max_flips=None), "max_flips"),
    (lambda: delmesh.check(V_OK, F_OK, boundary=None), "boundary must be a string"),
])
def test_bad_integer_and_string_options_everywhere(call, match):
    with pytest.raises(delmesh.InputError, match=match) as e:
        call()
    assert len(str(e.value)) < 200



def _with(vertex=None, **fields):
    """An Attributes with `fields` set (info, corner, materials, ...)."""
    a = delmesh.Attributes(vertex or {})
    for k, v in fields.items():
        setattr(a, k, v)
    return a


_UV = {"kind": "texcoord", "channels": ["u", "v"], "type": "float64"}
_ZEROS = np.zeros(len(V_OK))
_CORNERS = np.zeros(F_OK.shape, dtype=np.int32)

# Malformed attributes, each with what the message must say: the attribute
# (or field) and what is wrong with it, not numpy's or a KeyError's words.
BAD_ATTRIBUTES = {
    "not_a_mapping": ([_ZEROS], r"^attributes must be a dict .*not list"),
    "name_not_a_string": ({3: _ZEROS}, r"^attribute names must be strings, not int"),
    "strings": ({"q": np.array(["a", "b", "c", "d"])}, r"^attribute q: dtype <U1; expected real numbers"),
    "complex": ({"q": _ZEROS.astype(complex)}, r"^attribute q: dtype complex128; expected real numbers"),
    "object": ({"q": object()}, r"^attribute q: dtype object; expected real numbers"),
    "none": ({"q": None}, r"^attribute q: dtype object; expected real numbers"),
    "ragged": ({"q": [[1, 2], [3], [4, 5], [6, 7]]}, r"^attribute q: not an array: a list"),
    "three_dimensional": ({"q": np.zeros((4, 2, 2))}, r"^attribute q: shape \(4, 2, 2\); expected \(n, k\)"),
    "info_not_a_mapping": (_with({"q": _ZEROS}, info=[1]), r"^attributes\.info must be a dict .*not list"),
    "info_entry_not_a_mapping": (_with({"q": _ZEROS}, info={"q": 5}),
                                 r"^attribute q: info must be a dict .*not int"),
    "info_without_kind": (_with({"q": _ZEROS}, info={"q": {"channels": ["q"], "type": "float64"}}),
                          r"^attribute q: info has no 'kind' key"),
    "info_without_channels": (_with({"q": _ZEROS}, info={"q": {"kind": "generic", "type": "float64"}}),
                              r"^attribute q: info has no 'channels' key"),
    "info_channels_a_string": (_with({"q": _ZEROS}, info={"q": {"kind": "generic", "channels": "q",
                                                                "type": "float64"}}),
                               r"^attribute q: info 'channels' must be a list of strings, not str"),
    "info_channels_count": (_with({"q": np.zeros((4, 2))}, info={"q": {"kind": "generic", "channels": ["a"],
                                                                        "type": "float64"}}),
                            r"^attribute q: 2 columns but 1 channel name in info"),
    "info_kind_unknown": (_with({"q": _ZEROS}, info={"q": {"kind": "nope", "channels": ["q"], "type": "float64"}}),
                          r"^attribute q: kind 'nope'; expected generic, normal, color or texcoord"),
    "info_type_unknown": (_with({"q": _ZEROS}, info={"q": {"kind": "generic", "channels": ["q"], "type": "float16"}}),
                          r"^attribute q: type 'float16'; expected int8, uint8, .* or float64"),
    "corner_not_a_mapping": (_with(corner=[1]), r"^attributes\.corner must be a dict .*not list"),
    "corner_entry_not_a_mapping": (_with(corner={"uv": np.zeros((3, 2))}),
                                   r"^corner attribute uv must be a dict .*not ndarray"),
    "corner_without_values": (_with(corner={"uv": dict(_UV, corners=_CORNERS)}),
                              r"^corner attribute uv has no 'values' key"),
    "corner_without_corners": (_with(corner={"uv": dict(_UV, values=np.zeros((3, 2)))}),
                               r"^corner attribute uv has no 'corners' key"),
    "corner_without_kind": (_with(corner={"uv": {"values": np.zeros((3, 2)), "corners": _CORNERS}}),
                            r"^corner attribute uv has no 'kind' key"),
    "corner_values_strings": (_with(corner={"uv": dict(_UV, values=np.full((3, 2), "a"), corners=_CORNERS)}),
                              r"^corner attribute uv values: dtype <U1; expected real numbers"),
    "corner_corners_ragged": (_with(corner={"uv": dict(_UV, values=np.zeros((3, 2)), corners=[[0, 0, 0], [0]])}),
                              r"^corner attribute uv corners: not an array: a list"),
    "corner_values_width": (_with(corner={"uv": dict(_UV, values=np.zeros((3, 3)), corners=_CORNERS)}),
                            r"^corner attribute uv: shape \(3, 3\); expected \(3, 2\)"),
    "corner_kind_unknown": (_with(corner={"uv": dict(_UV, kind="uv", values=np.zeros((3, 2)), corners=_CORNERS)}),
                            r"^corner attribute uv: kind 'uv'; expected generic, normal, color or texcoord"),
    "face_material_strings": (_with(face_material=np.array(["a", "b"]), materials=["a"]),
                              r"^face_material: dtype <U1; expected integers"),
    "face_material_floats": (_with(face_material=np.array([0.0, 0.5]), materials=["a"]),
                             r"^face_material: dtype float64; expected integers"),
    "face_material_2d": (_with(face_material=np.zeros((2, 2), dtype=np.uint32), materials=["a"]),
                         r"^face_material: shape \(2, 2\); expected \(m,\)"),
    "face_material_negative": (_with(face_material=np.array([0, -2]), materials=["a"]),
                               r"^face_material: -2 at face 1; expected a material index, or -1 for none"),
    "materials_a_string": (_with(face_material=np.zeros(2, dtype=np.uint32), materials="abc"),
                           r"^materials must be a list of strings, not str"),
    "materials_not_strings": (_with(face_material=np.zeros(2, dtype=np.uint32), materials=[3]),
                              r"^materials must be a list of strings, not a list holding int"),
    "material_libraries_not_a_list": (_with(material_libraries=5),
                                      r"^material_libraries must be a list of strings, not int"),
    "comments_not_strings": (_with(comments=[1]), r"^comments must be a list of strings, not a list holding int"),
}


@pytest.mark.parametrize("case", sorted(BAD_ATTRIBUTES))
@pytest.mark.parametrize("fn", ["make_delaunay", "repair", "write"])
def test_malformed_attributes_raise_one_input_error_line(tmp_path, case, fn):
    attributes, match = BAD_ATTRIBUTES[case]
    calls = {
        "make_delaunay": lambda: delmesh.make_delaunay(V_OK, F_OK, attributes=attributes),
        "repair": lambda: delmesh.repair(V_OK, F_OK, attributes=attributes),
        "write": lambda: delmesh.write(tmp_path / "a.ply", V_OK, F_OK, attributes=attributes),
    }
    with pytest.raises(delmesh.InputError, match=match) as e:
        calls[fn]()
    message = str(e.value)
    assert "\n" not in message and len(message) < 200, message
    assert not (tmp_path / "a.ply").exists()


def test_face_material_minus_one_is_a_face_without_material(tmp_path):
    # The other negative indices are refused above; -1 is the uint32 "none".
    a = _with(face_material=np.array([-1, 0]), materials=["a"])
    _, F2, info = delmesh.repair(V_OK, F_OK, attributes=a)
    out = info["attributes"].face_material
    assert len(out) == len(F2) == 2
    assert np.array_equal(out, np.where(info["face_origin"] == 0, 2**32 - 1, 0))
