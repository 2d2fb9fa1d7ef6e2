# Interface treatments side by side (config `treatments:`): `snakemake -j2 treatments`, not
# part of `all`. Its cases are ordinary runs (results/runs/.../mass_flux_form~F/..., made by
# the `simulate` rule); their summary is sphshock.summary's, per layout then merged;
# sphshock/treatments.py reduces it per case, draws the work-precision comparison and checks
# the headline on the paper's benchmark.

from sphshock.treatments import TREATMENTS_DIR, treatments_study

try:
    TREATMENTS = treatments_study(config) if config.get("treatments") else None
except StudyError as err:
    raise WorkflowError(f"config: treatments: {err}")

TREATMENTS_SUMMARY = f"{TREATMENTS_DIR}/summary.nc"
TREATMENTS_SOURCES = module_sources("treatments", "study", "summary", "summary_figures",
                                    "errors", "exact")


if TREATMENTS is not None:

    localrules:
        treatments_case_table,
        treatments_summarize_layout,
        treatments_summarize,
        treatments,

    rule treatments_case_table:
        """The treatments' cases of one layout, one row each (read by sphshock.summary)."""
        output:
            f"{TREATMENTS_DIR}/cases/layout~{{layout}}.tsv",
        params:
            cases=lambda wildcards: TREATMENTS.case_digest(wildcards.layout),
        log:
            "logs/treatments/case_table/layout~{layout}.log",
        run:
            TREATMENTS.write_case_table(output[0], log=log[0], layout=wildcards.layout)

    rule treatments_summarize_layout:
        """Error tables and cost of every case of one layout -> one partial summary."""
        input:
            warm=rules.warm_exact_cache.output,
            cases=f"{TREATMENTS_DIR}/cases/layout~{{layout}}.tsv",
            runs=lambda wildcards: [c.run_path for c in TREATMENTS.select(layout=wildcards.layout)],
            code=TREATMENTS_SOURCES,
        output:
            nc=f"{TREATMENTS_DIR}/summary/layout~{{layout}}.nc",
            csv=f"{TREATMENTS_DIR}/summary/layout~{{layout}}.csv",
        params:
            margin_h=config["summary"]["margin_h"],
            reference=reference_cells_option(),
        log:
            "logs/treatments/summarize/layout~{layout}.log",
        shell:
            "python -m sphshock.summary {input.cases} --out {output.nc} --csv {output.csv} "
            "--margin-h {params.margin_h} {params.reference} > {log} 2>&1"

    rule treatments_summarize:
        input:
            nc=expand(f"{TREATMENTS_DIR}/summary/layout~{{layout}}.nc",
                      layout=study_layouts(TREATMENTS)),
            csv=expand(f"{TREATMENTS_DIR}/summary/layout~{{layout}}.csv",
                       layout=study_layouts(TREATMENTS)),
            code=TREATMENTS_SOURCES,
        output:
            nc=TREATMENTS_SUMMARY,
            csv=f"{TREATMENTS_DIR}/summary.csv",
        log:
            "logs/treatments/summarize/merge.log",
        shell:
            "python -m sphshock.summary --merge {input.nc} --out {output.nc} --csv {output.csv} "
            "> {log} 2>&1"

    rule treatments:
        """Per-case measures, the work-precision figure and the headline check (printed)."""
        input:
            summary=TREATMENTS_SUMMARY,
            code=TREATMENTS_SOURCES,
        output:
            table=f"{TREATMENTS_DIR}/measures.csv",
            headline=f"{TREATMENTS_DIR}/headline.txt",
            figure=report(f"{TREATMENTS_DIR}/work_precision.png", category="Interface treatments"),
        params:
            layout=config["treatments"].get("headline_layout", "sandwich"),
            n=config["treatments"].get("headline_n_per_length", 400),
            layouts=" ".join(study_layouts(TREATMENTS)),
        log:
            "logs/treatments/compare.log",
        shell:
            "python -m sphshock.treatments {input.summary} --figure {output.figure} "
            "--table {output.table} --headline {output.headline} "
            "--headline-layout {params.layout} --headline-n {params.n} "
            "--layouts {params.layouts} 2> {log}; "
            "cat {output.headline}"
