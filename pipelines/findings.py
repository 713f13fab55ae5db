"""The table of findings: each row computed from this run's outputs, beside what the study
(Zappon et al. 2024) reports as quoted in the project's issues. Nothing here is typed in
except the study's column."""
import numpy as np

from studyio import LEADS, lag_ms, read_ecg

# What the project's issue texts quote from the study (issues 7 and 8). Where the issues do
# not quote the paper, the row says so rather than guessing its content.
STUDY = {
    "tissue": ("blood pools have the largest effect (about 37 % rmse on the QRS); liver "
               "negligible", "blood"),
    "position": ("not quoted in the project's issues (see Zappon et al. 2024, arXiv:2407.17146)", None),
    "orientation": ("not quoted in the project's issues (see Zappon et al. 2024)", None),
    "scaling": ("the ECG shifts by about ±23 ms for ±10 % scaling", 23.0),
    "electrode": ("not quoted in the project's issues (see Zappon et al. 2024)", None),
}


def qrs_rmse(t, ref, var, window=(0.0, 150.0)):
    m = (t >= window[0]) & (t <= window[1])
    num = np.linalg.norm(ref[m] - var[m], axis=0)
    den = np.linalg.norm(ref[m], axis=0)
    return np.where(den > 0, num / np.where(den > 0, den, 1), np.nan)


def tissue_row(cmetrics, cond_ecg, ref_ecg):
    if not cmetrics:
        return None
    t, R = read_ecg(ref_ecg)
    mean = {v: cmetrics[v]["mean"]["rmse"] for v in cmetrics}
    qrs = {v: float(np.nanmean(qrs_rmse(t, R, read_ecg(cond_ecg(v))[1]))) for v in cmetrics}
    top = max(mean, key=mean.get)
    low = min(mean, key=mean.get)
    ours = (f"largest: {top} (mean rmse {mean[top]:.3f}, QRS 0–150 ms {qrs[top]:.3f}); "
            f"smallest: {low} ({mean[low]:.3f}, QRS {qrs[low]:.3f})")
    agree = ("agrees on the largest" if top == STUDY["tissue"][1] else f"differs on the largest (ours: {top})")
    agree += "; agrees that liver is negligible" if low == "liver" else f"; smallest is {low}, not liver"
    return ("Tissue removal with the largest rmse", STUDY["tissue"][0], ours, agree)


def sensitive_leads(ametrics, prefix):
    vs = [v for v in ametrics if v.startswith(prefix) and v.endswith("_act")]
    if not vs:
        return None, vs
    M = np.array([[ametrics[v][lead]["rmse"] for lead in LEADS] for v in vs])
    score = np.nanmean(M, axis=0)
    order = np.argsort(-score)
    return [(LEADS[i], float(score[i])) for i in order[:3]], vs


def lead_rows(ametrics):
    rows = []
    for key, prefix, what in (("position", "tra-", "Leads most sensitive to heart position"),
                              ("orientation", "rot-", "Leads most sensitive to heart orientation")):
        top, vs = sensitive_leads(ametrics, prefix) if ametrics else (None, [])
        if top is None:
            why = "no such variant in this run" if ametrics else "the anatomy experiment did not run"
            rows.append((what, STUDY[key][0], f"not run ({why})", "—"))
            continue
        ours = ", ".join(f"{lead} ({s:.3f})" for lead, s in top) + \
            f" — mean rmse over the {len(vs)} {prefix}* variants"
        rows.append((what, STUDY[key][0], ours, "no study value to compare"))
    return rows


def scaling_row(anatomy_ecg, have):
    shifts = {}
    for v in ("sca+10_cv", "sca-10_cv", "sca+10_act", "sca-10_act"):
        if have(v):
            t, R = read_ecg(anatomy_ecg("ref_act"))
            shifts[v] = lag_ms(t, R, read_ecg(anatomy_ecg(v))[1])
    if not shifts:
        return ("Time shift of the ±10 % scalings", STUDY["scaling"][0],
                "not run (no scaling variant in this run, or no anatomy experiment)", "—")
    ours = "; ".join(f"{v}: {s:+.0f} ms" for v, s in shifts.items())
    cv = [s for v, s in shifts.items() if v.endswith("_cv")]
    if len(cv) == 2 and cv[0] > 0 > cv[1]:
        mag = 0.5 * (cv[0] - cv[1])
        agree = ("agrees in sign; " + ("similar size" if 0.5 <= mag / STUDY["scaling"][1] <= 2
                                        else f"smaller: ±{mag:.0f} ms (the sample heart activates "
                                             "in fewer ms than the study's)"))
    else:
        agree = "differs (prescribed-velocity shifts not of opposite sign)" if len(cv) == 2 else \
            "incomplete (both prescribed-velocity scalings needed)"
    return ("Time shift of the ±10 % scalings (cross-correlation lag, all leads)",
            STUDY["scaling"][0], ours, agree)


def electrode_row(emetrics, manifest):
    """Lead Vi changes only through electrode Vi when R, L, F stay put (WCT unchanged)."""
    si = [v for v in emetrics if v.startswith("si")]
    if not si:
        return ("Electrode whose SI shift matters most", STUDY["electrode"][0],
                "not run (no SI set in this run)", "—")
    moved_limbs = any(p["displacement_mm"].get(n, 0) > 0 for p in manifest["perturbations"]
                      for n in ("R", "L", "F"))
    score = {f"V{i}": float(np.mean([emetrics[v][f"V{i}"]["rmse"] for v in si])) for i in range(1, 7)}
    top = max(score, key=score.get)
    ours = f"{top} (mean rmse of lead {top} over {len(si)} SI sets: {score[top]:.3f}); " + \
        ", ".join(f"{k} {s:.3f}" for k, s in sorted(score.items(), key=lambda kv: -kv[1])[1:4])
    if moved_limbs:
        ours += " (limb electrodes moved too, so leads mix electrodes)"
    return ("Electrode whose SI shift matters most", STUDY["electrode"][0], ours,
            "no study value to compare")
