"""Errors of a run against the exact solution.

`error_table(ds)` returns one tidy table (dimension ``row``; ``time`` and ``plateau``
together are a unique key, ``kind`` says what a row measures) with four kinds of rows for
every output time:

``plateau``    per plateau of the exact solution and per variable (rho, u, p): the mean
               and the largest relative error over the particles of the plateau's layer
               in its interior, i.e. with x_i - margin_h h_i >= x_left and
               x_i + margin_h h_i < x_right (each particle's own h).
``interface``  per material interface (a contact between two layers, moving with the
               material): the oscillation measure max |p_i - p_exact(x_i)| over the
               particles within osc_h h_i of the exact contact, relative to the contact
               pressure (not measured while the exact p varies by more than
               WAVE_FRACTION of that within (osc_h + margin_h) h of the contact: a wave
               crossing the interface, whose own width is no oscillation); and the
               position error of the SPH interface (the mean of the
               ends of the two particles beside it, each particle reaching half its
               length m/rho from its centre).
``shock``      per shock: the SPH shock position (where rho crosses the mean of the two
               exact plateau densities beside the shock, nearest to the exact position),
               its error, absolute and in units of the initial spacing 1/n_per_length.
``profile``    the L1 error of the whole profile: volume weighted (V_i = m_i/rho_i, a
               particle's length), rho relative to the exact rho, u over u_scale, p over
               p_scale:  L1_f = sum V_i |f_i - f_exact(x_i)| / s_f,i / sum V_i.

Normalisation. Relative errors divide by the exact value, except where it is small
(|exact| < SMALL_FRACTION = 1 % of the scale: a layer at rest, a state released to nearly
zero pressure by a free surface or through a soft layer): then u is divided by
u_scale = |u_impact| and p by p_scale = the impact plateau pressure (the p* of the Riemann
problem at t = 0). Dividing by such a small exact value would turn pressure noise of a
fraction of a per cent of the impact pressure into relative errors of 30 to 100. The
denominators used are in the columns scale_*.

Comparison points. Each particle is compared with the exact solution of its own layer
(the exact state is sampled inside the layer's current extent), so a particle just across
an exact contact is not compared with the other material. Eq. (18) puts particle i at
x = i/n_l, the left edge of its mass element [i/n_l, (i+1)/n_l) of the layout; the exact
solution is therefore sampled at x_i + x_shift with x_shift = 1/(2 n_l) by default
(`lattice_shift=True`), which removes a systematic half-spacing offset from the position
errors. Set lattice_shift=False (or a number) to compare at other positions.

After the chained solution's valid_until the Godunov reference stands in; its plateaus
are detected in the reference profile and its own uncertainty (self-convergence L1) is in
the columns exact_uncertainty_*.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
import xarray as xr

from sphshock import yamlio
from sphshock.console import command
from sphshock.exact.godunov import level_crossings
from sphshock.exact.solution import ExactSolution, exact_solutions
from sphshock.io import file_attributes, write_csv, write_netcdf
from sphshock.scene import Scene, scene_from_dict

from .separation import spurious_gap

SMALL_FRACTION = 0.01
# An interface is not measured for oscillations while a wave crosses it: the exact p varies
# by more than this fraction of the contact pressure near it.
WAVE_FRACTION = 0.02

# column name -> (long_name, kind: "f" float, "i" int, "s" string)
COLUMNS = {
    "time": ("output time", "f"),
    "kind": ("row kind: plateau, interface, shock or profile", "s"),
    "plateau": (
        "row key within its time: the plateau's index (left to right) on plateau "
        "rows; the interface, shock and profile rows follow on",
        "i",
    ),
    "label": ("what the row measures", "s"),
    "solution": (
        "exact solution compared with: chained Riemann problems or Godunov reference",
        "s",
    ),
    "material": ("material of the plateau or shock; left|right for an interface", "s"),
    "layer": ("initial layer index of the plateau or shock (left layer of an interface)", "i"),
    "x_left": ("exact left end of the plateau; exact position of an interface or shock", "f"),
    "x_right": ("exact right end of the plateau; exact position of an interface or shock", "f"),
    "left_wave": ("what bounds the plateau on the left", "s"),
    "right_wave": ("what bounds the plateau on the right", "s"),
    "headline": ("1: a disturbed plateau beside a material interface (a headline plateau)", "i"),
    "n_particles": ("number of particles measured", "i"),
    "exact_rho": (
        "exact density (shock rows: the mid value whose crossing locates the SPH shock)",
        "f",
    ),
    "exact_u": ("exact velocity", "f"),
    "exact_p": ("exact pressure", "f"),
    "scale_rho": ("denominator of the relative density errors", "f"),
    "scale_u": ("denominator of the relative velocity errors", "f"),
    "scale_p": ("denominator of the relative pressure errors", "f"),
    "rho_mean_rel_error": ("mean |rho_i - rho_exact| / scale_rho over the plateau interior", "f"),
    "rho_max_rel_error": ("max |rho_i - rho_exact| / scale_rho over the plateau interior", "f"),
    "u_mean_rel_error": ("mean |u_i - u_exact| / scale_u over the plateau interior", "f"),
    "u_max_rel_error": ("max |u_i - u_exact| / scale_u over the plateau interior", "f"),
    "p_mean_rel_error": ("mean |p_i - p_exact| / scale_p over the plateau interior", "f"),
    "p_max_rel_error": ("max |p_i - p_exact| / scale_p over the plateau interior", "f"),
    "rho_mean_bias": ("mean (rho_i - rho_exact) / scale_rho over the plateau interior", "f"),
    "p_mean_bias": ("mean (p_i - p_exact) / scale_p over the plateau interior", "f"),
    "oscillation": ("max |p_i - p_exact(x_i)| / scale_p within osc_h h_i of the interface", "f"),
    "x_sph": ("SPH position of the interface or shock", "f"),
    "position_error": ("SPH position minus exact position (interface or shock)", "f"),
    "position_error_dx": ("position error in units of the initial spacing 1/n_per_length", "f"),
    "l1_rho": ("L1 error of rho relative to rho_exact, volume weighted", "f"),
    "l1_u": ("L1 error of u over u_scale, volume weighted", "f"),
    "l1_p": ("L1 error of p over p_scale, volume weighted", "f"),
    "exact_uncertainty_l1_rho": ("self-convergence L1 of the exact solution's rho (0: chain)", "f"),
    "exact_uncertainty_l1_u": ("self-convergence L1 of the exact solution's u (0: chain)", "f"),
    "exact_uncertainty_l1_p": ("self-convergence L1 of the exact solution's p (0: chain)", "f"),
}
_FILL = {"f": np.nan, "i": -1, "s": ""}


def run_scene(ds: xr.Dataset) -> Scene:
    """The scene a run was computed with (from its `scene` attribute)."""
    try:
        text = ds.attrs["scene"]
    except KeyError:
        raise ValueError(
            "the dataset has no 'scene' attribute (the scene YAML of the run); "
            "is it an sphshock run?"
        ) from None
    return scene_from_dict(yamlio.load(text), source="dataset attribute 'scene'")


def particle_layers(ds: xr.Dataset, scene: Scene) -> np.ndarray:
    """The initial layer of each particle: the `layer` variable if the run has one, else
    from the layer sizes (particles are stored layer by layer, ordered in x at t = 0)."""
    if "layer" in ds:
        return np.asarray(ds["layer"].values, dtype=np.int64)
    sizes = [i1 - i0 for i0, i1 in scene.layer_index_ranges()]
    n = ds.sizes["particle"]
    if sum(sizes) != n:
        raise ValueError(
            f"the run has {n} particles but the scene's layers hold {sum(sizes)} "
            "(sum of round(x1 n_l) - round(x0 n_l)); cannot tell the layers apart"
        )
    layer = np.repeat(np.arange(len(sizes)), sizes)
    names = ds.attrs.get("material_names", ",".join(scene.material_names)).split(",")
    material = np.asarray(ds["material"].values)
    expected = np.array([names.index(scene.layers[k].material) for k in layer])
    if not np.array_equal(material, expected):
        bad = int(np.flatnonzero(material != expected)[0])
        raise ValueError(
            f"particle {bad} has material {names[material[bad]]!r} but the layer "
            f"it should belong to is {scene.layers[layer[bad]].material!r}"
        )
    return layer


def _scale(value: float, scale: float) -> float:
    return abs(value) if abs(value) >= SMALL_FRACTION * scale else scale


def _errors_at(sol: ExactSolution, x, u, rho, p, h, mass, layer, dx, margin_h, osc_h) -> list:
    """All rows of one output time."""
    ex = sol.sample(x, layer)
    rows = []
    unc = {
        f"exact_uncertainty_{k}": sol.uncertainty.get(k, np.nan) for k in ("l1_rho", "l1_u", "l1_p")
    }
    common = dict(time=sol.t, solution=sol.kind, **unc)
    got = {"rho": rho, "u": u, "p": p}

    for pl in sol.plateaus:
        inner = (
            (layer == pl.layer) & (x - margin_h * h >= pl.x_left) & (x + margin_h * h < pl.x_right)
        )
        exact = {"rho": pl.rho, "u": pl.u, "p": pl.p}
        scales = {"rho": pl.rho, "u": _scale(pl.u, sol.u_scale), "p": _scale(pl.p, sol.p_scale)}
        row = dict(
            kind="plateau",
            label=f"plateau {pl.index} ({pl.material}, {pl.left_wave} | {pl.right_wave})",
            material=pl.material,
            layer=pl.layer,
            x_left=pl.x_left,
            x_right=pl.x_right,
            left_wave=pl.left_wave,
            right_wave=pl.right_wave,
            n_particles=int(inner.sum()),
            headline=int(pl.disturbed and "contact" in (pl.left_wave, pl.right_wave)),
            **common,
        )
        for name in ("rho", "u", "p"):
            row[f"exact_{name}"] = exact[name]
            row[f"scale_{name}"] = scales[name]
            if inner.any():
                d = (got[name][inner] - exact[name]) / scales[name]
                row[f"{name}_mean_rel_error"] = float(np.mean(np.abs(d)))
                row[f"{name}_max_rel_error"] = float(np.max(np.abs(d)))
                if name != "u":
                    row[f"{name}_mean_bias"] = float(np.mean(d))
        rows.append(row)

    for c in sol.contacts:
        near = np.abs(x - c["x"]) <= osc_h * h
        scale = _scale(c["p"], sol.p_scale)
        row = dict(
            kind="interface",
            label=f"interface {c['left_material']}|{c['right_material']} "
            f"(layers {c['left_layer']}|{c['right_layer']})",
            material=f"{c['left_material']}|{c['right_material']}",
            layer=c["left_layer"],
            x_left=c["x"],
            x_right=c["x"],
            n_particles=int(near.sum()),
            exact_p=c["p"],
            exact_u=c["u"],
            scale_p=scale,
            **common,
        )
        # a wave passing the interface right now (the exact p is not flat within
        # osc_h + margin_h smoothing lengths) is no oscillation: not measured then
        window = np.abs(x - c["x"]) <= (osc_h + margin_h) * h
        crossing = bool(window.any() and np.ptp(ex["p"][window]) > WAVE_FRACTION * scale)
        if near.any() and not crossing:
            row["oscillation"] = float(np.max(np.abs(p[near] - ex["p"][near])) / scale)
        if crossing:
            row["label"] += " (a wave is crossing it: oscillation not measured)"
        left = np.flatnonzero(layer == c["left_layer"])
        right = np.flatnonzero(layer == c["right_layer"])
        if left.size and right.size:
            a, b = left[np.argmax(x[left])], right[np.argmin(x[right])]
            # each end particle reaches half its own length m/rho towards the interface
            row["x_sph"] = float(
                0.5 * (x[a] + 0.5 * mass[a] / rho[a] + x[b] - 0.5 * mass[b] / rho[b])
            )
            row["position_error"] = row["x_sph"] - c["x"]
            row["position_error_dx"] = row["position_error"] / dx
        rows.append(row)

    for s in sol.shocks if sol.t > 0 else []:  # at t = 0 the shocks have no width yet
        same = [pl for pl in sol.plateaus if pl.layer == s["layer"]]
        before = [pl for pl in same if pl.x_right <= s["x"] + 1e-12]
        after = [pl for pl in same if pl.x_left >= s["x"] - 1e-12]
        lo = 0.5 * (before[-1].x_left + before[-1].x_right) if before else -np.inf
        hi = 0.5 * (after[0].x_left + after[0].x_right) if after else np.inf
        sel = (layer == s["layer"]) & (x >= lo) & (x <= hi)
        level = 0.5 * (s["rho_left"] + s["rho_right"])
        row = dict(
            kind="shock",
            label=f"{s['family']}-facing shock in {s['material']}",
            material=s["material"],
            layer=s["layer"],
            x_left=s["x"],
            x_right=s["x"],
            n_particles=int(sel.sum()),
            exact_rho=level,
            **common,
        )
        crossings = level_crossings(x[sel], rho[sel], level) if sel.sum() > 1 else np.empty(0)
        if crossings.size:
            x_sph = float(crossings[np.argmin(np.abs(crossings - s["x"]))])
            row.update(
                x_sph=x_sph, position_error=x_sph - s["x"], position_error_dx=(x_sph - s["x"]) / dx
            )
        rows.append(row)

    vol = mass / rho
    rows.append(
        dict(
            kind="profile",
            label="whole profile",
            n_particles=int(x.size),
            l1_rho=float(np.sum(vol * np.abs(rho - ex["rho"]) / ex["rho"]) / np.sum(vol)),
            l1_u=float(np.sum(vol * np.abs(u - ex["u"])) / np.sum(vol) / sol.u_scale),
            l1_p=float(np.sum(vol * np.abs(p - ex["p"])) / np.sum(vol) / sol.p_scale),
            scale_u=sol.u_scale,
            scale_p=sol.p_scale,
            **common,
        )
    )
    return rows


def error_table(
    ds: xr.Dataset,
    times=None,
    margin_h: float = 4.0,
    osc_h: float = 3.0,
    *,
    lattice_shift: bool | float = True,
    n_cells: int | None = None,
) -> xr.Dataset:
    """The error table of a run (see the module docstring), one row per measured item.

    ds: a run Dataset (dims time, particle; x, u, rho, p, h over both; material and mass
    over particle; attrs scene and material_names). times: the output times to measure
    (default all; each must be one of ds.time). n_cells: resolution of the Godunov
    reference where the chained solution does not reach (None: `default_reference_cells`).
    """
    for name in ("x", "u", "rho", "p", "h", "mass", "material"):
        if name not in ds:
            raise ValueError(f"the run dataset has no variable {name!r}")
    scene = run_scene(ds)
    layer = particle_layers(ds, scene)
    dx = 1.0 / scene.n_per_length
    shift = (
        0.5 * dx
        if lattice_shift is True
        else 0.0
        if lattice_shift is False
        else float(lattice_shift)
    )
    all_times = np.asarray(ds["time"].values, dtype=float)
    times = all_times if times is None else np.atleast_1d(np.asarray(times, dtype=float))
    index = []
    for t in times:
        hit = np.flatnonzero(np.isclose(all_times, t, rtol=1e-12, atol=1e-12))
        if not hit.size:
            raise ValueError(
                f"time {t} is not an output time of the run "
                f"({', '.join(f'{v:g}' for v in all_times)})"
            )
        index.append(int(hit[0]))
    mass = np.asarray(ds["mass"].values, dtype=float)
    sols = exact_solutions(scene, [float(all_times[j]) for j in index], n_cells=n_cells)
    rows = []
    for j, sol in zip(index, sols):

        def get(name, j=j):
            return np.asarray(ds[name].values[j], dtype=float)

        found = _errors_at(
            sol,
            get("x") + shift,
            get("u"),
            get("rho"),
            get("p"),
            get("h"),
            mass,
            layer,
            dx,
            margin_h,
            osc_h,
        )
        for key, row in enumerate(found):  # (time, plateau) is a unique key
            row["plateau"] = key
        rows.extend(found)
    cells = max([int(s.uncertainty.get("n_fine", 0)) for s in sols] + [0])
    return _table(rows, scene, ds, margin_h, osc_h, shift, cells)


def _table(rows: list, scene: Scene, ds: xr.Dataset, margin_h, osc_h, shift, cells):
    data = {}
    for name, (long_name, kind) in COLUMNS.items():
        values = [r.get(name, _FILL[kind]) for r in rows]
        dtype = {"f": float, "i": np.int64, "s": object}[kind]
        data[name] = ("row", np.array(values, dtype=dtype), {"long_name": long_name, "units": "1"})
    table = xr.Dataset(
        data,
        coords={"row": ("row", np.arange(len(rows)), {"long_name": "row index", "units": "1"})},
    )
    table.attrs.update(
        {
            **file_attributes(
                f"errors of run of scene {scene.name} against the exact solution",
                "sphshock.analysis.plateau_errors",
                command("sphshock errors"),
            ),
            "scene_name": scene.name,
            "source_run": ds.attrs.get("title", ""),
            "source_run_history": ds.attrs.get("history", ""),
            "run_code_version": ds.attrs.get("code_version", ""),
            "margin_h": float(margin_h),
            "osc_h": float(osc_h),
            "lattice_shift": float(shift),
            "reference_cells": cells,  # 0: only the chained solution was needed
            "normalisation": (
                "relative to the exact value; where it is below 1e-6 of the scale, u over "
                "u_scale = |u_impact| and p over p_scale = impact plateau pressure; L1 volume "
                "weighted (m/rho), rho relative, u over u_scale, p over p_scale"
            ),
            "settings": ds.attrs.get("settings", ""),
            # the run's particles apart where the exact solution has no gap
            "spurious_gap": spurious_gap(ds, scene),
        }
    )
    return table


def write_error_table(table: xr.Dataset, out_path: str | Path) -> Path:
    """Write an error table as netCDF (.nc, netCDF4) or CSV (.csv), atomically."""
    path = Path(out_path)
    suffix = path.suffix.lower()
    if suffix not in (".nc", ".csv"):
        raise ValueError(f"{path}: the error table is written as .nc or .csv")
    if suffix == ".nc":
        return write_netcdf(table, path)
    return write_csv(table.to_dataframe(), path)


def compact_table(table: xr.Dataset) -> str:
    """The columns a reader scans first, one line per plateau, interface, shock, profile."""
    frame = table.to_dataframe()
    columns = {
        "time": "t",
        "label": "what",
        "solution": "exact",
        "n_particles": "n",
        "rho_mean_rel_error": "rho mean",
        "rho_max_rel_error": "rho max",
        "p_mean_rel_error": "p mean",
        "u_mean_rel_error": "u mean",
        "oscillation": "oscill.",
        "position_error_dx": "pos err/dx",
        "l1_rho": "L1 rho",
        "l1_p": "L1 p",
    }
    frame = frame[[c for c in columns if c in frame]].rename(columns=columns)
    return frame.to_string(index=False, na_rep="", float_format=lambda v: f"{v:.3g}")
