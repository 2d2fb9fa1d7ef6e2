"""The summary on disk: only the cases that were run, along one `case` dimension.

In memory a summary is dense (`sphshock.studies.summary.build_summary`): the grid axes are
dimensions and every combination not run is NaN, which is what the figures and the studies
select from. A sweep's grid is far from a full product (the default sweep: 140 cases of
6000 combinations), so the file holds the cases alone:

- dimension ``case``, with the grid axes (``layout, n_per_length, ..., alpha_rho``) as
  coordinates along it (CF auxiliary coordinates; `CASE_INDEX` names them, in the
  attribute ``case_index``); ``ds.set_index(case=ds.attrs["case_index"].split())`` makes them
  a MultiIndex to select from, and ``.unstack("case")`` gives the dense grid;
- the error table's keys ``time, plateau`` as before;
- text as fixed-width, compressed characters (netCDF variable-length strings can be neither
  compressed nor read by every CF checker), counts as integers.

`read_summary` reads either layout (files written before this one were dense) and returns
the dense summary; `write_summary` writes a dense summary in the case layout, atomically.
The names and encodings are those of `sphshock.studies.summary_schema`.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
import xarray as xr

from sphshock.io import read_netcdf, write_netcdf

from .grid import AXES
from .summary_schema import (  # noqa: F401 (the file's names, also reached from here)
    CASE_DIM,
    COUNT_VARIABLES,
    INT_FILL,
    RUN_AXES,
    STRING_VARIABLES,
    clean_strings,
    dense_note,
    encoding,
    is_case_layout,
    is_descriptor,
    with_density_ratio,
)


def case_layout(dense: xr.Dataset) -> xr.Dataset:
    """The dense summary with its grid axes stacked into `case`, only the cases run kept."""
    axes = [a for a in AXES if a in dense.dims]
    ds = dense.drop_vars("density_ratio", errors="ignore")
    ds = ds.stack({CASE_DIM: axes}, create_index=True)
    ds = ds.isel({CASE_DIM: np.flatnonzero(np.isfinite(ds["completed"].values))})
    ds = with_density_ratio(ds.reset_index(CASE_DIM))
    for name in [*axes, "density_ratio"]:
        ds[name].attrs = dict(dense[name].attrs)
    ds = ds.transpose(CASE_DIM, ...)
    ds.attrs = dict(dense.attrs)
    ds.attrs["case_index"] = " ".join(axes)
    ds.attrs["dimensions_note"] = (
        "case: one entry per case that was run, its grid axes (case_index) as coordinates "
        "along it; time and plateau key the error table of sphshock.analysis.plateau_errors "
        "(plateau is the table's row key within a time; see kind and label). In xarray: "
        'ds.set_index(case=ds.attrs["case_index"].split()) to select by the axes, then '
        '.unstack("case") for the dense grid'
    )
    return ds


def dense_layout(ds: xr.Dataset) -> xr.Dataset:
    """A summary in the case layout as the dense one `build_summary` makes (NaN, or '',
    where a combination was not run; the exact solution's descriptors without RUN_AXES)."""
    if not is_case_layout(ds):
        return ds
    axes = ds.attrs["case_index"].split()
    attrs = {name: dict(var.attrs) for name, var in ds.variables.items()}
    dense = ds.drop_vars("density_ratio", errors="ignore").set_index({CASE_DIM: axes})
    dense = dense.unstack(CASE_DIM)
    for name, var in dense.data_vars.items():
        if _is_descriptor(name, var):
            dense[name] = _first_present(var, [a for a in RUN_AXES if a in var.dims])
    for name in COUNT_VARIABLES:
        if name in dense:
            dense[name] = dense[name].astype(float)
    dense = with_density_ratio(clean_strings(dense))  # '' where absent; str coordinates
    dense = dense.transpose(*[d for d in (*AXES, "time", "plateau") if d in dense.dims], ...)
    for name, var in dense.variables.items():
        var.attrs = attrs.get(name, dict(var.attrs))
        var.encoding = {}
    dense.attrs = {k: v for k, v in ds.attrs.items() if k != "case_index"}
    dense.attrs["dimensions_note"] = dense_note(axes)
    return dense


def _is_descriptor(name: str, var: xr.DataArray) -> bool:
    table_text = var.dtype.kind in "OUS" and name not in STRING_VARIABLES
    return "plateau" in var.dims and (is_descriptor(name) or table_text)


def _first_present(var: xr.DataArray, over: list[str]) -> xr.DataArray:
    """`var` without the dimensions `over`: its first present value along them."""
    if not over:
        return var
    keep = [d for d in var.dims if d not in over]
    flat = var.transpose(*keep, *over).values
    flat = flat.reshape(*flat.shape[: len(keep)], -1)
    if var.dtype.kind == "O":
        present = np.vectorize(lambda v: isinstance(v, str) and v != "", otypes=[bool])(flat)
    else:
        present = np.isfinite(flat)
    first = np.argmax(present, axis=-1)
    values = np.take_along_axis(flat, first[..., None], axis=-1)[..., 0]
    none = ~present.any(axis=-1)
    if var.dtype.kind == "O":
        values = np.where(none, "", values).astype(object)
    else:
        values = np.where(none, np.nan, values)
    return xr.DataArray(values, dims=keep, coords={d: var[d] for d in keep}, attrs=var.attrs)


def write_summary(ds: xr.Dataset, path: str | Path) -> Path:
    """Write a summary as netCDF4, atomically: a dense one over the grid axes in the case
    layout (see the module's doc), any other (e.g. the accuracy study's) as it is."""
    ds = ds.copy()
    for var in ds.variables.values():  # encodings read from merged parts do not apply
        var.encoding = {}
    if all(a in ds.dims for a in AXES) and "completed" in ds:
        ds = case_layout(ds)
        for name in COUNT_VARIABLES:  # none missing: integers in memory too
            if name in ds and not np.isnan(ds[name].values).any():
                ds[name] = ds[name].astype(np.int32)
        return write_netcdf(ds, path, encoding=encoding(ds))
    return write_netcdf(ds, path)


def read_summary(path: str | Path) -> xr.Dataset:
    """A summary file as the dense summary (either layout on disk)."""
    return dense_layout(read_netcdf(path))
