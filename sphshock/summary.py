"""Aggregation: a study's runs -> one xarray Dataset with the grid axes as dimensions.

Input is the case table the workflow writes (``results/cases.tsv``, one row per
case: the axes and the paths of its run, benchmark and log; see
`sphshock.study.Study.write_case_table`). For each case it gathers

- the run's attributes: status (the stability outcome), solver wall and CPU time,
  compile time, peak memory, particle-steps per second, dt, particles, steps;
- the run's diagnostics: the largest relative momentum change and energy change;
- the Snakemake benchmark of its job: wall time, CPU time and memory of the whole
  job (start-up included; memory is sampled every 0.5 s, so short jobs under-report
  it: the run's own `peak_rss_mb` is the better number);
- the error table of `sphshock.errors.error_table(ds, margin_h)` (plateau errors,
  interface oscillations, shock positions, L1 errors, keyed by output time and
  plateau), whatever numeric variables it has.

The result has dimensions ``layout, n_per_length, Ca_ratio, density_ratio, alpha_rho``
(NaN where a combination was not run: the grids need not fill the product) and the
error table's own (``time, plateau``). It is written as netCDF (netCDF4 engine,
temporary file then rename) and as a tidy CSV with one row per case, time and plateau.

This module computes no physics: the errors come from `sphshock.errors`.
"""

from __future__ import annotations

import argparse
import datetime
import json
import math
import os
import sys
import tempfile
import traceback
from pathlib import Path

import numpy as np
import pandas as pd
import xarray as xr

from .study import AXES, FLOAT_AXES

# Per-case variables: name -> (long_name, units).
CASE_VARIABLES = {
    "completed": ("stability outcome: 1 if the run reached t_end, 0 if it stopped unstable", "1"),
    "t_reached": ("last output time the run wrote", "1"),
    "failure_time": ("time at which the run became unstable (NaN if it completed)", "1"),
    "failure_criterion": ("stability criterion that failed (empty if completed)", ""),
    "wall_seconds": ("solver wall time of the time loop (no start-up, no compilation)", "s"),
    "cpu_seconds": ("solver CPU time of the time loop", "s"),
    "compile_seconds": ("time spent compiling or loading the Numba kernels", "s"),
    "peak_rss_mb": ("peak resident memory of the run's process, from the run", "MiB"),
    "particle_steps_per_second": ("particles times steps per second of solver wall time", "s-1"),
    "n_particles": ("number of particles", "1"),
    "n_steps": ("number of time steps taken", "1"),
    "dt": ("time step", "1"),
    "max_momentum_change": ("largest relative momentum change |J(t) - J(0)|/|J(0)| of the run",
                            "1"),
    "max_energy_change": ("largest relative change (E(t) - E(0))/|E(0)| of the mechanical energy "
                          "(positive: energy rose)", "1"),
    "job_wall_seconds": ("wall time of the whole job, start-up included (Snakemake benchmark)",
                         "s"),
    "job_cpu_seconds": ("CPU time of the whole job (Snakemake benchmark)", "s"),
    "job_max_rss_mb": ("peak resident memory of the job, sampled every 0.5 s (Snakemake "
                       "benchmark; under-reports short jobs)", "MiB"),
    "errors_status": ("'ok', or why the error table of the run could not be computed", ""),
}
STRING_VARIABLES = ("failure_criterion", "errors_status")
RUN_ATTRIBUTES = ("wall_seconds", "cpu_seconds", "compile_seconds", "peak_rss_mb",
                  "particle_steps_per_second", "n_particles", "n_steps", "dt", "failure_time")
BENCHMARK_COLUMNS = {"s": "job_wall_seconds", "cpu_time": "job_cpu_seconds",
                     "max_rss": "job_max_rss_mb"}

COORDINATES = {
    "layout": ("layer layout (see the workflow config's layouts)", ""),
    "n_per_length": ("particles per unit length, eq. (18)", "1"),
    "Ca_ratio": ("Cauchy number of the inner material beta over the outer alpha", "1"),
    "density_ratio": ("reference density of the inner material beta over the outer alpha", "1"),
    "alpha_rho": ("strength alpha_rho of the dissipative mass flux, eq. (23)", "1"),
    "impedance_ratio": ("acoustic impedance rho0 c of beta over alpha's", "1"),
    "time": ("output time", "1"),
    "plateau": ("plateau of the exact solution (see sphshock.errors)", ""),
}


# --- one case ---------------------------------------------------------------------------

def run_record(ds: xr.Dataset) -> dict:
    """The per-case numbers of a run's dataset: attributes and diagnostics."""
    attrs = ds.attrs
    out = {name: float(attrs.get(name, np.nan)) for name in RUN_ATTRIBUTES}
    completed = int(attrs.get("completed", 0))
    out["completed"] = completed
    out["failure_criterion"] = str(attrs.get("failure_criterion", "")) if not completed else ""
    if completed:
        out["failure_time"] = np.nan
    out["t_reached"] = float(ds["time"].max()) if ds.sizes.get("time", 0) else np.nan
    history = ds.get("momentum_change_history")
    values = [float(np.nanmax(v.values)) for v in (history, ds.get("momentum_change"))
              if v is not None and v.size]
    out["max_momentum_change"] = max(values) if values else np.nan
    energy, energy_history = ds.get("energy"), ds.get("energy_history")
    if energy is not None and energy.size:
        e0 = float(energy.values[0])
        samples = np.concatenate([energy.values, energy_history.values
                                  if energy_history is not None else []])
        out["max_energy_change"] = float(np.nanmax(samples - e0) / (abs(e0) if e0 else 1.0))
    else:
        out["max_energy_change"] = np.nan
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


def table_frame(table: xr.Dataset) -> tuple[pd.DataFrame, list[str], dict]:
    """An error table as a frame keyed by its own keys (``time``, ``plateau`` when present).

    Accepts a table with dimensions (time, plateau), or a tidy table with one row
    dimension and ``time``/``plateau`` as variables; keeps its numeric variables.
    Returns the frame (keys as columns), the key names, and each variable's attrs.
    """
    attrs = {name: dict(var.attrs) for name, var in table.variables.items()}
    frame = table.to_dataframe().reset_index()
    keys = [k for k in ("time", "plateau") if k in frame.columns]
    if not keys:
        keys = [d for d in table.dims if d in frame.columns]
    row_dims = [d for d in table.dims if d not in keys and d in frame.columns]
    values = [c for c in frame.columns
              if c not in keys and c not in row_dims and c not in AXES
              and pd.api.types.is_numeric_dtype(frame[c]) and not pd.api.types.is_bool_dtype(frame[c])]
    bools = [c for c in frame.columns if c not in keys and pd.api.types.is_bool_dtype(frame[c])]
    frame = frame[keys + values + bools].copy()
    for c in bools:
        frame[c] = frame[c].astype(float)
    if frame.duplicated(keys).any():
        raise ValueError(f"the error table has several rows per ({', '.join(keys)}); "
                         "summary cannot key it")
    return frame, keys, attrs


def _load_error_function():
    try:
        from . import errors
    except ImportError:
        return None
    return getattr(errors, "error_table", None)


# --- the study --------------------------------------------------------------------------

def read_case_table(path: str | Path) -> pd.DataFrame:
    cases = pd.read_csv(path, sep="\t", dtype={"layout": str})
    missing = [c for c in (*AXES, "run") if c not in cases.columns]
    if missing:
        raise ValueError(f"{path}: not a case table (missing columns {', '.join(missing)})")
    return cases


def build_summary(cases: pd.DataFrame, margin_h: float = 4.0, error_table=None,
                  log=None) -> tuple[xr.Dataset, pd.DataFrame]:
    """Gather the runs of a case table; return the summary Dataset and the tidy table.

    `error_table` is the function computing a run's error table (default:
    `sphshock.errors.error_table` when that module exists; without it, the summary
    holds cost and stability only). A run whose table fails is kept with its reason
    in `errors_status`.
    """
    log = log or (lambda line: print(line, file=sys.stderr))
    compute = error_table if error_table is not None else _load_error_function()
    if compute is None:
        log("summary: sphshock.errors is not available; the summary has cost and stability only")
    case_rows, table_parts, table_attrs, table_keys = [], [], {}, None
    for row in cases.to_dict("records"):
        keys = {axis: row[axis] for axis in AXES}
        record = dict(keys)
        with xr.open_dataset(row["run"], engine="netcdf4") as ds:
            ds.load()
        record.update(run_record(ds))
        record.update(benchmark_record(row.get("benchmark", "")))
        record["errors_status"] = "not computed (sphshock.errors missing)"
        if compute is not None:
            try:
                frame, tkeys, tattrs = table_frame(compute(ds, margin_h=margin_h))
            except Exception as err:                       # one bad run must not stop the summary
                record["errors_status"] = f"{type(err).__name__}: {err}".replace("\n", " ")
                log(f"summary: no error table for {row['run']}: {record['errors_status']}")
                log(traceback.format_exc())
            else:
                if table_keys is not None and tkeys != table_keys:
                    raise ValueError(f"{row['run']}: error table keyed by {tkeys}, others by "
                                     f"{table_keys}")
                table_keys = tkeys
                for name, a in tattrs.items():
                    table_attrs.setdefault(name, a)
                for axis, value in keys.items():
                    frame[axis] = value
                table_parts.append(frame)
                record["errors_status"] = "ok"
        case_rows.append(record)

    case_frame = pd.DataFrame(case_rows)
    for axis in FLOAT_AXES:
        case_frame[axis] = case_frame[axis].astype(float)
    case_frame["n_per_length"] = case_frame["n_per_length"].astype(np.int64)
    impedance = case_frame["density_ratio"] / np.sqrt(case_frame["Ca_ratio"])

    ds = _to_dataset(case_frame.drop(columns=[]), list(AXES), STRING_VARIABLES)
    ds = ds.assign_coords(impedance_ratio=ds["density_ratio"] / np.sqrt(ds["Ca_ratio"]))
    tidy = case_frame.assign(impedance_ratio=impedance)
    if table_parts:
        tables = pd.concat(table_parts, ignore_index=True)
        for axis in FLOAT_AXES:
            tables[axis] = tables[axis].astype(float)
        tables["n_per_length"] = tables["n_per_length"].astype(np.int64)
        error_ds = _to_dataset(tables, list(AXES) + table_keys, ())
        ds = xr.merge([ds, error_ds], join="outer", compat="no_conflicts")
        tidy = tidy.merge(tables, on=list(AXES), how="left")
        order = list(AXES) + table_keys
        tidy = tidy[order + [c for c in tidy.columns if c not in order]]
    else:
        table_keys = []
    _set_attributes(ds, table_attrs, margin_h, compute is not None)
    return ds, tidy


def _to_dataset(frame: pd.DataFrame, index: list[str], strings) -> xr.Dataset:
    """A frame indexed by `index` as a dense Dataset (NaN where a combination is absent)."""
    frame = frame.copy()
    for name in strings:
        if name in frame.columns:
            frame[name] = frame[name].astype(object)
    ds = frame.set_index(index).sort_index().to_xarray()
    for name in strings:
        if name in ds:
            values = np.array([v if isinstance(v, str) else "" for v in ds[name].values.ravel()],
                              dtype=object).reshape(ds[name].shape)
            ds[name] = (ds[name].dims, values)
    for name in index:
        if ds[name].dtype.kind in "OUT":
            ds[name] = ds[name].astype(str).astype(object)
    return ds


def _set_attributes(ds: xr.Dataset, table_attrs: dict, margin_h: float, have_errors: bool):
    """units and long_name on every variable (attrs do not survive the arithmetic above)."""
    for name, (long_name, units) in {**COORDINATES, **CASE_VARIABLES}.items():
        if name in ds.variables:
            ds[name].attrs.update(long_name=long_name, units=units)
    for name, attrs in table_attrs.items():
        if name in ds.variables and name not in COORDINATES and name not in CASE_VARIABLES:
            ds[name].attrs.update(attrs)
    for name, var in ds.variables.items():
        var.attrs.setdefault("long_name", name.replace("_", " "))
        var.attrs.setdefault("units", "1")
    if "plateau" in ds.coords:
        for key in ("long_name", "units"):
            if key in table_attrs.get("plateau", {}):
                ds["plateau"].attrs[key] = table_attrs["plateau"][key]
    completed = ds["completed"].values
    from .io import code_version
    ds.attrs.update({
        "title": "sphshock parameter study: plateau errors, cost and stability per case",
        "Conventions": "CF-1.10",
        "source": f"sphshock {code_version()} (sphshock.summary)",
        "history": f"{datetime.datetime.now(datetime.timezone.utc).isoformat(timespec='seconds')}"
                   " sphshock.summary",
        "dimensions_note": "layout, n_per_length, Ca_ratio, density_ratio and alpha_rho are the "
                           "grid axes; combinations that were not run are NaN",
        "margin_h": float(margin_h),
        "errors_available": int(have_errors),
        "n_cases": int(np.isfinite(completed.astype(float)).sum()),
        "n_completed": int(np.nansum(completed == 1)),
        "n_unstable": int(np.nansum(completed == 0)),
    })


# --- writing ----------------------------------------------------------------------------

def write_summary(ds: xr.Dataset, path: str | Path) -> Path:
    """Write the summary as netCDF4 (temporary file, then rename)."""
    from .io import write_netcdf
    encoding_safe = ds.copy()
    for name in STRING_VARIABLES:
        if name in encoding_safe:
            encoding_safe[name].encoding = {}
    return write_netcdf(encoding_safe, path)


def write_csv(table: pd.DataFrame, path: str | Path) -> Path:
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    fd, tmp = tempfile.mkstemp(prefix=f".{path.name}.", suffix=".tmp", dir=path.parent)
    os.close(fd)
    try:
        table.to_csv(tmp, index=False)
        os.replace(tmp, path)
    except BaseException:
        Path(tmp).unlink(missing_ok=True)
        raise
    return path


# --- command line -----------------------------------------------------------------------

def add_arguments(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("cases", type=Path,
                        help="the workflow's case table (results/cases.tsv)")
    parser.add_argument("--out", type=Path, required=True, help="summary netCDF path (.nc)")
    parser.add_argument("--csv", type=Path, help="also write the tidy table as CSV")
    parser.add_argument("--margin-h", type=float, default=4.0,
                        help="plateau margin in smoothing lengths (default 4)")


def run_from_args(args) -> int:
    cases = read_case_table(args.cases)
    ds, tidy = build_summary(cases, margin_h=args.margin_h)
    write_summary(ds, args.out)
    if args.csv:
        write_csv(tidy, args.csv)
    n, ok = ds.attrs["n_cases"], ds.attrs["n_completed"]
    print(f"sphshock summary: {n} cases ({ok} completed, {n - ok} unstable) -> {args.out}"
          + (f", {args.csv}" if args.csv else ""), file=sys.stderr)
    return 0


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(prog="python -m sphshock.summary",
                                     description="gather a study's runs into one dataset")
    add_arguments(parser)
    return run_from_args(parser.parse_args(argv))


if __name__ == "__main__":
    sys.exit(main())
