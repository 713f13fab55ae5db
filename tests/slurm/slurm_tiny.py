"""The tiny study (pipelines/Snakefile, the reduced set of tests/pipeline/snakemake_tiny.py)
run twice: locally (`snakemake --cores 2`) and through pipelines/profiles/slurm on a
one-node SLURM cluster started here (munged, slurmctld, slurmd on localhost; stopped at
the end). Every output file of the SLURM run must equal the local run's byte for byte,
and every rule must have run as its own sbatch job. Skipped (77), saying why, when
slurm-wlm, munge or snakemake are not installed, or no cgroup filesystem is mounted."""
import filecmp
import os
import shutil
import subprocess
import sys
import time

here = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, here)
sys.path.insert(0, os.path.join(here, "..", "pipeline"))
import check_report  # noqa: E402
from one_node_cluster import ClusterError, OneNodeCluster, missing_programs  # noqa: E402

missing = missing_programs() + ([] if shutil.which("snakemake") else ["snakemake"])
if missing:
    print(f"skipped: not installed: {' '.join(missing)} (apt install slurm-wlm munge snakemake)")
    sys.exit(77)
# slurmd (22.05, Debian 12) initialises its cgroup plugin even with proctrack/linuxproc and
# task/none, and refuses to start where no cgroup filesystem is mounted (a bare chroot).
if not os.path.ismount("/sys/fs/cgroup"):
    print("skipped: no cgroup filesystem mounted at /sys/fs/cgroup: slurmd cannot start here")
    sys.exit(77)

exe = os.environ["ECGTWIN"]
src = os.environ["ECGTWIN_SOURCE_DIR"]
shared = os.environ.get("ECGTWIN_SHARED", os.path.join(src, "..", "shared"))
tiny = os.path.join(src, "meshes", "tiny.vtu")
config = [f"model={tiny}", "out=study", f"ecgtwin={exe}", f"shared={shared}", "subset=2",
          "bspm_rows=6", "study_variants=rot-pa+10 sca-10", "sobol=1",
          "anatomy=" + check_report.anatomy_mode(exe, tiny)]
snakefile = os.path.join(src, "pipelines", "Snakefile")
profile = os.path.join(src, "pipelines", "profiles", "slurm")


# Both runs happen in the same folder (the report names it) and with matplotlib set to
# write reproducible SVG files (no date, a fixed id salt instead of a random one).
os.makedirs("mplconfig", exist_ok=True)
with open("mplconfig/matplotlibrc", "w") as f:
    f.write("svg.hashsalt: ecgtwin\n")
figures_env = dict(os.environ, MPLCONFIGDIR=os.path.abspath("mplconfig"), SOURCE_DATE_EPOCH="0")


def snake(name, extra, env):
    """Runs the study in ./run, then renames it to ./name; returns the wall seconds."""
    os.makedirs("run")
    start = time.time()
    p = subprocess.run(["snakemake", "-s", snakefile, "--config"] + config + extra,
                       cwd="run", capture_output=True, text=True, env=env)
    if p.returncode != 0:
        sys.exit(f"snakemake {' '.join(extra)}: exit {p.returncode}\n"
                 f"{p.stdout[-3000:]}\n{p.stderr[-3000:]}")
    os.rename("run", name)
    return time.time() - start


def files_under(root):
    found = []
    for d, _, names in os.walk(root):
        found += [os.path.relpath(os.path.join(d, n), root) for n in names]
    return sorted(found)


for d in ("run", "local", "slurm", "cluster"):
    shutil.rmtree(d, ignore_errors=True)
t_local = snake("local", ["--cores", "2", "-q"], figures_env)

try:
    with OneNodeCluster("cluster", cpus=2) as cluster:
        t_slurm = snake("slurm", ["--profile", profile, "-q"], dict(figures_env, **cluster.env))
except ClusterError as e:
    sys.exit(f"the one-node SLURM cluster failed: {e}")

local_files = files_under("local/study")
slurm_files = files_under("slurm/study")
assert local_files == slurm_files, (sorted(set(local_files) ^ set(slurm_files)))
different = [f for f in local_files
             if not filecmp.cmp(os.path.join("local/study", f), os.path.join("slurm/study", f),
                                shallow=False)]
assert not different, f"{len(different)} files differ between the local and the SLURM run: {different[:20]}"

logs = os.listdir("slurm/slurm-logs")
rules = sorted({name.rsplit("-", 1)[0] for name in logs})
assert len(logs) >= 10 and "report" in rules and "leadfield_reference" in rules, (len(logs), rules)
print(f"SLURM run of the tiny study: {len(logs)} sbatch jobs ({len(rules)} rules), "
      f"{len(local_files)} output files identical to the local run byte for byte; "
      f"wall {t_slurm:.0f} s on SLURM, {t_local:.0f} s locally")
