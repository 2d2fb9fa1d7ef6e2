"""Interface treatments side by side (issue 8): the comparison behind `snakemake treatments`.

The treatments are the forms of the dissipative density term, ``effects.mass_flux_form``:
``paper`` (eq. 23), ``volume`` (23 with the density relaxed to the particle spacing) and
``delta`` (delta-SPH density diffusion in pressure form). The config block
``treatments:`` declares grids like the main study's (with ``mass_flux_form`` as an axis);
its runs are ordinary cases under ``results/runs/`` and their summary is
`sphshock.summary`'s. This module reduces that summary to one row per case
(`case_measures`), draws the work-precision comparison (`work_precision_figure`), and
checks the issue's headline on the paper's benchmark (`headline`).
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

import numpy as np
import pandas as pd
import xarray as xr

from .effects import FORM_MEANING
from .scene import MASS_FLUX_FORMS
from .io import read_netcdf, write_csv, write_text
from .study import AXES, Case, Study, StudyError
from .summary_figures import MIN_PLATEAU_PARTICLES

TREATMENTS_DIR = "results/treatments"

# per-case measures: name -> (summary variable, rows of the error table it is taken over,
# axis label)
MEASURES = {
    "plateau_rho_error": ("rho_mean_rel_error", "plateau", "plateau density error"),
    "plateau_p_error": ("p_mean_rel_error", "plateau", "plateau pressure error"),
    "oscillation": ("oscillation", "interface", "interface oscillation"),
    "shock_position_error": ("position_error_dx", "shock", "shock position error (spacings)"),
    "l1_rho": ("l1_rho", "profile", "L1 error of the density profile"),
}
MEANINGS = {
    "plateau_rho_error": "mean relative error of rho on the worst plateau beside an interface",
    "plateau_p_error": "mean relative error of p on the worst plateau beside an interface",
    "oscillation": "max |p - p_exact| within 3 h of an interface, relative to its pressure",
    "shock_position_error": "worst shock position error, in initial particle spacings",
    "l1_rho": "volume-weighted L1 error of the whole density profile, relative",
}
# The cost axis: CPU time of the time loop. On an idle core it equals the wall time; on a
# shared machine it is the steadier of the two.
COST = "cpu_seconds"


def treatments_study(config: dict) -> Study:
    """The Study of the config's ``treatments:`` grids (layouts shared with the main study)."""
    block = config.get("treatments") or {}
    if not block.get("grids"):
        raise StudyError("treatments: give at least one grid under treatments.grids")
    return Study({**config, "grids": block["grids"]})


# --- per-case measures ----------------------------------------------------------------------

def case_measures(ds: xr.Dataset) -> pd.DataFrame:
    """One row per case of a summary: its axes, cost, status and the MEASURES.

    Each measure is the worst (largest absolute value) over output times and over the
    table rows of its kind; plateau measures count the headline plateaus (beside a
    material interface) with at least MIN_PLATEAU_PARTICLES particles.
    """
    kind = ds["kind"]
    worst = {}
    for name, (variable, rows, _) in MEASURES.items():
        if variable not in ds:
            continue
        mask = kind == rows
        if rows == "plateau":
            mask = mask & (ds["headline"] == 1) & (ds["table_n_particles"] >= MIN_PLATEAU_PARTICLES)
        values = abs(ds[variable]).where(mask)
        worst[name] = values.max(dim=["time", "plateau"], skipna=True)
    frame = xr.Dataset(worst).merge(ds[["wall_seconds", "cpu_seconds", "completed", "t_reached",
                                         "particle_steps_per_second", "n_particles"]],
                                    compat="override").to_dataframe().reset_index()
    frame = frame[np.isfinite(frame["completed"].astype(float))]
    keep = [*AXES, "completed", "t_reached", "wall_seconds", "cpu_seconds",
            "particle_steps_per_second",
            "n_particles", *worst]
    return frame[[c for c in keep if c in frame.columns]].reset_index(drop=True)


# --- the figure -----------------------------------------------------------------------------

FORM_COLORS = {"paper": "tab:blue", "volume": "tab:green", "delta": "tab:orange"}
ALPHA_MARKERS = ["o", "s", "^", "D", "v", "P"]


def work_precision_figure(measures: pd.DataFrame, path, rows=("plateau_rho_error",
                                                              "oscillation", "l1_rho"),
                          layouts: list[str] | None = None) -> Path:
    """Error against cost for every treatment, one column per layout, one row per measure.

    Colour: the treatment; marker: its strength alpha_rho; the points of one (treatment,
    alpha_rho) are joined across resolutions (n_per_length written at the finest).
    Runs that became unstable are crosses along the top, at the time they took.
    """
    from .plotting import legend_below, plain_log_axes, pyplot, save_figure
    from .summary_figures import ND
    plt = pyplot()
    from matplotlib.lines import Line2D
    layouts = layouts or list(dict.fromkeys(measures["layout"]))
    alphas = sorted(set(measures["alpha_rho"]))
    fig, axes = plt.subplots(len(rows), len(layouts), figsize=(5.0 * len(layouts),
                                                              3.2 * len(rows) + 1.8),
                             squeeze=False)
    for col, layout in enumerate(layouts):
        here = measures[measures["layout"] == layout]
        for row, name in enumerate(rows):
            ax = axes[row, col]
            for (form, alpha), group in here.groupby(["mass_flux_form", "alpha_rho"]):
                group = group.sort_values("n_per_length")
                ok = group[group["completed"] == 1]
                marker = ALPHA_MARKERS[alphas.index(alpha) % len(ALPHA_MARKERS)]
                color = FORM_COLORS.get(form, "k")
                ax.loglog(ok[COST], ok[name], marker=marker, color=color, lw=1.2, ms=5)
                bad = group[group["completed"] != 1]
                ax.plot(bad[COST], np.full(len(bad), 0.97), "x", color=color, ms=7, mew=1.6,
                        transform=ax.get_xaxis_transform())
                if len(ok) and row == 0:
                    last = ok.iloc[-1]
                    ax.annotate(f"n={int(last['n_per_length'])}", (last[COST], last[name]),
                                fontsize=7, textcoords="offset points", xytext=(3, 3),
                                color=color)
            ax.grid(True, which="both", alpha=0.25)
            plain_log_axes(ax)
            ax.set_xlabel("CPU time of the run (s)")
            if col == 0:
                ax.set_ylabel(f"{MEASURES[name][2]} ({ND})", fontsize=9)
            if row == 0:
                n_range = sorted(set(here["n_per_length"]))
                ax.set_title(f"layout {layout}\n(n_per_length {', '.join(map(str, n_range))})",
                             fontsize=10)
    handles = [Line2D([], [], color=FORM_COLORS.get(f, "k"), lw=3,
                      label=f"{f}: {FORM_MEANING[f]}")
               for f in MASS_FLUX_FORMS if f in set(measures["mass_flux_form"])]
    handles += [Line2D([], [], color="grey", marker=ALPHA_MARKERS[k % len(ALPHA_MARKERS)],
                       ls="", label=f"alpha_rho {a:g}") for k, a in enumerate(alphas)]
    handles += [Line2D([], [], color="grey", marker="x", ls="",
                       label="became unstable (at its CPU time)")]
    handles += [Line2D([], [], ls="", label=f"{MEASURES[r][2]}: {MEANINGS[r]}") for r in rows]
    fig.suptitle("Interface treatments on the work-precision plane: error against cost "
                 "(lower left is better; each line: one treatment and strength, resolution "
                 "rising along it)", fontsize=10)
    legend_below(fig, handles, top=0.97)
    return save_figure(fig, path)


# --- the headline on the paper's benchmark -------------------------------------------

def headline(run_path, margins=(4.0, 10.0)) -> list[dict]:
    """Signed mean errors of rho and p on the first plateau at t = 0.1 (both sides of the
    gamma|alpha contact) and on both sides of the alpha|beta interface at t = 0.2, for
    plateau margins of a few and of many smoothing lengths."""
    from .errors import error_table
    ds = read_netcdf(run_path)
    out = []
    for margin in margins:
        table = error_table(ds, margin_h=margin).to_dataframe()
        plateaus = table[(table["kind"] == "plateau") & (table["headline"] == 1)]
        first = plateaus[np.isclose(plateaus["time"], 0.1) & (plateaus["x_right"] < 0.7)]
        later = plateaus[np.isclose(plateaus["time"], 0.2)]
        interface = table[(table["kind"] == "interface") & np.isclose(table["time"], 0.2)
                          & (table["material"] == "alpha|beta")]
        rows = [("t=0.1 first plateau", first)]
        if len(interface):
            x_face = float(interface["x_left"].iloc[0])
            rows += [("t=0.2 alpha side of alpha|beta", later[np.isclose(later["x_right"], x_face)]),
                     ("t=0.2 beta side of alpha|beta", later[np.isclose(later["x_left"], x_face)])]
        for label, part in rows:
            if part.empty:
                continue
            weights = part["n_particles"].astype(float)
            out.append({"where": label, "margin_h": margin,
                        "exact_rho": float(part["exact_rho"].iloc[0]),
                        "exact_p": float(part["exact_p"].iloc[0]),
                        "rho_bias": float(np.average(part["rho_mean_bias"], weights=weights)),
                        "p_bias": float(np.average(part["p_mean_bias"], weights=weights)),
                        "n_particles": int(weights.sum())})
    return out


def headline_text(results: dict, oscillation: dict, layout: str, n_per_length: int) -> str:
    """The headline table: per treatment, signed plateau errors and the oscillation."""
    lines = [f"Interface treatments, layout {layout} at n_per_length {n_per_length}: signed mean "
             "errors of the plateaus; oscillation: worst over the output times", ""]
    header = f"{'treatment':<22}{'where':<34}{'margin':>7}{'rho':>9}{'p':>9}"
    lines.append(header + f"{'oscillation':>13}")
    for key, rows in results.items():
        for k, row in enumerate(rows):
            osc = f"{oscillation[key]:13.4f}" if k == 0 else ""
            lines.append(f"{key:<22}{row['where']:<34}{row['margin_h']:>6g}h"
                         f"{row['rho_bias']:>+9.3%}{row['p_bias']:>+9.3%}{osc}")
    return "\n".join(lines) + "\n"


# --- command line -----------------------------------------------------------------------------

def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(prog="python -m sphshock.treatments",
                                     description="compare the interface treatments of a study")
    parser.add_argument("summary", type=Path, help="the treatments summary (.nc)")
    parser.add_argument("--figure", type=Path, required=True, help="work-precision PNG")
    parser.add_argument("--table", type=Path, required=True, help="per-case measures (CSV)")
    parser.add_argument("--headline", type=Path, help="headline text file (paper's benchmark)")
    parser.add_argument("--headline-layout", default="sandwich")
    parser.add_argument("--headline-n", type=int, default=400)
    parser.add_argument("--layouts", nargs="+", help="layouts in the order of the figure")
    args = parser.parse_args(argv)

    ds = read_netcdf(args.summary)
    measures = case_measures(ds)
    write_csv(measures, args.table)
    work_precision_figure(measures, args.figure, layouts=args.layouts)
    if args.headline:
        chosen = measures[(measures["layout"] == args.headline_layout)
                          & (measures["n_per_length"] == args.headline_n)
                          & (measures["completed"] == 1)]
        results, oscillation = {}, {}
        for _, row in chosen.sort_values(["mass_flux_form", "alpha_rho"]).iterrows():
            case = Case(row["layout"], int(row["n_per_length"]), float(row["Ca_ratio"]),
                        float(row["impedance_ratio"]), float(row["alpha_rho"]),
                        mass_flux_form=row["mass_flux_form"])
            key = f"{row['mass_flux_form']} alpha_rho={row['alpha_rho']:g}"
            results[key] = headline(case.run_path)
            oscillation[key] = float(row["oscillation"])
        text = headline_text(results, oscillation, args.headline_layout, args.headline_n)
        write_text(text, args.headline)
        print(text)
    print(f"sphshock treatments: {len(measures)} cases -> {args.table}, {args.figure}",
          file=sys.stderr)
    return 0


if __name__ == "__main__":
    sys.exit(main())
