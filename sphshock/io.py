"""Files in and out: atomic writes of netCDF, CSV, text and flag files, netCDF reading, the
form of a run on disk, and the code version that every output records.

A writer never leaves a half-written file: it writes a temporary file beside the target
and renames it into place only when the write succeeded. Nothing here imports the
rest of the package.
"""

from __future__ import annotations

import contextlib
import json
import os
import platform
import subprocess
import tempfile
import threading
from datetime import UTC, datetime
from functools import cache
from importlib import metadata
from pathlib import Path

import numpy as np
import xarray as xr

from . import __version__

# netCDF-C and HDF5 are not thread-safe, and xarray does not lock a whole write: two jobs
# writing at once in threads of one process (the workflow's in-process jobs) crash it.
# Every netCDF read and write of the package holds this lock.
NETCDF_LOCK = threading.RLock()


def _git(*args: str) -> str | None:
    """A git command's output in the package's directory (None if it fails)."""
    try:
        done = subprocess.run(
            ["git", *args], capture_output=True, text=True, cwd=Path(__file__).parent, timeout=5
        )
    except (OSError, subprocess.SubprocessError):
        return None
    return done.stdout.strip() if done.returncode == 0 else None


@cache
def code_version() -> str:
    """The package version with its git commit (asked once per process).

    Run from a git checkout (an editable install), from the checkout now: tag vX.Y.Z, N
    commits on, as setuptools-scm numbers it (X.Y.(Z+1).devN+g<commit>, ".dirty" with
    uncommitted changes to the package). Otherwise (a wheel, a non-editable install, also
    one inside a checkout's virtual environment) the version setuptools-scm wrote at install,
    with the commit it was built from."""
    if _git("ls-files", "--error-unmatch", "__init__.py") is None:  # not the checkout's own
        return __version__
    commit = _git("rev-parse", "--short", "HEAD")
    if commit is None:
        return __version__
    dirty = ".dirty" if _git("status", "--porcelain", "--", ".") else ""
    described = _git("describe", "--tags", "--long", "--match", "v[0-9]*")
    release = __version__.split("+")[0]
    if described:
        tag, distance, _ = described.rsplit("-", 2)
        release = tag.removeprefix("v")
        if int(distance) or dirty:
            major, _, last = release.rpartition(".")
            release = f"{major}.{int(last) + 1}.dev{distance}" if last.isdigit() else release
    return f"{release}+g{commit}{dirty}"


# the libraries whose versions every file records (with Python's)
RECORDED_LIBRARIES = ("numpy", "numba", "xarray", "netCDF4", "pandas", "scipy")


@cache
def software_versions() -> str:
    """ "Python 3.11.7, numpy 2.4.6, ...": the versions of the libraries that make the files."""
    versions = [f"Python {platform.python_version()}"]
    for name in RECORDED_LIBRARIES:
        try:
            versions.append(f"{name} {metadata.version(name)}")
        except metadata.PackageNotFoundError:
            pass
    return ", ".join(versions)


def provenance(command: str) -> dict:
    """The attributes that say where a file came from: `history` (CF: when, the command
    line, the version), `date_created` (ACDD, UTC) and `software_versions`."""
    now = datetime.now(UTC).isoformat(timespec="seconds")
    return {
        "history": f"{now}: {command} (sphshock {code_version()})",
        "date_created": now,
        "software_versions": software_versions(),
    }


def file_attributes(title: str, made_by: str, command: str) -> dict:
    """The global attributes every file of the package starts with: `title`, the CF
    `Conventions`, `source` (the code and `made_by`, what made the file), `code_version`,
    and the `provenance` of `command` (the call's command line)."""
    return {
        "title": title,
        "Conventions": CONVENTIONS,
        "source": f"sphshock {code_version()} ({made_by})",
        "code_version": code_version(),
        **provenance(command),
    }


def add_history(attrs: dict, command: str) -> dict:
    """`attrs` with a line for `command` appended to its `history` (CF: one line per step
    that made or changed the file, oldest first)."""
    line = provenance(command)["history"]
    old = str(attrs.get("history", "")).strip()
    return {**attrs, "history": f"{old}\n{line}" if old else line}


CONVENTIONS = "CF-1.10"
TMP_MARK = ".tmp-"


@contextlib.contextmanager
def atomic_output(path: str | Path, suffix: str = ""):
    """Yield a temporary path beside `path`; rename it onto `path` only on success.

    A reader (or a rerun of the workflow) never sees a half-written file: the
    target either does not exist or is complete. `suffix` lets writers that
    choose a format by extension (matplotlib) see the right one.
    """
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    # hidden and marked: ".NAME.tmp-XXXXXXXX.SUFFIX" (ignored by git, never a result)
    fd, tmp = tempfile.mkstemp(prefix=f".{path.name}{TMP_MARK}", suffix=suffix, dir=path.parent)
    os.close(fd)
    try:
        yield tmp
        umask = os.umask(0)
        os.umask(umask)
        os.chmod(tmp, 0o666 & ~umask)  # mkstemp makes 0600; give the usual mode
        os.replace(tmp, path)
    except BaseException:
        Path(tmp).unlink(missing_ok=True)
        raise


def read_netcdf(path: str | Path) -> xr.Dataset:
    """A netCDF file read whole into memory (netCDF4 engine) and closed again."""
    with NETCDF_LOCK, xr.open_dataset(path, engine="netcdf4") as ds:
        return ds.load()


def read_attributes(path: str | Path) -> dict:
    """The global attributes of a netCDF file (its variables not read)."""
    with NETCDF_LOCK, xr.open_dataset(path, engine="netcdf4") as ds:
        return dict(ds.attrs)


def write_text(text: str, path: str | Path) -> Path:
    """Write a text file atomically (see `atomic_output`)."""
    with atomic_output(path, suffix=".txt") as tmp:
        Path(tmp).write_text(text)
    return Path(path)


def write_csv(table, path: str | Path, sep: str = ",") -> Path:
    """Write a pandas table as CSV (no index; `sep` "\\t" for TSV), atomically."""
    with atomic_output(path, suffix=".csv") as tmp:
        table.to_csv(tmp, index=False, sep=sep)
    return Path(path)


# The counting dimensions of a run and their index coordinates in memory: name ->
# (long_name, first value). On disk a run has none of them (see `run_file_form`).
RUN_COUNTS = {
    "particle": ("particle index, ordered in x at t = 0", 0),
    "time_step": ("time step number", 1),
    "contact": ("contact between layers left_layer and right_layer", 0),
}
# the step numbers of the diagnostics samples: the index `step` in memory, on disk this
RUN_STEP_NUMBERS = "step_history"
RUN_STEP_ATTRS = {"long_name": "time step number", "units": "1"}


def run_file_form(ds: xr.Dataset, schedule) -> xr.Dataset:
    """A run (`sph.output.run_dataset`) as it is written: no dimension coordinate but
    ``time``, and ``time`` the whole output `schedule` however far the run got.

    Every run of a study then has the same dimension coordinates, so the plain
    ``xr.open_mfdataset(paths)`` of a study's files finds none to combine them by and
    raises ("Could not find any dimension coordinates ..."): along ``particle``, ``step``
    or ``time_step`` it would stack runs of other resolutions and step counts into a
    meaningless array, and along the times of a run that failed early it would drop files
    (their first times tie). The particle, step and contact indices are counts (dimensions
    without a coordinate variable, which CF allows), the step numbers of the diagnostics
    samples the coordinate ``step_history``; the states at output times a failed run did
    not reach are missing values (NaN), and the attribute ``output_times_reached`` says how
    many it reached. `run_memory_form` undoes it.
    """
    reached = ds.sizes["time"]
    schedule = np.asarray(schedule, dtype=float)
    if reached < schedule.size:
        ds = ds.reindex(time=schedule)
    step = ds["step"]
    ds = ds.drop_vars([name for name in (*RUN_COUNTS, "step") if name in ds.coords])
    ds = ds.assign_coords(
        {
            RUN_STEP_NUMBERS: (
                "step",
                step.values,
                {**RUN_STEP_ATTRS, "long_name": "time step number of the diagnostics sample"},
            )
        }
    )
    ds.attrs["output_times_reached"] = reached
    return ds


def run_memory_form(ds: xr.Dataset) -> xr.Dataset:
    """A run file as `sph.output.run_dataset` made it: the output times it reached, and the
    index coordinates ``particle``, ``step``, ``time_step`` (and ``contact``) back (a file
    written before `run_file_form` is returned as it is)."""
    attrs = dict(ds.attrs)
    reached = attrs.pop("output_times_reached", None)
    if reached is not None and int(reached) < ds.sizes["time"]:
        ds = ds.isel(time=slice(0, int(reached)))
    coords = {
        dim: (dim, np.arange(first, first + ds.sizes[dim]), {"long_name": name, "units": "1"})
        for dim, (name, first) in RUN_COUNTS.items()
        if dim in ds.dims and dim not in ds.indexes
    }
    if RUN_STEP_NUMBERS in ds.coords and "step" not in ds.indexes:
        coords["step"] = ("step", ds[RUN_STEP_NUMBERS].values, dict(RUN_STEP_ATTRS))
        ds = ds.drop_vars(RUN_STEP_NUMBERS)
    ds = ds.assign_coords(coords)
    ds.attrs = attrs
    return ds


def write_netcdf(ds: xr.Dataset, path: str | Path, encoding: dict | None = None) -> Path:
    """Write `ds` as compressed netCDF4, atomically (see `atomic_output`). `encoding`: a
    variable's own (xarray's encoding keys), in place of the default."""
    default = {}
    for name, var in ds.variables.items():
        if var.dtype.kind in "OU":
            # text as characters (netCDF's variable-length strings cannot be compressed, and
            # not every CF checker reads them)
            default[name] = {"dtype": "S1", "_FillValue": None}
            if var.ndim:
                default[name].update(zlib=True, complevel=4)
        elif name in ds.coords:
            default[name] = {"_FillValue": None}
        elif var.dtype.kind in "fi":
            default[name] = {"zlib": True, "complevel": 4}
            if var.dtype.kind == "f":
                default[name]["_FillValue"] = None
    encoding = {**default, **(encoding or {})}
    with atomic_output(path) as tmp, NETCDF_LOCK:
        ds.to_netcdf(tmp, engine="netcdf4", encoding=encoding)
    return Path(path)


def write_flag(payload: dict, path: str | Path) -> Path:
    """Write a small JSON flag file atomically. Its bytes depend only on `payload` (no
    timings), so re-making it leaves its checksum, and what depends on it, unchanged."""
    return write_text(json.dumps(payload, indent=1) + "\n", path)
