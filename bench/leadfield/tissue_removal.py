#!/usr/bin/python3
"""The study's six inhomogeneity removals on a model: each tissue in turn gets the torso
conductivity (`ecgtwin leadfield --remove-tissue`), and the 12-lead ECG is compared
with the full model's: per lead rmse = ||phi_full - phi_removed|| / ||phi_full|| and the
correlation coefficient CC, over the QRS (first activation .. last + 10 ms) and over the
whole 600 ms. Prints one JSON object.

usage: tissue_removal.py ECGTWIN MODEL STIMULI [--table study-a] [--workdir DIR]
"""
import argparse, json, os, subprocess, sys, tempfile, time
import numpy as np

REMOVALS = {"blood": ["lv_blood", "rv_blood", "la_blood", "ra_blood"], "lungs": ["lungs"], "liver": ["liver"],
            "bone": ["bone"], "fat": ["fat"], "skin": ["skin"]}

ap = argparse.ArgumentParser()
ap.add_argument("ecgtwin")
ap.add_argument("model")
ap.add_argument("stimuli")
ap.add_argument("--table", default="study-a")
ap.add_argument("--workdir")
a = ap.parse_args()
exe, model, stim = (os.path.abspath(p) for p in (a.ecgtwin, a.model, a.stimuli))
wd = a.workdir or tempfile.mkdtemp(prefix="tissue_removal_")
os.makedirs(wd, exist_ok=True)
os.chdir(wd)


def run(*args):
    p = subprocess.run([exe, *args, "-q"], capture_output=True, text=True)
    if p.returncode:
        sys.exit(f"ecgtwin {' '.join(args)}: exit {p.returncode}\n{p.stderr}")


run("utc", model, "-o", "utc.vtp")
run("electrodes", "utc.vtp", "-o", "el.json")
run("eikonal", model, "--stimuli", stim, "-o", "act.vtu")
ecgs = {}
t_all = time.time()
for name, tissues in [("full", [])] + list(REMOVALS.items()):
    args = ["leadfield", model, "--electrodes", "el.json", "--table", a.table, "-o", f"lf_{name}.json"]
    for t in tissues:
        args += ["--remove-tissue", t]
    run(*args)
    run("ecg", "--weights", f"lf_{name}.json", "--activation", "act.vtu", "-o", f"ecg_{name}.csv")
    ecgs[name] = np.genfromtxt(f"ecg_{name}.csv", delimiter=",", names=True)

import vtk
from vtk.util.numpy_support import vtk_to_numpy
r = vtk.vtkXMLUnstructuredGridReader()
r.SetFileName("act.vtu")
r.Update()
act = vtk_to_numpy(r.GetOutput().GetPointData().GetArray("activation"))
act = act[np.isfinite(act)]
qrs = (act.min(), act.max() + 10)
full = ecgs["full"]
leads = full.dtype.names[1:]
t = full["time_ms"]
win = {"qrs": (t >= qrs[0]) & (t <= qrs[1]), "all": np.ones_like(t, bool)}
out = {"units": {"rmse": "1 (relative L2)", "cc": "1", "time": "ms"}, "model": model, "table": a.table,
       "qrs_ms": [float(qrs[0]), float(qrs[1])], "removals": {}}
for name in REMOVALS:
    e = ecgs[name]
    res = {}
    for w, m in win.items():
        rm = {l: float(np.linalg.norm(full[l][m] - e[l][m]) / np.linalg.norm(full[l][m])) for l in leads}
        cc = {l: float(np.corrcoef(full[l][m], e[l][m])[0, 1]) for l in leads}
        res[w] = {"rmse": rm, "cc": cc, "rmse_mean": float(np.mean(list(rm.values()))),
                  "cc_mean": float(np.mean(list(cc.values())))}
    out["removals"][name] = {"tissues": REMOVALS[name], **res}
out["wall_s"] = time.time() - t_all
print(json.dumps(out, indent=1))
