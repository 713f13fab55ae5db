"""Reading the study's outputs (ECG CSV, compare metrics, lead weights, activation) and
the body-surface potentials phi = W V_m at chosen instants (V_m from `ecgtwin sources`:
the AP template of docs/source_model.md is defined once, in the binary), for the figures
and the report."""
import csv
import json
import os

import numpy as np

LEADS = ["I", "II", "III", "aVR", "aVL", "aVF", "V1", "V2", "V3", "V4", "V5", "V6"]
METRICS = ["absvar_R_mv", "relvar_R", "absvar_S_mv", "relvar_S", "absvar_T_mv", "relvar_T",
           "rmse", "cc", "l2_mv", "l2_norm"]


def read_ecg(path):
    """ECG CSV -> (t [ms], X [samples x 12] mV) in the standard lead order."""
    d = np.genfromtxt(path, delimiter=",", names=True)
    return d["time_ms"], np.column_stack([d[lead] for lead in LEADS])


def variant_name(path):
    return os.path.splitext(os.path.basename(path))[0]


def read_metrics(path):
    """compare's CSV -> {variant: {lead or 'mean': {metric: float}}}, variants in file order."""
    out = {}
    with open(path) as f:
        for row in csv.DictReader(f):
            v = variant_name(row["variant"])
            out.setdefault(v, {})[row["lead"]] = {m: float(row[m]) for m in METRICS}
    return out


def metric_matrix(metrics, name, variants=None):
    """variants x 12 leads array of one metric."""
    variants = list(metrics) if variants is None else variants
    return np.array([[metrics[v][lead][name] for lead in LEADS] for v in variants])


def read_json(path):
    with open(path) as f:
        return json.load(f)


def vm_at_times(activation_vtu, times, ap_json=None, ecgtwin=None):
    """V_m (mV, nodes x len(times)) of the activation mesh's nodes at the given instants,
    from `ecgtwin sources` (the one definition of the AP template and the APD rule,
    forward/ap_template.h; the binary is $ECGTWIN unless given, ap.json $AP unless given)."""
    import subprocess
    import tempfile
    exe = ecgtwin or os.environ.get("ECGTWIN", "ecgtwin")
    cols = []
    with tempfile.TemporaryDirectory() as tmp:
        igb = os.path.join(tmp, "vm.igb")
        for t in times:
            cmd = [exe, "sources", activation_vtu, "--t0", repr(float(t)), "--samples", "1", "-o", igb, "-q"]
            ap = ap_json or os.environ.get("AP")
            if ap:
                cmd += ["--ap", ap]
            subprocess.run(cmd, check=True)
            with open(igb, "rb") as f:
                f.seek(1024)
                cols.append(np.frombuffer(f.read(), dtype="<f4").astype(float))
    return np.column_stack(cols)


def read_activation(path):
    import meshio
    m = meshio.read(path)
    return np.asarray(m.point_data["activation"], dtype=float).ravel()


def read_vtp_point_data(path, names):
    """Point-data arrays of a VTK XML PolyData file (VTK 9 reader)."""
    from vtkmodules.util.numpy_support import vtk_to_numpy
    from vtkmodules.vtkIOXML import vtkXMLPolyDataReader
    r = vtkXMLPolyDataReader()
    r.SetFileName(path)
    r.Update()
    pd = r.GetOutput().GetPointData()
    return {n: vtk_to_numpy(pd.GetArray(n)).astype(float).ravel() for n in names}


def potentials(lf_json, activation_vtu, times, ap_json=None):
    """Electrode potentials phi (electrodes x len(times)) from lead weights and the
    activation mesh of the lead weights' model (node for node, through heart_nodes)."""
    meta = read_json(lf_json)
    W = np.load(os.path.splitext(lf_json)[0] + ".npy")
    vm = vm_at_times(activation_vtu, times, ap_json)
    phi = W @ vm[np.asarray(meta["heart_nodes"], dtype=int)]
    names = [e["name"] for e in meta["electrodes"]]
    return names, phi


def twelve_leads(names, phi):
    """The 12 leads (rows) from electrode potentials (forward/ecg_leads.h)."""
    g = {n: phi[i] for i, n in enumerate(names)}
    R, L, F = g["R"], g["L"], g["F"]
    wct = (R + L + F) / 3
    rows = [L - R, F - R, F - L, R - (L + F) / 2, L - (R + F) / 2, F - (R + L) / 2]
    rows += [g[f"V{i}"] - wct for i in range(1, 7)]
    return np.array(rows)


def lag_ms(t, ref, var, max_lag=60):
    """Time shift (ms) of var against ref maximising their correlation, summed over the
    leads (positive: var later)."""
    dt = t[1] - t[0]
    n = int(round(max_lag / dt))
    best, arg = -np.inf, 0
    for k in range(-n, n + 1):
        if k >= 0:
            a, b = ref[: len(ref) - k], var[k:]
        else:
            a, b = ref[-k:], var[: len(var) + k]
        c = float(np.sum(a * b))
        if c > best:
            best, arg = c, k
    return arg * dt
