# Type stubs of delmesh (docs/python.md).
from os import PathLike
from typing import Any, Literal, Mapping, Sequence, overload

import meshio
import numpy as np
import numpy.typing as npt
import scipy.sparse

__version__: str
families: tuple[str, ...]

class Error(RuntimeError): ...
class InputError(ValueError): ...
class IoError(OSError): ...

class Attributes(dict[str, np.ndarray]):
    info: dict[str, dict[str, Any]]
    corner: dict[str, dict[str, Any]]
    materials: list[str]
    face_material: npt.NDArray[np.uint32]
    material_libraries: list[str]
    carry: dict[str, Any] | None

_Path = str | PathLike[str]
_V = npt.ArrayLike
_F = npt.ArrayLike

def make_delaunay(
    V: _V,
    F: _F,
    *,
    preserve_geometry: bool = ...,
    feature_threshold: float | None = ...,
    boundary: Literal["split", "keep"] = ...,
    threads: int = ...,
    attributes: Mapping[str, npt.ArrayLike] | None = ...,
    provenance: bool = ...,
    split_rule: Literal["lens", "shell"] = ...,
    prune: bool = ...,
    tolerance: float = ...,
    boundary_split: Literal["interval", "bisector"] = ...,
    max_passes: int = ...,
    max_operations: int = ...,
    max_vertices: int = ...,
    interruptible: bool = ...,
    statistics: bool = ...,
) -> tuple[npt.NDArray[np.float64], npt.NDArray[np.int32], dict[str, Any]]: ...
def repair(
    V: _V,
    F: _F,
    *,
    polygons: Sequence[Sequence[int]] | None = ...,
    attributes: Mapping[str, npt.ArrayLike] | None = ...,
    weld_tolerance: float = ...,
    min_component_faces: int = ...,
    compact: bool = ...,
    orient_outward: bool = ...,
) -> tuple[npt.NDArray[np.float64], npt.NDArray[np.int32], dict[str, Any]]: ...
def check(V: _V, F: _F, *, boundary: Literal["split", "keep"] = ...) -> dict[str, Any]: ...
def intrinsic_delaunay(
    V: _V, F: _F, *, max_flips: int = ...
) -> tuple[npt.NDArray[np.int32], npt.NDArray[np.float64], dict[str, Any]]: ...
def cotan_laplacian(V: _V, F: _F, *, intrinsic: bool = ...) -> scipy.sparse.csr_matrix: ...
def mass_matrix(V: _V, F: _F, *, intrinsic: bool = ...) -> scipy.sparse.csr_matrix: ...
def voronoi_areas(V: _V, F: _F) -> npt.NDArray[np.float64]: ...
def distance(
    VA: _V, FA: _F, VB: _V, FB: _F, *, samples: int = ..., seed: int = ...
) -> dict[str, Any]: ...
@overload
def read(
    path: _Path, *, attributes: Literal[False] = ...
) -> tuple[npt.NDArray[np.float64], npt.NDArray[np.int32]]: ...
@overload
def read(
    path: _Path, *, attributes: Literal[True]
) -> tuple[npt.NDArray[np.float64], npt.NDArray[np.int32], Attributes]: ...
def write(
    path: _Path,
    V: _V,
    F: _F,
    *,
    attributes: Mapping[str, npt.ArrayLike] | None = ...,
    ply_ascii: bool = ...,
    ply_float: bool = ...,
    force: bool = ...,
) -> list[str]: ...
def generate(
    family: str,
    *,
    seed: int = ...,
    resolution: int = ...,
    resolution2: int = ...,
    noise: float | None = ...,
    target_faces: int = ...,
    necks: int | None = ...,
    spikes: int | None = ...,
    bumps: int | None = ...,
) -> tuple[npt.NDArray[np.float64], npt.NDArray[np.int32]]: ...
def generate_textured(
    family: Literal["uv-sphere", "uv-torus", "cube"],
    *,
    seed: int = ...,
    resolution: int = ...,
    resolution2: int = ...,
    noise: float | None = ...,
) -> tuple[npt.NDArray[np.float64], npt.NDArray[np.int32], Attributes]: ...
def from_meshio(
    mesh: meshio.Mesh,
) -> tuple[npt.NDArray[np.float64], npt.NDArray[np.int64], Attributes]: ...
def to_meshio(V: _V, F: _F, attributes: Mapping[str, npt.ArrayLike] | None = ...) -> meshio.Mesh: ...
