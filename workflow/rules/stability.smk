# The stability map (config `stability:`): `snakemake -j2 stability_map`, not part of `all`.
# Its cases are ordinary runs (results/runs/, made by the `simulate` rule); their summary is
# made by the rules of summarize.smk (per layout, then merged); `sphshock stability-map`
# classifies the cases, reads off the limiting density ratio per alpha_rho and draws the map.

STABILITY = configured_study("stability", "config: stability")

STABILITY_SUMMARY = f"{STABILITY_DIR}/summary.nc"


if STABILITY is not None:
    SUMMARIZED[STABILITY.summary_dir] = STABILITY  # summary: summarize.smk

    localrules:
        stability_map,

    rule stability_map:
        """Stable / unstable / inaccurate per case, the limiting density ratio per alpha_rho
        (printed, and in limits.txt), and the map."""
        input:
            summary=STABILITY_SUMMARY,
        output:
            cases=f"{STABILITY_DIR}/cases.csv",
            limits=f"{STABILITY_DIR}/limits.csv",
            text=f"{STABILITY_DIR}/limits.txt",
            figure=report(
                f"{STABILITY_DIR}/figures/stability_map{FIGURE_SUFFIX}",
                caption="../report/stability_study.rst",
                category="Stability and conservation",
            ),
        log:
            "logs/stability/map.log",
        params:
            code=code_digest("stability-map"),
            options=STABILITY.figure_options(),
        run:
            sphshock(
                *STABILITY.figure_verb,
                input.summary,
                *params.options,
                "--cases",
                output.cases,
                "--limits",
                output.limits,
                "--text",
                output.text,
                "--figure",
                output.figure,
                log=log[0],
                show=output.text,
            )
