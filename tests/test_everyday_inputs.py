"""Everyday inputs accepted, runaway requests refused (issue 28).

Numbers written as Python writes them (``4e-4``) are numbers in scene files, in ``--set``
and in configs; Ctrl-C ends a run in one line with exit 130 and nothing written; `sphshock
compare` says "differ" with its own exit status; a run whose arrays would not fit in memory,
or whose step count cannot finish, is refused in one line before any allocation.

`SPHSHOCK_PRINT_TABLE=1 python -m pytest tests/test_everyday_inputs.py -k table -s` prints
the rows of docs/testing.md's table (the exit status and the one line of each input).
"""

import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest
import yaml

from sphshock import yamlio

ROOT = Path(__file__).resolve().parents[1]
SHORT = ["--set", "n_per_length=100", "--set", "t_end=0.05", "--set", "output_times=[0.05]"]


def sphshock(*args, cwd: Path, timeout: float = 300, **popen):
    return subprocess.run(
        [sys.executable, "-m", "sphshock", *args],
        cwd=cwd,
        capture_output=True,
        text=True,
        timeout=timeout,
        **popen,
    )


def files(where: Path) -> set[str]:
    return {str(p.relative_to(where)) for p in where.rglob("*")}


def table_row(what: str, code: int, err: str) -> None:
    lines = err.strip().splitlines()
    if os.environ.get("SPHSHOCK_PRINT_TABLE"):
        print(f"\n| {what} | {code} | {lines[-1] if lines else ''} |")


# --- numbers ------------------------------------------------------------------------------

FLOAT_FORMS = ["4e-4", "5E-1", "1e-1", "+1E3", "-2.5e+2", "1_000.5", "1.", ".5", "inf", "nan"]


@pytest.mark.parametrize("text", FLOAT_FORMS)
def test_every_form_float_reads_is_a_number(text):
    value = yamlio.load(text)
    assert isinstance(value, float), value
    expected = float(text)
    assert value == expected or (value != value and expected != expected)


@pytest.mark.parametrize(
    "text, value",
    [
        ("400", 400),
        ("1.0e-4", 1.0e-4),
        ("on", True),
        ("2 km/s", "2 km/s"),
        ("'4e-4'", "4e-4"),
        ("1e", "1e"),
        ("e5", "e5"),
        ("info", "info"),
        ("[4e-4, 1, x]", [4e-4, 1, "x"]),
    ],
)
def test_what_safe_load_reads_is_read_as_before(text, value):
    assert yamlio.load(text) == value
    assert type(yamlio.load(text)) is type(value)


def test_no_yaml_read_of_the_package_bypasses_the_loader():
    """Every YAML read of the package goes through `yamlio.load` (a `yaml.safe_load` left
    somewhere would read 4e-4 as text again)."""
    offenders = [
        f"{p.relative_to(ROOT)}:{n}"
        for p in (ROOT / "sphshock").rglob("*.py")
        if p.name != "yamlio.py"
        for n, line in enumerate(p.read_text().splitlines(), 1)
        if "yaml.safe_load" in line or "yaml.load(" in line or "yaml.full_load" in line
    ]
    assert not offenders, offenders


def test_set_with_exponent_runs(tmp_path):
    proc = sphshock(
        "run", "zisis2013", "--out", "a.nc", "--quiet", *SHORT, "--set", "numerics.dt=4e-4",
        cwd=tmp_path,
    )  # fmt: skip
    table_row("`--set numerics.dt=4e-4`", proc.returncode, proc.stderr)
    assert proc.returncode == 0, proc.stderr
    import xarray as xr

    with xr.open_dataset(tmp_path / "a.nc") as ds:
        assert ds.attrs["status"] == "completed"
        assert yaml.safe_load(ds.attrs["scene"])["numerics"]["dt"] == pytest.approx(4e-4)


def test_scene_file_with_exponent_loads(tmp_path):
    from sphshock.scene import load_scene

    text = (ROOT / "sphshock" / "scene" / "builtin" / "zisis2013.yaml").read_text()
    assert "u: 1.0" in text
    (tmp_path / "s.yaml").write_text(text.replace("u: 1.0", "u: 1e-1"))
    scene = load_scene(tmp_path / "s.yaml")
    assert scene.layers[0].u == pytest.approx(0.1)
    proc = sphshock("run", "s.yaml", "--out", "a.nc", "--quiet", *SHORT, cwd=tmp_path)
    table_row("a scene file with `u: 1e-1`", proc.returncode, proc.stderr)
    assert proc.returncode == 0, proc.stderr


def test_units_still_read_where_the_scene_has_units():
    from sphshock.scene import load_scene

    scene = load_scene("plate-impact", ["layers.0.u=2e0 km/s"])
    fast = load_scene("plate-impact", ["layers.0.u=3 km/s"])
    assert fast.layers[0].u == pytest.approx(1.5 * scene.layers[0].u)
    assert load_scene("plate-impact", ["n_per_length=1e2"]).n_per_length == 100


def test_config_with_exponent_loads(tmp_path):
    from sphshock.studies.config import load_config, validated

    text = (ROOT / "config" / "config.yaml").read_text()
    assert "  cfl: 0.1 " in text
    (tmp_path / "c.yaml").write_text(text.replace("  cfl: 0.1 ", "  cfl: 5e-2 ", 1))
    assert load_config(tmp_path / "c.yaml")["time_step"]["cfl"] == 0.05
    proc = sphshock("cases", "c.yaml", cwd=tmp_path)
    table_row("a config with `cfl: 5e-2` (`sphshock cases`)", proc.returncode, proc.stderr)
    assert proc.returncode == 0, proc.stderr
    # as Snakemake reads it (YAML 1.1: the text "5e-2"), then the workflow validates it
    snakemake_read = yaml.safe_load((tmp_path / "c.yaml").read_text())
    assert snakemake_read["time_step"]["cfl"] == "5e-2"
    assert validated(snakemake_read)["time_step"]["cfl"] == 0.05


# --- Ctrl-C -------------------------------------------------------------------------------

HOOKS = Path(__file__).resolve().parent / "hooks"
# the benchmark at n = 4000 (cfl 0.1): stable, about 20 s, its first progress line at 5 s
CTRL_C_RUN = [
    "--set",
    "n_per_length=4000",
    "--set",
    "numerics.dt=null",
    "--set",
    "numerics.cfl=0.1",
]


@pytest.fixture
def ctrl_c_reaches_children():
    """A Ctrl-C at a terminal reaches the command. Where pytest itself started with SIGINT
    ignored (a background job of a non-interactive shell: `bash .ci/run &`), its children
    would inherit the ignore and run on; a handler here is reset to the default in them."""
    if signal.getsignal(signal.SIGINT) is signal.SIG_IGN:
        signal.signal(signal.SIGINT, signal.default_int_handler)
        yield
        signal.signal(signal.SIGINT, signal.SIG_IGN)
    else:
        yield


def interrupted(proc: subprocess.Popen) -> tuple[int, str]:
    proc.send_signal(signal.SIGINT)
    try:
        _, err = proc.communicate(timeout=60)
    finally:
        if proc.poll() is None:
            proc.kill()
    return proc.returncode, err


def test_ctrl_c_during_the_steps_is_one_line_and_exit_130(tmp_path, ctrl_c_reaches_children):
    """SIGINT (Ctrl-C) while the run steps: one line, exit 130, no output file."""
    proc = subprocess.Popen(
        [sys.executable, "-m", "sphshock", "run", "zisis2013", "--out", "a.nc", *CTRL_C_RUN],
        cwd=tmp_path, stderr=subprocess.PIPE, text=True,
    )  # fmt: skip
    seen = []
    for line in proc.stderr:  # the progress lines: the steps are under way
        seen.append(line)
        if " step " in line:
            break
    assert proc.poll() is None, seen
    code, err = interrupted(proc)
    table_row("Ctrl-C during a run", code, err)
    lines = err.strip().splitlines()
    assert code == 130, err
    assert len(lines) == 1 and "interrupted (Ctrl-C)" in lines[0], err
    assert "Traceback" not in err
    assert [p for p in files(tmp_path) if not p.endswith(".lock")] == []


def test_ctrl_c_during_the_write_leaves_nothing(tmp_path, ctrl_c_reaches_children):
    """SIGINT between the temporary file's write and its rename (the `pause` hook of
    tests/hooks): the temporary file is removed, no a.nc."""
    from helpers.workflow import wait_for_mark

    mark = tmp_path / "written"
    work = tmp_path / "work"
    work.mkdir()
    proc = subprocess.Popen(
        [sys.executable, "-m", "sphshock", "run", "zisis2013", "--out", "a.nc", "--quiet",
         *SHORT],
        cwd=work, stderr=subprocess.PIPE, text=True,
        env={**os.environ, "SPHSHOCK_TEST_WRITE_HOOK": "pause",
             "SPHSHOCK_TEST_WRITE_MARK": str(mark),
             "PYTHONPATH": os.pathsep.join([str(HOOKS), os.environ.get("PYTHONPATH", "")])},
    )  # fmt: skip
    wait_for_mark(mark, proc)
    code, err = interrupted(proc)
    assert code == 130 and len(err.strip().splitlines()) == 1, err
    assert files(work) == set(), files(work)


# --- compare ------------------------------------------------------------------------------


def test_compare_differ_has_its_own_exit_status(tmp_path):
    from sphshock.cli_parser import EXIT_BAD_INPUT, EXIT_DIFFER, EXIT_INTERNAL

    assert EXIT_DIFFER not in (0, EXIT_INTERNAL, EXIT_BAD_INPUT, 3)
    for name, alpha in (("a.nc", 0.4), ("b.nc", 0.4), ("c.nc", 0.3)):
        proc = sphshock(
            "run", "zisis2013", "--out", name, "--quiet", *SHORT,
            "--set", f"numerics.alpha_rho={alpha}", cwd=tmp_path,
        )  # fmt: skip
        assert proc.returncode == 0, proc.stderr
    same = sphshock("compare", "a.nc", "b.nc", cwd=tmp_path)
    assert same.returncode == 0, same.stdout + same.stderr
    differ = sphshock("compare", "a.nc", "c.nc", cwd=tmp_path)
    table_row("`sphshock compare` of two runs that differ", differ.returncode, differ.stdout)
    assert differ.returncode == EXIT_DIFFER, differ.stdout + differ.stderr
    assert "differences" in differ.stdout
    help_text = sphshock("--help", cwd=tmp_path).stdout
    assert f"{EXIT_DIFFER}    compare: the files differ" in help_text


# --- runaway requests -----------------------------------------------------------------------

RUNAWAY = [
    "run", "zisis2013", "--set", "n_per_length=2000000000", "--set", "numerics.dt=null",
    "--set", "numerics.cfl=0.1", "--out", "a.nc",
]  # fmt: skip
# runs the command as its only child and prints the child's peak resident memory (KiB)
PEAK_OF_CHILD = (
    "import resource, subprocess, sys\n"
    "proc = subprocess.run([sys.executable, '-m', 'sphshock', *sys.argv[1:]])\n"
    "sys.stderr.write(f'\\nPEAK {resource.getrusage(resource.RUSAGE_CHILDREN).ru_maxrss} '\n"
    "                 f'STATUS {proc.returncode}\\n')\n"
)


def peak_and_status(args, cwd) -> tuple[float, int, str]:
    """(peak resident MB of `sphshock ARGS` run alone, its exit status, its stderr)."""
    proc = subprocess.run(
        [sys.executable, "-c", PEAK_OF_CHILD, *args],
        cwd=cwd,
        capture_output=True,
        text=True,
        timeout=120,
    )
    err, _, tail = proc.stderr.rpartition("\nPEAK ")
    peak_kib, _, status = tail.strip().partition(" STATUS ")
    return int(peak_kib) / 1024, int(status), err


def test_a_runaway_run_is_refused_before_any_allocation(tmp_path):
    """The issue's request (2.2e9 particles: terabytes) is one line naming what it needs,
    what the machine has and the setting to lower, exit 2, nothing written; the command's
    peak memory stays below 500 MB (measured: ru_maxrss of its process alone)."""
    peak_mb, code, err = peak_and_status(RUNAWAY, tmp_path)
    table_row("runaway `n_per_length=2000000000`, `cfl=0.1`", code, err)
    lines = err.strip().splitlines()
    assert code == 2, err
    assert len(lines) == 1 and lines[0].startswith("error: "), err
    for words in ("needs", "TB", "the machine has", "n_per_length"):
        assert words in lines[0], lines[0]
    assert peak_mb < 500, peak_mb
    assert files(tmp_path) == set()


def test_a_step_count_that_cannot_finish_is_refused(tmp_path):
    code, err = _main(["run", "zisis2013", "--out", "a.nc", "--set", "numerics.dt=1e-9"], tmp_path)
    table_row("`numerics.dt=1e-9` (3.5e8 steps)", code, err)
    lines = err.strip().splitlines()
    assert code == 2 and len(lines) == 1, err
    assert "3.5e+08 steps" in lines[0] and "numerics.dt" in lines[0], lines[0]
    assert files(tmp_path) == set()


def _main(argv, where) -> tuple[int, str]:
    """`sphshock ARGV` in its own process in `where`: (exit status, stderr)."""
    proc = sphshock(*argv, cwd=where, timeout=60)  # a refusal takes seconds
    return proc.returncode, proc.stderr


def test_a_runaway_study_and_reference_are_refused(tmp_path):
    (tmp_path / "big.yaml").write_text(
        "grids:\n  - name: big\n    layout: [sandwich]\n    Ca_ratio: [0.25]\n"
        "    alpha_rho: [0.4]\n    n_per_length: [100, 2000000000]\n"
    )
    code, err = _main(["cases", str(ROOT / "config" / "config.yaml"), "big.yaml"], tmp_path)
    table_row("a study whose largest case is 2.2e9 particles", code, err)
    lines = err.strip().splitlines()
    assert code == 2 and len(lines) == 1, err
    assert "largest case" in lines[0] and "n_per_length 2000000000" in lines[0], lines[0]

    from sphshock.checks import RunTooLarge
    from sphshock.exact.godunov import reference_profiles

    start = time.process_time()
    for cells in (2_000_000_000, 20_000_000):  # memory; then time (3.5e14 face solutions)
        with pytest.raises(RunTooLarge, match="--reference-cells"):
            reference_profiles("zisis2013", [0.35], n_cells=cells)
    assert time.process_time() - start < 5  # refused, not run


def test_plan_prints_the_memory_beside_the_time(tmp_path):
    proc = sphshock("plan", "zisis2013", cwd=tmp_path)
    assert proc.returncode == 0, proc.stderr
    lines = proc.stdout.splitlines()
    cost = next(i for i, line in enumerate(lines) if line.startswith("estimated cost:"))
    assert lines[cost + 1].startswith("estimated memory: ") and "pairs" in lines[cost + 1]


SCENES_OF_EVERY_SCHEME = [
    ("zisis2013", []),
    ("zisis2013", ["numerics.scheme=riemann", "numerics.dt=null", "numerics.cfl=0.1"]),
    ("water-gas", []),
    ("bilayer", ["numerics.tension=total_lagrangian", "numerics.scheme=riemann",
                 "numerics.dt=null", "numerics.cfl=0.1"]),
]  # fmt: skip


@pytest.mark.parametrize("name, overrides", SCENES_OF_EVERY_SCHEME, ids=lambda v: str(v))
def test_the_estimate_holds_the_arrays_a_run_allocates(name, overrides):
    """The estimate counted from the named groups holds the bytes of the arrays the run
    allocated (`run_array_mb`, measured from its RunState): the arrays held at the end
    within 25 % above them (the bodies' fixed pairs are estimated), and the estimate with
    the copies made for the output above them."""
    from sphshock.scene import load_scene
    from sphshock.sph.memory import run_estimate
    from sphshock.sph.solver import run

    scene = load_scene(name, overrides + ["t_end=0.02", "output_times=[0.01]"])
    result = run(scene, progress=False)
    assert result.completed, result.failure
    estimate = run_estimate(scene)
    measured = result.run_array_bytes
    assert measured <= estimate.held_bytes <= 1.25 * measured, (
        measured,
        estimate.bytes_by_part,
    )
    assert estimate.bytes > estimate.held_bytes


# --- costs that are the run's own -----------------------------------------------------------

COST_RUN = ["n_per_length=3200", "t_end=0.2", "output_times=[0.2]"]


def test_cpu_seconds_are_the_runs_own_in_threads_of_one_process():
    """Two runs at once in threads of one process (as Snakemake's in-process jobs) each
    report about the CPU time of the same run made alone, and no more CPU than wall time:
    the thread's CPU time, not the process's. The process's counts both runs' work, 2x a
    solo run's whatever the load (measured 1.39 s against 0.69 s); the thread's reads 1.01x
    on an idle machine and up to 1.26x in CI beside another test worker (two runs and a
    worker on two cores share caches), so the bound sits between, at 1.6x."""
    import threading

    from sphshock.scene import load_scene
    from sphshock.sph.solver import run

    scene = load_scene("zisis2013", COST_RUN)
    run(scene, progress=False)  # compiled or loaded
    solo = run(scene, progress=False)
    # a thread's CPU time never exceeds its wall time (the process's did: 1.72 in the
    # median of the sweep); on an idle machine it is near 1, on a
    # loaded one lower, so only the upper side is asserted
    assert solo.cpu_seconds <= 1.05 * solo.wall_seconds, (solo.cpu_seconds, solo.wall_seconds)
    results = [None, None]

    def job(k):
        results[k] = run(scene, progress=False)

    threads = [threading.Thread(target=job, args=(k,)) for k in range(2)]
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    for r in results:
        assert r.cpu_seconds <= 1.05 * r.wall_seconds
        ratio = r.cpu_seconds / solo.cpu_seconds
        print(f"solo {solo.cpu_seconds:.3f} s, in a 2-job process {r.cpu_seconds:.3f} s")
        assert 0.6 < ratio < 1.6, (r.cpu_seconds, solo.cpu_seconds, r.wall_seconds)
        assert r.run_array_bytes == solo.run_array_bytes > 0


# --- reinstalls -----------------------------------------------------------------------------


def _digests(package_parent: Path) -> dict:
    """The rerun digests of the verbs, as the package copy under `package_parent` gives them
    (in a process of its own: `code_digest` is cached per process)."""
    code = (
        "import json; from sphshock.sources import code_digest; "
        "print(json.dumps({v: code_digest(v) for v in ('run', 'summarize', 'figure')}))"
    )
    proc = subprocess.run(
        [sys.executable, "-c", code],
        cwd=package_parent,  # python -c puts its directory first on sys.path
        env={**os.environ, "PYTHONPATH": str(package_parent)},
        capture_output=True,
        text=True,
        timeout=60,
    )
    assert proc.returncode == 0, proc.stderr
    import json

    return json.loads(proc.stdout)


def test_a_reinstall_that_changes_no_code_reruns_nothing(tmp_path):
    """A reinstall at a new commit rewrites sphshock/_version.py (setuptools-scm): the
    digests of the workflow's rules stay; a change to a module changes them."""
    import shutil

    copy = tmp_path / "sphshock"
    shutil.copytree(ROOT / "sphshock", copy, ignore=shutil.ignore_patterns("__pycache__"))
    (copy / "_version.py").write_text('__version__ = version = "0.2.1.dev5+g2efd7d4"\n')
    before = _digests(tmp_path)
    (copy / "_version.py").write_text('__version__ = version = "0.2.1.dev6+gabcdef0"\n')
    assert _digests(tmp_path) == before
    # and not blind: a change to a module changes the digests of the verbs that run it
    figure = copy / "figures" / "summary.py"
    figure.write_text(figure.read_text() + "\n# a change of code\n")
    after = _digests(tmp_path)
    assert after["figure"] != before["figure"] and after["run"] == before["run"]
    solver = copy / "sph" / "solver.py"
    solver.write_text(solver.read_text() + "\n# a change of code\n")
    assert _digests(tmp_path)["run"] != before["run"]
