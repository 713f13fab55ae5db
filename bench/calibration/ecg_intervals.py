#!/usr/bin/python3
"""QRS duration, QT, T onset-end and the T polarity per lead of a 12-lead ECG CSV (a
simulated ECG of `ecgtwin ecg` or a mean beat of `ecgtwin beats --mean`), printed as JSON.

The same delineation for both: the spatial velocity s(t) = sqrt(sum_i (dV_i/dt)^2) marks
the QRS (onset and end where s first/last exceeds 6 % of its maximum around the largest
peak); the T wave is the largest bump of the baseline-corrected spatial magnitude after
QRS end + 60 ms; its onset and end are the tangent method on that magnitude (steepest
rise/fall intersected with the baseline). T polarity per lead: the sign of the lead's
area over the T wave (relative to the ECG level at the QRS onset); "biphasic" when the
smaller extremum of the other sign exceeds 40 % of the larger. Usage:
  ecg_intervals.py ECG.csv [--json out.json]"""
import argparse
import json
import sys

import numpy as np

LEADS = ["I", "II", "III", "aVR", "aVL", "aVF", "V1", "V2", "V3", "V4", "V5", "V6"]


def read(path):
    d = np.genfromtxt(path, delimiter=",", names=True)
    return np.asarray(d["time_ms"], float), np.column_stack([d[lead] for lead in LEADS])


def smooth(x, n):
    if n <= 1:
        return x
    k = np.ones(n) / n
    return np.apply_along_axis(lambda c: np.convolve(c, k, mode="same"), 0, x)


def delineate(t, X):
    dt = t[1] - t[0]
    Xs = smooth(X, max(1, int(round(4 / dt))))
    s = np.sqrt(np.sum(np.gradient(Xs, dt, axis=0) ** 2, axis=1))
    peak = int(np.argmax(s))
    thr = 0.06 * s[peak]
    # QRS: walk out from the velocity peak while s stays above the threshold, bridging gaps < 20 ms.
    gap = int(round(20 / dt))
    on = peak
    while on > 0 and np.any(s[max(0, on - gap):on] > thr):
        on -= 1
    off = peak
    while off < len(s) - 1 and np.any(s[off + 1:min(len(s), off + 1 + gap)] > thr):
        off += 1
    base = Xs[max(0, on - int(round(10 / dt))):on + 1].mean(axis=0)
    m = np.sqrt(np.sum((Xs - base) ** 2, axis=1))
    lo = off + int(round(60 / dt))
    tp = lo + int(np.argmax(m[lo:]))
    dm = np.gradient(m, dt)
    # End: steepest fall after the peak, intersected with the baseline level (end of the record's minimum).
    fall = tp + int(np.argmin(dm[tp:]))
    end_level = np.min(m[tp:])
    t_end = t[fall] + (m[fall] - end_level) / max(-dm[fall], 1e-12)
    rise_from = off + int(round(20 / dt))
    rise = rise_from + int(np.argmax(dm[rise_from:tp + 1])) if tp > rise_from else tp
    st_level = np.min(m[off:rise + 1])
    t_on = t[rise] - (m[rise] - st_level) / max(dm[rise], 1e-12)
    t_on = max(t_on, t[off])
    return dict(qrs_on=t[on], qrs_off=t[off], t_on=t_on, t_peak=t[tp], t_end=min(t_end, t[-1]), base=base)


def polarity(t, X, d):
    sel = (t >= d["t_on"]) & (t <= d["t_end"])
    out = {}
    for i, lead in enumerate(LEADS):
        v = X[sel, i] - d["base"][i]
        area = float(np.trapz(v, t[sel])) if sel.sum() > 1 else 0.0
        hi, lo = float(v.max()), float(v.min())
        big, small = (hi, -lo) if area >= 0 else (-lo, hi)
        kind = "+" if area >= 0 else "-"
        if small > 0.4 * big:
            kind = "biphasic" + kind
        out[lead] = dict(polarity=kind, area_mv_ms=round(area, 3), peak_mv=round(hi if area >= 0 else lo, 4))
    return out


def measure(path):
    t, X = read(path)
    d = delineate(t, X)
    return dict(ecg=path, qrs_ms=round(d["qrs_off"] - d["qrs_on"], 1), qt_ms=round(d["t_end"] - d["qrs_on"], 1),
                t_onset_end_ms=round(d["t_end"] - d["t_on"], 1), t_peak_after_qrs_onset_ms=round(d["t_peak"] - d["qrs_on"], 1),
                qrs_onset_ms=round(d["qrs_on"], 1), t_end_ms=round(d["t_end"], 1), t_wave=polarity(t, X, d))


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("ecg", nargs="+")
    a = ap.parse_args()
    out = [measure(p) for p in a.ecg]
    json.dump(out if len(out) > 1 else out[0], sys.stdout, indent=1)
    print()


if __name__ == "__main__":
    main()
