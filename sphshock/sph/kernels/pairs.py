"""The Gaussian kernel and the pair list: the geometry every scheme's rates share.

Only arrays and scalars cross into these functions; no files, no xarray.
"""

import math

import numpy as np
from numba import njit

SQRT_PI = math.sqrt(math.pi)
INV_SQRT_PI = 1.0 / SQRT_PI


@njit(cache=True, nogil=True, error_model="numpy")
def gaussian(r, h):
    """W(r, h) = exp(-(r/h)^2) / (h sqrt(pi)), eq. (17)."""
    q = r / h
    return math.exp(-q * q) / (h * SQRT_PI)


# exp(x) = 2^k exp(r), x = k ln 2 + r, |r| <= ln(2)/2, for `exp_neg`
LOG2_E = 1.4426950408889634
LN2_HI = 0.693147180369123816490  # ln 2 split so that k * LN2_HI is exact
LN2_LO = 1.90821492927058770002e-10
# Taylor coefficients 1/12!, ..., 1/2!, 1, 1 of exp(r): truncation error < 2e-16 on |r| <= ln(2)/2
EXP_TAYLOR = tuple(1.0 / math.factorial(k) for k in range(12, -1, -1))


@njit(cache=True, nogil=True, error_model="numpy", fastmath={"contract"})
def exp_neg(q2, out, scratch, count):
    """out[k] = exp(-q2[k]) for k < count, within 2 ulp of libm, as a loop that LLVM
    vectorises (libm's exp is one call per value). q2 >= 0; beyond q2 = 700 the value stays
    exp(-700) = 1e-304, which is W = 0 for the rates."""
    for k in range(count):
        x = -min(q2[k], 700.0)
        n = math.floor(x * LOG2_E + 0.5)
        r = x - n * LN2_HI - n * LN2_LO
        value = 0.0
        for c in EXP_TAYLOR:
            value = value * r + c
        out[k] = value
        scratch[k] = (np.int64(n) + 1023) << 52  # the bits of the double 2^n
    scale = scratch.view(np.float64)
    for k in range(count):
        out[k] *= scale[k]


@njit(cache=True, nogil=True, error_model="numpy")
def build_pairs(x, h, inv_h, kappa, weights, pairs, omega, variable_h):
    """All pairs i < j with |x_i - x_j| < kappa * max(h_i, h_j), their exponentials, Omega.

    Particles are ordered in x, so the scan from i stops at the first j beyond
    kappa * max(h): O(N) per step. The pairs of particle i are pair_j[pair_start[i]:
    pair_start[i + 1]]. For each pair it stores q^2 = (r/h)^2 and exp(-q^2) for h_i and
    for h_j, the only transcendental work of a step, done once per pair by `exp_neg`
    and reused by the rate pass.

    With variable_h it also sums the Omega_i of eq. (12), with dh/drho = -h/rho
    of eq. (11) and dW/dh = W (2 q^2 - 1)/h for the Gaussian:
        Omega_i = 1 + (1/rho_i) sum_j m_j W_ij(h_i) (2 q_i^2 - 1),  j = i included;
    `omega` then holds the sum (`step.rates` divides by rho and adds 1). `weights`
    is m, or m/rho for numerics.omega = volume.
    `pairs` is a `state.Pairs`. Returns the number of pairs, or -1 when the buffers are too
    small.
    """
    pair_start, pair_j, q2i, q2j = pairs.start, pairs.j, pairs.q2i, pairs.q2j
    ei, ej, scratch = pairs.ei, pairs.ej, pairs.scratch
    n = x.size
    hmax = 0.0
    for i in range(n):
        hmax = max(hmax, h[i])
        omega[i] = 0.0
    reach = kappa * hmax
    capacity = pair_j.size
    npairs = 0
    for i in range(n):
        pair_start[i] = npairs
        xi, hi, inv_hi = x[i], h[i], inv_h[i]
        for j in range(i + 1, n):
            r = x[j] - xi
            if r >= reach:
                break
            if npairs == capacity:
                return -1
            # written always, kept (npairs advanced) only inside the support: no branch
            pair_j[npairs] = j
            q2i[npairs] = (r * inv_hi) ** 2
            q2j[npairs] = (r * inv_h[j]) ** 2
            npairs += np.int64(r < kappa * max(hi, h[j]))
    pair_start[n] = npairs
    exp_neg(q2i, ei, scratch, npairs)
    exp_neg(q2j, ej, scratch, npairs)
    if len(variable_h):
        for i in range(n):
            total = -weights[i]  # the j = i term: q = 0
            for k in range(pair_start[i], pair_start[i + 1]):
                j = pair_j[k]
                total += weights[j] * ei[k] * (2.0 * q2i[k] - 1.0)
                omega[j] += weights[i] * ej[k] * (2.0 * q2j[k] - 1.0) * inv_h[j] * INV_SQRT_PI
            omega[i] += total * inv_h[i] * INV_SQRT_PI
    return npairs
