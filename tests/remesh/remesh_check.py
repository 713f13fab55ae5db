"""Checks of an assembled variant written by `ecgtwin remesh`, read with meshio: exact
conformity by node ids, orientation, quality, tags and fibres (shared by the remesh tests)."""
import json, os, subprocess, sys
import numpy as np
import meshio

EXE = os.environ.get("ECGTWIN", "ecgtwin")
SRC = os.environ.get("ECGTWIN_SOURCE_DIR", ".")
HALO_TAG = 13
HEART_TAGS = [1, 2, 3, 4, 5, 6, 14]


def run(*args, expect=0):
    p = subprocess.run([EXE, *map(str, args)], capture_output=True, text=True)
    if expect is not None and p.returncode != expect:
        sys.exit(f"FAIL: ecgtwin {' '.join(map(str, args))}: exit {p.returncode}, expected {expect}\n{p.stderr}")
    return p


def tets(m):
    return np.concatenate([c.data for c in m.cells if c.type == "tetra"])


def cell(m, name):
    return np.concatenate(m.cell_data[name])


def dihedral_min(P, T):
    a, b, c, d = (P[T[:, i]] for i in range(4))
    # face normals (outward up to sign) of faces opposite each vertex
    faces = [(b, c, d, a), (a, c, d, b), (a, b, d, c), (a, b, c, d)]
    n = []
    for p, q, r, opp in faces:
        v = np.cross(q - p, r - p)
        s = np.sign(np.einsum("ij,ij->i", v, opp - p))
        n.append(-v * s[:, None] / np.linalg.norm(v, axis=1)[:, None])  # outward
    best = np.full(len(T), 180.0)
    for i in range(4):
        for j in range(i + 1, 4):
            cosang = -np.einsum("ij,ij->i", n[i], n[j])
            best = np.minimum(best, np.degrees(np.arccos(np.clip(cosang, -1, 1))))
    return best


def signed_volume(P, T):
    a, b, c, d = (P[T[:, i]] for i in range(4))
    return np.einsum("ij,ij->i", b - a, np.cross(c - a, d - a)) / 6


def faces_of(T):
    F = np.concatenate([T[:, [1, 2, 3]], T[:, [0, 2, 3]], T[:, [0, 1, 3]], T[:, [0, 1, 2]]])
    owner = np.tile(np.arange(len(T)), 4)
    return np.sort(F, axis=1), owner


_cache = {}


def check_variant(outer_path, heart_path, variant_path, min_dihedral=12.0):
    """Asserts every hard requirement; returns (halo tets, min dihedral)."""
    if outer_path not in _cache:
        _cache[outer_path] = meshio.read(outer_path)
    o, h, v = _cache[outer_path], meshio.read(heart_path), meshio.read(variant_path)
    To, Th, Tv = tets(o), tets(h), tets(v)
    no, nh, to, th = len(o.points), len(h.points), len(To), len(Th)
    P = v.points
    assert P.dtype == np.float64
    assert np.array_equal(P[:no], o.points), "outer points changed"
    assert np.array_equal(P[no:no + nh], h.points), "heart points changed"
    assert np.array_equal(Tv[:to], To), "outer cells changed"
    assert np.array_equal(Tv[to:to + th], Th + no), "heart cells changed"
    tag = cell(v, "tag")
    assert np.array_equal(tag[:to], cell(o, "tag")) and np.array_equal(tag[to:to + th], cell(h, "tag"))
    assert np.all(tag[to + th:] == HALO_TAG), "halo cells without the halo tag"
    assert len(Tv) > to + th, "no halo cells"
    if "fibre" in h.cell_data:
        assert np.array_equal(cell(v, "fibre")[to:to + th], cell(h, "fibre")), "fibres not carried"
    for name in h.point_data:
        assert np.array_equal(v.point_data[name][no:no + nh], h.point_data[name]), name
    # no duplicate points
    assert len(np.unique(P, axis=0)) == len(P), "duplicate points"
    # every point in some tet (a point in no tet makes the lead-field matrix singular)
    unused = np.setdiff1d(np.arange(len(P)), np.unique(Tv))
    assert unused.size == 0, f"{unused.size} point(s) in no tet, first {unused[:3]}"
    vol = signed_volume(P, Tv)
    assert vol.min() > 0, f"inverted or flat tet, volume {vol.min()}"
    # conformity: every face has 1 or 2 users; a face with one user is not a halo face;
    # faces between halo and non-halo are exactly the heart surface plus the sphere.
    F, owner = faces_of(Tv)
    order = np.lexsort(F.T[::-1])
    F, owner = F[order], owner[order]
    same = np.all(F[1:] == F[:-1], axis=1)
    assert not np.any(same[1:] & same[:-1]), "a face shared by three tets"
    starts = np.flatnonzero(np.concatenate([[True], ~same]))
    counts = np.diff(np.concatenate([starts, [len(F)]]))
    new = to + th  # cells from here on are the new halo (the outer's layer has the halo tag too)
    single = owner[starts[counts == 1]]
    assert np.all(single < new), "a halo face is not matched by an outer/heart face"
    pairs = starts[counts == 2]
    a, b = owner[pairs], owner[pairs + 1]
    mixed = (a >= new) != (b >= new)
    heart_side = np.where(a >= new, b, a)[mixed]
    n_heart_faces = np.count_nonzero((heart_side >= to) & (heart_side < to + th))
    # the heart's own boundary triangles
    Fh, oh = faces_of(Th)
    _, idx, cnt = np.unique(Fh, axis=0, return_index=True, return_counts=True)
    assert n_heart_faces == np.count_nonzero(cnt == 1), "heart surface not matched one to one"
    assert np.count_nonzero(heart_side < to) > 0, "no sphere interface"
    halo = Tv[to + th:]
    dmin = dihedral_min(P, halo).min()
    assert dmin >= min_dihedral, f"min dihedral {dmin:.2f} < {min_dihedral}"
    return len(halo), dmin


def random_move_args(rng, translation, rotation, scale):
    """`ecgtwin transform` steps of one random combined move within the bounds: a translation
    of uniform length up to `translation` mm in a uniformly random direction, a rotation up to
    `rotation`/sqrt(3) deg about each of AB, RL, PA, a log-uniform scale in [1/scale, scale]."""
    d = rng.normal(size=3)
    d *= rng.uniform(0, translation) / np.linalg.norm(d)
    args = ["--translate", f"rl={d[0]:.4f}", "--translate", f"pa={d[1]:.4f}", "--translate", f"si={d[2]:.4f}"]
    for ax in ("ab", "rl", "pa"):
        args += ["--rotate", f"{ax}={rng.uniform(-rotation, rotation) / np.sqrt(3):.4f}"]
    args += ["--scale", f"{np.exp(rng.uniform(-np.log(scale), np.log(scale))):.5f}"]
    return args
