# Run the workflow on a SLURM cluster (snakemake-executor-plugin-slurm):
#   snakemake --workflow-profile profiles/slurm -j 200
#   snakemake --configfile config/full.yaml --workflow-profile profiles/slurm -j 200
# Set slurm_partition (and slurm_account if your site needs one) below, or on the command
# line: --default-resources slurm_partition=short slurm_account=myproject
# The aggregation and figure rules are localrules: they run where snakemake runs.
executor: slurm
jobs: 200
latency-wait: 60            # shared file systems show new files late
keep-going: true
rerun-incomplete: true
printshellcmds: true
retries: 1                  # a preempted or node-failed job is tried once more

default-resources:
  slurm_partition: "normal"        # edit for your site
  # slurm_account: "myproject"
  runtime: 10                       # minutes
  mem_mb: 1000
  cpus_per_task: 1

set-resources:
  warm_numba_cache:
    runtime: 15
    mem_mb: 2000
  # simulate: runtime and mem_mb come from the rule (estimated per case from its particles
  # and steps, sphshock.study.Study.runtime_minutes / memory_mb); override here if needed.

# Many short simulations: submit them in groups of 20 per SLURM job to spare the scheduler
# (each case still writes its own netCDF and benchmark file).
groups:
  simulate: sims
group-components:
  sims: 20
