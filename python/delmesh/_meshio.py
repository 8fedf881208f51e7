"""meshio interoperation: per-vertex attributes <-> point_data."""

from __future__ import annotations

import numpy as _np


def from_meshio(mesh):
    """``(V, F, attributes)`` from a ``meshio.Mesh``: its triangle cells
    (any other cell type raises InputError) and its point_data as
    per-vertex attributes (a (n,) array becomes (n, 1); integer and float32
    arrays keep their type, others become float64)."""
    from . import Attributes, InputError

    tris = [c.data for c in mesh.cells if c.type == "triangle"]
    others = sorted({c.type for c in mesh.cells if c.type != "triangle"})
    if others:
        raise InputError(f"meshio mesh has {', '.join(others)} cells; delmesh takes triangles only")
    if not tris:
        raise InputError("meshio mesh has no triangle cells")
    V = _np.ascontiguousarray(mesh.points, dtype=_np.float64)
    if V.ndim != 2 or V.shape[1] != 3:
        raise InputError(f"meshio points have shape {V.shape}; expected (n, 3)")
    F = _np.ascontiguousarray(_np.concatenate(tris), dtype=_np.int64)
    dropped = [f"cell_data {name!r}" for name in getattr(mesh, "cell_data", {}) or {}]
    dropped += [f"field_data {name!r}" for name in getattr(mesh, "field_data", {}) or {}]
    if dropped:
        import warnings
        warnings.warn(f"from_meshio: delmesh keeps only point_data; dropped: {', '.join(dropped)}",
                      stacklevel=2)
    attrs = Attributes()
    for name, value in mesh.point_data.items():
        # Integer and float32 arrays keep their type (uint8 colours stay in
        # 0..255, as make_delaunay then treats them); anything else is float64.
        a = _np.asarray(value)
        if not (_np.issubdtype(a.dtype, _np.integer) or a.dtype == _np.float32):
            a = a.astype(_np.float64)
        attrs[name] = a.reshape(len(a), -1)
    return V, F, attrs


def to_meshio(V, F, attributes=None):
    """A ``meshio.Mesh`` of triangles, with per-vertex ``attributes``
    (a dict or :class:`delmesh.Attributes`) as point_data. Corner
    attributes and materials have no place there: a UserWarning names
    them."""
    import warnings

    import meshio

    dropped = [f"corner attribute '{name}'" for name in getattr(attributes, "corner", {})]
    materials = getattr(attributes, "materials", [])
    if materials:
        dropped.append(f"face materials ({len(materials)} names)")
    if dropped:
        warnings.warn(f"to_meshio: point_data cannot store these attributes; dropped: {', '.join(dropped)}",
                      UserWarning, stacklevel=2)
    point_data = {k: _np.asarray(v) for k, v in (attributes or {}).items()}
    return meshio.Mesh(_np.asarray(V), [("triangle", _np.asarray(F))], point_data=point_data)
