"""Equations of state: the paper's barotropic law, and p(rho, e), c(rho, e) of real materials.

The barotropic law of the paper (eqs. 3/5, 8), non-dimensional, one common pressure scale:
each material k has a reference density rho0_k and a Cauchy number Ca_k, and

    p = (rho - rho0_k) / Ca_k,        c_k = Ca_k**-0.5,

so every material starts at rho = rho0_k, p = 0. The specific (per unit mass) elastic
energy with de/drho = p/rho**2 and e(rho0) = 0 is

    e(rho) = (ln(rho/rho0) + rho0/rho - 1) / Ca.

Its NumPy functions (`pressure`, `density`, `sound_speed`, `specific_energy`) take arrays or
floats and broadcast; the compiled loops take p from `barotropic_pressure` (times 1/Ca) or
`barotropic_pressure_ca` (divided by Ca, as `pressure`).

The real materials' equations of state, below, need the energy equation. Their functions
are pure arithmetic, Numba-compiled, so the same function takes floats or NumPy arrays
(broadcast, one Numba specialisation each) and can be called from other Numba kernels.
rho is the density [kg/m^3], e the specific internal energy [J/kg], p [Pa], c [m/s].

Ideal gas (Toro 2009, "Riemann Solvers and Numerical Methods for Fluid Dynamics", 3rd ed.,
ch. 1 and 3):
    p = (gamma - 1) rho e,            c^2 = gamma p / rho.

Stiffened gas (Harlow & Amsden 1971; Ivings, Causon & Toro 1998, Int. J. Numer. Meth.
Fluids 28:395, on exact Riemann solvers for it; the multiphase form of Saurel & Abgrall
1999, J. Comput. Phys. 150:425):
    p = (gamma - 1) rho e - gamma p_inf,   c^2 = gamma (p + p_inf) / rho,
the ideal gas for p_inf = 0.

Mie-Grueneisen on a linear Us = C0 + s up Hugoniot as reference curve, with
Gamma rho = Gamma0 rho0 (Meyers 1994, "Dynamic Behavior of Materials", ch. 4-5; Menikoff &
Plohr 1989, Rev. Mod. Phys. 61:75, sect. II). With chi = 1 - rho0/rho:
    p_H(rho) = rho0 C0^2 chi / (1 - s chi)^2           (Hugoniot from rho0, p = e = 0)
    e_H(rho) = p_H chi / (2 rho0)                      (Rankine-Hugoniot energy jump)
    p(rho, e) = p_H(rho) + Gamma0 rho0 (e - e_H(rho)).
The same p_H is used in tension (chi < 0), as most hydrocodes do; it is singular at
chi = 1/s (compression rho/rho0 = s/(s - 1)), the limit of the linear fit.
Sound speed, from c^2 = (dp/drho)_e + (p/rho^2)(dp/de)_rho with (dp/de)_rho = Gamma0 rho0:
    dp_H/dchi = rho0 C0^2 (1 + s chi)/(1 - s chi)^3
    (dp/drho)_e = (rho0/rho^2) [dp_H/dchi (1 - Gamma0 chi/2) - Gamma0 p_H/2]
    c^2 = (dp/drho)_e + Gamma0 rho0 p / rho^2.
At rho = rho0, e = 0: c = C0.
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit

from sphshock import numba_cache

numba_cache.install()  # cache saves safe across processes


# ---------------------------------------------------------------------------------------
# barotropic: the paper's law (module text), the Python side in NumPy


def pressure(rho, rho0, Ca):
    """Pressure p = (rho - rho0)/Ca (eq. 15 with the material's own rho0)."""
    return (np.asarray(rho) - rho0) / Ca


def density(p, rho0, Ca):
    """Density at pressure p: the inverse of `pressure`."""
    return rho0 + Ca * np.asarray(p)


def sound_speed(Ca):
    """Sound speed c = Ca**-1/2 (eq. 8); constant for each material."""
    return 1.0 / np.sqrt(Ca)


def specific_energy(rho, rho0, Ca):
    """Elastic energy per unit mass, e(rho) = (ln(rho/rho0) + rho0/rho - 1)/Ca."""
    rho = np.asarray(rho)
    return (np.log(rho / rho0) + rho0 / rho - 1.0) / Ca


# The barotropic pressure in the compiled loops. Multiplying by inv_ca = 1/Ca and dividing
# by Ca may differ in the last bit, so each loop keeps the form it was written with.


@njit(cache=True, nogil=True, error_model="numpy")
def barotropic_pressure(rho, rho0, inv_ca):
    """p = (rho - rho0) inv_ca, with inv_ca = 1/Ca (the SPH kernels, the Godunov cells)."""
    return (rho - rho0) * inv_ca


@njit(cache=True, nogil=True, error_model="numpy")
def barotropic_pressure_ca(rho, rho0, Ca):
    """p = (rho - rho0)/Ca, as `pressure` (the exact star state)."""
    return (rho - rho0) / Ca


# ---------------------------------------------------------------------------------------
# ideal and stiffened gas (Toro 2009)


@njit(cache=True, nogil=True)
def stiffened_pressure(rho, e, gamma, p_inf):
    """p = (gamma - 1) rho e - gamma p_inf (p_inf = 0: ideal gas)."""
    return (gamma - 1.0) * rho * e - gamma * p_inf


@njit(cache=True, nogil=True)
def stiffened_sound_speed(rho, e, gamma, p_inf):
    """c = sqrt(gamma (p + p_inf)/rho) = sqrt(gamma (gamma - 1) (e - p_inf/rho))."""
    return np.sqrt(gamma * (gamma - 1.0) * (e - p_inf / rho))


@njit(cache=True, nogil=True)
def stiffened_energy(rho, p, gamma, p_inf):
    """e(rho, p) = (p + gamma p_inf) / ((gamma - 1) rho): the inverse of the pressure."""
    return (p + gamma * p_inf) / ((gamma - 1.0) * rho)


@njit(cache=True, nogil=True)
def ideal_pressure(rho, e, gamma):
    """p = (gamma - 1) rho e."""
    return (gamma - 1.0) * rho * e


@njit(cache=True, nogil=True)
def ideal_sound_speed(rho, e, gamma):
    """c = sqrt(gamma (gamma - 1) e) = sqrt(gamma p/rho)."""
    return np.sqrt(gamma * (gamma - 1.0) * e)


@njit(cache=True, nogil=True)
def ideal_energy(rho, p, gamma):
    """e(rho, p) = p / ((gamma - 1) rho)."""
    return p / ((gamma - 1.0) * rho)


# ---------------------------------------------------------------------------------------
# Mie-Grueneisen on a linear Us-up Hugoniot (Meyers 1994 ch. 4; Menikoff & Plohr 1989)


@njit(cache=True, nogil=True)
def hugoniot_pressure(rho, rho0, C0, s):
    """Pressure on the principal Hugoniot, p_H = rho0 C0^2 chi/(1 - s chi)^2."""
    chi = 1.0 - rho0 / rho
    return rho0 * C0 * C0 * chi / ((1.0 - s * chi) ** 2)


@njit(cache=True, nogil=True)
def hugoniot_energy(rho, rho0, C0, s):
    """Specific energy on the principal Hugoniot, e_H = p_H chi/(2 rho0) = up^2/2."""
    chi = 1.0 - rho0 / rho
    return C0 * C0 * chi * chi / (2.0 * (1.0 - s * chi) ** 2)


@njit(cache=True, nogil=True)
def mie_gruneisen_pressure(rho, e, rho0, C0, s, Gamma0):
    """p(rho, e) = p_H(rho) + Gamma0 rho0 (e - e_H(rho))."""
    chi = 1.0 - rho0 / rho
    d = 1.0 - s * chi
    pH = rho0 * C0 * C0 * chi / (d * d)
    eH = 0.5 * pH * chi / rho0
    return pH + Gamma0 * rho0 * (e - eH)


@njit(cache=True, nogil=True)
def mie_gruneisen_sound_speed(rho, e, rho0, C0, s, Gamma0):
    """c(rho, e) from c^2 = (dp/drho)_e + (p/rho^2) Gamma0 rho0 (see the module text)."""
    chi = 1.0 - rho0 / rho
    d = 1.0 - s * chi
    pH = rho0 * C0 * C0 * chi / (d * d)
    dpH = rho0 * C0 * C0 * (1.0 + s * chi) / (d * d * d)
    eH = 0.5 * pH * chi / rho0
    p = pH + Gamma0 * rho0 * (e - eH)
    dp_drho = rho0 / (rho * rho) * (dpH * (1.0 - 0.5 * Gamma0 * chi) - 0.5 * Gamma0 * pH)
    return np.sqrt(dp_drho + Gamma0 * rho0 * p / (rho * rho))


@njit(cache=True, nogil=True)
def mie_gruneisen_energy(rho, p, rho0, C0, s, Gamma0):
    """e(rho, p) = e_H(rho) + (p - p_H(rho))/(Gamma0 rho0): the inverse of the pressure."""
    chi = 1.0 - rho0 / rho
    d = 1.0 - s * chi
    pH = rho0 * C0 * C0 * chi / (d * d)
    return 0.5 * pH * chi / rho0 + (p - pH) / (Gamma0 * rho0)


# ---------------------------------------------------------------------------------------
# Tillotson (Tillotson 1962, General Atomic report GA-3216; Melosh 1989, "Impact Cratering",
# appendix II): with eta = rho/rho0, mu = eta - 1, omega = 1 + e/(E0 eta^2),
#   compressed or cold (rho >= rho0, or e <= E_iv):
#       p_c = (a + b/omega) rho e + A mu + B mu^2
#   expanded and hot (rho < rho0 and e >= E_cv), with z = rho0/rho - 1:
#       p_e = a rho e + [b rho e/omega + A mu exp(-beta z)] exp(-alpha z^2)
#   in between (rho < rho0, E_iv < e < E_cv): p = ((e - E_iv) p_e + (E_cv - e) p_c)/(E_cv - E_iv).
# The sound speed c^2 = (dp/drho)_e + (p/rho^2)(dp/de)_rho by central differences of p
# (relative steps 1e-6), floored at 0; at rho0, e = 0 it is A/rho0.


@njit(cache=True, nogil=True)
def tillotson_pressure(rho, e, rho0, A, B, E0, a, b, alpha, beta, E_iv, E_cv):
    """p(rho, e) of the Tillotson EoS (module text)."""
    eta = rho / rho0
    mu = eta - 1.0
    omega = 1.0 + e / (E0 * eta * eta)
    p_c = (a + b / omega) * rho * e + A * mu + B * mu * mu
    if rho >= rho0 or e <= E_iv:
        return p_c
    z = rho0 / rho - 1.0
    p_e = a * rho * e + (b * rho * e / omega + A * mu * math.exp(-beta * z)) * math.exp(
        -alpha * z * z
    )
    if e >= E_cv:
        return p_e
    return ((e - E_iv) * p_e + (E_cv - e) * p_c) / (E_cv - E_iv)


@njit(cache=True, nogil=True)
def tillotson_sound_speed(rho, e, rho0, A, B, E0, a, b, alpha, beta, E_iv, E_cv):
    """c(rho, e) from central differences of `tillotson_pressure` (module text)."""
    dr = 1e-6 * rho
    de = 1e-6 * max(abs(e), E0 * 1e-3)
    args = (rho0, A, B, E0, a, b, alpha, beta, E_iv, E_cv)
    p = tillotson_pressure(rho, e, *args)
    dp_drho = (tillotson_pressure(rho + dr, e, *args) - tillotson_pressure(rho - dr, e, *args)) / (
        2.0 * dr
    )
    dp_de = (tillotson_pressure(rho, e + de, *args) - tillotson_pressure(rho, e - de, *args)) / (
        2.0 * de
    )
    c2 = dp_drho + p / (rho * rho) * dp_de
    return math.sqrt(c2) if c2 > 0.0 else 0.0


def tillotson_energy(rho, p, rho0, A, B, E0, a, b, alpha, beta, E_iv, E_cv):
    """e(rho, p): the inverse of `tillotson_pressure` in e (bisection; p rises with e)."""
    args = (rho0, A, B, E0, a, b, alpha, beta, E_iv, E_cv)
    lo, hi = -0.5 * E0, 10.0 * E_cv + 10.0 * E0
    if not tillotson_pressure(rho, lo, *args) <= p <= tillotson_pressure(rho, hi, *args):
        raise ValueError(f"Tillotson: no energy gives p = {p:g} at rho = {rho:g}")
    for _ in range(200):
        mid = 0.5 * (lo + hi)
        if tillotson_pressure(rho, mid, *args) < p:
            lo = mid
        else:
            hi = mid
    return 0.5 * (lo + hi)


# ---------------------------------------------------------------------------------------
# The equations of state as the compiled loops take them (the SPH kernels' particle states,
# `sph.kernels.step`, and the real Godunov reference, `exact.godunov_real`): a kind and a
# row of N_PARAMS numbers per particle or cell (`scene.materials.Material.eos_row`).

BAROTROPIC = 0
STIFFENED_GAS = 1
MIE_GRUNEISEN = 2
TILLOTSON = 3
# eos_params[i]: the EoS's own parameters in 0 .. 9, then the reference sound speed and p_min
C_REF, P_MIN = 10, 11
N_PARAMS = 12
# The smallest sound speed, as a fraction of the reference one (eos_params[i, C_REF]): where
# EoS gives c^2 <= 0 (a gas near vacuum, a solid in deep tension) the step and the
# impedance still need a positive c.
SOUND_FLOOR = 1e-3


@njit(cache=True, nogil=True, error_model="numpy")
def eos_state(kind, params, rho, e):
    """(p, c) of one particle of EoS `kind` with parameters `params` at (rho, e)."""
    if kind == BAROTROPIC:
        p = barotropic_pressure(rho, params[0], params[1])
        c = math.sqrt(1.0 / params[1])
    elif kind == STIFFENED_GAS:
        p = stiffened_pressure(rho, e, params[0], params[1])
        c2 = params[0] * (p + params[1]) / rho
        c = math.sqrt(c2) if c2 > 0.0 else 0.0
    elif kind == MIE_GRUNEISEN:
        p = mie_gruneisen_pressure(rho, e, params[0], params[1], params[2], params[3])
        c = mie_gruneisen_sound_speed(rho, e, params[0], params[1], params[2], params[3])
        if not c > 0.0:  # NaN where c^2 < 0
            c = 0.0
    else:
        q = params
        p = tillotson_pressure(rho, e, q[0], q[1], q[2], q[3], q[4], q[5], q[6], q[7], q[8], q[9])
        c = tillotson_sound_speed(
            rho, e, q[0], q[1], q[2], q[3], q[4], q[5], q[6], q[7], q[8], q[9]
        )
    # the spall (or cavitation) cut-off: no tension beyond the material's p_min
    return max(p, params[P_MIN]), max(c, SOUND_FLOOR * params[C_REF])


@njit(cache=True, nogil=True, error_model="numpy")
def eos_states(kind, params, rho, e, p, c):
    """`eos_state` of every particle into p and c."""
    for i in range(rho.size):
        p[i], c[i] = eos_state(kind[i], params[i], rho[i], e[i])
