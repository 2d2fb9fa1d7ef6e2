"""Under-resolution: a layer squeezed thinner than the kernel of its neighbours.

A light layer between heavy slabs is crushed by the physics (43x at a density ratio of
1:1000 by t = 0.35): once it is thinner than about two smoothing lengths of the particles
beside it, their kernels reach through it and no kernel method can carry its state. That
is a limit of the resolution, not an instability of the scheme. A run that reaches it is
flagged with the time and the layer; it goes on (many runs come through, the zone growing
out of it), and if it then fails, its status is `under-resolved`, apart from `unstable`.
"""

from __future__ import annotations

import numpy as np

# A layer, or the compressed zone of a layer next to an interface, is under-resolved once it
# is thinner than this many smoothing lengths of the particle beside it ...
THINNEST_IN_H = 2.0
# ... where the zone is the particles whose h is below h_beside / ZONE_CONTRAST, and it counts
# only once one of them is compressed to h_beside / CRUSHED_CONTRAST: a shock that has just
# entered a softer layer starts a thin zone too, but at a modest contrast (2.6 for a light
# layer of the same Ca at u = 1), and it grows out of it within a few h/c.
ZONE_CONTRAST = 2.0
CRUSHED_CONTRAST = 4.0


def thin_zones(x, volume, h, material, layer, kappa) -> list[dict]:
    """The layers, or the compressed zones of layers, too thin for the kernels beside them.

    Elements (particles, or the cells of an exact profile) in order along x, each with its
    volume (length), smoothing length, material (a key equal for equal properties) and
    layer. At every contact of two elements of different materials (closer than kappa h of
    the neighbour), for the layer on each side:
    the whole layer is too thin when its length is below THINNEST_IN_H h_beside; its zone
    (the elements from the contact on with h < h_beside/ZONE_CONTRAST) is too thin when it
    is below THINNEST_IN_H h_beside with one of its elements at h < h_beside/CRUSHED_CONTRAST.
    """
    n = x.size
    length = np.bincount(layer, weights=volume, minlength=int(layer.max()) + 1)
    found = []
    for i in np.flatnonzero(material[1:] != material[:-1]):
        left, right = i, i + 1
        for own, beside, step in ((right, left, 1), (left, right, -1)):
            h_beside = h[beside]
            if abs(x[right] - x[left]) >= kappa * h_beside:
                continue  # not in contact (a gap)
            thickness, j, crushed = 0.0, own, False
            while 0 <= j < n and layer[j] == layer[own] and h[j] < h_beside / ZONE_CONTRAST:
                thickness += volume[j]
                crushed |= h[j] < h_beside / CRUSHED_CONTRAST
                j += step
            what = None
            if length[layer[own]] < THINNEST_IN_H * h_beside:
                what, thickness = "layer", length[layer[own]]
            elif crushed and thickness < THINNEST_IN_H * h_beside:
                what = "compressed zone"
            if what:
                found.append(
                    {
                        "layer": int(layer[own]),
                        "what": what,
                        "thickness": float(thickness),
                        "h_beside": float(h_beside),
                        "x": float(0.5 * (x[left] + x[right])),
                    }
                )
    return found


def same_properties(rho0, Ca) -> np.ndarray:
    """A material key per element: equal for elements of equal rho0 and Ca (the projectile
    gamma and the target alpha of the same properties are one material to the kernels)."""
    _, key = np.unique(np.stack([rho0, Ca]), axis=1, return_inverse=True)
    return key.ravel()


def thin_layers(state: dict, particles, scene) -> list[dict]:
    """`thin_zones` of a run's state, with the material of each layer found."""
    found = thin_zones(
        state["x"],
        particles.mass / state["rho"],
        state["h"],
        particles.material_key,
        particles.layer,
        scene.numerics.kappa,
    )
    for entry in found:
        entry["material"] = scene.layers[entry["layer"]].material
    return found


def under_resolved(state: dict, particles, scene, t: float, step: int) -> dict | None:
    """The under-resolved flag of a run when a layer is too thin in `state`, else None."""
    thin = thin_layers(state, particles, scene)
    if not thin:
        return None
    first = thin[0]
    criterion = (
        f"{first['what']} of layer {first['layer']} ({first['material']}) at x = "
        f"{first['x']:.4g} is {first['thickness']:.3g} thick, "
        f"below {THINNEST_IN_H:g} h = {THINNEST_IN_H * first['h_beside']:.3g} of its neighbours"
    )
    return {
        "status": "under-resolved",
        "time": float(t),
        "step": int(step),
        "particle": -1,
        "layer": first["layer"],
        "criterion": criterion,
        "message": f"under-resolved at t = {t:.6g} (step {step}): {criterion}",
    }
