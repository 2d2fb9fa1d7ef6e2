"""Figures of the accuracy study: work-precision, cost against resolution, cost of each
effect (drawn from results/accuracy_cost.nc)."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import xarray as xr

from sphshock.figures.style import (
    SERIES_COLORS,
    SERIES_LINESTYLES,
    UNSTABLE_COLOR,
    figure_title,
    plain_log_axes,
    pyplot,
    save_figure,
    series,
)
from sphshock.studies.accuracy import BASELINE, WORK_PRECISION_MEASURES

MEASURE_TITLES = {
    "plateau_mean": "plateau error (mean)",
    "plateau_max": "plateau error (largest)",
    "l1": "whole-profile L1 error",
    "oscillation": "interface oscillation",
}


COST_LABELS = {
    "wall_seconds": "solver wall time of the run (s, one core)",
    "cpu_seconds": "solver CPU time of the run's own thread (s)",
    "job_wall_seconds": "wall time of the whole job (s, start-up included)",
}


def work_precision_figure(ds: xr.Dataset, path, measures=WORK_PRECISION_MEASURES) -> Path:
    """Error against solver time, log-log: rows scenes, columns error measures; one curve
    per alpha_rho with n_per_length at each point, the fitted order in the legend, the
    Pareto front and (in the target measure's column) the thresholds with the cheapest
    setting that reaches each."""
    plt = pyplot()
    scenes, alphas = list(ds["scene"].values), list(ds["alpha_rho"].values)
    target = ds.attrs.get("target_measure", "plateau_mean")
    cost = ds.attrs.get("cost_measure", "wall_seconds")
    variable = ds.attrs.get("variable", "rho")
    fig, axes = plt.subplots(
        len(scenes),
        len(measures),
        figsize=(5.0 * len(measures), 4.2 * len(scenes) + 1.0),
        squeeze=False,
        layout="constrained",
    )
    for r, scene in enumerate(scenes):
        for c, measure in enumerate(measures):
            ax = axes[r, c]
            part = ds.sel(scene=scene, measure=measure)
            on = part["pareto"].values == 1
            t_all = np.broadcast_to(part[cost].values, on.shape)
            e_all = part["error"].values
            if on.any():
                order = np.argsort(t_all[on])
                ax.plot(
                    t_all[on][order],
                    e_all[on][order],
                    "-",
                    color="k",
                    lw=7,
                    alpha=0.13,
                    zorder=0,
                    label="Pareto front: nothing faster is as accurate",
                )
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
                label = f"alpha_rho {alpha:g}: order {q:.2f}" + (
                    f" ± {dq:.2f}" if np.isfinite(dq) else ""
                )
                style = series(a)
                color = style["color"]
                ax.loglog(t[ok], err[ok], **style, ms=4, lw=1.3, label=label)
                for x, y, n in zip(t[ok], err[ok], line["n_per_length"].values[ok]):
                    ax.annotate(
                        f"{int(n)}",
                        (x, y),
                        textcoords="offset points",
                        xytext=(3, 3),
                        fontsize=6.5,
                        color=color,
                    )
            if measure == target:
                notes = []
                for threshold in ds["threshold"].values:
                    ax.axhline(threshold, color="0.35", ls="--", lw=0.9)
                    ax.text(
                        0.995,
                        threshold,
                        f"{100 * threshold:g}% ",
                        fontsize=7.5,
                        color="0.25",
                        transform=ax.get_yaxis_transform(),
                        ha="right",
                        va="top",
                    )
                    cell = ds.sel(scene=scene, threshold=threshold)
                    x = float(cell[f"cheapest_{cost}"])
                    if np.isfinite(x):
                        ax.plot(
                            x,
                            float(cell["cheapest_error"]),
                            "*",
                            ms=16,
                            color="gold",
                            mec="k",
                            zorder=5,
                        )
                        notes.append(
                            f"{100 * threshold:g}%: n = {int(cell['cheapest_n_per_length'])}"
                            f", alpha_rho {float(cell['cheapest_alpha_rho']):g}: "
                            f"{x:.2g} s"
                        )
                    else:
                        notes.append(f"{100 * threshold:g}%: not reached")
                low = 0.8 * float(np.min(ds["threshold"].values))
                ax.set_ylim(bottom=min(ax.get_ylim()[0], low))
                ax.text(
                    0.98,
                    0.98,
                    "cheapest (star) to reach\n" + "\n".join(notes),
                    transform=ax.transAxes,
                    ha="right",
                    va="top",
                    fontsize=7.5,
                    bbox={"boxstyle": "round", "fc": "lightyellow", "ec": "0.6"},
                )
            ax.grid(True, which="both", alpha=0.3)
            plain_log_axes(ax)
            ax.legend(fontsize=6.5, loc="lower left" if measure == target else "best")
            if r == 0:
                ax.set_title(
                    f"{MEASURE_TITLES[measure]} of {'p' if measure == 'oscillation' else variable}",
                    fontsize=10,
                )
            if c == 0:
                ax.set_ylabel(f"{scene}\nrelative error (non-dimensional)")
            if r == len(scenes) - 1:
                ax.set_xlabel(COST_LABELS.get(cost, cost))
    figure_title(
        fig,
        "Work-precision: error against time (log-log); numbers at the points: particles per "
        "unit length n; order q: error ~ n^-q\nplateau errors: worst over the output times and "
        "the plateaus beside interfaces; dashed: the error thresholds; the star: the cheapest "
        "setting that reaches one",
        fontsize=10,
    )
    return save_figure(fig, path)


def cost_figure(ds: xr.Dataset, path) -> Path:
    """Solver wall and CPU time, job wall time and throughput against n_per_length, with the
    fitted exponents."""
    plt = pyplot()
    fig, axes = plt.subplots(2, 2, figsize=(13, 10), layout="constrained")
    n = ds["n_per_length"].values.astype(float)
    fit_min = ds.attrs.get("fit_min_n_per_length", 0)
    panels = (
        ("wall_seconds", "solver time loop, wall time"),
        ("cpu_seconds", "solver time loop, CPU time of the run's own thread"),
        ("job_wall_seconds", "whole job, start-up included (Snakemake benchmark)"),
    )
    for ax, (name, title) in zip(axes.flat, panels):
        for s, scene in enumerate(ds["scene"].values):
            for a, alpha in enumerate(ds["alpha_rho"].values):
                line = ds.sel(scene=scene, alpha_rho=alpha)
                ok = line["completed"].values == 1
                e = float(line[f"cost_exponent_{name}"])
                ax.loglog(
                    n[ok],
                    line[name].values[ok],
                    **_scene_alpha_style(s, a),
                    ms=4,
                    label=f"{scene}, alpha_rho {alpha:g}: exponent {e:.2f}",
                )
        t = ds[name].values
        if np.isfinite(t[..., -1]).any():
            ax.loglog(
                n,
                np.nanmedian(t[..., -1]) * (n / n[-1]) ** 2,
                color="grey",
                lw=4,
                alpha=0.35,
                label="slope 2 (N particles x N steps)",
            )
        ax.set_title(f"{title}\nexponent fitted over n >= {fit_min:g}", fontsize=10)
        ax.set_ylabel("time (s)")
    right = axes[1, 1]
    for s, scene in enumerate(ds["scene"].values):
        for a, alpha in enumerate(ds["alpha_rho"].values):
            line = ds.sel(scene=scene, alpha_rho=alpha)
            ok = line["completed"].values == 1
            rate = line["n_particles"] * line["n_steps"] / line["cpu_seconds"]
            right.semilogx(
                n[ok],
                rate.values[ok] / 1e6,
                **_scene_alpha_style(s, a),
                ms=4,
                label=f"{scene}, alpha_rho {alpha:g}",
            )
    right.set_title(
        "throughput of the solver: particle-steps per CPU second of the run's thread",
        fontsize=10,
    )
    right.set_ylabel("million particle-steps per CPU second")
    right.set_ylim(bottom=0)
    for ax in axes.flat:
        ax.set_xlabel("particles per unit length n_per_length")
        ax.grid(True, which="both", alpha=0.3)
        plain_log_axes(ax, n)
        ax.legend(fontsize=6.5)
    figure_title(
        fig,
        "Cost against resolution at a fixed end time (dt follows h through the CFL "
        "factor), one core per run\nwall time includes waiting for a core on a "
        "shared machine; CPU time does not",
        fontsize=10,
    )
    return save_figure(fig, path)


def _scene_alpha_style(s: int, a: int) -> dict:
    """The cost figure's lines: colour and marker the scene's, line style the alpha_rho's."""
    return {**series(s), "linestyle": SERIES_LINESTYLES[a % len(SERIES_LINESTYLES)]}


def effects_figure(
    ds: xr.Dataset, path, measures=("plateau_mean", "plateau_max", "l1", "oscillation")
) -> Path:
    """Per variant: solver CPU time with each effect off relative to all on (wall time
    marked), and the errors."""
    plt = pyplot()
    variants = list(ds["variant"].values)
    offs = list(ds["off"].values)
    ns = list(ds["effect_n_per_length"].values)
    fig, axes = plt.subplots(
        len(variants),
        2,
        figsize=(14, 4.6 * len(variants) + 1.2),
        squeeze=False,
        layout="constrained",
    )
    colors = SERIES_COLORS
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
            left.bar(
                x[done],
                cpu[done],
                width * 0.95,
                color=colors[k % len(colors)],
                label=f"n = {int(n)}: CPU time",
            )
            left.plot(
                x[done],
                wall[done],
                "_",
                color="k",
                ms=18,
                mew=2,
                label="wall time" if k == 0 else None,
            )
            for xi, seconds, ok, height in zip(x, part["effect_cpu_seconds"].values, done, cpu):
                if ok:
                    left.text(xi, height, f"{seconds:.2g} s", ha="center", va="bottom", fontsize=7)
            for xi, ok, off in zip(x, done, offs):
                if not ok and np.isfinite(float(part["effect_completed"].sel(off=off))):
                    e = part.sel(off=off)
                    left.bar(
                        xi, 1.0, width * 0.95, color="none", edgecolor=UNSTABLE_COLOR, hatch="///"
                    )
                    left.text(
                        xi,
                        0.5,
                        f"n = {int(n)}: unstable at step "
                        f"{int(e['effect_failure_step'])} (t = "
                        f"{float(e['effect_failure_time']):.2g})",
                        ha="center",
                        va="center",
                        fontsize=7,
                        color=UNSTABLE_COLOR,
                        rotation=90,
                    )
            markers = "os^D"
            for m, measure in enumerate(measures):
                err = part["effect_error"].sel(measure=measure).values
                xm = np.arange(len(offs)) + (m - (len(measures) - 1) / 2) * (0.8 / len(measures))
                ok = done & np.isfinite(err) & (err > 0)
                right.semilogy(
                    xm[ok],
                    err[ok],
                    markers[k % len(markers)],
                    color=colors[m % len(colors)],
                    ms=7,
                    mfc=colors[m % len(colors)] if k == 0 else "none",
                    ls="none",
                    label=f"{MEASURE_TITLES[measure]}, n = {int(n)}",
                )
        left.axhline(1.0, color="k", lw=0.8)
        for ax in (left, right):
            ax.set_xticks(range(len(offs)))
            ax.set_xticklabels(labels)
            ax.grid(True, axis="y", which="both", alpha=0.3)
        left.set_ylabel(f"{variant}\nsolver time / time with all on")
        left.legend(
            fontsize=7.5, ncol=3, loc="upper center", bbox_to_anchor=(0.5, -0.08), frameon=False
        )
        left.set_ylim(0, max(1.15, 1.1 * left.get_ylim()[1]))
        right.set_ylabel("relative error (non-dimensional)")
        right.legend(
            fontsize=7, ncol=2, loc="upper center", bbox_to_anchor=(0.5, -0.08), frameon=False
        )
        if r == 0:
            left.set_title(
                "time (bars: CPU time of the time loop, number: its seconds; dash: wall time)",
                fontsize=9.5,
            )
            right.set_title(
                f"errors of {ds.attrs.get('variable', 'rho')} (oscillation: of p)", fontsize=10
            )
    repeats = (
        int(np.nanmax(ds["effect_timing_repeats"].values)) if "effect_timing_repeats" in ds else 1
    )
    figure_title(
        fig,
        "Cost of each effect: each switched off in turn (red hatching: the run became "
        "unstable; it stopped there)"
        + (f"; times: the fastest of {repeats} runs" if repeats > 1 else ""),
        fontsize=10,
    )
    return save_figure(fig, path)
