#!/usr/bin/env python3
"""CLI tests of `ecgtwin eikonal`: a run on a small block (activation vs the exact
isotropic solution |x - x0| / v with the default factored scheme and with
`--scheme plain`, .dat beside the VTU, byte-identical at 1 and 2 threads),
and bad input with its exit code and one clear stderr line: stimulus node out of range,
zero and negative velocity, missing fibres, an unreached region, usage errors."""
import json
import os
import subprocess
import sys

import meshio
import numpy as np

EXE = os.environ["ECGTWIN"]
FAILS = []


def block(n, size, tag_of=None, fibres=True):
    """Kuhn-split block (6 tets per cube), tag per tet from its centroid."""
    g = np.linspace(0.0, size, n + 1)
    z, y, x = np.meshgrid(g, g, g, indexing="ij")
    pts = np.c_[x.ravel(), y.ravel(), z.ravel()]
    pid = lambda i, j, k: i + (n + 1) * (j + (n + 1) * k)
    tets = []
    perms = [(1, 2, 4), (1, 4, 2), (2, 1, 4), (2, 4, 1), (4, 1, 2), (4, 2, 1)]
    for k in range(n):
        for j in range(n):
            for i in range(n):
                c = lambda b: pid(i + (b & 1), j + ((b >> 1) & 1), k + ((b >> 2) & 1))
                for p in perms:
                    v = [c(0), c(p[0]), c(p[0] | p[1]), c(7)]
                    a, b2, d = (pts[v[q]] - pts[v[0]] for q in (1, 2, 3))
                    if np.dot(a, np.cross(b2, d)) < 0:
                        v[2], v[3] = v[3], v[2]
                    tets.append(v)
    tets = np.array(tets, dtype=np.int64)
    cent = pts[tets].mean(axis=1)
    tag = np.array([tag_of(c) if tag_of else 1 for c in cent], dtype=np.int32)
    cd = {"tag": [tag]}
    if fibres:
        cd["fibre"] = [np.tile([1.0, 0.0, 0.0], (len(tets), 1))]
        cd["sheet"] = [np.tile([0.0, 1.0, 0.0], (len(tets), 1))]
    return meshio.Mesh(pts, [("tetra", tets)], cell_data=cd)


def run(name, args, code, stderr_re=None):
    p = subprocess.run([EXE] + args, capture_output=True, text=True)
    ok = p.returncode == code
    lines = [l for l in p.stderr.splitlines() if l.strip()]
    if stderr_re is not None:
        ok = ok and len(lines) == 1 and stderr_re in lines[0]
    if not ok:
        FAILS.append(f"{name}: exit {p.returncode} (want {code}), stderr {p.stderr!r}")
    return p


def write_json(path, obj):
    with open(path, "w") as f:
        json.dump(obj, f)


n, size = 8, 8.0
block(n, size).write("block.vtu")
block(n, size, fibres=False).write("nofibre.vtu")
block(n, size, tag_of=lambda c: 2 if 3 < c[0] < 5 else 1).write("slab.vtu")
write_json("stim.json", {"units": {"onset_ms": "ms"}, "sites": [{"name": "corner", "onset_ms": 0.0, "nodes": [0]}]})
write_json("far.json", {"sites": [{"name": "apex", "onset_ms": 0.0, "nodes": [99999]}]})
write_json("iso.json", {"units": "m/s", "tissues": {"myocardium": {"fibre": 1.0, "sheet": 1.0, "normal": 1.0}}})
write_json("zero.json", {"units": "m/s", "tissues": {"myocardium": {"fibre": 0.6, "sheet": 0.0, "normal": 0.2}}})
write_json("neg.json", {"units": "m/s", "tissues": {"myocardium": {"fibre": -0.6, "sheet": 0.4, "normal": 0.2}}})

# A good run: isotropic 1 m/s from a corner, so T = |x| (ms = mm / (mm/ms)).
run("ok", ["eikonal", "block.vtu", "--stimuli", "stim.json", "--cv", "iso.json", "-o", "act.vtu",
           "--dat", "act.dat", "--threads", "1", "-q"], 0)
if os.path.exists("act.vtu"):
    m = meshio.read("act.vtu")
    t = np.asarray(m.point_data["activation"]).ravel()
    exact = np.linalg.norm(m.points, axis=1)
    rel = (t[1:] - exact[1:]) / exact[1:]
    if not (rel.min() > -1e-9 and rel.max() < 0.01):  # factored: T0 = |x| is the exact solution
        FAILS.append(f"ok: relative error {rel.min()}..{rel.max()} outside [0, 0.01)")
    run("plain", ["eikonal", "block.vtu", "--stimuli", "stim.json", "--cv", "iso.json", "-o", "act_plain.vtu",
                  "--scheme", "plain", "-q"], 0)
    if os.path.exists("act_plain.vtu"):
        tp = np.asarray(meshio.read("act_plain.vtu").point_data["activation"]).ravel()
        relp = (tp[1:] - exact[1:]) / exact[1:]
        if not (relp.min() > -1e-9 and relp.max() < 0.1 and relp.max() > 2 * rel.max()):
            FAILS.append(f"plain: relative error {relp.min()}..{relp.max()} (factored max {rel.max()})")
    dat = np.loadtxt("act.dat")
    if dat.shape != t.shape or np.abs(dat - t).max() > 1e-6:
        FAILS.append("ok: .dat differs from the VTU point data")
run("threads2", ["eikonal", "block.vtu", "--stimuli", "stim.json", "--cv", "iso.json", "-o", "act2.vtu",
                 "--dat", "act2.dat", "--threads", "2", "-q"], 0)
if os.path.exists("act2.dat") and open("act.dat", "rb").read() != open("act2.dat", "rb").read():
    FAILS.append("threads: .dat differs between 1 and 2 threads")
p = run("json", ["eikonal", "block.vtu", "--stimuli", "stim.json", "--cv", "iso.json", "-o", "act3.vtu", "--json", "-q"], 0)
if p.returncode == 0:
    j = json.loads(p.stdout)
    if j["last_node"] != (n + 1) ** 3 - 1 or abs(j["total_ms"] - size * 3 ** 0.5) > 0.1 * size * 3 ** 0.5:
        FAILS.append(f"json: last node {j['last_node']}, total {j['total_ms']} ms")
    if j["last_region"] != "myocardium" or "units" not in j or j.get("scheme") != "factored":
        FAILS.append(f"json: {j}")

# Bad input.
write_json("typo.json", {"sites": [{"name": "corner", "onset_ms": 0.0, "nodes": [0], "raduis": 2}]})
run("unknown_key", ["eikonal", "block.vtu", "--stimuli", "typo.json", "-o", "x.vtu"], 3, "typo.json: sites[0].raduis: unknown key")
run("node_out_of_range", ["eikonal", "block.vtu", "--stimuli", "far.json", "-o", "x.vtu"], 3, "node 99999 out of range")
run("zero_velocity", ["eikonal", "block.vtu", "--stimuli", "stim.json", "--cv", "zero.json", "-o", "x.vtu"], 3,
    "tissues.myocardium.sheet")
run("negative_velocity", ["eikonal", "block.vtu", "--stimuli", "stim.json", "--cv", "neg.json", "-o", "x.vtu"], 3,
    "must be positive")
run("missing_fibres", ["eikonal", "nofibre.vtu", "--stimuli", "stim.json", "-o", "x.vtu"], 3, "nofibre.vtu")
run("unreached", ["eikonal", "slab.vtu", "--stimuli", "stim.json", "--cv", "iso.json", "-o", "x.vtu"], 1,
    "no stimulus reaches")
run("allow_unreached", ["eikonal", "slab.vtu", "--stimuli", "stim.json", "--cv", "iso.json", "-o", "slab_act.vtu",
                        "--allow-unreached", "-q"], 0)
if os.path.exists("slab_act.vtu"):
    t = np.asarray(meshio.read("slab_act.vtu").point_data["activation"]).ravel()
    x = meshio.read("slab_act.vtu").points[:, 0]
    if not (np.isnan(t[x > 4.5]).all() and np.isfinite(t[x < 3.5]).all()):
        FAILS.append("allow_unreached: expected NaN beyond the passive slab, finite before it")
run("missing_stimuli_flag", ["eikonal", "block.vtu", "-o", "x.vtu"], 2)
run("bad_scheme", ["eikonal", "block.vtu", "--stimuli", "stim.json", "-o", "x.vtu", "--scheme", "fast"], 2)
run("bad_flag", ["eikonal", "block.vtu", "--stimuli", "stim.json", "-o", "x.vtu", "--no-such"], 2)
if os.path.exists("x.vtu"):
    FAILS.append("a failed run left x.vtu behind")

for f in FAILS:
    print("FAIL", f)
sys.exit(1 if FAILS else 0)
