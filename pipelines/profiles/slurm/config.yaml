# Snakemake (7.x) profile for SLURM clusters: every rule is one sbatch job.
#   snakemake -s pipelines/Snakefile --profile pipelines/profiles/slurm --config model=... out=...
# Adapt partition/account by editing `cluster` below (e.g. add --partition=... --account=...).
# Logs go to slurm-logs/<rule>-<jobid>.log. Tested on a one-node SLURM cluster
# (tests/slurm/slurm_tiny.py: the outputs equal a local run byte for byte).
cluster: "mkdir -p slurm-logs && sbatch --parsable --job-name=ecgtwin.{rule} --cpus-per-task={threads} --mem={resources.mem_mb} --time={resources.runtime} --output=slurm-logs/{rule}-%j.log"
cluster-cancel: scancel
jobs: 100
latency-wait: 60
restart-times: 1
rerun-incomplete: true
printshellcmds: true
keep-going: true
# Memory (MB) and time (minutes) from measured peaks, scaled to the paper preset (10.7M
# tets, 1.7M nodes) with a margin; docs/howto-slurm.md gives the measurements.
default-resources:
  - mem_mb=4000
  - runtime=30
set-resources:
  - leadfield_reference:mem_mb=10000
  - leadfield_grid:mem_mb=10000
  - leadfield_tissue:mem_mb=10000
  - leadfield_set:mem_mb=10000
  - leadfield_variant:mem_mb=10000
  - bspm:mem_mb=10000
  - halo:mem_mb=5000
  - halo:runtime=60
  - remesh:mem_mb=2500
