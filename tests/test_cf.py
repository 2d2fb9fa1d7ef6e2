"""Every kind of netCDF file the package writes passes a CF checker (the IOOS compliance
checker, CF 1.10, installed from the package registry with its units library): a run (and
one that failed), its error table, an exact solution and a summary."""

import json

import numpy as np
import pandas as pd
import pytest
import xarray as xr

from sphshock.cli import main
from sphshock.studies.grid import AXES
from sphshock.studies.summary import build_summary, write_summary

runner = pytest.importorskip(
    "compliance_checker.runner",
    reason="the CF checker is missing: pip install -r requirements-dev.txt",
)

# The one message allowed. The checker takes a dimension named `time` to be CF time and
# asks for standard_name = time, which CF ties to units of time since an epoch. Our time is
# non-dimensional (units 1: t c0 / L), which CF's time coordinates cannot express; and CF
# standardises no variable or dimension names (CF 1.10, section 2.3), so the name alone
# makes no rule. Renaming `time` would break every user's .sel(time=...).
NAME_HEURISTIC = "Coordinate variable 'time' should have standard_name='time', found: 'None'"

SHORT = ["--set", "t_end=0.02", "--set", "output_times=[0.01]", "--set", "n_per_length=100"]


def cf_problems(path, tmp_path) -> list[str]:
    """The checker's failed high- and medium-priority results for a file (its messages)."""
    report = tmp_path / f"{path.stem}.cf.json"
    runner.CheckSuite.load_all_available_checkers()
    runner.ComplianceChecker.run_checker(
        str(path), ["cf:1.10"], 0, "normal", output_filename=str(report), output_format="json"
    )
    result = json.loads(report.read_text())["cf:1.10"]
    assert not result.get("errors"), result["errors"]  # the checker's own exceptions
    problems = []
    for priority in ("high_priorities", "medium_priorities"):
        for item in result.get(priority, []):
            passed, total = item["value"]
            if passed < total:
                problems += [f"{item['name']}: {m}" for m in item["msgs"] if m != NAME_HEURISTIC]
                problems += [f"{item['name']}: (no message)"] if not item["msgs"] else []
    return problems


@pytest.fixture(scope="module")
def files(tmp_path_factory):
    where = tmp_path_factory.mktemp("cf")
    cases = []
    for alpha in (0.0, 0.4):
        run = where / f"a{alpha}.nc"
        values = dict(
            layout="sandwich",
            n_per_length=100,
            Ca_ratio=0.25,
            impedance_ratio=1.0,
            scheme="paper",
            mass_flux_form="paper",
            alpha_rho=alpha,
        )
        grid = [a for axis in AXES for a in ("--case", f"{axis}={values[axis]}")]
        sets = [*SHORT, "--set", f"numerics.alpha_rho={alpha}"]
        assert main(["run", "zisis2013", "--out", str(run), "--quiet", *sets, *grid]) == 0
        cases.append({**values, "run": str(run)})
    assert main(["errors", str(where / "a0.4.nc"), "--out", str(where / "errors.nc")]) == 0
    assert main(["exact", "zisis2013", "--time", "0.1", "--out", str(where / "exact.nc")]) == 0
    # a run with the energy equation and units (mm, microsecond, km s-1, GPa, MJ kg-1)
    energy = ["--set", "n_per_length=20", "--set", "output_times=[]", "--set", "t_end=0.05"]
    assert main(["run", "cu-on-cu", "--out", str(where / "cu.nc"), "--quiet", *energy]) == 0
    # a run that fails before its first output time: its file holds the whole schedule, the
    # states missing where it did not reach (io.run_file_form)
    unstable = ["--set", "effects.viscosity=off", "--set", "layers.0.u=3.0", *SHORT]
    failed = ["run", "zisis2013", "--out", str(where / "failed.nc"), "--quiet"]
    assert main([*failed, "--accept-unstable", *unstable]) == 0
    with xr.open_dataset(where / "failed.nc", engine="netcdf4") as ds:
        assert ds.attrs["output_times_reached"] < ds.sizes["time"] and ds["rho"].isnull().any()
    summary, _ = build_summary(pd.DataFrame(cases), log=lambda line: None)
    write_summary(summary, where / "summary.nc")
    return where


@pytest.mark.parametrize(
    "name", ["a0.4.nc", "failed.nc", "errors.nc", "exact.nc", "summary.nc", "cu.nc"]
)
def test_file_passes_the_cf_checker(files, name, tmp_path):
    assert cf_problems(files / name, tmp_path) == []


def test_the_checker_sees_a_broken_file(files, tmp_path):
    """The check can fail: units UDUNITS does not know, as the summary had them ("MiB")."""
    with xr.open_dataset(files / "a0.4.nc", engine="netcdf4") as ds:
        ds = ds.load()
    ds["rho"].attrs["units"] = "MiB"
    ds["u"].attrs.pop("long_name")
    ds["u"].attrs["standard_name"] = "not_a_standard_name"
    broken = tmp_path / "broken.nc"
    ds.to_netcdf(broken)
    problems = cf_problems(broken, tmp_path)
    assert any('"MiB" are not recognized by UDUNITS' in p for p in problems), problems
    assert any("not_a_standard_name" in p for p in problems), problems
    assert np.isfinite(ds["rho"]).all()


@pytest.mark.parametrize("name", ["a0.4.nc", "errors.nc", "exact.nc", "summary.nc"])
def test_file_says_where_it_came_from(files, name):
    with xr.open_dataset(files / name, engine="netcdf4") as ds:
        attrs = dict(ds.attrs)
    verb = {"a0.4.nc": "run", "errors.nc": "errors", "exact.nc": "exact"}.get(name, "summarize")
    when, _, line = attrs["history"].partition(": ")
    assert when == attrs["date_created"] and line.startswith(f"sphshock {verb}"), attrs["history"]
    assert attrs["code_version"] in line and attrs["Conventions"] == "CF-1.10"
    for library in ("Python", "numpy", "numba", "xarray", "netCDF4"):
        assert f"{library} " in attrs["software_versions"], library


def test_keeping_the_fastest_run_adds_a_line_to_its_history(files, tmp_path):
    copies = []
    for k in (1, 2):
        copies.append(tmp_path / f"{k}.nc")
        copies[-1].write_bytes((files / "a0.4.nc").read_bytes())
    kept = tmp_path / "kept.nc"
    assert main(["accuracy", "keep-fastest", *map(str, copies), "--out", str(kept)]) == 0
    with xr.open_dataset(kept, engine="netcdf4") as ds:
        lines = ds.attrs["history"].splitlines()
    assert len(lines) == 2 and "sphshock run zisis2013" in lines[0]
    assert "sphshock accuracy keep-fastest" in lines[1]
