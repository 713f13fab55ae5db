#!/usr/bin/python3
"""Where a lead's T wave comes from, region by region of the ventricles.

    bench/calibration/v1_regions.py --ecgtwin build/apps/ecgtwin --model small.vtu --weights lf.json \
        --cal meshes/small_HR06004 [--leads V1,V2,aVL] [--beat HR06004.csv] [--tags tags.json]

The heart's nodes (those of the lead weights) are split by distance into the septum (both
blood pools nearer than the epicardium), the RV free wall and the LV free wall (the free
wall of the nearer pool); the epicardium is the heart nodes on a tet of any other tissue,
as `ecgtwin anatomy`'s transmural coordinate takes it (the base included here).

1. Coordinates (no parameter): per region the node count, the median wall thickness
   (distance to the nearest pool plus to the epicardium; in the septum to the two pools), the share of nodes on both the
   blood and the epicardium (a wall one node thick, whose transmural coordinate is 0: the
   endocardium wins), the mean transmural coordinate e, its correlation with the geometric
   fraction d_pool / (d_pool + d_epi), and per lead the transmural moment M = sum_h w_h e_h
   (w the lead's weights, V_m in mV to the lead in mV). A transmural gradient of ΔAPD ms
   changes the lead's T-wave area by about -(peak - rest - plateau_slope·APD)·ΔAPD·M.
2. T-wave area by APD term and region: the calibration's activation (`ecgtwin eikonal` with
   its stimuli and cv) and ap.json give every node's V_m; the lead's area (mV·ms, without
   the fit's gain) is integrated from 10 ms after the last activation to 5 tau_rep after the
   last repolarisation. Per region, what each APD term adds: the area with the term minus
   the area with that term removed in that region only. "base" is the area with no APD term.
   The coordinates are those of ecg_simulation.cpp (transmural from the model, apico-basal
   from the activated nodes' long axis, LV-RV by shortest edge paths to the blood pools).
3. With --beat: the transmural coordinate set to 0 in one region at a time (the model
   rewritten, the mesh hash ignores point data) and evaluated by `calibrate` with no
   evaluation: median CC QRS / T, T polarities right, and per lead the T-wave area
   (after the gain) and CC.

Exit 2 on bad arguments, 1 when an ecgtwin call fails (its stderr is printed), 3 when a
file cannot be read."""
import argparse
import json
import os
import subprocess
import sys
import tempfile

import meshio
import numpy as np
from scipy.sparse import coo_matrix
from scipy.sparse.csgraph import dijkstra
from scipy.spatial import cKDTree

REGIONS = ("septum", "RV free wall", "LV free wall")
DEFAULT_TAGS = {"myocardium": [1], "endocardium": [14], "lv_blood": [2], "rv_blood": [3]}  # `ecgtwin tags`
# forward/ap_template.h's defaults: every ap.json key is optional.
DEFAULT_AP = {"rest": -85, "peak": 25, "tau_up": 0.5, "plateau_slope": 0.09, "tau_rep": 24, "apd0": 320, "k": 0.6,
              "transmural_ms": 30, "apicobasal_ms": 30, "lvrv_ms": 0}


def run(cmd):
    p = subprocess.run(cmd, capture_output=True, text=True)
    if p.returncode:
        sys.stderr.write(f"{' '.join(cmd[:2])}: exit {p.returncode}\n{p.stderr}")
        sys.exit(1)


def lead_weights(lf_path):
    """Per lead name, the weight row of the lead (limb and augmented leads, V1-V6 against
    Wilson's central terminal)."""
    with open(lf_path) as f:
        lf = json.load(f)
    W = np.load(os.path.join(os.path.dirname(os.path.abspath(lf_path)), lf["weights"]))
    row = {e["name"]: W[i] for i, e in enumerate(lf["electrodes"])}
    R, L, F = row["R"], row["L"], row["F"]
    leads = {"I": L - R, "II": F - R, "III": F - L, "aVR": R - (L + F) / 2, "aVL": L - (R + F) / 2,
             "aVF": F - (R + L) / 2}
    leads.update({f"V{k}": row[f"V{k}"] - (R + L + F) / 3 for k in range(1, 7)})
    return np.array(lf["heart_nodes"]), leads


def regions(mesh, heart, tags):
    """Region masks over `heart`, the distances (mm) to the nearest pool and epicardium,
    which nodes lie on both surfaces, and the local wall thickness (mm)."""
    tag, tets, P = mesh.cell_data["tag"][0], mesh.cells[0].data, mesh.points
    nodes = lambda t: np.unique(tets[np.isin(tag, t)].ravel())  # noqa: E731
    wall_tags = tags["myocardium"] + tags["endocardium"]
    wall = nodes(wall_tags)
    other = nodes([t for t in np.unique(tag) if t not in wall_tags + tags["lv_blood"] + tags["rv_blood"]])
    dist = lambda s: cKDTree(P[np.intersect1d(wall, s)]).query(P[heart])[0]  # noqa: E731
    d_lv, d_rv, d_epi = dist(nodes(tags["lv_blood"])), dist(nodes(tags["rv_blood"])), dist(other)
    d_pool = np.minimum(d_lv, d_rv)
    septum = np.maximum(d_lv, d_rv) < d_epi
    masks = {"septum": septum, "RV free wall": ~septum & (d_rv < d_lv), "LV free wall": ~septum & (d_rv >= d_lv)}
    thickness = np.where(septum, d_lv + d_rv, d_pool + d_epi)  # pool to pool in the septum
    return masks, d_pool, d_epi, (d_pool == 0) & (d_epi == 0), thickness


def apicobasal(P, act):
    """ecg_simulation.cpp's apicobasal_coordinate: the active nodes' long axis, 0 apex, 1 base."""
    idx = np.where(np.isfinite(act))[0]
    X = P[idx] - P[idx].mean(0)
    axis = np.linalg.eigh(X.T @ X)[1][:, 2]
    z = X @ axis
    z = (z - z.min()) / max(z.max() - z.min(), 1e-12)
    if (z < 0.15).sum() > (z > 0.85).sum():
        z = 1 - z
    out = np.full(len(P), np.nan)
    out[idx] = z
    return out


def ventricle(mesh, tags):
    """ventricle_coordinate.cpp's LV-RV coordinate d_L / (d_L + d_R): shortest edge paths
    through the ventricular cells to the nodes of each blood pool."""
    tag, tets, P = mesh.cell_data["tag"][0], mesh.cells[0].data, mesh.points
    sel = tets[np.isin(tag, tags["myocardium"] + tags["endocardium"] + tags["lv_blood"] + tags["rv_blood"])]
    pairs = np.array([(a, b) for a in range(4) for b in range(4) if a < b])
    edges = np.unique(np.sort(np.column_stack([sel[:, pairs[:, 0]].ravel(), sel[:, pairs[:, 1]].ravel()]), 1), axis=0)
    i, j = edges[:, 0], edges[:, 1]  # once each: a sparse matrix adds up duplicates
    graph = coo_matrix((np.linalg.norm(P[i] - P[j], axis=1), (i, j)), shape=(len(P), len(P))).tocsr()
    pool = lambda t: np.unique(tets[np.isin(tag, t)].ravel())  # noqa: E731
    d_l = dijkstra(graph, directed=False, indices=pool(tags["lv_blood"]), min_only=True)
    d_r = dijkstra(graph, directed=False, indices=pool(tags["rv_blood"]), min_only=True)
    total = d_l + d_r
    with np.errstate(invalid="ignore", divide="ignore"):
        return np.where(np.isfinite(total), np.where(total > 0, d_l / total, 0.5), np.nan)


def coordinates_table(masks, d_pool, d_epi, both, thickness, e, leads, names):
    frac = np.where(both, np.nan, d_pool / np.maximum(d_pool + d_epi, 1e-12))
    print("| region | nodes | wall (mm) | on both surfaces | mean e | corr(e, geometric) | "
          + " | ".join(f"M {n}" for n in names) + " |")
    print("|---" * (6 + len(names)) + "|")
    for r in REGIONS + ("all",):
        mk = masks[r] if r != "all" else np.ones(len(e), bool)
        ok = mk & np.isfinite(frac) & np.isfinite(e)
        corr = np.corrcoef(e[ok], frac[ok])[0, 1]
        m = [np.nansum(leads[n][mk] * e[mk]) for n in names]
        print(f"| {r} | {mk.sum()} | {np.median(thickness[mk]):.1f} | {both[mk].mean():.2f} | "
              f"{np.nanmean(e[mk]):.2f} | {corr:.2f} | " + " | ".join(f"{x:+.4f}" for x in m) + " |")


def vm_area(ap, T, apd, w, t0, t1, dt=0.5):
    """sum_h w_h ∫ (V_m,h − rest) dt over [t0, t1), in blocks of nodes."""
    t = np.arange(t0, t1, dt)
    total = 0.0
    for s in range(0, len(T), 4096):
        tau = t[None, :] - T[s:s + 4096, None]
        up = 1 - np.exp(-np.clip(tau, 0, None) / ap["tau_up"])
        plateau = np.maximum(0, ap["peak"] - ap["rest"] - ap["plateau_slope"] * tau)
        down = 1 / (1 + np.exp(np.minimum(700, (tau - apd[s:s + 4096, None]) / ap["tau_rep"])))
        total += w[s:s + 4096] @ (np.where(tau >= 0, plateau * up * down, 0).sum(1) * dt)
    return total


def apd_terms(ap, T, e, z, v):
    clamp = lambda x: np.clip(np.nan_to_num(x), 0, 1)  # noqa: E731
    return {"activation (k)": -ap["k"] * (T - T.min()), "transmural": -ap["transmural_ms"] * clamp(e),
            "apico-basal": -ap["apicobasal_ms"] * (1 - clamp(z)), "LV-RV": -ap["lvrv_ms"] * clamp(v)}


def area_table(ap, T, terms, masks, leads, names):
    apd = ap["apd0"] + sum(terms.values())
    t0, t1 = T.max() + 10, (T + apd).max() + 5 * ap["tau_rep"]
    for n in names:
        w = leads[n]
        full = vm_area(ap, T, apd, w, t0, t1)
        base = vm_area(ap, T, np.full_like(apd, ap["apd0"]), w, t0, t1)
        print(f"\n{n}: T-wave area {full:+.2f} mV·ms without the gain (base, no APD term: {base:+.2f})")
        print("| term | " + " | ".join(REGIONS) + " | all |")
        print("|---" * (len(REGIONS) + 2) + "|")
        for name, tv in terms.items():
            if not np.any(tv):
                continue
            cells = [full - vm_area(ap, T, apd - np.where(masks[r], tv, 0), w, t0, t1) for r in REGIONS]
            cells.append(full - vm_area(ap, T, apd - tv, w, t0, t1))
            print(f"| {name} | " + " | ".join(f"{c:+.2f}" for c in cells) + " |")


def ablations(a, mesh, heart, masks, names, tmp):
    tag_flag = ["--tags", a.tags] if a.tags else []
    variants = [("as it is", None)] + [(f"e = 0 in the {r}", r) for r in REGIONS]
    print("\n| transmural coordinate | median CC QRS / T | T polarity right | "
          + " | ".join(f"{n} T area / CC" for n in names) + " |")
    print("|---" * (3 + len(names)) + "|")
    e0 = mesh.point_data["transmural"].copy()
    for label, r in variants:
        model = a.model
        if r is not None:
            e = e0.copy()
            nodes = heart[masks[r]]
            e[nodes] = np.where(e[nodes] >= 0, 0.0, e[nodes])
            mesh.point_data["transmural"] = e
            model = os.path.join(tmp, "model.vtu")
            meshio.write(model, mesh, binary=True)
        out = lambda name: os.path.join(tmp, name)  # noqa: E731
        run([a.ecgtwin, "calibrate", model, "--weights", a.weights, "--beat", a.beat] + tag_flag + ["--stimuli",
             a.cal + "_stimuli.json", "--cv", a.cal + "_cv.json", "--ap", a.cal + "_ap.json", "--fixed-sites",
             "--activation-evaluations", "0", "--repolarisation-evaluations", "0", "--out-stimuli", out("s.json"),
             "--out-cv", out("c.json"), "--out-ap", out("a.json"), "-o", out("fit.json"), "-q"])
        with open(out("fit.json")) as f:
            fit = json.load(f)
        by = {l["lead"]: l for l in fit["leads"]}
        print(f"| {label} | {fit['median_cc']['qrs']:.3f} / {fit['median_cc']['t']:.3f} | {fit['t_polarity_right']} | "
              + " | ".join(f"{by[n]['t_area_model']:+.1f} / {by[n]['cc_t']:.2f}" for n in names) + " |", flush=True)
    mesh.point_data["transmural"] = e0


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--ecgtwin", required=True)
    ap.add_argument("--model", required=True, help="the lead weights' model (tags, point data 'transmural')")
    ap.add_argument("--weights", required=True, help="lf.json of the model (lf.npy beside it)")
    ap.add_argument("--cal", required=True, help="prefix of the calibration's _stimuli/_cv/_ap.json")
    ap.add_argument("--leads", default="V1", help="leads to list (default V1)")
    ap.add_argument("--beat", help="the mean beat (CSV): also the ablations of part 3")
    ap.add_argument("--tags", help="tag table JSON (tissue name -> tag numbers); default numbering if absent")
    a = ap.parse_args()
    try:
        mesh = meshio.read(a.model)
        heart, leads = lead_weights(a.weights)
        with open(a.cal + "_ap.json") as f:
            apj = dict(DEFAULT_AP, **{k: v for k, v in json.load(f).items() if k in DEFAULT_AP})
        tags = dict(DEFAULT_TAGS)
        if a.tags:
            with open(a.tags) as f:
                tags.update({k: v for k, v in json.load(f).items() if k in DEFAULT_TAGS})
    except (OSError, ValueError, KeyError) as err:
        sys.stderr.write(f"v1_regions: {err}\n")
        sys.exit(3)
    names = a.leads.split(",")
    if any(n not in leads for n in names):
        ap.error(f"--leads: one of {', '.join(leads)}")
    masks, d_pool, d_epi, both, thickness = regions(mesh, heart, tags)
    e = mesh.point_data["transmural"][heart].astype(float)
    e[e < 0] = np.nan
    coordinates_table(masks, d_pool, d_epi, both, thickness, e, leads, names)
    with tempfile.TemporaryDirectory() as tmp:
        act_path = os.path.join(tmp, "act.vtu")
        run([a.ecgtwin, "eikonal", a.model] + (["--tags", a.tags] if a.tags else []) + ["--stimuli", a.cal + "_stimuli.json", "--cv", a.cal + "_cv.json",
             "-o", act_path, "-q"])
        act = meshio.read(act_path).point_data["activation"]
        z = apicobasal(mesh.points, act)[heart]
        T = act[heart]
        v = ventricle(mesh, tags)[heart] if apj["lvrv_ms"] else np.zeros(len(heart))
        area_table(apj, T, apd_terms(apj, T, e, z, v), masks, leads, names)
        if a.beat:
            ablations(a, mesh, heart, masks, names, tmp)


if __name__ == "__main__":
    main()
