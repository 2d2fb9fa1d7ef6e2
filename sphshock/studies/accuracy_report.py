"""The accuracy study's text table: the cheapest setting per error threshold, convergence
orders, cost exponents and the cost of each effect, from results/accuracy_cost.nc."""

from __future__ import annotations

import numpy as np
import xarray as xr

from .accuracy import BASELINE, MEASURES

# --- from the study's summary to the curves --------------------------------------------------


def _pct(value: float) -> str:
    return "-" if not np.isfinite(value) else f"{100 * value:.3g}%"


def _seconds(value: float) -> str:
    return "-" if not np.isfinite(value) else f"{value:.3g} s"


def text_report(ds: xr.Dataset) -> str:
    """The cheapest setting per scene and threshold, the fitted orders and exponents, and
    the cost of each effect, as plain text."""
    target, variable = ds.attrs.get("target_measure", "plateau_mean"), ds.attrs.get("variable")
    lines = [
        f"Accuracy and cost: the cheapest setting reaching each {target} error "
        f"({MEASURES[target][1].format(v=variable)}, worst over t = "
        f"{ds.attrs.get('output_times', '?')} and the headline plateaus); time: "
        f"solver {ds.attrs.get('cost_measure', 'wall_seconds').replace('_seconds', '')} "
        "time of the time loop (the cheapest by it), wall (CPU)"
    ]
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
            cells.append(
                f"n={int(n)} a_rho={float(cell['cheapest_alpha_rho']):g}: "
                f"{_seconds(float(cell['cheapest_wall_seconds']))} "
                f"({_seconds(float(cell['cheapest_cpu_seconds']))})"
            )
        rows.append((str(scene), cells))
    heads = [f"error <= {_pct(t)}" for t in thresholds]
    width = max(len(c) for c in heads + [c for _, cells in rows for c in cells]) + 3
    name = max([len("scene"), *(len(scene) for scene, _ in rows)]) + 2
    lines.append(f"{'scene':<{name}}" + "".join(f"{h:<{width}}" for h in heads).rstrip())
    for scene, cells in rows:
        lines.append(f"{scene:<{name}}" + "".join(f"{c:<{width}}" for c in cells).rstrip())
    best = {}
    for scene in ds["scene"].values:
        err = ds["error"].sel(scene=scene, measure=target)
        if np.isfinite(err.values).any():
            where = err.where(err == err.min(), drop=True)
            best[scene] = (
                float(err.min()),
                float(where["alpha_rho"].values[0]),
                int(where["n_per_length"].values[0]),
            )
    lines.append(
        "smallest error reached: "
        + "; ".join(f"{s} {_pct(e)} (a_rho={a:g}, n={n})" for s, (e, a, n) in best.items())
    )
    lines.append("")
    fit_min = ds.attrs.get("fit_min_n_per_length", 0)
    measures = [str(m) for m in ds["measure"].values]
    lines.append(
        f"fitted convergence order q (error ~ n^-q, n >= {fit_min:g}) and cost "
        "exponent e (time ~ n^e: solver wall, solver CPU, whole job)"
    )
    lines.append(
        f"{'scene':<{name}}{'a_rho':>6}"
        + "".join(f"{m:>14}" for m in measures)
        + f"{'e wall':>10}{'e CPU':>7}{'e job':>7}"
    )
    for scene in ds["scene"].values:
        for alpha in ds["alpha_rho"].values:
            point = ds.sel(scene=scene, alpha_rho=alpha)
            if not np.isfinite(point["error"].values).any():
                continue  # a strength this scene was not run at (riemann: its own alpha_rho)
            orders = "".join(
                f"{float(point['convergence_order'].sel(measure=m)):>9.2f}"
                f"±{float(point['convergence_order_stderr'].sel(measure=m)):<4.2f}"
                for m in measures
            )
            lines.append(
                f"{str(scene):<{name}}{float(alpha):>6g}{orders}"
                + "".join(
                    f"{float(point[f'cost_exponent_{name}']):>{w}.2f}"
                    for name, w in (
                        ("wall_seconds", 8),
                        ("cpu_seconds", 7),
                        ("job_wall_seconds", 7),
                    )
                )
            )
    if "effect_wall_seconds" in ds:
        lines.append("")
        lines.append(
            "cost of each effect (alpha_rho as configured): solver wall and CPU "
            "time with the effect off, and their ratios to all on (< 1: the effect "
            "costs time); error change = off - on (> 0: the effect saves that error)"
        )
        lines.append(
            f"{'variant':<14}{'n':>6} {'off':<12}{'wall':>10}{'ratio':>7}{'CPU':>10}"
            f"{'ratio':>7}  " + "".join(f"{'d ' + m:>15}" for m in measures)
        )
        for variant in ds["variant"].values:
            for n in ds["effect_n_per_length"].values:
                for off in ds["off"].values:
                    e = ds.sel(variant=variant, effect_n_per_length=n, off=off)
                    if not np.isfinite(float(e["effect_completed"])):
                        continue
                    head = (
                        f"{str(variant):<14}{int(n):>6} {str(off):<12}"
                        f"{_seconds(float(e['effect_wall_seconds'])):>10}"
                    )
                    if int(e["effect_completed"]) != 1:
                        lines.append(
                            head + f"  unstable at t = {float(e['effect_failure_time']):.3g}"
                            f" (step {int(e['effect_failure_step'])}): "
                            f"{e['effect_failure_criterion'].item()}"
                        )
                        continue
                    changes = "".join(
                        f"{float(e['effect_error_change'].sel(measure=m)):>+15.2e}"
                        if off != BASELINE
                        else f"{float(e['effect_error'].sel(measure=m)):>15.2e}"
                        for m in measures
                    )
                    lines.append(
                        head + f"{float(e['effect_time_ratio']):>7.2f}"
                        f"{_seconds(float(e['effect_cpu_seconds'])):>10}"
                        f"{float(e['effect_cpu_time_ratio']):>7.2f}  " + changes
                    )
        lines.append(f"(rows off = {BASELINE}: the errors themselves)")
    lines.append("")
    lines.append(
        f"sum of the jobs' wall times (Snakemake benchmarks): "
        f"{ds.attrs.get('sum_of_job_wall_seconds', np.nan):.0f} s; "
        f"{ds.attrs.get('timing_note', '')}"
    )
    return "\n".join(lines) + "\n"
