"""delmesh: Delaunay meshes from manifold triangle meshes, on numpy arrays.

Dyer, Zhang and Moeller, "On Voronoi-Delaunay duality and Delaunay meshes"
(SPM 2007): every edge of the output is locally Delaunay, so the cotan
Laplacian built on it has no negative weight.

Meshes are two arrays, as libigl, potpourri3d, gpytoolbox, trimesh and
meshio use them: ``V`` (n x 3 float64 positions) and ``F`` (m x 3 integer
vertex indices, counting from 0, counter-clockwise seen from outside).
C-contiguous float64 ``V`` and int32 ``F`` are read in place; other real
dtypes are converted once. Every function releases the GIL while it works.
Bad input raises :class:`InputError` (a ``ValueError``) with the message of
the ``delmesh`` command line. See docs/python.md.

    >>> import delmesh
    >>> V, F = delmesh.generate("torus-knot")
    >>> V2, F2, info = delmesh.make_delaunay(V, F)
    >>> info["converged"], delmesh.check(V2, F2)["is_delaunay"]
    (True, True)
"""

from __future__ import annotations

import os as _os
import warnings as _warnings

import numpy as _np

from . import _delmesh
from ._delmesh import Error, InputError, IoError

__version__ = _delmesh.version
for _e in (Error, InputError, IoError):
    _e.__module__ = "delmesh"


class ReadWarning(UserWarning):
    """What a reader says of a file without refusing it (``delmesh`` prints
    the same): data it does not keep (PLY properties, OBJ groups, STL
    attribute bytes), STL corners welded, unused vertices. Silence it with
    ``warnings.simplefilter("ignore", delmesh.ReadWarning)``."""


__all__ = [
    "Attributes", "Error", "InputError", "IoError", "ReadWarning", "check", "cotan_laplacian", "distance",
    "families", "from_meshio", "generate", "generate_textured", "intrinsic_delaunay", "make_delaunay", "mass_matrix",
    "read", "repair", "to_meshio", "voronoi_areas", "write",
]

#: The generator families, as ``delmesh generate`` spells them.
families = tuple(_delmesh.families)

_CHANNELS = {
    "normal": ["nx", "ny", "nz"],
    "color": ["red", "green", "blue", "alpha"],
    "texcoord": ["u", "v", "w"],
}


class Attributes(dict):
    """Per-vertex attributes: a dict ``{name: (n, k) float64 array}``.

    ``read(..., attributes=True)`` returns one and ``make_delaunay`` returns
    the output's in ``info["attributes"]``; any plain dict of arrays works
    as input. The names ``"normal"`` (3 channels, renormalised after
    interpolation), ``"color"`` (3 or 4, clamped to their range) and
    ``"texcoord"`` (2 or 3) have their meaning; any other name is a generic
    float channel. Beyond the dict:

    ``info``      {name: {"kind", "channels", "type"}}: how each is stored
                  in a file (PLY property names, scalar type).
    ``corner``    {name: {"values": (j, k), "corners": (m, 3), "kind",
                  "channels", "type"}}: per-corner attributes (OBJ vt/vn
                  indices, PLY face texcoord lists): a table and, per face,
                  the table entry of each corner. Seams are edges where they
                  differ; make_delaunay never swaps a seam away.
    ``materials``, ``face_material`` (m,), ``material_libraries``: OBJ
                  usemtl / mtllib.
    ``comments``  PLY header ``comment``/``obj_info`` lines, whole, which
                  ``write`` gives back (OBJ and OFF as ``#`` lines).
    """

    def __init__(self, *args, **kwargs):
        super().__init__(*args, **kwargs)
        self.info = {}
        self.corner = {}
        self.materials = []
        self.face_material = _np.zeros(0, dtype=_np.uint32)
        self.material_libraries = []
        self.comments = []
        self.carry = None

    @classmethod
    def _from_raw(cls, raw):
        a = cls(raw["vertex"])
        a.info = dict(raw["info"])
        a.corner = dict(raw["corner"])
        a.materials = list(raw["materials"])
        a.face_material = raw["face_material"]
        a.material_libraries = list(raw["material_libraries"])
        a.comments = list(raw.get("comments", []))
        a.carry = raw.get("carry")
        return a

    def __repr__(self):
        parts = [f"{k}: {_np.shape(v)}" for k, v in self.items()]
        parts += [f"corner {k}: {_np.shape(c['values'])}" for k, c in self.corner.items()]
        return "Attributes({" + ", ".join(parts) + "})"


_STORED_TYPES = ("int8", "uint8", "int16", "uint16", "int32", "uint32", "float32", "float64")


def _count(name, x, lo=0, hi=2**63 - 1):
    """An integer option in [lo, hi], refused as the CLI refuses it (an
    InputError saying which), not with the extension's whole signature."""
    try:
        v = int(x)
        integral = v == x
    except (TypeError, ValueError, OverflowError):
        integral = False
    if not integral or not lo <= v <= hi:
        raise InputError(f"{name} must be an integer in [{lo}, {hi}], not {x!r}")
    return v


def _word(name, x):
    """A string option; what else it is, said in one line."""
    if not isinstance(x, str):
        raise InputError(f"{name} must be a string, not {type(x).__name__}")
    return x


def _numbers(what, value, kinds="biuf", expected="real numbers"):
    """`value` as a numpy array of the dtype kinds given (any, when empty), or
    an InputError naming `what`: numpy's own errors (ragged rows, strings)
    name neither it nor what is wrong."""
    try:
        a = _np.asarray(value)
    except (TypeError, ValueError):
        raise InputError(f"{what}: not an array: a {type(value).__name__} numpy makes none of "
                         "(rows of different lengths?)") from None
    if a.dtype.kind not in kinds and a.size:
        raise InputError(f"{what}: dtype {a.dtype}; expected {expected}")
    return a


def _mapping(what, x, holds):
    """`x` as a dict, or an InputError saying what it is instead."""
    if not hasattr(x, "keys") or not hasattr(x, "__getitem__"):
        raise InputError(f"{what} must be a dict {holds}, not {type(x).__name__}")
    return dict(x)


def _strings(what, x):
    """A list of strings (names, comments), or an InputError: a string would
    be taken letter by letter."""
    items = list(x) if not isinstance(x, (str, bytes)) and hasattr(x, "__iter__") else None
    if items is None:
        raise InputError(f"{what} must be a list of strings, not {type(x).__name__}")
    for item in items:
        if not isinstance(item, str):
            raise InputError(f"{what} must be a list of strings, not a list holding "
                             f"{type(item).__name__}")
    return items


def _described(what, meta, keys):
    """`meta` (an attribute's kind, channels and type; a corner attribute's
    values and corners too) as a dict with every one of `keys`, kind and type
    strings and channels a list of strings, or an InputError naming `what`.
    The extension checks the kind and type names."""
    meta = _mapping(what, meta, "of " + ", ".join(keys[:-1]) + " and " + keys[-1])
    for key in keys:
        if key not in meta:
            raise InputError(f"{what} has no {key!r} key")
    for key in ("kind", "type"):
        if not isinstance(meta[key], str):
            raise InputError(f"{what} {key!r} must be a string, not {type(meta[key]).__name__}")
    meta["channels"] = _strings(f"{what} 'channels'", meta["channels"])
    return meta


_META = ["kind", "channels", "type"]


def _attributes_to_raw(attributes):
    """Any mapping of per-vertex arrays (or an Attributes) to what the
    extension takes: kinds and channel names inferred from the names where
    the mapping does not say. What is malformed raises InputError naming
    the attribute, as the extension's own checks do."""
    vertices = _mapping("attributes", attributes, "{name: (n, k) array}")
    info = _mapping("attributes.info", getattr(attributes, "info", {}) or {},
                    "{name: {kind, channels, type}}")
    vertex = {}
    for name, value in vertices.items():
        if not isinstance(name, str):
            raise InputError(f"attribute names must be strings, not {type(name).__name__} "
                             f"{name!r:.40}")
        src = _numbers(f"attribute {name}", value)
        # Values are carried as float64: a 64-bit integer it does not hold
        # exactly (ids beyond 2^53, say) would come back as another, so it is
        # refused, not rounded.
        if src.dtype.kind in "iu" and src.dtype.itemsize == 8 and src.size:
            with _np.errstate(all="ignore"):
                back = src.astype(_np.float64).astype(src.dtype)
            inexact = src[back != src]
            if inexact.size:
                raise InputError(f"attribute {name}: the 64-bit integer {inexact.flat[0]} has no "
                                 "exact float64 (how attributes are carried)")
        a = _np.asarray(src, dtype=_np.float64)
        if a.ndim == 1:
            a = a.reshape(-1, 1)
        if a.ndim != 2:
            raise InputError(f"attribute {name}: shape {a.shape}; expected (n, k)")
        vertex[name] = _np.ascontiguousarray(a)
        k = a.shape[1]
        if name in info:
            meta = info[name] = _described(f"attribute {name}: info", info[name], _META)
            if len(meta["channels"]) != k:
                n = len(meta["channels"])
                raise InputError(f"attribute {name}: {k} columns but {n} channel "
                                 f"name{'s' * (n != 1)} in info")
        else:
            kind = name if name in _CHANNELS else "generic"
            channels = (_CHANNELS[kind][:k] if kind != "generic" and k <= len(_CHANNELS[kind])
                        else ([name] if k == 1 else [f"{name}_{i}" for i in range(k)]))
            if kind != "generic" and k > len(_CHANNELS[kind]):
                kind = "generic"
            # The array's own type, where a file can hold it: uint8 colours
            # keep their 0..255 range (clamped and rounded there, not to [0, 1]).
            stored = src.dtype.name if src.dtype.name in _STORED_TYPES else "float64"
            info[name] = {"kind": kind, "channels": channels, "type": stored}
    corner = _mapping("attributes.corner", getattr(attributes, "corner", {}) or {},
                      "{name: {values, corners, kind, channels, type}}")
    for name, c in corner.items():
        what = f"corner attribute {name}"
        c = corner[name] = _described(what, c, ["values", "corners"] + _META)
        c["values"] = _numbers(f"{what} values", c["values"])
        c["corners"] = _numbers(f"{what} corners", c["corners"])
    face_material = getattr(attributes, "face_material", None)
    face_material = _numbers("face_material", [] if face_material is None else face_material, "iu",
                             "integers (material indices)")
    if face_material.ndim != 1 and face_material.size:
        raise InputError(f"face_material: shape {face_material.shape}; expected (m,)")
    # -1 is the file's "no material" (4294967295 as uint32); any other
    # negative index would wrap to a huge one.
    if face_material.dtype.kind == "i" and face_material.size and face_material.min() < -1:
        f = int(_np.argmax(face_material < -1))
        raise InputError(f"face_material: {int(face_material[f])} at face {f}; expected a "
                         "material index, or -1 for none")
    return {
        "vertex": vertex,
        "info": info,
        "corner": corner,
        "materials": _strings("materials", getattr(attributes, "materials", None) or []),
        "face_material": _np.asarray(face_material.ravel(), dtype=_np.uint32),
        "material_libraries": _strings("material_libraries",
                                       getattr(attributes, "material_libraries", None) or []),
        "comments": _strings("comments", getattr(attributes, "comments", None) or []),
    }


def make_delaunay(V, F, *, preserve_geometry=False, feature_threshold=None, boundary="split",
                  threads=0, attributes=None, provenance=True, split_rule="lens", prune=True,
                  tolerance=0.0, boundary_split="interval", max_passes=100, max_operations=0,
                  max_vertices=0, interruptible=True, statistics=True):
    """Turn a manifold triangle mesh into a Delaunay mesh (``delmesh make``).

    Every interior edge of the output is locally Delaunay (its opposite
    angles sum to at most pi, decided by exact predicates) and, with
    ``boundary="split"``, every boundary edge subtends a non-obtuse angle.
    Input vertices keep their indices and exact coordinates; added vertices
    come after them.

    Parameters
    ----------
    V : (n, 3) array of float64 (other real dtypes are converted)
    F : (m, 3) array of int (int32 is read in place, int64 narrowed)
    preserve_geometry : keep the surface exactly (split instead of swapping
        every edge whose quad is not planar). Default False: Algorithm 1
        (Delaunay swaps, TetRefine), the surface may move.
    feature_threshold : split instead of swapping an edge whose face normals
        have a dot product below this (Section 5); None (default): swap all.
    boundary : "split" (default) obtuse boundary edges, or "keep" them.
    threads : 0 (default) all cores, 1 the calling thread only, n threads.
        The result does not depend on it.
    attributes : per-vertex arrays {name: (n, k)} (or an :class:`Attributes`
        from :func:`read`) carried to the output: input vertices keep their
        values, added ones get them interpolated where they lie; seams of
        corner attributes are never swapped away.
    provenance : record where each added vertex lies (default True).
    split_rule, prune, tolerance, boundary_split, max_passes,
    max_operations, max_vertices : as the ``delmesh make`` options of the
        same names (0 = the library's default bound).
    interruptible : honour Ctrl-C during the run (default True): the run
        checks for it after every pass and about once a second (with
        MakeDelaunayOptions::progress_area off, so the check costs nothing
        measurable); False leaves the check out.
    statistics : compute the angle statistics and the surface area before
        and after (default True: ``info["angles"]``, ``info["area"]``, as
        ``delmesh make --stats``). False skips those passes over every face
        (``MakeDelaunayOptions::statistics``) and sets both keys to None;
        the output is the same.

    Returns
    -------
    V2 : (n2, 3) float64, F2 : (m2, 3) int32, info : dict
        ``info`` has the keys of ``delmesh make --stats`` ("status",
        "converged", "swaps", "passes", "vertices_added", "refined",
        "nld_edges", "angles", "area", "seconds", "options", ...), plus
        "provenance" (arrays "vertex", "kind", "on", "face", "from",
        "weights": added vertex ``vertex`` lies at sum_i weights[i] *
        position(from[i]); "on" names whether that is an input face, an
        input edge or an edge of the mesh when the surface had moved) and
        "attributes" (the output's :class:`Attributes`, or None).

    Raises
    ------
    InputError
        A wrong shape or dtype, a non-finite coordinate, an index out of
        range, a non-manifold or badly oriented mesh, a zero-area face.
    KeyboardInterrupt
        Ctrl-C, honoured at the next pass boundary (about once a second).

    Not converging (``info["converged"]`` False) is reported, not raised.
    """
    raw = None if attributes is None else _attributes_to_raw(attributes)
    V2, F2, info = _delmesh.make_delaunay(
        V, F, bool(preserve_geometry), None if feature_threshold is None else float(feature_threshold),
        _word("boundary", boundary), _count("threads", threads, -2**31, 2**31 - 1), raw, bool(provenance),
        _word("split_rule", split_rule), bool(prune), float(tolerance),
        _word("boundary_split", boundary_split), _count("max_passes", max_passes),
        _count("max_operations", max_operations), _count("max_vertices", max_vertices),
        bool(interruptible), bool(statistics))
    if info["attributes"] is not None:
        info["attributes"] = Attributes._from_raw(info["attributes"])
    return V2, F2, info


def repair(V, F, *, polygons=None, attributes=None, weld_tolerance=0.0, min_component_faces=0,
           compact=False, orient_outward=True):
    """Make a messy triangle (or polygon) soup a manifold, consistently
    oriented mesh that :func:`make_delaunay` accepts (``delmesh repair``).

    In order: weld duplicate vertices; drop faces with a repeated vertex and
    duplicate faces; triangulate polygons (ear clipping); remove zero-area
    faces (by a flip, or on the boundary by removing them); detach the faces
    beyond two at an edge; orient each component consistently (cutting a
    non-orientable one), outward for closed ones; split pinched vertices into
    one vertex per fan; drop small components and compact when asked. Every
    geometric decision is exact. Input vertices keep their indices and exact
    coordinates (unless ``compact``); vertex copies come after them.

    Parameters
    ----------
    V : (n, 3) array of float64 (other real dtypes are converted)
    F : (m, 3) array of int: the triangles (may be empty, ``(0, 3)``).
    polygons : optional sequence of faces, each a sequence of vertex indices,
        after the triangles in face order: polygon ``k`` is face ``m + k``.
        Faces of 4+ vertices are triangulated; a 3-vertex entry is taken as
        a triangle (so a mixed face list can go here whole); fewer than 3
        raise InputError.
    attributes : per-vertex arrays {name: (n, k)} (or an :class:`Attributes`
        from :func:`read`) carried to the output: each output vertex takes
        the values of ``vertex_origin``'s vertex, bit for bit. Corner
        attributes and face materials (per row of ``F``) are carried too,
        but only without ``polygons`` (InputError otherwise).
    weld_tolerance : weld vertices closer than this fraction of the
        bounding-box diagonal. 0 (default): bit-identical positions only;
        negative: no welding.
    min_component_faces : drop connected components with fewer faces than
        this. 0 (default): keep every one.
    compact : remove the vertices no face uses, renumbering the rest in
        order. Default False: every input vertex keeps its row.
    orient_outward : orient closed components outward (positive volume).
        Default True; False keeps most faces' own orientation.

    Returns
    -------
    V2 : (n2, 3) float64, F2 : (m2, 3) int32, info : dict
        ``info`` has the keys of the "repair" object of ``delmesh repair
        --json``: "changed" (bool), "components", "closed_components", and
        per kind ("welded", "triangulated", "repeated_vertex_faces",
        "duplicate_faces", "zero_area_faces", "nonmanifold_edges",
        "detached_faces", "cut_edges", "flipped_faces", "split_vertices",
        "dropped_component_faces", "removed_vertices") a dict {"count",
        "faces" | "vertices" | "edges"}: sorted input face indices (a polygon
        is one face, ``m + k``), input vertex indices, or ``[a, b]`` pairs
        (edges: smaller vertex first; "welded": [vertex, welded into]);
        "merged_attributes": {name: count} for each vertex attribute whose
        values differed between welded vertices (a seam stored as
        coincident vertices), with the output vertices where they met;
        each keeps the values of the vertex it was welded into.
        Beyond those: "vertex_origin" ((n2,) int64: ``V2[i] ==
        V[vertex_origin[i]]``), "face_origin" ((m2,) int64: the input face
        of each output triangle) and "attributes" (the carried
        :class:`Attributes`, or None).

    Raises
    ------
    InputError
        A wrong shape or dtype, a non-finite coordinate, an index out of
        range (in ``F`` or ``polygons``), a polygon of fewer than 3
        vertices, attributes that do not fit.

    Examples
    --------
    >>> import numpy as np
    >>> V = [[0, 0, 0], [1, 0, 0], [1, 1, 0], [0, 1, 0]]
    >>> F = np.zeros((0, 3), dtype=int)
    >>> V2, F2, info = delmesh.repair(V, F, polygons=[[0, 1, 2, 3]])
    >>> len(F2), info["triangulated"]
    (2, {'count': 1, 'faces': [0]})
    """
    raw = None if attributes is None else _attributes_to_raw(attributes)
    try:
        polys = None if polygons is None else list(polygons)
    except TypeError:  # as V and F that are not arrays
        raise InputError(f"polygons is not a sequence of faces: {type(polygons).__name__}") from None
    V2, F2, info = _delmesh.repair(V, F, polys, raw, float(weld_tolerance),
                                   _count("min_component_faces", min_component_faces),
                                   bool(compact), bool(orient_outward))
    if info["attributes"] is not None:
        info["attributes"] = Attributes._from_raw(info["attributes"])
    return V2, F2, info


def check(V, F, *, boundary="split"):
    """Check every edge with exact predicates (``delmesh check``).

    Returns a dict: "is_delaunay", "interior_edges", "boundary_edges",
    "nld_interior_edges", "obtuse_boundary_edges", "ties",
    "max_excess_rad", "worst_edge" (its two vertex indices ``(a, b)``, as
    ``delmesh check --json`` gives them, or None). With
    ``boundary="keep"`` obtuse boundary edges are counted but do not make
    the mesh fail.
    """
    return _delmesh.check(V, F, _word("boundary", boundary))


def intrinsic_delaunay(V, F, *, max_flips=0):
    """The intrinsic Delaunay triangulation of the surface (``delmesh idt``).

    The surface (its metric) is unchanged; only the triangulation is, by
    intrinsic edge flips. Returns ``(F2, L, info)``: ``F2`` (m, 3) int32 faces
    (a Delta-complex: a face may repeat a vertex, two faces may share their
    vertices), ``L`` (m, 3) float64 the length of the side opposite each
    corner (libigl's ``l``), ``info`` {"status", "converged", "flips",
    "nld_edges_remaining", "ties", "unflippable", "area"}.
    """
    return _delmesh.intrinsic_delaunay(V, F, _count("max_flips", max_flips))


def cotan_laplacian(V, F, *, intrinsic=False):
    """The cotan Laplacian as a ``scipy.sparse.csr_matrix`` (n x n).

    ``L[i, j] = -(cot a + cot b) / 2`` for every edge (i, j) and rows sum
    to zero: positive semi-definite (docs/laplacian.md). A positive
    off-diagonal entry is a negative edge weight, which happens exactly on
    edges that are not locally Delaunay (signs decided exactly). With
    ``intrinsic=True`` it is built on the intrinsic Delaunay triangulation
    (same surface; no negative weight on a closed mesh: on a boundary, the
    intrinsic flips leave an edge opposite an obtuse angle negative, as
    ``delmesh laplacian --intrinsic`` says). Otherwise the cotangents come
    from the positions (dot / |cross|), accurate on caps and thin strips;
    an entry beyond the double range raises InputError.
    """
    import scipy.sparse

    data, indices, indptr, shape = _delmesh.cotan_laplacian(V, F, bool(intrinsic))
    return scipy.sparse.csr_matrix((data, indices, indptr), shape=shape, copy=False)


def mass_matrix(V, F, *, intrinsic=False):
    """The lumped (mixed Voronoi, Meyer et al. 2003) mass matrix as a
    diagonal ``scipy.sparse.csr_matrix``; its entries sum to the area. A
    mass beyond the double range (a mesh 1e155 or 1e-165 across) raises
    InputError rather than coming out inf or 0."""
    import scipy.sparse

    return scipy.sparse.diags(_delmesh.mass_matrix(V, F, bool(intrinsic)), format="csr")


def voronoi_areas(V, F):
    """Voronoi cell area of every vertex on the mesh's surface (n,), as
    ``delmesh voronoi`` computes it, bit for bit, without building the
    Voronoi vertices and edges; all positive on a Delaunay mesh. An area
    beyond the double range raises InputError, as ``delmesh voronoi
    --areas``."""
    return _delmesh.voronoi_areas(V, F)


def distance(VA, FA, VB, FB, *, samples=0, seed=1):
    """Metro distance between two triangle meshes (``delmesh distance``).

    Returns a dict with the keys of ``delmesh distance --json``
    ("hausdorff", "hausdorff_pct", "forward", "backward", "mean", "rms",
    "bbox_diagonal", ...; the "_pct" ones None when A's vertices are all one
    point). ``samples`` 0: automatic; at most 10^9, as
    the CLI's ``--samples``. Ctrl-C stops it (KeyboardInterrupt). Not a
    geodesic distance: for those see the heat-method example in
    docs/python.md.
    """
    return _delmesh.distance(VA, FA, VB, FB, _count("samples", samples, 0, 10**9),
                             _count("seed", seed, 0, 2**64 - 1))


def read(path, *, attributes=False):
    """Read a mesh file (.obj .off .ply .stl) as ``(V, F)``, or
    ``(V, F, attributes)`` with ``attributes=True`` (an :class:`Attributes`:
    normals, colours, texture coordinates, other PLY properties, OBJ
    corner attributes and materials, as the file has them).

    Each remark of the reader (what the file carries that is not kept, STL
    corners welded) is issued as a :class:`ReadWarning`, as the CLI prints
    it. Raises InputError (malformed content, naming file and line) or
    IoError.
    """
    V, F, raw, remarks = _delmesh.read(_os.fspath(path))
    for remark in remarks:
        _warnings.warn(remark, ReadWarning, stacklevel=2)
    if attributes:
        return V, F, Attributes._from_raw(raw)
    return V, F


def write(path, V, F, *, attributes=None, ply_ascii=False, ply_float=False, force=False):
    """Write a mesh file, format by extension, atomically (as ``delmesh
    make -o``). ``attributes``: an :class:`Attributes` or dict of per-vertex
    arrays to write with it. Returns the writer's warnings (a list)."""
    raw = None if attributes is None else _attributes_to_raw(attributes)
    return _delmesh.write(_os.fspath(path), V, F, raw, bool(ply_ascii), bool(ply_float), bool(force))


def generate(family, *, seed=1, resolution=0, resolution2=0, noise=None, target_faces=0,
             necks=None, spikes=None, bumps=None):
    """A procedural mesh ``(V, F)`` of one of :data:`families`
    (``delmesh generate``): deterministic for a seed on every platform.

    ``resolution``/``resolution2`` 0 and ``noise``/``necks``/``spikes``/
    ``bumps`` None mean the family's defaults; ``target_faces`` > 0 asks
    for about that many faces (benchmarks).
    """
    def opt(x):
        return -1 if x is None else int(x)

    if family in _TEXTURED:  # the CLI's generate takes them, so a user tries them here
        raise InputError(f"{family!r} is a textured family: use delmesh.generate_textured, "
                         "which returns its attributes too")
    return _delmesh.generate(family, int(seed), int(resolution), int(resolution2),
                             -1.0 if noise is None else float(noise), int(target_faces),
                             opt(necks), opt(spikes), opt(bumps))


_TEXTURED = ("uv-sphere", "uv-torus", "cube")


def generate_textured(family, *, seed=1, resolution=0, resolution2=0, noise=None):
    """A textured procedural mesh ``(V, F, attributes)``: ``family`` one of
    "uv-sphere", "uv-torus", "cube", with UV charts and seams (corner
    attribute "texcoord") and per-vertex normals and colours, as a modelling
    tool exports them. Deterministic for a seed."""
    V, F, raw = _delmesh.generate_textured(family, int(seed), int(resolution), int(resolution2),
                                           -1.0 if noise is None else float(noise))
    return V, F, Attributes._from_raw(raw)


from ._meshio import from_meshio, to_meshio  # noqa: E402
