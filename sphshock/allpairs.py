"""The same SPH rates as `kernels.compute_rates`, written plainly over all pairs in NumPy.

O(N^2) in time and memory: a transcription of eqs. (11)-(15), (21)-(23) that
the tests compare the Numba kernels with, and the benchmarks time against.
"""

import numpy as np


def rates(x, u, rho, mass, rho0, Ca, eta=1.2, kappa=4.0, alpha_u=1.0, beta=2.0,
          alpha_rho=0.4, variable_h=True, viscosity=True, mass_flux=True, h=None):
    """Return (drho/dt, du/dt, Omega, h) for one state, from dense N x N matrices."""
    h = eta * mass / rho if variable_h else np.asarray(h, dtype=float)
    p = (rho - rho0) / Ca
    c = 1.0 / np.sqrt(Ca)
    xij = x[:, None] - x[None, :]                         # x_i - x_j
    dist = np.abs(xij)
    inside = dist < kappa * np.maximum(h[:, None], h[None, :])
    offdiag = inside & ~np.eye(x.size, dtype=bool)

    def kernel(hh):                                       # W_ij(h) and dW_ij(h)/dx_i
        w = np.exp(-(xij / hh) ** 2) / (hh * np.sqrt(np.pi))
        return w, -2.0 * xij / hh ** 2 * w

    w_hi, dw_hi = kernel(h[:, None])                      # with h_i
    w_hj, dw_hj = kernel(h[None, :])                      # with h_j

    if variable_h:                                        # (12), j = i included
        dw_dh = w_hi * (2.0 * (xij / h[:, None]) ** 2 - 1.0) / h[:, None]
        omega = 1.0 + h / rho * np.sum(np.where(inside, mass[None, :] * dw_dh, 0.0), axis=1)
    else:
        omega = np.ones_like(x)

    vol_j = (mass / rho)[None, :]
    du_ij = u[:, None] - u[None, :]
    drho = rho / omega * np.sum(np.where(offdiag, vol_j * du_ij * dw_hi, 0.0), axis=1)   # (13)
    press = (p / omega)[:, None] * dw_hi + (p / omega)[None, :] * dw_hj
    du = -1.0 / rho * np.sum(np.where(offdiag, vol_j * press, 0.0), axis=1)            # (14)

    r_ij = np.sign(xij)
    dw_mean = 0.5 * (dw_hi + dw_hj)
    w_ij = du_ij * r_ij
    vsig = 0.5 * (c[:, None] + c[None, :] - beta * np.minimum(0.0, w_ij))              # (21)
    if viscosity:                                                                       # (22)
        rho_mean = 0.5 * (rho[:, None] + rho[None, :])
        term = mass[None, :] * alpha_u * vsig / rho_mean * du_ij * r_ij * dw_mean
        du = du + np.sum(np.where(offdiag & (w_ij < 0), term, 0.0), axis=1)
    if mass_flux:                                                                       # (23)
        term = alpha_rho * (p[:, None] - p[None, :]) * vol_j / vsig * r_ij * dw_mean
        drho = drho + np.sum(np.where(offdiag, term, 0.0), axis=1)
    return drho, du, omega, h
