"""Where a command's text goes: standard output and error, or one log file per call.

A workflow job may run `sphshock.cli.main` inside Snakemake's own process, in a thread of
its own, several at once (rules with `run:`, the profile's `force-use-threads`). Its text
must then reach its own log file, not the terminal and not another job's log. The streams
are held in a context variable, which every thread has its own of: `to_file(path)` points
this thread's output at `path`, `out()` and `err()` give the streams to print to. The
call's command line is held the same way (`set_command`, `command`), for the `history` of
the files it writes. Nothing here imports the rest of the package.

Results (tables, plans, listings) are printed to `out()`. Messages go through the logger
"sphshock" (and its children, "sphshock.cli", ...): progress and "wrote ..." at INFO,
detail at DEBUG, warnings at WARNING, errors at ERROR. Its one handler (`install`, once
per process) looks up `err()` for every record, so a record reaches the stream of the
thread that logged it; the level shown is per call too (`at_level`, a context variable
the handler checks), so that `-q` in one thread does not silence another. The logger's
records do not propagate to the root logger (Snakemake's own handlers).
"""

from __future__ import annotations

import contextlib
import logging
import shlex
import sys
import threading
import warnings
from contextvars import ContextVar
from pathlib import Path

# (stdout, stderr) of this thread's command, or None for the process's own
_STREAMS: ContextVar[tuple | None] = ContextVar("sphshock_streams", default=None)
# the command line of this thread's call ("sphshock run ..."), for the files' history
_COMMAND: ContextVar[str | None] = ContextVar("sphshock_command", default=None)
# the least level of message this thread's call shows (-v: DEBUG, -q: WARNING)
_LEVEL: ContextVar[int] = ContextVar("sphshock_level", default=logging.INFO)
# the progress bar this thread's call shows on its terminal (`progress_bar`), or None
_BAR: ContextVar[object | None] = ContextVar("sphshock_bar", default=None)

LOGGER = "sphshock"
log = logging.getLogger(LOGGER)
_INSTALLING = threading.Lock()
# a message line starts with its level's word, except progress and results (INFO)
_PREFIX = {logging.DEBUG: "debug: ", logging.WARNING: "warning: ", logging.ERROR: "error: "}


def set_command(argv: list[str]):
    """Record this thread's command line (`sphshock` and its arguments); returns the token
    that `reset_command` takes to forget it when the call ends."""
    return _COMMAND.set(shlex.join(["sphshock", *argv]))


def reset_command(token) -> None:
    """This thread's command line back to what it was before `set_command` gave `token`
    (a library call after the command, in the same thread, is not taken for it)."""
    _COMMAND.reset(token)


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


class _Formatter(logging.Formatter):
    def format(self, record):
        prefix = _PREFIX.get(record.levelno, "error: " if record.levelno > logging.ERROR else "")
        return prefix + super().format(record)


class _ThreadStreamHandler(logging.Handler):
    """Writes each record to `err()` as the thread that logged it sees it, and only when
    the record's level reaches that thread's call's level (`at_level`)."""

    def __init__(self):
        super().__init__(logging.DEBUG)
        self.setFormatter(_Formatter())
        self.addFilter(lambda record: record.levelno >= _LEVEL.get())

    def emit(self, record):
        try:
            stream, bar = err(), _BAR.get()
            # over a progress bar: the bar is cleared, the line written, the bar drawn again
            with bar.external_write_mode(file=stream) if bar else contextlib.nullcontext():
                stream.write(self.format(record) + "\n")
                stream.flush()  # progress lines are read while a run goes on
        except RecursionError:
            raise
        except Exception:
            self.handleError(record)


def install() -> None:
    """Give the logger "sphshock" its handler, once per process (calling again adds none):
    every level passes the logger, the handler filters by the call's level; no records
    reach the root logger."""
    with _INSTALLING:
        if not any(isinstance(h, _ThreadStreamHandler) for h in log.handlers):
            log.addHandler(_ThreadStreamHandler())
        log.setLevel(logging.DEBUG)
        log.propagate = False
        log.disabled = False


@contextlib.contextmanager
def at_level(level: int):
    """Within the block, this thread's messages below `level` are not shown."""
    token = _LEVEL.set(level)
    try:
        yield
    finally:
        _LEVEL.reset(token)


def level() -> int:
    """The least level of message this thread's call shows."""
    return _LEVEL.get()


def say(line: str) -> None:
    """One message line at INFO (progress lines; not shown with -q)."""
    log.info("%s", line)


# a run's bar: the share of t_end reached, the simulated time, the wall time and the step
BAR_FORMAT = (
    "{desc}: {percentage:3.0f}%|{bar}| t = {n:.3g} / {total:.3g} [{elapsed} < {remaining}{postfix}]"
)
BAR_SECONDS = 0.1  # the bar is drawn again at most this often


@contextlib.contextmanager
def progress_bar(label: str):
    """A progress bar of a run's time loop on the terminal (tqdm, on `err()`), for the
    call's own messages. Yields the `on_step` callback of `sphshock.sph.solver.run`, or None
    where the messages do not go to a terminal (a pipe, a file, --log: the solver's plain
    lines then, every few seconds) or are not shown (-q, where the caller passes
    ``progress=False``). A message logged while the bar is shown gets a line of its own
    above it; the bar is cleared when the block ends."""
    stream = err()
    if level() > logging.INFO or not _is_terminal(stream):
        yield None
        return
    from tqdm import tqdm

    bar = None
    token = None

    def on_step(t, t_end, step, elapsed):
        nonlocal bar, token
        if bar is None:
            bar = tqdm(
                total=t_end,
                desc=label,
                file=stream,
                leave=False,
                bar_format=BAR_FORMAT,
                mininterval=BAR_SECONDS,
            )
            token = _BAR.set(bar)
        bar.set_postfix_str(f"step {step}", refresh=False)
        bar.update(t - bar.n)

    try:
        yield on_step
    finally:
        if bar is not None:
            _BAR.reset(token)
            bar.close()


def _is_terminal(stream) -> bool:
    try:
        return stream.isatty()
    except (AttributeError, ValueError):  # no such method, or a closed stream
        return False


def _show_warning(message, category, filename, lineno, file=None, line=None):
    if file is not None:  # a caller asked for this stream
        print(f"warning: {message}", file=file, flush=True)
    else:
        log.warning("%s", message)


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
    """Show warnings as one line each (`warning: ...`, at WARNING through the logger), on
    the stream of the thread that raised them."""
    warnings.showwarning = _show_warning
    # every case's log gets its own warnings, also when an earlier call in this process
    # gave the same one
    warnings.filterwarnings("always", module="sphshock")


install()
