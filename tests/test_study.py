"""Grid expansion (sphshock.studies.grid) and aggregation (sphshock.studies.summary),
without Snakemake."""

import copy
from pathlib import Path

import numpy as np
import pandas as pd
import pytest
import xarray as xr
import yaml
from helpers.workflow import expected_cases

from sphshock.scene import load_scene
from sphshock.studies import grid as st
from sphshock.studies import summary as sm
from sphshock.studies.config import StudyError

ROOT = Path(__file__).resolve().parents[1]
CONFIG = yaml.safe_load((ROOT / "config" / "config.yaml").read_text())


@pytest.fixture(scope="module")
def study():
    return st.Study(copy.deepcopy(CONFIG), workdir=ROOT)


def test_shipped_config_expands_to_the_union_of_its_grids(study):
    got = {
        (c.layout, c.n_per_length, c.Ca_ratio, c.impedance_ratio, c.alpha_rho) for c in study.cases
    }
    assert got == expected_cases(CONFIG)
    assert len(study.cases) == len(got)  # a case shared by two grids runs once
    axes = {axis: {getattr(c, axis) for c in study.cases} for axis in st.AXES}
    assert len(axes["alpha_rho"]) >= 5 and {0.0, 0.4} <= axes["alpha_rho"]
    assert len(axes["Ca_ratio"]) >= 4 and len(axes["layout"]) >= 4


@pytest.mark.parametrize(
    "value",
    [
        0.25,
        1e-05,
        1e-4,
        100.0,
        3,
        None,
        "off",
        [0.1, 0.2],
        [{"material": "gamma", "x": [0.0, 0.5], "u": 1.0}],
        {"a": 1.5e-7},
    ],
)
def test_override_values_read_back_as_written(value):
    assert yaml.safe_load(st.yaml_value(value)) == value


def test_paths_name_their_parameters_and_read_back(study):
    for case in study.cases[:10] + study.cases[-10:]:
        assert st.parse_stem(case.run_path) == case.params()
        assert (
            study.case_from_wildcards(
                case.params() | {a: st.format_value(getattr(case, a)) for a in st.AXES}
            )
            == case
        )
    wild = {
        "layout": "sandwich",
        "n_per_length": "200",
        "Ca_ratio": "0.25",
        "impedance_ratio": "1.0",
        "scheme": "paper",
        "mass_flux_form": "paper",
        "alpha_rho": "0.40",
    }
    with pytest.raises(StudyError, match="alpha_rho~0.40: write the value as 0.4"):
        study.case_from_wildcards(wild)
    with pytest.raises(StudyError, match="mass_flux_form~riemann: unknown form"):
        study.case_from_wildcards(wild | {"alpha_rho": "0.4", "mass_flux_form": "riemann"})


def test_scheme_axis_names_the_path_and_sets_scheme_and_time_step(study):
    """A riemann case steps adaptively (time_step.adaptive); a paper case keeps the fixed step
    cfl x (20) of its initial state, the same dt as before the axis existed (1e-4 at n = 400
    for zisis2013); riemann takes only the form paper; an unknown scheme in a path is refused."""
    riemann = st.Case("sandwich", 400, 0.25, 1.0, 1.0, scheme="riemann")
    assert "/scheme~riemann/mass_flux_form~paper/alpha_rho~1.0" in riemann.run_path
    scene = study.scene(riemann)
    assert scene.numerics.scheme == "riemann" and scene.numerics.adaptive_cfl == 0.1
    # the scheme's own defaults, as `sphshock run` gives them (the base scene names paper)
    assert (scene.numerics.omega, scene.numerics.beta) == ("volume", 4.0)
    cli = load_scene(study.scene_source("sandwich"), study.overrides(riemann))
    assert scene == cli
    paper = study.scene(st.Case("sandwich", 400, 0.25, 1.0, 0.4))
    assert paper.numerics.scheme == "paper" and paper.numerics.adaptive_cfl is None
    assert paper.numerics.dt == pytest.approx(1e-4, rel=1e-12)
    grid = {
        "name": "g",
        "layout": ["sandwich"],
        "Ca_ratio": [0.25],
        "alpha_rho": [1.0],
        "n_per_length": [200],
        "scheme": ["paper", "riemann"],
        "mass_flux_form": ["paper", "volume"],
    }
    both = st.Study({**study.config, "grids": [grid]})
    assert sorted((c.scheme, c.mass_flux_form) for c in both.cases) == [
        ("paper", "paper"),
        ("paper", "volume"),
        ("riemann", "paper"),
    ]
    wild = st.parse_stem(riemann.run_path) | {"n_per_length": "400", "scheme": "godunov"}
    wild = {k: str(v) for k, v in wild.items()}
    with pytest.raises(StudyError, match="scheme~godunov: unknown scheme"):
        study.case_from_wildcards(wild)


def test_mass_flux_form_axis_sets_the_scene_and_names_the_path(study):
    case = st.Case("sandwich", 400, 0.25, 1.0, 0.4, mass_flux_form="volume")
    assert "/mass_flux_form~volume/alpha_rho~0.4" in case.run_path
    assert study.scene(case).effects.mass_flux_form == "volume"
    assert study.scene(st.Case("sandwich", 400, 0.25, 1.0, 0.4)).effects.mass_flux_form == "paper"


def test_paper_case_becomes_the_paper_scene(study):
    case = st.Case("sandwich", 400, 0.25, 1.0, 0.4)
    overrides = study.overrides(case)
    assert overrides["materials.beta.Ca"] == 0.25
    assert overrides["materials.beta.rho0"] == 0.5
    # a fixed step, cfl 0.1 times the limit (20) of the initial state: the paper's 1e-4
    assert overrides["numerics.cfl"] is None
    assert overrides["numerics.dt"] == pytest.approx(1e-4, rel=1e-12)
    scene = study.scene(case)
    builtin = load_scene("zisis2013")
    assert scene.materials == builtin.materials and scene.layers == builtin.layers
    assert scene.time_step() == pytest.approx(1e-4, rel=1e-12)  # cfl 0.1 reproduces dt
    # the command-line form gives the same scene
    args = study.set_arguments(case)
    assert load_scene("zisis2013", args[1::2]) == scene


def test_time_step_follows_resolution(study):
    dts = [study.scene(st.Case("sandwich", n, 0.25, 1.0, 0.4)).time_step() for n in (100, 800)]
    assert dts[0] / dts[1] == pytest.approx(8.0)


def test_stack_layout_alternates_materials_on_the_lattice(study):
    layers = study.scene(st.Case("stack", 200, 0.25, 1.0, 0.4)).layers
    assert layers[0].material == "gamma" and layers[0].u == 1.0
    assert [layer.material for layer in layers[1:]] == ["alpha", "beta"] * 3
    edges = [layer.x[0] for layer in layers[1:]] + [layers[-1].x[1]]
    assert edges == pytest.approx([0.5, 0.6, 0.7, 0.8, 0.9, 1.0, 1.1], abs=0)


def test_density_ratio_list_becomes_impedance_ratios():
    config = copy.deepcopy(CONFIG)
    config["grids"] = [
        {
            "name": "g",
            "layout": ["sandwich"],
            "Ca_ratio": [0.25, 0.01],
            "density_ratio": [0.5, 0.001],
            "alpha_rho": [0.4],
            "n_per_length": [200],
        }
    ]
    cases = st.Study(config, workdir=ROOT).cases
    assert {(c.Ca_ratio, c.impedance_ratio, c.density_ratio) for c in cases} == {
        (0.25, 1.0, 0.5),
        (0.25, 0.002, 0.001),
        (0.01, 5.0, 0.5),
        (0.01, 0.01, 0.001),
    }


@pytest.mark.parametrize(
    "change, words",
    [
        (
            lambda c: c["grids"][0]["layout"].append("nonesuch"),
            ["grids[0] (dissipation).layout", "nonesuch"],
        ),
        (
            lambda c: (
                c["layouts"].update(
                    odd={"scene": "zisis2013", "stack": {"layers": 7, "x": [0.5, 1.1]}}
                )
                or c["grids"][0]["layout"].append("odd")
            ),
            ["layouts.odd", "lattice"],
        ),
        (
            lambda c: (
                c["layouts"].update(plain={"scene": "homogeneous"})
                or c["grids"][0]["layout"].append("plain")
            ),
            ["layouts.plain", "beta"],
        ),
        (
            lambda c: c["grids"][1].update(density_ratio=[0.1]),
            ["grids[1] (reflection)", "not both"],
        ),
        (
            lambda c: c["layouts"]["sandwich"].update(scene="no/such/file.yaml"),
            ["layouts.sandwich.scene"],
        ),
    ],
)
def test_bad_study_is_refused_naming_the_key(change, words):
    config = copy.deepcopy(CONFIG)
    change(config)
    with pytest.raises(StudyError) as err:
        st.Study(config, workdir=ROOT)
    for word in words:
        assert word in str(err.value)


def test_runtime_and_memory_requests_grow_with_the_work(study):
    small = study.runtime_minutes(st.Case("sandwich", 100, 0.25, 1.0, 0.4))
    large = study.runtime_minutes(st.Case("sandwich", 6400, 0.25, 1.0, 0.4))
    assert 5 <= small < large
    # the request grows with the stored outputs (8 variables x 8 bytes x particles x times,
    # doubled): 7040 particles at 4 output times ask 3 MB more than 110 particles
    small_mb = study.memory_mb(st.Case("sandwich", 100, 0.25, 1.0, 0.4))
    large_mb = study.memory_mb(st.Case("sandwich", 6400, 0.25, 1.0, 0.4))
    assert small_mb >= 1000 and large_mb - small_mb == 3


# --- summary on fake runs and a fake error table -----------------------------------------


def fake_run(path: Path, completed: bool, times=(0.0, 0.1, 0.2)) -> Path:
    times = np.array(times if completed else times[:2])
    n = 5
    ds = xr.Dataset(
        {
            "x": (("time", "particle"), np.tile(np.arange(n) / n, (times.size, 1))),
            "momentum_change_history": ("step", np.array([0.0, 1e-16, 2e-16])),
            "time_history": ("step", np.array([0.05, 0.1, 0.15])),
            "energy": ("time", np.linspace(1.0, 0.99, times.size)),
            "energy_history": ("step", np.array([1.0, 0.995, 0.99])),
        },
        coords={"time": times, "particle": np.arange(n), "step": [50, 100, 150]},
        attrs={
            "completed": int(completed),
            "status": "completed" if completed else "failed",
            "failure_criterion": "" if completed else "density rho <= 0",
            "failure_time": np.nan if completed else 0.15,
            "wall_seconds": 0.5,
            "cpu_seconds": 0.5,
            "compile_seconds": 0.3,
            "peak_rss_mb": 200.0,
            "particle_steps_per_second": 1e7,
            "n_particles": n,
            "n_steps": 100,
            "dt": 1e-3,
        },
    )
    path.parent.mkdir(parents=True, exist_ok=True)
    ds.to_netcdf(path, engine="netcdf4")
    return path


def fake_error_table(ds, margin_h=4.0):
    """A tidy table like analysis.plateau_errors': rows keyed by (time, plateau), strings."""
    rows = []
    for t in ds["time"].values:
        for k, kind in enumerate(["plateau", "plateau", "interface"]):
            rows.append(
                {
                    "time": t,
                    "plateau": k,
                    "kind": kind,
                    "label": f"{kind} {k}",
                    "n_particles": 10 + k,
                    "headline": int(k == 1),
                    "exact_rho": 1.64 if kind == "plateau" else np.nan,
                    "rho_mean_rel_error": (
                        0.01 * (k + 1) * (1 + t) if kind == "plateau" else np.nan
                    ),
                    "oscillation": 0.05 if kind == "interface" else np.nan,
                    "flag": bool(k),
                }
            )
    frame = pd.DataFrame(rows)
    table = xr.Dataset.from_dataframe(frame.rename_axis("row"))
    for name in table.variables:
        table[name].attrs.update(long_name=f"fake {name}", units="1")
    return table


@pytest.fixture()
def fake_cases(tmp_path):
    rows = []
    for layout, ca, a, ok in [
        ("sandwich", 0.25, 0.0, True),
        ("sandwich", 0.25, 0.4, True),
        ("sandwich", 4.0, 0.4, False),
        ("stack", 0.25, 0.4, True),
    ]:
        case = st.Case(layout, 100, ca, 1.0, a)
        fake_run(tmp_path / case.run_path, ok)
        bench = tmp_path / case.benchmark_path
        bench.parent.mkdir(parents=True, exist_ok=True)
        bench.write_text(
            "s\th:m:s\tmax_rss\tmax_vms\tmax_uss\tmax_pss\tio_in\tio_out\t"
            "mean_load\tcpu_time\n2.10\t0:00:02\t230.5\t1\t1\t1\t0\t0\t90\t1.9\n"
        )
        rows.append(
            {**case.params(), "run": str(tmp_path / case.run_path), "benchmark": str(bench)}
        )
    return pd.DataFrame(rows)


def test_summary_has_the_grid_axes_as_dimensions(fake_cases, tmp_path):
    ds, tidy = sm.build_summary(fake_cases, error_table=fake_error_table, log=lambda s: None)
    assert set(ds.dims) == {*st.AXES, "time", "plateau"}
    assert ds.sizes["layout"] == 2 and ds.sizes["alpha_rho"] == 2 and ds.sizes["Ca_ratio"] == 2
    point = dict(
        layout="sandwich",
        n_per_length=100,
        Ca_ratio=0.25,
        impedance_ratio=1.0,
        scheme="paper",
        mass_flux_form="paper",
    )
    # error measures keep alpha_rho (even where they do not vary with it); descriptions
    # of the exact solution and labels do not have it
    assert "alpha_rho" in ds["rho_mean_rel_error"].dims
    assert "alpha_rho" not in ds["exact_rho"].dims and "alpha_rho" not in ds["label"].dims
    err = ds["rho_mean_rel_error"].sel({**point, "alpha_rho": 0.4, "time": 0.2, "plateau": 1})
    assert float(err) == pytest.approx(0.024)
    # the unstable case is recorded, with fewer output times
    bad = ds.sel(
        layout="sandwich",
        n_per_length=100,
        Ca_ratio=4.0,
        impedance_ratio=1.0,
        scheme="paper",
        mass_flux_form="paper",
        alpha_rho=0.4,
    )
    assert int(bad["completed"]) == 0 and bad["failure_criterion"].item() == "density rho <= 0"
    assert np.isnan(bad["rho_mean_rel_error"].sel(time=0.2)).all()
    assert ds.attrs["n_cases"] == 4 and ds.attrs["n_unstable"] == 1
    # a table column named like a per-case variable is kept apart
    assert "table_n_particles" in ds and ds["n_particles"].dims == tuple(st.AXES)
    # cost from the run and from the benchmark
    assert float(ds["job_wall_seconds"].sel({**point, "alpha_rho": 0.0})) == 2.10
    assert float(ds["job_max_rss_mb"].sel({**point, "alpha_rho": 0.0})) == 230.5
    assert float(ds["energy_change"].sel({**point, "alpha_rho": 0.0})) == pytest.approx(-0.01)
    # units and long_name on every variable, and density_ratio follows the rule
    for name, var in ds.variables.items():
        assert "units" in var.attrs and var.attrs.get("long_name"), name
    assert float(ds["density_ratio"].sel(Ca_ratio=0.25, impedance_ratio=1.0)) == 0.5
    # tidy table: one row per case, time and plateau that exist
    assert len(tidy) == 3 * 3 + 3 * 3 + 2 * 3 + 3 * 3
    # written and read back: the dense summary again, to the last bit
    sm.write_summary(ds, tmp_path / "s.nc")
    back = sm.read_summary(tmp_path / "s.nc")
    assert sm.summary_differences(ds, back)[0] == []
    physics = {k: v for k, v in point.items() if k not in ("mass_flux_form", "scheme")}
    # the exact solution's, like alpha_rho
    assert "mass_flux_form" not in back["label"].dims and "scheme" not in back["label"].dims
    assert back["label"].sel({**physics, "time": 0.1, "plateau": 2}).item() == "interface 2"
    assert back["oscillation"].sel({**point, "alpha_rho": 0.0, "time": 0.1, "plateau": 2}) == 0.05


def test_summary_file_holds_only_the_cases_run(fake_cases, tmp_path):
    """On disk: a `case` dimension of the 4 cases run (of 32 combinations), its axes as
    coordinates that plain xarray makes a MultiIndex and unstacks; text compressed, counts
    as integers."""
    ds, _ = sm.build_summary(fake_cases, error_table=fake_error_table, log=lambda s: None)
    sm.write_summary(ds, tmp_path / "s.nc")
    with xr.open_dataset(tmp_path / "s.nc", engine="netcdf4") as raw:
        raw.load()
    assert dict(raw.sizes) == {"case": 4, "time": 3, "plateau": 3}
    assert raw["n_particles"].dtype == np.int32 and raw["completed"].dtype == np.int32
    assert raw["outcome"].encoding["dtype"] == np.dtype("S1")  # characters, not vlen strings
    assert raw["label"].encoding["zlib"]
    cases = raw.set_index(case=raw.attrs["case_index"].split())
    err = cases["rho_mean_rel_error"].sel(
        layout="sandwich", n_per_length=100, Ca_ratio=0.25, alpha_rho=0.4, time=0.2, plateau=1
    )
    assert float(err.squeeze()) == pytest.approx(0.024)
    dense = cases.unstack("case")
    assert float(dense["completed"].sum()) == 3 and int(dense["completed"].count()) == 4


def test_summaries_of_parts_merge_to_the_whole(fake_cases):
    whole, _ = sm.build_summary(fake_cases, error_table=fake_error_table, log=lambda s: None)
    parts = [
        sm.build_summary(
            fake_cases[fake_cases.layout == name], error_table=fake_error_table, log=lambda s: None
        )[0]
        for name in ("sandwich", "stack")
    ]
    merged = sm.merge_summaries(parts)
    for name in ("completed", "rho_mean_rel_error", "job_wall_seconds", "exact_rho"):
        xr.testing.assert_allclose(merged[name].transpose(*whole[name].dims), whole[name])
    assert (merged["label"].transpose(*whole["label"].dims).values == whole["label"].values).all()
    assert merged["rho_mean_rel_error"].attrs["long_name"] == "fake rho_mean_rel_error"


def test_summary_differences_see_results_not_costs(fake_cases):
    """`sphshock compare`: equal summaries differ nowhere; a cost differs harmlessly; a
    result changed in its last digit is found."""
    a, _ = sm.build_summary(fake_cases, error_table=fake_error_table, log=lambda s: None)
    b = a.copy(deep=True)
    assert sm.summary_differences(a, b)[0] == []
    b["job_wall_seconds"] = b["job_wall_seconds"] * 2
    # the accuracy study's ratios of timings are costs too
    a["effect_time_ratio"] = a["job_wall_seconds"] / 3.0
    b["effect_time_ratio"] = a["effect_time_ratio"] * 1.5
    problems, compared = sm.summary_differences(a, b)
    assert problems == [] and "job_wall_seconds" not in compared and "completed" in compared
    assert "effect_time_ratio" not in compared
    values = b["rho_mean_rel_error"].values
    index = tuple(np.argwhere(np.isfinite(values))[0])
    values[index] = np.nextafter(values[index], np.inf)
    problems, _ = sm.summary_differences(a, b)
    assert len(problems) == 1 and problems[0].startswith("rho_mean_rel_error: 1 values differ")


def test_summary_without_error_module_keeps_cost_and_stability(fake_cases):
    # a run whose table cannot be computed (here: an error table that raises)
    def missing(ds, **kw):
        raise ImportError("no error table")

    ds, tidy = sm.build_summary(fake_cases, error_table=missing, log=lambda s: None)
    assert "time" not in ds.dims and ds.attrs["n_cases"] == 4
    assert set(np.unique(ds["errors_status"].values)) >= {"ImportError: no error table"}


def test_table_frame_accepts_a_table_with_time_and_plateau_dimensions():
    table = xr.Dataset(
        {"rho_mean_rel_error": (("time", "plateau"), np.ones((2, 3)))},
        coords={"time": [0.1, 0.2], "plateau": [0, 1, 2]},
    )
    frame, keys, numeric, strings, _ = sm.table_frame(table)
    assert keys == ["time", "plateau"] and numeric == ["rho_mean_rel_error"] and not strings
    assert len(frame) == 6
