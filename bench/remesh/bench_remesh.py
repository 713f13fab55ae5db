#!/usr/bin/python3
"""Remesh robustness and time benchmark (issue 5). Prints JSON lines:
  1. {"step": "halo"}: `ecgtwin halo MODEL` once (wall/CPU s, peak MiB, radius and why, the
     halo boundary, the tissues that become halo tissue, the carving, the counts);
  2. {"step": "variant"} per variant, in list order: the 14 study variants of
     `ecgtwin cohort --plan study` (first --study of them), then --variants random combined
     moves drawn uniformly within the plan's bounds (translations RL/SI +-30, PA +-10 mm,
     rotations +-10 deg about each cardiac axis AB/RL/PA, scaling +-10 %; seeded by --seed,
     steps in cohort's order: scale, rotate ab/rl/pa, translate rl/pa/si, same axes.json).
     Each: `transform` then `remesh` (wall/CPU s and peak MiB by /usr/bin/time, bounded by
     --timeout; "load": the 1/5/15-minute load average just before; "seconds": quality.json's
     per-phase times: read, morph, optimize, assemble, write, ...), then the outcome:
       valid            exit 0 and the written mesh passes every conformity check of
                        tests/remesh/remesh_check.py (outer and heart bit-identical, each
                        interface triangle shared by one halo tet and one outer/heart tet, no
                        duplicate points, no inverted/flat tet) and its min dihedral is at
                        least remesh's floor (--min-dihedral of --remesh-args, default 12);
       refused_clearance / refused_quality / refused_other
                        exit 1 with nothing written (quality: "minimum dihedral angle" in the
                        message; clearance: "clearance"; other: any other reason);
       failed           a crash (signal), a hang (--timeout), an exit other than 0/1, a mesh
                        written on exit 1, or a written mesh that fails a check.
  3. {"step": "summary"}: the counts of each outcome (all, study, random), remesh time and
     peak memory (median/max), the min dihedral range of the valid variants, methods kept.
--only I,J,... runs those indices of the list only (same list, same seeds).
--stop-at HH:MM (UTC) leaves the variants not started by then out (outcome not_run, counted).
--jobs J runs J variants at once (process pool); the list, the seeds and the output order do
not depend on J. Work files go under --work (variant meshes deleted unless --keep).
Usage: bench_remesh.py [--model /work/data/small.vtu] [--variants 200] [--study 14]
       [--jobs 2] [--seed 2026] [--work DIR] [--halo-args "..."] [--remesh-args "..."]
       [--timeout 1200]        (ECGTWIN = the ecgtwin binary)
"""
import argparse, concurrent.futures as cf, json, os, re, shlex, statistics, sys, time
import numpy as np

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from bench_util import EXE, rc, timed, cpu, step_args  # noqa: E402

ap = argparse.ArgumentParser()
ap.add_argument("--model", default="/work/data/small.vtu")
ap.add_argument("--variants", type=int, default=200, help="random combined moves after the study ones")
ap.add_argument("--study", type=int, default=14, help="how many of the 14 study variants come first")
ap.add_argument("--seed", type=int, default=2026)
ap.add_argument("--jobs", type=int, default=1)
ap.add_argument("--work", default="/tmp/bench-remesh-s4/robustness")
ap.add_argument("--halo-args", default="")
ap.add_argument("--halo-dir", default=None, help="use this existing halo folder (its halo.json) instead of running `ecgtwin halo`")
ap.add_argument("--remesh-args", default="")
ap.add_argument("--timeout", type=float, default=1200.0, help="bound of one remesh run, s (a longer run is a hang)")
ap.add_argument("--keep", action="store_true", help="keep the variant meshes")
ap.add_argument("--only", default=None, help="comma-separated indices of the list to run (the others are left out)")
ap.add_argument("--stop-at", default=None, help="UTC HH:MM: variants not started by then are not run (outcome not_run)")
a = ap.parse_args()
os.makedirs(a.work, exist_ok=True)
os.chdir(a.work)
remesh_args = shlex.split(a.remesh_args)
floor = 12.0
for k, w in enumerate(remesh_args):
    if w == "--min-dihedral":
        floor = float(remesh_args[k + 1])


def emit(rec):
    print(json.dumps(rec), flush=True)


# 1. halo, axes, the study plan
if a.halo_dir:  # an existing folder (e.g. a paper model's: `halo` with its reference takes minutes)
    if os.path.islink("h") or os.path.exists("h"):
        os.remove("h") if os.path.islink("h") else None
    if not os.path.exists("h"):
        os.symlink(os.path.abspath(a.halo_dir), "h")
    r = {"exit": 0, "wall": None, "user": None, "sys": None, "peak_mib": None}
else:
    r = timed([EXE, "halo", a.model, *shlex.split(a.halo_args), "-o", "h", "-q"])
if r["exit"] != 0:
    emit({"step": "halo", "exit": r["exit"], "error": r["stderr"]})
    sys.exit(1)
hj = json.load(open("h/halo.json"))
emit({"step": "halo", "model": a.model, "halo_dir": a.halo_dir, "wall": r["wall"], "cpu": cpu(r) if r["user"] is not None else None,
      "peak_mib": r["peak_mib"], "reference": hj.get("reference"),
      **{k: hj[k] for k in ("radius_choice", "clearance", "boundary", "reference_clearance", "halo_tissues", "carve", "counts")}})
for cmd in ([EXE, "axes", "h/heart.vtu", "-o", "axes.json", "-q"],
            [EXE, "cohort", "--plan", "study", "--axes", "axes.json", "-o", "plan_study.json", "-q"]):
    r = timed(cmd)
    if r["exit"] != 0:
        emit({"step": cmd[1], "exit": r["exit"], "error": r["stderr"]})
        sys.exit(1)
plan = json.load(open("plan_study.json"))
B = plan["bounds"]


variants = [("study", v["name"], step_args(v["steps"])) for v in plan["variants"][:a.study]]
rng = np.random.default_rng(a.seed)
for k in range(a.variants):
    x = rng.uniform(-1, 1, size=7)
    args = ["--scale", f"{1 + x[0] * B['sca']:.5f}"]
    args += [w for j, ax in enumerate(("ab", "rl", "pa")) for w in ("--rotate", f"{ax}={x[1 + j] * B['rot-' + ax]:.4f}")]
    args += [w for j, ax in enumerate(("rl", "pa", "si")) for w in ("--translate", f"{ax}={x[4 + j] * B['tra-' + ax]:.4f}")]
    variants.append(("random", f"r{k:03d}", args))


# 2. one variant: transform, remesh, classify, check
def run_variant(i):
    group, name, args = variants[i]
    hv, vv, qj = f"hv{i}.vtu", f"v{i}.vtu", f"q{i}.json"
    rec = {"step": "variant", "i": i, "group": group, "name": name, "transform": " ".join(args)}
    if a.stop_at and time.strftime("%H:%M", time.gmtime()) >= a.stop_at:
        rec["outcome"] = "not_run"
        return rec
    t = timed([EXE, "transform", "h/heart.vtu", "--axes", "axes.json", *args, "-o", hv, "-q"])
    if t["exit"] != 0:
        rec.update(outcome="failed", reason="transform: exit %s: %s" % (t["exit"], t["stderr"]))
        return rec
    load = [round(x, 2) for x in os.getloadavg()]  # 1/5/15-minute load before the run (others' work too)
    r = timed([EXE, "remesh", "--halo", "h/halo.json", "--heart", hv, "-o", vv, "--json", qj, "-q", *remesh_args],
              timeout=a.timeout)
    rec.update(exit=r["exit"], wall=r["wall"], cpu=cpu(r), user=r["user"], sys=r["sys"], peak_mib=r["peak_mib"], load=load)
    msg = r["stderr"]
    wrote = os.path.exists(vv)
    if r["exit"] is None:
        rec.update(outcome="failed", reason=f"hang: killed after {a.timeout} s")
    elif "signal" in r or r["exit"] not in (0, 1):
        rec.update(outcome="failed", reason=f"crash or exit {r['exit']}: {msg}")
    elif r["exit"] == 1:
        rec["stderr_lines"] = msg.count("\n") + 1 if msg else 0
        rec["reason"] = msg
        if wrote:
            rec["outcome"] = "failed"
            rec["reason"] = "exit 1 but a mesh was written: " + msg
        elif "minimum dihedral angle" in msg:
            rec["outcome"] = "refused_quality"
            m = re.search(r"minimum dihedral angle of ([0-9.]+)", msg)
            rec["best_min_dihedral_deg"] = float(m.group(1)) if m else None
        elif "clearance" in msg:
            rec["outcome"] = "refused_clearance"
            m = re.search(r"clearance ([-0-9.]+) mm", msg)
            rec["clearance_mm"] = float(m.group(1)) if m else None
        else:
            rec["outcome"] = "refused_other"
    else:
        try:
            n, dmin = rc.check_variant("h/outer.vtu", hv, vv, min_dihedral=0.0)
            q = json.load(open(qj))
            rec.update(halo_tets=int(n), min_dihedral_deg=float(dmin), method=q["method"], seconds=q["seconds"],
                       candidates=[{k: c.get(k) for k in ("name", "tets", "min_dihedral_deg", "seconds", "failed", "note") if k in c}
                                   for c in q["candidates"]],
                       histogram_10deg=q["halo"]["min_dihedral_histogram"]["counts"])
            if "morph" in q:  # the morph path: solves, fractions, time of each part
                rec["morph"] = q["morph"]
            if dmin < floor:
                rec.update(outcome="failed", reason=f"written with min dihedral {dmin:.3f} < floor {floor}")
            else:
                rec["outcome"] = "valid"
        except AssertionError as e:
            rec.update(outcome="failed", reason=f"conformity check: {e}")
    for f in ([hv, vv, f"hv{i}.transform.json"] if not a.keep else []):
        if os.path.exists(f):
            os.remove(f)
    return rec


OUTCOMES = ("valid", "refused_clearance", "refused_quality", "refused_other", "failed", "not_run")
recs = []
idx = [int(x) for x in a.only.split(",")] if a.only else range(len(variants))
if a.jobs > 1:
    with cf.ProcessPoolExecutor(max_workers=a.jobs) as ex:
        for rec in ex.map(run_variant, idx):
            emit(rec), recs.append(rec)
else:
    for i in idx:
        rec = run_variant(i)
        emit(rec), recs.append(rec)


# 3. summary
def counts(rs):
    return {o: sum(1 for x in rs if x.get("outcome") == o) for o in OUTCOMES}


def stats(key, rs):
    v = [x[key] for x in rs if x.get(key) is not None]
    return {"median": statistics.median(v), "max": max(v), "min": min(v)} if v else None


valid = [x for x in recs if x.get("outcome") == "valid"]
meshed = [x for x in recs if x.get("outcome") in ("valid", "refused_quality", "failed") and x.get("wall") is not None]
methods = {}
for x in valid:
    methods[x["method"]] = methods.get(x["method"], 0) + 1
emit({"step": "summary", "model": a.model, "variants": len(recs), "jobs": a.jobs, "seed": a.seed,
      "remesh_args": a.remesh_args, "floor_deg": floor, **counts(recs),
      "study": counts([x for x in recs if x["group"] == "study"]),
      "random": counts([x for x in recs if x["group"] == "random"]),
      "remesh_wall_s": stats("wall", meshed), "remesh_cpu_s": stats("cpu", meshed),
      "peak_mib": stats("peak_mib", meshed), "valid_min_dihedral_deg": stats("min_dihedral_deg", valid),
      "valid_halo_tets": stats("halo_tets", valid),
      "refused_quality_best_deg": stats("best_min_dihedral_deg", [x for x in recs if x.get("outcome") == "refused_quality"]),
      "methods_kept": methods, "morph_steps": stats("steps", [x["morph"] for x in valid if "morph" in x]),
      "morph_fallbacks": sum(1 for x in valid if "morph failed" in x["method"] or "morph reached" in x["method"]), "units": {"time": "s", "memory": "MiB", "angle": "deg"}})
