"""The pair passes on several threads, for big runs (`compute_rates` with threads > 1).

The particles are split into `threads` parts of about equal pair counts; each thread runs
the serial pair loop (`omega_sums`, `pair_rates`, `riemann_pair_rates`) over the pairs of
its part, into sums of its own (a pair (i, j) adds to j, which may lie in the next part:
no two threads write one array), and the parts are added, particle by particle, in a fixed
order. So the rates equal the one-thread rates to round-off (the sums are grouped
differently) and the same thread count always gives the same bits. The pair scan, the
exponentials and the per-particle passes stay serial.
"""

import numpy as np
from numba import njit, prange

from .pairs import omega_sums
from .paper import pair_rates
from .riemann import riemann_pair_rates


@njit(cache=True, nogil=True, error_model="numpy")
def split_by_pairs(pair_start, threads):
    """Part boundaries 0 = b_0 <= ... <= b_threads = N with about npairs/threads pairs
    in each part [b_c, b_c+1)."""
    n = pair_start.size - 1
    bounds = np.empty(threads + 1, np.int64)
    for c in range(threads + 1):
        bounds[c] = np.searchsorted(pair_start[:n], pair_start[n] * c // threads)
    bounds[0] = 0
    bounds[threads] = n
    return bounds


@njit(parallel=True, cache=True, nogil=True, error_model="numpy")
def add_parts(parts, out):
    """out[i] = parts[0, i] + parts[1, i] + ..., in that order."""
    for i in prange(out.size):
        total = 0.0
        for c in range(parts.shape[0]):
            total += parts[c, i]
        out[i] = total


@njit(parallel=True, cache=True, nogil=True, error_model="numpy")
def parallel_omega_sums(threads, inv_h, weights, pairs, omega):
    """`omega_sums` (eq. 12) over all particles on `threads` threads."""
    bounds = split_by_pairs(pairs[0], threads)
    parts = np.empty((threads, inv_h.size))
    for c in prange(threads):
        omega_sums(bounds[c], bounds[c + 1], inv_h, weights, pairs, parts[c])
    add_parts(parts, omega)


@njit(parallel=True, cache=True, nogil=True, error_model="numpy")
def parallel_pair_rates(
    threads,
    x,
    u,
    p,
    sound,
    mass,
    rho,
    h,
    inv_ca,
    grad,
    inv_rho,
    vol,
    cont,
    p_omega,
    grad_p,
    alpha_u,
    beta,
    alpha_rho,
    pairs,
    drho,
    du,
    viscosity,
    mass_flux,
    delta_diffusion,
):
    """`pair_rates` (eqs. 13, 14, 22, 23) of all particles on `threads` threads."""
    bounds = split_by_pairs(pairs[0], threads)
    parts_rho = np.empty((threads, x.size))
    parts_u = np.empty((threads, x.size))
    for c in prange(threads):
        pair_rates(
            bounds[c],
            bounds[c + 1],
            x,
            u,
            p,
            sound,
            mass,
            rho,
            h,
            inv_ca,
            grad,
            inv_rho,
            vol,
            cont,
            p_omega,
            grad_p,
            alpha_u,
            beta,
            alpha_rho,
            pairs,
            parts_rho[c],
            parts_u[c],
            viscosity,
            mass_flux,
            delta_diffusion,
        )
    add_parts(parts_rho, drho)
    add_parts(parts_u, du)


@njit(parallel=True, cache=True, nogil=True, error_model="numpy")
def parallel_riemann_rates(
    threads,
    x,
    u,
    p,
    grad,
    inv_rho,
    vol,
    cont,
    p_omega,
    impedance,
    layer,
    sound,
    alpha_u,
    beta,
    alpha_rho,
    pairs,
    drho,
    du,
    viscosity,
    mass_flux,
):
    """`riemann_pair_rates` (docs/scheme.md) of all particles on `threads` threads."""
    bounds = split_by_pairs(pairs[0], threads)
    parts_rho = np.empty((threads, x.size))
    parts_u = np.empty((threads, x.size))
    for c in prange(threads):
        riemann_pair_rates(
            bounds[c],
            bounds[c + 1],
            x,
            u,
            p,
            grad,
            inv_rho,
            vol,
            cont,
            p_omega,
            impedance,
            layer,
            sound,
            alpha_u,
            beta,
            alpha_rho,
            pairs,
            parts_rho[c],
            parts_u[c],
            viscosity,
            mass_flux,
        )
    add_parts(parts_rho, drho)
    add_parts(parts_u, du)
