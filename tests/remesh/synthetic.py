"""A synthetic heart-in-torso model for the remesh CLI tests, written with meshio: a Kuhn
block (torso, tag 12; a 'lung' slab, tag 7) with a stair-stepped ellipsoidal heart
(myocardium 1, LV blood 2, RV blood 3), fibres and sheets on heart cells, a point array."""
import itertools
import numpy as np
import meshio


def kuhn_block(n, lo, hi):
    nx, ny, nz = n
    xs = [np.linspace(lo[d], hi[d], n[d] + 1) for d in range(3)]
    X, Y, Z = np.meshgrid(*xs, indexing="ij")
    P = np.stack([X.ravel(order="F"), Y.ravel(order="F"), Z.ravel(order="F")], axis=1)
    idx = lambda i, j, k: i + (nx + 1) * (j + (ny + 1) * k)
    I, J, K = np.meshgrid(np.arange(nx), np.arange(ny), np.arange(nz), indexing="ij")
    I, J, K = I.ravel(), J.ravel(), K.ravel()
    tets = []
    for perm in itertools.permutations(range(3)):
        c = np.zeros(3, int)
        path = [c.copy()]
        for ax in perm:
            c[ax] += 1
            path.append(c.copy())
        tets.append(np.stack([idx(I + p[0], J + p[1], K + p[2]) for p in path], axis=1))
    T = np.concatenate(tets)
    a, b, c2, d = (P[T[:, i]] for i in range(4))
    vol = np.einsum("ij,ij->i", b - a, np.cross(c2 - a, d - a))
    T[vol < 0] = T[vol < 0][:, [0, 1, 3, 2]]
    return P, T


def make_model(path, n=(20, 16, 20), half=(150.0, 120.0, 150.0)):
    P, T = kuhn_block(n, [-h for h in half], half)
    g = P[T].mean(axis=1)
    tag = np.full(len(T), 12, dtype=np.int32)
    tag[g[:, 0] > 95] = 7
    R = np.array([[0.8, -0.6, 0.0], [0.6, 0.8, 0.0], [0.0, 0.0, 1.0]])
    u = g @ R / np.array([50.0, 38.0, 32.0])  # ellipsoid coordinates
    heart = np.linalg.norm(u, axis=1) < 1
    tag[heart] = 1
    tag[heart & (np.linalg.norm(u - [-0.2, -0.25, 0], axis=1) < 0.45)] = 2
    tag[heart & (np.linalg.norm(u - [-0.2, 0.5, 0], axis=1) < 0.3)] = 3
    fibre = np.zeros((len(T), 3))
    sheet = np.zeros((len(T), 3))
    f = np.stack([g[:, 1], -g[:, 0], np.full(len(T), 20.0)], axis=1)
    fibre[heart] = (f / np.linalg.norm(f, axis=1)[:, None])[heart]
    sheet[heart] = [0.0, 0.0, 1.0]
    m = meshio.Mesh(P, [("tetra", T)], point_data={"potential": P[:, 0] * 0.01},
                    cell_data={"tag": [tag], "fibre": [fibre], "sheet": [sheet]})
    m.write(path, binary=True)
    return m
