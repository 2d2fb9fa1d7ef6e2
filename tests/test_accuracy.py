"""The accuracy-cost study (sphshock.studies.accuracy, accuracy_summary): fits, Pareto
front, cheapest settings, effect runs from tiny real runs, the study's expansion from the
shipped config, and its DAG."""

import copy
from pathlib import Path

import numpy as np
import pandas as pd
import pytest
import xarray as xr
import yaml

from sphshock.analysis import work_precision
from sphshock.cli import main as sphshock_main
from sphshock.scene import load_scene
from sphshock.studies import accuracy as ac
from sphshock.studies import accuracy_report, accuracy_summary
from sphshock.studies import grid as st
from sphshock.studies.config import StudyError

ROOT = Path(__file__).resolve().parents[1]
CONFIG = yaml.safe_load((ROOT / "config" / "config.yaml").read_text())


# --- fits -----------------------------------------------------------------------------------------


@pytest.mark.parametrize("order", [0.5, 1.0, 2.0])
def test_convergence_order_fit_recovers_a_known_order(order):
    n = np.array([100, 200, 400, 800, 1600, 3200], float)
    rng = np.random.default_rng(1)
    error = 0.3 * n**-order * np.exp(rng.normal(0, 0.01, n.size))
    q, stderr, points = work_precision.convergence_order(n, error)
    assert q == pytest.approx(order, abs=0.02) and points == 6
    assert 0 < stderr < 0.02
    # a pre-asymptotic coarse point is left out by min_n; NaN and non-positive values are skipped
    spoiled = error.copy()
    spoiled[0] = 10.0
    spoiled[3] = np.nan
    q, _, points = work_precision.convergence_order(n, spoiled, min_n=200)
    assert q == pytest.approx(order, abs=0.03) and points == 4


def test_power_law_fit_of_cost_and_degenerate_inputs():
    n = np.array([200, 400, 800, 1600], float)
    k, stderr, points = work_precision.power_law_fit(n, 3e-6 * n**2)
    assert k == pytest.approx(2.0, abs=1e-12) and stderr == pytest.approx(0, abs=1e-9)
    assert np.isnan(work_precision.power_law_fit([100.0], [1.0])[0])
    assert np.isnan(work_precision.power_law_fit([100.0, 100.0], [1.0, 2.0])[0])
    k, stderr, points = work_precision.power_law_fit([100.0, 200.0], [1.0, 4.0])
    assert k == pytest.approx(2.0) and np.isnan(stderr) and points == 2


# --- Pareto front and the cheapest setting --------------------------------------------------------


def test_pareto_front_keeps_only_settings_nothing_beats():
    cost = [1.0, 2.0, 2.0, 3.0, 4.0, np.nan, 5.0, 4.0]
    error = [0.5, 0.3, 0.4, 0.35, 0.1, 0.01, 0.1, 0.2]
    front = work_precision.pareto_front(cost, error)
    # (2, 0.4) loses to (2, 0.3); (3, 0.35) to (2, 0.3); (5, 0.1) to (4, 0.1); (4, 0.2) to
    # (4, 0.1); a NaN cost is never on the front
    assert front.tolist() == [True, True, False, False, True, False, False, False]
    brute = [
        not any(
            (cj <= ci and ej <= ei and (cj < ci or ej < ei))
            for cj, ej in zip(cost, error)
            if np.isfinite(cj)
        )
        and np.isfinite(ci)
        for ci, ei in zip(cost, error)
    ]
    assert front.tolist() == brute


def test_pareto_front_matches_brute_force_on_random_points():
    rng = np.random.default_rng(7)
    cost, error = rng.random(60), rng.random(60)
    front = work_precision.pareto_front(cost, error)
    brute = [
        not any((cj <= ci and ej <= ei and (cj < ci or ej < ei)) for cj, ej in zip(cost, error))
        for ci, ei in zip(cost, error)
    ]
    assert front.tolist() == brute and front.sum() >= 1


def test_cheapest_setting():
    cost = [0.1, 0.4, 1.6, 0.2, 0.8, np.nan]
    error = [0.02, 0.008, 0.004, 0.009, 0.003, 0.0001]
    assert work_precision.cheapest_setting(cost, error, 0.01) == 3  # 0.2 s beats 0.4 s
    assert work_precision.cheapest_setting(cost, error, 0.005) == 4
    assert work_precision.cheapest_setting(cost, error, 0.001) is None  # only the NaN-cost point
    assert work_precision.cheapest_setting(cost, error, 0.02) == 0  # "at most" the threshold


# --- the analysis on synthetic curves -------------------------------------------------------------


def synthetic_curves() -> xr.Dataset:
    """Two scenes x two alpha_rho x four resolutions with known errors and times.

    error = c_a n^-q_a; solver time = 1e-6 n^2 (alpha_rho 0.4 costs 10 % more).
    """
    n = np.array([100, 200, 400, 800])
    alphas = np.array([0.0, 0.4])
    scenes = ["A", "B"]
    orders = {0.0: 0.5, 0.4: 1.0}
    consts = {("A", 0.0): 0.1, ("A", 0.4): 1.2, ("B", 0.0): 0.05, ("B", 0.4): 2.0}
    err = np.zeros((2, 2, 4, len(ac.MEASURES)))
    wall = np.zeros((2, 2, 4))
    for s, scene in enumerate(scenes):
        for a, alpha in enumerate(alphas):
            base = consts[(scene, alpha)] * n.astype(float) ** -orders[alpha]
            err[s, a] = base[:, None] * np.array([1.0, 3.0, 0.5, 2.0])
            wall[s, a] = 1e-6 * n**2 * (1.1 if alpha else 1.0)
    ds = xr.Dataset(
        {
            "error": (("scene", "alpha_rho", "n_per_length", "measure"), err),
            "wall_seconds": (("scene", "alpha_rho", "n_per_length"), wall),
            "cpu_seconds": (("scene", "alpha_rho", "n_per_length"), 0.9 * wall),
            "job_wall_seconds": (("scene", "alpha_rho", "n_per_length"), wall + 2.0),
            "completed": (("scene", "alpha_rho", "n_per_length"), np.ones((2, 2, 4))),
        },
        coords={
            "scene": scenes,
            "alpha_rho": alphas,
            "n_per_length": n,
            "measure": list(ac.MEASURES),
        },
    )
    return ds


def test_analysis_fits_fronts_and_cheapest_table():
    ds = accuracy_summary.add_analysis(
        synthetic_curves(), thresholds=[0.0101, 0.0061, 0.001], fit_min_n=0
    )
    order = ds["convergence_order"].sel(measure="plateau_mean")
    assert order.sel(alpha_rho=0.0).values == pytest.approx([0.5, 0.5])
    assert order.sel(alpha_rho=0.4).values == pytest.approx([1.0, 1.0])
    assert ds["cost_exponent_wall_seconds"].values == pytest.approx(np.full((2, 2), 2.0))
    # scene A, plateau_mean at n = 100, 200, 400, 800:
    #   alpha_rho 0:   0.01,  0.00707, 0.005,  0.00354  in 0.01,  0.04,  0.16,  0.64 s
    #   alpha_rho 0.4: 0.012, 0.006,   0.003,  0.0015   in 0.011, 0.044, 0.176, 0.704 s
    a = ds.sel(scene="A")
    cheapest = {
        name: a[f"cheapest_{name}"].values.tolist()
        for name in ("n_per_length", "alpha_rho", "wall_seconds")
    }
    assert cheapest["n_per_length"][:2] == [100, 200] and np.isnan(cheapest["n_per_length"][2])
    assert cheapest["alpha_rho"][:2] == [0.0, 0.4]
    assert cheapest["wall_seconds"][:2] == pytest.approx([0.01, 0.044])
    # the front, in order of time: a0 n100, a0 n200, a0.4 n200, a0 n400, a0.4 n400, a0.4 n800
    # (a0.4 n100 is slower and worse than a0 n100; a0 n800 slower and worse than a0.4 n400)
    front = a["pareto"].sel(measure="plateau_mean")
    assert front.sel(alpha_rho=0.0).values.tolist() == [1, 1, 1, 0]
    assert front.sel(alpha_rho=0.4).values.tolist() == [0, 1, 1, 1]
    text = accuracy_report.text_report(accuracy_summary.finish(ds, "rho", "plateau_mean", 4.0))
    line = next(row for row in text.splitlines() if row.startswith("A "))
    assert "n=100 a_rho=0: 0.01 s (0.009 s)" in line and "n=200 a_rho=0.4: 0.044 s" in line
    assert line.rstrip().endswith("not reached")


# --- the study from the shipped config ------------------------------------------------------------


@pytest.fixture(scope="module")
def accuracy_study():
    return ac.AccuracyStudy(copy.deepcopy(CONFIG), workdir=ROOT)


def test_shipped_accuracy_block_expands_to_its_grid(accuracy_study):
    block = CONFIG["accuracy"]
    grid = block["grids"][0]
    assert {"sandwich", "bilayer", "homogeneous"} <= set(accuracy_study.scenes)
    assert {100, 200, 400, 800, 1600, 3200} <= set(grid["n_per_length"])
    assert len(accuracy_study.cases) == sum(
        len(g["layout"]) * len(g["n_per_length"]) * len(g["alpha_rho"]) for g in block["grids"]
    )
    # the riemann scheme's scenes beside the paper's
    assert {c.scheme for c in accuracy_study.cases} == {"paper", "riemann"}
    # the runs are ordinary case paths of the main study (the simulate rule makes them)
    main = st.Study(copy.deepcopy(CONFIG), workdir=ROOT)
    for case in accuracy_study.cases[::7]:
        wild = {axis: st.format_value(getattr(case, axis)) for axis in st.AXES}
        assert main.case_from_wildcards(wild) == case
        assert main.overrides(case) == accuracy_study.overrides(case)
    # dt follows h through the CFL factor
    dts = {
        c.n_per_length: accuracy_study.scene(c).time_step()
        for c in accuracy_study.select(layout="homogeneous", alpha_rho=0.4)
    }
    assert dts[100] / dts[800] == pytest.approx(8.0)


def test_effect_runs_switch_one_effect_off_each(accuracy_study):
    effects = accuracy_study.effect_cases()
    spec = CONFIG["accuracy"]["effects"]
    assert len(effects) == len(spec["variants"]) * len(spec["n_per_length"]) * (
        1 + len(spec["switches"])
    )
    assert len({e.run_path for e in effects}) == len(effects)
    for e in effects:
        overrides = accuracy_study.effect_overrides(e)
        args = [
            word for key, value in overrides.items() for word in [f"{key}={st.yaml_value(value)}"]
        ]
        scene = load_scene(accuracy_study.effect_scene_source(), args)
        switches = scene.effects.model_dump()
        for name in ac.SWITCHES:
            assert switches[name] == ("off" if name == e.off else "on"), (e, name)
        assert scene.n_per_length == e.n_per_length
        assert scene.numerics.alpha_rho == spec["alpha_rho"]
    assert (
        accuracy_study.effect_from_wildcards(
            {
                "variant": effects[0].variant,
                "n_per_length": str(effects[0].n_per_length),
                "off": effects[0].off,
            }
        )
        == effects[0]
    )
    with pytest.raises(StudyError):
        accuracy_study.effect_from_wildcards(
            {"variant": "nonesuch", "n_per_length": "400", "off": "none"}
        )


def test_a_layout_with_two_material_pairs_is_refused():
    config = copy.deepcopy(CONFIG)
    config["accuracy"]["grids"] = [
        {
            "name": "g",
            "layout": ["sandwich"],
            "Ca_ratio": [0.25, 4.0],
            "alpha_rho": [0.4],
            "n_per_length": [100],
        }
    ]
    config["accuracy"].pop("effects")
    with pytest.raises(
        StudyError, match="layout sandwich \\(paper scheme\\) has 2 values of Ca_ratio"
    ):
        ac.AccuracyStudy(config, workdir=ROOT)


# --- the effect-cost table from tiny real runs ----------------------------------------------------


@pytest.fixture(scope="module")
def tiny_effect_runs(tmp_path_factory):
    """zisis2013 at n = 200 to t = 0.2, each effect off in turn (without viscosity the impact
    loses particle order within a few steps: the run is recorded as unstable)."""
    where = tmp_path_factory.mktemp("effects")
    rows = []
    for off in (ac.BASELINE, *ac.SWITCHES):
        run = where / f"off~{off}.nc"
        args = [
            "run",
            "zisis2013",
            "--out",
            str(run),
            "--accept-unstable",
            "--quiet",
            "--set",
            "n_per_length=200",
            "--set",
            "t_end=0.2",
            "--set",
            "output_times=[0.1]",
            "--set",
            "numerics.dt=null",
            "--set",
            "numerics.cfl=0.1",
        ]
        if off != ac.BASELINE:
            args += ["--set", f'effects.{off}="off"']
        assert sphshock_main(args) == 0
        bench = where / f"off~{off}.tsv"
        bench.write_text(
            "s\th:m:s\tmax_rss\tmax_vms\tmax_uss\tmax_pss\tio_in\tio_out\t"
            "mean_load\tcpu_time\n2.5\t0:00:02\t200.0\t1\t1\t1\t0\t0\t90\t2.0\n"
        )
        rows.append(
            {
                "variant": "paper_impact",
                "n_per_length": 200,
                "off": off,
                "run": str(run),
                "benchmark": str(bench),
            }
        )
    return pd.DataFrame(rows)


@pytest.fixture(scope="module")
def tiny_effect_records(tiny_effect_runs):
    return accuracy_summary.effect_records(tiny_effect_runs, n_cells=400, log=lambda line: None)


def test_effect_table_from_tiny_runs(tiny_effect_runs, tiny_effect_records):
    records = tiny_effect_records
    by = records.set_index("off")
    assert by.loc["none", "completed"] == 1 and by.loc["none", "time_ratio"] == 1.0
    # viscosity off: unstable, recorded with its step and criterion, no errors
    visc = by.loc["viscosity"]
    assert visc["completed"] == 0 and visc["failure_step"] > 0
    assert "order" in visc["failure_criterion"]
    assert np.isnan(visc["time_ratio"]) and np.isnan(visc["error_plateau_mean"])
    for off in ("variable_h", "mass_flux"):
        row = by.loc[off]
        assert row["completed"] == 1
        assert row["time_ratio"] == pytest.approx(
            row["wall_seconds"] / by.loc["none", "wall_seconds"]
        )
        for m in ac.MEASURES:
            assert np.isfinite(row[f"error_{m}"])
            assert row[f"error_change_{m}"] == pytest.approx(
                row[f"error_{m}"] - by.loc["none", f"error_{m}"]
            )
    # the mass flux smooths the interfaces: without it the oscillation is larger
    assert by.loc["mass_flux", "error_change_oscillation"] > 0
    assert by.loc["none", "job_wall_seconds"] == 2.5
    ds = accuracy_summary.effects_dataset(records)
    assert ds["off"].values.tolist() == ["none", "variable_h", "viscosity", "mass_flux"]
    assert (
        int(
            ds["effect_completed"].sel(
                variant="paper_impact", effect_n_per_length=200, off="viscosity"
            )
        )
        == 0
    )
    # the errors agree with the error table of the run measured directly
    with xr.open_dataset(tiny_effect_runs["run"][0], engine="netcdf4") as run:
        run.load()
    direct = accuracy_summary.run_errors(run, n_cells=400)
    assert by.loc["none", "error_l1"] == pytest.approx(direct["l1"])


def test_text_report_names_the_unstable_effect(tiny_effect_records):
    eff = accuracy_summary.effects_dataset(tiny_effect_records)
    ds = accuracy_summary.add_analysis(synthetic_curves(), thresholds=[0.01], fit_min_n=0)
    ds = accuracy_summary.finish(xr.merge([ds, eff]), "rho", "plateau_mean", 4.0)
    text = accuracy_report.text_report(ds)
    line = next(row for row in text.splitlines() if " viscosity " in row)
    assert "unstable at t =" in line and "particle order" in line


# --- the workflow: the study is its own target ----------------------------------------------------


@pytest.mark.slow
def test_accuracy_target_has_the_jobs_its_block_implies(tmp_path):
    # (that the default sweep has no accuracy job is test_workflow's DAG count test)
    from helpers.workflow import job_counts, snakemake, workflow_copy

    work = workflow_copy(tmp_path / "wf")
    _, output = snakemake(work, "-n", "accuracy_cost")
    counts = job_counts(output)
    study = ac.AccuracyStudy(copy.deepcopy(CONFIG), workdir=ROOT)
    assert counts["accuracy_effect_run"] == len(study.effect_cases())
    assert counts["simulate"] == len(study.cases)
    for rule in (
        "accuracy_case_table",
        "accuracy_effect_table",
        "accuracy_summary",
        "accuracy_figures",
        "accuracy_cost",
    ):
        assert counts[rule] == 1


def test_keep_fastest_keeps_the_run_with_the_least_cpu_time(tmp_path):
    runs = []
    for k, cpu in enumerate([0.30, 0.12, 0.25]):
        ds = xr.Dataset(
            {"x": ("particle", np.arange(3.0) + k)},
            attrs={"cpu_seconds": cpu, "wall_seconds": 2 * cpu, "completed": 1},
        )
        ds.to_netcdf(tmp_path / f"{k}.nc", engine="netcdf4")
        runs.append(tmp_path / f"{k}.nc")
    out = accuracy_summary.keep_fastest(runs, tmp_path / "kept.nc")
    with xr.open_dataset(out, engine="netcdf4") as kept:
        kept.load()
    assert kept["x"].values.tolist() == [1.0, 2.0, 3.0]
    assert kept.attrs["cpu_seconds"] == 0.12 and kept.attrs["timing_repeats"] == 3
    assert "0.3, 0.12, 0.25" in kept.attrs["timing_note"]
    assert not any(run.exists() for run in runs)
