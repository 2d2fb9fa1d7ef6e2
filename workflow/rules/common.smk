# Shared helpers: config validation, the study's cases, paths and wildcard constraints.
# No physics here: the cases come from sphshock.studies, the runs from the sphshock command.
# Results follow the code: every rule carries `code=code_digest(verb)`, the digest of the
# package files its `sphshock <verb>` runs (sphshock.sources reads their imports, in the
# installed package the jobs run), and each case the digest of its own base scene.

from snakemake.exceptions import WorkflowError

from sphshock.studies.config import StudyError, config_arguments, validated

# the package's schema (sphshock/studies/config.schema.yaml), its defaults filled in; a bad
# key is one line naming it and the keys allowed there
try:
    config.update(validated(config))
except StudyError as err:
    raise WorkflowError(f"config: {err}")


envvars:
    "PATH",


import os
import re
import sys
from pathlib import Path

from sphshock.scene import MASS_FLUX_FORMS, SCHEMES
from sphshock.sources import code_digest
from sphshock.studies.grid import (
    BENCHMARK_DIR,
    LOG_DIR,
    NUMBER_PATTERN,
    RUN_DIR,
    path_pattern,
)
from sphshock.studies.registry import STUDIES, study_named
from sphshock.studies.stability import STABILITY_DIR
from sphshock.studies.treatments import TREATMENTS_DIR


def configured_study(name, prefix="config"):
    """The study `name` of sphshock.studies.registry (one interface: cases, scenes, run
    arguments, case tables, summary and figure options), or None without its config block."""
    if not STUDIES[name].configured(config):
        return None
    try:
        return study_named(name, config)
    except StudyError as err:
        raise WorkflowError(f"{prefix}: {err}")


STUDY = configured_study("sweep")

# What `sphshock cases` is handed to rebuild this config: the config files (the Snakefile's,
# then --configfile's; it merges them as Snakemake does), and --config KEY=VALUE for the
# top-level keys they do not give as `config` has them (Snakemake's --config).
CONFIG_ARGUMENTS = config_arguments(
    config,
    [f for f in workflow.configfiles if f not in workflow.overwrite_configfiles]
    + list(workflow.overwrite_configfiles),
)

# Jobs run `sphshock` of the environment Snakemake runs in, also when that environment is
# not activated: its bin directory goes first on the jobs' PATH.
os.environ["PATH"] = os.pathsep.join([os.path.dirname(sys.executable), os.environ.get("PATH", "")])

RUN = path_pattern(RUN_DIR, ".nc")
RUN_LOG = path_pattern(LOG_DIR, ".log")
RUN_BENCHMARK = path_pattern(BENCHMARK_DIR, ".tsv")
CASES_TABLE = "results/cases.tsv"
SUMMARY_NC = "results/summary.nc"
SUMMARY_CSV = "results/summary.csv"
FIGURES = "results/figures"
# every figure's file ends so (config figure_format: png, pdf or svg); the drawing verbs
# choose the format by it
FIGURE_SUFFIX = f".{config['figure_format']}"


wildcard_constraints:
    layout="|".join(STUDY.layout_names),
    n_per_length=r"[0-9]+",
    Ca_ratio=NUMBER_PATTERN,
    impedance_ratio=NUMBER_PATTERN,
    alpha_rho=NUMBER_PATTERN,
    mass_flux_form="|".join(MASS_FLUX_FORMS),
    scheme="|".join(SCHEMES),
    study_dir="|".join(re.escape(d) for d in ("results", STABILITY_DIR, TREATMENTS_DIR)),


def sphshock(*argv, log, append=False, show=None):
    """One `sphshock` verb inside this Snakemake process, in the job's thread (rules with
    `run:`; the workflow profile sets force-use-threads): the package and the compiled
    kernels are loaded once, not once per job. Its text goes to `log` (emptied first unless
    `append`); a non-zero exit status fails the job. `show`: a file it wrote, printed after."""
    from sphshock.cli import main

    if not append:
        open(log, "w").close()
    try:
        status = main(["--log", str(log), *map(str, argv)])
    except SystemExit as stop:  # a usage error of the arguments (printed to stderr)
        status = stop.code
    if status:
        raise WorkflowError(f"sphshock {argv[0]} exited with status {status} (see {log})")
    if show:
        print(Path(show).read_text(), end="")


def case_of(wildcards):
    """The case a job's wildcards name (refuses non-canonical numbers such as 0.40)."""
    try:
        return STUDY.case_from_wildcards(wildcards)
    except StudyError as err:
        raise WorkflowError(f"config: {err}")


# study directory -> the study summarised there by `sphshock summarize` (its summary_dir)
SUMMARIZED = {STUDY.summary_dir: STUDY}


def summarized(wildcards):
    try:
        return SUMMARIZED[wildcards.study_dir]
    except KeyError:
        raise WorkflowError(
            f"{wildcards.study_dir}/: no study of this config is summarised "
            "there (is its config section missing?)"
        )


def summarized_layouts(wildcards):
    return summarized(wildcards).used_layouts()


def figure_n_per_length():
    """The figures' resolution: figures.n_per_length, or the first grid's first."""
    return config["figures"].get("n_per_length") or config["grids"][0]["n_per_length"][0]


def figure_layouts():
    """Layouts with cases at the figures' resolution (one error figure each)."""
    n = figure_n_per_length()
    return [name for name in STUDY.layout_names if STUDY.select(layout=name, n_per_length=n)]


def momentum_runs():
    return [
        case.run_path
        for case in STUDY.select(
            n_per_length=figure_n_per_length(),
            alpha_rho=config["figures"]["momentum_alpha_rho"],
        )
    ]


def paper_case_path(alpha_rho):
    spec = config["paper_profiles"]
    return STUDY.case_from_wildcards(
        {
            "layout": spec["layout"],
            "n_per_length": str(spec["n_per_length"]),
            "Ca_ratio": repr(float(spec["Ca_ratio"])),
            "impedance_ratio": repr(float(spec["impedance_ratio"])),
            "scheme": "paper",
            "mass_flux_form": "paper",
            "alpha_rho": repr(float(alpha_rho)),
        }
    ).run_path


def profile_figures():
    if not config["paper_profiles"]:
        return []
    return [
        f"{FIGURES}/profiles/alpha_rho~{float(a)!r}{FIGURE_SUFFIX}"
        for a in config["paper_profiles"]["alpha_rho"]
    ]


def summary_figures():
    out = [
        f"{FIGURES}/stability_map{FIGURE_SUFFIX}",
        f"{FIGURES}/momentum_drift{FIGURE_SUFFIX}",
        f"{FIGURES}/cost_vs_resolution{FIGURE_SUFFIX}",
    ]
    out += [
        f"{FIGURES}/errors_vs_alpha_rho/layout~{name}{FIGURE_SUFFIX}" for name in figure_layouts()
    ]
    # the figure draws points run at three or more resolutions (figures.summary)
    if any(len(grid["n_per_length"]) >= 3 for grid in config["grids"]):
        out += [f"{FIGURES}/errors_vs_resolution{FIGURE_SUFFIX}"]
    return out


def all_targets():
    return [CASES_TABLE, SUMMARY_NC, SUMMARY_CSV, *summary_figures(), *profile_figures()]
