#!/usr/bin/env python3
"""Side-by-side point-source benchmark: ecgtwin's Eikonal solver and fim-python's CPU
solver (active list, float32) on the same Kuhn-split block (ecgtwin with its default
factored scheme and with the plain one) and velocities (fibres at an
arbitrary angle, 0.6/0.4/0.2 m/s), both scored against the exact solution
T = sqrt((x-x0)^T D^-1 (x-x0)) by distance bands in edge lengths. Both get the same
initial data: every node within `ball` edge lengths of x0 gets its exact time.

fim-python is a peer, never part of ecgtwin: check it out yourself (e.g. the `fetch`
tool of this workplace, or git), build its Cython extension in place with Debian's
cython3 and python3-dev (`/usr/bin/python3 setup.py build_ext --inplace`), and pass its
folder with --fimpy. Prints one JSON document on stdout.

  /usr/bin/python3 bench/eikonal/compare_fim_python.py --block build/bench/eikonal/eikonal_block \
      --fimpy /tmp/fimpy --n 20 40 79 --threads 2
"""
import argparse
import contextlib
import json
import os
import subprocess
import sys
import tempfile
import time

import numpy as np


def bands(points, t, exact, x0, h):
    r = np.linalg.norm(points - x0, axis=1) / h
    err = np.where(np.isfinite(t), t - exact, np.inf)
    with np.errstate(invalid="ignore", divide="ignore"):
        rel = err / exact
    out = []
    for lo, hi in [(3, 6), (6, 12), (12, 24), (24, np.inf), (3, np.inf)]:
        m = (r >= lo) & (r < hi)
        if not m.any():
            out.append({"lo": lo, "hi": str(hi), "count": 0})
            continue
        out.append({"lo": lo, "hi": "inf" if np.isinf(hi) else str(hi), "count": int(m.sum()),
                    "max_rel": float(np.abs(rel[m]).max()), "mean_rel": float(np.abs(rel[m]).mean()),
                    "max_abs": float(np.abs(err[m]).max()), "min_signed_rel": float(rel[m].min())})
    return out


def ratios(ours, fim):
    """ecgtwin (factored) / fim-python in the same run: wall times and band maxima."""
    r = {"setup_wall": ours["setup_wall"] / fim["setup_s"], "solve_wall": ours["solve_wall"] / fim["solve_s"],
         "total_wall": (ours["setup_wall"] + ours["solve_wall"]) / (fim["setup_s"] + fim["solve_s"])}
    if "solve_cpu_s" in fim:
        r["total_cpu"] = (ours["setup_cpu"] + ours["solve_cpu"]) / (fim["setup_cpu_s"] + fim["solve_cpu_s"])
    for b_ours, b_fim in zip(ours["bands"], fim["bands"]):
        if b_fim.get("count"):
            r[f"max_rel_{b_fim['lo']}-{b_fim['hi']}"] = b_ours["max_rel"] / b_fim["max_rel"]
    return r


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--block", required=True, help="the eikonal_block benchmark executable")
    ap.add_argument("--fimpy", required=True, help="folder of a fim-python checkout with its extension built")
    ap.add_argument("--n", type=int, nargs="+", default=[20, 40])
    ap.add_argument("--threads", type=int, default=2)
    ap.add_argument("--ball", type=float, default=2.5)
    ap.add_argument("--skip-fim-above", type=int, default=10**9, help="run fim-python only up to this many nodes")
    a = ap.parse_args()
    sys.path.insert(0, os.path.abspath(a.fimpy))
    os.environ["OMP_NUM_THREADS"] = str(a.threads)
    with contextlib.redirect_stdout(sys.stderr):  # fim-python prints when cupy is absent
        from fimpy.solver import create_fim_solver

    results = []
    with tempfile.TemporaryDirectory() as tmp:
        for n in a.n:
            prefix = os.path.join(tmp, f"b{n}")
            def run_block(scheme, write):
                args = [a.block, str(n), "--ball", str(a.ball), "--threads", str(a.threads), "--scheme", scheme]
                return json.loads(subprocess.run(args + (["--write", prefix] if write else []), check=True,
                                                 capture_output=True, text=True).stdout)
            ours = run_block("factored", True)
            ours_plain = run_block("plain", False)
            q = json.load(open(prefix + ".problem.json"))
            pts = np.fromfile(prefix + ".points.f64", dtype=np.float64).reshape(-1, 3)
            tets = np.fromfile(prefix + ".tets.i32", dtype=np.int32).reshape(-1, 4)
            m = q["metric_inverse"]
            Minv = np.array([[m[0], m[1], m[2]], [m[1], m[3], m[4]], [m[2], m[4], m[5]]])
            D = np.linalg.inv(Minv)
            x0 = np.array(q["x0"])
            h = q["edge"]
            d = pts - x0
            exact = np.sqrt(np.einsum("ij,jk,ik->i", d, Minv, d))
            ball = np.linalg.norm(d, axis=1) <= a.ball * h
            ball[np.argmin(np.linalg.norm(d, axis=1))] = True
            entry = {"n": n, "nodes": len(pts), "tets": len(tets), "ecgtwin": ours, "ecgtwin_plain": ours_plain}
            if len(pts) <= a.skip_fim_above:
                t0, c0 = time.perf_counter(), time.process_time()
                solver = create_fim_solver(pts, tets, np.broadcast_to(D, (len(tets), 3, 3)).astype(np.float32),
                                           precision=np.float32, device="cpu", use_active_list=True)
                t1, c1 = time.perf_counter(), time.process_time()
                t = np.asarray(solver.comp_fim(np.nonzero(ball)[0], exact[ball].astype(np.float32)), dtype=np.float64)
                t2, c2 = time.perf_counter(), time.process_time()
                # process_time: CPU of every thread of this process (fim-python's OpenMP threads too).
                entry["fim_python"] = {"setup_s": t1 - t0, "solve_s": t2 - t1, "setup_cpu_s": c1 - c0,
                                       "solve_cpu_s": c2 - c1, "bands": bands(pts, t, exact, x0, h)}
                entry["ratios_ecgtwin_over_fim"] = ratios(ours, entry["fim_python"])
            results.append(entry)
            print(json.dumps(entry), file=sys.stderr, flush=True)  # each size as soon as it is done
    print(json.dumps({"units": {"time": "ms", "wall": "s", "setup_s": "s", "solve_s": "s", "setup_cpu_s": "s",
                                "solve_cpu_s": "s", "bands": "edge lengths", "length": "mm", "ratios": "1"},
                      "problem": "point source, fibres along (1,2,3)/|.|, sheet from (-2,1,0.5), 0.6/0.4/0.2 m/s, "
                                 "20 mm block, x0 at the centre, exact times within ball_edges of x0",
                      "threads": a.threads, "ball_edges": a.ball, "runs": results}, indent=1))


if __name__ == "__main__":
    main()
