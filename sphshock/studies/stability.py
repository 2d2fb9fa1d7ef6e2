"""The stability map: where the scheme stays stable, and the largest density ratio it handles.

The study is the ``stability:`` block of the workflow config (``snakemake -j2 stability_map``,
not part of the default sweep): its ``grids`` are expanded exactly like the study's
(`sphshock.studies.grid.Study`, with the config's ``t_end``, ``output_times`` and time
step), so each
case is an ordinary run under ``results/runs/`` made by the ``simulate`` rule, and the
summary (`sphshock.studies.summary`) gathers each run's status and error table. This module reads
that summary and

- **classifies each case** (`classify`):
  ``unstable``   the run was stopped by the stability guard (its criterion and time kept),
                 or it completed with particles apart where the exact solution has no gap
                 (outcome ``separated``, `sphshock.sph.separation`);
  ``under-resolved`` it was stopped after a layer (or the compressed zone of one) became
                 thinner than 2 h of its neighbours (`sphshock.sph.resolution`): the
                 resolution, not the scheme, gave out; it does not end the stable reach of
                 the limits below, but it ends the accurate one;
  ``inaccurate`` it completed, but the worst plateau error ``measure`` over the output times
                 and the headline plateaus (`sphshock.analysis.selection.worst_over_table`: the
                 disturbed plateaus beside a material interface with at least 5 particles in
                 their interior) is above ``threshold``;
  ``stable``     it completed within the threshold;
  ``unmeasured`` it completed, but no headline plateau kept 5 particles to measure (thin
                 plateaus at a coarse resolution) or the error table failed; counted stable
                 and, for want of a measure, accurate;
- **reads off the limiting density ratio** (`limits`): for each layout, resolution, alpha_rho
  and Ca ratio, and for each order (the inner layer beta lighter than alpha, density ratio
  below 1, or heavier), the largest contrast D = max(d, 1/d) of the grid such that the case
  of every contrast up to D of that order completed (``stable_up_to``; ``accurate_up_to``
  also asks that none be inaccurate), and the first contrast beyond it that does not;
- **draws the map** (`stability_map_figure`): one panel per layout and alpha_rho, density
  ratio across, Ca ratio (and the Ca ratios run at further resolutions) down.

The answer to the paper's open question is `answer_lines`: per alpha_rho the largest density
ratio of each order that is stable on every layout and resolution of the grid at equal
stiffness (Ca ratio 1), and the same over all Ca ratios. Run as
``sphshock stability-map SUMMARY.nc ...`` (see ``--help``). Figures are drawn
with matplotlib (Agg), imported only there.
"""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pandas as pd
import xarray as xr

from .base import option_words
from .grid import AXES, Study, density_ratio

STABILITY_DIR = "results/stability"
# the axes the map is drawn over; any other case axis (e.g. an interface treatment) names
# its own panels
MAIN_AXES = ("layout", "n_per_length", "Ca_ratio", "impedance_ratio", "alpha_rho")
CATEGORIES = ("stable", "inaccurate", "unstable", "under-resolved", "unmeasured")
# (their colours: sphshock.figures.style.STATUS_COLORS)
ORDERS = {
    "lighter": "beta lighter than alpha (density ratio 1:D)",
    "heavier": "beta heavier than alpha (density ratio D:1)",
}


# --- the study --------------------------------------------------------------------------


def stability_config(config: dict) -> dict:
    """The workflow config with the stability block's grids in place of the study's."""
    block = config.get("stability")
    if not block:
        raise ValueError("the config has no stability: block")
    return {**config, "grids": block["grids"]}


class StabilityStudy(Study):
    """The stability map's cases: a `Study` of the block's grids (runs at the sweep's
    paths), summarised under `STABILITY_DIR` and drawn by `sphshock stability-map`."""

    name = "stability"
    section = "stability"
    summary_dir = STABILITY_DIR
    reference_section = "stability"
    figure_verb = ("stability-map",)

    def __init__(self, config: dict, workdir: str | Path = "."):
        super().__init__(stability_config(config), workdir)

    def figure_options(self) -> list[str]:
        """``--measure``, ``--threshold`` and ``--n-per-length`` (the block's, else the
        first case's) of `sphshock stability-map`."""
        block = self.config["stability"]
        n = block.get("n_per_length") or self.cases[0].n_per_length
        return option_words(
            ("--measure", block["measure"]),
            ("--threshold", block["threshold"]),
            ("--n-per-length", n),
        )


def stability_study(config: dict, workdir: str | Path = ".") -> StabilityStudy:
    """The stability map's cases (`StabilityStudy`)."""
    return StabilityStudy(config, workdir)


# --- classification -----------------------------------------------------------------------


def classify(
    ds: xr.Dataset, measure: str = "p_mean_rel_error", threshold: float = 0.1
) -> pd.DataFrame:
    """One row per case of a summary: its axes, density ratio, status, error and category."""
    from sphshock.analysis.selection import worst_over_table

    names = [
        n
        for n in (
            "completed",
            "outcome",
            "failure_time",
            "failure_criterion",
            "t_reached",
            "errors_status",
        )
        if n in ds
    ]
    frame = ds[names].to_dataframe().reset_index()
    frame = frame[np.isfinite(frame["completed"].astype(float))].copy()
    frame = frame[[*AXES, *names]]
    if measure in ds:
        worst = worst_over_table(ds, measure).to_dataframe(name="error").reset_index()
        frame = frame.merge(worst[[*AXES, "error"]], on=list(AXES), how="left")
    else:
        frame["error"] = np.nan
    frame["density_ratio"] = [
        density_ratio(c, z) for c, z in zip(frame["Ca_ratio"], frame["impedance_ratio"])
    ]
    status = frame.get("errors_status", pd.Series("ok", index=frame.index)).astype(str)

    def category(row, ok):
        if row["completed"] != 1 or row.get("outcome") == "separated":
            return "under-resolved" if row.get("outcome") == "under-resolved" else "unstable"
        if ok != "ok" or not np.isfinite(row["error"]):
            return "unmeasured"
        return "inaccurate" if row["error"] > threshold else "stable"

    frame["category"] = [category(row, ok) for (_, row), ok in zip(frame.iterrows(), status)]
    frame.attrs.update(measure=measure, threshold=threshold)
    return frame.sort_values([*AXES]).reset_index(drop=True)


# --- the limiting density ratio -------------------------------------------------------------


def _order(d: float) -> str | None:
    return None if math.isclose(d, 1.0) else ("lighter" if d < 1 else "heavier")


def limits(table: pd.DataFrame) -> pd.DataFrame:
    """Per layout, n_per_length, alpha_rho, Ca ratio and order: how far the contrast goes.

    Columns ``stable_up_to`` (the largest contrast D such that every contrast of the grid up
    to D completed; 1 when only equal densities do; NaN when not even those, or not run),
    ``unstable_at`` (the first contrast beyond it that did not complete; NaN: none did not),
    ``accurate_up_to`` and ``inaccurate_at`` (the same, asking also that the error stay
    within the threshold; an unmeasured case counts as accurate).
    """
    rows = []
    # every case axis except the impedance ratio, which the density ratio replaces here
    keys = [
        "layout",
        "n_per_length",
        *[a for a in AXES if a not in MAIN_AXES],
        "alpha_rho",
        "Ca_ratio",
    ]
    for key, group in table.groupby(keys, sort=True):
        equal = group[np.isclose(group["density_ratio"], 1.0)]
        for order in ORDERS:
            same = group[[_order(d) == order for d in group["density_ratio"]]]
            if same.empty:
                continue
            contrast = np.maximum(same["density_ratio"], 1.0 / same["density_ratio"])
            same = same.assign(contrast=contrast).sort_values("contrast")
            record = dict(zip(keys, key), order=order)
            equal_category = equal["category"].iloc[0] if not equal.empty else None
            for name, bad in (
                ("stable", ("unstable",)),
                ("accurate", ("unstable", "inaccurate", "under-resolved")),
            ):
                if equal_category in bad:  # not even equal densities
                    reach, first_bad = np.nan, 1.0
                else:
                    reach, first_bad = 1.0, np.nan
                    for contrast, category in zip(same["contrast"], same["category"]):
                        if category in bad:
                            first_bad = contrast
                            break
                        reach = contrast
                record[f"{name}_up_to"] = reach
                record[f"{'un' if name == 'stable' else 'in'}{name}_at"] = first_bad
            record["largest_in_grid"] = float(same["contrast"].max())
            rows.append(record)
    return pd.DataFrame(rows)


def _ratio(order: str, contrast: float) -> str:
    if not np.isfinite(contrast):
        return "none"
    text = f"{contrast:g}"
    return f"1:{text}" if order == "lighter" else f"{text}:1"


def combined_limits(lim: pd.DataFrame, Ca_ratios=None) -> pd.DataFrame:
    """Per alpha_rho and order: the smallest reach over layouts, resolutions and the given
    Ca ratios (all when None), i.e. what holds for every one of them; with the first failing
    contrast of that weakest case."""
    sel = lim if Ca_ratios is None else lim[lim["Ca_ratio"].isin(list(Ca_ratios))]
    rows = []
    for (alpha, order), group in sel.groupby(["alpha_rho", "order"], sort=True):
        record = {"alpha_rho": alpha, "order": order}
        for name, fail in (("stable", "unstable"), ("accurate", "inaccurate")):
            reach = group[f"{name}_up_to"].fillna(0.0)
            weakest = group.loc[reach.idxmin()]
            record[f"{name}_up_to"] = weakest[f"{name}_up_to"]
            record[f"{fail}_at"] = weakest[f"{fail}_at"]
            record[f"{name}_weakest"] = (
                f"{weakest['layout']}, n {int(weakest['n_per_length'])}, "
                f"Ca ratio {weakest['Ca_ratio']:g}"
            )
        record["largest_in_grid"] = group["largest_in_grid"].min()
        rows.append(record)
    return pd.DataFrame(rows)


def _reach(order, up_to, fail_at) -> str:
    if not np.isfinite(up_to):
        return "not even 1:1"
    if not np.isfinite(fail_at):
        return f"{_ratio(order, up_to)} (the largest in the grid)"
    return f"{_ratio(order, up_to)} ({_ratio(order, fail_at)} fails)"


def answer_lines(lim: pd.DataFrame) -> list[str]:
    """The one-line answers: per alpha_rho, the largest density ratio of each order (per value
    of any further case axis that varies, e.g. the interface treatment)."""
    extra = [a for a in AXES if a not in MAIN_AXES and a in lim and lim[a].nunique() > 1]
    if extra:
        lines = []
        for values, part in lim.groupby(extra, sort=True):
            values = values if isinstance(values, tuple) else (values,)
            lines.append(", ".join(f"{a} = {v}" for a, v in zip(extra, values)) + ":")
            lines += answer_lines(part.drop(columns=extra))
        return lines
    lines = []
    for label, cas in (
        ("equal stiffness (Ca ratio 1)", [1.0]),
        ("every Ca ratio of the grid", None),
    ):
        sel = lim if cas is None else lim[lim["Ca_ratio"].isin(cas)]
        if sel.empty:
            continue
        layouts = ", ".join(sorted(sel["layout"].unique()))
        ns = ", ".join(str(int(n)) for n in sorted(sel["n_per_length"].unique()))
        cas_text = ", ".join(f"{c:g}" for c in sorted(sel["Ca_ratio"].unique()))
        lines.append(
            f"Largest density ratio that stays stable, {label} (layouts {layouts}; "
            f"n_per_length {ns}; Ca ratios {cas_text}):"
        )
        comb = combined_limits(lim, cas)
        for alpha, group in comb.groupby("alpha_rho", sort=True):
            parts = []
            group = group.sort_values("order", key=lambda o: o.map(list(ORDERS).index))
            for _, row in group.iterrows():
                parts.append(
                    f"{'light layer' if row['order'] == 'lighter' else 'heavy layer'} "
                    + _reach(row["order"], row["stable_up_to"], row["unstable_at"])
                )
            lines.append(f"  alpha_rho = {alpha:g}: " + "; ".join(parts))
    return lines


def limits_text(table: pd.DataFrame, lim: pd.DataFrame) -> str:
    """The answer, then the counts per category and the reach per Ca ratio."""
    measure, threshold = table.attrs.get("measure", "?"), table.attrs.get("threshold", np.nan)
    counts = table["category"].value_counts()
    lines = answer_lines(lim)
    lines += [
        "",
        f"{len(table)} cases: " + ", ".join(f"{counts.get(c, 0)} {c}" for c in CATEGORIES),
        f"inaccurate: completed, but the worst {measure} over the output times and the "
        f"headline plateaus is above {threshold:g}",
        "",
        "Per layout, resolution, alpha_rho and Ca ratio (stable up to / accurate up to):",
    ]
    for _, row in lim.iterrows():
        lines.append(
            f"  {row['layout']:<9} n {int(row['n_per_length']):>4}  "
            f"alpha_rho {row['alpha_rho']:<4g} Ca ratio {row['Ca_ratio']:<7g} "
            f"{row['order']:<8} stable "
            f"{_reach(row['order'], row['stable_up_to'], row['unstable_at'])}"
            f"; accurate {_reach(row['order'], row['accurate_up_to'], row['inaccurate_at'])}"
        )
    unstable = table[table["category"] == "unstable"]
    if not unstable.empty:
        kinds = unstable["failure_criterion"].str.replace(r"[-+]?\d[\d.e+-]*", "X", regex=True)
        lines += [
            "",
            "Criteria that stopped the unstable runs: "
            + ", ".join(f"{n} x {c}" for c, n in kinds.value_counts().items()),
        ]
    return "\n".join(lines) + "\n"
