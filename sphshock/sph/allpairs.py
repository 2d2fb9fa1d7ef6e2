"""The same SPH rates as `kernels.compute_rates`, written plainly over all pairs in NumPy.

O(N^2) in time and memory: a transcription of eqs. (11)-(15), (21)-(23) that
the tests compare the Numba kernels with, and the benchmarks time against.
"""

import numpy as np


def rates(
    x,
    u,
    rho,
    mass,
    rho0,
    Ca,
    eta=1.2,
    kappa=4.0,
    alpha_u=1.0,
    beta=2.0,
    alpha_rho=0.4,
    variable_h=True,
    viscosity=True,
    mass_flux=True,
    h=None,
    mass_flux_form="paper",
    omega_form="mass",
):
    """Return (drho/dt, du/dt, Omega, h) for one state, from dense N x N matrices.

    `mass_flux_form` as in the scene's effects: "paper" (23), "volume" (23) plus the
    relaxation to the spacing density, "delta" (delta-SPH in pressure form); `omega_form`
    as numerics.omega: Omega from masses over rho_i (eq. 12) or from volumes m_j/rho_j."""
    h = eta * mass / rho if variable_h else np.asarray(h, dtype=float)
    p = (rho - rho0) / Ca
    c = 1.0 / np.sqrt(Ca)
    xij = x[:, None] - x[None, :]  # x_i - x_j
    dist = np.abs(xij)
    inside = dist < kappa * np.maximum(h[:, None], h[None, :])
    offdiag = inside & ~np.eye(x.size, dtype=bool)

    def kernel(hh):  # W_ij(h) and dW_ij(h)/dx_i
        w = np.exp(-((xij / hh) ** 2)) / (hh * np.sqrt(np.pi))
        return w, -2.0 * xij / hh**2 * w

    w_hi, dw_hi = kernel(h[:, None])  # with h_i
    w_hj, dw_hj = kernel(h[None, :])  # with h_j

    if variable_h:  # (12), j = i included
        dw_dh = w_hi * (2.0 * (xij / h[:, None]) ** 2 - 1.0) / h[:, None]
        weights = mass / rho if omega_form == "volume" else mass
        factor = h if omega_form == "volume" else h / rho
        omega = 1.0 + factor * np.sum(np.where(inside, weights[None, :] * dw_dh, 0.0), axis=1)
    else:
        omega = np.ones_like(x)

    vol_j = (mass / rho)[None, :]
    du_ij = u[:, None] - u[None, :]
    drho = rho / omega * np.sum(np.where(offdiag, vol_j * du_ij * dw_hi, 0.0), axis=1)  # (13)
    press = (p / omega)[:, None] * dw_hi + (p / omega)[None, :] * dw_hj
    du = -1.0 / rho * np.sum(np.where(offdiag, vol_j * press, 0.0), axis=1)  # (14)

    r_ij = np.sign(xij)
    dw_mean = 0.5 * (dw_hi + dw_hj)
    w_ij = du_ij * r_ij
    vsig = 0.5 * (c[:, None] + c[None, :] - beta * np.minimum(0.0, w_ij))  # (21)
    if viscosity:  # (22)
        rho_mean = 0.5 * (rho[:, None] + rho[None, :])
        term = mass[None, :] * alpha_u * vsig / rho_mean * du_ij * r_ij * dw_mean
        du = du + np.sum(np.where(offdiag & (w_ij < 0), term, 0.0), axis=1)
    if mass_flux and mass_flux_form in ("paper", "volume"):  # (23)
        term = alpha_rho * (p[:, None] - p[None, :]) * vol_j / vsig * r_ij * dw_mean
        drho = drho + np.sum(np.where(offdiag, term, 0.0), axis=1)
    if mass_flux and mass_flux_form == "volume":
        drho = drho + alpha_rho * c / h * _interface_weight(x, h, rho0, Ca) * (
            mass / _spacing_volume(x) - rho
        )
    if mass_flux and mass_flux_form == "delta":
        # renormalised gradient: sum_j (p_j - p_i) dW_ij/dx_i V_j / sum_j (x_j - x_i) dW_ij/dx_i V_j
        grad_p = np.sum(
            np.where(offdiag, -(p[:, None] - p[None, :]) * dw_hi * vol_j, 0.0), 1
        ) / np.sum(np.where(offdiag, -xij * dw_hi * vol_j, 0.0), 1)
        xji = -xij
        jump = (p[None, :] - p[:, None]) - 0.5 * (grad_p[:, None] + grad_p[None, :]) * xji
        with np.errstate(divide="ignore", invalid="ignore"):
            laplace = np.where(offdiag, 2.0 * jump * xji / xji**2 * dw_mean, 0.0)
        coefficient = alpha_rho * 0.5 * (h[:, None] + h[None, :]) * 0.5 * (c[:, None] + c[None, :])
        drho = drho + Ca * np.sum(coefficient * laplace * vol_j, axis=1)
    return drho, du, omega, h


def state_rates(state: dict, particles, numerics, plan):
    """`rates` of a solver state (x, u, rho, h) with a scene's particles, numerics and
    effects plan: what `kernels.compute_rates` evaluates on the same state."""
    return rates(
        state["x"],
        state["u"],
        state["rho"],
        particles.mass,
        particles.rho0,
        particles.Ca,
        eta=numerics.eta,
        kappa=numerics.kappa,
        alpha_u=numerics.alpha_u,
        beta=numerics.beta,
        alpha_rho=numerics.alpha_rho,
        variable_h=plan.variable_h,
        viscosity=plan.viscosity,
        mass_flux=plan.mass_flux,
        h=state["h"],
        mass_flux_form=plan.mass_flux_form,
        omega_form=numerics.omega,
    )


def _spacing_volume(x):
    """(x_{i+1} - x_{i-1})/2, one-sided at the ends (x sorted)."""
    v = np.empty_like(x)
    v[1:-1] = 0.5 * (x[2:] - x[:-2])
    v[0], v[-1] = x[1] - x[0], x[-1] - x[-2]
    return v


def _interface_weight(x, h, rho0, Ca):
    """0 within 2 h of a material interface, 1 beyond 4 h, linear between."""
    jump = (np.diff(rho0) != 0) | (np.diff(Ca) != 0)
    faces = 0.5 * (x[1:] + x[:-1])[jump]
    if faces.size == 0:
        return np.ones_like(x)
    distance = np.min(np.abs(x[:, None] - faces[None, :]), axis=1)
    return np.clip(0.5 * distance / h - 1.0, 0.0, 1.0)
