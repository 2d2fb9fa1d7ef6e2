"""The summary's on-disk schema: the names it uses, what each variable holds and how it is
encoded. Nothing here imports the summary's other modules (`sphshock.studies.summary` builds
a summary, `sphshock.studies.summary_file` converts it to and from the file's case layout;
both import this one).

- the per-case variables (`CASE_VARIABLES`, their long names and units; `STRING_VARIABLES`
  the text ones) and the coordinates (`COORDINATES`: the grid axes, ``density_ratio``,
  ``time`` and ``plateau``);
- the error table's descriptors of the exact solution (`is_descriptor`), stored without
  the run axes (`RUN_AXES`);
- the file's layout: one dimension `CASE_DIM` with the grid axes as coordinates along it
  (named in the attribute ``case_index``), counts and flags (`COUNT_VARIABLES`) as 32-bit
  integers with `INT_FILL`, text as compressed characters (`encoding`);
- in memory: text as object arrays of str, '' where absent (`clean_strings`), and the
  coordinate ``density_ratio`` = impedance_ratio sqrt(Ca_ratio) (`with_density_ratio`).
"""

from __future__ import annotations

import netCDF4
import numpy as np
import xarray as xr

CASE_DIM = "case"
# the axes an exact solution does not depend on: the descriptors of the error table (its
# exact states, bounds and labels) are stored without them in the dense summary
RUN_AXES = ("scheme", "mass_flux_form", "alpha_rho")
# variables holding counts or 0/1 flags: integers on disk (NaN is the fill value)
COUNT_VARIABLES = ("completed", "n_particles", "n_steps", "table_n_particles", "layer")
INT_FILL = netCDF4.default_fillvals["i4"]


# UDUNITS has no binary prefixes: a mebibyte (MiB) is 2^20 bytes
MIB = "1048576 byte"
# Per-case variables: name -> (long_name, units).
CASE_VARIABLES = {
    "completed": ("stability outcome: 1 if the run reached t_end, 0 if it stopped unstable", "1"),
    "t_reached": ("last output time the run wrote", "1"),
    "failure_time": ("time at which the run became unstable (NaN if it completed)", "1"),
    "failure_criterion": ("stability criterion that failed (empty if completed)", ""),
    "outcome": (
        "completed, unstable (stopped by the stability guard), under-resolved (stopped "
        "after a layer became thinner than 2 h of its neighbours: sphshock.sph.resolution) or "
        "separated (completed, but its particles opened a gap where the exact solution has "
        "none: sphshock.sph.separation)",
        "",
    ),
    "under_resolved_time": (
        "first time a layer was thinner than 2 h of its neighbours (NaN: never)",
        "1",
    ),
    "wall_seconds": ("solver wall time of the time loop (no start-up, no compilation)", "s"),
    "cpu_seconds": (
        "CPU time of the run's own thread in the solver's time loop (time.thread_time)",
        "s",
    ),
    "compile_seconds": ("time spent compiling or loading the Numba kernels", "s"),
    "peak_rss_mb": (
        "peak resident memory of the whole process the run ran in, at its end (per process: "
        "with in-process Snakemake jobs, every job's so far; MiB)",
        MIB,
    ),
    "run_array_mb": (
        "memory of the arrays of this run: its particles' state, the pair buffers at their "
        "largest, the stored outputs and the step log (sphshock.sph.memory; MiB)",
        MIB,
    ),
    "particle_steps_per_second": ("particles times steps per second of solver wall time", "s-1"),
    "n_particles": ("number of particles", "1"),
    "n_steps": ("number of time steps taken", "1"),
    "dt": ("time step", "1"),
    "max_momentum_change": (
        "largest relative momentum change |J(t) - J(0)|/|J(0)| of the run",
        "1",
    ),
    "max_energy_rise": (
        "largest relative rise max(E(t) - E(0))/|E(0)| of the mechanical energy "
        "(0 when it never rose: dissipation only takes energy away)",
        "1",
    ),
    "energy_change": (
        "relative change (E - E(0))/|E(0)| of the mechanical energy at the last "
        "sample (negative: dissipated)",
        "1",
    ),
    "job_wall_seconds": (
        "wall time of the whole job, start-up included (Snakemake benchmark)",
        "s",
    ),
    "job_cpu_seconds": ("CPU time of the whole job (Snakemake benchmark)", "s"),
    "job_max_rss_mb": (
        "peak resident memory of the job, sampled every 0.5 s (Snakemake "
        "benchmark; under-reports short jobs; MiB)",
        MIB,
    ),
    "errors_status": ("'ok', or why the error table of the run could not be computed", ""),
}
STRING_VARIABLES = ("failure_criterion", "outcome", "errors_status")
COORDINATES = {
    "layout": ("layer layout (see the workflow config's layouts)", ""),
    "n_per_length": ("particles per unit length, eq. (18)", "1"),
    "Ca_ratio": ("Cauchy number of the inner material beta over the outer alpha", "1"),
    "impedance_ratio": (
        "acoustic impedance rho0 c = rho0/sqrt(Ca) of the inner material beta "
        "over the outer alpha's",
        "1",
    ),
    "scheme": ("numerics.scheme: paper (eqs. 13, 14, 22, 23) or riemann (docs/scheme.md)", ""),
    "mass_flux_form": (
        "interface treatment effects.mass_flux_form: paper (eq. 23), volume "
        "(23 with rho relaxed to the particle spacing), delta (delta-SPH)",
        "",
    ),
    "alpha_rho": ("strength alpha_rho of the dissipative mass flux, eq. (23)", "1"),
    "density_ratio": (
        "reference density rho0 of beta over alpha's: impedance_ratio sqrt(Ca_ratio)",
        "1",
    ),
    "time": ("output time", "1"),
    "plateau": ("plateau of the exact solution (see sphshock.analysis.plateau_errors)", ""),
}


# Error-table columns that describe the exact solution, not the run: stored without
# alpha_rho (so are the table's string columns).
DESCRIPTOR_PREFIXES = ("exact_", "scale_")
DESCRIPTOR_NAMES = ("layer", "x_left", "x_right", "headline")


def is_descriptor(name: str) -> bool:
    return name.startswith(DESCRIPTOR_PREFIXES) or name in DESCRIPTOR_NAMES


def clean_strings(ds: xr.Dataset, strings=None) -> xr.Dataset:
    """String variables as object arrays of str ('' where absent); string coords as str."""
    names = (
        strings
        if strings is not None
        else [n for n, v in ds.data_vars.items() if v.dtype.kind in "OUS"]
    )
    for name in names:
        if name in ds:
            values = np.array(
                [v if isinstance(v, str) else "" for v in ds[name].values.ravel()], dtype=object
            ).reshape(ds[name].shape)
            ds[name] = (ds[name].dims, values, ds[name].attrs)
    for name in ds.coords:
        if ds[name].dtype.kind in "OUS":
            ds[name] = ds[name].astype(str).astype(object)
    return ds


def with_density_ratio(ds: xr.Dataset) -> xr.Dataset:
    """`ds` with the coordinate density_ratio = impedance_ratio sqrt(Ca_ratio) (re)made over
    whatever dimensions those two have."""
    ds = ds.drop_vars("density_ratio", errors="ignore")
    return ds.assign_coords(density_ratio=ds["impedance_ratio"] * np.sqrt(ds["Ca_ratio"]))


def dense_note(axes) -> str:
    """The `dimensions_note` of a dense summary over the grid `axes`."""
    return (
        f"{', '.join(axes)} are the grid axes; combinations that were not run are NaN (empty "
        "strings). time and plateau key the error table of sphshock.analysis.plateau_errors "
        "(plateau is the table's row key within a time; see kind and label)"
    )


def is_case_layout(ds: xr.Dataset) -> bool:
    return CASE_DIM in ds.dims and "case_index" in ds.attrs


def encoding(ds: xr.Dataset) -> dict:
    """Compressed numbers and text; counts as 32-bit integers with a fill value."""
    encoding = {}
    for name, var in ds.variables.items():
        enc = {"_FillValue": None} if name in ds.coords else {}
        if var.dtype.kind in "OUS":
            enc.update(dtype="S1", zlib=True, complevel=4)
        elif name in COUNT_VARIABLES and var.dtype.kind == "f":
            # some missing: integers with a fill value on disk, read back as floats with NaN
            enc.update(dtype="int32", _FillValue=INT_FILL, zlib=True, complevel=4)
        elif var.dtype.kind in "fi":
            enc.update(zlib=True, complevel=4, _FillValue=None)
        encoding[name] = enc
    return encoding
