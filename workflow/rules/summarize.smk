# Aggregation: every case's run, benchmark and error table -> DIR/summary.nc and .csv, for
# each study summarised this way (by its directory DIR, the wildcard study_dir): the main
# sweep (results/) and, when configured, the stability map and the interface treatments
# (stability.smk and treatments.smk add theirs to SUMMARIZED). One summary per layout
# (they run in parallel; the exact solution of a scene is computed once per process for all
# its alpha_rho), then one merge:
#   DIR/summary/cases/layout~L.tsv -> DIR/summary/layout~L.{nc,csv} -> DIR/summary.{nc,csv}


localrules:
    case_table,
    case_table_layout,
    warm_exact_cache,
    summarize_layout,
    summarize,


rule case_table:
    """The cases of the study, one row each: axes, scene overrides, paths (for reading)."""
    output:
        CASES_TABLE,
    log:
        "logs/case_table.log",
    params:
        cases=STUDY.case_digest(),
    run:
        sphshock("cases", *CONFIG_ARGUMENTS, "--study", STUDY.name, "--out", output[0], log=log[0])


rule warm_exact_cache:
    """Compile the Numba kernels of the exact solutions once, before the parallel summaries."""
    output:
        "results/numba_exact_warm.json",
    log:
        "logs/warm_exact_cache.log",
    params:
        code=code_digest("warm-exact"),
    # a process of its own (not run:): it compiles on the other core while the SPH kernels
    # compile in Snakemake's process (Numba compiles one function at a time per process)
    shell:
        "sphshock warm-exact --out {output} > {log} 2>&1"


rule case_table_layout:
    """The cases of one layout: a change elsewhere in the grid leaves it (and its summary) be."""
    output:
        "{study_dir}/summary/cases/layout~{layout}.tsv",
    log:
        "logs/case_table/{study_dir}/layout~{layout}.log",
    params:
        cases=lambda wildcards: summarized(wildcards).case_digest(wildcards.layout),
    run:
        sphshock(
            "cases",
            *CONFIG_ARGUMENTS,
            "--study",
            summarized(wildcards).name,
            "--layout",
            wildcards.layout,
            "--out",
            output[0],
            log=log[0],
        )


rule summarize_layout:
    """Runs, benchmarks and error tables of one layout -> one partial summary."""
    input:
        warm=rules.warm_exact_cache.output,
        cases="{study_dir}/summary/cases/layout~{layout}.tsv",
        runs=lambda wildcards: [
            case.run_path for case in summarized(wildcards).select(layout=wildcards.layout)
        ],
        benchmarks=lambda wildcards: [
            case.benchmark_path for case in summarized(wildcards).select(layout=wildcards.layout)
        ],
    output:
        nc="{study_dir}/summary/layout~{layout}.nc",
        csv="{study_dir}/summary/layout~{layout}.csv",
    log:
        "logs/summarize/{study_dir}/layout~{layout}.log",
    params:
        code=code_digest("summarize"),
        options=lambda wildcards: summarized(wildcards).summary_options(),
    run:
        sphshock(
            "summarize",
            input.cases,
            "--out",
            output.nc,
            "--csv",
            output.csv,
            *params.options,
            log=log[0],
        )


rule summarize:
    """All layouts' summaries -> DIR/summary.nc (grid axes as dimensions) and a tidy CSV."""
    input:
        nc=lambda wildcards: expand(
            "{study_dir}/summary/layout~{layout}.nc",
            study_dir=wildcards.study_dir,
            layout=summarized_layouts(wildcards),
        ),
        csv=lambda wildcards: expand(
            "{study_dir}/summary/layout~{layout}.csv",
            study_dir=wildcards.study_dir,
            layout=summarized_layouts(wildcards),
        ),
    output:
        nc="{study_dir}/summary.nc",
        csv="{study_dir}/summary.csv",
    log:
        "logs/summarize/{study_dir}/merge.log",
    params:
        code=code_digest("summarize"),
    run:
        sphshock(
            "summarize",
            "--merge",
            *input.nc,
            "--out",
            output.nc,
            "--csv",
            output.csv,
            log=log[0],
        )
