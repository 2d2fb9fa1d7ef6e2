"""Aggregation: a study's runs -> one xarray Dataset with the grid axes as dimensions.

Input is the case table the workflow writes (``results/cases.tsv``, one row per
case: the axes and the paths of its run, benchmark and log; see
`sphshock.studies.grid.Study.write_case_table`). For each case it gathers

- the run's attributes: status (the stability outcome), solver wall and CPU time,
  compile time, peak memory, particle-steps per second, dt, particles, steps;
- the run's diagnostics: the largest relative momentum change and energy change;
- the Snakemake benchmark of its job: wall time, CPU time and memory of the whole
  job (start-up included; memory is sampled every 0.5 s, so short jobs under-report
  it: the run's own `run_array_mb` is the better number);
- the error table of `sphshock.analysis.plateau_errors.error_table(ds, margin_h)` (plateau errors,
  interface oscillations, shock positions, L1 errors, keyed by output time and
  plateau), whatever numeric variables it has.

The result has dimensions ``layout, n_per_length, Ca_ratio, impedance_ratio, scheme, mass_flux_form,
alpha_rho``
(NaN where a combination was not run: the grids need not fill the product) and the
error table's own (``time, plateau``). It is written as netCDF (netCDF4 engine,
temporary file then rename) and as a tidy CSV with one row per case, time and plateau.

This module computes no physics: the errors come from `sphshock.analysis.plateau_errors`.
"""

from __future__ import annotations

import math
import re
import traceback
from pathlib import Path

import numpy as np
import pandas as pd
import xarray as xr

from sphshock.analysis import plateau_errors
from sphshock.console import say
from sphshock.io import read_netcdf

from .grid import AXES, FLOAT_AXES, STRING_AXES
from .summary_file import read_summary, write_summary  # noqa: F401 (the summary's files)
from .summary_schema import (  # noqa: F401 (the schema's names, also reached from here)
    CASE_VARIABLES,
    COORDINATES,
    DESCRIPTOR_NAMES,
    DESCRIPTOR_PREFIXES,
    MIB,
    STRING_VARIABLES,
    clean_strings,
    dense_note,
    is_descriptor,
    with_density_ratio,
)

RUN_ATTRIBUTES = (
    "wall_seconds",
    "cpu_seconds",
    "compile_seconds",
    "peak_rss_mb",
    "run_array_mb",
    "particle_steps_per_second",
    "n_particles",
    "n_steps",
    "dt",
    "failure_time",
    "under_resolved_time",
)
BENCHMARK_COLUMNS = {
    "s": "job_wall_seconds",
    "cpu_time": "job_cpu_seconds",
    "max_rss": "job_max_rss_mb",
}

# --- one case ---------------------------------------------------------------------------


def run_record(ds: xr.Dataset) -> dict:
    """The per-case numbers of a run's dataset: attributes and diagnostics."""
    attrs = ds.attrs
    out = {name: float(attrs.get(name, np.nan)) for name in RUN_ATTRIBUTES}
    completed = int(attrs.get("completed", 0))
    out["completed"] = completed
    out["failure_criterion"] = str(attrs.get("failure_criterion", "")) if not completed else ""
    # runs written before the under-resolved status existed are unstable when they failed
    failed_as = str(attrs.get("failure_status", "")) or "unstable"
    out["outcome"] = "completed" if completed else failed_as
    if completed and "gap_times" in attrs:
        from sphshock.analysis.plateau_errors import run_scene
        from sphshock.analysis.separation import spurious_gap

        if spurious_gap(ds, run_scene(ds)):
            out["outcome"] = "separated"  # a gap where the exact solution has none
    if completed:
        out["failure_time"] = np.nan
    out["t_reached"] = float(ds["time"].max()) if ds.sizes.get("time", 0) else np.nan
    history = ds.get("momentum_change_history")
    values = [
        float(np.nanmax(v.values))
        for v in (history, ds.get("momentum_change"))
        if v is not None and v.size
    ]
    out["max_momentum_change"] = max(values) if values else np.nan
    energy, energy_history = ds.get("energy"), ds.get("energy_history")
    out["max_energy_rise"] = out["energy_change"] = np.nan
    if energy is not None and energy.size:
        e0 = float(energy.values[0])
        scale = abs(e0) if e0 else 1.0
        later = np.concatenate(
            [energy.values[1:], energy_history.values if energy_history is not None else []]
        )
        if later.size:
            out["max_energy_rise"] = max(0.0, float(np.nanmax(later - e0)) / scale)
            last = (
                energy_history.values[-1]
                if energy_history is not None and energy_history.size
                else energy.values[-1]
            )
            out["energy_change"] = float(last - e0) / scale
    return out


def benchmark_record(path: str | Path) -> dict:
    """Wall time, CPU time and memory of a job from its Snakemake benchmark file (NaN if absent)."""
    out = {name: np.nan for name in BENCHMARK_COLUMNS.values()}
    path = Path(path)
    if not path.is_file():
        return out
    try:
        table = pd.read_csv(path, sep="\t")
    except (pd.errors.ParserError, pd.errors.EmptyDataError, OSError):
        return out
    for column, name in BENCHMARK_COLUMNS.items():
        if column in table.columns and len(table):
            value = pd.to_numeric(table[column], errors="coerce").iloc[-1]
            out[name] = float(value)
    return out


def table_frame(table: xr.Dataset) -> tuple[pd.DataFrame, list[str], list[str], list[str], dict]:
    """An error table as a frame keyed by its own keys (``time``, ``plateau`` when present).

    Accepts a table with dimensions (time, plateau), or a tidy table with one row
    dimension and ``time``/``plateau`` as variables. Returns the frame (keys as
    columns), the key names, the numeric and the string columns, and each
    variable's attrs. Booleans become 0/1.
    """
    attrs = {name: dict(var.attrs) for name, var in table.variables.items()}
    frame = table.to_dataframe().reset_index()
    keys = [k for k in ("time", "plateau") if k in frame.columns]
    if not keys:
        keys = [d for d in table.dims if d in frame.columns]
    skip = set(keys) | {d for d in table.dims if d not in keys} | set(AXES)
    numeric, strings = [], []
    for c in frame.columns:
        if c in skip:
            continue
        if pd.api.types.is_bool_dtype(frame[c]):
            frame[c] = frame[c].astype(float)
            numeric.append(c)
        elif pd.api.types.is_numeric_dtype(frame[c]):
            numeric.append(c)
        elif frame[c].map(lambda v: isinstance(v, str) or v is None).all():
            strings.append(c)
    frame = frame[keys + numeric + strings].copy()
    if frame.duplicated(keys).any():
        raise ValueError(
            f"the error table has several rows per ({', '.join(keys)}); summary cannot key it"
        )
    return frame, keys, numeric, strings, attrs


# The reference case of `reference_cells`: the paper's benchmark (c_max = 2) to t = 0.35.
REFERENCE_C_T = 2.0 * 0.35
MIN_REFERENCE_CELLS = 1000


def reference_cells_for(ds: xr.Dataset, cells: int) -> int:
    """Cells of the Godunov reference for a run, given `cells` for the paper's case.

    The reference's cost grows like N^2 c_max t_max; like
    `sphshock.exact.godunov.default_reference_cells`, N is scaled to keep that cost, and capped
    at `cells` (at least MIN_REFERENCE_CELLS)."""
    from sphshock.analysis.plateau_errors import run_scene

    scene = run_scene(ds)
    c_max = max(1.0 / math.sqrt(m.Ca) for m in scene.materials.values())
    t_max = float(ds["time"].max()) if ds.sizes.get("time", 0) else scene.t_end
    n = math.sqrt(cells**2 * REFERENCE_C_T / (c_max * max(t_max, 1e-12)))
    return int(min(cells, max(MIN_REFERENCE_CELLS, n)))


# --- the study --------------------------------------------------------------------------


def read_case_table(path: str | Path, layout: str | None = None) -> pd.DataFrame:
    """The workflow's case table, optionally only the cases of one layout."""
    cases = pd.read_csv(path, sep="\t", dtype={"layout": str})
    missing = [c for c in (*AXES, "run") if c not in cases.columns]
    if missing:
        raise ValueError(f"{path}: not a case table (missing columns {', '.join(missing)})")
    if layout is not None:
        cases = cases[cases["layout"] == layout]
        if cases.empty:
            raise ValueError(f"{path}: no case of layout {layout!r}")
    return cases


def _typed_axes(frame: pd.DataFrame) -> pd.DataFrame:
    for axis in FLOAT_AXES:
        frame[axis] = frame[axis].astype(float)
    frame["n_per_length"] = frame["n_per_length"].astype(np.int64)
    for axis in STRING_AXES:
        frame[axis] = frame[axis].astype(str).astype(object)
    return frame


def build_summary(
    cases: pd.DataFrame,
    margin_h: float = 4.0,
    error_table=None,
    reference_cells: int | None = None,
    log=None,
) -> tuple[xr.Dataset, pd.DataFrame]:
    """Gather the runs of a case table; return the summary Dataset and the tidy table.

    `error_table` is the function computing a run's error table (default:
    `analysis.plateau_errors.error_table`); it is called as ``error_table(ds, margin_h=...)``
    (plus ``n_cells`` from `reference_cells_for` when `reference_cells` is given). A run
    whose table fails is
    kept, with the reason in `errors_status`. Cases are visited sorted by their axes, so
    that runs of the same physics (which share an exact solution, cached by
    `sphshock.exact`) follow each other.
    """
    log = log or say
    compute = error_table or plateau_errors.error_table
    options = {"margin_h": margin_h}
    case_rows, parts, table_attrs = [], [], {}
    table_keys = numeric = strings = None
    for row in cases.sort_values(list(AXES)).to_dict("records"):
        keys = {axis: row[axis] for axis in AXES}
        record = dict(keys)
        ds = read_netcdf(row["run"])
        record.update(run_record(ds))
        record.update(benchmark_record(row.get("benchmark", "")))
        try:
            if reference_cells:
                options["n_cells"] = reference_cells_for(ds, int(reference_cells))
            frame, tkeys, tnum, tstr, tattrs = table_frame(compute(ds, **options))
        except Exception as err:  # one bad run must not stop the summary
            record["errors_status"] = f"{type(err).__name__}: {err}".replace("\n", " ")
            log(f"summary: no error table for {row['run']}: {record['errors_status']}")
            log(traceback.format_exc())
        else:
            if table_keys is None:
                table_keys, numeric, strings = tkeys, list(tnum), list(tstr)
            elif tkeys != table_keys:
                raise ValueError(
                    f"{row['run']}: error table keyed by {tkeys}, others by {table_keys}"
                )
            numeric += [c for c in tnum if c not in numeric]
            strings += [c for c in tstr if c not in strings]
            for name, a in tattrs.items():
                table_attrs.setdefault(name, a)
            parts.append(frame.assign(**keys))
            record["errors_status"] = "ok"
        case_rows.append(record)

    case_frame = _typed_axes(pd.DataFrame(case_rows))
    ds = _to_dataset(case_frame, list(AXES), STRING_VARIABLES)
    tidy = case_frame.assign(
        density_ratio=case_frame["impedance_ratio"] * np.sqrt(case_frame["Ca_ratio"])
    )
    if parts:
        tables = _typed_axes(pd.concat(parts, ignore_index=True))
        # a table column named like a per-case variable is kept as table_<name>
        renames = {
            c: f"table_{c}" for c in numeric + strings if c in CASE_VARIABLES or c in COORDINATES
        }
        tables = tables.rename(columns=renames)
        table_attrs.update({new: table_attrs.get(old, {}) for old, new in renames.items()})
        numeric = [renames.get(c, c) for c in numeric]
        strings = [renames.get(c, c) for c in strings]
        index = list(AXES) + table_keys
        # the table's descriptions of the exact solution (states, bounds, labels) follow from
        # the physics alone: they are stored without alpha_rho, taken from the run that
        # reached the most output times
        physics = [a for a in AXES if a not in ("alpha_rho", "mass_flux_form", "scheme")]
        physics += table_keys
        per_physics = [c for c in numeric if is_descriptor(c)]
        per_run = [c for c in numeric if c not in per_physics]
        merged = [ds, _to_dataset(tables[index + per_run], index, ())]
        if per_physics or strings:
            reach = case_frame[list(AXES) + ["t_reached"]]
            text = tables.merge(reach, on=list(AXES), how="left").sort_values(
                "t_reached", ascending=False, kind="stable"
            )[physics + per_physics + strings]
            for c in strings:
                text[c] = text[c].map(lambda v: v if isinstance(v, str) else "")
            first = {c: (lambda col: next((v for v in col if v), "")) for c in strings}
            first.update({c: "first" for c in per_physics})
            text = text.groupby(physics, sort=True).agg(first).reset_index()
            merged.append(_to_dataset(text, physics, strings))
        ds = xr.merge(merged, join="outer", compat="no_conflicts", combine_attrs="drop")
        tidy = tidy.merge(tables, on=list(AXES), how="left")
        tidy = tidy[index + [c for c in tidy.columns if c not in index]]
    ds = finish(ds, table_attrs, margin_h, reference_cells)
    return ds, tidy


def _to_dataset(frame: pd.DataFrame, index: list[str], strings) -> xr.Dataset:
    """A frame indexed by `index` as a dense Dataset (NaN where a combination is absent)."""
    frame = frame.copy()
    for name in strings:
        if name in frame.columns:
            frame[name] = frame[name].astype(object)
    ds = frame.set_index(index).sort_index().to_xarray()
    return clean_strings(ds, strings)


def finish(ds: xr.Dataset, table_attrs: dict, margin_h: float, reference_cells=None) -> xr.Dataset:
    """Coordinates, then units and long_name on every variable and the dataset's attrs
    (set last: attrs do not survive the arithmetic and merging before)."""
    ds = with_density_ratio(ds)
    ds = ds.transpose(*[d for d in (*AXES, "time", "plateau") if d in ds.dims], ...)
    for name, (long_name, units) in {**COORDINATES, **CASE_VARIABLES}.items():
        if name in ds.variables:
            ds[name].attrs.update(long_name=long_name, units=units)
    for name, attrs in table_attrs.items():
        if name in ds.variables and name not in COORDINATES and name not in CASE_VARIABLES:
            ds[name].attrs.update(
                {k: v for k, v in attrs.items() if isinstance(v, (str, int, float, np.number))}
            )
    if "plateau" in ds.coords and "plateau" in table_attrs:
        ds["plateau"].attrs.update(
            {k: v for k, v in table_attrs["plateau"].items() if k in ("long_name", "units")}
        )
    for name, var in ds.variables.items():
        var.attrs.setdefault("long_name", name.replace("_", " "))
        var.attrs.setdefault("units", "1")
    completed = ds["completed"].values.astype(float)
    from sphshock.console import command
    from sphshock.io import file_attributes

    ds.attrs = {
        **file_attributes(
            "sphshock parameter study: plateau errors, cost and stability per case",
            "sphshock summarize: the runs' error tables against the exact solutions",
            command("sphshock summarize"),
        ),
        "dimensions_note": dense_note(AXES),
        "margin_h": float(margin_h),
        "reference_cells": int(reference_cells or 0),
        "n_cases": int(np.isfinite(completed).sum()),
        "n_completed": int(np.nansum(completed == 1)),
        "n_unstable": int((ds["outcome"].values == "unstable").sum()),
        "n_under_resolved": int((ds["outcome"].values == "under-resolved").sum()),
    }
    return ds


def merge_summaries(parts: list[xr.Dataset]) -> xr.Dataset:
    """Summaries of disjoint sets of cases (e.g. one per layout) as one summary."""
    keep = {k: parts[0].attrs[k] for k in ("margin_h", "reference_cells") if k in parts[0].attrs}
    attrs = {}
    for part in parts:
        for name, var in part.variables.items():
            attrs.setdefault(name, dict(var.attrs))
    parts = [p.drop_vars("density_ratio", errors="ignore") for p in parts]
    # a variable stored without alpha_rho in one part (constant there) but with it in
    # another is broadcast to the larger set of dimensions
    dims = {}
    for part in parts:
        for name, var in part.data_vars.items():
            dims.setdefault(name, set()).update(var.dims)
    for k, part in enumerate(parts):
        for name, var in part.data_vars.items():
            missing = [d for d in sorted(dims[name] - set(var.dims)) if d in part.dims]
            if missing:
                template = xr.DataArray(
                    np.zeros([part.sizes[d] for d in missing]),
                    coords={d: part[d] for d in missing},
                    dims=missing,
                )
                parts[k][name] = var.broadcast_like(template)
    ds = xr.merge(parts, join="outer", compat="no_conflicts", combine_attrs="drop")
    ds = clean_strings(ds)
    return finish(ds, attrs, keep.get("margin_h", np.nan), keep.get("reference_cells") or None)


# --- files ------------------------------------------------------------------------------


def merge_summary_files(paths) -> tuple[xr.Dataset, pd.DataFrame]:
    """Summary files of disjoint sets of cases, and the tidy CSVs beside them, as one
    summary and one tidy table."""
    paths = [Path(p) for p in paths]
    ds = merge_summaries([read_summary(path) for path in paths])
    tidy = pd.concat(
        [pd.read_csv(p.with_suffix(".csv")) for p in paths if p.with_suffix(".csv").is_file()],
        ignore_index=True,
    )
    return ds, tidy


# Variables that measure cost, not results: they differ between any two runs.
COST_PATTERN = re.compile(r"seconds|rss|per_second|_mb$|time_ratio")


def summary_differences(a: xr.Dataset, b: xr.Dataset) -> tuple[list[str], list[str]]:
    """How two summaries differ in everything but costs and provenance (attributes):
    dimensions, variables, coordinates and every non-cost variable, numbers bit for bit
    (NaN where NaN). Returns (differences, the variables compared)."""
    problems = []
    # a cost variable that only one holds (a cost measured since) is no difference in results
    results_a = {n for n in a.data_vars if not COST_PATTERN.search(n)}
    results_b = {n for n in b.data_vars if not COST_PATTERN.search(n)}
    if results_a != results_b:
        problems.append(
            f"variables: only in the first {sorted(results_a - results_b)}"
            f", only in the second {sorted(results_b - results_a)}"
        )
    if dict(a.sizes) != dict(b.sizes):
        problems.append(f"dimensions: {dict(a.sizes)} against {dict(b.sizes)}")
        return problems, []
    compared = []
    for name in sorted(set(a.variables) & set(b.variables)):
        if name in a.data_vars and COST_PATTERN.search(name):
            continue
        x, y = a[name].values, b[name].values
        text = x.dtype.kind in "OUS" and y.dtype.kind in "OUS"
        if x.shape != y.shape or (x.dtype.kind != y.dtype.kind and not text):
            problems.append(f"{name}: shape {x.shape} {x.dtype} against {y.shape} {y.dtype}")
        elif x.dtype.kind in "fc":
            same = (x == y) | (np.isnan(x) & np.isnan(y))
            if not same.all():
                diff = np.nanmax(np.abs(x - y)[~same], initial=0.0)
                problems.append(
                    f"{name}: {int((~same).sum())} values differ (largest |difference| {diff:.3g})"
                )
        elif not np.array_equal(x, y):
            problems.append(f"{name}: values differ")
        compared.append(name)
    return problems, compared
