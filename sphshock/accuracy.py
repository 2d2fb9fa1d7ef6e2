"""What accuracy costs in time: work-precision, convergence orders, cost scaling, effects.

The accuracy study (``accuracy:`` in the workflow config, ``snakemake -j2 accuracy_cost``)
runs chosen layouts (scenes) over a resolution axis, with the time step following the
smoothing length through the CFL factor and alpha_rho on a few values, and answers
"what does an error of 0.5 % cost":

- **Work-precision.** Per case the plateau error (mean and largest relative error of
  ``variable`` on the headline plateaus, worst over the output times; the same measure as
  `sphshock.summary_figures.worst_over_table`), the whole-profile L1 error and the interface
  oscillation (all from `sphshock.errors.error_table` against the exact solution), against
  the solver's wall time of the time loop. One curve per scene and alpha_rho; per curve the
  fitted convergence order q (error ~ n^-q, least squares in log-log over
  n >= ``fit_min_n_per_length``); per scene and measure the Pareto front (no other setting
  is both faster and more accurate).
- **Cost.** Wall time against n_per_length with the fitted exponent (about 2 at a fixed
  end time: N particles x N steps), the job's wall, CPU and memory from Snakemake's
  ``benchmark:`` files and the run's own counters (particle-steps per second, steps).
- **The cheapest setting** per scene that reaches each error threshold (or "not reached").
- **The cost of each effect.** One layout at a few resolutions, each of variable_h,
  viscosity and mass_flux switched off in turn (``variants`` may change the scene, e.g. a
  weaker impact where the run without viscosity stays stable): the time each saves and
  the error it costs or saves. A run that becomes unstable is recorded as such (its
  time, step and criterion), not hidden.

Runs of the resolution grid are ordinary cases (`sphshock.study.Case`, made by the
workflow's ``simulate`` rule under ``results/runs/``); the effect runs, whose switches a
case path does not encode, have paths of their own under ``results/accuracy/effects/``.
Everything is written to ``results/accuracy_cost.nc`` (the numbers behind every figure)
and a text table. Timings depend on the machine and its load: compare ratios measured
side by side. Run as ``python -m sphshock.accuracy {summarize,figures,table} ...``.
"""

from __future__ import annotations

import argparse
import datetime
import json
import math
import shlex
import sys
from dataclasses import dataclass
from pathlib import Path

import numpy as np
import pandas as pd
import xarray as xr

from .io import read_netcdf, write_csv, write_text
from .scene import SceneError
from .study import (AXES, FLOAT_AXES, Case, Study, StudyError, digest,
                    override_arguments, write_table)
from .summary import (CASE_VARIABLES, COORDINATES, benchmark_record, build_summary,
                      read_case_table, reference_cells_for, run_record, table_frame,
                      write_summary)
from .summary_figures import worst_over_table

# the axes along a curve; every other axis of a case has one value per scene (layout)
CURVE_AXES = ("n_per_length", "alpha_rho")

SWITCHES = ("variable_h", "viscosity", "mass_flux")
BASELINE = "none"                       # the effect run with every switch of the study on
EFFECTS_DIR = "results/accuracy/effects"
EFFECTS_LOG_DIR = "logs/accuracy/effects"
EFFECTS_BENCHMARK_DIR = "results/benchmarks/accuracy/effects"

# measure -> (error-table variable, with {v} the variable; description)
MEASURES = {
    "plateau_mean": ("{v}_mean_rel_error", "mean relative error of {v} on the plateau"),
    "plateau_max": ("{v}_max_rel_error", "largest relative error of {v} on the plateau"),
    "l1": ("l1_{v}", "L1 error of the whole {v} profile"),
    "oscillation": ("oscillation", "largest |p - p_exact| near an interface, relative"),
}
WORK_PRECISION_MEASURES = ("plateau_mean", "plateau_max", "l1", "oscillation")
# the cost and status variables of a case, described as in the study's summary
COST_VARIABLES = {name: CASE_VARIABLES[name] for name in (
    "wall_seconds", "cpu_seconds", "job_wall_seconds", "job_cpu_seconds", "job_max_rss_mb",
    "peak_rss_mb", "particle_steps_per_second", "n_steps", "n_particles", "dt", "completed")}


# --- the study --------------------------------------------------------------------------

@dataclass(frozen=True)
class EffectCase:
    """One run of the effect study: a variant of the effect layout, a resolution, and the
    effect switched off (`BASELINE`: none)."""
    variant: str
    n_per_length: int
    off: str

    @property
    def stem(self) -> str:
        return f"variant~{self.variant}/n_per_length~{self.n_per_length}/off~{self.off}"

    @property
    def run_path(self) -> str:
        return f"{EFFECTS_DIR}/{self.stem}.nc"

    @property
    def log_path(self) -> str:
        return f"{EFFECTS_LOG_DIR}/{self.stem}.log"

    @property
    def benchmark_path(self) -> str:
        return f"{EFFECTS_BENCHMARK_DIR}/{self.stem}.tsv"


def effect_path_pattern(directory: str = EFFECTS_DIR, suffix: str = ".nc") -> str:
    return f"{directory}/variant~{{variant}}/n_per_length~{{n_per_length}}/off~{{off}}{suffix}"


class AccuracyStudy(Study):
    """The cases of the config's ``accuracy`` block: its grids, expanded as the study's.

    Differences from `Study`: a layout need not have a layer of the inner material beta
    (``homogeneous`` is a single-material target), and each layout must have one value
    of every axis but n_per_length and alpha_rho (one material pair: Ca ratio, impedance
    ratio), so that a layout is one scene of the work-precision figure.
    """

    def __init__(self, config: dict, workdir: str | Path = "."):
        if not config.get("accuracy"):
            raise StudyError("the config has no accuracy block")
        self.block = config["accuracy"]
        super().__init__({**config, "grids": self.block["grids"]}, workdir)
        problems = []
        for layout in self.scenes:
            for axis in fixed_axes():
                values = {getattr(c, axis) for c in self.select(layout=layout)}
                if len(values) > 1:
                    problems.append(f"accuracy.grids: layout {layout} has {len(values)} values of "
                                    f"{axis}; give it one (define another layout for another)")
        effects = self.block.get("effects")
        if effects and effects["layout"] not in self.scenes:
            problems.append(f"accuracy.effects.layout: {effects['layout']!r} is not a layout of "
                            f"the accuracy grids ({', '.join(self.scenes)})")
        if problems:
            raise StudyError("; ".join(problems))

    def check_scenes(self) -> None:
        problems = []
        for layout, n in sorted({(c.layout, c.n_per_length) for c in self.cases}):
            case = next(c for c in self.cases if (c.layout, c.n_per_length) == (layout, n))
            try:
                self.scene(case)
            except SceneError as err:
                problems.append(f"layouts.{layout} at n_per_length {n}: {err}")
        if problems:
            raise StudyError("; ".join(problems))

    @property
    def scenes(self) -> list[str]:
        """The layouts of the study, in the order of the config."""
        used = {c.layout for c in self.cases}
        return [name for name in self.layouts if name in used]

    def fixed_values(self, layout: str) -> dict:
        """The values of the axes that do not vary along a curve (Ca ratio, ...)."""
        case = self.select(layout=layout)[0]
        return {axis: getattr(case, axis) for axis in fixed_axes()}

    # --- the effect runs ---------------------------------------------------------------
    def effect_cases(self) -> list[EffectCase]:
        spec = self.block.get("effects")
        if not spec:
            return []
        return [EffectCase(variant, int(n), off)
                for variant in spec["variants"] for n in spec["n_per_length"]
                for off in (BASELINE, *spec["switches"])]

    def effect_base_case(self, n_per_length: int) -> Case:
        spec = self.block["effects"]
        return Case(layout=spec["layout"], n_per_length=int(n_per_length),
                    alpha_rho=float(spec["alpha_rho"]), **self.fixed_values(spec["layout"]))

    def effect_from_wildcards(self, wildcards) -> EffectCase:
        wanted = EffectCase(str(wildcards["variant"]), int(wildcards["n_per_length"]),
                            str(wildcards["off"]))
        if wanted not in self.effect_cases():
            raise StudyError(f"{wanted.stem}: not an effect run of the accuracy block")
        return wanted

    def effect_overrides(self, effect: EffectCase) -> dict:
        """The case's overrides, then the variant's, then every switch of the study ``on``
        but ``effects.<off> = off`` (the baseline, off = none, has them all on)."""
        spec = self.block["effects"]
        out = self.overrides(self.effect_base_case(effect.n_per_length))
        out.update(spec["variants"][effect.variant] or {})
        for switch in spec["switches"]:
            out[f"effects.{switch}"] = "off" if switch == effect.off else "on"
        return out

    def effect_shell_arguments(self, effect: EffectCase) -> str:
        return shlex.join(override_arguments(self.effect_overrides(effect)))

    def effect_repeats(self) -> int:
        return int((self.block.get("effects") or {}).get("repeats", 1))

    def effect_scene_source(self) -> str:
        return self.scene_source(self.block["effects"]["layout"])

    def write_effect_table(self, path: str | Path, log: str | Path | None = None) -> Path:
        """The effect runs as a tab-separated table (variant, n_per_length, off, paths)."""
        rows = [{"variant": e.variant, "n_per_length": e.n_per_length, "off": e.off,
                 "run": e.run_path, "benchmark": e.benchmark_path, "log": e.log_path,
                 "overrides": json.dumps(self.effect_overrides(e))}
                for e in self.effect_cases()]
        return write_table(rows, path, log, "effect runs", columns=[
            "variant", "n_per_length", "off", "run", "benchmark", "log", "overrides"])

    def summary_arguments(self, margin_h: float = 4.0) -> str:
        """The options of ``python -m sphshock.accuracy summarize`` from the block."""
        block = self.block
        words = ["--thresholds", *(repr(float(t)) for t in block.get("thresholds",
                                                                       [0.01, 0.005, 0.001]))]
        for key, flag in (("variable", "--variable"), ("target", "--target"),
                          ("fit_min_n_per_length", "--fit-min-n"), ("cost", "--cost"),
                          ("reference_cells", "--reference-cells")):
            if block.get(key) is not None:
                words += [flag, str(block[key])]
        return " ".join(words + ["--margin-h", repr(float(margin_h))])

    def effects_digest(self) -> str:
        return digest([[e.stem, self.effect_overrides(e)] for e in self.effect_cases()])


# --- fits, fronts, the cheapest setting -------------------------------------------------------

def power_law_fit(x, y) -> tuple[float, float, int]:
    """Slope k of log y = a + k log x by least squares over the finite positive points:
    (k, its standard error, number of points); NaN where fewer than two points (stderr
    NaN with two)."""
    x, y = np.asarray(x, float), np.asarray(y, float)
    ok = np.isfinite(x) & np.isfinite(y) & (x > 0) & (y > 0)
    count = int(ok.sum())
    if count < 2:
        return np.nan, np.nan, count
    lx, ly = np.log(x[ok]), np.log(y[ok])
    if np.ptp(lx) == 0:
        return np.nan, np.nan, count
    slope, intercept = np.polyfit(lx, ly, 1)
    if count < 3:
        return float(slope), np.nan, count
    residual = ly - (intercept + slope * lx)
    stderr = math.sqrt(float(np.sum(residual ** 2)) / (count - 2)
                       / float(np.sum((lx - lx.mean()) ** 2)))
    return float(slope), stderr, count


def convergence_order(n_per_length, error, min_n: float = 0) -> tuple[float, float, int]:
    """The order q of error ~ n^-q fitted over n >= min_n: (q, stderr, points)."""
    n = np.asarray(n_per_length, float)
    keep = n >= min_n
    slope, stderr, count = power_law_fit(n[keep], np.asarray(error, float)[keep])
    return -slope, stderr, count


def pareto_front(cost, error) -> np.ndarray:
    """True for the points no other point beats: none is at most as costly and at most as
    wrong, and better in one. Points with a NaN are never on the front."""
    cost, error = np.asarray(cost, float), np.asarray(error, float)
    ok = np.isfinite(cost) & np.isfinite(error)
    front = np.zeros(cost.shape, dtype=bool)
    best = np.inf
    index = np.flatnonzero(ok)
    for i in index[np.lexsort((error[index], cost[index]))]:
        if error[i] < best:
            front[i] = True
            best = error[i]
    return front


def cheapest_setting(cost, error, threshold: float) -> int | None:
    """Index of the least costly point whose error is at most `threshold` (None: none is)."""
    cost, error = np.asarray(cost, float), np.asarray(error, float)
    ok = np.isfinite(cost) & np.isfinite(error) & (error <= threshold)
    if not ok.any():
        return None
    index = np.flatnonzero(ok)
    return int(index[np.lexsort((error[index], cost[index]))[0]])


# --- from the study's summary to the curves --------------------------------------------------

def measure_variable(measure: str, variable: str = "rho") -> str:
    return MEASURES[measure][0].format(v=variable)


def fixed_axes() -> list[str]:
    """The case axes other than the layout and the curve axes."""
    return [a for a in AXES if a != "layout" and a not in CURVE_AXES]


def scene_points(cases: pd.DataFrame) -> dict:
    """Each layout of a case table and its values of the fixed axes (one per layout)."""
    out = {}
    for layout, rows in cases.groupby("layout", sort=False):
        point = {}
        for axis in fixed_axes():
            values = rows[axis].drop_duplicates().tolist()
            if len(values) != 1:
                raise StudyError(f"layout {layout}: {len(values)} values of {axis} in the case "
                                 "table; a scene of the accuracy study has one")
            point[axis] = float(values[0]) if axis in FLOAT_AXES else values[0]
        out[str(layout)] = point
    return out


def curves(summary: xr.Dataset, points: dict, variable: str = "rho") -> xr.Dataset:
    """Per scene (layout), alpha_rho and n_per_length: errors and cost of each case.

    `summary` is `sphshock.summary.build_summary`'s dataset of the accuracy cases; `points`
    maps each layout to its values of the other axes (`scene_points`). Errors of runs that
    did not complete are NaN (they stopped before the last output time).
    """
    scenes = list(points)
    out = []
    for layout in scenes:
        point = {"layout": layout, **points[layout]}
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
    ds = ds.assign_coords({axis: ("scene", [points[s][axis] for s in scenes])
                           for axis in fixed_axes()})
    return ds.transpose("scene", "alpha_rho", "n_per_length", "measure")


def add_analysis(ds: xr.Dataset, thresholds, target: str = "plateau_mean",
                 fit_min_n: float = 0, cost: str = "wall_seconds") -> xr.Dataset:
    """Fits, Pareto fronts and the cheapest settings, added to the curves of `curves`."""
    ds = ds.copy()
    n = ds["n_per_length"].values.astype(float)
    scenes, alphas, measures = (list(ds[d].values) for d in ("scene", "alpha_rho", "measure"))
    order = np.full((len(scenes), len(alphas), len(measures)), np.nan)
    order_err, order_points = np.full_like(order, np.nan), np.zeros(order.shape, np.int64)
    exponents = {name: np.full((len(scenes), len(alphas), 2), np.nan)
                 for name in ("wall_seconds", "cpu_seconds", "job_wall_seconds")}
    front = np.zeros(ds["error"].shape, dtype=np.int8)
    for s, scene in enumerate(scenes):
        for a, alpha in enumerate(alphas):
            line = ds.sel(scene=scene, alpha_rho=alpha)
            for m, measure in enumerate(measures):
                order[s, a, m], order_err[s, a, m], order_points[s, a, m] = convergence_order(
                    n, line["error"].sel(measure=measure).values, fit_min_n)
            for name, values in exponents.items():
                if name in line:
                    keep = (n >= fit_min_n) & (line["completed"].values == 1)
                    values[s, a, :] = power_law_fit(n[keep], line[name].values[keep])[:2]
        for m, measure in enumerate(measures):
            err = ds["error"].sel(scene=scene, measure=measure).values      # alpha x n
            time = ds[cost].sel(scene=scene).values
            front[s, :, :, m] = pareto_front(time.ravel(), err.ravel()).reshape(err.shape)
    dims3 = ("scene", "alpha_rho", "measure")
    ds["convergence_order"] = (dims3, order, {
        "long_name": f"fitted convergence order q of error ~ n_per_length^-q (least squares in "
                     f"log-log over n_per_length >= {fit_min_n:g})", "units": "1"})
    ds["convergence_order_stderr"] = (dims3, order_err, {
        "long_name": "standard error of the fitted convergence order", "units": "1"})
    ds["convergence_order_points"] = (dims3, order_points, {
        "long_name": "resolutions the convergence order was fitted to", "units": "1"})
    for name, values in exponents.items():
        what = {"wall_seconds": "solver wall time", "cpu_seconds": "solver CPU time",
                "job_wall_seconds": "job wall time"}[name]
        ds[f"cost_exponent_{name}"] = (("scene", "alpha_rho"), values[..., 0], {
            "long_name": f"fitted exponent e of {what} ~ n_per_length^e (least squares in "
                         f"log-log over n_per_length >= {fit_min_n:g})", "units": "1"})
        ds[f"cost_exponent_{name}_stderr"] = (("scene", "alpha_rho"), values[..., 1], {
            "long_name": f"standard error of the {what} exponent", "units": "1"})
    ds["pareto"] = (("scene", "alpha_rho", "n_per_length", "measure"), front, {
        "long_name": f"1: on the Pareto front of {cost} against the error (no other setting "
                     "of the scene is both faster and more accurate)", "units": "1"})

    thresholds = [float(t) for t in thresholds]
    names = ("n_per_length", "alpha_rho", "wall_seconds", "cpu_seconds", "job_wall_seconds",
             "error")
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
    ds = ds.assign_coords(threshold=("threshold", thresholds, {
        "long_name": f"error threshold of the cheapest-setting table ({target})", "units": "1"}))
    for name in names:
        ds[f"cheapest_{name}"] = (("scene", "threshold"), table[name], {
            "long_name": f"{name.replace('_', ' ')} of the cheapest setting (by {cost}) whose "
                         f"{target} error is at most the threshold (NaN: not reached)",
            "units": "s" if name.endswith("seconds") else "1"})
    ds.attrs.update(target_measure=target, cost_measure=cost, fit_min_n_per_length=fit_min_n)
    return ds


# --- the effect runs ---------------------------------------------------------------------------

def _table_as_summary(table: xr.Dataset) -> xr.Dataset:
    """A run's error table keyed by (time, plateau), named as in the study's summary."""
    frame, keys, numeric, strings, _ = table_frame(table)
    frame = frame.rename(columns={"n_particles": "table_n_particles"})
    return frame.set_index(keys).to_xarray()


def run_errors(ds: xr.Dataset, variable: str = "rho", margin_h: float = 4.0,
               n_cells: int | None = None) -> dict:
    """The error measures of one completed run (worst over output times and headline
    plateaus, as for the study's cases)."""
    from .errors import error_table
    cells = reference_cells_for(ds, int(n_cells)) if n_cells else None
    table = _table_as_summary(error_table(ds, margin_h=margin_h, n_cells=cells))
    out = {}
    for measure in MEASURES:
        name = measure_variable(measure, variable)
        out[measure] = float(worst_over_table(table, name)) if name in table else np.nan
    return out


def effect_records(effects: pd.DataFrame, variable: str = "rho", margin_h: float = 4.0,
                   n_cells: int | None = None, log=None) -> pd.DataFrame:
    """One row per effect run: its cost, status and errors, and the time ratio and error
    change against the run of the same variant and resolution with every effect on."""
    log = log or (lambda line: print(line, file=sys.stderr))
    rows = []
    for row in effects.to_dict("records"):
        ds = read_netcdf(row["run"])
        record = {"variant": str(row["variant"]), "n_per_length": int(row["n_per_length"]),
                  "off": str(row["off"])}
        record.update(run_record(ds))
        record["failure_step"] = float(ds.attrs.get("failure_step", np.nan))
        record.update(benchmark_record(row.get("benchmark", "")))
        record["effects_used"] = str(ds.attrs.get("effects_used", ""))
        record["timing_repeats"] = int(ds.attrs.get("timing_repeats", 1))
        errs = {m: np.nan for m in MEASURES}
        if record["completed"] == 1:
            try:
                errs = run_errors(ds, variable, margin_h, n_cells)
            except Exception as err:                     # one bad run must not stop the rest
                log(f"accuracy: no errors for {row['run']}: {type(err).__name__}: {err}")
        record.update({f"error_{m}": v for m, v in errs.items()})
        rows.append(record)
    frame = pd.DataFrame(rows)
    if frame.empty:
        return frame
    base = frame[frame["off"] == BASELINE].set_index(["variant", "n_per_length"])
    ratios = {"time_ratio": [], "cpu_time_ratio": [],
              **{f"error_change_{m}": [] for m in MEASURES}}
    for row in frame.to_dict("records"):
        key = (row["variant"], row["n_per_length"])
        ref = base.loc[key] if key in base.index else None
        ok = ref is not None and row["completed"] == 1 and ref["completed"] == 1
        ratios["time_ratio"].append(row["wall_seconds"] / ref["wall_seconds"] if ok else np.nan)
        ratios["cpu_time_ratio"].append(row["cpu_seconds"] / ref["cpu_seconds"] if ok
                                        else np.nan)
        for m in MEASURES:
            ratios[f"error_change_{m}"].append(
                row[f"error_{m}"] - ref[f"error_{m}"] if ok else np.nan)
    return frame.assign(**ratios)


EFFECT_COLUMNS = {
    "completed": COST_VARIABLES["completed"],
    "failure_time": ("time at which the run became unstable (NaN: it completed)", "1"),
    "failure_step": ("step at which the run became unstable (NaN: it completed)", "1"),
    "failure_criterion": ("stability criterion that failed (empty: it completed)", ""),
    "effects_used": ("effects the kernel computed", ""),
    "timing_repeats": ("runs made; the one kept (its times here) had the smallest solver CPU "
                       "time (the job's benchmark covers them all)", "1"),
    "wall_seconds": COST_VARIABLES["wall_seconds"],
    "cpu_seconds": COST_VARIABLES["cpu_seconds"],
    "job_wall_seconds": COST_VARIABLES["job_wall_seconds"],
    "job_cpu_seconds": COST_VARIABLES["job_cpu_seconds"],
    "job_max_rss_mb": COST_VARIABLES["job_max_rss_mb"],
    "particle_steps_per_second": COST_VARIABLES["particle_steps_per_second"],
    "n_steps": COST_VARIABLES["n_steps"],
    "time_ratio": ("solver wall time over that of the run with every effect on (< 1: the "
                   "effect costs time)", "1"),
    "cpu_time_ratio": ("solver CPU time over that of the run with every effect on (less "
                       "sensitive than wall time to other load on the machine)", "1"),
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
    errors = xr.concat([frame[f"error_{m}"].to_xarray() for m in MEASURES],
                       dim=pd.Index(list(MEASURES), name="measure"))
    changes = xr.concat([frame[f"error_change_{m}"].to_xarray() for m in MEASURES],
                        dim=pd.Index(list(MEASURES), name="measure"))
    ds = xr.Dataset({name: column.to_xarray() for name, (column, _, _) in data.items()})
    for name, (_, long_name, units) in data.items():
        if ds[name].dtype.kind == "O" or units == "":
            values = np.array([v if isinstance(v, str) else "" for v in ds[name].values.ravel()],
                              dtype=object).reshape(ds[name].shape)
            ds[name] = (ds[name].dims, values)
        ds[name].attrs.update(long_name=long_name, units=units)
    ds["effect_error"] = errors
    ds["effect_error"].attrs.update(long_name="error measure of the effect run (NaN: unstable)",
                                    units="1")
    ds["effect_error_change"] = changes
    ds["effect_error_change"].attrs.update(
        long_name="error with the effect off minus with every effect on (> 0: the effect "
                  "saves that much error)", units="1")
    order = [BASELINE, *[s for s in SWITCHES if s in ds["off"].values]]
    order += [s for s in ds["off"].values if s not in order]
    return ds.sel(off=order)


def keep_fastest(runs, out) -> Path:
    """Of several runs of one scene, keep the one with the smallest solver CPU time as `out`
    (its attributes say how many were made and every run's times); delete the others.

    The effect study times each run several times: on a shared machine one timing of a
    short run can be off by a factor of two.
    """
    from .io import write_netcdf
    runs = [Path(r) for r in runs]
    if not runs:
        raise ValueError("no runs given")
    times = []
    for run in runs:
        with xr.open_dataset(run, engine="netcdf4") as ds:
            times.append((float(ds.attrs.get("cpu_seconds", np.inf)),
                          float(ds.attrs.get("wall_seconds", np.inf))))
    best = min(range(len(runs)), key=lambda k: times[k][0])
    ds = read_netcdf(runs[best])
    ds.attrs.update(
        timing_repeats=len(runs),
        timing_note=f"the fastest (by solver CPU time) of {len(runs)} runs; CPU s: "
                    + ", ".join(f"{c:.4g}" for c, _ in times) + "; wall s: "
                    + ", ".join(f"{w:.4g}" for _, w in times))
    for var in ds.variables.values():
        var.encoding = {}
    write_netcdf(ds, out)
    for run in runs:
        run.unlink(missing_ok=True)
    return Path(out)


# --- the summary --------------------------------------------------------------------------------

def build(cases: pd.DataFrame, effects: pd.DataFrame | None, *, thresholds,
          variable: str = "rho", target: str = "plateau_mean", fit_min_n: float = 0,
          cost: str = "wall_seconds", margin_h: float = 4.0,
          reference_cells: int | None = None, log=None) -> tuple[xr.Dataset, pd.DataFrame]:
    """The accuracy-cost dataset from the accuracy case table and the effect-run table."""
    log = log or (lambda line: print(line, file=sys.stderr))
    summary, tidy = build_summary(cases, margin_h=margin_h, reference_cells=reference_cells,
                                  log=log)
    ds = add_analysis(curves(summary, scene_points(cases), variable), thresholds, target,
                      fit_min_n, cost)
    if effects is not None and len(effects):
        eff = effects_dataset(effect_records(effects, variable, margin_h, reference_cells, log))
        ds = xr.merge([ds, eff], combine_attrs="drop_conflicts")
    return finish(ds, variable, target, margin_h, summary), tidy


def finish(ds: xr.Dataset, variable: str, target: str, margin_h: float,
           summary: xr.Dataset | None = None) -> xr.Dataset:
    from .io import code_version
    for name, (long_name, units) in COST_VARIABLES.items():
        if name in ds:
            ds[name].attrs.update(long_name=long_name, units=units)
    ds["error"].attrs.update(
        long_name="error of the case against the exact solution, by measure (plateau: worst "
                  "over the output times and the headline plateaus; NaN: not completed)",
        units="1")
    ds["measure"].attrs.update(
        long_name="error measure: " + "; ".join(
            f"{m}: {MEASURES[m][1].format(v=variable)} ({measure_variable(m, variable)})"
            for m in MEASURES), units="")
    coords = {"scene": "layout of the workflow config (its scene and layers)",
              "alpha_rho": "strength alpha_rho of the dissipative mass flux, eq. (23)",
              "n_per_length": "particles per unit length, eq. (18)",
              "variant": "variant of the effect study's scene (its overrides in the config)",
              "effect_n_per_length": "particles per unit length of the effect runs",
              "off": f"the effect switched off ({BASELINE}: every effect on)"}
    coords.update({axis: COORDINATES.get(axis, (axis.replace("_", " "),))[0]
                   for axis in fixed_axes()})
    for name, long_name in coords.items():
        if name in ds.variables:
            ds[name].attrs.update(long_name=long_name, units="" if ds[name].dtype.kind in "OUS"
                                  else "1")
    for var in ds.variables.values():
        var.attrs.setdefault("long_name", "")
        var.attrs.setdefault("units", "1")
    total_wall = float(np.nansum(ds["job_wall_seconds"].values)) if "job_wall_seconds" in ds \
        else np.nan
    if "effect_job_wall_seconds" in ds:
        total_wall += float(np.nansum(ds["effect_job_wall_seconds"].values))
    ds.attrs = {
        "title": "sphshock accuracy and cost: work-precision, convergence, cost of each effect",
        "Conventions": "CF-1.10",
        "source": f"sphshock {code_version()} (sphshock.accuracy)",
        "history": f"{datetime.datetime.now(datetime.timezone.utc).isoformat(timespec='seconds')}"
                   " sphshock.accuracy",
        "variable": variable, "target_measure": target,
        "cost_measure": ds.attrs.get("cost_measure", "wall_seconds"),
        "fit_min_n_per_length": float(ds.attrs.get("fit_min_n_per_length", 0)),
        "margin_h": float(margin_h),
        "output_times": ", ".join(f"{t:g}" for t in summary["time"].values if t > 0)
        if summary is not None and "time" in summary.dims else "",
        "sum_of_job_wall_seconds": total_wall,
        "timing_note": "times from one machine; shared machines inflate them: compare ratios "
                       "measured side by side",
    }
    return ds


# --- the text table --------------------------------------------------------------------------

def _pct(value: float) -> str:
    return "-" if not np.isfinite(value) else f"{100 * value:.3g}%"


def _seconds(value: float) -> str:
    return "-" if not np.isfinite(value) else f"{value:.3g} s"


def text_report(ds: xr.Dataset) -> str:
    """The cheapest setting per scene and threshold, the fitted orders and exponents, and
    the cost of each effect, as plain text."""
    target, variable = ds.attrs.get("target_measure", "plateau_mean"), ds.attrs.get("variable")
    lines = [f"Accuracy and cost: the cheapest setting reaching each {target} error "
             f"({MEASURES[target][1].format(v=variable)}, worst over t = "
             f"{ds.attrs.get('output_times', '?')} and the headline plateaus); time: "
             f"solver {ds.attrs.get('cost_measure', 'wall_seconds').replace('_seconds', '')} "
             "time of the time loop (the cheapest by it), wall (CPU)"]
    thresholds = ds["threshold"].values
    rows = []
    for scene in ds["scene"].values:
        cells = []
        for t in thresholds:
            cell = ds.sel(scene=scene, threshold=t)
            n = float(cell["cheapest_n_per_length"])
            if not np.isfinite(n):
                cells.append("not reached")
                continue
            cells.append(f"n={int(n)} a_rho={float(cell['cheapest_alpha_rho']):g}: "
                         f"{_seconds(float(cell['cheapest_wall_seconds']))} "
                         f"({_seconds(float(cell['cheapest_cpu_seconds']))})")
        rows.append((str(scene), cells))
    heads = [f"error <= {_pct(t)}" for t in thresholds]
    width = max(len(c) for c in heads + [c for _, cells in rows for c in cells]) + 3
    lines.append(f"{'scene':<13}" + "".join(f"{h:<{width}}" for h in heads).rstrip())
    for scene, cells in rows:
        lines.append(f"{scene:<13}" + "".join(f"{c:<{width}}" for c in cells).rstrip())
    best = {}
    for scene in ds["scene"].values:
        err = ds["error"].sel(scene=scene, measure=target)
        if np.isfinite(err.values).any():
            where = err.where(err == err.min(), drop=True)
            best[scene] = (float(err.min()), float(where["alpha_rho"].values[0]),
                           int(where["n_per_length"].values[0]))
    lines.append("smallest error reached: " + "; ".join(
        f"{s} {_pct(e)} (a_rho={a:g}, n={n})" for s, (e, a, n) in best.items()))
    lines.append("")
    fit_min = ds.attrs.get("fit_min_n_per_length", 0)
    measures = [str(m) for m in ds["measure"].values]
    lines.append(f"fitted convergence order q (error ~ n^-q, n >= {fit_min:g}) and cost "
                 "exponent e (time ~ n^e: solver wall, solver CPU, whole job)")
    lines.append(f"{'scene':<13}{'a_rho':>6}" + "".join(f"{m:>14}" for m in measures)
                 + f"{'e wall':>10}{'e CPU':>7}{'e job':>7}")
    for scene in ds["scene"].values:
        for alpha in ds["alpha_rho"].values:
            point = ds.sel(scene=scene, alpha_rho=alpha)
            orders = "".join(
                f"{float(point['convergence_order'].sel(measure=m)):>9.2f}"
                f"±{float(point['convergence_order_stderr'].sel(measure=m)):<4.2f}"
                for m in measures)
            lines.append(f"{str(scene):<13}{float(alpha):>6g}{orders}" + "".join(
                f"{float(point[f'cost_exponent_{name}']):>{w}.2f}"
                for name, w in (("wall_seconds", 8), ("cpu_seconds", 7),
                                ("job_wall_seconds", 7))))
    if "effect_wall_seconds" in ds:
        lines.append("")
        lines.append("cost of each effect (alpha_rho as configured): solver wall and CPU "
                     "time with the effect off, and their ratios to all on (< 1: the effect "
                     "costs time); error change = off - on (> 0: the effect saves that error)")
        lines.append(f"{'variant':<14}{'n':>6} {'off':<12}{'wall':>10}{'ratio':>7}{'CPU':>10}"
                     f"{'ratio':>7}  " + "".join(f"{'d ' + m:>15}" for m in measures))
        for variant in ds["variant"].values:
            for n in ds["effect_n_per_length"].values:
                for off in ds["off"].values:
                    e = ds.sel(variant=variant, effect_n_per_length=n, off=off)
                    if not np.isfinite(float(e["effect_completed"])):
                        continue
                    head = (f"{str(variant):<14}{int(n):>6} {str(off):<12}"
                            f"{_seconds(float(e['effect_wall_seconds'])):>10}")
                    if int(e["effect_completed"]) != 1:
                        lines.append(head + f"  unstable at t = {float(e['effect_failure_time']):.3g}"
                                     f" (step {int(e['effect_failure_step'])}): "
                                     f"{e['effect_failure_criterion'].item()}")
                        continue
                    changes = "".join(
                        f"{float(e['effect_error_change'].sel(measure=m)):>+15.2e}"
                        if off != BASELINE else
                        f"{float(e['effect_error'].sel(measure=m)):>15.2e}" for m in measures)
                    lines.append(head + f"{float(e['effect_time_ratio']):>7.2f}"
                                 f"{_seconds(float(e['effect_cpu_seconds'])):>10}"
                                 f"{float(e['effect_cpu_time_ratio']):>7.2f}  " + changes)
        lines.append(f"(rows off = {BASELINE}: the errors themselves)")
    lines.append("")
    lines.append(f"sum of the jobs' wall times (Snakemake benchmarks): "
                 f"{ds.attrs.get('sum_of_job_wall_seconds', np.nan):.0f} s; "
                 f"{ds.attrs.get('timing_note', '')}")
    return "\n".join(lines) + "\n"


# --- figures --------------------------------------------------------------------------------

MEASURE_TITLES = {
    "plateau_mean": "plateau error (mean)",
    "plateau_max": "plateau error (largest)",
    "l1": "whole-profile L1 error",
    "oscillation": "interface oscillation",
}


COST_LABELS = {"wall_seconds": "solver wall time of the run (s, one core)",
               "cpu_seconds": "solver CPU time of the run (s)",
               "job_wall_seconds": "wall time of the whole job (s, start-up included)"}


def work_precision_figure(ds: xr.Dataset, path, measures=WORK_PRECISION_MEASURES) -> Path:
    """Error against solver time, log-log: rows scenes, columns error measures; one curve
    per alpha_rho with n_per_length at each point, the fitted order in the legend, the
    Pareto front and (in the target measure's column) the thresholds with the cheapest
    setting that reaches each."""
    from .plotting import plain_log_axes, pyplot, save_figure
    plt = pyplot()
    scenes, alphas = list(ds["scene"].values), list(ds["alpha_rho"].values)
    target = ds.attrs.get("target_measure", "plateau_mean")
    cost = ds.attrs.get("cost_measure", "wall_seconds")
    variable = ds.attrs.get("variable", "rho")
    fig, axes = plt.subplots(len(scenes), len(measures), figsize=(5.0 * len(measures),
                                                                  4.2 * len(scenes) + 1.0),
                             squeeze=False)
    colors = plt.rcParams["axes.prop_cycle"].by_key()["color"]
    for r, scene in enumerate(scenes):
        for c, measure in enumerate(measures):
            ax = axes[r, c]
            part = ds.sel(scene=scene, measure=measure)
            on = part["pareto"].values == 1
            t_all = np.broadcast_to(part[cost].values, on.shape)
            e_all = part["error"].values
            if on.any():
                order = np.argsort(t_all[on])
                ax.plot(t_all[on][order], e_all[on][order], "-", color="k", lw=7, alpha=0.13,
                        zorder=0, label="Pareto front: nothing faster is as accurate")
                ax.plot(t_all[on], e_all[on], "o", ms=9, mfc="none", mec="k", mew=0.8)
            for a, alpha in enumerate(alphas):
                line = ds.sel(scene=scene, alpha_rho=alpha)
                t = line[cost].values
                err = line["error"].sel(measure=measure).values
                ok = np.isfinite(t) & np.isfinite(err) & (err > 0)
                if not ok.any():
                    continue
                q = float(line["convergence_order"].sel(measure=measure))
                dq = float(line["convergence_order_stderr"].sel(measure=measure))
                label = f"alpha_rho {alpha:g}: order {q:.2f}" + (f" ± {dq:.2f}"
                                                                if np.isfinite(dq) else "")
                color = colors[a % len(colors)]
                ax.loglog(t[ok], err[ok], "o-", color=color, ms=4, lw=1.3, label=label)
                for x, y, n in zip(t[ok], err[ok], line["n_per_length"].values[ok]):
                    ax.annotate(f"{int(n)}", (x, y), textcoords="offset points",
                                xytext=(3, 3), fontsize=6.5, color=color)
            if measure == target:
                notes = []
                for threshold in ds["threshold"].values:
                    ax.axhline(threshold, color="0.35", ls="--", lw=0.9)
                    ax.text(0.995, threshold, f"{100 * threshold:g}% ", fontsize=7.5,
                            color="0.25", transform=ax.get_yaxis_transform(), ha="right",
                            va="top")
                    cell = ds.sel(scene=scene, threshold=threshold)
                    x = float(cell[f"cheapest_{cost}"])
                    if np.isfinite(x):
                        ax.plot(x, float(cell["cheapest_error"]), "*", ms=16, color="gold",
                                mec="k", zorder=5)
                        notes.append(f"{100 * threshold:g}%: n = {int(cell['cheapest_n_per_length'])}"
                                     f", alpha_rho {float(cell['cheapest_alpha_rho']):g}: "
                                     f"{x:.2g} s")
                    else:
                        notes.append(f"{100 * threshold:g}%: not reached")
                low = 0.8 * float(np.min(ds["threshold"].values))
                ax.set_ylim(bottom=min(ax.get_ylim()[0], low))
                ax.text(0.98, 0.98, "cheapest (star) to reach\n" + "\n".join(notes),
                        transform=ax.transAxes, ha="right", va="top", fontsize=7.5,
                        bbox={"boxstyle": "round", "fc": "lightyellow", "ec": "0.6"})
            ax.grid(True, which="both", alpha=0.3)
            plain_log_axes(ax)
            ax.legend(fontsize=6.5, loc="lower left" if measure == target else "best")
            if r == 0:
                ax.set_title(f"{MEASURE_TITLES[measure]} of "
                             f"{'p' if measure == 'oscillation' else variable}", fontsize=10)
            if c == 0:
                ax.set_ylabel(f"{scene}\nrelative error (non-dimensional)")
            if r == len(scenes) - 1:
                ax.set_xlabel(COST_LABELS.get(cost, cost))
    fig.suptitle(
        "Work-precision: error against time (log-log); numbers at the points: particles per "
        "unit length n; order q: error ~ n^-q\nplateau errors: worst over the output times and "
        "the plateaus beside interfaces; dashed: the error thresholds; the star: the cheapest "
        "setting that reaches one", fontsize=10)
    fig.tight_layout(rect=(0, 0, 1, 0.97))
    return save_figure(fig, path)


def cost_figure(ds: xr.Dataset, path) -> Path:
    """Solver wall and CPU time, job wall time and throughput against n_per_length, with the
    fitted exponents."""
    from .plotting import plain_log_axes, pyplot, save_figure
    plt = pyplot()
    fig, axes = plt.subplots(2, 2, figsize=(13, 10))
    colors = plt.rcParams["axes.prop_cycle"].by_key()["color"]
    styles = ["-", "--", ":", "-."]
    n = ds["n_per_length"].values.astype(float)
    fit_min = ds.attrs.get("fit_min_n_per_length", 0)
    panels = (("wall_seconds", "solver time loop, wall time"),
              ("cpu_seconds", "solver time loop, CPU time"),
              ("job_wall_seconds", "whole job, start-up included (Snakemake benchmark)"))
    for ax, (name, title) in zip(axes.flat, panels):
        for s, scene in enumerate(ds["scene"].values):
            for a, alpha in enumerate(ds["alpha_rho"].values):
                line = ds.sel(scene=scene, alpha_rho=alpha)
                ok = line["completed"].values == 1
                e = float(line[f"cost_exponent_{name}"])
                ax.loglog(n[ok], line[name].values[ok], "o" + styles[a % len(styles)],
                          color=colors[s % len(colors)], ms=4,
                          label=f"{scene}, alpha_rho {alpha:g}: exponent {e:.2f}")
        t = ds[name].values
        if np.isfinite(t[..., -1]).any():
            ax.loglog(n, np.nanmedian(t[..., -1]) * (n / n[-1]) ** 2, color="grey", lw=4,
                      alpha=0.35, label="slope 2 (N particles x N steps)")
        ax.set_title(f"{title}\nexponent fitted over n >= {fit_min:g}", fontsize=10)
        ax.set_ylabel("time (s)")
    right = axes[1, 1]
    for s, scene in enumerate(ds["scene"].values):
        for a, alpha in enumerate(ds["alpha_rho"].values):
            line = ds.sel(scene=scene, alpha_rho=alpha)
            ok = line["completed"].values == 1
            rate = line["n_particles"] * line["n_steps"] / line["cpu_seconds"]
            right.semilogx(n[ok], rate.values[ok] / 1e6, "o" + styles[a % len(styles)],
                           color=colors[s % len(colors)], ms=4,
                           label=f"{scene}, alpha_rho {alpha:g}")
    right.set_title("throughput of the solver: particle-steps per CPU second", fontsize=10)
    right.set_ylabel("million particle-steps per CPU second")
    right.set_ylim(bottom=0)
    for ax in axes.flat:
        ax.set_xlabel("particles per unit length n_per_length")
        ax.grid(True, which="both", alpha=0.3)
        plain_log_axes(ax, n)
        ax.legend(fontsize=6.5)
    fig.suptitle("Cost against resolution at a fixed end time (dt follows h through the CFL "
                 "factor), one core per run\nwall time includes waiting for a core on a "
                 "shared machine; CPU time does not", fontsize=10)
    fig.tight_layout(rect=(0, 0, 1, 0.96))
    return save_figure(fig, path)


def effects_figure(ds: xr.Dataset, path, measures=("plateau_mean", "plateau_max", "l1",
                                                   "oscillation")) -> Path:
    """Per variant: solver CPU time with each effect off relative to all on (wall time
    marked), and the errors."""
    from .plotting import pyplot, save_figure
    from .summary_figures import UNSTABLE_COLOR
    plt = pyplot()
    variants = list(ds["variant"].values)
    offs = list(ds["off"].values)
    ns = list(ds["effect_n_per_length"].values)
    fig, axes = plt.subplots(len(variants), 2, figsize=(14, 4.6 * len(variants) + 1.2),
                             squeeze=False)
    colors = plt.rcParams["axes.prop_cycle"].by_key()["color"]
    width = 0.8 / len(ns)
    labels = ["all on" if o == BASELINE else f"{o} off" for o in offs]
    for r, variant in enumerate(variants):
        left, right = axes[r]
        for k, n in enumerate(ns):
            part = ds.sel(variant=variant, effect_n_per_length=n)
            cpu = part["effect_cpu_time_ratio"].values
            wall = part["effect_time_ratio"].values
            done = part["effect_completed"].values == 1
            x = np.arange(len(offs)) + (k - (len(ns) - 1) / 2) * width
            left.bar(x[done], cpu[done], width * 0.95, color=colors[k % len(colors)],
                     label=f"n = {int(n)}: CPU time")
            left.plot(x[done], wall[done], "_", color="k", ms=18, mew=2,
                      label="wall time" if k == 0 else None)
            for xi, seconds, ok, height in zip(x, part["effect_cpu_seconds"].values, done, cpu):
                if ok:
                    left.text(xi, height, f"{seconds:.2g} s", ha="center", va="bottom",
                              fontsize=7)
            for xi, ok, off in zip(x, done, offs):
                if not ok and np.isfinite(float(part["effect_completed"].sel(off=off))):
                    e = part.sel(off=off)
                    left.bar(xi, 1.0, width * 0.95, color="none", edgecolor=UNSTABLE_COLOR,
                             hatch="///")
                    left.text(xi, 0.5, f"n = {int(n)}: unstable at step "
                              f"{int(e['effect_failure_step'])} (t = "
                              f"{float(e['effect_failure_time']):.2g})", ha="center",
                              va="center", fontsize=7, color=UNSTABLE_COLOR, rotation=90)
            markers = "os^D"
            for m, measure in enumerate(measures):
                err = part["effect_error"].sel(measure=measure).values
                xm = np.arange(len(offs)) + (m - (len(measures) - 1) / 2) * (0.8 / len(measures))
                ok = done & np.isfinite(err) & (err > 0)
                right.semilogy(xm[ok], err[ok], markers[k % len(markers)],
                               color=colors[m % len(colors)], ms=7,
                               mfc=colors[m % len(colors)] if k == 0 else "none", ls="none",
                               label=f"{MEASURE_TITLES[measure]}, n = {int(n)}")
        left.axhline(1.0, color="k", lw=0.8)
        for ax in (left, right):
            ax.set_xticks(range(len(offs)))
            ax.set_xticklabels(labels)
            ax.grid(True, axis="y", which="both", alpha=0.3)
        left.set_ylabel(f"{variant}\nsolver time / time with all on")
        left.legend(fontsize=7.5, ncol=3, loc="upper center", bbox_to_anchor=(0.5, -0.08),
                    frameon=False)
        left.set_ylim(0, max(1.15, 1.1 * left.get_ylim()[1]))
        right.set_ylabel("relative error (non-dimensional)")
        right.legend(fontsize=7, ncol=2, loc="upper center", bbox_to_anchor=(0.5, -0.08),
                     frameon=False)
        if r == 0:
            left.set_title("time (bars: CPU time of the time loop, number: its seconds; "
                           "dash: wall time)", fontsize=9.5)
            right.set_title(f"errors of {ds.attrs.get('variable', 'rho')} (oscillation: of p)",
                            fontsize=10)
    repeats = int(np.nanmax(ds["effect_timing_repeats"].values)) \
        if "effect_timing_repeats" in ds else 1
    fig.suptitle("Cost of each effect: each switched off in turn (red hatching: the run became "
                 "unstable; it stopped there)" + (f"; times: the fastest of {repeats} runs"
                                                  if repeats > 1 else ""), fontsize=10)
    fig.tight_layout(rect=(0, 0, 1, 0.96))
    return save_figure(fig, path)


# --- command line ------------------------------------------------------------------------------

def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(prog="python -m sphshock.accuracy",
                                     description="accuracy against cost of a study")
    sub = parser.add_subparsers(dest="command", required=True)
    p = sub.add_parser("summarize", help="runs -> accuracy_cost.nc and the text table")
    p.add_argument("cases", type=Path, help="the accuracy case table (tsv)")
    p.add_argument("--effects", type=Path, help="the effect-run table (tsv)")
    p.add_argument("--thresholds", type=float, nargs="+", default=[0.01, 0.005, 0.001])
    p.add_argument("--variable", default="rho", choices=["rho", "u", "p"])
    p.add_argument("--target", default="plateau_mean", choices=list(MEASURES))
    p.add_argument("--fit-min-n", type=float, default=0.0)
    p.add_argument("--cost", default="wall_seconds",
                   choices=["wall_seconds", "cpu_seconds", "job_wall_seconds"],
                   help="the time of the work-precision axis, fronts and cheapest settings")
    p.add_argument("--margin-h", type=float, default=4.0)
    p.add_argument("--reference-cells", type=int)
    p.add_argument("--out", type=Path, required=True, help="accuracy_cost.nc")
    p.add_argument("--text", type=Path, help="write the text table here too")
    p.add_argument("--csv", type=Path, help="the tidy per-case, time and plateau table")
    p = sub.add_parser("figures", help="the work-precision, cost and effect figures")
    p.add_argument("summary", type=Path)
    p.add_argument("--work-precision", type=Path)
    p.add_argument("--cost", type=Path)
    p.add_argument("--effects", type=Path)
    p = sub.add_parser("table", help="print the text table of accuracy_cost.nc")
    p.add_argument("summary", type=Path)
    p = sub.add_parser("keep-fastest", help="of repeated runs keep the fastest (solver CPU)")
    p.add_argument("runs", type=Path, nargs="+")
    p.add_argument("--out", type=Path, required=True)
    args = parser.parse_args(argv)

    if args.command == "keep-fastest":
        print(f"sphshock accuracy: kept {keep_fastest(args.runs, args.out)}", file=sys.stderr)
        return 0

    if args.command == "summarize":
        cases = read_case_table(args.cases)
        effects = pd.read_csv(args.effects, sep="\t") if args.effects else None
        ds, tidy = build(cases, effects, thresholds=args.thresholds,
                         variable=args.variable, target=args.target, fit_min_n=args.fit_min_n,
                         cost=args.cost,
                         margin_h=args.margin_h, reference_cells=args.reference_cells)
        write_summary(ds, args.out)
        if args.csv:
            write_csv(tidy, args.csv)
        text = text_report(ds)
        if args.text:
            write_text(text, args.text)
        print(text)
        return 0
    ds = read_netcdf(args.summary)
    if args.command == "table":
        print(text_report(ds), end="")
        return 0
    for kind, draw in (("work_precision", work_precision_figure), ("cost", cost_figure),
                       ("effects", effects_figure)):
        out = getattr(args, kind)
        if out:
            if kind == "effects" and "effect_wall_seconds" not in ds:
                raise SystemExit("the summary has no effect runs")
            print(f"sphshock accuracy: wrote {draw(ds, out)}", file=sys.stderr)
    return 0


if __name__ == "__main__":
    sys.exit(main())
