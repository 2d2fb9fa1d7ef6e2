"""The command line and the netCDF output: self-describing, atomic, honest about failure."""

import json
import re
import shlex
import subprocess
import sys
from datetime import UTC, datetime
from importlib import metadata

import numpy as np
import pytest
import xarray as xr
import yaml

from sphshock import io
from sphshock.checks import read_run
from sphshock.cli import EXIT_BAD_INPUT, EXIT_UNSTABLE, main
from sphshock.scene import scene_from_dict

SHORT = ["--set", "t_end=0.02", "--set", "output_times=[0.01]", "--set", "n_per_length=100"]


def test_run_writes_a_self_describing_dataset(tmp_path):
    out = tmp_path / "z.nc"
    assert main(["run", "zisis2013", "--out", str(out), "--quiet", *SHORT]) == 0
    with xr.open_dataset(out, engine="netcdf4") as ds:
        assert ds.sizes["time"] == 3 and ds.sizes["particle"] == 110
        for name in (
            "x",
            "u",
            "rho",
            "p",
            "h",
            "mass",
            "material",
            "momentum",
            "momentum_change",
            "total_mass",
            "energy",
            "rho_min",
            "rho_max",
            "h_min",
            "h_max",
        ):
            assert ds[name].attrs["units"] == "1" and ds[name].attrs["long_name"], name
        assert ds.attrs["status"] == "completed" and ds.attrs["completed"] == 1
        assert ds.attrs["material_names"] == "alpha,beta,gamma"
        scene = scene_from_dict(yaml.safe_load(ds.attrs["scene"]))
        assert scene.t_end == 0.02 and scene.n_per_length == 100
        settings = json.loads(ds.attrs["settings"])
        assert settings["dt"] == 1e-4 and settings["alpha_rho"] == 0.4
        assert set(json.loads(ds.attrs["effects"])) == {"variable_h", "viscosity", "mass_flux"}
        # X.Y.Z[.devN]+g<commit>[.dirty]: the release setuptools-scm numbers, the commit now
        assert re.fullmatch(
            r"\d+\.\d+\.\d+(\.dev\d+)?\+g[0-9a-f]{7,}(\.dirty)?", ds.attrs["code_version"]
        )
        # provenance: when, the command line of this call, the version, the libraries
        created = datetime.fromisoformat(ds.attrs["date_created"])
        assert abs((datetime.now(UTC) - created).total_seconds()) < 600
        assert ds.attrs["history"] == (
            f"{ds.attrs['date_created']}: sphshock run zisis2013 --out {out} --quiet "
            f"{shlex.join(SHORT)} (sphshock {ds.attrs['code_version']})"
        )
        for library in ("numpy", "numba", "xarray", "netCDF4"):
            assert f"{library} {metadata.version(library)}" in ds.attrs["software_versions"]
        assert ds.attrs["n_steps"] == 200 and ds.attrs["particle_steps_per_second"] > 0
        assert ds.attrs["wall_seconds"] > 0
        assert float(ds.total_mass[0]) == pytest.approx(0.5 + 0.2 + 0.1 + 0.2)
        assert np.all(ds.momentum_change.values <= 1e-12)


def test_python_dash_m_and_scenes_listing(tmp_path):
    out = subprocess.run(
        [sys.executable, "-m", "sphshock", "scenes"], capture_output=True, text=True, check=True
    ).stdout
    for name in ("zisis2013", "bilayer", "homogeneous", "gap"):
        assert name in out


def test_bad_input_exits_2_with_one_line_and_writes_nothing(tmp_path, capsys):
    out = tmp_path / "z.nc"
    code = main(["run", "zisis2013", "--out", str(out), "--set", "numerics.dt=0.5"])
    err = capsys.readouterr().err.strip()
    assert code == EXIT_BAD_INPUT
    assert len(err.splitlines()) == 1 and "numerics.dt" in err
    assert not out.exists()


def test_unstable_run_exits_3_and_keeps_what_it_had(tmp_path, capsys):
    out = tmp_path / "u.nc"
    code = main(
        [
            "run",
            "zisis2013",
            "--out",
            str(out),
            "--quiet",
            "--set",
            "n_per_length=100",
            "--set",
            "effects.viscosity=off",
            "--set",
            "output_times=[0.0, 0.1]",
        ]
    )
    assert code == EXIT_UNSTABLE
    assert "unstable at t =" in capsys.readouterr().err
    with xr.open_dataset(out) as ds:
        assert ds.attrs["status"] == "failed"
        assert ds.attrs["failure_criterion"] and ds.attrs["failure_particle"] >= 0
        # the whole schedule on disk (io.run_file_form), the state at t = 0.1 missing
        assert list(ds.time.values) == [0.0, 0.1, 0.35] and ds.attrs["output_times_reached"] == 1
        assert np.isnan(ds.rho.sel(time=0.1)).all()
    assert list(read_run(out).time.values) == [0.0]  # only the last good output
    assert (
        main(
            [
                "run",
                "zisis2013",
                "--out",
                str(out),
                "--quiet",
                "--accept-unstable",
                "--set",
                "n_per_length=100",
                "--set",
                "effects.viscosity=off",
            ]
        )
        == 0
    )


def test_failed_write_leaves_no_file(tmp_path, monkeypatch):
    out = tmp_path / "z.nc"
    ds = xr.Dataset({"a": ("x", np.arange(3.0))})

    def broken(self, path, **kwargs):
        open(path, "wb").write(b"half a file")
        raise OSError("disk full")

    monkeypatch.setattr(xr.Dataset, "to_netcdf", broken)
    with pytest.raises(OSError):
        io.write_netcdf(ds, out)
    assert list(tmp_path.iterdir()) == []


# --- the commands a user runs by hand ---------------------------------------------------------


def test_plan_prints_effects_time_step_waves_and_cost(capsys):
    assert main(["plan", "zisis2013", "--set", "n_per_length=100"]) == 0
    out = capsys.readouterr().out
    for words in (
        "effects:",
        "variable_h",
        "time step: fixed: dt = 0.0001",
        "CFL limit (20)",
        "outputs at t = 0, 0.1, 0.2, 0.35",
        "predicted waves and plateaus at t = 0.1",
        "estimated cost: 110 particles x 3500 steps",
    ):
        assert words in out, words


def test_exact_prints_the_plateau_table_and_writes_the_profile(tmp_path, capsys):
    out = tmp_path / "e.nc"
    assert main(["exact", "zisis2013", "--time", "0.1", "--out", str(out)]) == 0
    table = capsys.readouterr().out
    assert "chained Riemann problems" in table and "1.640388" in table  # rho* of the impact
    with xr.open_dataset(out) as ds:
        assert {"rho", "u", "p"} <= set(ds.data_vars)
        assert float(ds["rho"].max()) == pytest.approx(1.640388, rel=1e-6)


def test_errors_prints_and_writes_the_table_of_a_run(tmp_path, capsys):
    run_path, table_path = tmp_path / "z.nc", tmp_path / "errors.csv"
    assert main(["run", "zisis2013", "--out", str(run_path), "--quiet", *SHORT]) == 0
    capsys.readouterr()
    assert main(["errors", str(run_path), "--out", str(table_path)]) == 0
    out = capsys.readouterr().out
    assert "plateau errors relative, margin 4 h" in out and "rho mean" in out
    rows = table_path.read_text().splitlines()
    assert rows[0].startswith("time,") and len(rows) > 3


def test_check_runs_judges_and_draws(tmp_path, capsys):
    code = main(
        [
            "check",
            "zisis2013",
            "--set",
            "n_per_length=100",
            "--set",
            "t_end=0.1",
            "--set",
            "output_times=[0.1]",
            "--out-dir",
            str(tmp_path),
        ]
    )
    assert code == 0
    out = capsys.readouterr().out
    assert "zisis2013 (n_per_length = 100, completed)" in out and "rho mean" in out
    for suffix in (".nc", ".csv", ".png"):
        assert (tmp_path / f"zisis2013{suffix}").stat().st_size > 1000, suffix
