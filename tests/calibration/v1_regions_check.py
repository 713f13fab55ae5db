"""bench/calibration/v1_regions.py, the region split of a lead's T wave that
docs/calibration.md ("Which region sets V1's T wave") reports, checked on the tiny model
with its committed HR06004 calibration and an LV-RV APD difference (so that every APD
term and all three coordinates enter):
- its V_m integral through the lead weights (Python, its own copy of the AP template and
  of the apico-basal and LV-RV coordinates) equals the integral of `ecgtwin ecg`'s trace
  over the same window, for every lead (relative 1e-6 of the lead's mean |area|): a port
  that drifts from the C++ coordinates or template fails;
- the three regions partition the heart's nodes;
- the transmural coordinate zeroed in one region and the mesh rewritten (the road of the
  script's part 3) gives `ecgtwin ecg` the areas of the Python integral with that region's
  transmural term removed (same tolerance), and changes them."""
import importlib.util
import json
import os

import meshio
import numpy as np

from self_fit_steps import LEADS, ecg, exe, lead_field, model, run, src, write

spec = importlib.util.spec_from_file_location("v1_regions", os.path.join(src, "bench", "calibration", "v1_regions.py"))
vr = importlib.util.module_from_spec(spec)
spec.loader.exec_module(vr)

cal = os.path.join(src, "meshes", "tiny_HR06004")
lead_field()
with open(cal + "_ap.json") as f:
    ap = {**vr.DEFAULT_AP, **json.load(f), "lvrv_ms": 20.0}
ap["units"]["lvrv_ms"] = "ms"
write("ap.json", ap)
run(exe, "eikonal", model, "--stimuli", cal + "_stimuli.json", "--cv", cal + "_cv.json", "-o", "act.vtu", "-q")
dt = 0.5
run(exe, "ecg", "--weights", "lf.json", "--activation", "act.vtu", "--ap", "ap.json", "--dt", str(dt), "-o",
    "ecg.csv", "-q")

mesh = meshio.read(model)
heart, leads = vr.lead_weights("lf.json")
act = meshio.read("act.vtu").point_data["activation"]
T = act[heart]
e = mesh.point_data["transmural"][heart].astype(float)
e[e < 0] = np.nan
z = vr.apicobasal(mesh.points, act)[heart]
v = vr.ventricle(mesh, vr.DEFAULT_TAGS)[heart]
terms = vr.apd_terms(ap, T, e, z, v)
apd = ap["apd0"] + sum(terms.values())
t0 = np.ceil((T.max() + 10) / dt) * dt
t1 = 600.0  # the ecg verb's default duration; every node is at rest well before it
assert (T + apd).max() + 5 * ap["tau_rep"] < t1, (T + apd).max()

trace = ecg("ecg.csv")
k0, k1 = int(round(t0 / dt)), int(round(t1 / dt))
cpp = trace[k0:k1].sum(axis=0) * dt
py = np.array([vr.vm_area(ap, T, apd, leads[n], t0, t1, dt) for n in LEADS])
scale = np.abs(cpp).mean()
print("areas C++:", np.round(cpp, 4))
print("areas Python:", np.round(py, 4))
assert np.abs(py - cpp).max() <= 1e-6 * scale, np.abs(py - cpp).max() / scale

masks, d_pool, d_epi, both, thickness = vr.regions(mesh, heart, vr.DEFAULT_TAGS)
count = sum(m.astype(int) for m in masks.values())
assert (count == 1).all(), np.bincount(count)
assert all(m.sum() > 0 for m in masks.values()), {r: int(m.sum()) for r, m in masks.items()}

# Part 3's road: the transmural coordinate zeroed in the RV free wall and the mesh rewritten
# (the mesh hash ignores point data), then the ecg verb on it, against the Python areas with
# the transmural term removed there.
a = meshio.read("act.vtu")
rv = heart[masks["RV free wall"]]
a.point_data["transmural"][rv] = np.where(a.point_data["transmural"][rv] >= 0, 0.0, a.point_data["transmural"][rv])
meshio.write("act_rv0.vtu", a, binary=True)
run(exe, "ecg", "--weights", "lf.json", "--activation", "act_rv0.vtu", "--ap", "ap.json", "--dt", str(dt), "-o",
    "ecg_rv0.csv", "-q")
cpp0 = ecg("ecg_rv0.csv")[k0:k1].sum(axis=0) * dt
apd0 = apd - np.where(masks["RV free wall"], terms["transmural"], 0)
py0 = np.array([vr.vm_area(ap, T, apd0, leads[n], t0, t1, dt) for n in LEADS])
print("without the RV free wall's transmural term, C++:", np.round(cpp0, 4))
assert np.abs(py0 - cpp0).max() <= 1e-6 * scale, np.abs(py0 - cpp0).max() / scale
assert np.abs(cpp0 - cpp).max() > 0.01 * scale, "zeroing the RV free wall's coordinate changed nothing"
print("v1 regions: ok")
