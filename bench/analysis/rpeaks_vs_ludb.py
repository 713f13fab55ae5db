#!/usr/bin/python3
"""R-peak accuracy and speed: ecgtwin's fused detector (bench_rpeaks) against the LUDB
manual annotations, next to py-ecg-detectors (Porr & Howell) on the same record.

usage: /usr/bin/python3 rpeaks_vs_ludb.py BENCH_RPEAKS [SHARED] [PY_ECG_DETECTORS_DIR]
  BENCH_RPEAKS          build-dir/bench/analysis/bench_rpeaks
  SHARED                the shared folder (default $ECGTWIN_SHARED or ../shared)
  PY_ECG_DETECTORS_DIR  a checkout of github.com/berndporr/py-ecg-detectors (not part of
                        this project; needs python3-pywt, numpy, scipy); skipped if absent
Prints one JSON document. Matching: a detection matches an annotated QRS peak within
50 ms; sensitivity and PPV count annotations and detections inside the annotated span
(first - 50 ms, last + 50 ms); errors are |detection - annotation| of matched beats (ms).
Record: LUDB record 1 (Kalyakulina et al., IEEE Access 2020; ODC-By 1.0).
"""
import json, os, subprocess, sys, time

import numpy as np

LEADS = ["i", "ii", "iii", "avr", "avl", "avf", "v1", "v2", "v3", "v4", "v5", "v6"]
NAMES = ["I", "II", "III", "aVR", "aVL", "aVF", "V1", "V2", "V3", "V4", "V5", "V6"]
TOL_MS = 50.0


def annotations(path):
    """QRS peaks ('N', code 1) of a WFDB annotation file (MIT format)."""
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
            if a == 1:
                out.append(t)
    return out


def score(det, ann, fs):
    tol = TOL_MS * fs / 1000.0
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


def main():
    exe = sys.argv[1]
    shared = sys.argv[2] if len(sys.argv) > 2 else os.environ.get("ECGTWIN_SHARED", "../shared")
    peer = sys.argv[3] if len(sys.argv) > 3 else os.environ.get("PY_ECG_DETECTORS", "")
    d = os.path.join(shared, "data", "ecg", "ludb-1")
    hea = os.path.join(d, "ludb-ecg.hea")
    ann = {n: annotations(os.path.join(d, "ludb-ecg." + l)) for n, l in zip(NAMES, LEADS)}
    ours = json.loads(subprocess.check_output([exe, hea, "--repeat", "200"]))
    ours_ii = json.loads(subprocess.check_output([exe, hea, "--repeat", "200", "--lead", "II"]))
    fs = ours["fs_hz"]
    out = {"units": {"time": "ms", "tolerance": "ms"}, "record": hea, "tolerance_ms": TOL_MS,
           "ecgtwin": {
               "fused_12_leads": {
                   "filter_ms_per_lead": ours["filter_ms_per_lead"],
                   "detect_ms_per_lead": ours["detect_ms_per_lead"],
                   "filter_cpu_ms_per_lead": ours["filter_cpu_ms_per_lead"],
                   "detect_cpu_ms_per_lead": ours["detect_cpu_ms_per_lead"],
                   "lead_II": score(ours["lead_r"]["II"], ann["II"], fs),
                   "all_leads_own_annotations": {n: score(ours["lead_r"][n], ann[n], fs) for n in NAMES},
               },
               "lead_II_only": {
                   "detect_ms_per_lead": ours_ii["detect_ms_per_lead"],
                   "filter_ms_per_lead": ours_ii["filter_ms_per_lead"],
                   "detect_cpu_ms_per_lead": ours_ii["detect_cpu_ms_per_lead"],
                   "filter_cpu_ms_per_lead": ours_ii["filter_cpu_ms_per_lead"],
                   "lead_II": score(ours_ii["lead_r"]["II"], ann["II"], fs),
               }}}
    tot = {"annotated": 0, "matched": 0, "detected": 0, "within_10ms": 0, "max_error_ms": 0.0}
    for s in out["ecgtwin"]["fused_12_leads"]["all_leads_own_annotations"].values():
        for k in ("annotated", "matched", "detected", "within_10ms"):
            tot[k] += s[k]
        tot["max_error_ms"] = max(tot["max_error_ms"], s["max_error_ms"] or 0.0)
    tot["sensitivity"] = tot["matched"] / tot["annotated"]
    tot["ppv"] = tot["matched"] / tot["detected"]
    out["ecgtwin"]["fused_12_leads"]["all_leads_total"] = tot
    if peer and os.path.isdir(peer):
        sys.path.insert(0, peer)
        from ecgdetectors import Detectors
        raw = np.fromfile(os.path.join(d, "ludb-ecg.dat"), dtype="<i2").reshape(-1, 12).astype(float)
        gains, base = [], []
        for line in open(hea).read().splitlines()[1:13]:
            g = line.split()[2]
            gains.append(float(g.split("(")[0]))
            base.append(float(g.split("(")[1].split(")")[0]))
        x = (raw[:, 1] - base[1]) / gains[1]
        det = Detectors(int(fs))
        peers = {}
        for name, fn in [("pan_tompkins", det.pan_tompkins_detector), ("two_average", det.two_average_detector),
                         ("hamilton", det.hamilton_detector), ("christov", det.christov_detector),
                         ("engzee", det.engzee_detector), ("swt", det.swt_detector), ("wqrs", det.wqrs_detector)]:
            try:
                r = fn(x)
            except Exception as e:  # a peer failing is a result too
                peers[name] = {"error": str(e)}
                continue
            reps = 20
            t0, c0 = time.perf_counter(), time.process_time()
            for _ in range(reps):
                fn(x)
            ms = (time.perf_counter() - t0) * 1000.0 / reps
            cpu = (time.process_time() - c0) * 1000.0 / reps
            peers[name] = {"ms_per_lead": ms, "cpu_ms_per_lead": cpu,
                           "lead_II": score([int(v) for v in r], ann["II"], fs)}
        out["py_ecg_detectors"] = peers
        best = min(p["ms_per_lead"] for p in peers.values() if "ms_per_lead" in p)
        o, one = out["ecgtwin"]["fused_12_leads"], out["ecgtwin"]["lead_II_only"]
        fused = o["detect_ms_per_lead"] + o["filter_ms_per_lead"]
        single = one["detect_ms_per_lead"] + one["filter_ms_per_lead"]
        pt = peers.get("pan_tompkins", {}).get("ms_per_lead")
        best_cpu = min(p["cpu_ms_per_lead"] for p in peers.values() if "cpu_ms_per_lead" in p)
        pt_cpu = peers.get("pan_tompkins", {}).get("cpu_ms_per_lead")
        fused_cpu = o["detect_cpu_ms_per_lead"] + o["filter_cpu_ms_per_lead"]
        single_cpu = one["detect_cpu_ms_per_lead"] + one["filter_cpu_ms_per_lead"]
        out["speedup"] = {
            "note": "single lead: that lead alone read, filtered (study filter) and detected",
            "fastest_peer_ms_per_lead": best,
            "fused_filter_and_detect_vs_fastest_peer": best / fused,
            "single_lead_filter_and_detect_vs_fastest_peer": best / single,
            "single_lead_filter_and_detect_vs_pan_tompkins": pt / single if pt else None,
            "single_lead_detect_only_vs_pan_tompkins": pt / one["detect_ms_per_lead"] if pt else None,
            "cpu": {"fastest_peer_ms_per_lead": best_cpu,
                    "fused_filter_and_detect_vs_fastest_peer": best_cpu / fused_cpu,
                    "single_lead_filter_and_detect_vs_pan_tompkins": pt_cpu / single_cpu if pt_cpu else None,
                    "single_lead_detect_only_vs_pan_tompkins":
                        pt_cpu / one["detect_cpu_ms_per_lead"] if pt_cpu else None}}
    print(json.dumps(out, indent=1))


if __name__ == "__main__":
    main()
