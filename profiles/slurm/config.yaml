# Run the workflow on a SLURM cluster (snakemake-executor-plugin-slurm 2.8, Snakemake 9):
#   snakemake --workflow-profile profiles/slurm
#   snakemake --workflow-profile profiles/slurm --configfile config/full.yaml
# Each simulation case is one SLURM job (rule simulate: its runtime and mem_mb come from the
# rule, estimated per case from its particles and steps); compiling the Numba kernels is one
# more job, before them (on the compute nodes, whose CPUs the cache is built for). The
# aggregation and figure rules are localrules: they run where snakemake runs (short jobs
# that read every run; queueing them would cost more than they do).
#
# Adapt to your site: slurm_partition (`sinfo -s` lists the partitions) and, where the site
# wants one, slurm_account (`sacctmgr show associations user=$USER`). Many short cases: group
# them, e.g. 20 per SLURM job, with
#   --groups simulate=sims --group-components sims=20
# (docs/slurm.md). Without SLURM accounting (no slurmdbd; `sacct` fails) add
#   --slurm-status-command squeue
# (finished jobs must then stay in squeue long enough: MinJobAge of a few minutes or more).
executor: slurm
jobs: 200                   # SLURM jobs queued or running at once
latency-wait: 60            # shared file systems show new files late
keep-going: true            # an unstable run does not fail (--accept-unstable); others go on
rerun-incomplete: true
printshellcmds: true
retries: 1                  # a preempted or node-failed job is tried once more

default-resources:
  slurm_partition: "normal"         # your site's partition
  # slurm_account: "myproject"      # uncomment where the site wants an account
  runtime: 10                       # minutes
  mem_mb: 1000
  cpus_per_task: threads            # the rule's threads (simulate: 1, NUMBA_NUM_THREADS)

set-resources:
  warm_numba_cache:
    runtime: 15
    mem_mb: 2000
  # simulate: runtime and mem_mb come from the rule (sphshock.studies.grid.Study.runtime_minutes,
  # memory_mb); a setting here replaces them for every case, e.g.
  #   simulate:
  #     runtime: 120
  #     slurm_partition: "long"
