# Interface treatments side by side (config `treatments:`): `snakemake -j2 treatments`, not
# part of `all`. Its cases are ordinary runs (results/runs/.../mass_flux_form~F/..., made by
# the `simulate` rule); their summary is made by the rules of summarize.smk (per layout,
# then merged); sphshock/treatments.py reduces it per case, draws the work-precision
# comparison and checks the headline on the paper's benchmark.

from sphshock.treatments import TREATMENTS_DIR, treatments_study

try:
    TREATMENTS = treatments_study(config) if config.get("treatments") else None
except StudyError as err:
    raise WorkflowError(f"config: treatments: {err}")

TREATMENTS_SUMMARY = f"{TREATMENTS_DIR}/summary.nc"
TREATMENTS_SOURCES = module_sources("treatments", "study", "summary", "summary_figures",
                                    "errors", "exact", "plotting")


if TREATMENTS is not None:
    SUMMARIZED[TREATMENTS_DIR] = (TREATMENTS, "summary")      # summary: summarize.smk

    localrules:
        treatments,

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
