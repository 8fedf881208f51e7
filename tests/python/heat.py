"""Geodesic distance by the heat method (Crane, Weischedel and Wardetzky,
"Geodesics in heat", 2013), written on numpy and scipy only, independent of
delmesh except for the Laplacian and mass matrix under test."""

import numpy as np
import scipy.sparse
import scipy.sparse.linalg


def face_gradients(V, F, u):
    """Per-face gradient of the piecewise linear function u."""
    p = V[F]
    n = np.cross(p[:, 1] - p[:, 0], p[:, 2] - p[:, 0])
    area2 = np.linalg.norm(n, axis=1)
    n = n / area2[:, None]
    g = np.zeros((len(F), 3))
    for i in range(3):
        e = p[:, (i + 2) % 3] - p[:, (i + 1) % 3]  # the side opposite corner i, ccw
        g += u[F[:, i], None] * np.cross(n, e)
    return g / area2[:, None]


def divergence(V, F, X):
    """Integrated divergence at the vertices of a per-face vector field."""
    p = V[F]
    div = np.zeros(len(V))
    for i in range(3):
        j, k = (i + 1) % 3, (i + 2) % 3
        e1, e2 = p[:, j] - p[:, i], p[:, k] - p[:, i]

        def cot(a, b):
            return np.einsum("ij,ij->i", a, b) / np.linalg.norm(np.cross(a, b), axis=1)

        cot_k = cot(p[:, i] - p[:, k], p[:, j] - p[:, k])  # angle at k, opposite e1
        cot_j = cot(p[:, i] - p[:, j], p[:, k] - p[:, j])  # angle at j, opposite e2
        val = 0.5 * (cot_k * np.einsum("ij,ij->i", e1, X) + cot_j * np.einsum("ij,ij->i", e2, X))
        np.add.at(div, F[:, i], val)
    return div


def heat_geodesic(V, F, L, M, source, t=None):
    """Distances from vertex `source`: L the positive semi-definite cotan
    Laplacian (delmesh's sign), M the lumped mass matrix."""
    if t is None:
        e = V[F] - V[np.roll(F, 1, axis=1)]
        t = np.mean(np.linalg.norm(e, axis=2)) ** 2
    delta = np.zeros(len(V))
    delta[source] = 1.0
    u = scipy.sparse.linalg.spsolve((M + t * L).tocsc(), delta)
    g = face_gradients(V, F, u)
    X = -g / np.maximum(np.linalg.norm(g, axis=1), 1e-300)[:, None]
    div = divergence(V, F, X)
    # L phi = -div (L = -Delta); pin phi at the source (L is singular).
    n = len(V)
    keep = np.arange(n) != source
    A = L.tocsr()[keep][:, keep].tocsc()
    phi = np.zeros(n)
    phi[keep] = scipy.sparse.linalg.spsolve(A, -div[keep])
    return phi - phi[source]
