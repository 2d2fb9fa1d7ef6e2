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
    # as Snakemake reads it (YAML 1.1: the text "5e-2"), then the workflow validates it
    snakemake_read = yaml.safe_load((tmp_path / "c.yaml").read_text())
    assert snakemake_read["time_step"]["cfl"] == "5e-2"
    assert validated(snakemake_read)["time_step"]["cfl"] == 0.05


# --- Ctrl-C -------------------------------------------------------------------------------

HOOKS = Path(__file__).resolve().parent / "hooks"


def interrupted(proc: subprocess.Popen) -> tuple[int, str]:
    proc.send_signal(signal.SIGINT)
    try:
        _, err = proc.communicate(timeout=60)
    finally:
        if proc.poll() is None:
            proc.kill()
    return proc.returncode, err


def test_ctrl_c_during_the_steps_is_one_line_and_exit_130(tmp_path):
    """SIGINT (Ctrl-C) while the run steps: one line, exit 130, no output file."""
    proc = subprocess.Popen(
        [sys.executable, "-m", "sphshock", "run", "zisis2013", "--out", "a.nc",
         "--set", "n_per_length=2000", "--set", "t_end=20", "--set", "numerics.dt=2e-5",
         "--set", "output_times=[20]"],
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


def test_ctrl_c_during_the_write_leaves_nothing(tmp_path):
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
