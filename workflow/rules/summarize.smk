# Aggregation: every case's run, benchmark and error table -> results/summary.nc and .csv.
# One summary per layout (they run in parallel; the exact solution of a scene is computed
# once per process for all its alpha_rho), then one merge.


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
    params:
        cases=STUDY.case_digest(),
    log:
        "logs/case_table.log",
    run:
        STUDY.write_case_table(output[0], log=log[0])


rule case_table_layout:
    """The cases of one layout: a change elsewhere in the grid leaves it (and its summary) be."""
    output:
        f"{SUMMARY_PARTS}/cases/layout~{{layout}}.tsv",
    params:
        cases=lambda wildcards: STUDY.case_digest(wildcards.layout),
    log:
        "logs/case_table/layout~{layout}.log",
    run:
        STUDY.write_case_table(output[0], log=log[0], layout=wildcards.layout)


rule warm_exact_cache:
    """Compile the Numba kernels of sphshock.exact once, before the parallel summaries."""
    input:
        module_sources("exact"),
    output:
        "results/numba_exact_warm.json",
    log:
        "logs/warm_exact_cache.log",
    shell:
        "python -m sphshock.study warm-exact --out {output} > {log} 2>&1"


rule summarize_layout:
    """Runs, benchmarks and error tables of one layout -> one partial summary."""
    input:
        warm=rules.warm_exact_cache.output if HAVE_ERRORS else [],
        cases=f"{SUMMARY_PARTS}/cases/layout~{{layout}}.tsv",
        runs=lambda wildcards: layout_runs(wildcards.layout),
        benchmarks=lambda wildcards: layout_benchmarks(wildcards.layout),
        code=SUMMARY_SOURCES,
    output:
        nc=f"{SUMMARY_PARTS}/layout~{{layout}}.nc",
        csv=f"{SUMMARY_PARTS}/layout~{{layout}}.csv",
    params:
        margin_h=config["summary"]["margin_h"],
        reference=reference_cells_option(),
    log:
        "logs/summarize/layout~{layout}.log",
    shell:
        "python -m sphshock.summary {input.cases} "
        "--out {output.nc} --csv {output.csv} --margin-h {params.margin_h} {params.reference} "
        "> {log} 2>&1"


rule summarize:
    """All layouts' summaries -> results/summary.nc (grid axes as dimensions) and a tidy CSV."""
    input:
        nc=expand(f"{SUMMARY_PARTS}/layout~{{layout}}.nc", layout=study_layouts()),
        csv=expand(f"{SUMMARY_PARTS}/layout~{{layout}}.csv", layout=study_layouts()),
        code=SUMMARY_SOURCES,
    output:
        nc=SUMMARY_NC,
        csv=SUMMARY_CSV,
    log:
        "logs/summarize/merge.log",
    shell:
        "python -m sphshock.summary --merge {input.nc} --out {output.nc} --csv {output.csv} "
        "> {log} 2>&1"
