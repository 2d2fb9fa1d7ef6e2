"""The work-precision figure of the interface treatments (one line per treatment and
strength over resolution)."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pandas as pd

from sphshock.scene import MASS_FLUX_FORMS
from sphshock.sph.effects import FORM_MEANING
from sphshock.studies.treatments import COST, MEANINGS, MEASURES

from .style import SERIES_COLORS, SERIES_LINESTYLES, SERIES_MARKERS

# colour and line style: the treatment; marker: its strength
FORM_STYLES = {
    form: {"color": SERIES_COLORS[k], "linestyle": SERIES_LINESTYLES[k]}
    for k, form in enumerate(("paper", "volume", "delta", "riemann"))
}
OTHER_FORM = {"color": "k", "linestyle": "-"}
TREATMENT_MEANING = {
    **FORM_MEANING,
    "riemann": "the riemann scheme (impedance-weighted pair Riemann problems)",
}
ALPHA_MARKERS = SERIES_MARKERS


def work_precision_figure(
    measures: pd.DataFrame,
    path,
    rows=("plateau_rho_error", "oscillation", "l1_rho"),
    layouts: list[str] | None = None,
) -> Path:
    """Error against cost for every treatment, one column per layout, one row per measure.

    Colour and line style: the treatment; marker: its strength alpha_rho; the points of one
    (treatment, alpha_rho) are joined across resolutions (n_per_length written at the
    finest).
    Runs that became unstable are crosses along the top, at the time they took.
    """
    from sphshock.figures.style import (
        figure_legend,
        figure_title,
        plain_log_axes,
        pyplot,
        save_figure,
    )
    from sphshock.figures.summary import ND

    plt = pyplot()
    from matplotlib.lines import Line2D

    layouts = layouts or list(dict.fromkeys(measures["layout"]))
    alphas = sorted(set(measures["alpha_rho"]))
    fig, axes = plt.subplots(
        len(rows),
        len(layouts),
        figsize=(5.0 * len(layouts), 3.2 * len(rows) + 1.8),
        squeeze=False,
        layout="constrained",
    )
    for col, layout in enumerate(layouts):
        here = measures[measures["layout"] == layout]
        for row, name in enumerate(rows):
            ax = axes[row, col]
            for (form, alpha), group in here.groupby(["treatment", "alpha_rho"]):
                group = group.sort_values("n_per_length")
                ok = group[group["completed"] == 1]
                marker = ALPHA_MARKERS[alphas.index(alpha) % len(ALPHA_MARKERS)]
                style = FORM_STYLES.get(form, OTHER_FORM)
                color = style["color"]
                ax.loglog(ok[COST], ok[name], marker=marker, **style, lw=1.2, ms=5)
                bad = group[group["completed"] != 1]
                ax.plot(
                    bad[COST],
                    np.full(len(bad), 0.97),
                    "x",
                    color=color,
                    ms=7,
                    mew=1.6,
                    transform=ax.get_xaxis_transform(),
                )
                if len(ok) and row == 0:
                    last = ok.iloc[-1]
                    ax.annotate(
                        f"n={int(last['n_per_length'])}",
                        (last[COST], last[name]),
                        fontsize=7,
                        textcoords="offset points",
                        xytext=(3, 3),
                        color=color,
                    )
            ax.grid(True, which="both", alpha=0.25)
            plain_log_axes(ax)
            ax.set_xlabel("CPU time of the run's own thread (s)")
            if col == 0:
                ax.set_ylabel(f"{MEASURES[name][2]} ({ND})", fontsize=9)
            if row == 0:
                n_range = sorted(set(here["n_per_length"]))
                ax.set_title(
                    f"layout {layout}\n(n_per_length {', '.join(map(str, n_range))})", fontsize=10
                )
    handles = [
        Line2D([], [], **FORM_STYLES.get(f, OTHER_FORM), lw=2, label=f"{f}: {TREATMENT_MEANING[f]}")
        for f in (*MASS_FLUX_FORMS, "riemann")
        if f in set(measures["treatment"])
    ]
    handles += [
        Line2D(
            [],
            [],
            color="grey",
            marker=ALPHA_MARKERS[k % len(ALPHA_MARKERS)],
            ls="",
            label=f"alpha_rho {a:g}",
        )
        for k, a in enumerate(alphas)
    ]
    handles += [
        Line2D([], [], color="grey", marker="x", ls="", label="became unstable (at its CPU time)")
    ]
    handles += [Line2D([], [], ls="", label=f"{MEASURES[r][2]}: {MEANINGS[r]}") for r in rows]
    figure_title(
        fig,
        "Interface treatments on the work-precision plane: error against cost "
        "(lower left is better; each line: one treatment and strength, resolution "
        "rising along it)",
        fontsize=10,
    )
    figure_legend(fig, handles)
    return save_figure(fig, path)
