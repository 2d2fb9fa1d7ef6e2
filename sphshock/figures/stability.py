"""The stability map: density ratio against Ca ratio, per layout and alpha_rho, coloured by
stable / inaccurate / unstable (the classification of `studies.stability`)."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pandas as pd

from sphshock.studies.grid import AXES
from sphshock.studies.stability import CATEGORIES, MAIN_AXES, answer_lines


def stability_map_figure(
    table: pd.DataFrame, lim: pd.DataFrame, path, n_per_length: int | None = None
) -> Path:
    """Panels layout x (scheme, alpha_rho) (and any further case axis that varies, e.g. the
    interface treatment); in each, density ratio across and Ca ratio down (rows of other
    resolutions below, for the Ca ratios run there); cells coloured by category, unstable and
    under-resolved cells with the time the run stopped."""
    from sphshock.figures.style import STATUS_COLORS as COLORS
    from sphshock.figures.style import (
        figure_legend,
        figure_title,
        pyplot,
        save_figure,
        text_color_on,
    )

    plt = pyplot()
    from matplotlib.colors import ListedColormap
    from matplotlib.patches import Patch

    n_map = int(n_per_length or table["n_per_length"].value_counts().idxmax())
    extra = [a for a in AXES if a not in MAIN_AXES and a in table and table[a].nunique() > 1]
    # one column per (further axes, alpha_rho) that was run: e.g. paper at 0, 0.4, 0.8 and
    # riemann at its own 1
    table = table.assign(
        column=[
            ", ".join([*(str(v) for v in values[:-1]), f"alpha_rho = {values[-1]:g}"])
            for values in zip(*(table[a] for a in [*extra, "alpha_rho"]))
        ]
    )
    layouts = list(dict.fromkeys(table["layout"]))
    alphas = list(dict.fromkeys(table.sort_values([*extra, "alpha_rho"], kind="stable")["column"]))
    ratios = sorted(table["density_ratio"].unique())
    rows = [
        (n_map, c)
        for c in sorted(
            table.loc[table["n_per_length"] == n_map, "Ca_ratio"].unique(), reverse=True
        )
    ]
    rows += sorted(
        {(int(n), c) for n, c in zip(table["n_per_length"], table["Ca_ratio"]) if n != n_map},
        key=lambda r: (r[0], -r[1]),
    )
    names = ["not run", *CATEGORIES]
    cmap = ListedColormap([COLORS[n] for n in names])
    fig, axes = plt.subplots(
        len(layouts),
        len(alphas),
        squeeze=False,
        sharex=True,
        sharey=True,
        figsize=(2.6 * len(alphas) + 1.6, 0.42 * len(rows) * len(layouts) + 2.4),
        layout="constrained",
    )
    index = table.set_index(["layout", "n_per_length", "Ca_ratio", "column", "density_ratio"])
    for r, layout in enumerate(layouts):
        for c, alpha in enumerate(alphas):
            ax = axes[r, c]
            grid = np.zeros((len(rows), len(ratios)))
            for i, (n, ca) in enumerate(rows):
                for j, d in enumerate(ratios):
                    key = (layout, n, ca, alpha, d)
                    if key not in index.index:
                        continue
                    case = index.loc[key]
                    grid[i, j] = names.index(case["category"])
                    if case["category"] in ("unstable", "under-resolved"):
                        ax.text(
                            j,
                            i,
                            f"{case['failure_time']:.2f}",
                            ha="center",
                            va="center",
                            fontsize=6,
                            color=text_color_on(COLORS[case["category"]]),
                        )
                    elif case["category"] == "inaccurate":
                        text = (
                            f"{100 * case['error']:.0f}%" if case["error"] < 10 else f">{1000:d}%"
                        )
                        ax.text(
                            j,
                            i,
                            text,
                            ha="center",
                            va="center",
                            fontsize=6,
                            color=text_color_on(COLORS["inaccurate"]),
                        )
            ax.imshow(grid, cmap=cmap, vmin=-0.5, vmax=len(names) - 0.5, aspect="auto")
            if n_map in index.index.get_level_values("n_per_length"):
                ax.axhline(len([1 for n, _ in rows if n == n_map]) - 0.5, color="k", lw=0.8)
            ax.set_xticks(range(len(ratios)))
            ax.set_xticklabels([f"{d:g}" for d in ratios], rotation=60, fontsize=7)
            ax.set_yticks(range(len(rows)))
            ax.set_yticklabels(
                [f"Ca {ca:g}" + ("" if n == n_map else f", n {n}") for n, ca in rows], fontsize=7
            )
            ax.set_title(f"{layout}, {alpha}", fontsize=9)
            if r == len(layouts) - 1:
                ax.set_xlabel("density ratio rho0(beta)/rho0(alpha)", fontsize=8)
        axes[r, 0].set_ylabel("Ca ratio of beta", fontsize=8)
    threshold = table.attrs.get("threshold", np.nan)
    measure = table.attrs.get("measure", "")
    answer = _equal_stiffness_answer(lim)
    figure_title(
        fig,
        f"Stability map, n_per_length = {n_map} (rows below the line: other "
        "resolutions). Largest density ratio stable at Ca ratio 1:\n" + "\n".join(answer),
        fontsize=8,
    )
    figure_legend(
        fig,
        [
            Patch(color=COLORS["stable"], label="stable"),
            Patch(
                color=COLORS["inaccurate"],
                label=f"completed, {measure} > {threshold:g} (number: the error)",
            ),
            Patch(color=COLORS["unstable"], label="unstable (number: time it stopped)"),
            Patch(
                color=COLORS["under-resolved"],
                label="under-resolved: a layer thinner than 2 h (number: time it stopped)",
            ),
            Patch(color=COLORS["unmeasured"], label="completed, no plateau to measure"),
            Patch(color=COLORS["not run"], label="not run"),
        ],
        ncol=3,
    )
    return save_figure(fig, path)


def _equal_stiffness_answer(lim: pd.DataFrame) -> list[str]:
    """The answer lines at equal stiffness (Ca ratio 1), one per scheme (or further axis)
    and alpha_rho, for the title."""
    lines, prefix, keep = [], "", False
    for line in answer_lines(lim):
        if line.endswith(":") and not line.startswith("Largest"):
            prefix = line[:-1] + ", "
        elif line.startswith("Largest"):
            keep = "equal stiffness" in line
        elif keep:
            lines.append(prefix + line.strip())
    return lines
