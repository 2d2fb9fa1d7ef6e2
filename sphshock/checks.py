"""Checks of a command's files before any work: an output that can be written with the
right suffix, a run file that can be read, one writer per output at a time.

Each failed check is an `InputError` whose message names the file and the fix; the
command line prints it as one line and exits with status 2.
"""

from __future__ import annotations

import contextlib
import fcntl
import math
import os
import tempfile
from pathlib import Path


class InputError(ValueError):
    """A file or value given to a command that it cannot use, with the fix."""


class RunTooLarge(InputError):
    """A run, a reference or a study whose arrays would not fit in the memory the machine
    has, or whose steps could not finish: refused before anything is allocated."""


def format_bytes(n: float) -> str:
    for unit in ("B", "kB", "MB", "GB", "TB"):
        if abs(n) < 1000 or unit == "TB":
            return f"{n:.3g} {unit}" if unit != "B" else f"{int(n)} B"
        n /= 1000
    raise AssertionError  # not reached


def available_memory() -> tuple[int, str]:
    """(bytes, where from): the memory a run can take now. Linux's MemAvailable (of
    /proc/meminfo), else the physical memory (os.sysconf); under a cgroup limit (a SLURM
    job, a container) the limit less what the group uses, if smaller."""
    found, where = None, ""
    try:
        for line in Path("/proc/meminfo").read_text().splitlines():
            if line.startswith("MemAvailable:"):
                found, where = int(line.split()[1]) * 1024, "MemAvailable of /proc/meminfo"
    except (OSError, ValueError, IndexError):
        pass
    if found is None:
        try:
            found = os.sysconf("SC_PHYS_PAGES") * os.sysconf("SC_PAGE_SIZE")
            where = "physical memory"
        except (OSError, ValueError):
            return 1 << 62, "unknown"
    cgroup = Path("/sys/fs/cgroup")
    try:
        limit = (cgroup / "memory.max").read_text().strip()
        if limit != "max":
            free = int(limit) - int((cgroup / "memory.current").read_text())
            if free < found:
                found, where = free, "the cgroup's memory.max less memory.current"
    except (OSError, ValueError):
        pass
    return found, where


def check_memory(need: int, what: str, lower: str) -> None:
    """`RunTooLarge` (one line: `what` needs so much, the machine has so much, `lower`) if
    `need` bytes exceed the memory available (`available_memory`)."""
    have, where = available_memory()
    if need > have:
        raise RunTooLarge(
            f"{what} needs {format_bytes(need)} of arrays, the machine has "
            f"{format_bytes(have)} ({where}); {lower}"
        )


def check_output(path: Path, suffixes: tuple[str, ...], option: str = "--out") -> Path:
    """`path` ends in one of `suffixes`, is not a directory, and its directory exists or
    can be made in a writable place."""
    path = Path(path)
    if path.suffix not in suffixes:
        raise InputError(
            f"{option} {path}: the output is written as {' or '.join(suffixes)}; "
            f"give a path ending in {' or '.join(suffixes)}"
        )
    if path.is_dir():
        raise InputError(f"{option} {path}: is a directory; give a file path")
    existing = path.parent
    while not existing.exists() and existing != existing.parent:
        existing = existing.parent
    if not existing.is_dir():
        raise InputError(f"{option} {path}: {existing} is a file, not a directory")
    try:  # a real probe: permissions, read-only file systems and root alike
        with tempfile.TemporaryFile(dir=existing):
            pass
    except OSError as err:
        raise InputError(
            f"{option} {path}: cannot write in {existing} ({err.strerror}); choose another place"
        ) from None
    return path


def check_time(t: float, option: str = "--time") -> float:
    if not (math.isfinite(t) and t >= 0):
        raise InputError(f"{option} {t}: give a finite time >= 0")
    return t


def check_inputs(*paths: Path, what: str = "an input file") -> None:
    """Each path is an existing file."""
    for path in paths:
        if not Path(path).is_file():
            raise InputError(f"{path}: no such file; give {what}")


def read_dataset(path: Path, what: str = "a netCDF file of sphshock"):
    """A netCDF file read whole (see `io.read_netcdf`), or one line saying why not."""
    from .io import read_netcdf

    check_inputs(path, what=what)
    try:
        return read_netcdf(path)
    except (OSError, ValueError, RuntimeError) as err:
        raise InputError(
            f"{path}: not a readable netCDF file ({type(err).__name__}); give {what}"
        ) from None


def read_run(path: Path):
    """A run file written by `sphshock run`, read whole, as the run's Dataset
    (`io.run_memory_form`: the output times it reached; ``particle``, ``step``,
    ``time_step`` indexed)."""
    from .io import run_memory_form

    ds = read_dataset(path, what="a run's netCDF file (sphshock run --out)")
    missing = [n for n in ("x", "rho", "u", "p", "h", "mass") if n not in ds.variables]
    if "scene" not in ds.attrs or missing:
        raise InputError(
            f"{path}: a netCDF file but not a sphshock run (no scene attribute or no "
            f"{', '.join(missing) or 'particle variables'}); give a file of sphshock run"
        )
    ds = run_memory_form(ds)
    if ds.sizes.get("time", 0) == 0:
        raise InputError(f"{path}: the run wrote no output time (it failed at once); run it again")
    return ds


@contextlib.contextmanager
def sole_writer(path: Path):
    """Hold an exclusive lock beside `path` (``.NAME.lock``) while the command makes it; a
    second command writing the same path at the same time is refused, not silently
    overwritten by whichever finishes last."""
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    lock_path = path.with_name(f".{path.name}.lock")
    with open(lock_path, "w") as lock:
        try:
            fcntl.flock(lock, fcntl.LOCK_EX | fcntl.LOCK_NB)
        except BlockingIOError:
            raise InputError(
                f"--out {path}: another sphshock command is writing it now ({lock_path} is "
                "locked); wait for it, or give another path"
            ) from None
        try:
            yield path
        finally:
            # removed again, so that outputs do not gather lock files; a third command that
            # opened the lock file just before this unlink could still overlap a fourth:
            # a narrow window, in which the outcome is what it would be without the lock
            lock_path.unlink(missing_ok=True)
            fcntl.flock(lock, fcntl.LOCK_UN)
