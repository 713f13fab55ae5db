#!/usr/bin/python3
"""Side by side on the same boundary triangles (issue 5): the halo boundary (halo.json's
boundary.vtp, on outer points) and the moved heart's surface of one variant, meshed by
  - TetGen (`/usr/bin/tetgen`, a separate program; the triangles and points written as a
    .smesh with one hole point per heart component; -Y keeps the boundary triangles):
    by default `-pY`, `-pYq` and `-pYq1.4/12`;
  - Gmsh alone through `ecgtwin remesh --iterations 0 --min-dihedral 0 --min-dihedral-goal 0
    --algorithm delaunay|hxt` (and `--optimize-target 0` when the binary has the optimiser);
  - ecgtwin's default `remesh` (plus `--min-dihedral 0`, which only stops the refusal below
    12 deg so that its mesh is measured; the meshing is the default's).
Prints one JSON line per tool: wall/CPU s and peak MiB (/usr/bin/time), tets, min dihedral
(computed here, the same code for every tool, with the 10-deg histogram), smallest volume,
whether every boundary triangle is kept (each input triangle is the face of exactly one new
tet and the new tets have no other boundary face; TetGen: the input points also come back
unmoved as its first nodes), then a summary line.
Usage: side_by_side.py [--model /work/data/small.vtu | --halo-dir H] [--variant tra-rl+30 |
       --transform "--translate rl=10 ..."] [--tetgen "-pY,-pYq,-pYq1.4/12"] [--work DIR]
       [--timeout 900] [--ecgtwin-args "..."]      (ECGTWIN = the ecgtwin binary)
"""
import argparse, json, os, shlex, sys
import numpy as np
import meshio

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from bench_util import EXE, rc, timed, cpu, quality, triangles_kept, boundary_faces, step_args  # noqa: E402

ap = argparse.ArgumentParser()
ap.add_argument("--model", default="/work/data/small.vtu")
ap.add_argument("--halo-dir", default=None, help="an existing `ecgtwin halo` folder (else halo of --model)")
ap.add_argument("--variant", default="tra-rl+30", help="a study variant name of `ecgtwin cohort --plan study`")
ap.add_argument("--transform", default=None, help="transform steps instead of --variant")
ap.add_argument("--tetgen", default="-pY,-pYq,-pYq1.4/12", help="comma-separated TetGen switch sets (Q added)")
ap.add_argument("--ecgtwin-args", default="", help="extra flags of the 'ecgtwin default' run")
ap.add_argument("--work", default="/tmp/bench-remesh-s4/side_by_side")
ap.add_argument("--timeout", type=float, default=900.0)
a = ap.parse_args()
os.makedirs(a.work, exist_ok=True)
os.chdir(a.work)


def emit(rec):
    print(json.dumps(rec), flush=True)


def must(cmd, **kw):
    r = timed(cmd, **kw)
    if r["exit"] != 0:
        emit({"step": "setup", "cmd": " ".join(map(str, cmd)), "exit": r["exit"], "error": r["stderr"]})
        sys.exit(1)
    return r


H = a.halo_dir or "h"
if a.halo_dir is None:
    must([EXE, "halo", a.model, "-o", "h", "-q"])
must([EXE, "axes", f"{H}/heart.vtu", "-o", "axes.json", "-q"])
if a.transform is None:
    must([EXE, "cohort", "--plan", "study", "--axes", "axes.json", "-o", "plan_study.json", "-q"])
    v = {x["name"]: x for x in json.load(open("plan_study.json"))["variants"]}[a.variant]
    steps = step_args(v["steps"])
else:
    steps = shlex.split(a.transform)
must([EXE, "transform", f"{H}/heart.vtu", "--axes", "axes.json", *steps, "-o", "hv.vtu", "-q"])

# The boundary: halo boundary triangles (outer ids) + the moved heart's boundary faces.
import vtk  # noqa: E402
from vtk.util.numpy_support import vtk_to_numpy  # noqa: E402
rd = vtk.vtkXMLPolyDataReader()
rd.SetFileName(os.path.join(H, json.load(open(f"{H}/halo.json"))["boundary"]["file"]))
rd.Update()
pd = rd.GetOutput()
outer_id = vtk_to_numpy(pd.GetPointData().GetArray("outer_id")).astype(np.int64)
BT = vtk_to_numpy(pd.GetPolys().GetConnectivityArray()).astype(np.int64).reshape(-1, 3)
o, h = meshio.read(f"{H}/outer.vtu"), meshio.read("hv.vtu")
To, Th = rc.tets(o), rc.tets(h)
no, nh = len(o.points), len(h.points)
assert np.array_equal(vtk_to_numpy(pd.GetPoints().GetData()), o.points[outer_id]), "boundary.vtp is not on the outer points"
HF = boundary_faces(Th)                       # heart ids
hp = np.unique(HF)
P = np.concatenate([o.points[outer_id], h.points[hp]])
hloc = np.full(nh, -1)
hloc[hp] = len(outer_id) + np.arange(len(hp))
tri = np.concatenate([BT, hloc[HF]])          # ids into P
# ids of the same triangles in an assembled variant (points [outer | heart | new])
tri_model = np.concatenate([outer_id[BT], HF + no])
# one hole point per face-connected component of the heart (a tet centroid inside it)
F, own = rc.faces_of(Th)
order = np.lexsort(F.T[::-1])
F, own = F[order], own[order]
same = np.flatnonzero(np.all(F[1:] == F[:-1], axis=1))
import scipy.sparse as sp  # noqa: E402
from scipy.sparse.csgraph import connected_components  # noqa: E402
g = sp.coo_matrix((np.ones(len(same)), (own[same], own[same + 1])), shape=(len(Th), len(Th)))
ncomp, lab = connected_components(g, directed=False)
holes = [h.points[Th[np.flatnonzero(lab == c)[0]]].mean(axis=0) for c in range(ncomp)]
emit({"step": "boundary", "variant": a.transform or a.variant, "transform": " ".join(steps),
      "halo_boundary_triangles": int(len(BT)), "heart_surface_triangles": int(len(HF)),
      "boundary_triangles": int(len(tri)), "boundary_points": int(len(P)), "heart_components": int(ncomp)})
with open("b.smesh", "w") as f:
    f.write(f"{len(P)} 3 0 0\n")
    f.writelines(f"{i} {x[0]!r} {x[1]!r} {x[2]!r}\n" for i, x in enumerate(P))
    f.write(f"{len(tri)} 0\n")
    f.writelines(f"3 {t[0]} {t[1]} {t[2]}\n" for t in tri)
    f.write(f"{len(holes)}\n")
    f.writelines(f"{i} {x[0]!r} {x[1]!r} {x[2]!r}\n" for i, x in enumerate(holes))
    f.write("0\n")

rows = []
for k, sw in enumerate(s.strip() for s in a.tetgen.split(",") if s.strip()):
    base = f"tg{k}"
    os.replace("b.smesh", f"{base}.smesh") if k == 0 else os.link("tg0.smesh", f"{base}.smesh")
    r = timed(["/usr/bin/tetgen", sw + "Q", f"{base}.smesh"], timeout=a.timeout)
    rec = {"step": "compare", "tool": f"tetgen {sw}", "exit": r["exit"], "wall": r["wall"], "cpu": cpu(r), "peak_mib": r["peak_mib"]}
    if r["exit"] == 0:
        node = np.loadtxt(f"{base}.1.node", skiprows=1, comments="#")[:, 1:4]
        ele = np.loadtxt(f"{base}.1.ele", skiprows=1, comments="#", dtype=np.int64)[:, 1:5]
        vol = rc.signed_volume(node, ele)
        ele = np.where((vol < 0)[:, None], ele[:, [0, 1, 3, 2]], ele)
        rec.update(quality(node, ele), **triangles_kept(ele, tri))
        rec["boundary_points_moved_max_mm"] = float(np.abs(node[:len(P)] - P).max())
        rec["all_kept"] = rec["all_kept"] and rec["boundary_points_moved_max_mm"] < 1e-9
        for ext in ("node", "ele", "face", "edge"):
            if os.path.exists(f"{base}.1.{ext}"):
                os.remove(f"{base}.1.{ext}")
    else:
        rec["error"] = r["stderr"][-500:] or r["stdout"][-500:]
    emit(rec), rows.append(rec)

gm = ["--iterations", "0", "--min-dihedral", "0", "--min-dihedral-goal", "0"]
if "--optimize-target" in timed([EXE, "remesh", "--help"])["stdout"]:
    gm += ["--optimize-target", "0"]  # the tet optimiser (remesh/optimize.h) off: Gmsh alone
for name, extra in (("gmsh delaunay alone", gm + ["--algorithm", "delaunay"]), ("gmsh hxt alone", gm + ["--algorithm", "hxt"]),
                    ("ecgtwin default", ["--min-dihedral", "0", *shlex.split(a.ecgtwin_args)])):
    r = timed([EXE, "remesh", "--halo", f"{H}/halo.json", "--heart", "hv.vtu", "-o", "c.vtu", "--json", "c.json", "-q", *extra],
              timeout=a.timeout)
    rec = {"step": "compare", "tool": name, "flags": " ".join(extra), "exit": r["exit"], "wall": r["wall"], "cpu": cpu(r),
           "peak_mib": r["peak_mib"]}
    if r["exit"] == 0:
        q = json.load(open("c.json"))
        v = meshio.read("c.vtu")
        T = rc.tets(v)[len(To) + len(Th):]
        rec.update(quality(v.points, T), **triangles_kept(T, tri_model), method=q["method"], meshing_seconds=q["seconds"])
        try:
            rc.check_variant(f"{H}/outer.vtu", "hv.vtu", "c.vtu", min_dihedral=0.0)
            rec["conforming"] = True
        except AssertionError as e:
            rec["conforming"] = False
            rec["error"] = str(e)
        os.remove("c.vtu")
    else:
        rec["error"] = r["stderr"]
    emit(rec), rows.append(rec)

ok = [x for x in rows if x.get("all_kept")]
peers = [x for x in ok if x["tool"] != "ecgtwin default"]
best = max(peers, key=lambda x: x["min_dihedral_deg"]) if peers else None
mine = next((x for x in ok if x["tool"] == "ecgtwin default"), None)
emit({"step": "summary", "variant": a.transform or a.variant, "boundary_triangles": int(len(tri)),
      "table": [{k: x.get(k) for k in ("tool", "wall", "cpu", "tets", "min_dihedral_deg", "all_kept")} for x in rows],
      "best_peer": best and {"tool": best["tool"], "min_dihedral_deg": best["min_dihedral_deg"]},
      "ecgtwin_at_least_best_peer": bool(mine and best and mine["min_dihedral_deg"] >= best["min_dihedral_deg"]),
      "units": {"time": "s", "memory": "MiB", "angle": "deg", "volume": "mm^3"}})
