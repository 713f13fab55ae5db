#!/usr/bin/python3
"""The fit table of one or more `ecgtwin calibrate` reports (fit.json), as Markdown: per
lead CC on QRS and T, rmse (mV), T polarity model/beat; then QRS, QT, the medians and the
issue's targets (QRS and QT within 10 ms, median CC >= 0.90 on QRS and T, no lead below
0.60, every T polarity right). Usage: fit_table.py NAME=fit.json [NAME=fit.json ...]"""
import json
import sys


def sign(p):
    return "+" if p > 0 else "−"


for arg in sys.argv[1:]:
    name, path = arg.split("=", 1)
    f = json.load(open(path))
    print(f"\n**{name}**\n")
    print("| lead | CC QRS | CC T | rmse QRS (mV) | rmse T (mV) | T model / beat |")
    print("|---|---|---|---|---|---|")
    for l in f["leads"]:
        print(f"| {l['lead']} | {l['cc_qrs']:.3f} | {l['cc_t']:.3f} | {l['rmse_qrs']:.3f} | {l['rmse_t']:.3f} | "
              f"{sign(l['t_polarity_model'])} / {sign(l['t_polarity_beat'])} |")
    q, t = f["qrs_ms"], f["qt_ms"]
    low = min(min(l["cc_qrs"], l["cc_t"]) for l in f["leads"])
    ok = (abs(q["model"] - q["beat"]) <= 10 and abs(t["model"] - t["beat"]) <= 10 and f["median_cc"]["qrs"] >= 0.9
          and f["median_cc"]["t"] >= 0.9 and low >= 0.6 and f["t_polarity_right"] == 12)
    print(f"\nQRS {q['model']:.0f} ms (beat {q['beat']:.0f}), QT {t['model']:.0f} ms (beat {t['beat']:.0f}); "
          f"median CC QRS {f['median_cc']['qrs']:.3f}, T {f['median_cc']['t']:.3f}; lowest lead CC {low:.3f}; "
          f"T polarity right in {f['t_polarity_right']}/12; gain {f['gain']:.2f}; targets {'met' if ok else 'NOT met'}")
