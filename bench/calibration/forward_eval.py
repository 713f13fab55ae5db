#!/usr/bin/python3
"""Time of one forward evaluation of `ecgtwin calibrate` (activation by the Eikonal solver +
the 12-lead ECG with the fixed lead weights) on a model: the calibration is run with N and
with 0 activation evaluations (same inputs, no repolarisation stage), and the difference
divided by N, so reading the mesh and the lead weights is not counted. Prints JSON (wall
and CPU seconds per evaluation). Usage:
  forward_eval.py ECGTWIN MODEL.vtu LF.json STIMULI.json BEAT.csv [--evaluations 10] [--threads 2]"""
import argparse
import json
import os
import resource
import subprocess
import tempfile
import time


def run(cmd):
    before = resource.getrusage(resource.RUSAGE_CHILDREN)
    t0 = time.perf_counter()
    subprocess.run(cmd, check=True, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    wall = time.perf_counter() - t0
    after = resource.getrusage(resource.RUSAGE_CHILDREN)
    return wall, (after.ru_utime - before.ru_utime) + (after.ru_stime - before.ru_stime)


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    for name in ("ecgtwin", "model", "lf", "stimuli", "beat"):
        ap.add_argument(name)
    ap.add_argument("--evaluations", type=int, default=10)
    ap.add_argument("--threads", type=int, default=2)
    a = ap.parse_args()
    with tempfile.TemporaryDirectory() as tmp:
        def cmd(n):
            return [a.ecgtwin, "calibrate", a.model, "--weights", a.lf, "--beat", a.beat, "--stimuli", a.stimuli,
                    "--fixed-sites", "--activation-evaluations", str(n), "--repolarisation-evaluations", "0",
                    "--threads", str(a.threads), "--out-stimuli", os.path.join(tmp, "s.json"),
                    "--out-cv", os.path.join(tmp, "c.json"), "--out-ap", os.path.join(tmp, "a.json"),
                    "-o", os.path.join(tmp, "fit.json"), "-q"]
        w0, c0 = run(cmd(0))
        w1, c1 = run(cmd(a.evaluations))
    n = a.evaluations
    print(json.dumps({"benchmark": "calibration_forward_evaluation", "model": os.path.basename(a.model),
                      "threads": a.threads, "evaluations": n, "units": "s",
                      "wall_per_evaluation": round((w1 - w0) / n, 3), "cpu_per_evaluation": round((c1 - c0) / n, 3),
                      "wall_setup": round(w0, 3), "load_average": os.getloadavg()[0]}, indent=1))


if __name__ == "__main__":
    main()
