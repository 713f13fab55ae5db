#!/usr/bin/python3
"""The fit of one set of calibrated parameters against a recording's mean beat, for the
heart moved to other poses in its torso, through the study's own anatomy chain per pose
(pipelines/anatomy.mk): `transform` of the halo's heart (rotations about the cardiac axes
ab, rl, pa through the LV centre, then translations along the torso axes rl, pa, si),
`remesh` of the halo, `extract` of the heart tissues (the heart-to-model index map),
`leadfield` with the reference electrodes, then `calibrate` with no evaluation on the
moved model (the stimuli renumbered through the map): the fit report of the same sources
seen from the moved heart. The heart's tets, fibres and coordinates move rigidly with it,
so the activation and the V_m sources are those of the unmoved heart.

    bench/calibration/pose_sweep.py --ecgtwin build/apps/ecgtwin --work DIR \
        --model small.vtu --electrodes electrodes.json --beat HR06004.csv \
        --cal meshes/small_HR06004 [--beat-name NAME --beat E07506.csv ...] \
        POSE [POSE ...]

With --search N: a compass search from the first POSE instead (deterministic, no random
choice): each axis in turn is moved by +step then -step (steps start at half of each
bound: 5 deg, 15 / 5 / 15 mm), a move is kept when it lowers the fit report's objective
on the first beat and stays within the bounds (rotations 10 deg, translations rl 30,
pa 10, si 30 mm: cohort's CohortBounds), the steps are halved after a round without a
kept move, and the search stops after N poses.

POSE: comma-separated AXIS=VALUE of rot-ab, rot-rl, rot-pa (deg), tra-rl, tra-pa,
tra-si (mm), e.g. rot-ab=10,tra-pa=-5; "ref" is the unmoved heart through the same
remesher. DIR keeps halo/ and axes.json between calls (made on the first). Prints one
JSON line per pose and beat: the pose, QRS/QT, median CCs, T polarities right, the lowest
lead CC, and per lead CC QRS / CC T / T area (model, beat)."""
import argparse
import json
import os
import struct
import subprocess
import sys

ORDER = ["rot-ab", "rot-rl", "rot-pa", "tra-rl", "tra-pa", "tra-si"]
BOUND = {"rot-ab": 10, "rot-rl": 10, "rot-pa": 10, "tra-rl": 30, "tra-pa": 10, "tra-si": 30}
HEART = "myocardium,endocardium,atria,lv_blood,rv_blood,la_blood,ra_blood"


def run(args, log):
    with open(log, "a") as f:
        p = subprocess.run(["nice", "-n", "10"] + [str(a) for a in args], stdout=f, stderr=subprocess.STDOUT)
    return p.returncode


def parse_pose(text):
    """{axis: value} of "rot-ab=10,tra-pa=-5" ({} for "ref"); ValueError naming the item."""
    pose = {}
    if text == "ref":
        return pose
    for item in text.split(","):
        key, _, value = item.partition("=")
        if key not in ORDER:
            raise ValueError(f"pose '{text}': unknown axis '{key}' (one of {', '.join(ORDER)})")
        try:
            pose[key] = float(value)
        except ValueError:
            raise ValueError(f"pose '{text}': {key}: '{value}' is not a number") from None
        if abs(pose[key]) > BOUND[key]:
            raise ValueError(f"pose '{text}': {key} beyond the study's bound {BOUND[key]:g}")
    return pose


def pose_name(pose):
    return "_".join(f"{k}{pose[k]:+g}" for k in ORDER if k in pose) or "ref"


def transform_flags(pose):
    flags = []
    for k in ORDER:
        if k in pose:
            op, axis = k.split("-")
            flags += ["--rotate" if op == "rot" else "--translate", f"{axis}={pose[k]:g}"]
    return flags or ["--scale", "1"]


def read_nod(path):
    with open(path, "rb") as f:
        data = f.read()
    return list(struct.unpack(f"<{len(data) // 4}i", data))


def renumber(stimuli, nod, out):
    """stimuli.json on the halo's heart (node k) to the moved model (node nod[k])."""
    with open(stimuli) as f:
        s = json.load(f)
    for site in s["sites"]:
        if "nodes" in site:
            site["nodes"] = sorted(nod[n] for n in site["nodes"])
    s["nodes_refer_to"] = "model.vtu"
    with open(out, "w") as f:
        json.dump(s, f)


def summary(fit):
    leads = fit["leads"]
    low = min(((l["cc_qrs"], l["lead"] + " QRS") for l in leads), default=None)
    low_t = min(((l["cc_t"], l["lead"] + " T") for l in leads), default=None)
    return {"objective": round(fit["objective"], 5), "qrs_ms": [fit["qrs_ms"]["model"], fit["qrs_ms"]["beat"]],
            "qt_ms": [round(fit["qt_ms"]["model"], 1), round(fit["qt_ms"]["beat"], 1)],
            "median_cc": [round(fit["median_cc"]["qrs"], 4), round(fit["median_cc"]["t"], 4)],
            "t_polarity_right": fit["t_polarity_right"], "lowest": min(low, low_t),
            "leads": {l["lead"]: [round(l["cc_qrs"], 3), round(l["cc_t"], 3), round(l["t_area_model"], 2),
                                  round(l["t_area_beat"], 2)] for l in leads}}


def prepare(a):
    halo = os.path.join(a.work, "halo")
    if not os.path.exists(os.path.join(halo, "halo.json")):
        if run([a.ecgtwin, "halo", a.model, "-o", halo, "-q"], os.path.join(a.work, "halo.log")):
            sys.exit("pose_sweep: halo failed")
    axes = os.path.join(a.work, "axes.json")
    if not os.path.exists(axes):
        if run([a.ecgtwin, "axes", os.path.join(halo, "heart.vtu"), "-o", axes, "-q"], os.path.join(a.work, "axes.log")):
            sys.exit("pose_sweep: axes failed")
    stim = os.path.join(a.work, "heart_stimuli.json")
    if not os.path.exists(stim):
        if run([a.ecgtwin, "stimuli", a.cal + "_stimuli.json", "--map", os.path.join(halo, "heart.nod"), "-o", stim, "-q"],
               os.path.join(a.work, "stimuli.log")):
            sys.exit("pose_sweep: stimuli failed")
    return halo, axes, stim


def evaluate(a, halo, axes, stim, pose):
    d = os.path.join(a.work, pose_name(pose))
    os.makedirs(d, exist_ok=True)
    log = os.path.join(d, "log.txt")
    e = a.ecgtwin
    steps = [
        [e, "transform", os.path.join(halo, "heart.vtu"), "--axes", axes] + transform_flags(pose) +
        ["--halo", os.path.join(halo, "halo.json"), "-q", "-o", os.path.join(d, "heart.vtu"),
         "--transform-json", os.path.join(d, "transform.json")],
        [e, "remesh", "--halo", os.path.join(halo, "halo.json"), "--heart", os.path.join(d, "heart.vtu"),
         "--json", os.path.join(d, "quality.json"), "-o", os.path.join(d, "model.vtu"), "-q", "--threads", "1"],
        [e, "extract", os.path.join(d, "model.vtu"), "--tissues", HEART, "-o", os.path.join(d, "heart_in_model.vtu"), "-q"],
        [e, "leadfield", os.path.join(d, "model.vtu"), "--electrodes", a.electrodes, "-o", os.path.join(d, "lf.json"),
         "-q", "--threads", "1"],
    ]
    for step in steps:
        if os.path.exists(os.path.join(d, "lf.json")):
            break
        if run(step, log):
            return {"pose": pose, "refused": step[1]}
    if not os.path.exists(os.path.join(d, "stimuli.json")):
        renumber(stim, read_nod(os.path.join(d, "heart_in_model.nod")), os.path.join(d, "stimuli.json"))
    out = []
    for name, beat in a.beats:
        fit = os.path.join(d, f"fit_{name}.json")
        if not os.path.exists(fit):
            if run([e, "calibrate", os.path.join(d, "model.vtu"), "--weights", os.path.join(d, "lf.json"), "--beat", beat,
                    "--stimuli", os.path.join(d, "stimuli.json"), "--cv", a.cal + "_cv.json", "--ap", a.cal + "_ap.json",
                    "--fixed-sites", "--activation-evaluations", "0", "--repolarisation-evaluations", "0",
                    "--out-stimuli", os.path.join(d, "s.json"), "--out-cv", os.path.join(d, "c.json"),
                    "--out-ap", os.path.join(d, "a.json"), "--out-ecg", os.path.join(d, f"ecg_{name}.csv"), "-o", fit,
                    "-q", "--threads", "1"], log):
                return {"pose": pose, "refused": "calibrate"}
        with open(fit) as f:
            out.append(dict({"pose": pose, "beat": name}, **summary(json.load(f))))
    return out


def search(a, halo, axes, stim, start, budget):
    """Compass search on the objective of the first beat; prints every pose it evaluates."""
    def score(pose):
        r = evaluate(a, halo, axes, stim, pose)
        for line in (r if isinstance(r, list) else [r]):
            print(json.dumps(line), flush=True)
        return r[0]["objective"] if isinstance(r, list) else float("inf")

    best, best_f, used = dict(start), score(start), 1
    step = {k: BOUND[k] / 2 for k in ORDER}
    while used < budget:
        moved = False
        for k in ORDER:
            for sign in (1, -1):
                value = round(best.get(k, 0.0) + sign * step[k], 6)
                if abs(value) > BOUND[k] + 1e-9 or used >= budget:
                    continue
                pose = dict(best)
                pose[k] = value
                f = score(pose)
                used += 1
                if f < best_f:
                    best, best_f, moved = pose, f, True
                    break
        if not moved:
            step = {k: v / 2 for k, v in step.items()}
    print(json.dumps({"best": best, "objective": best_f, "poses": used}), flush=True)


def main():
    p = argparse.ArgumentParser()
    p.add_argument("--ecgtwin", required=True)
    p.add_argument("--work", required=True)
    p.add_argument("--model", required=True)
    p.add_argument("--electrodes", required=True)
    p.add_argument("--cal", required=True, help="prefix of the _stimuli/_cv/_ap.json files")
    p.add_argument("--beat", action="append", required=True, help="NAME=mean.csv (repeatable)")
    p.add_argument("--search", type=int, default=0, help="compass search from the first POSE, this many poses")
    p.add_argument("poses", nargs="+")
    a = p.parse_args()
    a.beats = [b.split("=", 1) for b in a.beat]
    try:
        poses = [parse_pose(text) for text in a.poses]
    except ValueError as e:
        p.error(str(e))
    os.makedirs(a.work, exist_ok=True)
    halo, axes, stim = prepare(a)
    if a.search:
        search(a, halo, axes, stim, poses[0], a.search)
        return
    for pose in poses:
        r = evaluate(a, halo, axes, stim, pose)
        for line in (r if isinstance(r, list) else [r]):
            print(json.dumps(line), flush=True)


if __name__ == "__main__":
    main()
