"""`ecgtwin leadfield --solver` on the sample anatomy (meshes/tiny.vtu): the AMG path
(hypre BoomerAMG + CG, started without mpirun) prints nothing on stderr, writes lead
weights byte-identical at --threads 1 and 2 and with malloc in huge pages on and off
(GLIBC_TUNABLES), and agrees with CHOLMOD to 1e-8 relative at
--solver-tol 1e-10 (both solve the same grounded system; the issue's reciprocity bound),
to 3e-6 at the default tolerance 1e-8 (looser than at 1e-10, as it must be); the 12-lead
ECG (`ecg` verb) at --solver-tol 1e-8 and 1e-6 within 300 x the tolerance per lead.
`auto` picks CHOLMOD on this small model; an unknown solver is a usage error (exit 2)."""
import json, os, subprocess, sys
import numpy as np

if os.environ.get("ECGTWIN_WITH_AMG") == "OFF":
    print("skipped: built without the AMG solver (ECGTWIN_WITH_AMG=OFF)")
    sys.exit(77)
exe = os.environ["ECGTWIN"]
src = os.environ["ECGTWIN_SOURCE_DIR"]
m = os.path.join(src, "meshes", "tiny.vtu")


def run(*args, expect=0, quiet_stderr=True, env=None):
    p = subprocess.run([exe, *args], capture_output=True, text=True, env=env)
    if p.returncode != expect:
        sys.exit(f"ecgtwin {' '.join(args)}: exit {p.returncode}, expected {expect}\n{p.stderr}")
    if quiet_stderr and p.stderr:
        sys.exit(f"ecgtwin {' '.join(args)}: unexpected stderr:\n{p.stderr}")
    return p


run("utc", m, "-o", "utc.vtp", "-q")
run("electrodes", "utc.vtp", "-o", "el.json", "-q")
run("leadfield", m, "--electrodes", "el.json", "--solver", "cholmod", "-o", "lf_c.json", "-q")
run("leadfield", m, "--electrodes", "el.json", "--solver", "auto", "-o", "lf_auto.json", "-q")
for th in ("1", "2"):
    run("leadfield", m, "--electrodes", "el.json", "--solver", "amg", "--solver-tol", "1e-10", "--threads", th,
        "-o", f"lf_a{th}.json", "-q")
run("leadfield", m, "--electrodes", "el.json", "--solver", "amg", "-o", "lf_adef.json", "-q")
assert open("lf_a1.npy", "rb").read() == open("lf_a2.npy", "rb").read(), "amg W differs at 1 and 2 threads"
# The binary runs with malloc in transparent huge pages unless told otherwise
# (core/process.h): the same bytes with them off.
small_pages = dict(os.environ, GLIBC_TUNABLES="glibc.malloc.hugetlb=0")
run("leadfield", m, "--electrodes", "el.json", "--solver", "amg", "--solver-tol", "1e-10", "--threads", "1",
    "-o", "lf_small_pages.json", "-q", env=small_pages)
assert open("lf_a1.npy", "rb").read() == open("lf_small_pages.npy", "rb").read(), "amg W differs without huge pages"
# The metadata too, byte for byte, once its own file name (the "weights" entry) is aligned.
j1, j2 = open("lf_a1.json").read(), open("lf_a2.json").read()
assert '"lf_a1.npy"' in j1 and j1.replace('"lf_a1.npy"', '"lf_a2.npy"') == j2, "amg lf.json differs at 1 and 2 threads"
assert open("lf_auto.npy", "rb").read() == open("lf_c.npy", "rb").read(), "auto did not pick cholmod"
meta_a, meta_c = json.load(open("lf_a1.json")), json.load(open("lf_c.json"))
assert meta_a["solver"] == "amg" and meta_c["solver"] == "cholmod", (meta_a["solver"], meta_c["solver"])
assert json.load(open("lf_auto.json"))["solver"] == "cholmod"
Wa, Wc = np.load("lf_a1.npy"), np.load("lf_c.npy")
assert Wa.shape == Wc.shape == (9, len(meta_c["heart_nodes"])), (Wa.shape, Wc.shape)
scale = np.abs(Wc).max()
assert scale > 0
rel = np.abs(Wa - Wc).max() / scale
print(f"amg vs cholmod lead weights: max rel. difference {rel:.2e}")
assert rel < 1e-8, rel
assert not np.array_equal(Wa, Wc)  # two different solvers really ran
# The default tolerance (1e-8, chosen from the ECG's accuracy): W within 300 x it.
rel_def = np.abs(np.load("lf_adef.npy") - Wc).max() / scale
print(f"amg at the default tolerance vs cholmod: max rel. difference {rel_def:.2e}")
assert rel_def < 3e-6 and rel_def > rel, (rel_def, rel)
# What the tolerance costs the 12-lead ECG (the `ecg` verb on tiny's own activation): every
# lead within 300 x the tolerance of CHOLMOD's, relative L2 over the 600 ms.
run("eikonal", m, "--stimuli", os.path.join(src, "meshes", "tiny_stimuli.json"), "-o", "act.vtu", "-q")
run("leadfield", m, "--electrodes", "el.json", "--solver", "amg", "--solver-tol", "1e-6", "-o", "lf_a6.json", "-q")
ecgs = {}
for name in ("c", "adef", "a6"):
    run("ecg", "--weights", f"lf_{name}.json", "--activation", "act.vtu", "-o", f"ecg_{name}.csv", "-q")
    ecgs[name] = np.genfromtxt(f"ecg_{name}.csv", delimiter=",", names=True)
leads = ecgs["c"].dtype.names[1:]
assert len(leads) == 12, leads
for name, tol in (("adef", 1e-8), ("a6", 1e-6)):
    err = {l: np.linalg.norm(ecgs[name][l] - ecgs["c"][l]) / np.linalg.norm(ecgs["c"][l]) for l in leads}
    worst = max(err, key=err.get)
    print(f"ECG at --solver-tol {tol:g} vs cholmod: worst lead {worst} {err[worst]:.2e}, best {min(err.values()):.2e}")
    assert err[worst] < 300 * tol, (tol, err)
p = run("leadfield", m, "--electrodes", "el.json", "--solver", "lu", "-o", "bad.json", expect=2, quiet_stderr=False)
assert "solver" in p.stderr, p.stderr
assert not os.path.exists("bad.json")
