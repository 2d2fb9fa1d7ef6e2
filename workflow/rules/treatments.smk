# Interface treatments side by side (config `treatments:`): `snakemake -j2 treatments`, not
# part of `all`. Its cases are ordinary runs (results/runs/.../mass_flux_form~F/..., made by
# the `simulate` rule); their summary is made by the rules of summarize.smk (per layout,
# then merged); `sphshock treatments` reduces it per case, draws the work-precision
# comparison and checks the headline on the paper's benchmark.

TREATMENTS = configured_study("treatments", "config: treatments")

TREATMENTS_SUMMARY = f"{TREATMENTS_DIR}/summary.nc"


if TREATMENTS is not None:
    SUMMARIZED[TREATMENTS.summary_dir] = TREATMENTS  # summary: summarize.smk

    localrules:
        treatments,

    rule treatments:
        """Per-case measures, the work-precision figure and the headline check (printed)."""
        input:
            summary=TREATMENTS_SUMMARY,
        output:
            table=f"{TREATMENTS_DIR}/measures.csv",
            headline=f"{TREATMENTS_DIR}/headline.txt",
            figure=report(
                f"{TREATMENTS_DIR}/work_precision{FIGURE_SUFFIX}",
                caption="../report/treatments.rst",
                category="Interface treatments",
            ),
        log:
            "logs/treatments/compare.log",
        params:
            code=code_digest("treatments"),
            options=TREATMENTS.figure_options(),
        run:
            sphshock(
                *TREATMENTS.figure_verb,
                input.summary,
                "--figure",
                output.figure,
                "--table",
                output.table,
                "--headline",
                output.headline,
                *params.options,
                log=log[0],
                show=output.headline,
            )
