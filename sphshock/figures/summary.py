"""Figures of a parameter study, drawn from the summary dataset and the runs (matplotlib, Agg).

- `errors_vs_alpha_rho`: for one layout, the plateau errors against alpha_rho, one
  panel per (Ca ratio, impedance ratio); the best alpha_rho is starred, unstable runs
  are marked. This is where alpha_rho is best.
- `errors_vs_resolution`: plateau errors against n_per_length (log-log) for the cases
  run at several resolutions.
- `cost_vs_resolution`: solver and job wall time, and particle-steps per second,
  against n_per_length.
- `stability_map`: which cases completed and which became unstable (and when).

The inner material of a case is named by its Ca ratio and impedance ratio Z (rho0 c of
beta over alpha's), with the density ratio Z sqrt(Ca ratio) that follows.
- `momentum_drift`: the relative momentum change Delta M(t) of runs over time.
- `paper_profiles`: the profiles of the paper's Figs. 2-6 via `sphshock.figures.profiles`.

Everything is non-dimensional except times of computation (seconds). Run as
``sphshock figure NAME ...`` (see ``--help``).
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
import xarray as xr

from sphshock.analysis.selection import (
    BEST_BY,
    MIN_PLATEAU_PARTICLES,
    default_measures,
    one_form,
    worst_over_table,
)
from sphshock.io import read_netcdf
from sphshock.studies.grid import AXES, parse_stem

from .style import (
    SERIES_COLORS,
    SERIES_LINESTYLES,
    SERIES_MARKERS,
    STATUS_COLORS,
    UNSTABLE_COLOR,
    figure_legend,
    figure_title,
    pyplot,
    save_figure,
    series,
    text_color_on,
)

ND = "non-dimensional"


def _fmt(value) -> str:
    return f"{float(value):g}"


# Legend labels of the usual measures (others use the variable's long_name).
SHORT_LABELS = {
    "rho_mean_rel_error": "density: mean relative error on the plateau",
    "p_mean_rel_error": "pressure: mean relative error on the plateau",
    "u_mean_rel_error": "velocity: mean relative error on the plateau",
    "rho_max_rel_error": "density: largest relative error on the plateau",
    "p_max_rel_error": "pressure: largest relative error on the plateau (catches oscillations)",
    "oscillation": "interface oscillation: largest |p - p_exact| near an interface, relative",
    "l1_rho": "L1 error of the whole density profile, relative",
    "l1_p": "L1 error of the whole pressure profile",
}


def _label(ds, name) -> str:
    return SHORT_LABELS.get(name) or ds[name].attrs.get("long_name", name.replace("_", " "))


# --- errors against alpha_rho ----------------------------------------------------------------


def _combinations(ds: xr.Dataset, selection: dict) -> list[tuple[float, float]]:
    """(Ca ratio, impedance ratio) pairs that have runs in the selection."""
    run = ds["completed"].sel(selection).transpose("Ca_ratio", "impedance_ratio", "alpha_rho")
    found = np.isfinite(run.values.astype(float)).any(axis=2)
    ca, z = np.meshgrid(run["Ca_ratio"].values, run["impedance_ratio"].values, indexing="ij")
    return [(float(c), float(i)) for c, i, f in zip(ca.ravel(), z.ravel(), found.ravel()) if f]


def _material_label(ca: float, z: float, short: bool = False) -> str:
    """beta's Ca ratio, impedance ratio and the density ratio that follows."""
    from sphshock.studies.grid import density_ratio

    d = density_ratio(ca, z)
    if short:
        return f"Ca {_fmt(ca)}, Z {_fmt(z)} (rho0 {_fmt(d)})"
    return f"Ca ratio {_fmt(ca)}, impedance ratio {_fmt(z)}\n(density ratio {_fmt(d)})"


def errors_vs_alpha_rho(
    ds: xr.Dataset, layout: str, n_per_length: int, path, measures: list[str] | None = None
) -> Path:
    ds = one_form(ds)
    plt = pyplot()
    measures = measures or default_measures(ds)
    if not measures:
        raise ValueError("the summary has no error variables ")
    selection = {"layout": layout, "n_per_length": n_per_length}
    combos = _combinations(ds, selection)
    if not combos:
        raise ValueError(f"no runs of layout {layout} at n_per_length {n_per_length}")
    ncols = min(3, len(combos))
    nrows = -(-len(combos) // ncols)
    fig, axes = plt.subplots(
        nrows,
        ncols,
        figsize=(4.6 * ncols, 3.6 * nrows + 1.2),
        squeeze=False,
        sharex=True,
        layout="constrained",
    )
    for k, (ca, z) in enumerate(combos):
        ax = axes.flat[k]
        point = {**selection, "Ca_ratio": ca, "impedance_ratio": z}
        completed = ds["completed"].sel(point)
        alpha = completed["alpha_rho"].values
        ran = np.isfinite(completed.values.astype(float))
        best_by = BEST_BY if BEST_BY in measures else measures[0]
        drawn = 0
        for m, name in enumerate(measures):
            values = worst_over_table(ds, name, point).values
            ok = ran & np.isfinite(values) & (values > 0)
            color = series(m)["color"]
            drawn += int(ok.sum())
            ax.plot(alpha[ok], values[ok], **series(m), ms=4, label=_label(ds, name))
            stable = ok & (completed.values == 1)
            if name == best_by and stable.any():
                best = np.nanargmin(np.where(stable, values, np.nan))
                ax.plot(
                    alpha[best],
                    values[best],
                    "*",
                    ms=16,
                    color=color,
                    mec="k",
                    zorder=5,
                    label=f"best alpha_rho: smallest {name} of the completed runs",
                )
        unstable = ran & (completed.values == 0)
        for a in alpha[unstable]:
            ax.axvspan(a - 0.015, a + 0.015, color=UNSTABLE_COLOR, alpha=0.25, lw=0)
            ax.text(
                a,
                0.02,
                "unstable",
                color=UNSTABLE_COLOR,
                rotation=90,
                fontsize=7,
                ha="center",
                va="bottom",
                transform=ax.get_xaxis_transform(),
            )
        if not drawn:
            ax.text(
                0.5,
                0.5,
                "nothing to show: the runs stopped\nbefore the first output time",
                ha="center",
                va="center",
                transform=ax.transAxes,
                fontsize=8,
                color=UNSTABLE_COLOR,
            )
        ax.set_yscale("log")
        ax.tick_params(labelbottom=True)
        ax.set_xticks(alpha[ran])
        ax.set_xticklabels([_fmt(a) for a in alpha[ran]], fontsize=8)
        ax.set_title(_material_label(ca, z), fontsize=9)
        ax.grid(True, which="both", alpha=0.3)
        if k % ncols == 0:
            ax.set_ylabel(f"relative error ({ND})")
        if k >= len(combos) - ncols:
            ax.set_xlabel(f"mass-flux strength alpha_rho ({ND})")
    for ax in list(axes.flat)[len(combos) :]:
        ax.set_visible(False)
    handles, labels = [], []
    for ax in axes.flat:
        for h, lab in zip(*ax.get_legend_handles_labels()):
            if lab not in labels:
                handles.append(h)
                labels.append(lab)
    figure_title(
        fig,
        f"Layout {layout}, {n_per_length} particles per unit length: errors against "
        "alpha_rho\neach point: the worst over all output times (plateau errors: over "
        f"the plateaus beside material interfaces with >= {MIN_PLATEAU_PARTICLES} "
        "particles); shaded band marked 'unstable': the run became unstable",
        fontsize=10,
    )
    figure_legend(fig, handles, labels)
    return save_figure(fig, path)


# --- errors and cost against resolution --------------------------------------------------------


def resolution_groups(ds: xr.Dataset, min_resolutions: int = 3) -> list[dict]:
    """Points (layout, Ca ratio, impedance ratio, alpha_rho) run at several resolutions."""
    ran = np.isfinite(ds["completed"].values.astype(float))
    dims = list(ds["completed"].dims)
    n_axis = dims.index("n_per_length")
    counts = ran.sum(axis=n_axis)
    other = [d for d in dims if d != "n_per_length"]
    groups = []
    for index in zip(*np.nonzero(counts >= min_resolutions)):
        groups.append({d: ds[d].values.tolist()[i] for d, i in zip(other, index)})
    return groups


def _group_label(group: dict) -> str:
    return (
        f"{group['layout']}, Ca ratio {_fmt(group['Ca_ratio'])}, impedance ratio "
        f"{_fmt(group['impedance_ratio'])}, alpha_rho {_fmt(group['alpha_rho'])}"
    )


def cost_vs_resolution(ds: xr.Dataset, path) -> Path:
    ds = one_form(ds)
    plt = pyplot()
    groups = resolution_groups(ds)
    fig, (left, right) = plt.subplots(
        1, 2, figsize=(11, 4.4 + 0.3 * 2 * max(1, len(groups))), layout="constrained"
    )
    for k, group in enumerate(groups):
        point = ds.sel(group)
        ran = np.isfinite(point["completed"].values.astype(float))
        n = point["n_per_length"].values[ran]
        style = series(k)
        # colour and marker: the case; solid and filled the solver, dashed and open the job
        left.loglog(
            n,
            point["wall_seconds"].values[ran],
            **{**style, "linestyle": "-"},
            label=f"solver time loop: {_group_label(group)}",
        )
        left.loglog(
            n,
            point["job_wall_seconds"].values[ran],
            **{**style, "linestyle": "--"},
            mfc="none",
            alpha=0.6,
            label=f"whole job (benchmark): {_group_label(group)}",
        )
        right.semilogx(
            n,
            point["particle_steps_per_second"].values[ran] / 1e6,
            **style,
            label=_group_label(group),
        )
    if groups:
        point = ds.sel(groups[0])
        ran = np.isfinite(point["wall_seconds"].values)
        n = point["n_per_length"].values[ran]
        t = point["wall_seconds"].values[ran]
        if n.size:
            left.loglog(
                n,
                t[-1] * (n / n[-1]) ** 2,
                ":",
                color="grey",
                label="slope 2 (particles x steps ~ n^2)",
            )
    if not groups:
        for ax in (left, right):
            ax.text(
                0.5,
                0.5,
                "no case was run at three or more resolutions",
                ha="center",
                transform=ax.transAxes,
            )
    left.set_xlabel("particles per unit length n_per_length")
    left.set_ylabel("wall time (s)")
    left.set_title("Cost of one case", fontsize=10)
    left.legend(fontsize=7, loc="upper center", bbox_to_anchor=(0.5, -0.16), frameon=False)
    left.grid(True, which="both", alpha=0.3)
    right.set_xlabel("particles per unit length n_per_length")
    right.set_ylabel("million particle-steps per second")
    right.set_title("Solver throughput (time loop only)", fontsize=10)
    right.legend(fontsize=7, loc="upper center", bbox_to_anchor=(0.5, -0.16), frameon=False)
    right.grid(True, which="both", alpha=0.3)
    right.set_ylim(bottom=0)
    figure_title(fig, "Cost against resolution (one core per job)", fontsize=11)
    return save_figure(fig, path)


def errors_vs_resolution(ds: xr.Dataset, path, measures: list[str] | None = None) -> Path:
    ds = one_form(ds)
    plt = pyplot()
    measures = measures or default_measures(ds)
    groups = resolution_groups(ds)
    if not groups or not measures:
        raise ValueError("no cases at three or more resolutions, or no error variables")
    fig, axes = plt.subplots(
        1,
        len(groups),
        figsize=(5.2 * len(groups), 4.6),
        squeeze=False,
        sharey=True,
        layout="constrained",
    )
    for ax, group in zip(axes.flat, groups):
        point = ds.sel(group)
        ran = np.isfinite(point["completed"].values.astype(float))
        n = point["n_per_length"].values
        for m, name in enumerate(measures):
            values = worst_over_table(ds, name, group).values
            ok = ran & np.isfinite(values) & (values > 0)
            ax.loglog(n[ok], values[ok], **series(m), label=_label(ds, name))
        first = worst_over_table(ds, measures[0], group).values
        ok = ran & np.isfinite(first) & (first > 0)
        if ok.sum() >= 2:
            n0, e0 = n[ok][0], first[ok][0]
            ax.loglog(n[ok], e0 * (n[ok] / n0) ** -1.0, ":", color="grey", label="first order")
        ax.set_title(_group_label(group).replace(", alpha_rho", "\nalpha_rho"), fontsize=9)
        ax.set_xlabel("particles per unit length n_per_length")
        ax.grid(True, which="both", alpha=0.3)
    axes.flat[0].set_ylabel(f"relative error ({ND})")
    handles, labels = axes.flat[0].get_legend_handles_labels()
    figure_title(
        fig,
        "Errors against resolution: the worst over all output times (plateau errors: "
        f"over the plateaus beside material\ninterfaces with >= {MIN_PLATEAU_PARTICLES} "
        "particles); the dotted line falls like 1/n (first order)",
        fontsize=10,
    )
    figure_legend(fig, handles, labels)
    return save_figure(fig, path)


# --- stability ---------------------------------------------------------------------------------


def stability_map(ds: xr.Dataset, n_per_length: int, path) -> Path:
    ds = one_form(ds)
    plt = pyplot()
    from matplotlib.colors import ListedColormap
    from matplotlib.patches import Patch

    layouts = [str(v) for v in ds["layout"].values]
    fig, axes = plt.subplots(
        1,
        len(layouts),
        figsize=(3.6 * len(layouts) + 1.5, 5.2),
        squeeze=False,
        layout="constrained",
    )
    shown = ("not run", "unstable", "stable")  # grid values 0, 1, 2
    cmap = ListedColormap([STATUS_COLORS[name] for name in shown])
    for ax, layout in zip(axes.flat, layouts):
        selection = {"layout": layout, "n_per_length": n_per_length}
        combos = _combinations(ds, selection) if n_per_length in ds["n_per_length"] else []
        alpha = ds["alpha_rho"].values
        grid = np.zeros((len(combos), alpha.size))
        for row, (ca, z) in enumerate(combos):
            point = ds.sel({**selection, "Ca_ratio": ca, "impedance_ratio": z})
            status = point["completed"].values.astype(float)
            grid[row] = np.where(np.isnan(status), 0, np.where(status == 1, 2, 1))
            for col in range(len(alpha)):
                if status[col] == 0:
                    t = float(point["failure_time"].values[col])
                    ax.text(
                        col,
                        row,
                        f"{t:.2g}",
                        ha="center",
                        va="center",
                        fontsize=7,
                        color=text_color_on(STATUS_COLORS["unstable"]),
                    )
        ax.imshow(grid, cmap=cmap, vmin=0, vmax=2, aspect="auto")
        ax.set_xticks(range(alpha.size))
        ax.set_xticklabels([_fmt(a) for a in alpha], fontsize=8)
        ax.set_yticks(range(len(combos)))
        ax.set_yticklabels([_material_label(c, z, short=True) for c, z in combos], fontsize=8)
        ax.set_xlabel(f"alpha_rho ({ND})")
        ax.set_title(f"layout {layout}", fontsize=10)
    axes.flat[0].set_ylabel("inner material beta: Ca ratio, impedance ratio Z (density ratio)")
    figure_legend(
        fig,
        [
            Patch(color=STATUS_COLORS["stable"], label="completed to t_end"),
            Patch(color=STATUS_COLORS["unstable"], label="unstable (number: the time it stopped)"),
            Patch(color=STATUS_COLORS["not run"], label="not run"),
        ],
        ncol=3,
        fontsize=9,
    )
    figure_title(
        fig,
        f"Stability of each case at {n_per_length} particles per unit length",
        fontsize=11,
    )
    return save_figure(fig, path)


# --- momentum ------------------------------------------------------------------------------------

FLOOR = 1e-17


def momentum_drift(run_paths: list, path) -> Path:
    """Delta M(t) = |J(t) - J(0)|/|J(0)| of each run over time, one panel per layout.

    Colour and marker: the inner material (Ca ratio, impedance ratio); line style: alpha_rho.
    """
    plt = pyplot()
    from matplotlib.lines import Line2D

    runs = sorted(
        ((parse_stem(p), p) for p in run_paths), key=lambda item: tuple(item[0][a] for a in AXES)
    )
    layouts = list(dict.fromkeys(params["layout"] for params, _ in runs))
    if not layouts:
        raise ValueError("no runs given")
    combos = sorted({(p["Ca_ratio"], p["impedance_ratio"]) for p, _ in runs})
    alphas = sorted({p["alpha_rho"] for p, _ in runs})
    fig, axes = plt.subplots(
        1,
        len(layouts),
        figsize=(4.2 * len(layouts), 4.4),
        squeeze=False,
        sharey=True,
        layout="constrained",
    )
    colors, markers, styles = SERIES_COLORS, SERIES_MARKERS, SERIES_LINESTYLES
    largest, unstable = 0.0, 0
    for ax, layout in zip(axes.flat, layouts):
        for params, run_path in runs:
            if params["layout"] != layout:
                continue
            ds = read_netcdf(run_path)
            t = ds["time_history"].values
            dm = ds["momentum_change_history"].values
            if dm.size:
                largest = max(largest, float(np.nanmax(dm)))
            combo = combos.index((params["Ca_ratio"], params["impedance_ratio"]))
            ax.semilogy(
                t,
                np.maximum(dm, FLOOR),
                color=colors[combo % len(colors)],
                marker=markers[combo % len(markers)],
                markevery=0.1,
                ms=4,
                mfc="none",
                linestyle=styles[alphas.index(params["alpha_rho"]) % len(styles)],
                lw=1.0,
                alpha=0.85,
            )
            if ds.attrs.get("status") == "failed" and t.size:
                unstable += 1
                ax.plot(t[-1], max(dm[-1], FLOOR), "x", color="k", ms=7, mew=1.8)
        ax.axhline(np.finfo(float).eps, color="grey", lw=0.8, ls=":")
        ax.set_title(f"layout {layout}", fontsize=10)
        ax.set_xlabel(f"time t ({ND})")
        ax.grid(True, which="major", alpha=0.3)
        ax.set_ylim(FLOOR / 2, max(1e-13, 10 * largest))
    axes.flat[0].set_ylabel(f"relative momentum change Delta M ({ND})")
    handles = [
        Line2D(
            [],
            [],
            color=colors[k % len(colors)],
            marker=markers[k % len(markers)],
            mfc="none",
            lw=3,
            label="beta: " + _material_label(c, z, short=True),
        )
        for k, (c, z) in enumerate(combos)
    ]
    handles += [
        Line2D([], [], color="k", ls=styles[k % len(styles)], label=f"alpha_rho {_fmt(a)}")
        for k, a in enumerate(alphas)
    ]
    handles += [
        Line2D([], [], color="grey", ls=":", label="machine epsilon 2.2e-16"),
        Line2D([], [], color="k", marker="x", ls="", label="run became unstable"),
    ]
    figure_title(
        fig,
        "Momentum conservation: Delta M(t) = |J(t) - J(0)| / |J(0)| with J = sum m u "
        f"(values below {FLOOR:g} drawn at {FLOOR:g})\n"
        f"{len(runs)} runs, {unstable} of them unstable; largest Delta M: {largest:.2g}",
        fontsize=10,
    )
    figure_legend(fig, handles, ncol=4)
    return save_figure(fig, path)
