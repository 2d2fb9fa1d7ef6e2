"""The density relaxed to the particle spacing: the paper scheme's `volume` form of (23) and
the energy scheme's cure of the continuity density's drift through strong shocks."""

import numpy as np
from numba import njit


@njit(cache=True, nogil=True, error_model="numpy")
def relax_to_spacing(x, stage, fixed, work, par):
    """D rho_i/Dt += f_i rate (c_i/h_i) (m_i/V_i - rho_i), rate = par.relax.

    In 1D a particle's volume is known from its neighbours: V_i = (x_{i+1} - x_{i-1})/2
    (one-sided, x_1 - x_0, at a free end, where `par.relax_ends`; else the ends are left
    alone). The mass flux (23) changes rho without moving particles, and the continuity
    density drifts from the spacing's through strong shocks (docs/energy.md); this term
    pulls rho back, within a few h/c, to the density the particle spacing implies (a
    continuous form of the density re-initialisation of Colagrossi & Landrini 2003), so
    plateaus are not biased. Next to an interface (where `fixed.interface` changes: a
    change of material in the paper's scheme, of layer in the energy scheme) the SPH
    spacing is not uniform even in equilibrium, so there the term is off: f_i ramps from 0
    at 2 h_i from the nearest interface to 1 at 4 h_i.
    """
    rho, h, sound, drho = stage.rho, stage.h, stage.sound, stage.drho
    mass, key, distance, rate = fixed.mass, fixed.interface, work.distance, par.relax
    n = x.size
    if n < 2 or rate == 0.0:
        return
    # distance to the nearest interface (midway between unlike neighbours)
    last = -np.inf
    for i in range(n):
        if i > 0 and key[i - 1] != key[i]:
            last = 0.5 * (x[i - 1] + x[i])
        distance[i] = x[i] - last
    last = np.inf
    for i in range(n - 1, -1, -1):
        if i < n - 1 and key[i + 1] != key[i]:
            last = 0.5 * (x[i + 1] + x[i])
        distance[i] = min(distance[i], last - x[i])
    ends = 0 if par.relax_ends else 1
    for i in range(ends, n - ends):
        weight = min(1.0, max(0.0, 0.5 * distance[i] / h[i] - 1.0))
        if weight == 0.0:
            continue
        if i == 0:
            volume = x[1] - x[0]
        elif i == n - 1:
            volume = x[i] - x[i - 1]
        else:
            volume = 0.5 * (x[i + 1] - x[i - 1])
        drho[i] += weight * rate * sound[i] / h[i] * (mass[i] / volume - rho[i])
