"""Test hearts for `anatomy --heart-surface`, generated from a labelled biventricular
surface (default: the shared Cobiveco geo1, read by path, never copied into the repository):

  dilated       uniform scale about the centroid to 1.7x the enclosed volume (x1.193)
  elongated     x1.30 along the base normal (the long axis), x0.92 across
  broadened     x1.25 along LV->RV in the base plane, x1.10 along the other base-plane axis,
                x0.90 along the base normal
  septal_strip  the strip of base between the LV and RV openings squeezed to ~40 % of its
                width by a triangular map x_p' = c + (x_p - c)(1 - a w(u, q)) (p = LV->RV,
                u = base normal, q = p x u; w a Gaussian bump at the strip, a = 0.6): its
                Jacobian is 1 - a w > 0, so the surface stays embedded (no self-intersection)

Every map is a diffeomorphism of space, so the outputs stay closed, manifold and free of
self-intersections; the labels (point array `class`) are kept. Each output is written as
<out>/<name>.vtp, with <out>/hearts.json listing per heart the base normal (the known long
axis: affine maps along/across the base normal keep it), enclosed volumes and sizes.

usage: /usr/bin/python3 make_test_hearts.py [--surface FILE] -o OUTDIR
"""
import argparse
import json
import os
import sys

import numpy as np
import vtk
from vtk.util import numpy_support as ns

BASE, EPI, LV, RV = 1, 2, 3, 4


def read(path):
    r = vtk.vtkXMLPolyDataReader()
    r.SetFileName(path)
    r.Update()
    pd = r.GetOutput()
    if pd.GetNumberOfPoints() == 0:
        sys.exit(f"{path}: no points")
    pts = ns.vtk_to_numpy(pd.GetPoints().GetData()).astype(float)
    cells = ns.vtk_to_numpy(pd.GetPolys().GetData()).reshape(-1, 4)[:, 1:]
    cls = ns.vtk_to_numpy(pd.GetPointData().GetArray("class")).astype(int)
    return pts, cells, cls


def write(path, pts, tris, cls):
    pd = vtk.vtkPolyData()
    p = vtk.vtkPoints()
    p.SetData(ns.numpy_to_vtk(np.ascontiguousarray(pts), deep=True))
    pd.SetPoints(p)
    cells = np.hstack([np.full((len(tris), 1), 3), tris]).astype(np.int64).ravel()
    ca = vtk.vtkCellArray()
    ca.SetCells(len(tris), ns.numpy_to_vtkIdTypeArray(cells, deep=True))
    pd.SetPolys(ca)
    a = ns.numpy_to_vtk(cls.astype(np.uint8), deep=True)
    a.SetName("class")
    pd.GetPointData().AddArray(a)
    w = vtk.vtkXMLPolyDataWriter()
    w.SetFileName(path + ".tmp")
    w.SetInputData(pd)
    w.SetDataModeToBinary()
    if not w.Write():
        sys.exit(f"{path}: cannot write")
    os.replace(path + ".tmp", path)


def enclosed_ml(pts, tris):
    a, b, c = pts[tris[:, 0]], pts[tris[:, 1]], pts[tris[:, 2]]
    return abs(np.einsum("ij,ij->i", a, np.cross(b, c)).sum() / 6.0) / 1000.0


def frame(pts, cls, tris):
    """Base normal u (towards the apex), p = LV->RV rim direction in the base plane, q."""
    base = pts[cls == BASE]
    cb = base.mean(axis=0)
    w, v = np.linalg.eigh(np.cov((base - cb).T))
    u = v[:, 0]
    if np.dot(pts.mean(axis=0) - cb, u) < 0:
        u = -u
    rim = {}
    for c in (LV, RV):
        faces = tris[np.max(cls[tris], axis=1) == c]
        ids = np.unique(faces)
        rim[c] = ids[cls[ids] == BASE]
    d = pts[rim[RV]].mean(axis=0) - pts[rim[LV]].mean(axis=0)
    p = d - np.dot(d, u) * u
    p /= np.linalg.norm(p)
    return cb, u, p, np.cross(p, u), rim


def affine(pts, centre, axes, factors):
    x = pts - centre
    out = np.zeros_like(x)
    for ax, f in zip(axes, factors):
        out += np.outer(x @ ax * f, ax)
    return out + centre


def septal_strip(pts, cls, cb, u, p, q, rim):
    lvr, rvr = pts[rim[LV]], pts[rim[RV]]
    # Strip points: base points within 6 mm of both rims; their centre and width.
    base_ids = np.where(cls == BASE)[0]
    dl = np.min(np.linalg.norm(pts[base_ids, None, :] - lvr[None, :, :], axis=2), axis=1)
    dr = np.min(np.linalg.norm(pts[base_ids, None, :] - rvr[None, :, :], axis=2), axis=1)
    strip = base_ids[(dl < 6) & (dr < 6)]
    if len(strip) == 0:
        strip = base_ids[np.argsort(dl + dr)[:10]]
    c = pts[strip].mean(axis=0)
    x = pts - c
    uu, pp, qq = x @ u, x @ p, x @ q
    w = np.exp(-(uu / 15.0) ** 2 - (qq / 25.0) ** 2)
    a = 0.6
    return pts + np.outer(-a * w * pp, p), len(strip), float(np.min(dl + dr))


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--surface", default=os.path.join(os.environ.get("ECGTWIN_SHARED", "../shared"),
                                                      "data/meshes/cobiveco-geo1/heart.vtp"))
    ap.add_argument("-o", "--output", required=True)
    a = ap.parse_args()
    pts, tris, cls = read(a.surface)
    cb, u, p, q, rim = frame(pts, cls, tris)
    centroid = pts.mean(axis=0)
    os.makedirs(a.output, exist_ok=True)
    k = 1.7 ** (1 / 3)
    hearts = {
        "geo1": pts,
        "dilated": affine(pts, centroid, (u, p, q), (k, k, k)),
        "elongated": affine(pts, cb, (u, p, q), (1.30, 0.92, 0.92)),
        "broadened": affine(pts, cb, (u, p, q), (0.90, 1.25, 1.10)),
    }
    strip_pts, n_strip, width = septal_strip(pts, cls, cb, u, p, q, rim)
    hearts["septal_strip"] = strip_pts
    info = {"units": {"length": "mm", "volume": "ml"}, "source": a.surface, "hearts": {}}
    for name, x in hearts.items():
        if name != "geo1":
            write(os.path.join(a.output, name + ".vtp"), x, tris, cls)
        cb2, u2, p2, q2, _ = frame(x, cls, tris)
        ext = [float(np.ptp(x @ e)) for e in (u2, p2, q2)]
        lv = np.unique(tris[np.max(cls[tris], axis=1) == LV])
        info["hearts"][name] = {
            "file": a.surface if name == "geo1" else os.path.join(a.output, name + ".vtp"),
            "base_normal_file_frame": u2.tolist(), "extent_along_base_normal_p_q": ext,
            "outer_enclosed_ml": enclosed_ml(x, tris), "lv_endo_points": int(len(lv))}
    info["hearts"]["septal_strip"]["strip_base_points"] = n_strip
    info["hearts"]["septal_strip"]["rim_gap_before_mm"] = width
    with open(os.path.join(a.output, "hearts.json"), "w") as f:
        json.dump(info, f, indent=2)
    for name, h in info["hearts"].items():
        print(f"{name:13s} extent u/p/q {h['extent_along_base_normal_p_q'][0]:6.1f} "
              f"{h['extent_along_base_normal_p_q'][1]:6.1f} {h['extent_along_base_normal_p_q'][2]:6.1f} mm")


if __name__ == "__main__":
    main()
