"""Matplotlib for every figure module: the Agg backend, atomic saving, a title and a
legend below the panels that fit the figure's width (the figures use constrained layout),
and the colours, markers and line styles of every figure.

Colours are the Okabe-Ito palette (Okabe & Ito 2008, "Color Universal Design"): its
colours stay apart for deuteranopes, protanopes and tritanopes (tests/test_figure_colours.py
measures it under a simulation of each). Series differ in marker and line style too
(`series`), so that they are told apart without colour, in grey print as well.

Imported only where figures are drawn.
"""

from __future__ import annotations

import os
import tempfile
from pathlib import Path

from sphshock.console import command
from sphshock.io import atomic_output, code_version, provenance

# --- colours, markers and line styles ------------------------------------------------------

# the Okabe-Ito palette by name
OKABE_ITO = {
    "black": "#000000",
    "orange": "#E69F00",
    "sky blue": "#56B4E9",
    "bluish green": "#009E73",
    "yellow": "#F0E442",
    "blue": "#0072B2",
    "vermillion": "#D55E00",
    "reddish purple": "#CC79A7",
}
# the colours of series, in order: every Okabe-Ito colour but black (black draws the exact
# solutions and the references), yellow last (it is faint on white)
SERIES_COLORS = tuple(
    OKABE_ITO[name]
    for name in ("blue", "orange", "bluish green", "vermillion", "reddish purple", "sky blue")
) + (OKABE_ITO["yellow"],)
# series k has marker k and line style k as well as colour k
# (the three cycles are of 7, 8 and 5: series k and k + 7 still differ in marker and line)
SERIES_MARKERS = ("o", "s", "^", "D", "v", "P", "X", "*")
SERIES_LINESTYLES = ("-", "--", "-.", ":", (0, (5, 1, 1, 1, 1, 1)))
# what became unstable (bands, hatching, map cells)
UNSTABLE_COLOR = OKABE_ITO["vermillion"]
# the categories of the stability maps (`sphshock.studies.stability.CATEGORIES`, and the
# summary's completed / unstable / not run): apart under every simulated colour blindness,
# and in lightness (stable dark blue, unstable vermillion, inaccurate yellow)
STATUS_COLORS = {
    "stable": OKABE_ITO["blue"],
    "inaccurate": OKABE_ITO["yellow"],
    "unstable": UNSTABLE_COLOR,
    "under-resolved": OKABE_ITO["reddish purple"],
    "unmeasured": "#595959",
    "not run": "#ececec",
}


def series(k: int) -> dict:
    """Colour, marker and line style of the `k`-th series (keywords of ``ax.plot``): each
    cycles on its own, so that two series differ in at least one besides colour."""
    return {
        "color": SERIES_COLORS[k % len(SERIES_COLORS)],
        "marker": SERIES_MARKERS[k % len(SERIES_MARKERS)],
        "linestyle": SERIES_LINESTYLES[k % len(SERIES_LINESTYLES)],
    }


def text_color_on(background) -> str:
    """Black or white, whichever reads better on `background` (a cell's colour)."""
    from matplotlib.colors import to_rgb

    r, g, b = to_rgb(background)
    return "black" if 0.299 * r + 0.587 * g + 0.114 * b > 0.55 else "white"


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
    """Write the figure to `path` atomically (no half-written file), then close it. The
    suffix chooses the format: .png (at `dpi`), or .pdf and .svg (vector). The file says
    what made it: a PNG's text chunks Software (sphshock and its commit), Source (the
    command line) and Creation Time (UTC); a PDF's Creator and Subject, an SVG's Creator
    and Source, the same."""
    path = Path(path)
    made = provenance(command("sphshock figure"))
    software = f"sphshock {code_version()}; {made['software_versions']}"
    source = command("sphshock figure")
    metadata = {
        ".png": {"Software": software, "Source": source, "Creation Time": made["date_created"]},
        ".pdf": {"Creator": software, "Subject": source},
        ".svg": {"Creator": software, "Source": source},
    }.get(path.suffix)
    try:
        with atomic_output(path, suffix=path.suffix) as tmp:
            fig.savefig(tmp, dpi=dpi, metadata=metadata)
    finally:
        pyplot().close(fig)
    return path


def figure_title(fig, text: str, fontsize: float = 10):
    """The figure's title above the panels, each line wrapped (at spaces) to fit the figure's
    width; constrained layout makes room for it."""
    import textwrap

    title = fig.suptitle(text, fontsize=fontsize)
    renderer = fig.canvas.get_renderer()
    room = fig.bbox.width - 0.4 * fig.dpi

    def width(lines: str) -> float:
        title.set_text(lines)
        return title.get_window_extent(renderer).width

    fitted = []
    for line in text.split("\n"):
        chars, wrapped = len(line), line
        while chars > 20 and width(wrapped) > room:
            chars = int(chars * min(0.9, room / width(wrapped)))
            wrapped = textwrap.fill(line, chars)
        fitted.append(wrapped)
    title.set_text("\n".join(fitted))
    return title


def figure_legend(fig, handles, labels=None, ncol: int = 2, fontsize: float = 8):
    """One legend for the whole figure, below the panels.

    The figure is drawn with constrained layout (``layout="constrained"``), which makes room
    for a legend placed ``outside``. The legend takes `ncol` columns, fewer if they would be
    wider than the figure (and its labels are wrapped if even one column would be); the
    figure grows by the legend's height so that the panels keep their size."""
    import textwrap

    if not handles:
        return None
    labels = [h.get_label() for h in handles] if labels is None else list(labels)
    renderer = fig.canvas.get_renderer()
    room = fig.bbox.width - 0.2 * fig.dpi  # the layout's padding at both sides
    options = {"loc": "outside lower center", "fontsize": fontsize, "frameon": False}
    columns, shown = max(1, min(ncol, len(handles))), labels
    while True:
        legend = fig.legend(handles, shown, ncol=columns, **options)
        width = legend.get_window_extent(renderer).width
        longest = max(len(line) for label in shown for line in label.split("\n"))
        if width <= room or (columns == 1 and longest <= 20):
            break
        legend.remove()
        if columns > 1:
            columns -= 1
        else:
            chars = int(longest * min(0.9, room / width))
            shown = [textwrap.fill(label, chars) for label in labels]
    fig.set_figheight(fig.get_figheight() + legend.get_window_extent(renderer).height / fig.dpi)
    return legend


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
