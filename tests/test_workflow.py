"""The Snakemake workflow end to end, on a copy of it in a temporary directory.

- the DAG of the shipped config has the number of jobs its axes imply;
- a tiny real sweep (config/test.yaml) runs, its summary has the grid's dimensions
  and finite errors, an unstable run is recorded without stopping the sweep, the
  figures and the report are made;
- one case is rebuilt by its path; a change of one config value reruns only the
  cases it touches; an unchanged rerun does nothing; a comment added to a kernel module
  reruns the simulations, one added to a figure module only the figures, an edit of a
  scene file that no case uses nothing;
- an invalid config is refused naming the key;
- a killed simulation leaves no netCDF a rerun would trust.
"""

import os
import shutil
import signal
import subprocess
import time
from pathlib import Path

import numpy as np
import pytest
import xarray as xr
import yaml
from helpers.workflow import (
    ENV,
    ROOT,
    SNAKEMAKE,
    expected_cases,
    job_counts,
    snakemake,
    wait_for_mark,
    workflow_copy,
)

PACKAGE = ROOT / "sphshock"
# (--configfile takes several files: targets go before it, further files after it)
TEST_CONFIG = ["--configfile", "config/test.yaml"]

pytestmark = pytest.mark.slow  # each test runs Snakemake (the sweep fixture: ~35 s)


def package_copy(where: Path) -> Path:
    """A copy of the package (with its Numba cache, file times kept) to import instead of
    the installed one: put the returned directory first on PYTHONPATH (`env_with`)."""
    shutil.copytree(PACKAGE, where / "sphshock")
    return where


def env_with(python_path: Path | None) -> dict:
    if python_path is None:
        return ENV
    return {
        **ENV,
        "PYTHONPATH": os.pathsep.join([str(python_path), os.environ.get("PYTHONPATH", "")]),
    }


def merged_config(*files) -> dict:
    """The config Snakemake sees: config.yaml updated by each --configfile (lists replaced)."""

    def update(base, new):
        for key, value in new.items():
            if isinstance(value, dict) and isinstance(base.get(key), dict):
                update(base[key], value)
            else:
                base[key] = value
        return base

    config = yaml.safe_load((ROOT / "config" / "config.yaml").read_text())
    for f in files:
        update(config, yaml.safe_load(Path(f).read_text()))
    return config


def expected_jobs(config: dict) -> dict:
    """Jobs of a fresh `snakemake` from the config's axes."""
    cases = expected_cases(config)
    runs = set(cases)
    layouts = len({c[0] for c in cases})
    jobs = {
        "warm_numba_cache": 1,
        "case_table": 1,
        "summarize": 1,
        "all": 1,
        "case_table_layout": layouts,
        "summarize_layout": layouts,
        "figure_stability_map": 1,
        "figure_momentum_drift": 1,
        "figure_cost_vs_resolution": 1,
        "warm_exact_cache": 1,
        "figure_errors_vs_resolution": 1,
    }
    n = (config.get("figures") or {}).get("n_per_length", config["grids"][0]["n_per_length"][0])
    jobs["figure_errors_vs_alpha_rho"] = len({c[0] for c in cases if c[1] == n})
    spec = config.get("paper_profiles")
    if spec:
        jobs["figure_paper_profiles"] = len(spec["alpha_rho"])
        runs |= {
            (
                spec["layout"],
                spec["n_per_length"],
                float(spec["Ca_ratio"]),
                float(spec["impedance_ratio"]),
                float(a),
            )
            for a in spec["alpha_rho"]
        }
    jobs["simulate"] = len(runs)
    impact = config.get("impact")
    if impact:  # the plate-impact study (workflow/rules/impact.smk)
        jobs["impact_run"] = len(impact["flyer"]) * len(impact["velocity"]) * len(impact["stacks"])
        jobs.update(impact_case_table=1, impact_summary=1, impact_figure=1)
    jobs["total"] = sum(jobs.values())
    return jobs


# --- the DAG --------------------------------------------------------------------------------


def test_default_sweep_dag_has_the_jobs_its_axes_imply(tmp_path):
    work = workflow_copy(tmp_path / "wf")
    _, output = snakemake(work, "-n")
    assert job_counts(output) == expected_jobs(merged_config())


def test_larger_study_is_one_file_away(tmp_path):
    work = workflow_copy(tmp_path / "wf")
    _, output = snakemake(work, "-n", "--configfile", "config/full.yaml")
    counts = job_counts(output)
    expected = expected_jobs(merged_config(ROOT / "config" / "full.yaml"))
    assert counts == expected
    assert counts["simulate"] > 3 * expected_jobs(merged_config())["simulate"]


def test_lint_only_asks_for_software_environments():
    """scripts/lint_workflow.sh: `snakemake --lint` finds nothing but the deliberate lack of
    conda environments (the workflow runs in the pip environment)."""
    proc = subprocess.run(
        [str(ROOT / "scripts" / "lint_workflow.sh")],
        cwd=ROOT,
        env=ENV,
        capture_output=True,
        text=True,
        timeout=300,
    )
    assert proc.returncode == 0, (proc.stdout + proc.stderr)[-3000:]
    assert "no findings but the deliberate one" in proc.stdout


@pytest.mark.parametrize(
    "grid, words",
    [
        ({"alpha_rhoo": [0.4]}, ["Additional properties", "alpha_rhoo"]),
        ({"alpha_rho": [-0.4]}, ["alpha_rho", "minimum"]),
        ({"layout": ["sandwhich"]}, ["grids[0] (g).layout", "sandwhich"]),
    ],
)
def test_invalid_config_is_refused_naming_the_key(tmp_path, grid, words):
    work = workflow_copy(tmp_path / "wf")
    bad = {
        "name": "g",
        "layout": ["sandwich"],
        "Ca_ratio": [0.25],
        "alpha_rho": [0.4],
        "n_per_length": [100],
        **grid,
    }
    (work / "bad.yaml").write_text(yaml.safe_dump({"grids": [bad]}))
    code, output = snakemake(work, "-n", "--configfile", "bad.yaml", check=False)
    assert code != 0
    for word in words:
        assert word in output, output[-3000:]


# --- a tiny real sweep ------------------------------------------------------------------------


@pytest.fixture(scope="module")
def sweep(tmp_path_factory):
    """The tiny sweep, run with a copy of the package (so that tests may edit its files)."""
    base = tmp_path_factory.mktemp("sweep")
    work = workflow_copy(base / "wf")
    package_copy(base / "src")
    start = time.perf_counter()
    _, output = snakemake(work, "-j2", *TEST_CONFIG, timeout=600, env=env_with(base / "src"))
    print(f"tiny sweep: {time.perf_counter() - start:.1f} s")
    return work, output


def test_tiny_sweep_runs_every_job(sweep):
    work, output = sweep
    expected = expected_jobs(merged_config(ROOT / "config" / "test.yaml"))
    assert job_counts(output) == expected
    assert "steps (100%) done" in output


def test_summary_has_the_grid_dimensions_and_finite_errors(sweep):
    work, _ = sweep
    config = merged_config(ROOT / "config" / "test.yaml")
    cases = expected_cases(config)
    with xr.open_dataset(work / "results" / "summary.nc", engine="netcdf4") as raw:
        raw.load()
    # on disk the cases run, one each (sphshock.studies.summary_file); plain xarray gives
    # the dense grid, as the README shows
    assert raw.sizes["case"] == len(cases)
    ds = raw.set_index(case=raw.attrs["case_index"].split()).unstack("case")
    for axis, k in zip(
        ("layout", "n_per_length", "Ca_ratio", "impedance_ratio", "alpha_rho"), range(5)
    ):
        assert sorted(ds[axis].values.tolist()) == sorted({c[k] for c in cases}), axis
    assert int(ds.attrs["n_cases"]) == len(cases)
    # provenance of a file made inside Snakemake's process: this job's own command line
    assert (
        ds.attrs["history"]
        .split(": ", 1)[1]
        .startswith("sphshock --log logs/summarize/results/merge.log summarize --merge ")
    ), ds.attrs["history"]
    assert "numba " in ds.attrs["software_versions"] and ds.attrs["date_created"]
    assert np.isfinite(ds["job_wall_seconds"]).sum() == len(cases)
    assert np.isfinite(ds["particle_steps_per_second"]).sum() == len(cases)
    # the run made to fail is recorded as unstable; the sweep went on
    bad = ds.sel(
        layout="no_viscosity",
        n_per_length=100,
        Ca_ratio=0.25,
        impedance_ratio=1.0,
        scheme="paper",
        mass_flux_form="paper",
        alpha_rho=0.4,
    )
    assert int(bad["completed"]) == 0 and ds.attrs["n_unstable"] >= 1
    assert bad["outcome"].item() == "unstable"
    assert bad["failure_criterion"].item() and float(bad["failure_time"]) < 0.1
    assert (ds["completed"].sel(layout="sandwich", n_per_length=200) == 1).any()
    assert np.nanmax(ds["max_momentum_change"].values) < 1e-12
    assert {"time", "plateau"} <= set(ds.dims)
    assert sorted(ds["time"].values.tolist()) == [0.0, *config["output_times"]]
    completed = ds["completed"] == 1
    for name in ("rho_mean_rel_error", "p_mean_rel_error", "oscillation", "l1_rho"):
        worst = ds[name].max(dim=["time", "plateau"]).where(completed)
        values = worst.values[completed.values]
        assert values.size and np.isfinite(values).all(), name
    # the paper's first plateau at t = 0.1 is within a few per cent at n = 200
    first = ds["rho_mean_rel_error"].sel(
        layout="sandwich",
        n_per_length=200,
        Ca_ratio=0.25,
        impedance_ratio=1.0,
        mass_flux_form="paper",
        alpha_rho=0.4,
        time=0.1,
    )
    assert 0 < float(first.max()) < 0.05


def test_csv_and_figures_and_report(sweep):
    work, _ = sweep
    table = (work / "results" / "summary.csv").read_text().splitlines()
    assert table[0].startswith(
        "layout,n_per_length,Ca_ratio,impedance_ratio,scheme,mass_flux_form,alpha_rho"
    )
    assert len(table) > len(expected_cases(merged_config(ROOT / "config" / "test.yaml")))
    pngs = sorted((work / "results" / "figures").rglob("*.png"))
    assert len(pngs) == sum(
        v
        for k, v in expected_jobs(merged_config(ROOT / "config" / "test.yaml")).items()
        if k.startswith("figure_")
    )
    for png in pngs:
        assert png.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n" and png.stat().st_size > 20_000
    _, output = snakemake(
        work, "--report", "report.html", *TEST_CONFIG, env=env_with(work.parent / "src")
    )
    html = (work / "report.html").read_text()
    assert "momentum_drift.png" in html and "stability_map.png" in html


# --- reruns follow the code ---------------------------------------------------------------------


def job_reasons(output: str) -> dict:
    """{rule: the set of reasons Snakemake gives for its jobs} from a dry run's output."""
    reasons, rule = {}, None
    for line in output.splitlines():
        line = line.strip()
        if line.startswith(("rule ", "localrule ")) and line.endswith(":"):
            rule = line.split()[1].rstrip(":")
        elif line.startswith("reason:") and rule:
            reasons.setdefault(rule, set()).update(
                r.split(":")[0].strip() for r in line[len("reason:") :].split(";")
            )
    return reasons


def _dry_run_after_edit(
    sweep,
    relative: str,
    text: str = "\n# a comment\n",
    replace: tuple[str, str] | None = None,
    reasons: bool = False,
):
    """Jobs `snakemake -n` plans after appending `text` to a file of the sweep's package
    copy, or replacing one string in it (the file is restored afterwards)."""
    work, _ = sweep
    path = work.parent / "src" / "sphshock" / relative
    original = path.read_bytes()
    try:
        edited = original.decode()
        edited = edited.replace(*replace) if replace else edited + text
        assert edited != original.decode()
        path.write_text(edited)
        _, output = snakemake(work, "-n", *TEST_CONFIG, env=env_with(work.parent / "src"))
    finally:
        path.write_bytes(original)
    return (job_counts(output), job_reasons(output)) if reasons else job_counts(output)


def test_an_unchanged_rerun_does_nothing(sweep):
    work, _ = sweep
    _, output = snakemake(work, "-n", *TEST_CONFIG, env=env_with(work.parent / "src"))
    assert job_counts(output) == {}, output[-3000:]


def test_a_comment_in_a_kernel_module_reruns_the_simulations(sweep):
    counts = _dry_run_after_edit(sweep, "sph/kernels/paper.py")
    config = merged_config(ROOT / "config" / "test.yaml")
    assert counts["simulate"] == expected_jobs(config)["simulate"]
    assert counts["warm_numba_cache"] == 1


def test_a_comment_in_the_run_output_module_reruns_the_simulations_only_by_their_digest(sweep):
    """sph/output.py is run by `sphshock run` but not by the warm-up: the runs rerun because
    their own code digest changed (a kernel edit would also re-make the warm-up flag)."""
    counts, reasons = _dry_run_after_edit(sweep, "sph/output.py", reasons=True)
    config = merged_config(ROOT / "config" / "test.yaml")
    assert counts["simulate"] == expected_jobs(config)["simulate"]
    assert "warm_numba_cache" not in counts
    assert reasons["simulate"] == {"Params have changed since last execution"}, reasons


def test_a_comment_in_a_module_of_the_exact_solutions_reruns_the_summaries_not_the_runs(sweep):
    counts = _dry_run_after_edit(sweep, "exact/godunov.py")
    assert "simulate" not in counts and "warm_numba_cache" not in counts, counts
    layouts = len({c[0] for c in expected_cases(merged_config(ROOT / "config" / "test.yaml"))})
    assert counts["summarize_layout"] == layouts and counts["warm_exact_cache"] == 1


def test_a_comment_in_a_figure_module_reruns_only_the_figures(sweep):
    counts = _dry_run_after_edit(sweep, "figures/summary.py")
    figures = {
        k: v
        for k, v in expected_jobs(merged_config(ROOT / "config" / "test.yaml")).items()
        if k.startswith("figure_")
    }
    assert {k: v for k, v in counts.items() if k not in ("all", "total")} == figures


def test_an_edit_of_a_scene_file_no_case_uses_reruns_nothing(sweep):
    assert _dry_run_after_edit(sweep, "scene/builtin/gap.yaml") == {}
    # a used scene: a comment changes nothing either, a value reruns its cases
    assert _dry_run_after_edit(sweep, "scene/builtin/zisis2013.yaml") == {}
    counts = _dry_run_after_edit(
        sweep, "scene/builtin/zisis2013.yaml", replace=("alpha_u: 1.0", "alpha_u: 1.1")
    )
    assert counts["simulate"] == len(expected_cases(merged_config(ROOT / "config" / "test.yaml")))


def test_one_case_is_rebuilt_by_its_path(sweep):
    work, _ = sweep
    target = (
        "results/runs/layout~stack/n_per_length~100/Ca_ratio~4.0/impedance_ratio~1.0/"
        "scheme~paper/mass_flux_form~paper/alpha_rho~0.4.nc"
    )
    (work / target).unlink()
    _, output = snakemake(work, target, "-j1", *TEST_CONFIG, env=env_with(work.parent / "src"))
    assert job_counts(output) == {"simulate": 1, "total": 1}
    with xr.open_dataset(work / target, engine="netcdf4") as ds:
        assert ds.attrs["status"] == "completed" and ds.sizes["time"] == 3


def test_changing_one_value_reruns_only_the_cases_it_touches(sweep):
    work, _ = sweep
    config = merged_config(ROOT / "config" / "test.yaml")
    # a new alpha_rho value: only the new cases run
    grids = yaml.safe_load((ROOT / "config" / "test.yaml").read_text())["grids"]
    grids[0]["alpha_rho"] = grids[0]["alpha_rho"] + [0.2]
    (work / "more.yaml").write_text(yaml.safe_dump({"grids": grids}))
    _, output = snakemake(work, "-n", *TEST_CONFIG, "more.yaml", env=env_with(work.parent / "src"))
    new = len(grids[0]["layout"]) * len(grids[0]["Ca_ratio"]) * len(grids[0]["n_per_length"])
    assert job_counts(output)["simulate"] == new
    # a changed layout: only its cases run (Snakemake sees the changed scene overrides)
    (work / "stack.yaml").write_text(
        yaml.safe_dump({"layouts": {"stack": {"stack": {"layers": 3}}}})
    )
    _, output = snakemake(work, "-n", *TEST_CONFIG, "stack.yaml", env=env_with(work.parent / "src"))
    stack_cases = [c for c in expected_cases(config) if c[0] == "stack"]
    counts = job_counts(output)
    assert counts["simulate"] == len(stack_cases)
    assert counts["summarize_layout"] == counts["case_table_layout"] == 1


def test_a_killed_run_leaves_no_file_a_rerun_would_trust(sweep, tmp_path):
    """A case killed (SIGKILL) while it writes its file: the test hook (tests/hooks) stops
    `sphshock run` right after the temporary file is written, before the rename. The run
    is a thread of Snakemake's own process (the profile's force-use-threads), so the kill
    takes Snakemake with it, as a killed sweep would. No .nc is left at the case's path,
    what is left cannot be taken for it, and a rerun (after `--unlock`, which a SIGKILL of
    Snakemake always asks for) makes the case again and completes it."""
    work, _ = sweep
    target = (
        "results/runs/layout~stack/n_per_length~100/Ca_ratio~0.25/impedance_ratio~1.0/"
        "scheme~paper/mass_flux_form~paper/alpha_rho~0.0.nc"
    )
    (work / target).unlink()
    mark = tmp_path / "written"
    env = env_with(work.parent / "src")
    hooked = {
        **env,
        "PYTHONPATH": os.pathsep.join([env["PYTHONPATH"], str(Path(__file__).parent / "hooks")]),
        "SPHSHOCK_TEST_WRITE_HOOK": "pause",
        "SPHSHOCK_TEST_WRITE_MARK": str(mark),
    }
    proc = subprocess.Popen(
        SNAKEMAKE + [target, "-j1", *TEST_CONFIG],
        cwd=work,
        env=hooked,
        stdout=subprocess.PIPE,
        stderr=subprocess.STDOUT,
        text=True,
    )
    try:
        wait_for_mark(mark, proc)
        os.kill(proc.pid, signal.SIGKILL)
        output, _ = proc.communicate(timeout=60)
    finally:
        if proc.poll() is None:
            proc.kill()
            proc.wait()
    assert proc.returncode == -signal.SIGKILL, output[-3000:]
    assert not (work / target).exists()
    left = sorted(p.name for p in (work / target).parent.iterdir() if "alpha_rho~0.0" in p.name)
    # only the hidden temporary file, and the writer's lock (SIGKILL cannot clean up)
    assert left == [".alpha_rho~0.0.nc.lock", Path(mark.read_text()).name], left
    assert left[1].startswith(".alpha_rho~0.0.nc.tmp-")
    # a rerun schedules the case again (nothing mistaken for a result) and completes it
    snakemake(work, "--unlock", *TEST_CONFIG, env=env)
    _, output = snakemake(work, target, "-n", *TEST_CONFIG, env=env)
    assert job_counts(output) == {"simulate": 1, "total": 1}
    assert "Missing output files" in output
    snakemake(work, target, "-j1", *TEST_CONFIG, env=env)
    with xr.open_dataset(work / target, engine="netcdf4") as ds:
        assert ds.attrs["status"] == "completed"
