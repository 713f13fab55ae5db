# Snakemake (7.x) profile for SLURM clusters: every rule is one sbatch job.
#   snakemake -s pipelines/Snakefile --profile pipelines/profiles/slurm --config model=... out=...
# Adapt partition/account with --default-resources or by editing `cluster` below
# (e.g. add --partition=... --account=...). Logs go to slurm-logs/<rule>-<jobid>.log.
cluster: "mkdir -p slurm-logs && sbatch --parsable --job-name=ecgtwin.{rule} --cpus-per-task={threads} --mem={resources.mem_mb} --time={resources.runtime} --output=slurm-logs/{rule}-%j.log"
cluster-cancel: scancel
jobs: 100
latency-wait: 60
restart-times: 1
rerun-incomplete: true
printshellcmds: true
keep-going: true
default-resources:
  - mem_mb=2000
  - runtime=30
# Lead fields factorise the whole model (CHOLMOD): about 8 GB at 1M nodes (DESIGN.md);
# remeshing is bounded by its own time limits (remesh --gmsh-seconds/--cgal-seconds).
set-resources:
  - leadfield_reference:mem_mb=16000
  - leadfield_grid:mem_mb=16000
  - leadfield_tissue:mem_mb=16000
  - leadfield_set:mem_mb=16000
  - leadfield_variant:mem_mb=16000
  - leadfield_reference:runtime=60
  - remesh:runtime=30
