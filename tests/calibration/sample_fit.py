"""The committed calibration of the tiny sample model (meshes/tiny_HR06004_{stimuli,cv,ap}.json)
still fits the recording it was fitted to, HR06004 of the shared CinC 2021 records
($ECGTWIN_SHARED/data/ecg/cinc2021; skipped, exit 77, when absent). The parameters are
evaluated as they are (`calibrate --fixed-sites` with no evaluation: only the fit report)
with the current Eikonal solver, so the bounds have margins that a solver change of a few
ms where fronts meet, or a re-fit, keep: the issue's targets where the fit meets them
(QRS and QT within 10 ms, median CC on the T wave >= 0.96, every T polarity right) and,
where it does not (median CC on the QRS 0.878 against 0.90, lowest lead V2's QRS 0.46
against 0.60, docs/calibration.md), bounds that catch a fit gone wrong: median QRS CC >=
0.86, no lead's QRS CC below 0.40, no lead's T CC below 0.80. The committed fit report
(meshes/tiny_HR06004_fit.json) must be reproduced (within 1 ms and 0.01 of CC).
Also: a short calibration that moves the sites writes files that reproduce its fit report
(the sites are simulated as the node lists written, not as the balls they move as)."""
import json
import os

from committed_fit import check_committed_report, evaluate, exe, run, skip_without_record, src

skip_without_record()
model = os.path.join(src, "meshes", "tiny.vtu")
cal = os.path.join(src, "meshes", "tiny_HR06004")


def read(path):
    with open(path) as f:
        return json.load(f)


fit = evaluate(model, cal)
leads = fit["leads"]
print("tiny vs HR06004:", fit["qrs_ms"], fit["qt_ms"], fit["median_cc"], "T polarity right", fit["t_polarity_right"])
print(" ".join(f"{l['lead']}:{l['cc_qrs']:.3f}/{l['cc_t']:.3f}" for l in leads))
assert len(leads) == 12, len(leads)
assert abs(fit["qrs_ms"]["model"] - fit["qrs_ms"]["beat"]) <= 10, fit["qrs_ms"]
assert abs(fit["qt_ms"]["model"] - fit["qt_ms"]["beat"]) <= 10, fit["qt_ms"]
assert fit["median_cc"]["t"] >= 0.96, fit["median_cc"]
wrong = [l["lead"] for l in leads if l["t_polarity_model"] != l["t_polarity_beat"]]
assert not wrong and fit["t_polarity_right"] == 12, ("T polarity wrong in", wrong)
assert fit["median_cc"]["qrs"] >= 0.86, fit["median_cc"]
low = [(l["lead"], l["cc_qrs"], l["cc_t"]) for l in leads if l["cc_qrs"] < 0.40 or l["cc_t"] < 0.80]
assert not low, ("leads below the bounds", low)
check_committed_report(fit, cal + "_fit.json")

# The files a site-moving calibration writes reproduce its report.
# From the anatomy's sites (node lists within 5 mm), which the calibration moves as balls.
run(exe, "calibrate", model, "--weights", "lf.json", "--beat", "beat.csv", "--stimuli",
    os.path.join(src, "meshes", "tiny_stimuli.json"), "--cv", cal + "_cv.json", "--ap", cal + "_ap.json",
    "--activation-evaluations", "8",
    "--repolarisation-evaluations", "3", "--site-box", "4", "--out-stimuli", "s8.json", "--out-cv", "c8.json",
    "--out-ap", "a8.json", "-o", "fit8.json", "-q")
run(exe, "calibrate", model, "--weights", "lf.json", "--beat", "beat.csv", "--stimuli", "s8.json", "--cv", "c8.json",
    "--ap", "a8.json", "--fixed-sites", "--activation-evaluations", "0", "--repolarisation-evaluations", "0",
    "--out-stimuli", "s0.json", "--out-cv", "c0.json", "--out-ap", "a0.json", "-o", "fit0.json", "-q")
moved, again = read("fit8.json"), read("fit0.json")
for key in ("qrs_ms", "qt_ms", "median_cc", "lag_ms", "gain"):
    assert moved[key] == again[key], (key, moved[key], again[key])
for a, b in zip(moved["leads"], again["leads"]):
    assert a == b, (a, b)
print("sample fit: ok")
