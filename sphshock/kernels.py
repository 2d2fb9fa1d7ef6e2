"""Numba kernels: the Gaussian kernel, the pair list and the SPH rates.

Only arrays and scalars cross into these functions; no files, no xarray.
All kernels live in this one module because Numba's cache does not notice a
change in a jitted function of another module (STYLE.md).

Effect switches are passed as *types*, not values: ``ON = (1,)`` and
``OFF = ()`` are tuples of different types, so Numba compiles (and caches) one
specialisation per combination of effects, and each ``if len(flag)`` below is a
compile-time constant that LLVM removes. A disabled term costs nothing in the
pair loops.
"""

import math

import numpy as np
from numba import njit

ON = (1,)
OFF = ()

SQRT_PI = math.sqrt(math.pi)

# Stability status codes returned by `advance` (0 = fine).
STATUS_OK = 0
STATUS_NONFINITE = 1
STATUS_RHO = 2
STATUS_H = 3
STATUS_ORDER = 4
STATUS_NAMES = {STATUS_NONFINITE: "non-finite value", STATUS_RHO: "density rho <= 0",
                STATUS_H: "smoothing length h <= 0",
                STATUS_ORDER: "particle order in x lost (x[i+1] <= x[i])"}


@njit(cache=True)
def gaussian(r, h):
    """W(r, h) = exp(-(r/h)^2) / (h sqrt(pi)), eq. (17)."""
    q = r / h
    return math.exp(-q * q) / (h * SQRT_PI)


@njit(cache=True)
def build_pairs(x, h, kappa, pair_i, pair_j, pair_ei, pair_ej):
    """All pairs i < j with |x_i - x_j| < kappa * max(h_i, h_j), and their exponentials.

    Particles are ordered in x, so the scan from i stops at the first j beyond
    kappa * max(h): O(N) per step. For each pair it stores exp(-(r/h_i)^2) and
    exp(-(r/h_j)^2), the only transcendental work of a step (each is computed
    once per pair and reused by the Omega and the rate passes).
    Returns the number of pairs, or -1 when the buffers are too small.
    """
    n = x.size
    hmax = 0.0
    for i in range(n):
        if h[i] > hmax:
            hmax = h[i]
    reach = kappa * hmax
    capacity = pair_i.size
    npairs = 0
    for i in range(n):
        xi = x[i]
        hi = h[i]
        for j in range(i + 1, n):
            r = x[j] - xi
            if r >= reach:
                break
            hj = h[j]
            if r < kappa * max(hi, hj):
                if npairs == capacity:
                    return -1
                pair_i[npairs] = i
                pair_j[npairs] = j
                qi = r / hi
                qj = r / hj
                pair_ei[npairs] = math.exp(-qi * qi)
                pair_ej[npairs] = math.exp(-qj * qj)
                npairs += 1
    return npairs


@njit(cache=True)
def omega_factors(x, h, rho, mass, npairs, pair_i, pair_j, pair_ei, pair_ej, omega):
    """Omega_i of eq. (12), with dh/drho = -h/rho from eq. (11).

    Omega_i = 1 + (1/rho_i) sum_j m_j W_ij(h_i) (2 q^2 - 1), including j = i
    (q = 0), since dW/dh = W (2 q^2 - 1) / h for the Gaussian.
    """
    n = x.size
    for i in range(n):
        omega[i] = -mass[i] / (h[i] * SQRT_PI)        # the j = i term
    for k in range(npairs):
        i = pair_i[k]
        j = pair_j[k]
        r = x[j] - x[i]
        qi2 = (r / h[i]) ** 2
        qj2 = (r / h[j]) ** 2
        omega[i] += mass[j] * pair_ei[k] / (h[i] * SQRT_PI) * (2.0 * qi2 - 1.0)
        omega[j] += mass[i] * pair_ej[k] / (h[j] * SQRT_PI) * (2.0 * qj2 - 1.0)
    for i in range(n):
        omega[i] = 1.0 + omega[i] / rho[i]


@njit(cache=True)
def pair_rates(x, u, rho, h, mass, p, sound, omega, alpha_u, beta, alpha_rho,
               npairs, pair_i, pair_j, pair_ei, pair_ej, drho, du, viscosity, mass_flux):
    """Rates D rho/Dt and Du/Dt: eqs. (13), (14), (22) and (23), pair by pair.

    Every pair term is added to i and subtracted (with the mass of the other
    particle) from j, so total momentum is conserved to round-off.
    For a pair i < j (x_i < x_j): r = x_j - x_i > 0, r_ij = sign(x_i - x_j) = -1,
    dW_ij(h)/dx_i = 2 r / h^2 W(r, h).
    """
    n = x.size
    for i in range(n):
        drho[i] = 0.0
        du[i] = 0.0
    for k in range(npairs):
        i = pair_i[k]
        j = pair_j[k]
        r = x[j] - x[i]
        hi = h[i]
        hj = h[j]
        wi = pair_ei[k] / (hi * SQRT_PI)
        wj = pair_ej[k] / (hj * SQRT_PI)
        dwi = 2.0 * r / (hi * hi) * wi            # dW_ij(h_i)/dx_i
        dwj = 2.0 * r / (hj * hj) * wj            # dW_ij(h_j)/dx_i
        du_ij = u[i] - u[j]
        # (13): continuity with the Omega correction
        drho[i] += rho[i] / omega[i] * mass[j] / rho[j] * du_ij * dwi
        drho[j] += rho[j] / omega[j] * mass[i] / rho[i] * du_ij * dwj
        # (14): momentum, symmetric in the two smoothing lengths
        f = (p[i] / omega[i] * dwi + p[j] / omega[j] * dwj) / (rho[i] * rho[j])
        du[i] -= mass[j] * f
        du[j] += mass[i] * f
        if len(viscosity) or len(mass_flux):
            # r_ij * mean dW/dx_i, eq. (21): negative for every pair
            rdw = -0.5 * (dwi + dwj)
            w = -du_ij                            # w_ij = (u_i - u_j) r_ij
            vsig = 0.5 * (sound[i] + sound[j] - beta * min(0.0, w))
            if len(viscosity):
                # (22): only approaching pairs (w_ij < 0), Monaghan (1997)
                if w < 0.0:
                    q = alpha_u * vsig / (0.5 * (rho[i] + rho[j])) * du_ij * rdw
                    du[i] += mass[j] * q
                    du[j] -= mass[i] * q
            if len(mass_flux):
                # (23), final form: a flux driven by the pressure difference
                g = alpha_rho * (p[i] - p[j]) / vsig * rdw
                drho[i] += mass[j] / rho[j] * g
                drho[j] -= mass[i] / rho[i] * g


@njit(cache=True)
def compute_rates(x, u, rho, h, mass, rho0, inv_ca, sound, eta, kappa, alpha_u, beta,
                  alpha_rho, pair_i, pair_j, pair_ei, pair_ej, p, omega, drho, du,
                  variable_h, viscosity, mass_flux):
    """h (eq. 11), p (eq. 15), Omega (eq. 12) and the rates for one state.

    Returns the number of pairs, or -1 when the pair buffers are too small.
    With variable_h off, h is left as given and Omega = 1.
    """
    n = x.size
    for i in range(n):
        if len(variable_h):
            h[i] = eta * mass[i] / rho[i]
        p[i] = (rho[i] - rho0[i]) * inv_ca[i]
    npairs = build_pairs(x, h, kappa, pair_i, pair_j, pair_ei, pair_ej)
    if npairs < 0:
        return npairs
    if len(variable_h):
        omega_factors(x, h, rho, mass, npairs, pair_i, pair_j, pair_ei, pair_ej, omega)
    else:
        for i in range(n):
            omega[i] = 1.0
    pair_rates(x, u, rho, h, mass, p, sound, omega, alpha_u, beta, alpha_rho,
               npairs, pair_i, pair_j, pair_ei, pair_ej, drho, du, viscosity, mass_flux)
    return npairs


@njit(cache=True)
def check_state(x, rho, u, h):
    """First violated stability criterion: (status, particle), (0, -1) when fine."""
    n = x.size
    for i in range(n):
        if not (math.isfinite(x[i]) and math.isfinite(rho[i]) and math.isfinite(u[i])
                and math.isfinite(h[i])):
            return STATUS_NONFINITE, i
        if rho[i] <= 0.0:
            return STATUS_RHO, i
        if h[i] <= 0.0:
            return STATUS_H, i
        if i > 0 and x[i] <= x[i - 1]:
            return STATUS_ORDER, i
    return STATUS_OK, -1


@njit(cache=True)
def advance(x, rho_half, u_half, drho_prev, du_prev, dt_prev, dt, nsteps,
            mass, rho0, inv_ca, sound, eta, kappa, alpha_u, beta, alpha_rho,
            pair_i, pair_j, pair_ei, pair_ej, rho, u, h, p, omega, drho, du,
            variable_h, viscosity, mass_flux):
    """`nsteps` leapfrog steps of eqs. (19c-f), in place.

    State on entry: x^k, (rho, u)^(k-1/2) and the rates of step k-1 taken with
    step dt_prev (dt_prev = 0 on the very first step makes this eq. 19a-b).
    Per step: predict (rho, u)^k (19c), h^k (19d), rates^k, then
    (rho, u)^(k+1/2) (19e) and x^(k+1) (19f). The step length may change
    between calls; the kick then spans (dt_prev + dt)/2.
    The predicted state is checked before it is used.
    Returns (steps done, status, particle); rho, u, h, p hold the last
    predicted state.
    """
    n = x.size
    for step in range(nsteps):
        half = 0.5 * dt_prev
        for i in range(n):
            rho[i] = rho_half[i] + half * drho_prev[i]
            u[i] = u_half[i] + half * du_prev[i]
            if len(variable_h):
                h[i] = eta * mass[i] / rho[i]
        status, bad = check_state(x, rho, u, h)
        if status != STATUS_OK:
            return step, status, bad
        npairs = compute_rates(x, u, rho, h, mass, rho0, inv_ca, sound, eta, kappa,
                               alpha_u, beta, alpha_rho, pair_i, pair_j, pair_ei, pair_ej,
                               p, omega, drho, du, variable_h, viscosity, mass_flux)
        if npairs < 0:
            return step, -1, -1
        kick = 0.5 * (dt_prev + dt)
        for i in range(n):
            rho_half[i] += kick * drho[i]
            u_half[i] += kick * du[i]
            drho_prev[i] = drho[i]
            du_prev[i] = du[i]
            x[i] += dt * u_half[i]
        dt_prev = dt
    return nsteps, STATUS_OK, -1
