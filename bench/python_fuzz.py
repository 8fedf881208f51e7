#!/usr/bin/python3
"""A random driver for the Python module's array entry (there is no atheris in
Debian, so this is not coverage-guided): random dtypes, shapes, strides,
non-contiguous, read-only, Fortran-order and empty arrays, NaNs, infinities,
huge and tiny values, out-of-range and negative indices, and valid meshes,
through make_delaunay, check, intrinsic_delaunay, cotan_laplacian,
mass_matrix and voronoi_areas.

Asserts: every exception is delmesh.InputError (the module's documented
answer to bad input; "every bad input raises InputError"); a valid generated
mesh is accepted, whatever its layout; make_delaunay keeps the input vertices'
exact coordinates and, when it says converged, check() agrees; the inputs are
never modified. A crash kills the process: the case number last written to
the progress file (--progress) replays it with --first.

    PYTHONPATH=<build>/python /usr/bin/python3 bench/python_fuzz.py [--cases N] [--seed S]
"""

import argparse
import sys

import numpy as np

import delmesh

FUNCS = ["make_delaunay", "check", "intrinsic_delaunay", "cotan_laplacian", "mass_matrix",
         "voronoi_areas"]
FAMILIES = ["torus-knot", "noisy-sphere", "thin-slab", "cylinder", "planar-random", "tetrahedron",
            "hemisphere", "bumpy-torus"]
V_DTYPES = [np.float64, np.float32, np.float16, np.int32, np.int64, np.uint8, np.longdouble,
            np.complex128, np.bool_, object, "U4"]
F_DTYPES = [np.int32, np.int64, np.uint32, np.uint64, np.int16, np.uint8, np.float64, np.int8,
            np.bool_, object]


def relayout(a, rng):
    """The same values in another layout: Fortran order, a strided view, read-only."""
    k = rng.integers(5)
    if k == 1:
        a = np.asfortranarray(a)
    elif k == 2 and a.ndim == 2:
        big = np.zeros((a.shape[0] * 2, a.shape[1] + 1), dtype=a.dtype)
        big[::2, :a.shape[1]] = a
        a = big[::2, :a.shape[1]]  # non-contiguous rows
    elif k == 3:
        a = a.copy()
        a.flags.writeable = False
    return a


def mutate(V, F, rng, notes):
    """Damage one of the arrays in one of the ways the module must refuse cleanly."""
    k = rng.integers(14)
    V = np.array(V)
    F = np.array(F)
    n = len(V)
    if k == 0 and V.size:
        V.flat[rng.integers(V.size)] = np.nan
    elif k == 1 and V.size:
        V.flat[rng.integers(V.size)] = rng.choice([np.inf, -np.inf])
    elif k == 2:
        V = V * rng.choice([1e300, 1e-300, 1e308, 5e-324])
    elif k == 3 and F.size:
        F.flat[rng.integers(F.size)] = rng.choice([n, n + 7, 2**31 - 1, 2**32 - 1, -1])
    elif k == 4:
        F = F[:, :2] if F.ndim == 2 and F.shape[1] == 3 else F
    elif k == 5:
        V = V.reshape(-1) if V.size else V
    elif k == 6:
        V = np.concatenate([V, np.ones((len(V), 1))], axis=1) if V.ndim == 2 else V
    elif k == 7:
        F = F[:0]
    elif k == 8:
        V = V[:0]
    elif k == 9 and F.size:
        F = np.concatenate([F, F[:1]])  # a duplicate face: non-manifold
    elif k == 10 and F.size:
        F = F.copy()
        F[0] = F[0][::-1]  # one face flipped: badly oriented
    elif k == 11 and F.size:
        F = F.copy()
        F[0, 1] = F[0, 0]  # a repeated vertex
    elif k == 12:
        V = V[None, ...]  # 3-d
    else:
        V = V[: max(0, n - 1 - int(rng.integers(3)))]  # too few vertices for the indices
    notes.append(f"mutation {k}")
    return V, F


def call(name, V, F, rng):
    f = getattr(delmesh, name)
    if name == "make_delaunay":
        kw = {}
        if rng.integers(2):
            kw["preserve_geometry"] = True
        elif rng.integers(3) == 0:  # (the two exclude each other)
            kw["feature_threshold"] = float(rng.uniform(-1, 1))
        kw["boundary"] = str(rng.choice(["split", "keep"]))
        kw["threads"] = int(rng.choice([1, 2]))
        kw["max_operations"] = int(rng.choice([0, 0, 5]))
        call.boundary = kw["boundary"]
        return f(V, F, **kw)
    if name == "check":
        return f(V, F, boundary=str(rng.choice(["split", "keep"])))
    if name in ("cotan_laplacian", "mass_matrix"):
        return f(V, F, intrinsic=bool(rng.integers(2)))
    if name == "intrinsic_delaunay":
        return f(V, F, max_flips=int(rng.choice([0, 3])))
    return f(V, F)


def one_case(k, seed):
    rng = np.random.default_rng([seed, k])
    notes = []
    family = FAMILIES[k % len(FAMILIES)]
    V, F = delmesh.generate(family, seed=int(rng.integers(1000)), target_faces=int(rng.integers(20, 400)))
    valid = True
    if rng.integers(3):
        V, F = mutate(V, F, rng, notes)
        valid = False
    if rng.integers(3) == 0:
        dt = V_DTYPES[rng.integers(len(V_DTYPES))]
        notes.append(f"V as {np.dtype(dt)}")
        try:
            V2 = V.astype(dt)
        except (ValueError, OverflowError, TypeError):
            V2 = V
        # a lossy or foreign dtype may still give a valid mesh (float32);
        # only float64 and float32 of the original keep it for sure
        valid = valid and np.dtype(dt) in (np.float64,) and np.array_equal(V2, V)
        V = V2
    if rng.integers(3) == 0:
        dt = F_DTYPES[rng.integers(len(F_DTYPES))]
        notes.append(f"F as {np.dtype(dt)}")
        try:
            with np.errstate(all="ignore"):
                F2 = F.astype(dt)
        except (ValueError, OverflowError, TypeError):
            F2 = F
        valid = valid and np.dtype(dt).kind in "iu" and np.array_equal(F2.astype(np.int64), F)
        F = F2
    if rng.integers(4) == 0:
        V = [list(map(float, r)) for r in np.asarray(V).reshape(-1, 3)] if np.asarray(V).size % 3 == 0 and np.asarray(V).dtype.kind == "f" else V
        notes.append("V as a list")
    if isinstance(V, np.ndarray):
        V = relayout(V, rng)
    if isinstance(F, np.ndarray):
        F = relayout(F, rng)
    name = FUNCS[rng.integers(len(FUNCS))]
    Vc = np.array(V, copy=True) if isinstance(V, np.ndarray) else None
    Fc = np.array(F, copy=True) if isinstance(F, np.ndarray) else None
    try:
        out = call(name, V, F, rng)
    except delmesh.InputError as e:
        if valid:
            raise AssertionError(f"case {k}: {name} refused a valid mesh ({family}, {notes}): {e}")
        return "refused"
    except Exception as e:  # anything but InputError is a finding
        raise AssertionError(f"case {k}: {name} raised {type(e).__name__}: {e} ({family}, {notes})")
    if Vc is not None and not (Vc.dtype == object or np.array_equal(Vc, V, equal_nan=True)):
        raise AssertionError(f"case {k}: {name} modified V")
    if Fc is not None and not (Fc.dtype == object or np.array_equal(Fc, F)):
        raise AssertionError(f"case {k}: {name} modified F")
    if name == "make_delaunay" and valid:
        V2, F2, info = out
        Vin = np.asarray(V, dtype=np.float64)
        if not np.array_equal(V2[: len(Vin)].view(np.uint64), np.ascontiguousarray(Vin).view(np.uint64)):
            raise AssertionError(f"case {k}: an input vertex moved")
        if info["converged"] and not delmesh.check(V2, F2, boundary=call.boundary)["is_delaunay"]:
            raise AssertionError(f"case {k}: converged, but check() disagrees")
    return "accepted"


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--cases", type=int, default=2000)
    ap.add_argument("--first", type=int, default=0)
    ap.add_argument("--seed", type=int, default=1)
    ap.add_argument("--progress", default=None, help="file the current case number is written to")
    a = ap.parse_args()
    counts = {"accepted": 0, "refused": 0}
    failures = []
    for k in range(a.first, a.first + a.cases):
        if a.progress:
            with open(a.progress, "w") as p:
                p.write(f"{k}\n")
        try:
            counts[one_case(k, a.seed)] += 1
        except AssertionError as e:
            failures.append(str(e))
    print(f"python_fuzz: seed {a.seed}, cases {a.first}..{a.first + a.cases - 1}: "
          f"{counts['accepted']} accepted, {counts['refused']} refused with InputError, "
          f"{len(failures)} findings")
    for f in failures:
        print("-", f)
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
