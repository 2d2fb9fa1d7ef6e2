# Shared helpers: config validation, the study's cases, paths and wildcard constraints.
# No physics here: the cases come from sphshock.studies, the runs from the sphshock command.
# Results follow the code: every rule carries `code=code_digest(verb)`, the digest of the
# package files its `sphshock <verb>` runs (sphshock.sources reads their imports, in the
# installed package the jobs run), and each case the digest of its own base scene.

from snakemake.exceptions import WorkflowError

from sphshock.studies.config import StudyError, validated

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
import shlex
import shutil
import sys
from pathlib import Path

from sphshock.scene import MASS_FLUX_FORMS, SCHEMES
from sphshock.sources import code_digest
from sphshock.studies.grid import (
    BENCHMARK_DIR,
    LOG_DIR,
    NUMBER_PATTERN,
    RUN_DIR,
    Study,
    path_pattern,
)
from sphshock.studies.stability import STABILITY_DIR
from sphshock.studies.treatments import TREATMENTS_DIR

try:
    STUDY = Study(config)
except StudyError as err:
    raise WorkflowError(f"config: {err}")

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


def timed_runs(scene, sets, out, repeats, log):
    """An effect run timed `repeats` times; the run with the smallest solver CPU time is kept."""
    runs = Path(f"{out}.runs")
    shutil.rmtree(runs, ignore_errors=True)
    runs.mkdir(parents=True)
    open(log, "w").close()
    for k in range(1, repeats + 1):
        run_file = runs / f"{k}.nc"
        sphshock("run", scene, "--out", run_file, "--accept-unstable", *sets, log=log, append=True)
    fastest = sorted(runs.glob("*.nc"))
    sphshock("accuracy", "keep-fastest", *fastest, "--out", out, log=log, append=True)
    shutil.rmtree(runs)


def case_of(wildcards):
    """The case a job's wildcards name (refuses non-canonical numbers such as 0.40)."""
    try:
        return STUDY.case_from_wildcards(wildcards)
    except StudyError as err:
        raise WorkflowError(f"config: {err}")


def study_layouts(study=None):
    """Layouts that have cases in a study (default the main one), in the order of the config."""
    study = study or STUDY
    used = {case.layout for case in study.cases}
    return [name for name in study.layout_names if name in used]


# study directory -> (study, the config section whose reference_cells it may set)
SUMMARIZED = {"results": (STUDY, "summary")}


def summarized(wildcards):
    try:
        return SUMMARIZED[wildcards.study_dir][0]
    except KeyError:
        raise WorkflowError(
            f"{wildcards.study_dir}/: no study of this config is summarised "
            "there (is its config section missing?)"
        )


def summarized_layouts(wildcards):
    return study_layouts(summarized(wildcards))


def summarized_reference_option(wildcards):
    return reference_cells_option(SUMMARIZED[wildcards.study_dir][1])


def reference_cells_option(section="summary"):
    """--reference-cells of the config section, else of `summary:`, else none."""
    cells = config[section].get("reference_cells") or config["summary"]["reference_cells"]
    return ["--reference-cells", int(cells)] if cells else []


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
        f"{FIGURES}/profiles/alpha_rho~{float(a)!r}.png"
        for a in config["paper_profiles"]["alpha_rho"]
    ]


def summary_figures():
    out = [
        f"{FIGURES}/stability_map.png",
        f"{FIGURES}/momentum_drift.png",
        f"{FIGURES}/cost_vs_resolution.png",
    ]
    out += [f"{FIGURES}/errors_vs_alpha_rho/layout~{name}.png" for name in figure_layouts()]
    # the figure draws points run at three or more resolutions (figures.summary)
    if any(len(grid["n_per_length"]) >= 3 for grid in config["grids"]):
        out += [f"{FIGURES}/errors_vs_resolution.png"]
    return out


def all_targets():
    return [CASES_TABLE, SUMMARY_NC, SUMMARY_CSV, *summary_figures(), *profile_figures()]
