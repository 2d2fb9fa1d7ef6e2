"""Where a command's text goes: standard output and error, or one log file per call.

A workflow job may run `sphshock.cli.main` inside Snakemake's own process, in a thread of
its own, several at once (rules with `run:`, the profile's `force-use-threads`). Its text
must then reach its own log file, not the terminal and not another job's log. The streams
are held in a context variable, which every thread has its own of: `to_file(path)` points
this thread's output at `path`, `out()` and `err()` give the streams to print to. The
call's command line is held the same way (`set_command`, `command`), for the `history` of
the files it writes. Nothing here imports the rest of the package.
"""

from __future__ import annotations

import contextlib
import shlex
import sys
import warnings
from contextvars import ContextVar
from pathlib import Path

# (stdout, stderr) of this thread's command, or None for the process's own
_STREAMS: ContextVar[tuple | None] = ContextVar("sphshock_streams", default=None)
# the command line of this thread's call ("sphshock run ..."), for the files' history
_COMMAND: ContextVar[str | None] = ContextVar("sphshock_command", default=None)


def set_command(argv: list[str]) -> None:
    """Record this thread's command line (`sphshock` and its arguments)."""
    _COMMAND.set(shlex.join(["sphshock", *argv]))


def command(default: str = "sphshock") -> str:
    """This thread's command line, as `set_command` recorded it."""
    return _COMMAND.get() or default


def out():
    """The stream a command's results go to (standard output, or the log file)."""
    streams = _STREAMS.get()
    return streams[0] if streams else sys.stdout


def err():
    """The stream a command's messages go to (standard error, or the log file)."""
    streams = _STREAMS.get()
    return streams[1] if streams else sys.stderr


def say(line: str) -> None:
    """One message line, flushed (progress lines are read while a run goes on)."""
    print(line, file=err(), flush=True)


def _show_warning(message, category, filename, lineno, file=None, line=None):
    print(f"warning: {message}", file=file or err(), flush=True)


@contextlib.contextmanager
def to_file(path: str | Path | None):
    """Within the block, this thread's results and messages go to `path` (appended, its
    directory made); with None, to standard output and error as before."""
    if path is None:
        yield
        return
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    with open(path, "a") as stream:
        token = _STREAMS.set((stream, stream))
        try:
            yield
        finally:
            _STREAMS.reset(token)


def route_warnings() -> None:
    """Show warnings as one line each, on the stream of the thread that raised them."""
    warnings.showwarning = _show_warning
    # every case's log gets its own warnings, also when an earlier call in this process
    # gave the same one
    warnings.filterwarnings("always", module="sphshock")
