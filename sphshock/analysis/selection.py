"""Which error measures a summary holds, and the worst of one over a case's table.

Shared by the studies (classification, headlines) and the figures.
"""

from __future__ import annotations

import numpy as np
import xarray as xr


def one_form(ds: xr.Dataset, form: str = "paper", scheme: str = "paper") -> xr.Dataset:
    """The summary at one scheme and interface treatment (numerics.scheme, mass_flux_form),
    those axes dropped.

    The figures of the sweep compare alpha_rho, ratios and layouts for one treatment of the
    paper's scheme; the schemes and treatments are compared side by side by
    `sphshock.studies.treatments` and the stability map."""
    for axis, want in (("scheme", scheme), ("mass_flux_form", form)):
        if axis not in ds.dims:
            continue
        have = [str(v) for v in ds[axis].values]
        if want not in have:
            if len(have) != 1:
                raise ValueError(
                    f"the summary has no runs with {axis} {want!r} (it has {', '.join(have)})"
                )
            want = have[0]
        ds = ds.sel({axis: want}, drop=True)
    if "completed" in ds and "alpha_rho" in ds.dims:
        # strengths only the other schemes ran (riemann's 1) would be empty columns
        ds = ds.dropna("alpha_rho", how="all", subset=["completed"])
    return ds


def error_variables(ds: xr.Dataset) -> list[str]:
    """The summary's error-table variables: those over the table's keys (time, plateau)."""
    keys = {"time", "plateau"}
    return [
        name for name, var in ds.data_vars.items() if keys & set(var.dims) and var.dtype.kind == "f"
    ]


# The measures drawn by default (names of the error table of analysis.plateau_errors), and
# the one that picks the best alpha_rho: the L1 error of the whole density profile weighs
# the plateau bias of the mass flux against the oscillations it removes.
DEFAULT_MEASURES = (
    "rho_mean_rel_error",
    "p_mean_rel_error",
    "p_max_rel_error",
    "oscillation",
    "l1_rho",
)
BEST_BY = "l1_rho"
# Plateau measures are taken over the table's headline plateaus (disturbed plateaus beside
# a material interface) with at least this many particles in their interior: a plateau of
# one or two particles at a free surface says little about the scheme.
MIN_PLATEAU_PARTICLES = 5
PREFERRED = (
    ("rho", "mean", "rel"),
    ("p", "mean", "rel"),
    ("p", "max", "rel"),
    ("oscillation",),
    ("l1", "rho"),
)


def default_measures(ds: xr.Dataset, limit: int = 5) -> list[str]:
    """DEFAULT_MEASURES that the summary has; otherwise error variables matched by the
    words of PREFERRED, otherwise the first error variables."""
    names = error_variables(ds)
    chosen = [name for name in DEFAULT_MEASURES if name in names]
    if chosen:
        return chosen[:limit]
    for words in PREFERRED:
        for name in names:
            parts = name.lower().replace("-", "_").split("_")
            if name not in chosen and all(w in parts for w in words):
                chosen.append(name)
                break
    return chosen[:limit] or names[:limit]


def _is_plateau_measure(name: str) -> bool:
    return name.endswith(("_rel_error", "_bias"))


def _sel(var: xr.DataArray, point: dict) -> xr.DataArray:
    """`var` at the point, for the point's dimensions that `var` has."""
    return var.sel({k: v for k, v in point.items() if k in var.dims})


def worst_over_table(ds: xr.Dataset, name: str, point: dict | None = None) -> xr.DataArray:
    """The largest value of an error variable over output times and table rows.

    Plateau measures (``*_rel_error``) only count the headline plateaus (``headline``
    = 1) with at least MIN_PLATEAU_PARTICLES particles measured, when the table says so.
    """
    point = point or {}
    var = _sel(ds[name], point)
    dims = [d for d in ("time", "plateau") if d in var.dims]
    if not dims:
        return var
    if _is_plateau_measure(name):
        if "headline" in ds:
            var = var.where(_sel(ds["headline"], point) == 1)
        if "table_n_particles" in ds:
            var = var.where(_sel(ds["table_n_particles"], point) >= MIN_PLATEAU_PARTICLES)
    # NaN where every value is NaN, without numpy's all-NaN warning (warning filters are
    # the process's, shared by the threads of in-process jobs: none is changed here)
    return var.fillna(-np.inf).max(dim=dims).where(var.notnull().any(dim=dims))
