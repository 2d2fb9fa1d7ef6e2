"""Bad input: one line naming the field or file and the fix, exit status 2, before any
work, and nothing written; tracebacks only behind --debug. And the writes themselves:
SIGTERM or SIGKILL during a write leaves no output a rerun would trust, and two commands
writing one output at once are refused, not raced.

Each bad input runs the command's `main` in a fresh directory (in this process: 31
interpreter starts would cost half a minute; `test_python_dash_m_and_scenes_listing` and
the tests of the writes below run the real command).
`SPHSHOCK_PRINT_TABLE=1 python -m pytest tests/test_bad_input.py -k one_line` prints the
table of inputs, messages and exit codes.
"""

import os
import signal
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest
import xarray as xr
from helpers.workflow import wait_for_mark

ROOT = Path(__file__).resolve().parents[1]
HOOKS = Path(__file__).resolve().parent / "hooks"
SHORT = ["--set", "n_per_length=100", "--set", "t_end=0.05", "--set", "output_times=[0.05]"]
CAVITATING = ["--set", "layers.0.u=-30", "--set", "numerics.dt=null", "--set", "numerics.cfl=0.1"]


def sphshock(*args, cwd: Path, env: dict | None = None, timeout: float = 300):
    return subprocess.run(
        [sys.executable, "-m", "sphshock", *args],
        cwd=cwd,
        env={**os.environ, **(env or {})},
        capture_output=True,
        text=True,
        timeout=timeout,
    )


def main_in(where: Path, argv: list[str], monkeypatch, capsys) -> tuple[int, str]:
    """`sphshock argv` run in-process in directory `where`: (exit status, stderr)."""
    from sphshock.cli import main

    monkeypatch.chdir(where)
    capsys.readouterr()
    try:
        code = main(argv)
    except SystemExit as exit:  # usage errors exit from argparse
        code = exit.code
    return code, capsys.readouterr().err


def files(where: Path) -> set[str]:
    return {str(p.relative_to(where)) for p in where.rglob("*")}


@pytest.fixture(scope="module")
def inputs(tmp_path_factory):
    """Bad files to give the commands, and one good run."""
    where = tmp_path_factory.mktemp("inputs")
    (where / "adir").mkdir()
    (where / "binary.yaml").write_bytes(b"\xff\xfe\x00 not text")
    (where / "text.nc").write_text("not a netCDF file\n")
    (where / "afile").write_text("")
    run = where / "good.nc"
    proc = sphshock("run", "zisis2013", "--out", str(run), "--quiet", *SHORT, cwd=where)
    assert proc.returncode == 0, proc.stderr
    (where / "truncated.nc").write_bytes(run.read_bytes()[:2000])
    xr.Dataset({"a": ("x", np.arange(3.0))}).to_netcdf(where / "foreign.nc")
    return where


# (what is wrong, arguments ({in}: the inputs' directory), words the one line must hold)
BAD_INPUTS = [
    ("scene is a directory", ["run", "{in}/adir", "--out", "a.nc"], ["adir", "directory"]),
    ("scene not UTF-8", ["run", "{in}/binary.yaml", "--out", "a.nc"], ["binary.yaml", "UTF-8"]),
    ("scene unknown", ["run", "nonesuch", "--out", "a.nc"], ["nonesuch", "built-in scenes"]),
    ("t_end infinite", ["run", "zisis2013", "--out", "a.nc", "--set", "t_end=.inf"], ["t_end"]),
    (
        "layer edge infinite",
        ["run", "zisis2013", "--out", "a.nc", "--set", "layers.3.x=[0.9, .inf]"],
        ["layers.3.x", "finite"],
    ),
    ("u = .nan", ["run", "zisis2013", "--out", "a.nc", "--set", "layers.0.u=.nan"], ["layers.0.u"]),
    ("dt above CFL", ["run", "zisis2013", "--out", "a.nc", "--set", "numerics.dt=0.5"], ["dt"]),
    (
        "unknown scene key",
        ["run", "zisis2013", "--out", "a.nc", "--set", "numerix.dt=1"],
        ["numerix"],
    ),
    ("run --out not .nc", ["run", "zisis2013", "--out", "a.txt"], ["a.txt", ".nc"]),
    ("run --out under a file", ["run", "zisis2013", "--out", "{in}/afile/a.nc"], ["afile"]),
    ("run --out unwritable", ["run", "zisis2013", "--out", "/proc/sphshock/a.nc"], ["/proc"]),
    ("run --out a directory", ["run", "zisis2013", "--out", "{in}/adir"], ["adir"]),
    ("exact --time negative", ["exact", "zisis2013", "--time", "-1"], ["--time", "finite"]),
    ("exact --time NaN", ["exact", "zisis2013", "--time", "nan"], ["--time"]),
    ("exact --time infinite", ["exact", "zisis2013", "--time", "inf"], ["--time"]),
    ("exact --time not a number", ["exact", "zisis2013", "--time", "soon"], ["--time"]),
    ("exact --out e.txt", ["exact", "zisis2013", "--time", "0.1", "--out", "e.txt"], [".nc"]),
    (
        "exact of a cavitating scene",
        ["exact", "bilayer", "--time", "0.1", *CAVITATING],
        ["cavitation"],
    ),
    ("plan of a cavitating scene", ["plan", "bilayer", *CAVITATING], ["cavitation"]),
    ("errors: missing file", ["errors", "{in}/missing.nc"], ["missing.nc", "no such file"]),
    ("errors: not netCDF", ["errors", "{in}/text.nc"], ["text.nc", "netCDF"]),
    ("errors: truncated netCDF", ["errors", "{in}/truncated.nc"], ["truncated.nc"]),
    ("errors: foreign netCDF", ["errors", "{in}/foreign.nc"], ["foreign.nc", "not a sphshock run"]),
    ("errors --out x.txt", ["errors", "{in}/good.nc", "--out", "x.txt"], [".nc or .csv"]),
    ("cases: missing config", ["cases", "{in}/missing.yaml"], ["missing.yaml"]),
    ("cases: config typo", ["cases", "{in}/typo.yaml"], ["alpha_rhoo", "allowed"]),
    ("summarize: missing table", ["summarize", "{in}/none.tsv", "--out", "s.nc"], ["none.tsv"]),
    ("compare: missing file", ["compare", "{in}/missing.nc", "{in}/good.nc"], ["missing.nc"]),
    ("unknown verb", ["frobnicate"], ["frobnicate"]),
    ("missing option", ["run", "zisis2013"], ["--out"]),
    (
        "figure without its option",
        ["figure", "stability-map", "{in}/good.nc", "--out", "f.png"],
        ["--n-per-length"],
    ),
]


@pytest.mark.parametrize("what, argv, words", BAD_INPUTS, ids=[c[0] for c in BAD_INPUTS])
def test_bad_input_is_one_line_exit_2_and_nothing_written(
    inputs, tmp_path, monkeypatch, capsys, what, argv, words
):
    (inputs / "typo.yaml").write_text(
        (ROOT / "config" / "config.yaml").read_text().replace("alpha_rho:", "alpha_rhoo:", 1)
    )
    before = files(inputs)
    code, err = main_in(
        tmp_path, [a.replace("{in}", str(inputs)) for a in argv], monkeypatch, capsys
    )
    lines = err.strip().splitlines()
    with capsys.disabled():
        if os.environ.get("SPHSHOCK_PRINT_TABLE"):
            print(f"\n| {what} | {code} | {lines[0] if lines else ''} |")
    assert code == 2, err
    assert len(lines) == 1 and lines[0].startswith("error: "), err
    assert "Traceback" not in err
    for word in words:
        assert word in lines[0], (word, lines[0])
    assert files(tmp_path) == set(), files(tmp_path)  # nothing written where it ran
    assert files(inputs) == before  # nor beside the inputs


def test_debug_shows_the_traceback(inputs, tmp_path):
    proc = sphshock("--debug", "errors", str(inputs / "text.nc"), cwd=tmp_path)
    assert proc.returncode != 0 and "Traceback" in proc.stderr


def test_an_internal_error_is_one_line_too(tmp_path):
    """Not bad input but a failure inside: one line, exit 1, the traceback behind --debug."""
    hook = tmp_path / "hook"
    hook.mkdir()
    (hook / "sitecustomize.py").write_text(
        "import sphshock.sph.solver as s\n"
        "def broken(*a, **k):\n    raise ZeroDivisionError('broken on purpose')\n"
        "s.run = broken\n"
    )
    out = tmp_path / "out"
    out.mkdir()
    proc = sphshock(
        "run",
        "zisis2013",
        "--out",
        "a.nc",
        "--quiet",
        *SHORT,
        cwd=out,
        env={"PYTHONPATH": str(hook)},
    )
    lines = proc.stderr.strip().splitlines()
    assert proc.returncode == 1 and len(lines) == 1 and "broken on purpose" in lines[0], lines
    assert "--debug" in lines[0]
    assert files(out) == set()


# --- the writes ------------------------------------------------------------------------------


def hooked(mode: str, mark: Path | None = None) -> dict:
    """The environment that loads tests/hooks/sitecustomize.py in `mode` (term or pause)."""
    env = {"SPHSHOCK_TEST_WRITE_HOOK": mode, "PYTHONPATH": str(HOOKS)}
    if mark:
        env["SPHSHOCK_TEST_WRITE_MARK"] = str(mark)
    return env


def paused_run(cwd: Path, mark: Path) -> subprocess.Popen:
    """`sphshock run` started with the `pause` hook, returned once it has written its
    temporary file (the hook has touched `mark`) and sleeps before the rename."""
    proc = subprocess.Popen(
        [sys.executable, "-m", "sphshock", "run", "zisis2013", "--out", "a.nc", "--quiet", *SHORT],
        cwd=cwd,
        env={**os.environ, **hooked("pause", mark)},
    )
    try:
        wait_for_mark(mark, proc)
    except BaseException:
        proc.kill()
        proc.wait()
        raise
    return proc


def test_sigterm_during_the_write_removes_the_temporary_file(tmp_path):
    """The hook sends SIGTERM right after the temporary file is written, before the rename:
    the command ends with 128 + 15 and leaves nothing (a writer straight onto --out, or one
    without the SIGTERM handler, would leave a file)."""
    proc = sphshock(
        "run", "zisis2013", "--out", "a.nc", "--quiet", *SHORT, cwd=tmp_path, env=hooked("term")
    )
    assert proc.returncode == 128 + signal.SIGTERM, proc.stderr
    assert files(tmp_path) == set()


def test_sigkill_during_the_write_leaves_only_a_marked_temporary_file(tmp_path):
    """SIGKILL cannot be cleaned up after: what stays is the hidden temporary file, named so
    that nothing takes it for a result (`.a.nc.tmp-*`, ignored by git), and no a.nc."""
    mark = tmp_path / "written"
    work = tmp_path / "work"
    work.mkdir()
    proc = paused_run(work, mark)
    try:
        proc.send_signal(signal.SIGKILL)
        proc.wait(timeout=30)
    finally:
        if proc.poll() is None:
            proc.kill()
    left = files(work)
    assert "a.nc" not in left
    assert [p for p in left if not p.endswith(".lock")] == [Path(mark.read_text()).name]
    assert Path(mark.read_text()).name.startswith(".a.nc.tmp-")
    # a rerun makes the file
    rerun = sphshock("run", "zisis2013", "--out", "a.nc", "--quiet", *SHORT, cwd=work)
    assert rerun.returncode == 0, rerun.stderr
    with xr.open_dataset(work / "a.nc") as ds:
        assert ds.attrs["status"] == "completed"


def test_two_commands_writing_one_output_at_once_are_refused(tmp_path):
    mark = tmp_path / "written"
    first = paused_run(tmp_path, mark)
    try:
        second = sphshock("run", "zisis2013", "--out", "a.nc", "--quiet", *SHORT, cwd=tmp_path)
        lines = second.stderr.strip().splitlines()
        assert second.returncode == 2 and len(lines) == 1, second.stderr
        assert "another sphshock command is writing it" in lines[0]
    finally:
        first.kill()
        first.wait()
