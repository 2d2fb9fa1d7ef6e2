"""The package from Python (`sphshock.api`): a small study's runs and summary opened by the
loaders and selected by two parameters, the plain multi-file open refused, and a run from
Python equal to the command's.

The study: the sweep's own expansion (`studies.grid.Study`) of a tiny config, 4 cases of
the paper's sandwich at two resolutions and two alpha_rho, to t = 0.1; one case run by
``sphshock run`` in a subprocess with the workflow's arguments, the others by `run_scene`;
the summary written by `studies.summary`, as ``sphshock summarize`` does.
"""

import copy
import subprocess
import sys
import warnings
from pathlib import Path

import numpy as np
import pandas as pd
import pytest
import xarray as xr
import yaml

import sphshock
from sphshock.checks import InputError
from sphshock.studies import grid
from sphshock.studies import summary as sm

ROOT = Path(__file__).resolve().parents[1]
CONFIG = yaml.safe_load((ROOT / "config" / "config.yaml").read_text())
TINY = {
    "t_end": 0.1,
    "output_times": [0.05, 0.1],
    "grids": [
        {
            "name": "tiny",
            "layout": ["sandwich"],
            "Ca_ratio": [0.25],
            "alpha_rho": [0.0, 0.4],
            "n_per_length": [50, 100],
        }
    ],
    "paper_profiles": None,
    "impact": None,
}
BY_CLI = {"n_per_length": 100, "alpha_rho": 0.4}  # the case `sphshock run` makes


@pytest.fixture(scope="module")
def study(tmp_path_factory):
    """The runs under WHERE/results/runs/, and WHERE/results/summary.nc."""
    where = tmp_path_factory.mktemp("study")
    sweep = grid.Study({**copy.deepcopy(CONFIG), **TINY}, workdir=ROOT)
    rows = []
    for case in sweep.cases:
        out = where / case.run_path
        if all(getattr(case, k) == v for k, v in BY_CLI.items()):
            command = [sys.executable, "-m", "sphshock", "-q", "run", sweep.case_scene_source(case)]
            command += ["--out", str(out), *sweep.set_arguments(case)]
            subprocess.run(command + sweep.case_arguments(case), check=True)
        else:
            sphshock.run_scene(sweep.scene(case), case.params(), out=out)
        rows.append({**case.params(), "run": str(out)})
    summary, _ = sm.build_summary(pd.DataFrame(rows), log=lambda line: None)
    sm.write_summary(summary, where / "results" / "summary.nc")
    return where, sweep


def test_runs_open_as_one_dataset_indexed_by_their_parameters(study):
    where, sweep = study
    runs = sphshock.open_runs(where / "results" / "runs")
    assert runs.sizes["case"] == 4 and list(runs.indexes["case"].names) == list(grid.AXES)
    rho = runs["rho"].sel(n_per_length=50, alpha_rho=0.4, time=0.1).squeeze("case", drop=True)
    alone = sphshock.open_run(where / sweep.select(n_per_length=50, alpha_rho=0.4)[0].run_path)
    np.testing.assert_array_equal(rho.dropna("particle"), alone["rho"].sel(time=0.1))
    assert rho.sizes["particle"] == 110 and int(rho.count()) == 55  # padded to n = 100
    # a glob, or a list of files, opens the same study
    same = sphshock.open_runs(str(where / "results/runs/**/*.nc"), steps=False)
    assert "dt_step" not in same and same.indexes["case"].equals(runs.indexes["case"])
    assert set(runs["status"].values) == {"completed"}


def test_summary_opens_ready_to_select_by_two_parameters(study):
    where, _ = study
    summary = sphshock.open_summary(where / "results" / "summary.nc")
    error = summary["rho_mean_rel_error"].sel(n_per_length=100, alpha_rho=0.4, time=0.1)
    assert error.sizes["case"] == 1 and np.isfinite(error).any()
    runs = sphshock.open_runs(where / "results" / "runs")
    assert summary.indexes["case"].equals(runs.indexes["case"])
    assert summary["n_particles"].sel(n_per_length=50, alpha_rho=0.0).item() == 55


@pytest.fixture(scope="module")
def others(study):
    """Runs a study holds beside the paper's fixed-step ones, by the sweep's own expansion: the
    riemann scheme's (an adaptive step: other step counts) and one that fails at once (no
    viscosity, a fast impact: t = 0 its only output time reached), both at n = 50."""
    where, _ = study
    riemann = {"scheme": ["riemann"], "alpha_rho": [1.0]}
    unstable = {"effects.viscosity": "off", "layers.0.u": 3.0}
    paths = {}
    for name, axes, overrides in (("riemann", riemann, {}), ("failed", {}, unstable)):
        block = {**TINY["grids"][0], "name": name, "n_per_length": [50], **axes}
        if name == "failed":
            block["alpha_rho"] = [0.2]
        config = {**copy.deepcopy(CONFIG), **TINY, "grids": [block], "overrides": overrides}
        sweep = grid.Study(config, workdir=ROOT)
        (case,) = sweep.cases
        paths[name] = where / name / case.run_path
        sphshock.run_scene(sweep.scene(case), case.params(), out=paths[name])
    return paths


REFUSED = "Could not find any dimension coordinates to use to order the Dataset objects"


def test_the_plain_multi_file_open_is_refused_and_open_runs_right(study, others):
    """What a user tries first, ``xr.open_mfdataset(paths)``, raises xarray's own error for
    any two runs of a study (they differ in n_per_length, in scheme and so in step counts,
    in a parameter at equal n, in the output times reached), and for the whole study: the
    run files have no dimension coordinate but the study's shared ``time``
    (`sphshock.io.run_file_form`), so it finds none to combine them by, under xarray's
    present defaults and its coming ones. It used to stack runs of two resolutions along
    ``particle`` and ``step`` into a meaningless 4-D ``rho`` with no error."""
    where, sweep = study
    runs_dir = where / "results" / "runs"

    def path(n, alpha):
        return where / sweep.select(n_per_length=n, alpha_rho=alpha)[0].run_path

    sets = {
        "two n_per_length": [path(50, 0.4), path(100, 0.4)],
        "two schemes": [path(50, 0.4), others["riemann"]],
        "two alpha_rho at equal n": [path(50, 0.0), path(50, 0.4)],
        "a failed run at equal n": [path(50, 0.4), others["failed"]],
        "the whole study": [*sorted(runs_dir.rglob("*.nc")), *others.values()],
    }
    # what the runs differ in, as open_run reads them
    paper, riemann, failed = (sphshock.open_run(p) for p in (path(50, 0.4), *others.values()))
    assert sphshock.open_run(path(100, 0.4)).sizes["particle"] != paper.sizes["particle"]
    assert riemann.sizes["time_step"] != paper.sizes["time_step"]
    assert riemann.sizes["particle"] == failed.sizes["particle"] == paper.sizes["particle"]
    assert failed.attrs["status"] == "failed" and failed.sizes["time"] < paper.sizes["time"]
    for coming in (False, True):
        with xr.set_options(use_new_combine_kwarg_defaults=coming), warnings.catch_warnings():
            warnings.simplefilter("ignore", FutureWarning)  # xarray's defaults are changing
            for what, paths in sets.items():
                with pytest.raises(ValueError, match=REFUSED):
                    xr.open_mfdataset(paths).close()
                    pytest.fail(f"{what}: the plain open_mfdataset combined the runs")
    runs = sphshock.open_runs(sets["the whole study"])
    assert runs["rho"].dims == ("case", "time", "particle") and runs.sizes["case"] == 6
    assert sorted(runs["alpha_rho"].values) == [0.0, 0.0, 0.2, 0.4, 0.4, 1.0]
    late = runs["rho"].sel(scheme="paper", alpha_rho=0.2, time=0.1)
    assert late.isnull().all() and runs["status"].sel(alpha_rho=0.2).item() == "failed"


@pytest.fixture(scope="module")
def alone(study):
    """A run of the sandwich scene without the study's case coordinates."""
    where, _ = study
    scene = sphshock.load_scene("zisis2013", n_per_length=50, t_end=0.05, output_times=[0.05])
    return sphshock.run_scene(scene, out=where / "alone.nc")


def test_open_runs_refuses_what_it_cannot_index(study, alone, tmp_path):
    where, _ = study
    paths = sorted((where / "results" / "runs").rglob("*.nc"))
    with pytest.raises(ValueError, match="the same parameters"):
        sphshock.open_runs([paths[0], paths[0]])
    with pytest.raises(ValueError, match="no parameter layout"):
        sphshock.open_runs([paths[0], where / "alone.nc"])  # not a run of the study
    with pytest.raises(InputError, match="not a sphshock run"):
        sphshock.open_runs([paths[0], where / "results" / "summary.nc"])
    with pytest.raises(FileNotFoundError, match="no run files"):
        sphshock.open_runs(tmp_path)


def test_run_scene_gives_the_values_of_the_commands_file(study, alone):
    where, sweep = study
    case = sweep.select(**BY_CLI)[0]
    by_cli = sphshock.open_run(where / case.run_path)
    by_python = sphshock.run_scene(sweep.scene(case), case.params())
    xr.testing.assert_equal(by_python.drop_attrs(), by_cli.drop_attrs())
    costs = ("history", "date_created", "wall_seconds", "cpu_seconds", "compile_seconds")
    costs += ("peak_rss_mb", "particle_steps_per_second", "ns_per_particle_step")
    keep = [k for k in by_cli.attrs if k not in costs]
    assert {k: str(by_python.attrs[k]) for k in keep} == {k: str(by_cli.attrs[k]) for k in keep}
    assert alone.attrs["status"] == "completed" and "layout" not in alone.coords


def test_load_scene_takes_overrides_as_the_command_and_as_keywords():
    by_keywords = sphshock.load_scene("zisis2013", numerics={"alpha_rho": 0.1}, n_per_length=200)
    by_set = sphshock.load_scene("zisis2013", ["numerics.alpha_rho=0.1", "n_per_length=200"])
    assert by_keywords == by_set and by_set.numerics.alpha_rho == 0.1
    assert by_set.numerics.alpha_u == 1.0  # the other numerics kept
    with pytest.raises(TypeError, match="not both"):
        sphshock.load_scene("zisis2013", ["n_per_length=200"], t_end=0.1)


def test_exact_and_errors_of_a_run(alone):
    exact = sphshock.exact_dataset("zisis2013", 0.05)
    assert {"x", "rho", "u", "p"} <= set(exact.variables)
    table = sphshock.error_table(alone).to_dataframe()
    assert (table["time"] == 0.05).any() and table["rho_mean_rel_error"].notna().any()
