"""Interface treatments side by side: the comparison behind `snakemake treatments`.

The treatments are the forms of the paper scheme's dissipative density term,
``effects.mass_flux_form``: ``paper`` (eq. 23), ``volume`` (23 with the density relaxed to
the particle spacing) and ``delta`` (delta-SPH density diffusion in pressure form), and
beside them the ``riemann`` scheme (``numerics.scheme``; its pressure-jump term has no
forms), each case's ``treatment``. The config block
``treatments:`` declares grids like the main study's (with ``mass_flux_form`` as an axis);
its runs are ordinary cases under ``results/runs/`` and their summary is
`sphshock.studies.summary`'s. This module reduces that summary to one row per case
(`case_measures`), draws the work-precision comparison (`work_precision_figure`), and
checks the headline on the paper's benchmark (`headline`).
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pandas as pd
import xarray as xr

from sphshock.analysis.selection import MIN_PLATEAU_PARTICLES
from sphshock.io import read_netcdf

from .base import option_words
from .grid import AXES, Case, Study, StudyError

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


class TreatmentsStudy(Study):
    """The Study of the config's ``treatments:`` grids (layouts shared with the main study),
    summarised under `TREATMENTS_DIR` and compared by `sphshock treatments`."""

    name = "treatments"
    section = "treatments"
    summary_dir = TREATMENTS_DIR
    figure_verb = ("treatments",)

    def __init__(self, config: dict, workdir: str | Path = "."):
        block = config.get("treatments") or {}
        if not block.get("grids"):
            raise StudyError("treatments: give at least one grid under treatments.grids")
        super().__init__({**config, "grids": block["grids"]}, workdir)

    def figure_options(self) -> list[str]:
        """The headline's layout and resolution and the figure's layouts, of
        `sphshock treatments`."""
        block = self.config["treatments"]
        return option_words(
            ("--headline-layout", block["headline_layout"]),
            ("--headline-n", block["headline_n_per_length"]),
            ("--layouts", self.used_layouts()),
        )


def treatments_study(config: dict, workdir: str | Path = ".") -> TreatmentsStudy:
    """The treatments' cases (`TreatmentsStudy`)."""
    return TreatmentsStudy(config, workdir)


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
    frame = (
        xr.Dataset(worst)
        .merge(
            ds[
                [
                    "wall_seconds",
                    "cpu_seconds",
                    "completed",
                    "t_reached",
                    "particle_steps_per_second",
                    "n_particles",
                ]
            ],
            compat="override",
        )
        .to_dataframe()
        .reset_index()
    )
    frame = frame[np.isfinite(frame["completed"].astype(float))]
    # the paper scheme's forms and the riemann scheme (which has no forms) side by side
    scheme = frame["scheme"] if "scheme" in frame else pd.Series("paper", index=frame.index)
    frame["treatment"] = np.where(scheme == "paper", frame["mass_flux_form"], scheme)
    keep = [
        *AXES,
        "treatment",
        "completed",
        "t_reached",
        "wall_seconds",
        "cpu_seconds",
        "particle_steps_per_second",
        "n_particles",
        *worst,
    ]
    return frame[[c for c in keep if c in frame.columns]].reset_index(drop=True)


# --- the headline on the paper's benchmark -------------------------------------------


def headline(run_path, margins=(4.0, 10.0)) -> list[dict]:
    """Signed mean errors of rho and p on the first plateau at t = 0.1 (both sides of the
    gamma|alpha contact) and on both sides of the alpha|beta interface at t = 0.2, for
    plateau margins of a few and of many smoothing lengths."""
    from sphshock.analysis.plateau_errors import error_table

    ds = read_netcdf(run_path)
    out = []
    for margin in margins:
        table = error_table(ds, margin_h=margin).to_dataframe()
        plateaus = table[(table["kind"] == "plateau") & (table["headline"] == 1)]
        first = plateaus[np.isclose(plateaus["time"], 0.1) & (plateaus["x_right"] < 0.7)]
        later = plateaus[np.isclose(plateaus["time"], 0.2)]
        interface = table[
            (table["kind"] == "interface")
            & np.isclose(table["time"], 0.2)
            & (table["material"] == "alpha|beta")
        ]
        rows = [("t=0.1 first plateau", first)]
        if len(interface):
            x_face = float(interface["x_left"].iloc[0])
            rows += [
                ("t=0.2 alpha side of alpha|beta", later[np.isclose(later["x_right"], x_face)]),
                ("t=0.2 beta side of alpha|beta", later[np.isclose(later["x_left"], x_face)]),
            ]
        for label, part in rows:
            weights = part["n_particles"].astype(float)
            if part.empty or weights.sum() == 0:  # no particle inside the margins
                continue
            out.append(
                {
                    "where": label,
                    "margin_h": margin,
                    "exact_rho": float(part["exact_rho"].iloc[0]),
                    "exact_p": float(part["exact_p"].iloc[0]),
                    "rho_bias": float(np.average(part["rho_mean_bias"], weights=weights)),
                    "p_bias": float(np.average(part["p_mean_bias"], weights=weights)),
                    "n_particles": int(weights.sum()),
                }
            )
    return out


def headline_text(results: dict, oscillation: dict, layout: str, n_per_length: int) -> str:
    """The headline table: per treatment, signed plateau errors and the oscillation."""
    lines = [
        f"Interface treatments, layout {layout} at n_per_length {n_per_length}: signed mean "
        "errors of the plateaus; oscillation: worst over the output times",
        "",
    ]
    header = f"{'treatment':<22}{'where':<34}{'margin':>7}{'rho':>9}{'p':>9}"
    lines.append(header + f"{'oscillation':>13}")
    for key, rows in results.items():
        for k, row in enumerate(rows):
            osc = f"{oscillation[key]:13.4f}" if k == 0 else ""
            lines.append(
                f"{key:<22}{row['where']:<34}{row['margin_h']:>6g}h"
                f"{row['rho_bias']:>+9.3%}{row['p_bias']:>+9.3%}{osc}"
            )
    return "\n".join(lines) + "\n"


def headline_report(measures: pd.DataFrame, layout: str, n_per_length: int) -> str:
    """The headline text of the completed cases of one layout and resolution: per treatment
    and alpha_rho the plateau errors of `headline` and the interface oscillation."""
    chosen = measures[
        (measures["layout"] == layout)
        & (measures["n_per_length"] == n_per_length)
        & (measures["completed"] == 1)
    ]
    results, oscillation = {}, {}
    for _, row in chosen.sort_values(["treatment", "alpha_rho"]).iterrows():
        case = Case(
            row["layout"],
            int(row["n_per_length"]),
            float(row["Ca_ratio"]),
            float(row["impedance_ratio"]),
            float(row["alpha_rho"]),
            mass_flux_form=row["mass_flux_form"],
            scheme=row.get("scheme", "paper"),
        )
        key = f"{row['treatment']} alpha_rho={row['alpha_rho']:g}"
        results[key] = headline(case.run_path)
        oscillation[key] = float(row["oscillation"])
    return headline_text(results, oscillation, layout, n_per_length)
