#!/usr/bin/python3
"""The study's 14-variant plan on a sample model with each variant's clearance, twice:
to a halo sphere chosen like `ecgtwin halo` chooses it (centred at the heart's centroid,
radius = 1.1 x heart extent + 30 mm + rotation chord 2 sin(5 deg) x 1.1 x LV offset +
2 x heart-surface mean edge + 5 mm margin) and to the model's skin and organ surfaces.

usage: study_clearance.py ECGTWIN MODEL.vtu [WORKDIR]   (prints a Markdown table + JSON)
"""
import json
import math
import os
import subprocess
import sys
import time

import meshio
import numpy as np

exe, model = sys.argv[1], os.path.abspath(sys.argv[2])
work = sys.argv[3] if len(sys.argv) > 3 else "."
os.makedirs(work, exist_ok=True)
os.chdir(work)


def run(*args):
    t0 = time.perf_counter()
    p = subprocess.run([exe, *args], capture_output=True, text=True)
    if p.returncode != 0:
        sys.exit(f"{args}: exit {p.returncode}\n{p.stderr}")
    return time.perf_counter() - t0


run("axes", model, "-o", "axes.json", "-q")
axes = json.load(open("axes.json"))
m = meshio.read(model)
tet = m.cells_dict["tetra"]
tag = next(np.asarray(v["tetra"]) for k, v in m.cell_data_dict.items() if k.lower().startswith("tag"))
heart = np.isin(tag, [1, 2, 3, 14])
X = m.points[tet[heart]]
vol = np.abs(np.einsum("ij,ij->i", X[:, 1] - X[:, 0], np.cross(X[:, 2] - X[:, 0], X[:, 3] - X[:, 0]))) / 6
centre = (vol[:, None] * X.mean(1)).sum(0) / vol.sum()
extent = np.linalg.norm(m.points[np.unique(tet[heart])] - centre, axis=1).max()
lv_offset = np.linalg.norm(np.array(axes["origin"]) - centre)
# heart surface mean edge: faces of heart tets not shared with another heart tet
faces = np.sort(np.concatenate([tet[heart][:, [1, 2, 3]], tet[heart][:, [0, 2, 3]],
                                tet[heart][:, [0, 1, 3]], tet[heart][:, [0, 1, 2]]]), axis=1)
u, c = np.unique(faces, axis=0, return_counts=True)
F = u[c == 1]
E = np.concatenate([F[:, [0, 1]], F[:, [1, 2]], F[:, [2, 0]]])
edge = np.linalg.norm(m.points[E[:, 0]] - m.points[E[:, 1]], axis=1).mean()
radius = 1.1 * extent + 30 + 2 * math.sin(math.radians(5)) * 1.1 * lv_offset + 2 * edge + 5
halo = ",".join(f"{x:.6f}" for x in centre)
t_halo = run("cohort", "--axes", "axes.json", "--heart", model, "--halo-centre", halo,
             "--halo-radius", f"{radius:.6f}", "--clearance", "0", "-o", "halo_plan.json", "-q")
t_torso = run("cohort", "--axes", "axes.json", "--heart", model, "--against", model,
              "--clearance", "0", "-o", "torso_plan.json", "-q")
hp, tp = json.load(open("halo_plan.json")), json.load(open("torso_plan.json"))
print(f"model {model}: heart centroid {centre.round(2).tolist()} mm, extent {extent:.1f} mm, "
      f"LV offset {lv_offset:.1f} mm, surface mean edge {edge:.2f} mm -> halo radius {radius:.1f} mm")
print(f"cohort wall time: halo {t_halo:.2f} s, torso surfaces {t_torso:.2f} s (whole verb: read + plan)")
print("| variant | halo clearance (mm) | torso-surface clearance (mm) | closest torso obstacle |")
print("|---|---|---|---|")
rows = []
for a, b in zip(hp["variants"], tp["variants"]):
    assert a["name"] == b["name"]
    rows.append({"name": a["name"], "halo_mm": a["clearance_mm"], "torso_mm": b["clearance_mm"],
                 "torso_obstacle": b["closest"]["obstacle"]})
    print(f'| {a["name"]} | {a["clearance_mm"]:.2f} | {b["clearance_mm"]:.2f} | {b["closest"]["obstacle"]} |')
print(json.dumps({"units": {"length": "mm"}, "halo": {"centre": centre.tolist(), "radius": radius},
                  "variants": rows}))
