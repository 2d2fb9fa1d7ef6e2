"""The plate-impact study's figure: transmitted stress against flyer velocity per stack."""

from __future__ import annotations

from pathlib import Path

import xarray as xr

from sphshock.figures.style import SERIES_COLORS as FACE_COLORS
from sphshock.figures.style import SERIES_LINESTYLES as FLYER_LINES
from sphshock.figures.style import SERIES_MARKERS as FLYER_MARKERS


def transmitted_stress_figure(ds: xr.Dataset, path) -> Path:
    """One column per stack. Top: the stress transmitted at each face (colour) by the first
    shock, SPH points (marker: the flyer; `stress`, the face's first plateau) on the exact
    chain's lines (line style: the flyer; each line's face number at its right end).
    Bottom: the points' relative errors, SPH stress
    (filled) and the plateau behind the shock in the layer (open). Failed runs' points are
    drawn while measured (before their stop)."""
    from sphshock.figures.style import figure_legend, figure_title, pyplot, save_figure

    plt = pyplot()
    from matplotlib.lines import Line2D

    stacks = list(dict.fromkeys(str(s) for s in ds["stack"].values))
    flyers = list(dict.fromkeys(str(f) for f in ds["flyer"].values))
    P = ds["stress"].attrs.get("units", "")
    V = ds["velocity"].attrs.get("units", "")
    fig, axes = plt.subplots(
        2,
        len(stacks),
        figsize=(4.6 * len(stacks), 6.4),
        squeeze=False,
        layout="constrained",
        height_ratios=[2.2, 1],
        sharex="col",
    )
    v_curve = ds["curve_velocity"].values
    for col, stack in enumerate(stacks):
        top, bottom = axes[0, col], axes[1, col]
        chosen = ds.where(ds["stack"] == stack, drop=True)
        first = chosen.isel(case=0)
        names = [str(n) for n in first["face_name"].values if str(n)]
        for fi, flyer in enumerate(flyers):
            cases = chosen.where(chosen["flyer"] == flyer, drop=True)
            if not cases.sizes.get("case"):
                continue
            marker = FLYER_MARKERS[fi % len(FLYER_MARKERS)]
            curve = ds["exact_stress_curve"].sel(curve_stack=stack, curve_flyer=flyer)
            for k in range(len(names)):
                color = FACE_COLORS[k % len(FACE_COLORS)]
                top.plot(
                    v_curve,
                    curve.isel(face=k).values,
                    FLYER_LINES[fi % len(FLYER_LINES)],
                    color=color,
                    lw=1.0,
                )
                top.annotate(
                    str(k),
                    (v_curve[-1], float(curve.isel(face=k).values[-1])),
                    xytext=(-2, 1),
                    textcoords="offset points",
                    ha="right",
                    va="bottom",
                    fontsize=7,
                    color=color,
                )
                v = cases["velocity"].values
                f = cases.isel(face=k)
                top.plot(v, f["stress"].values, marker, color=color, ms=5, ls="none")
                bottom.plot(v, 100 * f["stress_error"].values, marker, color=color, ms=5, ls="none")
                bottom.plot(
                    v,
                    100 * f["plateau_p_error"].values,
                    marker,
                    mfc="none",
                    color=color,
                    ms=5,
                    ls="none",
                )
        top.set_title(f"stack {stack}: {' | '.join(n.split('|')[1] for n in names)}", fontsize=9)
        top.set_ylabel(f"transmitted stress [{P}]")
        top.set_ylim(bottom=0)
        top.set_xlim(0, v_curve[-1])
        bottom.axhline(0, color="0.6", lw=0.8)
        bottom.set_xlabel(f"flyer velocity [{V}]")
        bottom.set_ylabel("SPH / exact - 1 [%]")
        for k, name in enumerate(names):
            top.plot(
                [],
                [],
                "-",
                color=FACE_COLORS[k % len(FACE_COLORS)],
                label=f"face {k}: " + ("flyer|" + name.split("|")[1] if k == 0 else name),
            )
        top.legend(fontsize=7, loc="upper left", frameon=False)
    handles = [
        Line2D(
            [],
            [],
            ls=FLYER_LINES[i % len(FLYER_LINES)],
            marker=FLYER_MARKERS[i % len(FLYER_MARKERS)],
            color="k",
            label=f"flyer {f}",
        )
        for i, f in enumerate(flyers)
    ]
    handles += [
        Line2D([], [], ls="none", marker="o", color="k", label="SPH face stress (first plateau)"),
        Line2D(
            [], [], ls="none", marker="o", mfc="none", color="k", label="SPH plateau p in the layer"
        ),
        Line2D([], [], ls="-", color="k", label="exact chain (impedance matching)"),
    ]
    failed = int((ds["completed"] == 0).sum())
    stopped = f"; {failed} stopped early, measured up to the stop" if failed else ""
    figure_title(
        fig,
        "Plate impact: stress of the first shock transmitted at each face against flyer "
        f"velocity ({ds.sizes['case']} runs{stopped})",
    )
    figure_legend(fig, handles, ncol=3)
    return save_figure(fig, path)
