"""Under-resolution: a layer squeezed thinner than the kernel of its neighbours.

A light layer between heavy slabs is crushed by the physics (43x at a density ratio of
1:1000 by t = 0.35): once it is thinner than about two smoothing lengths of the particles
beside it, their kernels reach through it and no kernel method can carry its state. That
is a limit of the resolution, not an instability of the scheme, and a run that reaches it
stops with status `under-resolved`, the time and the layer, apart from `unstable` runs.
"""

from __future__ import annotations

import numpy as np

# A layer is under-resolved once thinner than this many smoothing lengths of a neighbour.
THINNEST_IN_H = 2.0


def layer_thickness(x, rho, mass, layer) -> np.ndarray:
    """The thickness of each layer (its volume sum m/rho, the 1D length), in layer order."""
    volume = np.asarray(mass) / np.asarray(rho)
    return np.bincount(layer, weights=volume, minlength=int(layer.max()) + 1)


def thin_layers(state: dict, particles, scene, factor: float = THINNEST_IN_H) -> list[dict]:
    """The layers thinner than `factor` smoothing lengths of a particle of another material
    in contact with them (its kernel support reaching the layer), with the numbers."""
    x, rho, h = state["x"], state["rho"], state["h"]
    layer = particles.layer
    thickness = layer_thickness(x, rho, particles.mass, layer)
    kappa = scene.numerics.kappa
    found = []
    starts = np.flatnonzero(np.diff(layer)) + 1  # first particle of every layer but the first
    edges = np.concatenate([[0], starts, [x.size]])
    for k in range(edges.size - 1):
        first, last = edges[k], edges[k + 1] - 1
        neighbours = [
            j
            for j, own in ((first - 1, first), (last + 1, last))
            if 0 <= j < x.size
            and particles.material[j] != particles.material[own]
            and abs(x[j] - x[own]) < kappa * h[j]
        ]
        if not neighbours:
            continue
        h_beside = max(h[j] for j in neighbours)
        if thickness[layer[first]] < factor * h_beside:
            found.append(
                {
                    "layer": int(layer[first]),
                    "material": scene.material_names[particles.material[first]],
                    "thickness": float(thickness[layer[first]]),
                    "h_beside": float(h_beside),
                }
            )
    return found


def under_resolved(state: dict, particles, scene, t: float, step: int) -> dict | None:
    """The run's stop record when a layer is under-resolved in `state`, else None."""
    thin = thin_layers(state, particles, scene)
    if not thin:
        return None
    first = thin[0]
    criterion = (
        f"layer {first['layer']} ({first['material']}) {first['thickness']:.3g} thick, "
        f"below {THINNEST_IN_H:g} h = {THINNEST_IN_H * first['h_beside']:.3g} of its neighbours"
    )
    return {
        "status": "under-resolved",
        "time": float(t),
        "step": int(step),
        "particle": -1,
        "layer": first["layer"],
        "criterion": criterion,
        "message": f"under-resolved at t = {t:.6g} (step {step}): {criterion}; "
        "outputs up to the last good output time kept",
    }
