"""Checks of a command's files before any work: an output that can be written with the
right suffix, a run file that can be read, one writer per output at a time.

Each failed check is an `InputError` whose message names the file and the fix; the
command line prints it as one line and exits with status 2.
"""

from __future__ import annotations

import contextlib
import fcntl
import math
import tempfile
from pathlib import Path


class InputError(ValueError):
    """A file or value given to a command that it cannot use, with the fix."""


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
    """A run file written by `sphshock run`, read whole."""
    ds = read_dataset(path, what="a run's netCDF file (sphshock run --out)")
    missing = [n for n in ("x", "rho", "u", "p", "h", "mass") if n not in ds.variables]
    if "scene" not in ds.attrs or missing:
        raise InputError(
            f"{path}: a netCDF file but not a sphshock run (no scene attribute or no "
            f"{', '.join(missing) or 'particle variables'}); give a file of sphshock run"
        )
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
