"""A Lagrangian Godunov reference for scenes with real equations of state, for any time.

The barotropic reference (`godunov.py`) solves the exact Riemann problem at every face; for
p(rho, e) that is too slow per face and step (the isentropes of `impedance` are integrated
ODEs), so here each face takes the two-shock acoustic approximation with shock impedances
(Dukowicz 1985, J. Comput. Phys. 61:119, "A general, non-iterative Riemann solver for
Godunov's method"): W_K = rho_K (c_K + A_K |u* - u_K|) on a compressed side (A = s of the
linear Us-up fit, (gamma + 1)/2 for a gas), rho_K c_K on an expanding one, two fixed-point
passes for u*, and

    p* = (W_R p_L + W_L p_R + W_L W_R (u_L - u_R)) / (W_L + W_R),
    u* = (W_L u_L + W_R u_R + p_L - p_R) / (W_L + W_R).

The update is conservative in mass (Lagrangian cells), momentum and total energy:
    m_i dV_i = dt (u*_{i+1/2} - u*_{i-1/2}),    m_i du_i = -dt (p*_{i+1/2} - p*_{i-1/2}),
    m_i dE_i = -dt (p* u*_{i+1/2} - p* u*_{i-1/2}),
so shocks satisfy the Rankine-Hugoniot conditions whatever the approximate solver, and the
reference converges to the exact solution at first order (the self-convergence estimate
compares N with N/2 cells). Free ends have p* = 0; touching layers are bonded (a material's
p_min cuts its pressure, as in the SPH scheme). It holds where the chain of first shocks
(`impedance.impact_chain`) and the superposed fans (`real.real_solution`) stop: after waves
interact. Gaps between layers are not supported.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from pathlib import Path

import numpy as np
from numba import njit
from numba.core import config as numba_config

from sphshock import numba_cache
from sphshock.checks import check_memory
from sphshock.exact.base import RealMaterialError
from sphshock.thermo import eos
from sphshock.thermo.eos import N_PARAMS, eos_state

numba_cache.install()
# The kernels call eos_state of thermo/eos.py, whose source Numba's cache does not check:
# they are cached under a digest of both modules (CACHE_DIR restored after them).
_user_cache_dir = numba_config.CACHE_DIR
numba_config.CACHE_DIR = numba_cache.digest_cache_dir(
    "godunov-real", (__file__, eos.__file__), Path(__file__).parent / "__pycache__"
)

# The shock slope A of a Tillotson material's face impedance: Us ~ c + 1.5 up, typical of
# metals (the face solver's estimate only; the update stays conservative).
TILLOTSON_SLOPE = 1.5


@njit(cache=True, nogil=True, error_model="numpy")
def _face(p_l, u_l, rho_l, c_l, a_l, p_r, u_r, rho_r, c_r, a_r):
    """(p*, u*) of the two-shock acoustic solver with shock impedances."""
    u_star = 0.5 * (u_l + u_r)
    for _ in range(2):
        w_l = rho_l * (c_l + a_l * max(0.0, u_l - u_star))
        w_r = rho_r * (c_r + a_r * max(0.0, u_star - u_r))
        u_star = (w_l * u_l + w_r * u_r + p_l - p_r) / (w_l + w_r)
    p_star = (w_r * p_l + w_l * p_r + w_l * w_r * (u_l - u_r)) / (w_l + w_r)
    return p_star, u_star


@njit(cache=True, nogil=True, error_model="numpy")
def godunov_real_run(mass, V, u, E, kind, q, slope, x_face, times, cfl, out):
    """Advance the cells to every time of `times`, writing (x, rho, u, p, e) of the cells
    into out[k]. Returns the number of steps, or -1 on a non-finite state."""
    n = mass.size
    p = np.empty(n)
    c = np.empty(n)
    p_f = np.empty(n + 1)
    u_f = np.empty(n + 1)
    t = 0.0
    steps = 0
    for k in range(times.size):
        while True:
            for i in range(n):
                rho = 1.0 / V[i]
                p[i], c[i] = eos_state(kind[i], q[i], rho, E[i] - 0.5 * u[i] * u[i])
            dt = math.inf
            for i in range(n):
                width = x_face[i + 1] - x_face[i]
                du = 0.0
                if i > 0:
                    du = max(du, u[i - 1] - u[i])
                if i < n - 1:
                    du = max(du, u[i] - u[i + 1])
                dt = min(dt, width / (c[i] + slope[i] * du + 1e-300))
            dt *= cfl
            if not dt > 0.0 or not math.isfinite(dt):
                return -1
            last = t + dt >= times[k]
            if last:
                dt = times[k] - t
            # faces: vacuum at both ends (p* = 0), the approximate solver inside
            w = (1.0 / V[0]) * c[0]
            u_f[0] = u[0] - p[0] / w
            p_f[0] = 0.0
            for i in range(1, n):
                p_f[i], u_f[i] = _face(
                    p[i - 1],
                    u[i - 1],
                    1.0 / V[i - 1],
                    c[i - 1],
                    slope[i - 1],
                    p[i],
                    u[i],
                    1.0 / V[i],
                    c[i],
                    slope[i],
                )
            w = (1.0 / V[n - 1]) * c[n - 1]
            u_f[n] = u[n - 1] + p[n - 1] / w
            p_f[n] = 0.0
            for i in range(n):
                f = dt / mass[i]
                V[i] += f * (u_f[i + 1] - u_f[i])
                E[i] -= f * (p_f[i + 1] * u_f[i + 1] - p_f[i] * u_f[i])
                u[i] -= f * (p_f[i + 1] - p_f[i])
                if not (V[i] > 0.0 and math.isfinite(E[i]) and math.isfinite(u[i])):
                    return -1
            for i in range(n + 1):
                x_face[i] += dt * u_f[i]
            t += dt
            steps += 1
            if last:
                break
        for i in range(n):
            rho = 1.0 / V[i]
            e = E[i] - 0.5 * u[i] * u[i]
            pi, _ = eos_state(kind[i], q[i], rho, e)
            out[k, 0, i] = 0.5 * (x_face[i] + x_face[i + 1])
            out[k, 1, i] = rho
            out[k, 2, i] = u[i]
            out[k, 3, i] = pi
            out[k, 4, i] = e
    return steps


numba_config.CACHE_DIR = _user_cache_dir


@dataclass(frozen=True)
class RealReference:
    """Cell states of the reference at each time: x (cell centres), rho, u, p, e."""

    times: tuple
    states: tuple  # one dict per time
    cells: int
    steps: int

    def sample(self, x, t: float) -> dict:
        """The reference's piecewise-constant state at positions x and one of its times."""
        state = self.states[self.times.index(t)]
        idx = np.clip(np.searchsorted(state["x"], np.asarray(x, float)), 0, state["x"].size - 1)
        near = np.abs(state["x"][np.maximum(idx - 1, 0)] - x) < np.abs(state["x"][idx] - x)
        idx = np.where(near, np.maximum(idx - 1, 0), idx)
        return {k: state[k][idx] for k in ("rho", "u", "p", "e")}


def _cell_arrays(scene, per_length: int):
    mass, V, u, E, kind, q, slope = [], [], [], [], [], [], []
    for k, layer in enumerate(scene.layers):
        if k and layer.x[0] > scene.layers[k - 1].x[1] + 1e-12:
            raise RealMaterialError(
                f"scene {scene.name}: layers.{k}: the real reference has no gaps; close the gap"
            )
        m = scene.materials[layer.material]
        count = max(1, round((layer.x[1] - layer.x[0]) * per_length))
        dx = (layer.x[1] - layer.x[0]) / count
        rho, p = scene.layer_density(k), scene.layer_pressure(k)
        e = m.energy(rho, p)
        if m.eos == "mie_gruneisen":
            slope_k = m.s
        elif m.eos in ("ideal_gas", "stiffened_gas"):
            slope_k = 0.5 * (m.gamma + 1.0)
        elif m.eos == "tillotson":
            slope_k = TILLOTSON_SLOPE
        else:
            raise RealMaterialError(
                f"materials.{layer.material}: no real reference for eos {m.eos}"
            )
        kind_k, row = m.eos_row()
        for _ in range(count):
            mass.append(rho * dx)
            V.append(1.0 / rho)
            u.append(layer.u)
            E.append(e + 0.5 * layer.u**2)
            kind.append(kind_k)
            q.append(row)
            slope.append(slope_k)
    widths = np.asarray(mass) * np.asarray(V)
    x_face = scene.layers[0].x[0] + np.concatenate([[0.0], np.cumsum(widths)])
    return (
        np.asarray(mass),
        np.asarray(V),
        np.asarray(u, float),
        np.asarray(E),
        np.asarray(kind, np.int64),
        np.asarray(q, float),
        np.asarray(slope, float),
        x_face,
    )


def real_reference(scene, times, per_length: int = 400, cfl: float = 0.4) -> RealReference:
    """The reference at `times` (increasing, > 0) with `per_length` cells per unit length."""
    times = np.asarray(sorted(times), float)
    cells = sum(max(1, round((lay.x[1] - lay.x[0]) * per_length)) for lay in scene.layers)
    # the cells' columns (with their EoS rows) and the kernel's, then 5 arrays per time
    check_memory(
        8 * cells * (16 + N_PARAMS + 5 * times.size),
        f"scene {scene.name!r}: a real Godunov reference of {cells} cells",
        "lower its cells per unit length",
    )
    mass, V, u, E, kind, q, slope, x_face = _cell_arrays(scene, per_length)
    out = np.empty((times.size, 5, mass.size))
    steps = godunov_real_run(mass, V, u, E, kind, q, slope, x_face, times, cfl, out)
    if steps < 0:
        raise ValueError(f"scene {scene.name}: the real reference met a non-finite state")
    names = ("x", "rho", "u", "p", "e")
    states = tuple({k: out[j, i].copy() for i, k in enumerate(names)} for j in range(times.size))
    return RealReference(tuple(float(t) for t in times), states, mass.size, steps)


def self_convergence(scene, t: float, per_length: int = 400) -> dict:
    """L1 (over the material) of p and u between the reference at per_length and at half of
    it, relative to the largest |p| and |u| of the finer: the reference's own error scale."""
    fine = real_reference(scene, [t], per_length)
    coarse = real_reference(scene, [t], per_length // 2)
    x = fine.states[0]["x"]
    c = coarse.sample(x, t)
    out = {}
    for key in ("p", "u"):
        f = fine.states[0][key]
        out[key] = float(np.mean(np.abs(f - c[key])) / np.max(np.abs(f)))
    return out
