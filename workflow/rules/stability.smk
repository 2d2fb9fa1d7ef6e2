# The stability map (config `stability:`): `snakemake -j2 stability_map`, not part of `all`.
# Its cases are ordinary runs (results/runs/, made by the `simulate` rule); their summary is
# made by the rules of summarize.smk (per layout, then merged); `sphshock stability-map`
# classifies the cases, reads off the limiting density ratio per alpha_rho and draws the map.

from sphshock.studies.stability import stability_study

try:
    STABILITY = stability_study(config) if config.get("stability") else None
except StudyError as err:
    raise WorkflowError(f"config: stability: {err}")

STABILITY_SUMMARY = f"{STABILITY_DIR}/summary.nc"


if STABILITY is not None:
    SUMMARIZED[STABILITY_DIR] = (STABILITY, "stability")  # summary: summarize.smk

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
            figure=f"{STABILITY_DIR}/figures/stability_map.png",
        log:
            "logs/stability/map.log",
        params:
            code=code_digest("stability-map"),
            measure=config["stability"]["measure"],
            threshold=config["stability"]["threshold"],
            n=config["stability"].get("n_per_length") or STABILITY.cases[0].n_per_length,
        run:
            sphshock(
                "stability-map",
                input.summary,
                "--measure",
                params.measure,
                "--threshold",
                params.threshold,
                "--n-per-length",
                params.n,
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
