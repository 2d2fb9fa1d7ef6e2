# One simulation per case: `sphshock run` writes one netCDF (temporary file, then rename).


rule warm_numba_cache:
    """Compile the Numba kernels once, before any simulation starts (cache in sphshock/__pycache__)."""
    input:
        RUN_SOURCES,
    output:
        "results/numba_cache_warm.json",
    log:
        "logs/warm_numba_cache.log",
    benchmark:
        "results/benchmarks/warm_numba_cache.tsv"
    resources:
        mem_mb=2000,
        runtime=15,
    shell:
        "{PYTHON} -m sphshock.study warm --out {output} > {log} 2>&1"


rule simulate:
    """One case of the grid. An unstable run still writes its file (status=failed) and exits 0."""
    input:
        # ancient: a re-made flag alone does not make the runs stale; the sources do
        warm=ancient(rules.warm_numba_cache.output[0]),
        sources=RUN_SOURCES,
        scene=scene_inputs,
    output:
        RUN,
    params:
        scene=lambda wildcards: shlex.quote(STUDY.scene_source(wildcards.layout)),
        sets=lambda wildcards: STUDY.shell_arguments(case_of(wildcards)),
    log:
        RUN_LOG,
    benchmark:
        RUN_BENCHMARK
    threads: 1
    resources:
        mem_mb=lambda wildcards: STUDY.memory_mb(case_of(wildcards)),
        runtime=lambda wildcards: STUDY.runtime_minutes(case_of(wildcards)),
    shell:
        "NUMBA_NUM_THREADS={threads} {SPHSHOCK} run {params.scene} --out {output} "
        "--accept-unstable {params.sets} > {log} 2>&1"
