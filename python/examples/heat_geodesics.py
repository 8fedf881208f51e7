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


def edge_graph_distance(V, F, source):
    """Dijkstra along the mesh edges: at least the geodesic distance, and
    within a few percent of it on a fine, well-shaped mesh."""
    from scipy.sparse.csgraph import dijkstra

    a, b = F.ravel(), np.roll(F, -1, axis=1).ravel()
    w = np.linalg.norm(V[a] - V[b], axis=1)
    G = scipy.sparse.csr_matrix((w, (a, b)), shape=(len(V), len(V)))
    return dijkstra(G, directed=False, indices=source)


def main():
    import argparse

    import delmesh

    ap = argparse.ArgumentParser(description="Heat-method geodesics on a mesh and on its "
                                 "Delaunay version (docs/python.md)")
    ap.add_argument("mesh")
    ap.add_argument("--source", type=int, default=0)
    ap.add_argument("--picture", help="save a matplotlib picture here (PNG)")
    args = ap.parse_args()

    V, F = delmesh.read(args.mesh)
    V2, F2, info = delmesh.make_delaunay(V, F, preserve_geometry=True)  # same surface
    # One time step for both, from the input's mean edge length: t is a
    # property of the surface; the output's shorter edges would make it
    # smaller and the heat would not reach far (Crane et al., Section 3.2.4).
    e = V[F] - V[np.roll(F, 1, axis=1)]
    t = np.mean(np.linalg.norm(e, axis=2)) ** 2
    rows = []
    # Reference: edge-graph distance on the finer (Delaunay) mesh, at the
    # input vertices both meshes share.
    g = edge_graph_distance(V2, F2, args.source)[: len(V)]
    for name, (v, f) in {"input": (V, F), "Delaunay": (V2, F2)}.items():
        L, M = delmesh.cotan_laplacian(v, f), delmesh.mass_matrix(v, f)
        C = L.tocoo()
        negative = int(np.count_nonzero((C.row < C.col) & (C.data > 0)))
        d = heat_geodesic(v, f, L, M, args.source, t)
        gap = np.median(np.abs(d[: len(V)] - g)[g > 0] / g[g > 0])
        rows.append((name, v, f, d, negative, gap))
    print(f"{args.mesh}: {len(V)} vertices; make_delaunay added {info['vertices_added']} "
          f"({info['seconds']['total']:.2f} s); edge-graph distance: max {g.max():.4g}")
    print("mesh     | negative weights | max distance | median gap to the edge-graph distance")
    for name, v, f, d, negative, gap in rows:
        print(f"{name:8s} | {negative:16d} | {d.max():12.4g} | {100 * gap:.1f} %")
    if args.picture:
        import matplotlib

        matplotlib.use("Agg")
        import matplotlib.pyplot as plt

        fig, axes = plt.subplots(1, 2, figsize=(10, 4.6), subplot_kw={"projection": "3d"})
        vmax = max(r[3].max() for r in rows)
        for ax, (name, v, f, d, negative, gap) in zip(axes, rows):
            surf = ax.plot_trisurf(v[:, 0], v[:, 1], v[:, 2], triangles=f, cmap="viridis",
                                   linewidth=0, antialiased=False)
            surf.set_array(d[f].mean(axis=1))
            surf.set_clim(0, vmax)
            ax.set_title(f"{name}: {negative} negative weights\nmax distance {d.max():.3g}, "
                         f"median gap {100 * gap:.0f} %", fontsize=10)
            ax.set_axis_off()
        fig.colorbar(surf, ax=axes, shrink=0.6, label="heat-method distance")
        fig.savefig(args.picture, dpi=100, bbox_inches="tight")


if __name__ == "__main__":
    main()
