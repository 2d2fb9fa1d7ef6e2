"""The verbs the workflow's rules call (`sphshock cases`, `summarize`, `figure`, the
studies' steps, ...): their handlers ``cmd_<verb>``, dispatched by `sphshock.cli.main`
(`sphshock --help-all` lists them).

As in `sphshock.cli`, each handler imports the library only inside itself, so that
`sphshock.sources` reads from its imports which files the verb runs.
"""

from __future__ import annotations

import argparse
import json
import logging
from pathlib import Path

from . import console
from .checks import (
    InputError,
    check_inputs,
    check_output,
    read_dataset,
    read_run,
)
from .cli_parser import FIGURE_SUFFIXES
from .scene import load_scene

log = logging.getLogger("sphshock.cli")

# what a verb reading a summary asks for
SUMMARY = "a summary (.nc)"


def cmd_cases(args) -> int:
    """The cases of a study of a config (`sphshock.studies.registry`): their paths, their
    run commands, or with --out the case table the workflow's rules write (with --effects
    the accuracy study's effect runs)."""
    if args.out:
        check_output(args.out, (".tsv",))
    if args.effects and args.study != "accuracy":
        raise InputError("cases: --effects is the accuracy study's (give --study accuracy)")
    from .studies.config import load_config
    from .studies.registry import study_named

    study = study_named(args.study, load_config(*args.config, settings=args.settings), Path.cwd())
    if args.out and args.effects:
        study.write_effect_table(args.out)
        log.info("%d effect runs -> %s", len(study.effect_cases()), args.out)
        return 0
    if args.out:
        study.write_case_table(args.out, layout=args.layout)
        count = len(study.case_records(args.layout))
        log.info("%d %s -> %s", count, study.table_what, args.out)
        return 0
    for case in study.cases:
        if args.commands:
            print(
                f"sphshock run {study.case_scene_source(case)} --out {case.run_path} "
                f"--accept-unstable {study.shell_arguments(case)}",
                file=console.out(),
            )
        else:
            print(case.run_path, file=console.out())
    log.info("%d cases", len(study.cases))
    return 0


def cmd_warm_kernels(args) -> int:
    from .sph.warmup import warm_usual_kernels

    print(json.dumps(warm_usual_kernels(args.out), indent=1), file=console.out())
    return 0


def cmd_warm_exact(args) -> int:
    from .exact.solution import warm_exact_kernels

    print(json.dumps(warm_exact_kernels(args.out), indent=1), file=console.out())
    return 0


def cmd_summarize(args) -> int:
    check_inputs(*args.inputs, what="a case table (.tsv) or, with --merge, summary files")
    check_output(args.out, (".nc",))
    if args.csv:
        check_output(args.csv, (".csv",), "--csv")
    from .io import write_csv
    from .studies.summary import build_summary, merge_summary_files, read_case_table
    from .studies.summary_file import write_summary

    if args.merge:
        ds, tidy = merge_summary_files(args.inputs)
    else:
        if len(args.inputs) != 1:
            raise InputError("summarize: give one case table (or --merge with summary files)")
        cases = read_case_table(args.inputs[0], args.layout)
        ds, tidy = build_summary(
            cases, margin_h=args.margin_h, reference_cells=args.reference_cells
        )
    write_summary(ds, args.out)
    if args.csv:
        write_csv(tidy, args.csv)
    n, ok = ds.attrs["n_cases"], ds.attrs["n_completed"]
    log.info(
        "sphshock summarize: %d cases (%d completed, %d unstable) -> %s%s",
        n,
        ok,
        n - ok,
        args.out,
        f", {args.csv}" if args.csv else "",
    )
    return 0


FIGURE_OPTIONS = {
    "errors-vs-alpha-rho": ("layout", "n_per_length"),
    "stability-map": ("n_per_length",),
    "paper-profiles": ("times",),
}


def cmd_figure(args) -> int:
    missing = [
        f"--{n.replace('_', '-')}"
        for n in FIGURE_OPTIONS.get(args.name, ())
        if getattr(args, n) is None
    ]
    if missing:
        raise InputError(f"figure {args.name}: give {' and '.join(missing)}")
    check_inputs(*args.inputs, what="a summary (.nc), or run files")
    check_output(args.out, FIGURE_SUFFIXES)
    from .figures import summary as figures
    from .figures.profiles import profile_figure
    from .studies.summary_file import dense_layout

    if args.name == "momentum-drift":
        out = figures.momentum_drift(args.inputs, args.out)
    elif args.name == "paper-profiles":
        out = profile_figure(read_run(args.inputs[0]), args.times, args.out)
    else:
        ds = dense_layout(read_dataset(args.inputs[0], SUMMARY))
        if args.name == "errors-vs-alpha-rho":
            out = figures.errors_vs_alpha_rho(
                ds, args.layout, args.n_per_length, args.out, args.measure
            )
        elif args.name == "errors-vs-resolution":
            out = figures.errors_vs_resolution(ds, args.out, args.measure)
        elif args.name == "cost-vs-resolution":
            out = figures.cost_vs_resolution(ds, args.out)
        else:
            out = figures.stability_map(ds, args.n_per_length, args.out)
    log.info("sphshock figure: wrote %s", out)
    return 0


def cmd_accuracy(args) -> int:
    import pandas as pd

    if args.step == "summarize":
        check_inputs(args.cases, *([args.effects] if args.effects else []), what="a table (.tsv)")
        check_output(args.out, (".nc",))
    elif args.step == "keep-fastest":
        check_inputs(*args.runs, what="run files")
        check_output(args.out, (".nc",))
    elif args.step == "timed-run":
        load_scene(args.scene, args.overrides)  # a bad scene stops before any run
        check_output(args.out, (".nc",))
        if args.repeats < 1:
            raise InputError(f"accuracy timed-run: --repeats {args.repeats}: give 1 or more")
    else:
        check_inputs(args.summary, what="accuracy_cost.nc")
        for option in ("work_precision", "cost", "effects"):
            if getattr(args, option, None):
                check_output(
                    getattr(args, option), FIGURE_SUFFIXES, f"--{option.replace('_', '-')}"
                )
    from .figures.accuracy import cost_figure, effects_figure, work_precision_figure
    from .io import write_csv, write_text
    from .studies.accuracy_report import text_report
    from .studies.accuracy_summary import build, keep_fastest, timed_runs
    from .studies.summary import read_case_table
    from .studies.summary_file import write_summary

    if args.step == "keep-fastest":
        log.info("sphshock accuracy: kept %s", keep_fastest(args.runs, args.out))
        return 0
    if args.step == "timed-run":
        from .cli import cmd_run

        kept = timed_runs(_runner(args, cmd_run), args.repeats, args.out)
        log.info("sphshock accuracy: kept %s", kept)
        return 0
    if args.step == "summarize":
        cases = read_case_table(args.cases)
        effects = pd.read_csv(args.effects, sep="\t") if args.effects else None
        ds, tidy = build(
            cases,
            effects,
            thresholds=args.thresholds,
            variable=args.variable,
            target=args.target,
            fit_min_n=args.fit_min_n,
            cost=args.cost,
            margin_h=args.margin_h,
            reference_cells=args.reference_cells,
        )
        write_summary(ds, args.out)
        if args.csv:
            write_csv(tidy, args.csv)
        text = text_report(ds)
        if args.text:
            write_text(text, args.text)
        print(text, file=console.out())
        return 0
    ds = read_dataset(args.summary, "accuracy_cost.nc")
    if args.step == "table":
        print(text_report(ds), end="", file=console.out())
        return 0
    for kind, draw in (
        ("work_precision", work_precision_figure),
        ("cost", cost_figure),
        ("effects", effects_figure),
    ):
        out = getattr(args, kind)
        if out:
            if kind == "effects" and "effect_wall_seconds" not in ds:
                raise InputError(f"{args.summary}: the summary has no effect runs")
            log.info("sphshock accuracy: wrote %s", draw(ds, out))
    return 0


def _runner(args, cmd_run):
    """`sphshock run SCENE --set ... --out PATH --accept-unstable` of the arguments, as a
    function of PATH (for `accuracy timed-run`)."""

    def run_once(path: Path) -> int:
        return cmd_run(
            argparse.Namespace(
                scene=args.scene, overrides=args.overrides, case=[], out=path, accept_unstable=True
            )
        )

    return run_once


def cmd_stability_map(args) -> int:
    check_inputs(args.summary, what="the stability study's summary (.nc)")
    for path, suffixes in (
        (args.cases, (".csv",)),
        (args.limits, (".csv",)),
        (args.text, (".txt",)),
        (args.figure, FIGURE_SUFFIXES),
    ):
        check_output(path, suffixes, "output")
    from .figures.stability import stability_map_figure
    from .io import write_csv, write_text
    from .studies.stability import classify, limits, limits_text
    from .studies.summary_file import dense_layout

    summary = dense_layout(read_dataset(args.summary, SUMMARY))
    table = classify(summary, args.measure, args.threshold)
    lim = limits(table)
    text = limits_text(table, lim)
    write_csv(table, args.cases)
    write_csv(lim, args.limits)
    write_text(text, args.text)
    stability_map_figure(table, lim, args.figure, args.n_per_length)
    print(text, end="", file=console.out())
    log.info(
        "sphshock stability-map: wrote %s, %s, %s, %s",
        args.cases,
        args.limits,
        args.text,
        args.figure,
    )
    return 0


def cmd_treatments(args) -> int:
    if args.headline and (args.headline_layout is None or args.headline_n is None):
        raise InputError("treatments: --headline needs --headline-layout and --headline-n")
    check_inputs(args.summary, what="the treatments summary (.nc)")
    check_output(args.figure, FIGURE_SUFFIXES, "--figure")
    check_output(args.table, (".csv",), "--table")
    from .figures.treatments import work_precision_figure
    from .io import write_csv, write_text
    from .studies.summary_file import dense_layout
    from .studies.treatments import case_measures, headline_report

    measures = case_measures(dense_layout(read_dataset(args.summary, SUMMARY)))
    write_csv(measures, args.table)
    work_precision_figure(measures, args.figure, layouts=args.layouts)
    if args.headline:
        text = headline_report(measures, args.headline_layout, args.headline_n)
        write_text(text, args.headline)
        print(text, file=console.out())
    log.info("sphshock treatments: %d cases -> %s, %s", len(measures), args.table, args.figure)
    return 0


def cmd_impact(args) -> int:
    if args.step == "measure":
        ds = read_run(args.run)
        from .analysis.impact import impact_measures, measures_text
        from .analysis.plateau_errors import run_scene
        from .scene.quantities import unit_system

        scene = run_scene(ds)
        faces, rear = impact_measures(ds, scene, args.margin_h)
        system = unit_system(scene.units)
        text = measures_text(faces, rear, system.label if system else (lambda kind: ""))
        print(text, end="", file=console.out())
        return 0
    if args.step == "summarize":
        check_inputs(*args.runs, what="the plate-impact study's runs (.nc)")
        check_output(args.out, (".nc",))
        check_output(args.csv, (".csv",), "--csv")
        check_output(args.text, (".txt",), "--text")
        from .studies.impact import summarize, write_summary

        ds = summarize(args.runs, args.margin_h, read_run)
        text = write_summary(ds, args.out, args.csv, args.text, console.command())
        print(text, end="", file=console.out())
        log.info(
            "sphshock impact: %d runs -> %s, %s, %s", len(args.runs), args.out, args.csv, args.text
        )
        return 0
    check_inputs(args.summary, what="the plate-impact study's netCDF (impact summarize --out)")
    check_output(args.out, FIGURE_SUFFIXES)
    from .figures.impact import transmitted_stress_figure

    ds = read_dataset(args.summary, "the plate-impact study's netCDF")
    if "exact_stress_curve" not in ds:
        raise InputError(f"{args.summary}: no exact_stress_curve; give impact summarize's --out")
    log.info("sphshock impact: wrote %s", transmitted_stress_figure(ds, args.out))
    return 0
