# The campaign's settings.  Override any top-level key on the command line:
#   snakemake --config preset=smoke cases=PL4,AL2M4      (or: sphstudy campaign --preset smoke --cases PL4,AL2M4)
# Checked before any job runs (sphstudy.campaign.check_config): a bad value stops the workflow
# with a message naming the key and the allowed values.

# Simulation preset of `sphstudy run`: smoke (CI, minutes), demo (all 13 cases in about an hour on
# 2 cores), study (about an hour per case on 2 cores), quick (hours per case on a workstation),
# paper (a cluster).
preset: demo

# Table 2 cases to run: all, or a list / comma-separated string of names (PG6, PL4, AL2M5, ...).
cases: all

# Folder for everything the campaign writes: <results>/<preset>/... and <results>/accuracy/.
results: results

# Optional overrides of the preset's particle spacing (m) and end time (s); null keeps the preset's.
dx_m: null
t_end_s: null

# Welch segments over each probe record after its start-up, for the peak frequency, the phase and
# the wave speed: 1 is the paper's way ("interspectra computed via FFT", the error bar the FFT's
# resolution): bins of 1 / record, no coherence.  4 averages 7 overlapped segments, which gives a
# coherence but bins 4 times coarser: 217 Hz over the 18.5 ms a 20 ms study run leaves, too coarse
# for jets of a few hundred Hz.
spectrum_segments: 1

# Per-preset resources of one simulation job.  threads -> `sphstudy run --threads` and SLURM's
# --cpus-per-task (null: the preset's own, sphstudy/atomizer/presets.py); mem_mb -> --mem;
# runtime_min -> --time.  Locally, snakemake caps threads at --cores.
resources:
  smoke: {threads: null, mem_mb: 1000, runtime_min: 15}
  demo: {threads: null, mem_mb: 2000, runtime_min: 60}
  study: {threads: null, mem_mb: 2000, runtime_min: 180}
  quick: {threads: null, mem_mb: 8000, runtime_min: 720}
  paper: {threads: null, mem_mb: 32000, runtime_min: 4320}

# Command that runs sphstudy; null: this Python's `python -P -m sphstudy.cli`, so that jobs use the
# very package the workflow was started with, whatever the working directory (sphstudy.campaign.job_command).
sphstudy_command: null

# The accuracy study: `sphstudy validate CASE --n N --kernel K` over a sweep.  `sweep` picks one
# (override: --config accuracy_sweep=full).  Resolutions n count particles across each case's
# characteristic length (see sphstudy/cases/registry.py); they must be whole numbers >= 4.
accuracy:
  sweep: default
  threads: 1          # per validation run: two runs share a 2-core machine
  sweeps:
    # About 2 minutes on 2 cores: the single-phase cases with both kernels, two two-phase cases.
    default:
      poiseuille: {n: [10, 20, 40], kernels: [quintic, wendland_c2]}
      couette: {n: [10, 20, 40], kernels: [quintic, wendland_c2]}
      taylor_green: {n: [16, 25, 50], kernels: [quintic, wendland_c2]}
      hydrostatic: {n: [10, 20, 40], kernels: [quintic]}
      layered_couette: {n: [8, 10, 20], kernels: [quintic]}
      hagen_poiseuille: {n: [10, 20, 40], kernels: [quintic]}
    # An hour or more: every validation case, a wider range of resolutions, both kernels.
    full:
      poiseuille: {n: [10, 20, 40, 80], kernels: [quintic, wendland_c2]}
      couette: {n: [10, 20, 40, 80], kernels: [quintic, wendland_c2]}
      taylor_green: {n: [25, 50, 100, 200], kernels: [quintic, wendland_c2]}
      hydrostatic: {n: [10, 20, 40, 80], kernels: [quintic, wendland_c2]}
      laplace: {n: [10, 20, 30], kernels: [quintic, wendland_c2]}
      layered_couette: {n: [10, 20, 40], kernels: [quintic, wendland_c2]}
      shear_layer_stress: {n: [8, 16, 32], kernels: [quintic, wendland_c2]}
      square_droplet: {n: [10, 20], kernels: [quintic, wendland_c2]}
      oscillating_droplet: {n: [10, 20], kernels: [quintic, wendland_c2]}
      hagen_poiseuille: {n: [20, 40, 80], kernels: [quintic, wendland_c2]}
      jet_laplace: {n: [10, 20], kernels: [quintic, wendland_c2]}
      axis_droplet: {n: [10, 20], kernels: [quintic, wendland_c2]}
      rayleigh_plateau: {n: [8, 12, 16], kernels: [quintic, wendland_c2]}
    # Seconds: what the tests run.
    tiny:
      couette: {n: [8, 10], kernels: [quintic, wendland_c2]}
