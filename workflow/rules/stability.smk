# The stability map (config `stability:`): `snakemake -j2 stability_map`, not part of `all`.
# Its cases are ordinary runs (results/runs/, made by the `simulate` rule); their summary is
# sphshock.summary's, per layout then merged; sphshock/stability.py classifies the cases,
# reads off the limiting density ratio per alpha_rho and draws the map.

from sphshock.stability import STABILITY_DIR, stability_study

try:
    STABILITY = stability_study(config) if config.get("stability") else None
except StudyError as err:
    raise WorkflowError(f"config: stability: {err}")

STABILITY_SUMMARY = f"{STABILITY_DIR}/summary.nc"
STABILITY_SOURCES = module_sources("stability", "study", "summary", "summary_figures", "errors",
                                   "exact")


if STABILITY is not None:
    STABILITY_LAYOUTS = [name for name in STABILITY.layout_names
                         if any(case.layout == name for case in STABILITY.cases)]
    _cells = config["stability"].get("reference_cells") or config["summary"].get("reference_cells")
    STABILITY_REFERENCE = f"--reference-cells {int(_cells)}" if _cells else ""

    localrules:
        stability_case_table,
        stability_summarize_layout,
        stability_summarize,
        stability_map,

    rule stability_case_table:
        """The stability map's cases of one layout, one row each (read by sphshock.summary)."""
        output:
            f"{STABILITY_DIR}/cases/layout~{{layout}}.tsv",
        params:
            cases=lambda wildcards: STABILITY.case_digest(wildcards.layout),
        log:
            "logs/stability/case_table/layout~{layout}.log",
        run:
            STABILITY.write_case_table(output[0], log=log[0], layout=wildcards.layout)

    rule stability_summarize_layout:
        """Status and error table of every case of one layout -> one partial summary."""
        input:
            warm=rules.warm_exact_cache.output,
            cases=f"{STABILITY_DIR}/cases/layout~{{layout}}.tsv",
            runs=lambda wildcards: [c.run_path for c in STABILITY.select(layout=wildcards.layout)],
            code=STABILITY_SOURCES,
        output:
            nc=f"{STABILITY_DIR}/summary/layout~{{layout}}.nc",
            csv=f"{STABILITY_DIR}/summary/layout~{{layout}}.csv",
        params:
            margin_h=config["summary"]["margin_h"],
            reference=STABILITY_REFERENCE,
        log:
            "logs/stability/summarize/layout~{layout}.log",
        shell:
            "python -m sphshock.summary {input.cases} --out {output.nc} --csv {output.csv} "
            "--margin-h {params.margin_h} {params.reference} > {log} 2>&1"

    rule stability_summarize:
        input:
            nc=expand(f"{STABILITY_DIR}/summary/layout~{{layout}}.nc", layout=STABILITY_LAYOUTS),
            csv=expand(f"{STABILITY_DIR}/summary/layout~{{layout}}.csv",
                       layout=STABILITY_LAYOUTS),
            code=STABILITY_SOURCES,
        output:
            nc=STABILITY_SUMMARY,
            csv=f"{STABILITY_DIR}/summary.csv",
        log:
            "logs/stability/summarize/merge.log",
        shell:
            "python -m sphshock.summary --merge {input.nc} --out {output.nc} --csv {output.csv} "
            "> {log} 2>&1"

    rule stability_map:
        """Stable / unstable / inaccurate per case, the limiting density ratio per alpha_rho
        (printed, and in limits.txt), and the map."""
        input:
            summary=STABILITY_SUMMARY,
            code=STABILITY_SOURCES,
        output:
            cases=f"{STABILITY_DIR}/cases.csv",
            limits=f"{STABILITY_DIR}/limits.csv",
            text=f"{STABILITY_DIR}/limits.txt",
            figure=f"{STABILITY_DIR}/figures/stability_map.png",
        params:
            measure=config["stability"]["measure"],
            threshold=config["stability"]["threshold"],
            n=config["stability"].get("n_per_length") or STABILITY.cases[0].n_per_length,
        log:
            "logs/stability/map.log",
        shell:
            "python -m sphshock.stability map {input.summary} --measure {params.measure} "
            "--threshold {params.threshold} --n-per-length {params.n} --cases {output.cases} "
            "--limits {output.limits} --text {output.text} --figure {output.figure} 2> {log}"
