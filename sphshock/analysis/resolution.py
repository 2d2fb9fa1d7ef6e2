"""Under-resolution read off the exact solution: is a layer too thin for the kernels?

A run is flagged `under-resolved` from its own state (`sphshock.sph.resolution`). This
applies the same criterion to the exact solution (the chained Riemann problems, or the
Godunov reference after them) at the flag's time: sampled on cells much finer than the
particles, each cell with the smoothing length a particle of that material would have
there, h = eta rho0 / (n_per_length rho). When the exact solution has the same thin layer
or compressed zone, the flag is the physics at this resolution, not a numerical artefact.
"""

from __future__ import annotations

import numpy as np

from sphshock.exact.solution import exact_solution
from sphshock.scene import Scene
from sphshock.sph.resolution import same_properties, thin_zones

# Exact-profile cells per initial particle spacing (besides the edges at contacts and shocks).
CELLS_PER_SPACING = 40


def exact_thin_zones(scene: Scene, t: float, n_cells: int | None = None) -> list[dict]:
    """`thin_zones` of the exact solution of `scene` at time t (see the module doc)."""
    solution = exact_solution(scene, t, n_cells=n_cells)
    extent = [layer.x for layer in scene.layers]
    reach = (max(abs(layer.u) for layer in scene.layers) + max_sound_speed(scene)) * t
    dx = 1.0 / (scene.n_per_length * CELLS_PER_SPACING)
    # cell edges: a fine grid plus every contact and shock, so that a zone between a contact
    # and a shock, however thin, is its own cells of its exact width
    fronts = [c["x"] for c in solution.contacts] + [w["x"] for w in solution.shocks]
    grid = np.arange(extent[0][0] - reach, extent[-1][1] + reach + dx, dx)
    edges = np.unique(np.concatenate([grid, fronts]))
    width = np.diff(edges)
    x = 0.5 * (edges[1:] + edges[:-1])
    keep = width > 1e-14
    x, width = x[keep], width[keep]
    sample = solution.sample(x)
    keep = sample["material"] >= 0
    x, width = x[keep], width[keep]
    rho, material = sample["rho"][keep], sample["material"][keep]
    contacts = sorted(solution.contacts, key=lambda c: c["x"])
    layer = np.full(x.size, min((c["left_layer"] for c in contacts), default=0), dtype=np.int64)
    for contact in contacts:
        layer[x >= contact["x"]] = contact["right_layer"]
    names = scene.material_names
    rho0 = np.array([scene.materials[n].rho0 for n in names])[material]
    Ca = np.array([scene.materials[n].Ca for n in names])[material]
    h = scene.numerics.eta * rho0 / (scene.n_per_length * rho)
    key = same_properties(rho0, Ca)
    found = thin_zones(x, width, h, key, layer, scene.numerics.kappa)
    for entry in found:
        entry["material"] = scene.layers[entry["layer"]].material
    return found


def max_sound_speed(scene: Scene) -> float:
    return max(1.0 / np.sqrt(m.Ca) for m in scene.materials.values())


def confirms(scene: Scene, flag: dict, n_cells: int | None = None) -> dict | None:
    """The exact solution's thin zone matching a run's under-resolved flag (same layer, at
    the flag's time), or None when the exact solution has none there."""
    for entry in exact_thin_zones(scene, flag["time"], n_cells=n_cells):
        if entry["layer"] == flag["layer"]:
            return entry
    return None
