#!/usr/bin/python3
"""R-peak accuracy and speed: ecgtwin's detector (bench_rpeaks) against the LUDB manual
annotations, side by side with py-ecg-detectors (Porr & Howell) on the same leads.

usage: /usr/bin/python3 rpeaks_vs_ludb.py BENCH_RPEAKS [SHARED] [PY_ECG_DETECTORS_DIR]
  BENCH_RPEAKS          build-dir/bench/analysis/bench_rpeaks
  SHARED                the shared folder (default $ECGTWIN_SHARED or ../shared)
  PY_ECG_DETECTORS_DIR  a checkout of github.com/berndporr/py-ecg-detectors (not part of
                        this project; needs python3-pywt, numpy, scipy); skipped if absent
Prints one JSON document. Every LUDB record found under SHARED/data/ecg/ludb-* is used,
and every lead of it that has an annotation file. Per lead, against that lead's own
annotations:
  - ecgtwin fused over the 12 leads, with each fiducial rule (r_wave, dominant);
  - ecgtwin on that lead alone (read, study-filtered and detected), timed;
  - each py-ecg-detectors detector on that lead (physical units, mV), timed.
The two are timed interleaved, lead by lead. Matching: a detection matches an annotated
QRS peak within TOL ms (50 ms, and AAMI EC57's 150 ms for detection alone); sensitivity
and PPV count annotations and detections inside the annotated span (first - TOL, last +
TOL); errors are |detection - annotation| of matched beats (ms).
`annotated_complexes` lists every annotated QRS with its r apex and S nadir (raw signal,
from the pre-QRS level, inside the annotated onset..offset) and which one the annotation is
nearer to: the evidence for the fiducial rule (docs/analysis.md).
Record: LUDB (Kalyakulina et al., IEEE Access 2020; ODC-By 1.0).
"""
import glob, json, os, subprocess, sys, time

import numpy as np

LEADS = ["i", "ii", "iii", "avr", "avl", "avf", "v1", "v2", "v3", "v4", "v5", "v6"]
NAMES = ["I", "II", "III", "aVR", "aVL", "aVF", "V1", "V2", "V3", "V4", "V5", "V6"]
TOL_MS = 50.0
AAMI_TOL_MS = 150.0
CODES = {1: "N", 24: "p", 27: "t", 39: "(", 40: ")"}


def read_annotations(path):
    """(sample, symbol) of a WFDB annotation file (MIT format)."""
    w = np.fromfile(path, dtype="<u2")
    t, out, i = 0, [], 0
    while i < len(w):
        a, n = int(w[i]) >> 10, int(w[i]) & 1023
        i += 1
        if a == 0 and n == 0:
            break
        if a == 59:
            t += (int(w[i]) << 16) | int(w[i + 1])
            i += 2
        elif a == 63:
            i += (n + 1) // 2
        elif a in (60, 61, 62):
            pass
        else:
            t += n
            out.append((t, CODES.get(a, str(a))))
    return out


def annotations(path):
    """QRS peaks ('N', code 1) of a WFDB annotation file."""
    return [t for t, s in read_annotations(path) if s == "N"]


def score(det, ann, fs, tol_ms=TOL_MS):
    tol = tol_ms * fs / 1000.0
    lo, hi = ann[0] - tol, ann[-1] + tol
    det = [d for d in det if lo <= d <= hi]
    used, err = set(), []
    for a in ann:
        best = None
        for k, d in enumerate(det):
            if k not in used and abs(d - a) <= tol and (best is None or abs(d - a) < abs(det[best] - a)):
                best = k
        if best is not None:
            used.add(best)
            err.append(abs(det[best] - a) * 1000.0 / fs)
    tp = len(err)
    return {
        "annotated": len(ann), "detected": len(det), "matched": tp,
        "sensitivity": tp / len(ann) if ann else None,
        "ppv": tp / len(det) if det else None,
        "within_10ms": sum(e <= 10.0 for e in err),
        "mean_error_ms": float(np.mean(err)) if err else None,
        "max_error_ms": float(np.max(err)) if err else None,
    }


def total(scores):
    t = {k: sum(s[k] for s in scores) for k in ("annotated", "matched", "detected", "within_10ms")}
    t["sensitivity"] = t["matched"] / t["annotated"]
    t["ppv"] = t["matched"] / t["detected"] if t["detected"] else None
    t["max_error_ms"] = max((s["max_error_ms"] or 0.0) for s in scores)
    return t


def read_physical(hea):
    """#samples x #signals in physical units of a format-16 single-file record (LUDB)."""
    lines = [l for l in open(hea).read().splitlines() if l and not l.startswith("#")]
    nsig = int(lines[0].split()[1])
    gains, base, names = [], [], []
    for line in lines[1:1 + nsig]:
        f = line.split()
        g = f[2].split("/")[0]
        gains.append(float(g.split("(")[0]))
        base.append(float(g.split("(")[1].split(")")[0]) if "(" in g else 0.0)
        names.append(f[-1])
    raw = np.fromfile(os.path.join(os.path.dirname(hea), lines[1].split()[0]), dtype="<i2").reshape(-1, nsig)
    return (raw.astype(float) - np.array(base)) / np.array(gains), names


def complexes(x, ann, fs):
    """Each annotated QRS (raw signal minus its pre-QRS level, within the annotated onset and
    offset): the r apex and S nadir (for a dominant negative complex the nadir and the apex
    before it; otherwise the apex and the nadir after it) and which one the annotation is nearer."""
    out = []
    w, span = int(round(0.02 * fs)), int(round(0.1 * fs))
    for k, (t, s) in enumerate(ann):
        if s != "N" or k == 0 or k + 1 >= len(ann) or ann[k - 1][1] != "(" or ann[k + 1][1] != ")":
            continue
        on, off = ann[k - 1][0], ann[k + 1][0]
        wins = [x[s0:s0 + w] for s0 in range(max(0, on - span), on - w + 1)]
        level = min(wins, key=lambda v: v.max() - v.min()).mean() if wins else x[on]
        seg = x[on:off + 1] - level
        neg = -seg.min() > seg.max()
        if neg:  # S = the nadir; r = the apex before it (after it if nothing rises before)
            S = on + int(np.argmin(seg))
            r = on + int(np.argmax(seg[:S - on + 1]))
            if seg[r - on] <= 0:
                r = S + int(np.argmax(seg[S - on:]))
        else:  # R = the apex; S = the nadir after it
            r = on + int(np.argmax(seg))
            S = r + int(np.argmin(seg[r - on:]))
        rv, sv = float(seg[r - on]), float(seg[S - on])
        out.append({"annotation": t, "r_apex": r, "s_nadir": S, "r_mv": round(rv, 3), "s_mv": round(sv, 3),
                    "s_over_r": round(-sv / rv, 2) if rv > 0 else None,
                    "dominant": "negative" if neg else "positive",
                    "marked": "r" if abs(t - r) <= abs(t - S) else "S"})
    return out


def timed(fn, budget_s=0.6, max_reps=20):
    """Result of fn() and its mean wall and CPU ms per call over a few calls."""
    t0, c0 = time.perf_counter(), time.process_time()
    r = fn()
    first = time.perf_counter() - t0
    reps = int(max(3, min(max_reps, budget_s / max(first, 1e-6))))
    t0, c0 = time.perf_counter(), time.process_time()
    for _ in range(reps):
        fn()
    return r, (time.perf_counter() - t0) * 1000.0 / reps, (time.process_time() - c0) * 1000.0 / reps


def ours(exe, hea, *args):
    return json.loads(subprocess.check_output([exe, hea, "--repeat", "200", *args]))


def one_record(exe, hea, peer):
    stem = hea[:-4]
    x, sig = read_physical(hea)
    leads = [(n, l) for n, l in zip(NAMES, LEADS) if os.path.exists(stem + "." + l)]
    ann = {n: annotations(stem + "." + l) for n, l in leads}
    rule = {f: ours(exe, hea, "--fiducial", f) for f in ("r", "dominant")}
    fs = rule["r"]["fs_hz"]
    rec = {"record": hea, "fs_hz": fs, "leads": [n for n, _ in leads], "fused_12_leads": {}, "per_lead": {}}
    for f, o in rule.items():
        per = {n: score(o["lead_r"][n], ann[n], fs) for n, _ in leads}
        rec["fused_12_leads"]["r_wave" if f == "r" else "dominant"] = {
            "reference_lead": o["reference_lead"], "filter_ms_per_lead": o["filter_ms_per_lead"],
            "detect_ms_per_lead": o["detect_ms_per_lead"], "filter_cpu_ms_per_lead": o["filter_cpu_ms_per_lead"],
            "detect_cpu_ms_per_lead": o["detect_cpu_ms_per_lead"], "per_lead": per, "total": total(per.values())}
    det = None
    if peer:
        from ecgdetectors import Detectors
        det = Detectors(int(fs))
    for n, l in leads:
        j = sig.index(l) if l in sig else NAMES.index(n)
        one = ours(exe, hea, "--lead", n)
        ms = one["filter_ms_per_lead"] + one["detect_ms_per_lead"]
        cpu = one["filter_cpu_ms_per_lead"] + one["detect_cpu_ms_per_lead"]
        row = {"annotations": ann[n],
               "complexes": complexes(x[:, j], read_annotations(stem + "." + l), fs),
               "ecgtwin_lead_alone": {"ms": ms, "cpu_ms": cpu, "detect_ms": one["detect_ms_per_lead"],
                                      "detect_cpu_ms": one["detect_cpu_ms_per_lead"],
                                      "score": score(one["lead_r"][n], ann[n], fs)}}
        if det is not None:
            peers = {}
            for name, fn in [("pan_tompkins", det.pan_tompkins_detector), ("two_average", det.two_average_detector),
                             ("hamilton", det.hamilton_detector), ("christov", det.christov_detector),
                             ("engzee", det.engzee_detector), ("swt", det.swt_detector), ("wqrs", det.wqrs_detector)]:
                try:
                    r, pms, pcpu = timed(lambda: fn(x[:, j]))
                except Exception as e:  # a peer failing is a result too
                    peers[name] = {"error": str(e)}
                    continue
                r = [int(v) for v in r]
                peers[name] = {"ms": pms, "cpu_ms": pcpu, "score": score(r, ann[n], fs),
                               "score_150ms": score(r, ann[n], fs, AAMI_TOL_MS)}
            row["py_ecg_detectors"] = peers
            ok = {k: v for k, v in peers.items() if "ms" in v}
            fastest = min(ok, key=lambda k: ok[k]["ms"])
            row["speedup"] = {"fastest_peer": fastest,
                              "vs_fastest_peer": ok[fastest]["ms"] / ms,
                              "vs_fastest_peer_cpu": min(v["cpu_ms"] for v in ok.values()) / cpu,
                              "vs_pan_tompkins": ok["pan_tompkins"]["ms"] / ms if "pan_tompkins" in ok else None,
                              "vs_pan_tompkins_cpu": ok["pan_tompkins"]["cpu_ms"] / cpu if "pan_tompkins" in ok else None,
                              "detect_only_vs_pan_tompkins_cpu":
                                  ok["pan_tompkins"]["cpu_ms"] / one["detect_cpu_ms_per_lead"] if "pan_tompkins" in ok else None}
        rec["per_lead"][n] = row
    alone = [r["ecgtwin_lead_alone"]["score"] for r in rec["per_lead"].values()]
    rec["ecgtwin_lead_alone_total"] = total(alone)
    if det is not None:
        names = rec["per_lead"][leads[0][0]]["py_ecg_detectors"].keys()
        rec["py_ecg_detectors_total"] = {
            k: total([r["py_ecg_detectors"][k]["score"] for r in rec["per_lead"].values()
                      if "score" in r["py_ecg_detectors"][k]]) for k in names}
        sp = [r["speedup"] for r in rec["per_lead"].values()]
        rec["speedup_range"] = {k: [min(s[k] for s in sp), max(s[k] for s in sp)]
                                for k in ("vs_fastest_peer", "vs_fastest_peer_cpu", "vs_pan_tompkins", "vs_pan_tompkins_cpu",
                                          "detect_only_vs_pan_tompkins_cpu")}
    cx = [dict(c, lead=n) for n, r in rec["per_lead"].items() for c in r["complexes"]]
    neg = [c for c in cx if c["dominant"] == "negative"]
    rec["negative_dominant_complexes"] = {
        "count": len(neg), "marked_on_r": sum(c["marked"] == "r" for c in neg),
        "marked_on_S": [c for c in neg if c["marked"] == "S"],
        "s_over_r_range_of_those_marked_on_r": [min(c["s_over_r"] for c in neg if c["marked"] == "r"),
                                                max(c["s_over_r"] for c in neg if c["marked"] == "r")] if neg else None,
        "r_mv_range_of_those_marked_on_r": [min(c["r_mv"] for c in neg if c["marked"] == "r"),
                                            max(c["r_mv"] for c in neg if c["marked"] == "r")] if neg else None}
    return rec


def main():
    exe = sys.argv[1]
    shared = sys.argv[2] if len(sys.argv) > 2 else os.environ.get("ECGTWIN_SHARED", "../shared")
    peer = sys.argv[3] if len(sys.argv) > 3 else os.environ.get("PY_ECG_DETECTORS", "")
    peer = peer if peer and os.path.isdir(peer) else ""
    if peer:
        sys.path.insert(0, peer)
    heas = sorted(glob.glob(os.path.join(shared, "data", "ecg", "ludb-*", "*.hea")))
    out = {"units": {"time": "ms", "tolerance": "ms", "amplitude": "mV"}, "tolerance_ms": TOL_MS,
           "aami_tolerance_ms": AAMI_TOL_MS, "peer": peer or None,
           "records": [one_record(exe, h, peer) for h in heas]}
    print(json.dumps(out, indent=1))


if __name__ == "__main__":
    main()
