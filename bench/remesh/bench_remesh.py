#!/usr/bin/python3
"""Remesh benchmark (issue 5), printing JSON lines:
  1. `halo` once on MODEL (time, peak memory, sphere, cut tissues);
  2. N random combined transformations within the halo's bounds (seeded), each through
     transform + remesh + the full conformity/quality check of tests/remesh/remesh_check.py:
     per variant remesh time, peak memory, halo tets, min dihedral, or refused (exit 1);
  3. on the boundary triangles of the first valid variant (the sphere + the moved heart
     surface): TetGen (`tetgen -pYq`, a separate program), Gmsh alone (Delaunay and HXT,
     `ecgtwin remesh --iterations 0`) and ecgtwin (Gmsh + CGAL): time, tets, min dihedral.
Usage: bench_remesh.py [--model /work/data/small.vtu] [--variants 200] [--work DIR]
       [--halo-args "..."]   (ECGTWIN = the binary)
"""
import argparse, json, os, shlex, subprocess, sys, time
import numpy as np

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, os.path.join(HERE, "..", "..", "tests", "remesh"))
import remesh_check as rc  # noqa: E402
import meshio  # noqa: E402

ap = argparse.ArgumentParser()
ap.add_argument("--model", default="/work/data/small.vtu")
ap.add_argument("--variants", type=int, default=200)
ap.add_argument("--work", default="/tmp/bench_remesh")
ap.add_argument("--halo-args", default="")
ap.add_argument("--max-translation", type=float, default=None)
a = ap.parse_args()
EXE = os.environ.get("ECGTWIN", "ecgtwin")
os.makedirs(a.work, exist_ok=True)
os.chdir(a.work)


def timed(cmd):
    t = time.perf_counter()
    p = subprocess.run(["/usr/bin/time", "-f", "%M", *map(str, cmd)], capture_output=True, text=True)
    dt = time.perf_counter() - t
    lines = p.stderr.strip().splitlines()
    mem = int(lines[-1]) / 1024 if lines and lines[-1].isdigit() else None
    return p, dt, mem, "\n".join(lines[:-1])


halo_args = shlex.split(a.halo_args)
p, dt, mem, err = timed([EXE, "halo", a.model, *halo_args, "-o", "h", "-q"])
if p.returncode != 0:
    print(json.dumps({"step": "halo", "exit": p.returncode, "error": err}))
    sys.exit(1)
hj = json.load(open("h/halo.json"))
print(json.dumps({"step": "halo", "seconds": dt, "peak_mib": mem, "radius": hj["radius_choice"],
                  "sphere": hj["sphere"], "cut_tissues": hj["cut_tissues"], "counts": hj["counts"],
                  "layer_min_dihedral_deg": hj["layer"]["min_dihedral_deg"]}))
subprocess.run([EXE, "axes", "h/heart.vtu", "-o", "axes.json", "-q"], check=True)
# bounds: from the halo's own choice when it chose the radius from the study bound
T = a.max_translation
if T is None:
    T = 30.0
    for i, w in enumerate(halo_args):
        if w == "--max-translation":
            T = float(halo_args[i + 1])
ROT, S = 10.0, 1.1
for i, w in enumerate(halo_args):
    if w == "--max-rotation": ROT = float(halo_args[i + 1])
    if w == "--max-scale": S = float(halo_args[i + 1])
rng = np.random.default_rng(2026)
counts = {"valid": 0, "refused": 0, "failed": 0}
times, mems, first = [], [], None
for i in range(a.variants):
    args = rc.random_move_args(rng, T, ROT, S)
    subprocess.run([EXE, "transform", "h/heart.vtu", "--axes", "axes.json", *args, "-o", f"hv{i}.vtu", "-q"], check=True)
    p, dt, mem, err = timed([EXE, "remesh", "--halo", "h/halo.json", "--heart", f"hv{i}.vtu", "-o", f"v{i}.vtu",
                             "--json", f"q{i}.json", "-q"])
    rec = {"step": "variant", "i": i, "transform": " ".join(args), "exit": p.returncode, "seconds": dt, "peak_mib": mem}
    if p.returncode == 1 and "clearance" in err:
        counts["refused"] += 1
        rec["refused"] = err
        os.remove(f"hv{i}.vtu")
    elif p.returncode == 0:
        try:
            n, dmin = rc.check_variant("h/outer.vtu", f"hv{i}.vtu", f"v{i}.vtu")
            q = json.load(open(f"q{i}.json"))
            rec.update(halo_tets=n, min_dihedral_deg=dmin, method=q["method"], remesh_seconds=q["seconds"])
            counts["valid"] += 1
            times.append(dt), mems.append(mem)
            if first is None:
                first = i
        except AssertionError as e:
            counts["failed"] += 1
            rec["failed"] = str(e)
        os.remove(f"v{i}.vtu")
        if first != i:
            os.remove(f"hv{i}.vtu")
    else:
        counts["failed"] += 1
        rec["failed"] = err
    print(json.dumps(rec), flush=True)
print(json.dumps({"step": "robustness", "variants": a.variants, **counts,
                  "remesh_seconds_median": float(np.median(times)) if times else None,
                  "remesh_seconds_max": max(times) if times else None,
                  "peak_mib_max": max(mems) if mems else None}))
if first is None:
    sys.exit(0)

# Side by side on the same boundary triangles.
o, h = meshio.read("h/outer.vtu"), meshio.read(f"hv{first}.vtu")
sphere = np.fromfile("h/sphere.nod", dtype="<i4")
To, Th = rc.tets(o), rc.tets(h)
F, own = rc.faces_of(To)
u, idx, cnt = np.unique(F, axis=0, return_index=True, return_counts=True)
bf = u[cnt == 1]
onsph = np.zeros(len(o.points), bool)
onsph[sphere] = True
SF = bf[onsph[bf].all(axis=1)]
Fh, _ = rc.faces_of(Th)
uh, ch = np.unique(Fh, axis=0, return_counts=True)
HF = uh[ch == 1]
hp = np.unique(HF)
P = np.concatenate([o.points[sphere], h.points[hp]])
sid = {int(v): i for i, v in enumerate(sphere)}
hid = {int(v): len(sphere) + i for i, v in enumerate(hp)}
tri = [[sid[int(v)] for v in f] for f in SF] + [[hid[int(v)] for v in f] for f in HF]
hole = h.points[Th[0]].mean(axis=0)
with open("b.smesh", "w") as f:
    f.write(f"{len(P)} 3 0 0\n")
    for i, x in enumerate(P):
        f.write(f"{i} {x[0]!r} {x[1]!r} {x[2]!r}\n")
    f.write(f"{len(tri)} 0\n")
    for t in tri:
        f.write(f"3 {t[0]} {t[1]} {t[2]}\n")
    f.write(f"1\n0 {hole[0]!r} {hole[1]!r} {hole[2]!r}\n0\n")
p, dt, mem, err = timed(["tetgen", "-pYqQ", "b.smesh"])
rec = {"step": "compare", "tool": "tetgen -pYq", "boundary_triangles": len(tri), "exit": p.returncode, "seconds": dt, "peak_mib": mem}
if p.returncode == 0:
    node = np.loadtxt("b.1.node", skiprows=1, comments="#")[:, 1:4]
    ele = np.loadtxt("b.1.ele", skiprows=1, comments="#", dtype=np.int64)[:, 1:5]
    ele -= 1 if ele.min() == 1 else 0
    vol = rc.signed_volume(node, ele)
    ele = np.where((vol < 0)[:, None], ele[:, [0, 1, 3, 2]], ele)
    rec.update(tets=len(ele), min_dihedral_deg=float(rc.dihedral_min(node, ele).min()),
               kept_boundary_points=bool(np.array_equal(node[:len(P)], P)))
print(json.dumps(rec), flush=True)
for name, extra in (("gmsh delaunay alone", ["--iterations", "0", "--min-dihedral-goal", "0"]), ("gmsh hxt alone", ["--iterations", "0", "--algorithm", "hxt", "--min-dihedral-goal", "0"]),
                    ("ecgtwin (gmsh delaunay + cgal)", []), ("ecgtwin (gmsh hxt + cgal)", ["--algorithm", "hxt"])):
    p, dt, mem, err = timed([EXE, "remesh", "--halo", "h/halo.json", "--heart", f"hv{first}.vtu", "-o", "c.vtu", "--json", "c.json", "-q", *extra])
    rec = {"step": "compare", "tool": name, "exit": p.returncode, "seconds": dt, "peak_mib": mem}
    if p.returncode == 0:
        q = json.load(open("c.json"))
        rec.update(tets=q["halo"]["tets"], min_dihedral_deg=q["halo"]["min_dihedral_deg"], meshing_seconds=q["seconds"],
                   method=q["method"], histogram=q["halo"]["min_dihedral_histogram"]["counts"])
    else:
        rec["error"] = err
    print(json.dumps(rec), flush=True)
