"""The accuracy study's results: per scene and alpha_rho the curves over resolution, their
fits, fronts and cheapest settings, the effect runs, the dataset and its text table."""

from __future__ import annotations

import shutil
from pathlib import Path

import numpy as np
import pandas as pd
import xarray as xr

from sphshock.analysis.selection import worst_over_table
from sphshock.analysis.work_precision import (
    cheapest_setting,
    convergence_order,
    pareto_front,
    power_law_fit,
)
from sphshock.console import command, say
from sphshock.io import add_history, read_netcdf

from .accuracy import (
    BASELINE,
    COST_VARIABLES,
    CURVE_AXES,
    MEASURES,
    SWITCHES,
    fixed_axes,
    scene_key,
)
from .grid import FLOAT_AXES, StudyError
from .summary import (
    COORDINATES,
    benchmark_record,
    build_summary,
    reference_cells_for,
    run_record,
    table_frame,
)

# --- from the study's summary to the curves --------------------------------------------------


def measure_variable(measure: str, variable: str = "rho") -> str:
    return MEASURES[measure][0].format(v=variable)


def scene_points(cases: pd.DataFrame) -> dict:
    """Each scene (layout and scheme, `scene_key`) of a case table: its layout, scheme and
    values of the fixed axes (one per scene)."""
    out = {}
    if "scheme" not in cases:
        cases = cases.assign(scheme="paper")
    for (layout, scheme), rows in cases.groupby(["layout", "scheme"], sort=False):
        point = {"layout": layout, "scheme": scheme}
        for axis in fixed_axes():
            values = rows[axis].drop_duplicates().tolist()
            if len(values) != 1:
                raise StudyError(
                    f"layout {layout} ({scheme} scheme): {len(values)} values of {axis} in "
                    "the case table; a scene of the accuracy study has one"
                )
            point[axis] = float(values[0]) if axis in FLOAT_AXES else values[0]
        out[scene_key(str(layout), str(scheme))] = point
    return out


def curves(summary: xr.Dataset, points: dict, variable: str = "rho") -> xr.Dataset:
    """Per scene (layout and scheme), alpha_rho and n_per_length: errors and cost of each case.

    `summary` is `sphshock.studies.summary.build_summary`'s dataset of the accuracy cases; `points`
    maps each scene to its layout, scheme and values of the other axes (`scene_points`).
    Errors of runs that did not complete are NaN (they stopped before the last output time).
    """
    scenes = list(points)
    out = []
    for scene in scenes:
        point = {k: v for k, v in points[scene].items() if k in summary.dims}
        part = summary[[n for n in COST_VARIABLES if n in summary]].sel(point)
        done = part["completed"] == 1
        errors = []
        for measure in MEASURES:
            name = measure_variable(measure, variable)
            if name in summary:
                errors.append(worst_over_table(summary, name, point).where(done))
            else:
                errors.append(xr.full_like(part["completed"], np.nan, dtype=float))
        part["error"] = xr.concat(errors, dim=pd.Index(list(MEASURES), name="measure"))
        out.append(part.drop_vars([c for c in part.coords if c not in (*CURVE_AXES, "measure")]))
    ds = xr.concat(out, dim=pd.Index(scenes, name="scene"), join="outer")
    ds = ds.assign_coords(
        {axis: ("scene", [points[s][axis] for s in scenes]) for axis in fixed_axes()}
    )
    return ds.transpose("scene", "alpha_rho", "n_per_length", "measure")


def add_analysis(
    ds: xr.Dataset,
    thresholds,
    target: str = "plateau_mean",
    fit_min_n: float = 0,
    cost: str = "wall_seconds",
) -> xr.Dataset:
    """Fits, Pareto fronts and the cheapest settings, added to the curves of `curves`."""
    ds = ds.copy()
    n = ds["n_per_length"].values.astype(float)
    scenes, alphas, measures = (list(ds[d].values) for d in ("scene", "alpha_rho", "measure"))
    order = np.full((len(scenes), len(alphas), len(measures)), np.nan)
    order_err, order_points = np.full_like(order, np.nan), np.zeros(order.shape, np.int64)
    exponents = {
        name: np.full((len(scenes), len(alphas), 2), np.nan)
        for name in ("wall_seconds", "cpu_seconds", "job_wall_seconds")
    }
    front = np.zeros(ds["error"].shape, dtype=np.int8)
    for s, scene in enumerate(scenes):
        for a, alpha in enumerate(alphas):
            line = ds.sel(scene=scene, alpha_rho=alpha)
            for m, measure in enumerate(measures):
                order[s, a, m], order_err[s, a, m], order_points[s, a, m] = convergence_order(
                    n, line["error"].sel(measure=measure).values, fit_min_n
                )
            for name, values in exponents.items():
                if name in line:
                    keep = (n >= fit_min_n) & (line["completed"].values == 1)
                    values[s, a, :] = power_law_fit(n[keep], line[name].values[keep])[:2]
        for m, measure in enumerate(measures):
            err = ds["error"].sel(scene=scene, measure=measure).values  # alpha x n
            time = ds[cost].sel(scene=scene).values
            front[s, :, :, m] = pareto_front(time.ravel(), err.ravel()).reshape(err.shape)
    dims3 = ("scene", "alpha_rho", "measure")
    ds["convergence_order"] = (
        dims3,
        order,
        {
            "long_name": f"fitted convergence order q of error ~ n_per_length^-q (least squares in "
            f"log-log over n_per_length >= {fit_min_n:g})",
            "units": "1",
        },
    )
    ds["convergence_order_stderr"] = (
        dims3,
        order_err,
        {"long_name": "standard error of the fitted convergence order", "units": "1"},
    )
    ds["convergence_order_points"] = (
        dims3,
        order_points,
        {"long_name": "resolutions the convergence order was fitted to", "units": "1"},
    )
    for name, values in exponents.items():
        what = {
            "wall_seconds": "solver wall time",
            "cpu_seconds": "solver CPU time",
            "job_wall_seconds": "job wall time",
        }[name]
        ds[f"cost_exponent_{name}"] = (
            ("scene", "alpha_rho"),
            values[..., 0],
            {
                "long_name": f"fitted exponent e of {what} ~ n_per_length^e (least squares in "
                f"log-log over n_per_length >= {fit_min_n:g})",
                "units": "1",
            },
        )
        ds[f"cost_exponent_{name}_stderr"] = (
            ("scene", "alpha_rho"),
            values[..., 1],
            {"long_name": f"standard error of the {what} exponent", "units": "1"},
        )
    ds["pareto"] = (
        ("scene", "alpha_rho", "n_per_length", "measure"),
        front,
        {
            "long_name": f"1: on the Pareto front of {cost} against the error (no other setting "
            "of the scene is both faster and more accurate)",
            "units": "1",
        },
    )

    thresholds = [float(t) for t in thresholds]
    names = (
        "n_per_length",
        "alpha_rho",
        "wall_seconds",
        "cpu_seconds",
        "job_wall_seconds",
        "error",
    )
    table = {name: np.full((len(scenes), len(thresholds)), np.nan) for name in names}
    for s, scene in enumerate(scenes):
        part = ds.sel(scene=scene).stack(setting=("alpha_rho", "n_per_length"))
        err = part["error"].sel(measure=target).values
        for k, threshold in enumerate(thresholds):
            best = cheapest_setting(part[cost].values, err, threshold)
            if best is None:
                continue
            table["n_per_length"][s, k] = part["n_per_length"].values[best]
            table["alpha_rho"][s, k] = part["alpha_rho"].values[best]
            table["error"][s, k] = err[best]
            for name in ("wall_seconds", "cpu_seconds", "job_wall_seconds"):
                if name in part:
                    table[name][s, k] = part[name].values[best]
    ds = ds.assign_coords(
        threshold=(
            "threshold",
            thresholds,
            {
                "long_name": f"error threshold of the cheapest-setting table ({target})",
                "units": "1",
            },
        )
    )
    for name in names:
        ds[f"cheapest_{name}"] = (
            ("scene", "threshold"),
            table[name],
            {
                "long_name": f"{name.replace('_', ' ')} of the cheapest setting (by {cost}) whose "
                f"{target} error is at most the threshold (NaN: not reached)",
                "units": "s" if name.endswith("seconds") else "1",
            },
        )
    ds.attrs.update(target_measure=target, cost_measure=cost, fit_min_n_per_length=fit_min_n)
    return ds


# --- the effect runs ---------------------------------------------------------------------------


def _table_as_summary(table: xr.Dataset) -> xr.Dataset:
    """A run's error table keyed by (time, plateau), named as in the study's summary."""
    frame, keys, numeric, strings, _ = table_frame(table)
    frame = frame.rename(columns={"n_particles": "table_n_particles"})
    return frame.set_index(keys).to_xarray()


def run_errors(
    ds: xr.Dataset, variable: str = "rho", margin_h: float = 4.0, n_cells: int | None = None
) -> dict:
    """The error measures of one completed run (worst over output times and headline
    plateaus, as for the study's cases)."""
    from sphshock.analysis.plateau_errors import error_table

    cells = reference_cells_for(ds, int(n_cells)) if n_cells else None
    table = _table_as_summary(error_table(ds, margin_h=margin_h, n_cells=cells))
    out = {}
    for measure in MEASURES:
        name = measure_variable(measure, variable)
        out[measure] = float(worst_over_table(table, name)) if name in table else np.nan
    return out


def effect_records(
    effects: pd.DataFrame,
    variable: str = "rho",
    margin_h: float = 4.0,
    n_cells: int | None = None,
    log=None,
) -> pd.DataFrame:
    """One row per effect run: its cost, status and errors, and the time ratio and error
    change against the run of the same variant and resolution with every effect on."""
    log = log or say
    rows = []
    for row in effects.to_dict("records"):
        ds = read_netcdf(row["run"])
        record = {
            "variant": str(row["variant"]),
            "n_per_length": int(row["n_per_length"]),
            "off": str(row["off"]),
        }
        record.update(run_record(ds))
        record["failure_step"] = float(ds.attrs.get("failure_step", np.nan))
        record.update(benchmark_record(row.get("benchmark", "")))
        record["effects_used"] = str(ds.attrs.get("effects_used", ""))
        record["timing_repeats"] = int(ds.attrs.get("timing_repeats", 1))
        errs = {m: np.nan for m in MEASURES}
        if record["completed"] == 1:
            try:
                errs = run_errors(ds, variable, margin_h, n_cells)
            except Exception as err:  # one bad run must not stop the rest
                log(f"accuracy: no errors for {row['run']}: {type(err).__name__}: {err}")
        record.update({f"error_{m}": v for m, v in errs.items()})
        rows.append(record)
    frame = pd.DataFrame(rows)
    if frame.empty:
        return frame
    base = frame[frame["off"] == BASELINE].set_index(["variant", "n_per_length"])
    ratios = {"time_ratio": [], "cpu_time_ratio": [], **{f"error_change_{m}": [] for m in MEASURES}}
    for row in frame.to_dict("records"):
        key = (row["variant"], row["n_per_length"])
        ref = base.loc[key] if key in base.index else None
        ok = ref is not None and row["completed"] == 1 and ref["completed"] == 1
        ratios["time_ratio"].append(row["wall_seconds"] / ref["wall_seconds"] if ok else np.nan)
        ratios["cpu_time_ratio"].append(row["cpu_seconds"] / ref["cpu_seconds"] if ok else np.nan)
        for m in MEASURES:
            ratios[f"error_change_{m}"].append(
                row[f"error_{m}"] - ref[f"error_{m}"] if ok else np.nan
            )
    return frame.assign(**ratios)


EFFECT_COLUMNS = {
    "completed": COST_VARIABLES["completed"],
    "failure_time": ("time at which the run became unstable (NaN: it completed)", "1"),
    "failure_step": ("step at which the run became unstable (NaN: it completed)", "1"),
    "failure_criterion": ("stability criterion that failed (empty: it completed)", ""),
    "effects_used": ("effects the kernel computed", ""),
    "timing_repeats": (
        "runs made; the one kept (its times here) had the smallest solver CPU "
        "time (the job's benchmark covers them all)",
        "1",
    ),
    "wall_seconds": COST_VARIABLES["wall_seconds"],
    "cpu_seconds": COST_VARIABLES["cpu_seconds"],
    "job_wall_seconds": COST_VARIABLES["job_wall_seconds"],
    "job_cpu_seconds": COST_VARIABLES["job_cpu_seconds"],
    "job_max_rss_mb": COST_VARIABLES["job_max_rss_mb"],
    "particle_steps_per_second": COST_VARIABLES["particle_steps_per_second"],
    "n_steps": COST_VARIABLES["n_steps"],
    "time_ratio": (
        "solver wall time over that of the run with every effect on (< 1: the effect costs time)",
        "1",
    ),
    "cpu_time_ratio": (
        "solver CPU time over that of the run with every effect on (less "
        "sensitive than wall time to other load on the machine)",
        "1",
    ),
}


def effects_dataset(records: pd.DataFrame) -> xr.Dataset:
    """The effect records over (variant, effect_n_per_length, off), names prefixed effect_."""
    if records.empty:
        return xr.Dataset()
    frame = records.rename(columns={"n_per_length": "effect_n_per_length"})
    frame = frame.set_index(["variant", "effect_n_per_length", "off"])
    data = {}
    for name, (long_name, units) in EFFECT_COLUMNS.items():
        data[f"effect_{name}"] = (frame[name], long_name, units)
    errors = xr.concat(
        [frame[f"error_{m}"].to_xarray() for m in MEASURES],
        dim=pd.Index(list(MEASURES), name="measure"),
    )
    changes = xr.concat(
        [frame[f"error_change_{m}"].to_xarray() for m in MEASURES],
        dim=pd.Index(list(MEASURES), name="measure"),
    )
    ds = xr.Dataset({name: column.to_xarray() for name, (column, _, _) in data.items()})
    for name, (_, long_name, units) in data.items():
        if ds[name].dtype.kind == "O" or units == "":
            values = np.array(
                [v if isinstance(v, str) else "" for v in ds[name].values.ravel()], dtype=object
            ).reshape(ds[name].shape)
            ds[name] = (ds[name].dims, values)
        ds[name].attrs.update(long_name=long_name, units=units)
    ds["effect_error"] = errors
    ds["effect_error"].attrs.update(
        long_name="error measure of the effect run (NaN: unstable)", units="1"
    )
    ds["effect_error_change"] = changes
    ds["effect_error_change"].attrs.update(
        long_name="error with the effect off minus with every effect on (> 0: the effect "
        "saves that much error)",
        units="1",
    )
    order = [BASELINE, *[s for s in SWITCHES if s in ds["off"].values]]
    order += [s for s in ds["off"].values if s not in order]
    return ds.sel(off=order)


def timed_runs(run, repeats: int, out) -> Path:
    """A run timed `repeats` times, the fastest kept (`keep_fastest`) as `out`: `run(path)`
    writes one run to ``OUT.runs/K.nc`` (K = 1 .. repeats); that directory is removed after."""
    out = Path(out)
    runs = Path(f"{out}.runs")
    shutil.rmtree(runs, ignore_errors=True)
    runs.mkdir(parents=True)
    for k in range(1, repeats + 1):
        run(runs / f"{k}.nc")
    kept = keep_fastest(sorted(runs.glob("*.nc")), out)
    shutil.rmtree(runs)
    return kept


def keep_fastest(runs, out) -> Path:
    """Of several runs of one scene, keep the one with the smallest solver CPU time as `out`
    (its attributes say how many were made and every run's times); delete the others.

    The effect study times each run several times: on a shared machine one timing of a
    short run can be off by a factor of two.
    """
    from sphshock.io import read_attributes, write_netcdf

    runs = [Path(r) for r in runs]
    if not runs:
        raise ValueError("no runs given")
    times = []
    for run in runs:
        attrs = read_attributes(run)
        times.append(
            (float(attrs.get("cpu_seconds", np.inf)), float(attrs.get("wall_seconds", np.inf)))
        )
    best = min(range(len(runs)), key=lambda k: times[k][0])
    ds = read_netcdf(runs[best])
    ds.attrs = add_history(ds.attrs, command("sphshock accuracy keep-fastest"))
    ds.attrs.update(
        timing_repeats=len(runs),
        timing_note=f"the fastest (by solver CPU time) of {len(runs)} runs; CPU s: "
        + ", ".join(f"{c:.4g}" for c, _ in times)
        + "; wall s: "
        + ", ".join(f"{w:.4g}" for _, w in times),
    )
    for var in ds.variables.values():
        var.encoding = {}
    write_netcdf(ds, out)
    for run in runs:
        run.unlink(missing_ok=True)
    return Path(out)


# --- the summary --------------------------------------------------------------------------------


def build(
    cases: pd.DataFrame,
    effects: pd.DataFrame | None,
    *,
    thresholds,
    variable: str = "rho",
    target: str = "plateau_mean",
    fit_min_n: float = 0,
    cost: str = "wall_seconds",
    margin_h: float = 4.0,
    reference_cells: int | None = None,
    log=None,
) -> tuple[xr.Dataset, pd.DataFrame]:
    """The accuracy-cost dataset from the accuracy case table and the effect-run table."""
    log = log or say
    summary, tidy = build_summary(
        cases, margin_h=margin_h, reference_cells=reference_cells, log=log
    )
    ds = add_analysis(
        curves(summary, scene_points(cases), variable), thresholds, target, fit_min_n, cost
    )
    if effects is not None and len(effects):
        eff = effects_dataset(effect_records(effects, variable, margin_h, reference_cells, log))
        ds = xr.merge([ds, eff], combine_attrs="drop_conflicts")
    return finish(ds, variable, target, margin_h, summary), tidy


def finish(
    ds: xr.Dataset, variable: str, target: str, margin_h: float, summary: xr.Dataset | None = None
) -> xr.Dataset:
    from sphshock.io import file_attributes

    for name, (long_name, units) in COST_VARIABLES.items():
        if name in ds:
            ds[name].attrs.update(long_name=long_name, units=units)
    ds["error"].attrs.update(
        long_name="error of the case against the exact solution, by measure (plateau: worst "
        "over the output times and the headline plateaus; NaN: not completed)",
        units="1",
    )
    ds["measure"].attrs.update(
        long_name="error measure: "
        + "; ".join(
            f"{m}: {MEASURES[m][1].format(v=variable)} ({measure_variable(m, variable)})"
            for m in MEASURES
        ),
        units="",
    )
    coords = {
        "scene": "layout of the workflow config (its scene and layers), with the scheme unless "
        "it is the paper's",
        "alpha_rho": "strength alpha_rho of the dissipative mass flux, eq. (23)",
        "n_per_length": "particles per unit length, eq. (18)",
        "variant": "variant of the effect study's scene (its overrides in the config)",
        "effect_n_per_length": "particles per unit length of the effect runs",
        "off": f"the effect switched off ({BASELINE}: every effect on)",
    }
    coords.update(
        {axis: COORDINATES.get(axis, (axis.replace("_", " "),))[0] for axis in fixed_axes()}
    )
    for name, long_name in coords.items():
        if name in ds.variables:
            ds[name].attrs.update(
                long_name=long_name, units="" if ds[name].dtype.kind in "OUS" else "1"
            )
    for var in ds.variables.values():
        var.attrs.setdefault("long_name", "")
        var.attrs.setdefault("units", "1")
    total_wall = (
        float(np.nansum(ds["job_wall_seconds"].values)) if "job_wall_seconds" in ds else np.nan
    )
    if "effect_job_wall_seconds" in ds:
        total_wall += float(np.nansum(ds["effect_job_wall_seconds"].values))
    ds.attrs = {
        **file_attributes(
            "sphshock accuracy and cost: work-precision, convergence, cost of each effect",
            "sphshock accuracy summarize",
            command("sphshock accuracy summarize"),
        ),
        "variable": variable,
        "target_measure": target,
        "cost_measure": ds.attrs.get("cost_measure", "wall_seconds"),
        "fit_min_n_per_length": float(ds.attrs.get("fit_min_n_per_length", 0)),
        "margin_h": float(margin_h),
        "output_times": ", ".join(f"{t:g}" for t in summary["time"].values if t > 0)
        if summary is not None and "time" in summary.dims
        else "",
        "sum_of_job_wall_seconds": total_wall,
        "timing_note": "times from one machine; shared machines inflate them: compare ratios "
        "measured side by side",
    }
    return ds
