"""The arguments of the `sphshock` command: one parser, a subparser per verb, each
showing its defaults in --help; a usage error is one line and exit status 2."""

from __future__ import annotations

import argparse
import logging
import textwrap
from pathlib import Path

from . import __version__, console

# the exit statuses of the command (its --help lists them: EXIT_STATUSES)
EXIT_INTERNAL = 1
EXIT_BAD_INPUT = 2
EXIT_UNSTABLE = 3
EXIT_DIFFER = 4
EXIT_INTERRUPTED = 130  # 128 + SIGINT, as a shell reports Ctrl-C
EXIT_STATUSES = f"""exit status:
  0    done (compare: the files are equal)
  {EXIT_INTERNAL}    an error inside sphshock (one line; --debug shows the traceback)
  {EXIT_BAD_INPUT}    bad input: a scene, config, file or setting (one line naming it and the fix),
       or a run that would not fit in memory or could not finish; nothing written
  {EXIT_UNSTABLE}    run: the run went unstable (its file is written, status failed)
  {EXIT_DIFFER}    compare: the files differ (each difference on its own line)
  {EXIT_INTERRUPTED}  interrupted (Ctrl-C); 143 for SIGTERM: nothing half-written is left"""
DEFAULT_MARGIN_H = 4.0
FIGURES = (
    "errors-vs-alpha-rho",
    "errors-vs-resolution",
    "cost-vs-resolution",
    "stability-map",
    "momentum-drift",
    "paper-profiles",
)
# the figures' formats, chosen by the output's suffix (the workflow's config figure_format)
FIGURE_SUFFIXES = (".png", ".pdf", ".svg")
FIGURE_HELP = "(.png, .pdf or .svg: the suffix chooses the format)"


# the studies of sphshock.studies.registry (`sphshock cases --study NAME`)
STUDY_NAMES = ("sweep", "stability", "treatments", "accuracy", "impact")


DESCRIPTION = "sphshock: SPH runs, exact solutions and the steps of the workflow's studies."


class _Parser(argparse.ArgumentParser):
    """A usage error is one line (the verb and what is wrong) and exit status 2. Every
    parser and subparser shows its defaults in --help (`_Formatter`)."""

    def __init__(self, *args, **kwargs):
        kwargs.setdefault("formatter_class", _Formatter)
        super().__init__(*args, **kwargs)

    def error(self, message):
        console.log.error("%s: %s (see %s --help)", self.prog, message, self.prog)
        self.exit(EXIT_BAD_INPUT)


class _Formatter(argparse.HelpFormatter):
    """--help shows each option's default, where it has one (not None or False)."""

    def _get_help_string(self, action):
        text = action.help or ""
        if action.default not in (None, False, argparse.SUPPRESS) and "%(default)" not in text:
            text += " (default: %(default)s)"
        return text


class _EpilogFormatter(_Formatter):
    """The command's own help: its epilog (the workflow's steps, the exit statuses) keeps
    its lines."""

    def _fill_text(self, text, width, indent):
        return text if text.endswith(EXIT_STATUSES) else super()._fill_text(text, width, indent)


# the verbs a user types; the others are the steps the workflow's rules call, which the
# first screen of `sphshock --help` names in one paragraph (`--help-all` lists them)
USER_VERBS = ("run", "check", "scenes", "plan", "exact", "errors", "compare")


def _steps_paragraph(steps: list[str]) -> str:
    text = (
        "workflow steps (the Snakefile's rules call them; `sphshock --help-all` lists them, "
        f"`sphshock VERB --help` shows each): {', '.join(steps)}"
    )
    return textwrap.fill(text, width=88)


class _HelpAll(argparse.Action):
    """--help-all: the help with every verb listed, the workflow's steps too."""

    def __init__(self, option_strings, dest, **kwargs):
        super().__init__(option_strings, dest, nargs=0, default=argparse.SUPPRESS, **kwargs)

    def __call__(self, parser, namespace, values, option_string=None):
        build_parser(show_all=True).print_help()
        parser.exit()


def _scene_arguments(parser: argparse.ArgumentParser, many: bool = False) -> None:
    if many:
        parser.add_argument("scenes", nargs="+", help="built-in scene names or YAML paths")
    else:
        parser.add_argument(
            "scene", help="a built-in scene name (`sphshock scenes`) or a YAML path"
        )
    parser.add_argument(
        "--set",
        dest="overrides",
        action="append",
        default=[],
        metavar="KEY=VALUE",
        help="override a scene field, e.g. --set n_per_length=1600 "
        "--set numerics.alpha_rho=0.1 (repeatable)",
    )


def _margin_argument(parser: argparse.ArgumentParser) -> None:
    parser.add_argument(
        "--margin-h",
        type=float,
        default=DEFAULT_MARGIN_H,
        help="plateau margin in smoothing lengths",
    )


def build_parser(show_all: bool = False) -> argparse.ArgumentParser:
    """The command's parser. Its --help lists the user's verbs (`USER_VERBS`) and names the
    workflow's steps in a paragraph; with `show_all` (``--help-all``) it lists every verb."""
    parser = _Parser(
        prog="sphshock",
        description=DESCRIPTION,
        formatter_class=_EpilogFormatter,
    )
    parser.add_argument("--version", action="version", version=f"sphshock {__version__}")
    parser.add_argument(
        "--help-all", action=_HelpAll, help="list every verb, the workflow's steps too"
    )
    parser.add_argument(
        "--debug", action="store_true", help="show the traceback of an error, not one line"
    )
    loudness = parser.add_mutually_exclusive_group()
    loudness.add_argument(
        "-v",
        "--verbose",
        dest="log_level",
        action="store_const",
        const=logging.DEBUG,
        help="also show debug messages (without -v or -q: progress, warnings and errors)",
    )
    loudness.add_argument(
        "-q",
        "--quiet",
        dest="log_level",
        action="store_const",
        const=logging.WARNING,
        help="show only warnings and errors, no progress lines (results still go to "
        "standard output)",
    )
    parser.add_argument(
        "--log",
        type=Path,
        metavar="FILE",
        help="append the verb's output and messages to FILE instead of writing them to "
        "standard output and error (also when calls run in threads of one process)",
    )
    sub = parser.add_subparsers(dest="command", required=True, metavar="VERB")

    workflow_steps = []

    def verb(name, help_text):
        if show_all or name in USER_VERBS:
            return sub.add_parser(name, help=help_text, description=help_text)
        workflow_steps.append(name)  # a subparser without help= is left out of the listing
        return sub.add_parser(name, description=help_text)

    # --- one case -----------------------------------------------------------------------
    p = verb("run", "run one scene and write its netCDF output")
    _scene_arguments(p)
    p.add_argument("--out", required=True, type=Path, help="output netCDF path (.nc)")
    p.add_argument("--quiet", action="store_true", help="no progress lines (as `sphshock -q run`)")
    p.add_argument(
        "--case",
        action="append",
        default=[],
        metavar="AXIS=VALUE",
        help="this run's value of a study's grid axis (e.g. layout=sandwich), stored as a "
        "scalar coordinate of the file; repeatable (the workflow gives every axis)",
    )
    p.add_argument(
        "--accept-unstable",
        action="store_true",
        help="exit 0 when the run becomes unstable (the file records the failure); "
        f"otherwise such a run exits with status {EXIT_UNSTABLE}",
    )
    p = verb(
        "check",
        "run scenes and judge them against the exact solution: error tables and profile figures",
    )
    _scene_arguments(p, many=True)
    p.add_argument(
        "--out-dir",
        type=Path,
        default=Path("results/check"),
        help="where the runs, tables (.csv) and figures (.png) go",
    )
    verb("scenes", "list the built-in scenes")
    p = verb("plan", "print the effects plan, time step and cost of a scene")
    _scene_arguments(p)
    p = verb("exact", "print the exact plateau table of a scene at a time")
    _scene_arguments(p)
    p.add_argument("--time", type=float, required=True, help="time of the solution")
    p.add_argument("--out", type=Path, help="also write the exact profile as netCDF")
    p = verb("errors", "plateau errors of a run against the exact solution")
    p.add_argument("run", type=Path, help="a run's netCDF file")
    p.add_argument("--out", type=Path, help="write the table (.nc or .csv)")
    _margin_argument(p)

    # --- the workflow's steps -------------------------------------------------------------
    p = verb("cases", "print the cases of a workflow config (its paths, or the run commands)")
    p.add_argument(
        "config",
        type=Path,
        nargs="+",
        help="a workflow config, e.g. config/config.yaml (several: the Snakefile's, then "
        "those given with --configfile, merged as Snakemake merges them)",
    )
    p.add_argument("--commands", action="store_true", help="print the sphshock run commands")
    p.add_argument(
        "--config",
        dest="settings",
        action="append",
        default=[],
        metavar="KEY=VALUE",
        help="replace a top-level key of the config, its value as YAML (as Snakemake's "
        "--config); repeatable",
    )
    p.add_argument("--study", choices=STUDY_NAMES, default="sweep", help="which study's cases")
    p.add_argument("--layout", help="with --out: only the cases of this layout")
    p.add_argument(
        "--effects",
        action="store_true",
        help="with --study accuracy: its effect runs instead of its cases",
    )
    p.add_argument(
        "--out",
        type=Path,
        help="write the case table (.tsv: axes, scene, paths, overrides) instead of printing",
    )
    p = verb(
        "warm-kernels",
        "compile the SPH kernels of the usual effect combinations once, before parallel jobs start",
    )
    p.add_argument("--out", type=Path, help="write a flag file (JSON, no timings)")
    p = verb(
        "warm-exact",
        "compile the Numba kernels of the exact solutions once, before parallel summaries start",
    )
    p.add_argument("--out", type=Path, help="write a flag file (JSON, no timings)")
    p = verb("summarize", "gather a study's runs, benchmarks and error tables into one dataset")
    p.add_argument(
        "inputs",
        type=Path,
        nargs="+",
        help="a case table (results/cases.tsv), or with --merge summary files (.nc) "
        "of disjoint sets of cases",
    )
    p.add_argument("--out", type=Path, required=True, help="summary netCDF path (.nc)")
    p.add_argument("--csv", type=Path, help="also write the tidy table as CSV")
    p.add_argument("--layout", help="only the cases of this layout")
    _margin_argument(p)
    p.add_argument(
        "--reference-cells",
        type=int,
        help="cells of the Godunov reference for the paper's case where the chained "
        "exact solution does not reach (default: the exact solution's own)",
    )
    p.add_argument(
        "--merge",
        action="store_true",
        help="merge summaries (and the CSVs beside them) instead of building one",
    )
    p = verb(
        "compare",
        "compare two summaries (or two runs) in everything but costs and provenance; "
        f"exit {EXIT_DIFFER} when they differ, 0 when they are equal",
    )
    p.add_argument("first", type=Path, help="a summary (.nc)")
    p.add_argument("second", type=Path, help="another summary (.nc)")
    p = verb("figure", "draw one figure of a parameter study")
    p.add_argument("name", choices=FIGURES, help="which figure")
    p.add_argument(
        "inputs",
        type=Path,
        nargs="+",
        help="the summary (.nc); the runs for momentum-drift; one run for paper-profiles",
    )
    p.add_argument("--out", type=Path, required=True, help=f"the figure {FIGURE_HELP}")
    p.add_argument("--layout", help="errors-vs-alpha-rho: the layout")
    p.add_argument(
        "--n-per-length", type=int, help="errors-vs-alpha-rho, stability-map: the resolution drawn"
    )
    p.add_argument(
        "--measure",
        action="append",
        help="errors-vs-*: an error variable (repeatable; default: the usual ones)",
    )
    p.add_argument("--times", type=float, nargs="+", help="paper-profiles: the output times")
    p = verb("accuracy", "the accuracy-cost study: its summary, figures and timing repeats")
    steps = p.add_subparsers(dest="step", required=True, metavar="STEP")
    s = steps.add_parser("summarize", help="runs -> accuracy_cost.nc and the text table")
    s.add_argument("cases", type=Path, help="the accuracy case table (tsv)")
    s.add_argument("--effects", type=Path, help="the effect-run table (tsv)")
    s.add_argument(
        "--thresholds",
        type=float,
        nargs="+",
        required=True,
        help="error thresholds of the cheapest-setting table",
    )
    s.add_argument("--variable", required=True, choices=["rho", "u", "p"])
    s.add_argument("--target", required=True, help="error measure of the cheapest settings")
    s.add_argument(
        "--fit-min-n",
        type=float,
        required=True,
        help="fit convergence orders over n_per_length >= this",
    )
    s.add_argument(
        "--cost",
        required=True,
        choices=["wall_seconds", "cpu_seconds", "job_wall_seconds"],
        help="the time of the work-precision axis, fronts and cheapest settings",
    )
    _margin_argument(s)
    s.add_argument("--reference-cells", type=int, help="as for `sphshock summarize`")
    s.add_argument("--out", type=Path, required=True, help="accuracy_cost.nc")
    s.add_argument("--text", type=Path, help="write the text table here too")
    s.add_argument("--csv", type=Path, help="the tidy per-case, time and plateau table")
    s = steps.add_parser("figures", help="the work-precision, cost and effect figures")
    s.add_argument("summary", type=Path, help="accuracy_cost.nc")
    s.add_argument("--work-precision", type=Path, help=f"work-precision figure {FIGURE_HELP}")
    s.add_argument("--cost", type=Path, help=f"cost against resolution {FIGURE_HELP}")
    s.add_argument("--effects", type=Path, help=f"cost of each effect {FIGURE_HELP}")
    s = steps.add_parser("table", help="print the text table of accuracy_cost.nc")
    s.add_argument("summary", type=Path)
    s = steps.add_parser(
        "timed-run",
        help="run a scene --repeats times (an unstable run is kept, as with run "
        "--accept-unstable) and keep the fastest (solver CPU) as --out",
    )
    _scene_arguments(s)
    s.add_argument("--out", type=Path, required=True, help="the kept run (.nc)")
    s.add_argument("--repeats", type=int, default=1, help="how many times the scene is run")
    s = steps.add_parser(
        "keep-fastest",
        help="of repeated runs keep the fastest (solver CPU)",
    )
    s.add_argument("runs", type=Path, nargs="+")
    s.add_argument("--out", type=Path, required=True)
    p = verb(
        "stability-map",
        "classify a stability study's cases, read off the limiting density ratios, draw the map",
    )
    p.add_argument("summary", type=Path, help="the stability study's summary (.nc)")
    p.add_argument(
        "--measure", required=True, help="error variable of the summary judged against --threshold"
    )
    p.add_argument(
        "--threshold",
        type=float,
        required=True,
        help="largest worst-plateau error of a case counted accurate",
    )
    p.add_argument("--n-per-length", type=int, help="resolution of the map's main rows")
    p.add_argument("--cases", type=Path, required=True, help="the classified cases (CSV)")
    p.add_argument("--limits", type=Path, required=True, help="the limits (CSV)")
    p.add_argument("--text", type=Path, required=True, help="the answer and the limits (text)")
    p.add_argument("--figure", type=Path, required=True, help=f"the map {FIGURE_HELP}")
    p = verb(
        "treatments",
        "compare the interface treatments of a study: measures per case, "
        "work-precision figure, headline on the paper's benchmark",
    )
    p.add_argument("summary", type=Path, help="the treatments summary (.nc)")
    p.add_argument(
        "--figure", type=Path, required=True, help=f"work-precision figure {FIGURE_HELP}"
    )
    p.add_argument("--table", type=Path, required=True, help="per-case measures (CSV)")
    p.add_argument("--headline", type=Path, help="headline text file (paper's benchmark)")
    p.add_argument("--headline-layout", help="layout of the headline (with --headline)")
    p.add_argument("--headline-n", type=int, help="its n_per_length (with --headline)")
    p.add_argument("--layouts", nargs="+", help="layouts in the order of the figure")
    p = verb(
        "impact",
        "the plate-impact study: measure a run against the exact chain, summarize the "
        "study's runs, draw its figure (docs/impact.md)",
    )
    steps = p.add_subparsers(dest="step", required=True, metavar="STEP")
    s = steps.add_parser("measure", help="print one run's face stresses, pulses and plateaus")
    s.add_argument("run", type=Path, help="a run of a plate-impact scene (.nc)")
    _margin_argument(s)
    s = steps.add_parser("summarize", help="the runs' measures -> one netCDF, CSV and text table")
    s.add_argument("runs", type=Path, nargs="+", help="the study's runs (.nc)")
    s.add_argument("--out", type=Path, required=True, help="the study's netCDF (.nc)")
    s.add_argument("--csv", type=Path, required=True, help="one row per case and face (.csv)")
    s.add_argument("--text", type=Path, required=True, help="the table as text (.txt)")
    _margin_argument(s)
    s = steps.add_parser("figure", help="transmitted stress against flyer velocity per stack")
    s.add_argument("summary", type=Path, help="the study's netCDF (impact summarize --out)")
    s.add_argument("--out", type=Path, required=True, help=f"the figure {FIGURE_HELP}")
    parser.epilog = EXIT_STATUSES
    if workflow_steps:
        parser.epilog = f"{_steps_paragraph(workflow_steps)}\n\n{EXIT_STATUSES}"
    return parser
