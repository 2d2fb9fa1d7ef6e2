"""The same SPH rates as `kernels.rates`, written plainly over all pairs in NumPy.

O(N^2) in time and memory: a transcription of eqs. (11)-(15), (21)-(23) (`rates`, the
paper's scheme) and of the pair Riemann rates of the `riemann` scheme (`riemann_rates`)
that the tests compare the Numba kernels with, and the benchmarks time against.
`state_rates` picks the scheme from numerics.scheme.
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
    xij, inside, offdiag, w_hi, dw_hi, dw_hj = _pair_kernels(x, h, kappa)
    omega = _omega(xij, inside, w_hi, h, mass, rho, variable_h, omega_form)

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


def riemann_pair_terms(
    x,
    u,
    rho,
    mass,
    rho0,
    Ca,
    layer,
    eta=1.2,
    kappa=4.0,
    alpha_u=1.0,
    alpha_rho=1.0,
    beta=2.0,
    variable_h=True,
    viscosity=True,
    mass_flux=True,
    h=None,
    omega_form="volume",
):
    """The N x N pair terms of the `riemann` scheme: (D rho_i/Dt)_ij, (Du_i/Dt)_ij, and
    Omega and h; `riemann_rates` sums them over j (the tests take sum_j |term| as the
    round-off scale of each rate, and check m_i (Du_i/Dt)_ij = -m_j (Du_j/Dt)_ji).

    An acoustic Riemann problem between each pair, with the impedance Z = rho0 c,
    c = 1/sqrt(Ca), of each particle's material and Z_s = Z_i + Z_j:
      u~_ij = (Z_i u_i + Z_j u_j)/Z_s - chi_ij alpha_rho r_ij (p_i - p_j)/Z_s,
      (D rho_i/Dt)_ij = (rho_i/Omega_i) V_j 2 (u_i - u~_ij) g_i,
      (Du_i/Dt)_ij = -(V_i V_j/m_i) [(2/Z_s)(Z_j p_i g_i/Omega_i + Z_i p_j g'_j/Omega_j)
                                     + Pi_ij (g_i + g'_j)],
      Pi_ij = -alpha_u (Y_i Y_j/(Y_i + Y_j)) w_ij,  w_ij = (u_i - u_j) r_ij,
      Y_k = Z_k + rho_k (beta/2) max(0, -w_ij) (grown for a strong shock),
    g_i = dW_ij(h_i)/dx_i, g'_j = dW_ij(h_j)/dx_i, r_ij = sign(x_i - x_j), V = m/rho;
    chi_ij = 1 when i and j lie in different layers (`layer`, the layer index of each
    particle: two adjacent layers of one material are still two) and `mass_flux` is on,
    else 0; Pi only with `viscosity`. Pairs with |x_ij| < kappa max(h_i, h_j), j != i.
    Omega as in `rates` (`omega_form`, by default over volumes; 1 without variable_h).
    """
    h = eta * mass / rho if variable_h else np.asarray(h, dtype=float)
    p = (rho - rho0) / Ca
    c = 1.0 / np.sqrt(Ca)
    z = rho0 * c
    layer = np.asarray(layer)
    xij, inside, offdiag, w_hi, g_i, g_j = _pair_kernels(x, h, kappa)
    omega = _omega(xij, inside, w_hi, h, mass, rho, variable_h, omega_form)

    vol = mass / rho
    z_i, z_j = z[:, None], z[None, :]
    z_s = z_i + z_j
    r_ij = np.sign(xij)
    chi = (layer[:, None] != layer[None, :]) if mass_flux else np.zeros(xij.shape, bool)
    u_tilde = (z_i * u[:, None] + z_j * u[None, :]) / z_s - chi * alpha_rho * r_ij * (
        p[:, None] - p[None, :]
    ) / z_s
    drho_ij = (rho / omega)[:, None] * vol[None, :] * 2.0 * (u[:, None] - u_tilde) * g_i

    p_om = p / omega
    force = 2.0 / z_s * (z_j * p_om[:, None] * g_i + z_i * p_om[None, :] * g_j)
    if viscosity:
        w_ij = (u[:, None] - u[None, :]) * r_ij
        y = z[:, None] + 0.5 * beta * np.maximum(0.0, -w_ij) * rho[:, None]
        y_i, y_j = y, y.T  # the shock impedance of i and of j for the pair (w_ij = w_ji)
        pi_ij = -alpha_u * y_i * y_j / (y_i + y_j) * w_ij
        force = force + pi_ij * (g_i + g_j)
    du_ij = -(vol[:, None] * vol[None, :] / mass[:, None]) * force
    return np.where(offdiag, drho_ij, 0.0), np.where(offdiag, du_ij, 0.0), omega, h


def riemann_rates(x, u, rho, mass, rho0, Ca, layer, **settings):
    """Return (drho/dt, du/dt, Omega, h) of the `riemann` scheme for one state: the sums
    over j of `riemann_pair_terms` (which takes the same arguments)."""
    drho_ij, du_ij, omega, h = riemann_pair_terms(x, u, rho, mass, rho0, Ca, layer, **settings)
    return drho_ij.sum(axis=1), du_ij.sum(axis=1), omega, h


def state_rates(state: dict, particles, numerics, plan, terms=False):
    """The rates of a solver state (x, u, rho, h) with a scene's particles, numerics and
    effects plan, by numerics.scheme (`rates` or `riemann_rates`; the riemann scheme reads
    particles.layer and ignores the plan's mass-flux form): what `kernels.rates`
    evaluates on the same state. `terms`: for riemann, the pair terms instead."""
    state_args = (
        state["x"],
        state["u"],
        state["rho"],
        particles.mass,
        particles.rho0,
        particles.Ca,
    )
    settings = {
        "eta": numerics.eta,
        "kappa": numerics.kappa,
        "alpha_u": numerics.alpha_u,
        "alpha_rho": numerics.alpha_rho,
        "beta": numerics.beta,
        "variable_h": plan.variable_h,
        "viscosity": plan.viscosity,
        "mass_flux": plan.mass_flux,
        "h": state["h"],
        "omega_form": numerics.omega,
    }
    if numerics.scheme == "riemann":
        riemann = riemann_pair_terms if terms else riemann_rates
        return riemann(*state_args, particles.layer, **settings)
    if terms:
        raise ValueError("pair terms are given for the riemann scheme only")
    return rates(*state_args, mass_flux_form=plan.mass_flux_form, **settings)


def _pair_kernels(x, h, kappa):
    """x_i - x_j, the pairs inside the support |x_ij| < kappa max(h_i, h_j) (with and
    without j = i), W_ij(h_i), and dW_ij/dx_i with h_i and with h_j (eq. 17)."""
    xij = x[:, None] - x[None, :]
    inside = np.abs(xij) < kappa * np.maximum(h[:, None], h[None, :])
    offdiag = inside & ~np.eye(x.size, dtype=bool)

    def kernel(hh):  # W_ij(h) and dW_ij(h)/dx_i
        w = np.exp(-((xij / hh) ** 2)) / (hh * np.sqrt(np.pi))
        return w, -2.0 * xij / hh**2 * w

    w_hi, dw_hi = kernel(h[:, None])
    _, dw_hj = kernel(h[None, :])
    return xij, inside, offdiag, w_hi, dw_hi, dw_hj


def _omega(xij, inside, w_hi, h, mass, rho, variable_h, omega_form):
    """Omega of eq. (12), j = i included, over masses / rho_i or over volumes m_j/rho_j
    (`omega_form`); 1 without variable_h."""
    if not variable_h:
        return np.ones_like(h)
    dw_dh = w_hi * (2.0 * (xij / h[:, None]) ** 2 - 1.0) / h[:, None]
    weights = mass / rho if omega_form == "volume" else mass
    factor = h if omega_form == "volume" else h / rho
    return 1.0 + factor * np.sum(np.where(inside, weights[None, :] * dw_dh, 0.0), axis=1)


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
