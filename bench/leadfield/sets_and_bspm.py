#!/usr/bin/python3
"""Lead fields of the electrode experiment and body-surface maps on a model, as the study
runs them (pipelines/study.mk), printed as one JSON object:
- the 10 perturbed electrode sets (`electrodes --perturb --steps 2 --perturb-only
  V1..V6`, each re-placed from its layout) as 10 separate `leadfield` calls vs one call
  with `--set` (one assembly and solver set-up), per solver: wall, CPU, peak RSS, and
  the largest difference of W between the two (relative to max |W|);
- `bspm --at II:max --at V4:min` per solver: wall, CPU, peak RSS, and the largest
  difference of the maps from the CHOLMOD ones (mV);
- the ECG rmse per lead (relative L2 over the whole ECG) of `leadfield --solver amg` at
  a few `--solver-tol` against --solver-tol 1e-14.
Without MODEL the small sample anatomy is generated (`anatomy --preset small`). The
sample's few unreached endocardial nodes are filled as the pipeline's UNREACHED=fill does.
Times via /usr/bin/time -v (one process per call). Run it with `nice -n 10`.

usage: sets_and_bspm.py ECGTWIN [--model M.vtu --stimuli S.json] [--workdir DIR]
       [--solvers cholmod,amg] [--skip-sets] [--skip-tol]
"""
import argparse, json, os, re, subprocess, sys, tempfile, time
import numpy as np

ap = argparse.ArgumentParser()
ap.add_argument("ecgtwin")
ap.add_argument("--model")
ap.add_argument("--stimuli")
ap.add_argument("--workdir")
ap.add_argument("--solvers", default="cholmod,amg")
ap.add_argument("--skip-sets", action="store_true")
ap.add_argument("--skip-tol", action="store_true")
a = ap.parse_args()
exe = os.path.abspath(a.ecgtwin)
pipelines = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "pipelines")
wd = a.workdir or tempfile.mkdtemp(prefix="sets_and_bspm_")
os.makedirs(wd, exist_ok=True)
model = os.path.abspath(a.model) if a.model else None
stim = os.path.abspath(a.stimuli) if a.stimuli else None
os.chdir(wd)
solvers = a.solvers.split(",")
env = dict(os.environ, OPENBLAS_NUM_THREADS="1")


def timed(*args):
    """Runs one command under /usr/bin/time -v: wall s, CPU s, peak RSS GiB."""
    p = subprocess.run(["/usr/bin/time", "-v", *args], capture_output=True, text=True, env=env)
    if p.returncode:
        sys.exit(f"{' '.join(args)}: exit {p.returncode}\n{p.stderr}")
    f = lambda key: re.search(re.escape(key) + r": *(\S+)", p.stderr).group(1)
    wall = f("Elapsed (wall clock) time (h:mm:ss or m:ss)").split(":")
    secs = sum(float(x) * 60 ** i for i, x in enumerate(reversed(wall)))
    return {"wall_s": round(secs, 2), "cpu_s": round(float(f("User time (seconds)")) + float(f("System time (seconds)")), 2),
            "peak_rss_gib": round(int(f("Maximum resident set size (kbytes)")) / 2**20, 3)}


def ecgtwin(*args):
    return timed(exe, *args, "-q")


def total(runs):
    return {"wall_s": round(sum(r["wall_s"] for r in runs), 2), "cpu_s": round(sum(r["cpu_s"] for r in runs), 2),
            "peak_rss_gib": max(r["peak_rss_gib"] for r in runs)}


out = {"units": {"time": "s", "memory": "GiB", "bspm": "mV", "W": "relative to max |W|"}, "load_before": os.getloadavg()}
if model is None:
    out["anatomy"] = ecgtwin("anatomy", "--preset", "small", "-o", "model.vtu")
    model, stim = os.path.abspath("model.vtu"), os.path.abspath("model_stimuli.json")
out["model"] = model
ecgtwin("utc", model, "-o", "utc.vtp")
ecgtwin("electrodes", "utc.vtp", "-o", "el.json")
subprocess.run([exe, "eikonal", model, "--stimuli", stim, "--allow-unreached", "-o", "act_raw.vtu", "-q"], check=True)
subprocess.run(["/usr/bin/python3", os.path.join(pipelines, "fill_unreached.py"), "act_raw.vtu", "-o", "act.vtu"],
               check=True, capture_output=True)

if not a.skip_sets:
    os.makedirs("all", exist_ok=True)
    os.makedirs("sets", exist_ok=True)
    ecgtwin("electrodes", "utc.vtp", "-o", "all/el.json", "--perturb", "--steps", "2", "--perturb-only",
            "V1,V2,V3,V4,V5,V6", "--manifest", "all/manifest.json")
    ids = sorted(s["id"] for s in json.load(open("all/manifest.json"))["perturbations"])
    for i in ids:
        ecgtwin("electrodes", "utc.vtp", "--layout", f"all/el_{i}.json", "-o", f"sets/{i}.json")
    out["electrode_sets"] = len(ids)
    for solver in solvers:
        sep = [ecgtwin("leadfield", model, "--electrodes", f"sets/{i}.json", "--solver", solver, "-o", f"sep_{solver}_{i}.json")
               for i in ids]
        args = ["leadfield", model, "--electrodes", f"sets/{ids[0]}.json", "--solver", solver, "-o", f"one_{solver}_{ids[0]}.json"]
        for i in ids[1:]:
            args += ["--set", f"sets/{i}.json", f"one_{solver}_{i}.json"]
        one = ecgtwin(*args)
        diff, identical = 0.0, 0
        for i in ids:
            Ws, Wo = np.load(f"sep_{solver}_{i}.npy"), np.load(f"one_{solver}_{i}.npy")
            diff = max(diff, float(np.abs(Ws - Wo).max() / np.abs(Ws).max()))
            identical += int(open(f"sep_{solver}_{i}.npy", "rb").read() == open(f"one_{solver}_{i}.npy", "rb").read())
        out[f"sets_{solver}"] = {"separate": total(sep), "one_call": one, "max_rel_diff_W": diff,
                                 "byte_identical_sets": identical}

ecgtwin("leadfield", model, "--electrodes", "el.json", "-o", "lf.json")
maps = {}
for solver in solvers:
    r = ecgtwin("bspm", model, "--weights", "lf.json", "--activation", "act.vtu", "--at", "II:max", "--at", "V4:min",
                "--solver", solver, "-o", f"bspm_{solver}.vtp")
    import vtk
    from vtk.util.numpy_support import vtk_to_numpy
    rd = vtk.vtkXMLPolyDataReader()
    rd.SetFileName(f"bspm_{solver}.vtp")
    rd.Update()
    pd = rd.GetOutput().GetPointData()
    maps[solver] = np.array([vtk_to_numpy(pd.GetArray(n)) for n in ("phi_II_max", "phi_V4_min")])
    r["skin_nodes"] = int(maps[solver].shape[1])
    out[f"bspm_{solver}"] = r
if "cholmod" in maps:
    for s, m in maps.items():
        if s != "cholmod":
            out[f"bspm_{s}"]["max_abs_diff_vs_cholmod_mv"] = float(np.abs(m - maps["cholmod"]).max())
    out["bspm_range_mv"] = float(np.ptp(maps["cholmod"]))

if not a.skip_tol:
    def ecg(tol):
        ecgtwin("leadfield", model, "--electrodes", "el.json", "--solver", "amg", "--solver-tol", tol, "-o", f"lf_tol{tol}.json")
        ecgtwin("ecg", "--weights", f"lf_tol{tol}.json", "--activation", "act.vtu", "-o", f"ecg_tol{tol}.csv")
        return np.genfromtxt(f"ecg_tol{tol}.csv", delimiter=",", names=True)
    ref = ecg("1e-14")
    leads = ref.dtype.names[1:]
    out["tolerance_ecg_rmse"] = {}
    for tol in ("1e-6", "1e-8", "1e-10", "1e-12"):
        e = ecg(tol)
        out["tolerance_ecg_rmse"][tol] = {l: float(np.linalg.norm(e[l] - ref[l]) / np.linalg.norm(ref[l])) for l in leads}
        out["tolerance_ecg_rmse"][tol]["max"] = max(out["tolerance_ecg_rmse"][tol].values())
out["load_after"] = os.getloadavg()
print(json.dumps(out, indent=1))
