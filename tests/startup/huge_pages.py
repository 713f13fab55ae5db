"""The binary starts itself again with malloc in transparent huge pages
(GLIBC_TUNABLES=glibc.malloc.hugetlb=1) unless the caller's GLIBC_TUNABLES has a hugetlb
entry (core/process.h, start_with_huge_pages):
- for a verb's work (`info` on the tiny model), without GLIBC_TUNABLES or with another
  tunable only, the dynamic loader starts the program twice (LD_DEBUG=libs; once where
  /proc is not mounted); with glibc.malloc.hugetlb=0 or =1 set, once; `--version` and
  `--help` (no work) always once;
- the outputs do not depend on it: `eikonal` on the tiny model writes byte-identical
  files with huge pages on and off, and a refused input gives the same exit code and the
  same one line on stderr either way."""
import filecmp, os, subprocess, sys, tempfile

exe = os.environ["ECGTWIN"]
src = os.environ["ECGTWIN_SOURCE_DIR"]
mesh = os.path.join(src, "meshes", "tiny.vtu")
stimuli = os.path.join(src, "meshes", "tiny_stimuli.json")
FAILS = []


def env_with(tunables):
    env = {k: v for k, v in os.environ.items() if k != "GLIBC_TUNABLES"}
    if tunables is not None:
        env["GLIBC_TUNABLES"] = tunables
    return env


def run(args, tunables, debug=False):
    env = env_with(tunables)
    if debug:
        env["LD_DEBUG"] = "libs"
    return subprocess.run([exe, *args], capture_output=True, text=True, env=env)


def starts(tunables, args=("info", mesh)):
    p = run(list(args), tunables, debug=True)
    if p.returncode != 0:
        FAILS.append(f"{' '.join(args)} with GLIBC_TUNABLES={tunables!r}: exit {p.returncode}")
    return p.stderr.count("initialize program:")


# Without /proc (a bare chroot) there is no restart by design: then only the outputs are
# compared.
restarts = 2 if os.path.exists("/proc/self/exe") else 1
for tunables, want in [(None, restarts), ("glibc.malloc.check=0", restarts), ("glibc.malloc.hugetlb=0", 1),
                       ("glibc.malloc.hugetlb=1", 1), ("glibc.malloc.check=0:glibc.malloc.hugetlb=0", 1)]:
    got = starts(tunables)
    if got != want:
        FAILS.append(f"GLIBC_TUNABLES={tunables!r}: the program started {got} times, expected {want}")
for args in (["--version"], ["--help"], ["eikonal", "--help"]):
    if starts(None, args) != 1:
        FAILS.append(f"ecgtwin {' '.join(args)} restarted (it does no work)")

with tempfile.TemporaryDirectory() as d:
    outs = {}
    for label, tunables in [("on", None), ("off", "glibc.malloc.hugetlb=0")]:
        out = os.path.join(d, f"act_{label}.vtu")
        dat = os.path.join(d, f"act_{label}.dat")
        p = run(["eikonal", mesh, "--stimuli", stimuli, "-o", out, "--dat", dat, "-q"], tunables)
        if p.returncode != 0:
            FAILS.append(f"eikonal with huge pages {label}: exit {p.returncode}: {p.stderr}")
        outs[label] = (out, dat)
        bad = os.path.join(d, "bad.json")
        with open(bad, "w") as f:
            f.write('{"sites": [{"onset_ms": 0, "nodes": [999999]}]}')
        outs[label + "_bad"] = run(["eikonal", mesh, "--stimuli", bad, "-o", os.path.join(d, "x.vtu")], tunables)
    for a, b in zip(outs["on"], outs["off"]):
        if not filecmp.cmp(a, b, shallow=False):
            FAILS.append(f"{os.path.basename(a)} differs from {os.path.basename(b)}")
    on, off = outs["on_bad"], outs["off_bad"]
    if on.returncode != 3 or (on.returncode, on.stderr) != (off.returncode, off.stderr) or len(on.stderr.splitlines()) != 1:
        FAILS.append(f"refused input: exit {on.returncode} / {off.returncode}, stderr {on.stderr!r} / {off.stderr!r}")

if FAILS:
    sys.exit("\n".join(FAILS))
print("huge pages: restart and identical outputs checked")
