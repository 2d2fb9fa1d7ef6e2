"""Progress of a run (issue 29): a bar on a terminal (`sphshock run`, `sphshock check`),
plain lines where messages do not go to a terminal (every solver.PROGRESS_SECONDS), nothing
with -q. Here the lines and the bar are drawn at every sample (solver.PROGRESS_SECONDS and
console.BAR_SECONDS 0), so that a short run shows them.

Standard error is replaced by a text stream that says it is a terminal (or not); the
command runs in this process.
"""

import io
import logging
import sys

import pytest

from sphshock import console
from sphshock.cli import main
from sphshock.sph import solver

SHORT = ["--set", "n_per_length=100", "--set", "t_end=0.02", "--set", "output_times=[0.01]"]
LINE = "sphshock: t = "  # the plain progress line


class Terminal(io.StringIO):
    def isatty(self):
        return True


@pytest.fixture
def stderr(monkeypatch):
    """Give `stderr(terminal)` standard error as a terminal or not; read it back with
    .getvalue()."""
    monkeypatch.setattr(solver, "PROGRESS_SECONDS", 0.0)
    monkeypatch.setattr(console, "BAR_SECONDS", 0.0)

    def replace(terminal: bool):
        stream = Terminal() if terminal else io.StringIO()
        monkeypatch.setattr(sys, "stderr", stream)
        return stream

    return replace


# Broken once: `progress_bar` yielded None on a terminal too (`not _is_terminal(stream)`
# read as `_is_terminal(stream)`). Printed: AssertionError: assert '%|' in 'sphshock: scene
# zisis2013, 100 particles ... sphshock: t = 0.005 / 0.02 (25%), step 50, ...
def test_a_run_on_a_terminal_shows_a_bar_not_lines(stderr, tmp_path):
    err = stderr(terminal=True)
    assert main(["run", "zisis2013", "--out", str(tmp_path / "r.nc"), *SHORT]) == 0
    text = err.getvalue()
    assert "zisis2013: " in text and "%|" in text and "t = 0.02 / 0.02" in text, text
    assert "\r" in text and LINE not in text
    assert "sphshock: wrote" in text  # the messages as before


# Broken once: cmd_check ran without `console.progress_bar` (as before issue 29). Printed:
# AssertionError: assert 'homogeneous (1/2): ' in 'sphshock: t = 0.0005 / ...
def test_check_shows_a_bar_per_scene(stderr, tmp_path):
    err = stderr(terminal=True)
    argv = ["check", "homogeneous", "zisis2013", "--out-dir", str(tmp_path), *SHORT]
    assert main(argv) == 0
    text = err.getvalue()
    assert "homogeneous (1/2): " in text and "zisis2013 (2/2): " in text and LINE not in text, text


# Broken once: `progress_bar` without its `_is_terminal` check (a bar everywhere). Printed:
# AssertionError: assert '\r' not in 'sphshock: scene zisis2013, ... \rzisis2013:   0%|
def test_without_a_terminal_a_run_prints_plain_lines(stderr, tmp_path):
    err = stderr(terminal=False)
    assert main(["run", "zisis2013", "--out", str(tmp_path / "r.nc"), *SHORT]) == 0
    text = err.getvalue()
    assert LINE in text and "\r" not in text and "%|" not in text, text
    # so does a --log file, also when standard error is a terminal
    err = stderr(terminal=True)
    log = tmp_path / "r.log"
    assert (
        main(["--log", str(log), "run", "zisis2013", "--out", str(tmp_path / "l.nc"), *SHORT]) == 0
    )
    assert LINE in log.read_text() and "\r" not in log.read_text() and err.getvalue() == ""


# Broken once: `progress_bar` without its level check. Printed: AssertionError: assert
# '' == '\rzisis2013:   0%|          | t = 0 / 0.02 ...
def test_quiet_shows_no_progress(stderr, tmp_path):
    for argv in (["-q", "run"], ["run", "--quiet"], ["-q", "check"]):
        err = stderr(terminal=True)
        out = ["--out-dir", str(tmp_path)] if "check" in argv else ["--out", str(tmp_path / "q.nc")]
        assert main([*argv, "zisis2013", *out, *SHORT]) == 0
        assert err.getvalue() == "", (argv, err.getvalue())


def test_a_message_during_a_bar_gets_a_line_of_its_own(stderr):
    """A warning logged while the bar is shown (numpy's, the solver's) is not appended to
    the bar's line: the bar is cleared, the line written, the bar drawn again."""
    err = stderr(terminal=True)
    with console.at_level(logging.INFO), console.progress_bar("zisis2013") as on_step:
        on_step(0.1, 0.35, 50, 0.5)
        console.log.warning("something to say")
        on_step(0.2, 0.35, 100, 1.0)
    text = err.getvalue()
    before, _, after = text.partition("warning: something to say\n")
    assert after and before.endswith("\r"), repr(text)  # the bar cleared, not appended to
    assert "t = 0.2 / 0.35" in after, repr(text)  # and drawn again below it
