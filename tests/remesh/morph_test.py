"""The morph path of `ecgtwin remesh` (remesh/morph.h) through the CLI on the synthetic
heart-in-torso model (synthetic.py; the committed sample meshes/tiny.vtu has no room for a
halo): `halo` builds the reference halo mesh (reference.bin, named in halo.json); `remesh`
(default --initial auto) morphs it: every hard requirement of remesh_check (exact conformity
by ids, each interface triangle once, no inverted/flat tet, >= 12 deg, tags/fibres/data) and
byte identity at 1 and 2 threads; a large translation (30 mm, most of the gap) that needs
several fractions; the fallback to Gmsh when the morph cannot reach the end (a one-solve step
budget), reported in quality.json; --initial morph refusing in one line instead; a reference of
another halo folder and a truncated one (exit 3, one line naming reference.bin); a folder
built with --no-reference (auto = Gmsh; --initial morph = exit 2)."""
import json, os, shutil, sys
sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from remesh_check import run, check_variant

import synthetic
synthetic.make_model("model.vtu", n=(26, 26, 26), half=(170.0, 170.0, 170.0))
HALO = ["--max-translation", "30", "--max-rotation", "10", "--max-scale", "1.05", "--margin", "2", "--clearance", "5"]
run("halo", "model.vtu", *HALO, "-o", "h", "-q")
j = json.load(open("h/halo.json"))
ref = j["reference"]
assert j["files"]["reference"] == "reference.bin" and os.path.exists("h/reference.bin"), j["files"]
assert ref["tets"] > 0 and ref["min_dihedral_deg"] >= 12 and ref["method"].startswith("gmsh"), ref
assert ref["heart_triangles"] > 0 and ref["heart_tags"] > 0, ref  # format 2: the heart surface is stored too
assert os.path.getsize("h/reference.bin") == 16 + 48 + 4 * (ref["boundary_points"] + ref["heart_surface_points"]) + 24 * ref["points"] + \
    16 * ref["tets"] + 4 * ref["heart_tags"] + 12 * ref["heart_triangles"]
assert open("h/reference.bin", "rb").read(16) == b"ECGTWIN-HALOREF2"
run("axes", "h/heart.vtu", "-o", "axes.json", "-q")


def quality(path):
    q = json.load(open(path))
    assert q["units"]["length"] == "mm"
    return q


# a combined move: morphed, valid, byte-identical at 1 and 2 threads
run("transform", "h/heart.vtu", "--axes", "axes.json", "--translate", "rl=6", "--rotate", "ab=8", "--scale", "1.04", "-o", "hv.vtu", "-q")
run("remesh", "--halo", "h/halo.json", "--heart", "hv.vtu", "-o", "v1.vtu", "--json", "q1.json", "--threads", "1", "-q")
run("remesh", "--halo", "h/halo.json", "--heart", "hv.vtu", "-o", "v2.vtu", "--json", "q2.json", "--threads", "2", "-q")
assert open("v1.vtu", "rb").read() == open("v2.vtu", "rb").read(), "morph output differs between 1 and 2 threads"
q = quality("q1.json")
assert q["method"] == "morph + optimize", q["method"]
assert q["candidates"][0]["name"] == "morph" and "failed" not in q["candidates"][0], q["candidates"]
assert q["morph"]["steps"] >= 1 and q["morph"]["fractions"][-1] == 1.0, q["morph"]
n, dmin = check_variant("h/outer.vtu", "hv.vtu", "v1.vtu")
assert n == q["halo"]["tets"] and abs(dmin - q["halo"]["min_dihedral_deg"]) < 1e-9, (n, dmin, q["halo"])
print(f"combined: halo {n} tets, min dihedral {dmin:.2f} deg, {q['morph']['steps']} step(s)")

# a large translation: most of the heart-to-boundary gap in one go inverts, so it takes fractions
run("transform", "h/heart.vtu", "--axes", "axes.json", "--translate", "rl=30", "-o", "far.vtu", "-q")
run("remesh", "--halo", "h/halo.json", "--heart", "far.vtu", "-o", "vf.vtu", "--json", "qf.json", "-q")
qf = quality("qf.json")
m = qf["morph"]
assert qf["method"] == "morph + optimize" and m["steps"] >= 2 and m["solves"] == m["steps"], m
assert m["fractions"] == sorted(m["fractions"]) and m["fractions"][-1] == 1.0 and min(m["step_min_dihedral_deg"]) >= 4, m
n, dmin = check_variant("h/outer.vtu", "far.vtu", "vf.vtu")
print(f"rl=30: halo {n} tets, min dihedral {dmin:.2f} deg, {m['steps']} steps in {m['solves']} solves, fractions {m['fractions']}")

# the same with a budget of one solve: the morph fails and Gmsh takes over (auto), reported
run("remesh", "--halo", "h/halo.json", "--heart", "far.vtu", "-o", "vg.vtu", "--json", "qg.json", "--morph-steps", "1", "-q")
qg = quality("qg.json")
assert qg["method"].startswith("gmsh delaunay + optimize (morph failed: morph: step budget of 1 solves"), qg["method"]
assert "step budget" in qg["candidates"][0]["failed"] and qg["candidates"][1]["name"] == "gmsh delaunay", qg["candidates"]
check_variant("h/outer.vtu", "far.vtu", "vg.vtu")
# ... and with --initial morph it is refused in one line, nothing written
p = run("remesh", "--halo", "h/halo.json", "--heart", "far.vtu", "-o", "vm.vtu", "--morph-steps", "1", "--initial", "morph", expect=1)
assert "step budget" in p.stderr and p.stderr.count("\n") == 1 and not os.path.exists("vm.vtu"), p.stderr
# --initial gmsh ignores the reference
run("remesh", "--halo", "h/halo.json", "--heart", "hv.vtu", "-o", "vgm.vtu", "--json", "qgm.json", "--initial", "gmsh", "-q")
assert quality("qgm.json")["method"] == "gmsh delaunay + optimize" and "morph" not in quality("qgm.json")

# a reference that does not match: another halo folder's (another ball: other boundary points),
# and a truncated file; exit 3 with one line naming the file, nothing written
run("halo", "model.vtu", *HALO[:-4], "--margin", "6", "--clearance", "5", "-o", "h2", "-q")
shutil.rmtree("hx", ignore_errors=True)
shutil.copytree("h", "hx")
shutil.copy("h2/reference.bin", "hx/reference.bin")
p = run("remesh", "--halo", "hx/halo.json", "--heart", "hv.vtu", "-o", "bad.vtu", expect=3)
assert "reference.bin" in p.stderr and "halo boundary points" in p.stderr and p.stderr.count("\n") == 1, p.stderr
open("hx/reference.bin", "r+b").truncate(1000)
p = run("remesh", "--halo", "hx/halo.json", "--heart", "hv.vtu", "-o", "bad.vtu", expect=3)
assert "reference.bin" in p.stderr and p.stderr.count("\n") == 1, p.stderr
assert not os.path.exists("bad.vtu")

# a folder without a reference: auto is Gmsh, --initial morph a usage error
run("halo", "model.vtu", *HALO, "--no-reference", "-o", "h3", "-q")
assert not os.path.exists("h3/reference.bin") and "reference" not in json.load(open("h3/halo.json"))
run("remesh", "--halo", "h3/halo.json", "--heart", "hv.vtu", "-o", "v3.vtu", "--json", "q3.json", "-q")
assert quality("q3.json")["method"] == "gmsh delaunay + optimize"
p = run("remesh", "--halo", "h3/halo.json", "--heart", "hv.vtu", "-o", "bad.vtu", "--initial", "morph", expect=2)
assert "reference" in p.stderr and p.stderr.count("\n") == 1 and not os.path.exists("bad.vtu"), p.stderr
print("ok")
