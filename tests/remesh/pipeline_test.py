"""The halo + remesh chain through the CLI on a synthetic heart-in-torso model (synthetic.py):
halo, axes, transform, remesh to VTU and openCARP; exact conformity checked on the meshio
reading; byte-identical output at 1 and 2 threads; refusal on clearance (exit 1 naming the
distance) by transform and by remesh, before any meshing, for a heart pushed through the
halo boundary; malformed inputs (exit 2/3, one line on stderr, no output)."""
import re
import json, os, sys
sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from remesh_check import run, check_variant, SRC

import synthetic
synthetic.make_model("model.vtu", n=(26, 26, 26), half=(170.0, 170.0, 170.0))
model = "model.vtu"
tiny = os.path.join(SRC, "meshes", "tiny.vtu")
HALO = ["--max-translation", "8", "--max-rotation", "10", "--max-scale", "1.05", "--margin", "2", "--clearance", "5"]
run("halo", model, *HALO, "--no-reference", "-o", "h", "-q")  # the Gmsh path (the morph: morph_test.py)
j = json.load(open("h/halo.json"))
assert j["units"]["length"] == "mm" and len(j["centre"]) == 3 and j["radius"] > 0 and j["clearance"] == 5
assert j["boundary"]["file"] == "boundary.vtp" and j["boundary"]["triangles"] > 0 and j["halo_tissues"], j
assert j["reference_clearance"]["distance"] >= 5
for f in ("outer.vtu", "heart.vtu", "outer.nod", "outer.eidx", "heart.nod", "heart.eidx", "boundary.vtp"):
    assert os.path.exists(os.path.join("h", f)), f
run("axes", "h/heart.vtu", "-o", "axes.json", "-q")
run("transform", "h/heart.vtu", "--axes", "axes.json", "--translate", "rl=5", "--rotate", "ab=8", "--scale", "1.04",
    "--halo", "h/halo.json", "--clearance", "5", "-o", "hv.vtu", "-q")
run("remesh", "--halo", "h/halo.json", "--heart", "hv.vtu", "-o", "v1.vtu", "--json", "q.json", "--threads", "1", "-q")
# Byte identity at 1 and 2 threads on the default path (Gmsh Delaunay + the optimiser; the
# HXT fallback, not byte-deterministic, is off by default).
run("remesh", "--halo", "h/halo.json", "--heart", "hv.vtu", "-o", "d2.vtu", "--json", "q2.json", "--threads", "2", "-q")
assert open("v1.vtu", "rb").read() == open("d2.vtu", "rb").read(), "output differs between 1 and 2 threads"
q = json.load(open("q.json"))
assert q["method"] == "gmsh delaunay + optimize", q["method"]
opt = [c for c in q["candidates"] if c["name"] == q["method"]][0]["optimizer"]
assert opt["min_dihedral_after_deg"] >= opt["min_dihedral_before_deg"] and opt["passes"] >= 1, opt
assert q["units"]["length"] == "mm"
n, dmin = check_variant("h/outer.vtu", "hv.vtu", "v1.vtu")
assert n == q["halo"]["tets"] and abs(dmin - q["halo"]["min_dihedral_deg"]) < 1e-9, (n, dmin, q["halo"])
print(f"halo {n} tets, min dihedral {dmin:.2f} deg, {q['method']}, {q['seconds']['total']:.2f} s")
# the optimiser's bound (cooperative, in process): no pass is started after it, so the Gmsh mesh
# comes back unchanged; below the floor the variant is refused with one line, nothing written
run("remesh", "--halo", "h/halo.json", "--heart", "hv.vtu", "-o", "t.vtu", "--json", "qt.json", "--optimize-seconds", "1e-9",
    "--min-dihedral", "0", "-q")
qt = json.load(open("qt.json"))
c0, c1 = qt["candidates"][:2]
assert c1["name"] == "gmsh delaunay + optimize" and c1["optimizer"]["passes"] == 0, qt["candidates"]
assert c1["min_dihedral_deg"] == c0["min_dihedral_deg"] == qt["halo"]["min_dihedral_deg"] and c1["tets"] == c0["tets"], qt["candidates"]
p = run("remesh", "--halo", "h/halo.json", "--heart", "hv.vtu", "-o", "t2.vtu", "--optimize-seconds", "1e-9",
        "--min-dihedral", str(qt["halo"]["min_dihedral_deg"] + 0.5), expect=1)
assert "below --min-dihedral" in p.stderr and p.stderr.count("\n") == 1 and not os.path.exists("t2.vtu"), p.stderr
# openCARP output, readable by our own reader
run("remesh", "--halo", "h/halo.json", "--heart", "hv.vtu", "-o", "v.elem", "-q")
for ext in ("elem", "pts", "lon"):
    assert os.path.exists("v." + ext), ext
info = json.loads(run("info", "v.elem", "--json").stdout)
assert "tets" in json.dumps(info)
# refusal: a heart pushed through the halo boundary (transform without --halo does not check)
for f in ("far.vtu", "far_v.vtu", "far_q.json", "b.vtu", "floor.vtu"):
    if os.path.exists(f):
        os.remove(f)
for shift, what in (("rl=60", "crossed"), ("rl=400", "outside")):
    p = run("transform", "h/heart.vtu", "--axes", "axes.json", "--translate", shift, "--halo", "h/halo.json", "-o", "far.vtu", expect=1)
    assert "transform: clearance" in p.stderr and p.stderr.count("\n") == 1, p.stderr
    assert not os.path.exists("far.vtu")
    run("transform", "h/heart.vtu", "--axes", "axes.json", "--translate", shift, "-o", "far.vtu", "-q")
    p = run("remesh", "--halo", "h/halo.json", "--heart", "far.vtu", "-o", "far_v.vtu", "--json", "far_q.json", expect=1)
    m = re.search(r"remesh: clearance (-?[0-9.]+) mm to the halo boundary \(([a-z ]+)", p.stderr)
    assert m and what in m.group(2) and p.stderr.count("\n") == 1, p.stderr
    assert (float(m.group(1)) == 0) == (what == "crossed") and float(m.group(1)) <= 0, p.stderr
    assert not os.path.exists("far_v.vtu") and not os.path.exists("far_q.json")
    os.remove("far.vtu")
# refusal: a quality floor no tetrahedral mesh can meet (every tet has a dihedral <= 70.53 deg)
p = run("remesh", "--halo", "h/halo.json", "--heart", "hv.vtu", "-o", "floor.vtu", "--min-dihedral", "71", expect=1)
assert "below --min-dihedral" in p.stderr and p.stderr.count("\n") == 1, p.stderr
assert not os.path.exists("floor.vtu")
# malformed inputs
open("bad.json", "w").write("{not json")
p = run("remesh", "--halo", "bad.json", "--heart", "hv.vtu", "-o", "b.vtu", expect=3)
assert p.stderr.count("\n") == 1 and "bad.json" in p.stderr, p.stderr
p = run("remesh", "--halo", "h/halo.json", "--heart", "missing.vtu", "-o", "b.vtu", expect=3)
assert p.stderr.count("\n") == 1, p.stderr
p = run("remesh", "--halo", "h/halo.json", "--heart", "h/outer.vtu", "-o", "b.vtu", expect=2)
assert p.stderr.count("\n") == 1 and "connectivity" in p.stderr, p.stderr
run("remesh", "--heart", "hv.vtu", "-o", "b.vtu", expect=2)
json.dump({"units": {"length": "mm"}, "centre": [0, 0, 0], "radius": 50}, open("short.json", "w"))
p = run("remesh", "--halo", "short.json", "--heart", "hv.vtu", "-o", "b.vtu", expect=3)
assert p.stderr.count("\n") == 1 and "clearance" in p.stderr, p.stderr
p = run("halo", model, "--keep-tissues", "torso", "-o", "h2", expect=1)  # the heart touches a kept tissue
assert "heart" in p.stderr and p.stderr.count("\n") == 1, p.stderr
assert not os.path.exists("h2/halo.json")
if os.path.exists(tiny):  # the study's default ball on the sample: made, or refused in one line
    p = run("halo", tiny, "-o", "h3", expect=None)
    assert p.returncode == 0 or (p.returncode == 1 and p.stderr.count("\n") == 1), p.stderr
assert not os.path.exists("b.vtu")
print("ok")
