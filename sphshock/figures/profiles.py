"""Figures: SPH profiles against the exact solution, like the paper's Figs. 2-5.

Imported only where figures are drawn (it selects the non-interactive Agg backend).
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
import xarray as xr

from sphshock.analysis.plateau_errors import run_scene
from sphshock.exact.solution import exact_solutions
from sphshock.exact.waves import wave_pattern

from .style import OKABE_ITO, pyplot, save_figure

plt = pyplot()

SQRT_PI = np.sqrt(np.pi)
_LABELS = {"rho": "density", "p": "pressure", "u": "velocity"}


def sph_interpolation(
    x_grid, x, h, mass, rho, fields: dict, kappa: float = 4.0, chunk: int = 2048
) -> dict:
    """SPH interpolants on a grid with the Gaussian kernel W = exp(-q^2)/(h sqrt(pi)).

    rho(x) = sum_j m_j W(x - x_j, h_j) (the summation density); for every other field
    f(x) = sum_j (m_j/rho_j) f_j W / sum_j (m_j/rho_j) W (normalised, so a constant is
    reproduced up to the free ends). Terms beyond q = kappa are dropped.
    """
    x_grid = np.asarray(x_grid, dtype=float)
    out = {"rho": np.empty(x_grid.size)}
    out.update({k: np.empty(x_grid.size) for k in fields})
    vol = mass / rho
    for s in range(0, x_grid.size, chunk):
        q = (x_grid[s : s + chunk, None] - x[None, :]) / h[None, :]
        w = np.where(np.abs(q) < kappa, np.exp(-q * q), 0.0) / (h[None, :] * SQRT_PI)
        out["rho"][s : s + chunk] = w @ mass
        norm = w @ vol
        with np.errstate(invalid="ignore", divide="ignore"):
            for k, f in fields.items():
                out[k][s : s + chunk] = (w @ (vol * f)) / norm
    return out


def profile_figure(
    ds: xr.Dataset,
    times=None,
    path: str | Path = "profiles.png",
    *,
    n_grid: int = 1500,
    exact: bool = True,
    dpi: int = 120,
) -> Path:
    """Rows of density, pressure and velocity against x, one row per output time.

    Each panel: the SPH particles (small markers), the SPH interpolated profile (line) and
    the exact solution (dashed; the Godunov reference after the chained solution's
    valid_until, said in the title). Writes the figure (format from the suffix) atomically.
    """
    scene = run_scene(ds)
    all_times = np.asarray(ds["time"].values, dtype=float)
    times = all_times if times is None else np.atleast_1d(np.asarray(times, dtype=float))
    index = [int(np.argmin(np.abs(all_times - t))) for t in times]
    sols = (
        exact_solutions(scene, [float(all_times[j]) for j in index])
        if exact
        else [None] * len(index)
    )
    mass = np.asarray(ds["mass"].values, dtype=float)
    kappa = float(getattr(scene.numerics, "kappa", 4.0))

    fig, axes = plt.subplots(
        len(index), 3, figsize=(13, 3.3 * len(index)), squeeze=False, layout="constrained"
    )
    for row, (j, sol) in enumerate(zip(index, sols)):
        t = float(all_times[j])
        x, h = (np.asarray(ds[v].values[j], dtype=float) for v in ("x", "h"))
        values = {v: np.asarray(ds[v].values[j], dtype=float) for v in ("rho", "p", "u")}
        pad = 3.0 * float(np.max(h))
        grid = np.linspace(x.min() - pad, x.max() + pad, n_grid)
        interp = sph_interpolation(
            grid, x, h, mass, values["rho"], {"p": values["p"], "u": values["u"]}, kappa
        )
        ex, ex_grid = None, None
        if sol is not None:
            ex_grid = _exact_grid(scene, sol, grid)
            ex = sol.sample(ex_grid)
        for col, var in enumerate(("rho", "p", "u")):
            ax = axes[row, col]
            ax.plot(x, values[var], ".", ms=2.5, color=OKABE_ITO["blue"], label="SPH particles")
            ax.plot(
                grid,
                interp[var],
                "-",
                lw=1.0,
                color=OKABE_ITO["vermillion"],
                label="SPH interpolation",
            )
            if ex is not None:
                label = (
                    "exact (chained Riemann problems)"
                    if sol.kind == "chained"
                    else f"Godunov reference, {sol.uncertainty.get('n_fine')} cells"
                )
                ax.plot(ex_grid, ex[var], "--", lw=1.0, color="k", label=label)
            ax.set_xlabel("x (non-dimensional)")
            ax.set_ylabel(f"{_LABELS[var]} (non-dimensional)")
            ax.set_title(f"{scene.name}: {_LABELS[var]}, t = {t:g}", fontsize=10)
            ax.grid(alpha=0.3)
            if col == 0:
                ax.legend(fontsize=8, loc="best")
    return save_figure(fig, path, dpi)


def wave_diagram(
    scene, path: str | Path = "waves.png", t_end: float | None = None, *, dpi: int = 120
) -> Path:
    """The x-t diagram of the chained solution: shocks, contacts, free surfaces, fan edges."""
    pattern = wave_pattern(scene)
    scene = pattern.scene
    t_end = t_end if t_end is not None else min(scene.t_end, pattern.valid_until)
    styles = {
        "shock": (OKABE_ITO["vermillion"], "-"),
        "contact": ("k", "-"),
        "free surface": ("0.5", "-"),
        "rarefaction head": (OKABE_ITO["blue"], "--"),
        "rarefaction tail": (OKABE_ITO["blue"], ":"),
    }
    fig, ax = plt.subplots(figsize=(7, 5), layout="constrained")
    bounds = [e.t for e in pattern.epochs] + [np.inf]
    seen = set()
    for epoch, t1 in zip(pattern.epochs, bounds[1:]):
        if epoch.t > t_end:
            break
        t1 = min(t1, t_end, pattern.valid_until)
        for f in epoch.fronts:
            color, ls = styles[f.kind]
            ax.plot(
                [f.x(epoch.t), f.x(t1)],
                [epoch.t, t1],
                ls,
                color=color,
                lw=1.2,
                label=None if f.kind in seen else f.kind,
            )
            seen.add(f.kind)
    if np.isfinite(pattern.valid_until) and pattern.valid_until <= t_end:
        ax.axhline(
            pattern.valid_until,
            color=OKABE_ITO["reddish purple"],
            lw=0.8,
            ls="-.",
            label="chain valid until",
        )
    ax.set_xlabel("x (non-dimensional)")
    ax.set_ylabel("t (non-dimensional)")
    ax.set_title(
        f"{scene.name}: chained exact solution (valid until t = {pattern.valid_until:.4g})",
        fontsize=9,
    )
    ax.legend(fontsize=8)
    ax.grid(alpha=0.3)
    return save_figure(fig, path, dpi)


def _exact_grid(scene, sol, grid: np.ndarray) -> np.ndarray:
    """The plotting grid plus points just either side of every discontinuity, so dashed
    lines show vertical jumps."""
    edges = [pl.x_left for pl in sol.plateaus] + [pl.x_right for pl in sol.plateaus]
    edges += [s["x"] for s in sol.shocks] + [c["x"] for c in sol.contacts]
    eps = 1e-9 * max(1.0, float(np.max(np.abs(grid))))
    extra = np.concatenate([np.asarray(edges) - eps, np.asarray(edges) + eps]) if edges else []
    return np.unique(np.concatenate([grid, extra]))
