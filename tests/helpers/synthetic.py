"""Synthetic runs: the exact solution sampled at Lagrangian particle positions, for the
error measures' tests."""

import numpy as np
import xarray as xr

from sphshock.exact.solution import exact_solution
from sphshock.exact.waves import wave_pattern
from sphshock.scene import load_scene

ETA = 1.2


def synthetic_run(name, times, overrides=None, perturb=None, shock_ramp=None):
    """A run Dataset (layout of sphshock.io) holding the exact solution at particles.

    perturb(t, X, layer, fields): may change fields (dict of rho, u, p arrays) in place;
    X are the mass-element centres. shock_ramp = (width, shift): replace every shock by a
    linear ramp of that width centred at the exact position + shift.
    """
    scene = load_scene(name, overrides or {})
    dx = 1.0 / scene.n_per_length
    names = scene.material_names
    sizes = [i1 - i0 for i0, i1 in scene.layer_index_ranges()]
    layer = np.repeat(np.arange(len(sizes)), sizes)
    material = np.array([names.index(scene.layers[k].material) for k in layer], dtype=np.int32)
    rho0 = np.array([scene.materials[scene.layers[k].material].rho0 for k in layer])
    mass = rho0 * dx
    out = {k: [] for k in ("x", "u", "rho", "p", "h")}
    for t in times:
        sol = exact_solution(scene, t)
        regions = wave_pattern(scene).plateaus(t, include_fans=True)
        X = np.empty(layer.size)
        for k in range(len(sizes)):
            mine = [r for r in regions if r.layer == k]
            a, b = mine[0].x_left, mine[-1].x_right
            grid = np.linspace(a, b, 400001)
            rho = sol.sample(grid, np.full(grid.size, k))["rho"]
            cum = np.concatenate(([0.0], np.cumsum(0.5 * (rho[1:] + rho[:-1]) * np.diff(grid))))
            j = np.flatnonzero(layer == k)
            X[j] = np.interp((np.arange(j.size) + 0.5) * mass[j], cum, grid)
        f = sol.sample(X, layer)
        fields = {v: f[v].copy() for v in ("rho", "u", "p")}
        if shock_ramp is not None:
            width, shift = shock_ramp
            for s in sol.shocks:
                near = (layer == s["layer"]) & (np.abs(X - s["x"]) < 2 * width)
                frac = np.clip((X[near] - (s["x"] + shift)) / width + 0.5, 0.0, 1.0)
                fields["rho"][near] = s["rho_left"] + (s["rho_right"] - s["rho_left"]) * frac
        if perturb is not None:
            perturb(t, X, layer, fields)
        out["x"].append(X - 0.5 * dx)
        for v in ("rho", "u", "p"):
            out[v].append(fields[v])
        out["h"].append(ETA * mass / fields["rho"])
    data = {
        v: (("time", "particle"), np.array(out[v]), {"long_name": v, "units": "1"}) for v in out
    }
    data["mass"] = ("particle", mass, {"long_name": "particle mass", "units": "1"})
    data["material"] = ("particle", material, {"long_name": "material index", "units": "1"})
    return xr.Dataset(
        data,
        coords={"time": ("time", np.array(times, float))},
        attrs={
            "scene": scene.to_yaml(),
            "material_names": ",".join(names),
            "title": "synthetic run",
        },
    )
