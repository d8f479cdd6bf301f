# Snakemake profile for a SLURM cluster (snakemake-executor-plugin-slurm >= 2.8):
#   sphstudy campaign --preset paper --profile slurm
#   snakemake --profile workflow/profiles/slurm --config preset=paper
# Run it on a login node; each simulation and analysis becomes one SLURM job, the aggregates run
# on the login node (localrules).  Add your account and partition under default-resources if
# your cluster needs them (slurm_account: ..., slurm_partition: ...).
executor: slurm
jobs: 100                      # at most this many jobs queued or running at once
latency-wait: 60               # shared file systems show a job's outputs late
rerun-incomplete: true         # a killed campaign picks up where it stopped
printshellcmds: true
retries: 1                     # one retry of a node failure; the simulation resumes from its checkpoint

# Without slurmdbd, sacct never answers and the plugin would wait forever: ask squeue instead.
slurm-status-command: squeue
# The plugin's default wait of 40 s before the first status check dominates short jobs.
slurm-init-seconds-before-status-checks: 5

# Per-rule resources -> sbatch: threads -> --cpus-per-task, mem_mb -> --mem, runtime (minutes)
# -> --time.  The rules declare them (the simulation's come from the preset in
# workflow/config/config.yaml); these are the defaults for rules that declare none.
default-resources:
  mem_mb: 1000
  runtime: 15
set-resources:
  analyse_case:
    mem_mb: 4000               # the paper preset's image records are large
    runtime: 30
  validate_case:
    mem_mb: 2000
    runtime: 60
