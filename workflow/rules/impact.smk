# The plate-impact study (config `impact:`; docs/impact.md): part of the default sweep.
# Its cases (flyer x velocity x stack) are runs of a real-material scene with paths of their
# own, results/impact/runs/stack~S/flyer~F/velocity~V.nc; `sphshock impact summarize`
# measures them against the exact chain (sphshock/analysis/impact.py) and `sphshock impact
# figure` draws the transmitted stress against velocity. The logic is in
# sphshock/studies/impact.py.

from sphshock.studies.impact import (
    BENCHMARK_DIR as IMPACT_BENCHMARK_DIR,
    IMPACT_DIR,
    LOG_DIR as IMPACT_LOG_DIR,
    path_pattern as impact_path_pattern,
)

IMPACT = configured_study("impact")

IMPACT_FIGURE = f"{FIGURES}/impact/transmitted_stress{FIGURE_SUFFIX}"
# the study's part of `all` (none without the config block)
IMPACT_TARGETS = (
    [f"{IMPACT_DIR}/impact.nc", f"{IMPACT_DIR}/impact.txt", IMPACT_FIGURE] if IMPACT else []
)


if IMPACT is not None:

    localrules:
        impact_case_table,

    rule impact_case_table:
        """The impact cases, one row each (axes, scene overrides, paths)."""
        output:
            f"{IMPACT_DIR}/cases.tsv",
        log:
            "logs/impact/case_table.log",
        params:
            cases=IMPACT.case_digest(),
        run:
            sphshock(
                "cases",
                *CONFIG_ARGUMENTS,
                "--study",
                IMPACT.name,
                "--out",
                output[0],
                log=log[0],
            )

    rule impact_run:
        """One plate impact. A run that becomes unstable (tension: spall) writes its file
        (status=failed) and exits 0; it is measured up to its last output time."""
        input:
            warm=rules.warm_numba_cache.output[0],
        output:
            impact_path_pattern(),
        log:
            impact_path_pattern(IMPACT_LOG_DIR, ".log"),
        benchmark:
            impact_path_pattern(IMPACT_BENCHMARK_DIR, ".tsv")
        wildcard_constraints:
            stack="|".join(re.escape(s) for s in config["impact"]["stacks"]),
            flyer="|".join(re.escape(f) for f in config["impact"]["flyer"]),
            velocity=NUMBER_PATTERN,
        threads: 1
        resources:
            mem_mb=lambda wildcards: IMPACT.memory_mb(IMPACT.case_from_wildcards(wildcards)),
            runtime=lambda wildcards: IMPACT.runtime_minutes(IMPACT.case_from_wildcards(wildcards)),
        params:
            code=code_digest("run"),
            scene_digest=IMPACT.scene_digest(),
            scene=IMPACT.scene_source(),
            sets=lambda wildcards: IMPACT.set_arguments(IMPACT.case_from_wildcards(wildcards)),
            case=lambda wildcards: IMPACT.case_arguments(IMPACT.case_from_wildcards(wildcards)),
        run:
            sphshock(
                "run",
                params.scene,
                "--out",
                output[0],
                "--accept-unstable",
                *params.sets,
                *params.case,
                log=log[0],
            )

    rule impact_summary:
        """Every run's face stresses, pulses and plateaus against the exact chain (printed)."""
        input:
            cases=rules.impact_case_table.output[0],
            runs=[case.run_path for case in IMPACT.cases],
        output:
            nc=f"{IMPACT_DIR}/impact.nc",
            csv=f"{IMPACT_DIR}/impact.csv",
            text=f"{IMPACT_DIR}/impact.txt",
        log:
            "logs/impact/summary.log",
        params:
            code=code_digest("impact"),
            options=IMPACT.summary_options(),
        run:
            sphshock(
                *IMPACT.summary_verb,
                *input.runs,
                "--out",
                output.nc,
                "--csv",
                output.csv,
                "--text",
                output.text,
                *params.options,
                log=log[0],
            )

    rule impact_figure:
        """Transmitted stress against flyer velocity, one column per stack."""
        input:
            summary=f"{IMPACT_DIR}/impact.nc",
        output:
            report(
                IMPACT_FIGURE,
                caption="../report/impact.rst",
                category="Plate impact",
            ),
        log:
            "logs/impact/figure.log",
        params:
            code=code_digest("impact"),
        run:
            sphshock(*IMPACT.figure_verb, input.summary, "--out", output[0], log=log[0])
