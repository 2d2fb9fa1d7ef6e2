"""Equation of state of the paper, per material.

Each material k has a reference density rho0_k and a Cauchy number Ca_k. The
non-dimensional EoS (3)/(5) with one common pressure scale is

    p = (rho - rho0_k) / Ca_k,        c_k = Ca_k**-0.5   (eq. 8)

so every material starts at rho = rho0_k, p = 0. The specific (per unit mass)
elastic energy with de/drho = p/rho**2 and e(rho0) = 0 is

    e(rho) = (ln(rho/rho0) + rho0/rho - 1) / Ca.

All functions take NumPy arrays or floats and broadcast.
"""

import numpy as np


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
