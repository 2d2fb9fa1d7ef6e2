# Accuracy and cost (config `accuracy:`): `snakemake -j2 accuracy_cost`, not part of `all`.
# The resolution grid's runs are ordinary cases made by the `simulate` rule under results/runs/;
# the effect runs (each effect switched off in turn) have their own paths. The logic is in
# sphshock/studies/accuracy.py and accuracy_summary.py.

from sphshock.studies.accuracy import (
    BASELINE,
    EFFECTS_BENCHMARK_DIR,
    EFFECTS_DIR,
    EFFECTS_LOG_DIR,
    SWITCHES,
    effect_path_pattern,
)

ACCURACY = configured_study("accuracy")

ACCURACY_DIR = "results/accuracy"
ACCURACY_NC = "results/accuracy_cost.nc"
ACCURACY_TEXT = "results/accuracy_cost.txt"
ACCURACY_FIGURES = f"{ACCURACY_DIR}/figures"


if ACCURACY is not None:

    localrules:
        accuracy_case_table,
        accuracy_effect_table,
        accuracy_summary,
        accuracy_figures,
        accuracy_cost,

    rule accuracy_case_table:
        """The accuracy grid's cases, one row each (their runs are the simulate rule's)."""
        output:
            f"{ACCURACY_DIR}/cases.tsv",
        log:
            "logs/accuracy/case_table.log",
        params:
            cases=ACCURACY.case_digest(),
        run:
            sphshock(
                "cases",
                *CONFIG_ARGUMENTS,
                "--study",
                ACCURACY.name,
                "--out",
                output[0],
                log=log[0],
            )

    rule accuracy_effect_table:
        """The effect runs, one row each: variant, resolution, the effect switched off."""
        output:
            f"{ACCURACY_DIR}/effects.tsv",
        log:
            "logs/accuracy/effect_table.log",
        params:
            runs=ACCURACY.effects_digest(),
        run:
            sphshock(
                "cases",
                *CONFIG_ARGUMENTS,
                "--study",
                ACCURACY.name,
                "--effects",
                "--out",
                output[0],
                log=log[0],
            )

    rule accuracy_effect_run:
        """One effect run: the effect layout's case with `effects.<off>=off` (none: all on).
        An unstable run writes its file (status=failed) and exits 0."""
        input:
            warm=rules.warm_numba_cache.output[0],
        output:
            effect_path_pattern(EFFECTS_DIR, ".nc"),
        log:
            effect_path_pattern(EFFECTS_LOG_DIR, ".log"),
        benchmark:
            effect_path_pattern(EFFECTS_BENCHMARK_DIR, ".tsv")
        wildcard_constraints:
            variant=r"[A-Za-z0-9_.-]+",
            off="|".join((BASELINE, *SWITCHES)),
        # two cores: with -j2 no other job of the workflow runs while an effect run is timed
        # (the solver itself uses one)
        threads: 2
        resources:
            mem_mb=lambda wildcards: STUDY.memory_mb(
                ACCURACY.effect_base_case(int(wildcards.n_per_length))
            ),
            runtime=lambda wildcards: STUDY.runtime_minutes(
                ACCURACY.effect_base_case(int(wildcards.n_per_length))
            ),
        params:
            code=code_digest("accuracy"),
            scene_digest=ACCURACY.scene_digest(ACCURACY.block["effects"]["layout"]),
            scene=lambda wildcards: ACCURACY.effect_scene_source(),
            sets=lambda wildcards: ACCURACY.effect_set_arguments(
                ACCURACY.effect_from_wildcards(wildcards)
            ),
            repeats=ACCURACY.effect_repeats(),
        run:
            sphshock(
                "accuracy",
                "timed-run",
                params.scene,
                "--out",
                output[0],
                "--repeats",
                params.repeats,
                *params.sets,
                log=log[0],
            )

    rule accuracy_summary:
        """Runs, benchmarks, error tables -> results/accuracy_cost.nc and the text table."""
        input:
            warm=rules.warm_exact_cache.output,
            cases=rules.accuracy_case_table.output[0],
            effects=rules.accuracy_effect_table.output[0],
            runs=[case.run_path for case in ACCURACY.cases],
            benchmarks=[case.benchmark_path for case in ACCURACY.cases],
            effect_runs=[e.run_path for e in ACCURACY.effect_cases()],
            effect_benchmarks=[e.benchmark_path for e in ACCURACY.effect_cases()],
        output:
            nc=ACCURACY_NC,
            text=ACCURACY_TEXT,
            csv=f"{ACCURACY_DIR}/cases_errors.csv",
        log:
            "logs/accuracy/summary.log",
        params:
            code=code_digest("accuracy"),
            options=ACCURACY.summary_options(),
        run:
            sphshock(
                *ACCURACY.summary_verb,
                input.cases,
                "--effects",
                input.effects,
                *params.options,
                "--out",
                output.nc,
                "--text",
                output.text,
                "--csv",
                output.csv,
                log=log[0],
            )

    rule accuracy_figures:
        """Work-precision, cost against resolution, and the cost of each effect (figures)."""
        input:
            summary=ACCURACY_NC,
        output:
            work_precision=report(
                f"{ACCURACY_FIGURES}/work_precision{FIGURE_SUFFIX}",
                caption="../report/accuracy_work_precision.rst",
                category="Accuracy and cost",
            ),
            cost=report(
                f"{ACCURACY_FIGURES}/cost_vs_resolution{FIGURE_SUFFIX}",
                caption="../report/accuracy_cost_vs_resolution.rst",
                category="Accuracy and cost",
            ),
            effects=report(
                f"{ACCURACY_FIGURES}/effects_cost{FIGURE_SUFFIX}",
                caption="../report/accuracy_effects.rst",
                category="Accuracy and cost",
            ),
        log:
            "logs/accuracy/figures.log",
        params:
            code=code_digest("accuracy"),
        run:
            sphshock(
                *ACCURACY.figure_verb,
                input.summary,
                "--work-precision",
                output.work_precision,
                "--cost",
                output.cost,
                "--effects",
                output.effects,
                log=log[0],
            )

    rule accuracy_cost:
        """The study's target: makes everything, then prints the cheapest-setting table."""
        input:
            text=ACCURACY_TEXT,
            figures=rules.accuracy_figures.output,
        log:
            "logs/accuracy/accuracy_cost.log",
        shell:
            "cat {input.text} | tee {log}"
