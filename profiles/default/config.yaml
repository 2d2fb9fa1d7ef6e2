# Read automatically (workflow profile beside the Snakefile) unless --workflow-profile is given.
# A sweep keeps going past a failed job; unstable runs do not fail (they use --accept-unstable).
keep-going: true
# A job interrupted by a kill leaves no output (runs are written temp-then-rename), so it is
# safe to simply run it again.
rerun-incomplete: true
printshellcmds: false
# Jobs run in threads of this Snakemake process (every rule's `run:` calls `sphshock` in
# process, see workflow/rules/common.smk): the package is imported and the Numba kernels
# loaded once, not once per job (about 2 s each), and the kernels (nogil) step in parallel.
force-use-threads: true
# Jobs are chosen greedily, not by the default ILP solver: with 140 equal cases the ILP's
# rounds (a CBC subprocess and a re-evaluation of every job's input sizes after each job)
# held the interpreter lock so much that the runs' own solver times grew by a third
# (default sweep, warm cache: 95 s with ilp, 76 s with greedy, benchmarks/bench_study.py).
scheduler: greedy
