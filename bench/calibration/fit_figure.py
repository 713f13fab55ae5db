#!/usr/bin/python3
"""The calibrated model's ECG beside the recording's mean beat, lead by lead
(pipelines/figures.model_vs_beat), from `ecgtwin calibrate`'s --out-ecg and fit report.
Usage: fit_figure.py MEAN.csv MODEL_ECG.csv FIT.json TITLE OUT_BASE (writes .png/.svg)"""
import os
import sys

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "pipelines"))
import figures  # noqa: E402
import studyio  # noqa: E402

beat_csv, model_csv, fit_json, title, base = sys.argv[1:6]
tb, B = studyio.read_ecg(beat_csv)
tm, M = studyio.read_ecg(model_csv)
print(figures.model_vs_beat(tb, B, tm, M, studyio.read_json(fit_json), title, base)[0])
