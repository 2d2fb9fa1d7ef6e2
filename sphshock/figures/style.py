"""Matplotlib for every figure module: the Agg backend, atomic saving, a legend below.

Imported only where figures are drawn.
"""

from __future__ import annotations

import os
import tempfile
from pathlib import Path

from sphshock.io import atomic_output


def pyplot():
    """matplotlib.pyplot on the non-interactive Agg backend.

    Where the home directory cannot hold matplotlib's cache (a read-only home on a
    compute node), MPLCONFIGDIR is pointed at a fresh temporary directory first.
    """
    if not os.environ.get("MPLCONFIGDIR"):
        home = Path.home() / ".config" / "matplotlib"
        try:
            home.mkdir(parents=True, exist_ok=True)
            writable = os.access(home, os.W_OK)
        except OSError:
            writable = False
        if not writable:
            os.environ["MPLCONFIGDIR"] = tempfile.mkdtemp(prefix="mpl-")
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    return plt


def save_figure(fig, path, dpi: int = 120) -> Path:
    """Write the figure to `path` atomically (no half-written PNG), then close it."""
    path = Path(path)
    try:
        with atomic_output(path, suffix=path.suffix) as tmp:
            fig.savefig(tmp, dpi=dpi)
    finally:
        pyplot().close(fig)
    return path


def legend_below(fig, handles, labels=None, ncol: int = 2, top: float = 1.0) -> None:
    """One legend for the whole figure, centred below the panels; the figure grows by
    one line of text per legend row so that the panels keep their size."""
    if labels is None:
        fig.legend(handles=handles, loc="lower center", ncol=ncol, fontsize=8, frameon=False)
    else:
        fig.legend(handles, labels, loc="lower center", ncol=ncol, fontsize=8, frameon=False)
    rows = -(-len(handles) // ncol)
    fig.set_figheight(fig.get_figheight() + 0.2 * rows)
    fig.tight_layout(rect=(0, (0.2 * rows + 0.05) / fig.get_figheight(), 1, top))


def plain_log_axes(ax, n_ticks=None) -> None:
    """Log axes labelled at the decades only (and at `n_ticks` on x, written plainly)."""
    from matplotlib.ticker import FixedLocator, NullFormatter, ScalarFormatter

    for axis, (low, high) in ((ax.xaxis, ax.get_xlim()), (ax.yaxis, ax.get_ylim())):
        if axis.get_scale() == "log" and low > 0 and high / low > 10:
            axis.set_minor_formatter(NullFormatter())  # decades are labelled
        else:
            axis.set_tick_params(which="minor", labelsize=7)
    if n_ticks is not None:
        ax.xaxis.set_major_locator(FixedLocator(list(n_ticks)))
        ax.xaxis.set_major_formatter(ScalarFormatter())
        ax.xaxis.set_minor_locator(FixedLocator([]))
