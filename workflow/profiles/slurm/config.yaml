# SLURM profile (snakemake-executor-plugin-slurm):
#   snakemake --workflow-profile workflow/profiles/slurm --configfile config/config.yaml
# Each job is one sbatch job; rules marked `localrules` (the cheap collection/plot steps) run on
# the submitting host. Resources a rule declares itself (threads, resources:) take precedence over
# default-resources; set-resources below overrides both, per rule. Add your site's partition and
# account below (here, or in a copy of this folder): a --default-resources on the command line
# replaces this whole list, not one entry of it.
executor: slurm
jobs: 50                   # at most this many SLURM jobs queued or running at once
local-cores: 1             # the submitting host runs only the local rules
latency-wait: 60           # s to wait for a file written on a node to show on the shared filesystem
rerun-incomplete: true     # a job cut off by a node failure or timeout is redone
printshellcmds: true
default-resources:
  runtime: 30              # min; SLURM's --time
  mem_mb: 2000             # MB; SLURM's --mem (a tiny-to-paper DEM run peaks near 300 MB)
  cpus_per_task: 1
  # slurm_partition: short
  # slurm_account: myproject
set-resources:
  dem_run:
    runtime: 60
  calibrate:
    runtime: 60
  sensitivity:
    runtime: 60
