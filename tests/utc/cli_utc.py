"""CLI tests of `ecgtwin utc` and `ecgtwin electrodes` on a synthetic torso written as an
ASCII VTP: outputs exist with units, z/phi as the analytic torso expects (z = h/height on
flat rims, phi = 0 on the anterior midline), electrodes on the skin, perturbation
manifest, byte-identical results at 1 and 2 threads, and bad input (hole, unknown
electrode, electrode off the torso) refused with exit 1 or 3 naming it."""
import json
import math
import os
import subprocess
import sys

EXE = os.environ["ECGTWIN"]
A, B, H, RINGS, SEG = 160.0, 110.0, 420.0, 43, 96


def torso(hole=False):
    pts = []
    for i in range(RINGS):
        for j in range(SEG):
            th = 2 * math.pi * j / SEG
            d = math.remainder(th - math.pi, 2 * math.pi)
            f = 1 - 0.3 * math.exp(-d * d / 0.22 ** 2)
            pts.append((A * f * math.sin(th), B * f * math.cos(th), H * i / (RINGS - 1)))
    tris = []
    for i in range(RINGS - 1):
        for j in range(SEG):
            a, b = i * SEG + j, i * SEG + (j + 1) % SEG
            if hole and i == 20 and j in (0, 1, SEG - 1):
                continue
            tris += [(a, a + SEG, b), (b, a + SEG, b + SEG)]
    return pts, tris


def write_vtp(path, pts, tris):
    with open(path, "w") as f:
        f.write('<?xml version="1.0"?>\n<VTKFile type="PolyData" version="0.1" byte_order="LittleEndian">\n')
        f.write(f'<PolyData><Piece NumberOfPoints="{len(pts)}" NumberOfPolys="{len(tris)}">\n')
        f.write('<Points><DataArray type="Float64" NumberOfComponents="3" format="ascii">\n')
        f.write("\n".join(f"{x!r} {y!r} {z!r}" for x, y, z in pts))
        f.write('\n</DataArray></Points>\n<Polys>\n<DataArray type="Int64" Name="connectivity" format="ascii">\n')
        f.write("\n".join(f"{a} {b} {c}" for a, b, c in tris))
        f.write('\n</DataArray>\n<DataArray type="Int64" Name="offsets" format="ascii">\n')
        f.write(" ".join(str(3 * (k + 1)) for k in range(len(tris))))
        f.write("\n</DataArray>\n</Polys>\n</Piece></PolyData></VTKFile>\n")


def run(*args, rc=0, err=None):
    p = subprocess.run([EXE, *args], capture_output=True, text=True)
    assert p.returncode == rc, f"{args}: exit {p.returncode}, stderr {p.stderr!r}"
    if err is None:
        assert p.stderr == "", f"{args}: unexpected stderr {p.stderr!r}"
    else:
        lines = p.stderr.strip().splitlines()
        # One line naming the problem (CLI11 adds "Run with --help" to usage errors).
        assert (len(lines) == 1 or rc == 2) and err in lines[0], f"{args}: stderr {p.stderr!r} lacks {err!r}"
    return p


def point_array(path, name):
    import vtk
    from vtk.util.numpy_support import vtk_to_numpy
    r = vtk.vtkXMLPolyDataReader()
    r.SetFileName(path)
    r.Update()
    return vtk_to_numpy(r.GetOutput().GetPointData().GetArray(name))


def main():
    pts, tris = torso()
    write_vtp("torso.vtp", pts, tris)
    run("utc", "torso.vtp", "-o", "utc.vtp", "-q", "--threads", "2")
    run("utc", "torso.vtp", "-o", "utc1.vtp", "--frame", "utc.json", "-q", "--threads", "1")
    assert open("utc.vtp", "rb").read() == open("utc1.vtp", "rb").read(), "thread count changed utc.vtp"
    frame = json.load(open("utc.json"))
    assert frame["units"]["length"] == "mm" and abs(frame["h1_mm"] - H) < 1e-9, frame["h1_mm"]
    z, phi = point_array("utc.vtp", "z"), point_array("utc.vtp", "phi")
    for i in range(RINGS):
        assert abs(z[i * SEG] - i / (RINGS - 1)) < 1e-12
        assert abs(phi[i * SEG]) < 1e-9 and abs(phi[i * SEG + SEG // 2] + 1) < 1e-9
        assert phi[i * SEG + SEG // 4] > 0  # subject's left = +x

    run("electrodes", "utc.vtp", "-o", "el.json", "--vtx", "el.vtx", "--grid", "4", "-q")
    el = json.load(open("el.json"))
    assert "units" in el and [e["name"] for e in el["electrodes"]] == \
        ["R", "L", "F", "V1", "V2", "V3", "V4", "V5", "V6"]
    for e in el["electrodes"]:
        x, y, zz = e["xyz"]
        node = pts[e["node"]]
        assert math.dist(node, e["xyz"]) < 15, e
        assert 0 <= e["utc"]["z"] <= 1 and -1 <= e["utc"]["phi"] < 1
    vtx = open("el.vtx").read().split()
    assert vtx[:2] == ["9", "extra"] and [int(v) for v in vtx[2:]] == [e["node"] for e in el["electrodes"]]
    grid = json.load(open("el_grid.json"))
    assert len(grid["electrodes"]) == 32 and grid["grid"]["rows"] == 4

    # Perturbations moving every electrode in full need them within [0.2, 0.8]: a precordial layout.
    chest = {"units": "none", "electrodes": [e for e in el["electrodes"] if e["name"].startswith("V")]}
    json.dump(chest, open("chest.json", "w"))
    for threads in ("1", "2"):
        run("electrodes", "utc.vtp", "--layout", "chest.json", "-o", f"p{threads}.json", "--perturb",
            "--steps", "2", "--manifest", f"m{threads}.json", "--threads", threads, "-q")
    m = json.load(open("m1.json"))
    assert "units" in m and len(m["perturbations"]) == 10
    for s in m["perturbations"]:
        d = s["displacement_mm"]
        if s["id"].startswith("v1v4up"):
            assert d["V5"] == 0 and d["V6"] == 0 and d["V1"] > 5, s
        else:
            assert min(d.values()) > 5, s
        assert os.path.exists(s["file"]), s
    si = next(s for s in m["perturbations"] if s["id"] == "si+0.200")
    assert abs(si["displacement_mm"]["V1"] - 0.2 * H) < 1e-6, si
    assert open("p1_si+0.200.json").read().replace("p1", "") == open("p2_si+0.200.json").read().replace("p2", "")

    # The standard layout with only the chest electrodes moved; an unknown name is refused.
    run("electrodes", "utc.vtp", "-o", "std.json", "--perturb", "--perturb-only", "V1,V2,V3,V4,V5,V6", "-q")
    m = json.load(open("std_manifest.json"))
    assert all(s["displacement_mm"]["R"] == 0 and s["displacement_mm"]["V6"] > 0
               for s in m["perturbations"] if not s["id"].startswith("v1v4up"))
    run("electrodes", "utc.vtp", "-o", "bad.json", "--perturb", "--perturb-only", "V1,X9", rc=2, err="X9")

    # The full standard layout: R, L (+20% SI) and F (-20% SI) are placed at the band ends,
    # with a warning naming them; --no-clip refuses instead, naming R.
    r = subprocess.run([EXE, "electrodes", "utc.vtp", "-o", "full.json", "--perturb", "--steps", "2"],
                       capture_output=True, text=True)
    assert r.returncode == 0, r.stderr
    assert "warning: electrode R under perturbation si+0.200" in r.stderr, r.stderr
    assert "warning: electrode F under perturbation si-0.200" in r.stderr, r.stderr
    m = json.load(open("full_manifest.json"))
    clipped = {s["id"]: s["clipped"] for s in m["perturbations"]}
    assert clipped["si+0.200"] == ["R", "L"] and clipped["si-0.200"] == ["F"] and clipped["circ+0.100"] == [], clipped
    assert all(min(s["displacement_mm"].values()) > 5 for s in m["perturbations"] if not s["id"].startswith("v1v4up"))

    # Bad input.
    run("electrodes", "utc.vtp", "-o", "bad.json", "--perturb", "--no-clip", rc=1, err="electrode R")
    json.dump({"electrodes": [{"name": "V13", "utc": {"z": 0.5, "phi": 0}}]}, open("v13.json", "w"))
    run("electrodes", "utc.vtp", "--layout", "v13.json", "-o", "bad.json", rc=3, err="V13")
    json.dump({"electrodes": [{"name": "V1", "utc": {"z": 1.2, "phi": 0}}]}, open("off.json", "w"))
    run("electrodes", "utc.vtp", "--layout", "off.json", "-o", "bad.json", rc=1, err="electrode V1")
    assert not os.path.exists("bad.json")
    pts, tris = torso(hole=True)
    write_vtp("holed.vtp", pts, tris)
    run("utc", "holed.vtp", "-o", "holed_utc.vtp", rc=1, err="hole")
    assert not os.path.exists("holed_utc.vtp")
    run("utc", "torso.vtp", "-o", "x.vtp", "--si", "0,1,0", rc=2, err="parallel")
    run("utc", "missing.vtp", "-o", "x.vtp", rc=3, err="missing.vtp")
    print("ok")


if __name__ == "__main__":
    sys.exit(main())
