"""Shared by the sample-fit tests: the HR06004 record (skipped, exit 77, when
$ECGTWIN_SHARED/data/ecg/cinc2021 is absent), the committed calibration of a model
evaluated as it is (no optimisation step), through the CLI chain the demo uses, and the
check that the committed fit report (meshes/*_HR06004_fit.json) is that evaluation's."""
import json
import os
import subprocess
import sys

exe = os.environ["ECGTWIN"]
src = os.environ["ECGTWIN_SOURCE_DIR"]
shared = os.environ.get("ECGTWIN_SHARED", os.path.join(src, "..", "shared"))
record = os.path.join(shared, "data", "ecg", "cinc2021", "HR06004.hea")


def skip_without_record():
    if not os.path.exists(record):
        print(f"skipped: {record} not found (set ECGTWIN_SHARED)")
        sys.exit(77)


def run(*args):
    p = subprocess.run(list(args), capture_output=True, text=True)
    if p.returncode != 0:
        sys.exit(f"{' '.join(args)}: exit {p.returncode}\n{p.stderr[-3000:]}")


def evaluate(model, cal):
    """The fit report (fit.json) of the files cal_{stimuli,cv,ap}.json on `model` against
    HR06004's mean beat: lead field, beat, then `calibrate` with zero evaluations."""
    run(exe, "utc", model, "-o", "utc.vtp", "-q")
    run(exe, "electrodes", "utc.vtp", "-o", "electrodes.json", "-q")
    run(exe, "leadfield", model, "--electrodes", "electrodes.json", "-o", "lf.json", "-q")
    run(exe, "beats", record, "-o", "beats.json", "--mean", "beat.csv", "-q")
    run(exe, "calibrate", model, "--weights", "lf.json", "--beat", "beat.csv", "--stimuli", cal + "_stimuli.json",
        "--cv", cal + "_cv.json", "--ap", cal + "_ap.json", "--fixed-sites", "--activation-evaluations", "0",
        "--repolarisation-evaluations", "0", "--out-stimuli", "s.json", "--out-cv", "c.json", "--out-ap", "a.json",
        "-o", "fit.json", "-q")
    with open("fit.json") as f:
        return json.load(f)


def check_committed_report(fit, path):
    """The fit report committed beside the parameters states what they give now: QRS and QT
    within 1 ms, medians and every lead's CC within 0.01 and the same T polarities as
    `fit` (a solver change that moves them further needs the committed report refreshed:
    docs/calibration.md, "The sample models, calibrated")."""
    with open(path) as f:
        committed = json.load(f)
    for key in ("qrs_ms", "qt_ms"):
        assert abs(fit[key]["model"] - committed[key]["model"]) <= 1, (path, key, fit[key], committed[key])
    for key in ("qrs", "t"):
        assert abs(fit["median_cc"][key] - committed["median_cc"][key]) <= 0.01, (path, fit["median_cc"], committed["median_cc"])
    assert fit["t_polarity_right"] == committed["t_polarity_right"], (path, fit["t_polarity_right"], committed["t_polarity_right"])
    for now, then in zip(fit["leads"], committed["leads"]):
        assert now["lead"] == then["lead"], (now["lead"], then["lead"])
        for key in ("cc_qrs", "cc_t"):
            assert abs(now[key] - then[key]) <= 0.01, (path, now["lead"], key, now[key], then[key])
        assert now["t_polarity_model"] == then["t_polarity_model"], (path, now["lead"], now, then)
    print(f"committed report {os.path.basename(path)}: reproduced")
