"""Helpers of the remesh benchmarks (bench_remesh.py, side_by_side.py): bounded, timed runs
of a program and the boundary-triangle and quality checks on plain numpy arrays."""
import os, signal, subprocess, sys, tempfile
import numpy as np

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, os.path.join(HERE, "..", "..", "tests", "remesh"))
import remesh_check as rc  # noqa: E402,F401  (re-exported: check_variant, tets, dihedral_min, ...)

EXE = os.environ.get("ECGTWIN", "ecgtwin")


def timed(cmd, timeout=None, cwd=None):
    """Runs cmd under /usr/bin/time -f "%e %U %S %M" in its own process group, killed (the
    whole group: remesh forks its Gmsh/CGAL workers) after `timeout` s. Returns a dict: exit
    (None on timeout), wall, user, sys (s), peak_mib (largest resident set of the process
    and its waited-for children), stderr (the program's own)."""
    fd, tf = tempfile.mkstemp(prefix="time-", suffix=".txt")
    os.close(fd)
    p = subprocess.Popen(["/usr/bin/time", "-o", tf, "-f", "%e %U %S %M", *map(str, cmd)], cwd=cwd,
                         stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True, start_new_session=True)
    try:
        out, err = p.communicate(timeout=timeout)
        code = p.returncode
    except subprocess.TimeoutExpired:
        os.killpg(p.pid, signal.SIGKILL)
        out, err = p.communicate()
        code = None
    r = {"exit": code, "stdout": out, "stderr": err.strip()}
    try:
        with open(tf) as f:
            last = f.read().strip().splitlines()[-1].split()
        e, u, s, m = (float(x) for x in last[-4:])
        r.update(wall=e, user=u, sys=s, peak_mib=round(m / 1024, 1))
    except (IndexError, ValueError):
        r.update(wall=None, user=None, sys=None, peak_mib=None)
    os.remove(tf)
    # /usr/bin/time reports a signal as "Command terminated by signal N" on its -o file; the
    # exit code of time is then 128+N.
    if code is not None and code >= 128:
        r["signal"] = code - 128
    return r


def boundary_faces(T):
    """Faces (sorted ids, (k, 3)) used by exactly one tet of T ((n, 4))."""
    F, _ = rc.faces_of(T)
    u, c = np.unique(F, axis=0, return_counts=True)
    return u[c == 1]


def triangles_kept(T, tri):
    """How the boundary of the tets T relates to the input triangles tri ((k, 3), same ids):
    kept = input triangles that are a face of exactly one tet of T, missing = the others,
    extra = faces of T used once that are not input triangles."""
    b = boundary_faces(T)
    want = np.unique(np.sort(np.asarray(tri), axis=1), axis=0)
    both = np.concatenate([b, want])
    _, c = np.unique(both, axis=0, return_counts=True)
    kept = int(np.count_nonzero(c == 2))
    return {"kept": kept, "missing": int(len(want) - kept), "extra": int(len(b) - kept),
            "all_kept": bool(kept == len(want) and len(b) == kept)}


def quality(P, T):
    """Minimum dihedral angle (deg) of each tet, its minimum and the histogram in 10 deg bins,
    and the smallest signed volume (mm^3)."""
    d = rc.dihedral_min(P, T)
    h, _ = np.histogram(d, bins=np.arange(0, 100, 10))
    return {"tets": int(len(T)), "min_dihedral_deg": float(d.min()), "min_volume": float(rc.signed_volume(P, T).min()),
            "histogram_10deg": h.tolist(), "below_12": int(np.count_nonzero(d < 12))}


def cpu(r):
    return None if r.get("user") is None else round(r["user"] + r["sys"], 2)


def step_args(steps):
    """`ecgtwin transform` flags of a plan.json variant's steps (`ecgtwin cohort`)."""
    out = []
    for s in steps:
        if s["op"] == "scale":
            out += ["--scale", f"{s['factor']:g}"]
        elif s["op"] == "rotate":
            out += ["--rotate", f"{s['axis']}={s['deg']:g}"]
        else:
            out += ["--translate", f"{s['axis']}={s['mm']:g}"]
    return out
