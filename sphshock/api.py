"""The package from Python: open results, load and run scenes, exact solutions and errors.

Every function here is re-exported by the package (``from sphshock import open_runs``)
and calls the library the ``sphshock`` command calls; none duplicates it:

- `open_run`, `open_runs`, `open_summary`: a run file, a study's runs as one Dataset
  indexed by their parameters, and a study's summary, each ready to ``.sel`` by any
  parameter;
- `load_scene`, `run_scene`: what ``sphshock run`` does, without a subprocess;
- `exact_dataset`, `error_table`: what ``sphshock exact`` and ``sphshock errors`` give.

A study's run files are not one file in many parts: each is one case, its parameters
scalar coordinates, and runs of other resolutions have other particle and step counts.
The files are written so that the plain ``xr.open_mfdataset(paths)`` refuses them (no
dimension coordinate but the study's shared ``time``: xarray finds none to combine them
by, `sphshock.io.run_file_form`) rather than stacking them along ``particle`` and
``step`` into a meaningless array; `open_runs` stacks them along a new dimension ``case``
(see docs/data.md).

Layer: above `sphshock.studies`, below the command (tests/test_import_layers.py).
"""

from __future__ import annotations

import glob
import logging
from collections.abc import Iterable
from pathlib import Path

import xarray as xr

from . import LAZY
from .checks import read_dataset, read_run
from .scene import Scene
from .scene import load_scene as _load_scene
from .studies.grid import AXES
from .studies.summary_schema import CASE_DIM, is_case_layout

__all__ = [name for name, module in LAZY.items() if module == __name__]  # sphshock's own

log = logging.getLogger("sphshock")
# the per-step series of a run: two thirds of a study's memory, rarely wanted
STEP_VARIABLES = ("dt_step", "time_step_end", "time_step")


def open_run(path: str | Path) -> xr.Dataset:
    """Open one run file (``sphshock run --out``), read whole into memory.

    Parameters
    ----------
    path : str or Path
        A netCDF file written by ``sphshock run``, `run_scene` or the workflow
        (``results/runs/<case path>.nc``).

    Returns
    -------
    xarray.Dataset
        Particle states (``rho``, ``u``, ``p``, ``h`` over ``time`` and ``particle``, the
        positions ``x`` a coordinate), diagnostics, the run's parameters as scalar
        coordinates, and its scene, settings, cost and status as attributes
        (docs/data.md).

    Raises
    ------
    sphshock.checks.InputError
        The file is missing, unreadable, not a run, or holds no output time.

    Examples
    --------
    >>> run = open_run("results/z.nc")  # doctest: +SKIP
    >>> run["rho"].sel(time=0.1).plot(x="x")  # doctest: +SKIP
    """
    return read_run(Path(path))


def run_parameters(ds: xr.Dataset) -> list[str]:
    """The parameters of a run: its scalar coordinates, the study's grid axes first.

    Parameters
    ----------
    ds : xarray.Dataset
        A run (`open_run`).

    Returns
    -------
    list of str
        The names of the run's 0-d coordinates (``scheme``, ``n_per_length``,
        ``alpha_rho``, ``mass_flux_form`` and the grid axes the workflow gave it), in the
        order of the summary's ``case_index`` where they are grid axes.
    """
    scalars = [name for name, coord in ds.coords.items() if coord.ndim == 0]
    return [a for a in AXES if a in scalars] + [n for n in scalars if n not in AXES]


def run_paths(where: str | Path | Iterable[str | Path]) -> list[Path]:
    """The run files of a results directory, a glob pattern or a list of paths, sorted.

    Parameters
    ----------
    where : str, Path or iterable of them
        A directory (every ``*.nc`` below it), a pattern (``results/runs/**/*.nc``;
        ``**`` matches any depth) or the paths themselves.

    Returns
    -------
    list of Path
        The files, sorted; a list of paths keeps its order.

    Raises
    ------
    FileNotFoundError
        Nothing matched.
    """
    if isinstance(where, (str, Path)):
        text = str(where)
        if Path(text).is_dir():
            paths = sorted(Path(text).rglob("*.nc"))
        elif glob.has_magic(text):
            paths = sorted(Path(p) for p in glob.glob(text, recursive=True))
        else:
            paths = [Path(text)]
    else:
        paths = [Path(p) for p in where]
    if not paths:
        raise FileNotFoundError(f"{where}: no run files (*.nc) there")
    return paths


def open_runs(
    where: str | Path | Iterable[str | Path] = "results/runs",
    *,
    index: list[str] | None = None,
    steps: bool = True,
) -> xr.Dataset:
    """Open a study's runs as one Dataset, indexed by their parameters.

    The runs are stacked along a new dimension ``case`` whose MultiIndex holds each run's
    parameters (its scalar coordinates), so that ``runs.sel(layout="sandwich",
    alpha_rho=0.4)`` selects by any of them. Runs of other resolutions have other particle
    and step counts: they are padded with NaN (an outer join). The plain
    ``xr.open_mfdataset(paths)`` refuses the files (see the module's doc).

    Parameters
    ----------
    where : str, Path or iterable of them, default "results/runs"
        A results directory, a glob pattern or a list of run files (`run_paths`).
    index : list of str, optional
        The parameters to index ``case`` by; by default every scalar coordinate of the
        runs (`run_parameters`), which a study's runs share.
    steps : bool, default True
        Keep the per-step series (``dt_step``, ``time_step_end``); ``False`` drops them,
        two thirds of a sweep's memory.

    Returns
    -------
    xarray.Dataset
        The runs along ``case`` (in memory, sorted by their parameters as the summary's
        cases are), with per-case ``status`` (``completed`` or
        ``failed``) and the coordinate ``path`` (the file of each case).

    Raises
    ------
    ValueError
        The runs do not share their parameters, or two runs have the same parameters
        (the index would not tell them apart).
    sphshock.checks.InputError
        A file is not a run.

    Examples
    --------
    >>> runs = open_runs("results/runs")  # doctest: +SKIP
    >>> runs["rho"].sel(n_per_length=200, alpha_rho=0.4, time=0.1)  # doctest: +SKIP
    """
    paths = run_paths(where)
    runs = [open_run(path) for path in paths]
    if not steps:
        runs = [run.drop_vars(STEP_VARIABLES, errors="ignore") for run in runs]
    names = index or run_parameters(runs[0])
    for path, run in zip(paths, runs):
        missing = [n for n in names if n not in run.coords or run[n].ndim]
        if missing:
            raise ValueError(
                f"{path}: no parameter {', '.join(missing)} (a scalar coordinate) as "
                f"{paths[0]} has; open runs of one study, or give index="
            )
    seen = {}
    for path, run in zip(paths, runs):
        key = tuple(run[n].item() for n in names)
        if key in seen:
            raise ValueError(
                f"{seen[key]} and {path}: the same parameters {dict(zip(names, key))}; "
                "give index= with the parameter that tells them apart"
            )
        seen[key] = path
    for path, run in zip(paths, runs):
        run.coords["path"] = str(path)
        run["status"] = run.attrs.get("status", "")
    ds = xr.concat(
        runs,
        dim=CASE_DIM,
        data_vars="all",
        coords="all",
        join="outer",
        compat="equals",
        combine_attrs="drop_conflicts",
    )
    ds["path"].attrs = {"long_name": "the run file of the case"}
    ds["status"].attrs = {"long_name": "completed, or failed (unstable or under-resolved)"}
    ds = ds.set_index({CASE_DIM: names})
    return ds.isel({CASE_DIM: ds.indexes[CASE_DIM].argsort()})


def open_summary(path: str | Path = "results/summary.nc") -> xr.Dataset:
    """Open a study's summary, ready to ``.sel`` by any parameter.

    A summary in the case layout (``sphshock summarize``: one entry per case run, its grid
    axes named by the attribute ``case_index``) gets those axes as the MultiIndex of
    ``case``; ``.unstack("case")`` then gives the dense grid. Any other summary (the
    accuracy study's, or one written before the case layout) is returned as it is, its
    axes already dimensions.

    Parameters
    ----------
    path : str or Path, default "results/summary.nc"
        The summary file.

    Returns
    -------
    xarray.Dataset
        The summary, in memory.

    Raises
    ------
    sphshock.checks.InputError
        The file is missing or not netCDF.

    Examples
    --------
    >>> summary = open_summary()  # doctest: +SKIP
    >>> summary["rho_mean_rel_error"].sel(layout="gap", alpha_rho=0.4)  # doctest: +SKIP
    """
    ds = read_dataset(Path(path), what="a summary (sphshock summarize --out)")
    if is_case_layout(ds):
        ds = ds.set_index({CASE_DIM: ds.attrs["case_index"].split()})
    return ds


def load_scene(
    name_or_path: str | Path, overrides: list[str] | dict | None = None, /, **fields
) -> Scene:
    """Load a built-in scene or a scene file, with overrides, validated.

    Parameters
    ----------
    name_or_path : str or Path
        A built-in scene (``sphshock scenes`` lists them: ``zisis2013``, ``cu-on-cu``,
        ...) or a YAML scene file.
    overrides : list of str or dict, optional
        As ``sphshock run --set``: ``["numerics.alpha_rho=0.1"]`` (values in YAML), or a
        dict of dotted keys to values, ``{"layers.1.x": [0.5, 0.8]}``.
    **fields
        Overrides by keyword (with a dict of `overrides`, or none); a dict value sets the
        fields inside it and keeps the others (``numerics={"alpha_rho": 0.1}`` is
        ``numerics.alpha_rho=0.1``).

    Returns
    -------
    sphshock.scene.Scene
        The validated scene.

    Raises
    ------
    sphshock.scene.SceneError
        The scene or an override is invalid; the message names every field at fault.
    TypeError
        Both key=value strings and keywords were given.

    Examples
    --------
    >>> scene = load_scene("zisis2013", n_per_length=200, numerics={"alpha_rho": 0.1})
    >>> scene.n_per_length, scene.numerics.alpha_rho
    (200, 0.1)
    """
    if fields and overrides is not None and not isinstance(overrides, dict):
        raise TypeError(
            "load_scene: give the overrides as key=value strings or as a dict and "
            "keywords, not both"
        )
    if fields or isinstance(overrides, dict):
        overrides = {**(overrides or {}), **_dotted(fields)}
    return _load_scene(name_or_path, overrides)


def _dotted(fields: dict, prefix: str = "") -> dict:
    """Nested mappings as dotted keys: {"numerics": {"dt": 1e-4}} -> {"numerics.dt": 1e-4}."""
    out = {}
    for key, value in fields.items():
        if isinstance(value, dict) and value:
            out.update(_dotted(value, f"{prefix}{key}."))
        else:
            out[f"{prefix}{key}"] = value
    return out


def run_scene(
    scene: Scene | str | Path,
    case: dict | None = None,
    *,
    out: str | Path | None = None,
    progress=False,
) -> xr.Dataset:
    """Run a scene, as ``sphshock run`` does, and return the run as a Dataset.

    The same library calls as the command (the effects plan, the solver, the run's
    Dataset), so the values are those of ``sphshock run SCENE --out FILE``.

    Parameters
    ----------
    scene : Scene, str or Path
        A scene (`load_scene`), or a built-in scene's name or a scene file as they are.
    case : dict, optional
        A study's grid coordinates of the run, stored as scalar coordinates (as
        ``sphshock run --case layout=sandwich``); `open_runs` indexes by them.
    out : str or Path, optional
        Also write the run there (netCDF4, atomically), as ``--out`` does.
    progress : bool or callable, default False
        False: silent; a callable: called with a line of progress text; True: lines on
        standard error for runs longer than a few seconds.

    Returns
    -------
    xarray.Dataset
        The run, as `open_run` returns its file. A run that became unstable is returned
        with what it had, ``attrs["status"] == "failed"`` and the reason in
        ``attrs["failure_message"]`` (logged as a warning).

    Raises
    ------
    sphshock.scene.SceneError
        The scene is invalid.
    sphshock.checks.InputError
        The run would not fit in memory or not finish (refused before it starts).

    Examples
    --------
    >>> run = run_scene(load_scene("zisis2013", n_per_length=100))  # doctest: +SKIP
    >>> run.attrs["status"]  # doctest: +SKIP
    'completed'
    """
    from .sph.effects import plan_effects
    from .sph.output import run_dataset, write_run
    from .sph.solver import run

    if not isinstance(scene, Scene):
        scene = load_scene(scene)
    result = run(scene, plan_effects(scene), progress=None if progress is True else progress)
    ds = run_dataset(result, case)
    if out is not None:
        write_run(ds, out, scene)
    if not result.completed:
        log.warning("sphshock: scene %s: %s", scene.name, result.failure["message"])
    return ds


def exact_dataset(scene: Scene | str | Path, time: float) -> xr.Dataset:
    """The exact solution of a scene at one time, as ``sphshock exact --out`` writes it.

    Parameters
    ----------
    scene : Scene, str or Path
        A scene (`load_scene`), or a built-in scene's name or a scene file.
    time : float
        The time, in the scene's units (non-dimensional for the paper's scenes).

    Returns
    -------
    xarray.Dataset
        ``x``, ``rho``, ``u``, ``p`` (and ``e`` for real materials) on points over the
        material. For the paper's barotropic scenes the chained Riemann solution; for
        real materials (scenes with ``units``) the superposed fans while they are exact,
        else the real Godunov reference (``attrs["note"]`` says which).
    """
    if not isinstance(scene, Scene):
        scene = load_scene(scene)
    if scene.has_energy:
        from .exact.real import real_exact_dataset

        return real_exact_dataset(scene, time)
    from .exact.solution import exact_dataset as gas_exact_dataset

    return gas_exact_dataset(scene, time)


def error_table(run: xr.Dataset | str | Path, margin_h: float = 4.0) -> xr.Dataset:
    """The plateau errors of a run against the exact solution (``sphshock errors``).

    Parameters
    ----------
    run : xarray.Dataset, str or Path
        A run (`run_scene`, `open_run`) or its file.
    margin_h : float, default 4.0
        Smoothing lengths left out at each end of a plateau.

    Returns
    -------
    xarray.Dataset
        One row per plateau, interface, shock and profile at each output time
        (``rho_mean_rel_error``, ``p_mean_rel_error``, ``oscillation``, ...; see
        `sphshock.analysis.plateau_errors`); ``.to_dataframe()`` gives the table.
    """
    from .analysis.plateau_errors import error_table as plateau_error_table

    if not isinstance(run, xr.Dataset):
        run = open_run(run)
    return plateau_error_table(run, margin_h=margin_h)
