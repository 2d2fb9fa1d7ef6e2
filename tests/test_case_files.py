"""Run files that xarray users open, plot and combine the way they expect: the particle
positions and the sample times are coordinates, the run's parameters scalar coordinates,
and a study's files (a failed and a short run among them) combine in one call."""

import matplotlib
import numpy as np
import pytest
import xarray as xr

import sphshock
from sphshock.cli import EXIT_BAD_INPUT, main

matplotlib.use("Agg")

SHORT = ["--set", "t_end=0.02", "--set", "output_times=[0.01]", "--set", "n_per_length=100"]


def run(out, *args):
    return main(["run", "zisis2013", "--out", str(out), "--quiet", "--accept-unstable", *args])


@pytest.fixture(scope="module")
def study(tmp_path_factory):
    """Three runs of a study: two alpha_rho, and one made to fail (no viscosity), whose file
    has fewer output times; then a short one with a single history sample."""
    where = tmp_path_factory.mktemp("study")
    grid = ["--case", "layout=sandwich", "--case", "Ca_ratio=0.25"]
    for alpha in ("0.0", "0.4"):
        sets = [*SHORT, "--set", f"numerics.alpha_rho={alpha}"]
        assert run(where / f"a{alpha}.nc", *sets, *grid, "--case", f"alpha_rho={alpha}") == 0
    bad = ["--set", "n_per_length=100", "--set", "effects.viscosity=off"]
    bad += ["--set", "output_times=[0.0, 0.1]"]
    grid_bad = ["--case", "layout=no_viscosity", "--case", "Ca_ratio=0.25"]
    assert run(where / "bad.nc", *bad, *grid_bad, "--case", "alpha_rho=0.4") == 0
    short = ["--set", "t_end=0.003", "--set", "output_times=[0.003]", "--set", "n_per_length=100"]
    assert run(where / "short.nc", *short, *grid, "--case", "alpha_rho=1.0") == 0
    return where


def test_a_run_file_plots_against_x_and_names_its_parameters(study):
    with xr.open_dataset(study / "a0.4.nc", engine="netcdf4") as ds:
        ds.load()
    assert "x" in ds.coords and ds["x"].dims == ("time", "particle")
    assert ds["time_history"].dims == ("step",) and "time_history" in ds.coords
    assert "time_step_end" in ds.coords
    # the time at the end of every step: the steps add up to the end time
    assert float(ds["time_step_end"][-1]) == pytest.approx(0.02, rel=1e-12)
    lines = ds["rho"].sel(time=0.01).plot(x="x")
    assert np.array_equal(lines[0].get_xdata(), ds["x"].sel(time=0.01).values)
    # the scene's parameters, and the grid axes the study gave
    assert ds["alpha_rho"].item() == 0.4 and ds["n_per_length"].item() == 100
    assert ds["scheme"].item() == "paper" and ds["mass_flux_form"].item() == "paper"
    assert ds["layout"].item() == "sandwich" and ds["Ca_ratio"].item() == 0.25
    assert ds["n_per_length"].dtype.kind == "i" and ds["Ca_ratio"].dtype.kind == "f"


def test_a_study_combines_in_one_call_failed_and_short_runs_too(study):
    paths = sorted(study.glob("*.nc"))
    # as docs/data.md does it by hand (sphshock.open_runs, below, is the loader): each run
    # read by open_run (the times it reached, `particle` and `step` indexed), then stacked;
    # coords="all" stacks the scalar coordinates that are equal in every file too (scheme,
    # ...), join="outer" pads the runs' other particle, step and time counts with NaN
    axes = ["layout", "n_per_length", "Ca_ratio", "scheme", "mass_flux_form", "alpha_rho"]
    grid = xr.concat(
        [sphshock.open_run(p) for p in paths],
        dim="case",
        data_vars="all",
        coords="all",
        compat="equals",
        join="outer",
        combine_attrs="drop_conflicts",
    ).set_index(case=axes)
    assert grid.sizes["case"] == 4
    failed = grid.sel(layout="no_viscosity")
    assert failed.sizes["case"] == 1
    # the failed run kept only t = 0: its later output times are NaN, not a different shape
    assert np.isnan(failed["rho"].sel(time=0.01)).all()
    assert np.isfinite(failed["rho"].sel(time=0.0)).all()
    with xr.open_dataset(study / "a0.0.nc", engine="netcdf4") as one:
        expected = one["rho"].sel(time=0.01).values
    got = grid["rho"].sel(layout="sandwich", alpha_rho=0.0, time=0.01).squeeze().values
    assert np.array_equal(got, expected)
    # the dense grid of the study
    dense = grid["rho"].unstack("case")
    assert set(dense.dims) == {*axes, "time", "particle"}
    # the loader gives the same study, failed and short runs too
    runs = sphshock.open_runs(paths)
    assert runs.sizes["case"] == 4 and runs["status"].sel(layout="no_viscosity").item() == "failed"
    assert np.isnan(runs["rho"].sel(layout="no_viscosity", time=0.01)).all()
    got = runs["rho"].sel(layout="sandwich", alpha_rho=0.0, time=0.01).squeeze().values
    assert np.array_equal(got, expected)


def test_bad_case_argument_is_one_line_exit_2(tmp_path, capsys):
    out = tmp_path / "x.nc"
    assert run(out, *SHORT, "--case", "layout") == EXIT_BAD_INPUT
    assert capsys.readouterr().err.strip().splitlines() == [
        "error: --case 'layout': give AXIS=VALUE, e.g. --case layout=sandwich"
    ]
    assert not out.exists()
