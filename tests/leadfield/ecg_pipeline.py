"""End to end on the sample anatomy: utc -> electrodes -> eikonal -> leadfield -> ecg -> bspm.
Checks the 12-lead ECG's structure (Einthoven, Goldberger), a plausible QRS (duration,
a dominant positive R in II and V6, negative in aVR), the tissue-removal effect, and the
refusals: activation of another mesh (hash mismatch, exit 1) and an electrode off the
model (exit 1). The body-surface maps at the R peak of II and the S peak of V4 equal the
ECG's leads at the electrode nodes (reciprocity), byte-identical at 1 and 2 threads."""
import json, os, subprocess, sys
import numpy as np

exe = os.environ["ECGTWIN"]
src = os.environ["ECGTWIN_SOURCE_DIR"]
m = os.path.join(src, "meshes", "tiny.vtu")
stim = os.path.join(src, "meshes", "tiny_stimuli.json")


def run(*args, expect=0):
    p = subprocess.run([exe, *args], capture_output=True, text=True)
    if p.returncode != expect:
        sys.exit(f"ecgtwin {' '.join(args)}: exit {p.returncode}, expected {expect}\n{p.stderr}")
    return p


run("utc", m, "-o", "utc.vtp", "-q")
run("electrodes", "utc.vtp", "-o", "el.json", "-q")
run("eikonal", m, "--stimuli", stim, "-o", "act.vtu", "-q")
run("leadfield", m, "--electrodes", "el.json", "-o", "lf.json", "-q")
run("leadfield", m, "--electrodes", "el.json", "--remove-tissue", "lungs", "-o", "lf2.json", "-q")
run("ecg", "--weights", "lf.json", "--activation", "act.vtu", "-o", "ecg.csv", "-q")
run("ecg", "--weights", "lf2.json", "--activation", "act.vtu", "-o", "ecg2.csv", "-q")
run("ecg", "--weights", "lf.json", "--activation", "act.vtu", "--threads", "1", "-o", "ecg_t1.csv", "-q")
run("ecg", "--weights", "lf.json", "--activation", "act.vtu", "--threads", "2", "-o", "ecg_t2.csv", "-q")
assert open("ecg_t1.csv").read() == open("ecg_t2.csv").read() == open("ecg.csv").read()

W = np.load("lf.npy")
meta = json.load(open("lf.json"))
assert W.shape == (9, len(meta["heart_nodes"])), W.shape
d = np.genfromtxt("ecg.csv", delimiter=",", names=True)
leads = d.dtype.names[1:]
assert list(leads) == ["I", "II", "III", "aVR", "aVL", "aVF", "V1", "V2", "V3", "V4", "V5", "V6"], leads
assert np.allclose(d["I"] + d["III"], d["II"], atol=1e-8)
assert np.allclose(d["aVR"] + d["aVL"] + d["aVF"], 0, atol=1e-8)
assert np.all(np.diff(d["time_ms"]) == 1.0) and d["time_ms"][-1] == 600
# QRS: the largest deflections within the first 120 ms (activation lasts ~70 ms).
for lead in ("II", "V6"):
    x = d[lead]
    assert x.max() > 0.2 and 10 <= x.argmax() <= 120, (lead, x.max(), x.argmax())
assert d["aVR"].min() < -0.2 and d["aVR"].argmin() <= 120
# Repolarisation: a T wave in II after the QRS; rest at the end.
assert abs(d["II"][250:450]).max() > 0.05
assert abs(d["II"][-1]) < 1e-3
# Removing the lungs changes the ECG but not beyond recognition.
d2 = np.genfromtxt("ecg2.csv", delimiter=",", names=True)
rel = np.linalg.norm(d2["II"] - d["II"]) / np.linalg.norm(d["II"])
assert 1e-3 < rel < 0.9, rel

# Body-surface potential maps at the R peak of II and the S peak of V4, plus a series.
for th in ("1", "2"):
    run("bspm", m, "--weights", "lf.json", "--activation", "act.vtu", "--at", "II:max", "--at", "V4:min",
        "--time", "40", "--series", f"bspm{th}.igb", "--threads", th, "-o", f"bspm{th}.vtp", "-q")
for ext in ("vtp", "igb"):
    assert open(f"bspm1.{ext}", "rb").read() == open(f"bspm2.{ext}", "rb").read(), ext
bj, bj2 = json.load(open("bspm1.json")), json.load(open("bspm2.json"))
assert bj["series"].pop("file") == "bspm1.igb" and bj2["series"].pop("file") == "bspm2.igb"
assert bj == bj2
inst = {i["name"]: i for i in bj["instants"]}
assert set(inst) == {"phi_II_max", "phi_V4_min", "phi_t40ms"}, inst
t_r, t_s = inst["phi_II_max"]["time_ms"], inst["phi_V4_min"]["time_ms"]
def in_window(i):
    a, b = i["window_ms"]
    assert 0 <= a < b < 150, (a, b)  # the QRS: first to last activation + 10 ms
    return (d["time_ms"] >= a) & (d["time_ms"] <= b)
w = in_window(inst["phi_II_max"])
assert t_r == d["time_ms"][w][np.argmax(d["II"][w])], t_r
w = in_window(inst["phi_V4_min"])
assert t_s == d["time_ms"][w][np.argmin(d["V4"][w])], t_s
import vtk
from vtk.util.numpy_support import vtk_to_numpy
rd = vtk.vtkXMLPolyDataReader()
rd.SetFileName("bspm1.vtp")
rd.Update()
pd = rd.GetOutput().GetPointData()
pid = vtk_to_numpy(pd.GetArray("parent_id")).astype(int)
node = {e["name"]: int(e["node"]) for e in meta["electrodes"]}
at = {n: int(np.where(pid == node[n])[0][0]) for n in node}
pr, ps = vtk_to_numpy(pd.GetArray("phi_II_max")), vtk_to_numpy(pd.GetArray("phi_V4_min"))
scale = abs(d["II"]).max()
assert abs(pr[at["F"]] - pr[at["R"]] - d["II"][int(t_r)]) < 1e-6 * scale
assert abs(ps[at["V4"]] - d["V4"][int(t_s)]) < 1e-6 * scale
hdr = open("bspm1.igb", "rb").read(1024).decode()
assert f"x:{len(pid)}" in hdr and "t:601" in hdr, hdr
ser = np.fromfile("bspm1.igb", dtype="<f4", offset=1024).reshape(601, len(pid))
assert np.abs(ser[:, at["V4"]] - d["V4"]).max() < 1e-5 * scale + 1e-6
p = run("bspm", m, "--weights", "lf2.json", "--activation", "act.vtu", "--at", "V7:max", "-o", "bad.vtp", expect=1)
assert "unknown lead" in p.stderr and not os.path.exists("bad.vtp"), p.stderr

# Activation on another mesh: hash mismatch.
run("extract", m, "--tissues", "myocardium,endocardium,lv_blood,rv_blood", "-o", "heart.vtu", "-q")
st = json.load(open(stim))  # re-resolve the sites on the submesh by centre and radius
for site in st["sites"]:
    site.pop("nodes", None)
json.dump(st, open("stim_centres.json", "w"))
run("eikonal", "heart.vtu", "--stimuli", "stim_centres.json", "-o", "act_heart.vtu", "-q")
p = run("ecg", "--weights", "lf.json", "--activation", "act_heart.vtu", "-o", "bad.csv", expect=1)
assert "hash mismatch" in p.stderr and p.stderr.count("\n") == 1, p.stderr
assert not os.path.exists("bad.csv")
# Through the submesh's index map the ECG is computed (sites re-resolved by centre, so
# close to, not equal to, the model's).
run("ecg", "--weights", "lf.json", "--activation", "act_heart.vtu", "--map", "heart.nod", "-o", "ecg3.csv", "-q")
d3 = np.genfromtxt("ecg3.csv", delimiter=",", names=True)
cc = np.corrcoef(d3["II"], d["II"])[0, 1]
assert cc > 0.8, cc

# An electrode off the model.
el = json.load(open("el.json"))
el["electrodes"][2]["xyz"] = [0.0, 0.0, 5000.0]
json.dump(el, open("el_off.json", "w"))
p = run("leadfield", m, "--electrodes", "el_off.json", "-o", "lf_off.json", expect=1)
assert "off the model" in p.stderr, p.stderr
assert not os.path.exists("lf_off.json") and not os.path.exists("lf_off.npy")
print("ecg pipeline: ok; II peak %.3f mV at %d ms; lungs removed: rel. change of II %.3f; "
      "BSPM at %g ms: %.3f..%.3f mV, at %g ms: %.3f..%.3f mV" %
      (d["II"].max(), d["II"].argmax(), rel, t_r, pr.min(), pr.max(), t_s, ps.min(), ps.max()))
