# Read automatically (workflow profile beside the Snakefile) unless --workflow-profile is given.
# A sweep keeps going past a failed job; unstable runs do not fail (they use --accept-unstable).
keep-going: true
# A job interrupted by a kill leaves no output (runs are written temp-then-rename), so it is
# safe to simply run it again.
rerun-incomplete: true
printshellcmds: false
