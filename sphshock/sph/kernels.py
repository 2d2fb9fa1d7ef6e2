"""Numba kernels: the Gaussian kernel, the pair list and the SPH rates.

Only arrays and scalars cross into these functions; no files, no xarray.
All kernels live in this one module because Numba's cache does not notice a
change in a jitted function of another module.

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
# The compile-time switches, in the order `compute_rates` and `advance` take them last.
SWITCHES = (
    "variable_h",
    "viscosity",
    "mass_flux",
    "spacing_relaxation",
    "delta_diffusion",
    "omega_volume",
)

SQRT_PI = math.sqrt(math.pi)
INV_SQRT_PI = 1.0 / SQRT_PI

# Stability status codes returned by `advance` (0 = fine).
STATUS_OK = 0
STATUS_NONFINITE = 1
STATUS_RHO = 2
STATUS_H = 3
STATUS_ORDER = 4
STATUS_NAMES = {
    STATUS_NONFINITE: "non-finite value",
    STATUS_RHO: "density rho <= 0",
    STATUS_H: "smoothing length h <= 0",
    STATUS_ORDER: "particle order in x lost (x[i+1] <= x[i])",
}


def switch_flags(switches: dict) -> tuple:
    """The switches as the kernels take them (ON or OFF), in the order of SWITCHES.

    `switches` maps every name of SWITCHES to a truth value; a missing or unknown name is
    an error, so a switch can never be passed in the wrong place.
    """
    if set(switches) != set(SWITCHES):
        raise ValueError(f"kernel switches {sorted(switches)}: give exactly {', '.join(SWITCHES)}")
    return tuple(ON if switches[name] else OFF for name in SWITCHES)


@njit(cache=True, error_model="numpy")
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


def new_work_arrays(n: int) -> tuple:
    """The per-particle work arrays of `compute_rates`, for n particles."""
    return tuple(np.zeros(n) for _ in range(11))


def new_pair_buffers(n: int, capacity: int) -> tuple:
    """The pair buffers `build_pairs` fills, for n particles and up to `capacity` pairs:
    (pair_start, pair_j, q_i^2, q_j^2, exp(-q_i^2), exp(-q_j^2), scratch)."""
    return (
        np.empty(n + 1, np.int64),
        np.empty(capacity, np.int64),
        *(np.empty(capacity) for _ in range(4)),
        np.empty(capacity, np.int64),
    )


@njit(cache=True, error_model="numpy", fastmath={"contract"})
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


@njit(cache=True, error_model="numpy")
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
    `omega` then holds the sum (`compute_rates` divides by rho and adds 1). `weights`
    is m, or m/rho for numerics.omega = volume.
    Returns the number of pairs, or -1 when the buffers are too small.
    """
    pair_start, pair_j, q2i, q2j, ei, ej, scratch = pairs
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


@njit(cache=True, error_model="numpy")
def pressure_gradient(x, p, vol, pairs, grad, grad_p, renorm):
    """Renormalised SPH gradient of p (Antuono et al. 2010), for delta-SPH:
    grad p_i = sum_j (p_j - p_i) dW_ij/dx_i V_j / sum_j (x_j - x_i) dW_ij/dx_i V_j,
    exact for linear p, also next to a free end (one-sided neighbours)."""
    pair_start, pair_j, _, _, ei, ej, _ = pairs
    for i in range(x.size):
        grad_p[i] = 0.0
        renorm[i] = 0.0
    for i in range(x.size):
        for k in range(pair_start[i], pair_start[i + 1]):
            j = pair_j[k]
            r = x[j] - x[i]
            dwi = r * grad[i] * ei[k]
            dwj = r * grad[j] * ej[k]
            dp = p[j] - p[i]
            grad_p[i] += dp * dwi * vol[j]
            grad_p[j] += dp * dwj * vol[i]
            renorm[i] += r * dwi * vol[j]
            renorm[j] += r * dwj * vol[i]
    for i in range(x.size):
        grad_p[i] = grad_p[i] / renorm[i] if renorm[i] > 0.0 else 0.0


@njit(cache=True, error_model="numpy")
def pair_rates(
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
    renorm,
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
    """Rates D rho/Dt and Du/Dt: eqs. (13), (14), (22) and (23), pair by pair.

    Per particle (from `compute_rates`): grad = 2/(h^3 sqrt(pi)), inv_rho = 1/rho,
    vol = m/rho, cont = rho/Omega, p_omega = p/Omega. Every pair term is added to i and
    subtracted (with the mass of the other particle) from j, so total momentum
    is conserved to round-off. For a pair i < j (x_i < x_j): r = x_j - x_i > 0,
    r_ij = sign(x_i - x_j) = -1 and dW_ij(h)/dx_i = 2 r / h^2 W(r, h).
    The terms of i are summed in registers over its pairs (j > i) and added once: the
    rates of i are complete then, since its pairs with j < i came before.

    The dissipative density term: `mass_flux` the paper's (23) (also the `volume` form,
    which `compute_rates` follows with `relax_to_spacing_density`), or `delta_diffusion`
    the delta-SPH term in pressure form (see below).
    """
    pair_start, pair_j, _, _, ei, ej, _ = pairs
    for i in range(x.size):
        drho[i] = 0.0
        du[i] = 0.0
    if len(delta_diffusion):
        pressure_gradient(x, p, vol, pairs, grad, grad_p, renorm)
    for i in range(x.size):
        drho_i = 0.0
        du_i = 0.0
        for k in range(pair_start[i], pair_start[i + 1]):
            j = pair_j[k]
            r = x[j] - x[i]
            dwi = r * grad[i] * ei[k]  # dW_ij(h_i)/dx_i
            dwj = r * grad[j] * ej[k]  # dW_ij(h_j)/dx_i
            du_ij = u[i] - u[j]
            # (13): continuity with the Omega correction
            drho_i += cont[i] * vol[j] * du_ij * dwi
            drho_j = cont[j] * vol[i] * du_ij * dwj
            # (14): momentum, symmetric in the two smoothing lengths
            f = (p_omega[i] * dwi + p_omega[j] * dwj) * inv_rho[i] * inv_rho[j]
            du_i -= mass[j] * f
            du_j = mass[i] * f
            if len(viscosity) or len(mass_flux):
                # r_ij * mean dW/dx_i, eq. (21): negative for every pair
                rdw = -0.5 * (dwi + dwj)
                w = -du_ij  # w_ij = (u_i - u_j) r_ij
                vsig = 0.5 * (sound[i] + sound[j] - beta * min(0.0, w))
                if len(viscosity):
                    # (22): only approaching pairs (w_ij < 0), Monaghan (1997)
                    if w < 0.0:
                        q = alpha_u * vsig * 2.0 / (rho[i] + rho[j]) * du_ij * rdw
                        du_i += mass[j] * q
                        du_j -= mass[i] * q
                if len(mass_flux):
                    # (23), final form: a flux driven by the pressure difference
                    g = alpha_rho * (p[i] - p[j]) / vsig * rdw
                    drho_i += vol[j] * g
                    drho_j -= vol[i] * g
            if len(delta_diffusion):
                # delta-SPH (Molteni & Colagrossi 2009, Antuono et al. 2010) diffusing p,
                # not rho: delta h c sum_j psi_ij dW_ij/dx_i V_j with
                # psi_ij = 2 [(p_j - p_i) - (grad p_i + grad p_j)/2 (x_j - x_i)] / (x_j - x_i),
                # turned into a density rate by drho = Ca dp. Zero where p is linear in x,
                # so a density jump at equal pressure stays put.
                jump = p[j] - p[i] - 0.5 * (grad_p[i] + grad_p[j]) * r
                b = (
                    alpha_rho
                    * (h[i] + h[j])
                    * 0.25
                    * (sound[i] + sound[j])
                    * (grad[i] * ei[k] + grad[j] * ej[k])
                    * jump
                )
                drho_i += vol[j] * b / inv_ca[i]
                drho_j -= vol[i] * b / inv_ca[j]
            drho[j] += drho_j
            du[j] += du_j
        drho[i] += drho_i
        du[i] += du_i


@njit(cache=True, error_model="numpy")
def compute_rates(
    x,
    u,
    rho,
    h,
    mass,
    rho0,
    inv_ca,
    sound,
    eta,
    kappa,
    alpha_u,
    beta,
    alpha_rho,
    pairs,
    work,
    drho,
    du,
    variable_h,
    viscosity,
    mass_flux,
    spacing_relaxation,
    delta_diffusion,
    omega_volume,
):
    """h (eq. 11), p (eq. 15), Omega (eq. 12) and the rates, for one state.

    `pairs` = the buffers of `new_pair_buffers`; `work` = the arrays of `new_work_arrays`
    (length N), filled here: p, Omega, 1/h, 2/(h^3 sqrt(pi)), 1/rho, m/rho, rho/Omega,
    p/Omega; grad p and its renormalisation (delta_diffusion only); the distance to the
    nearest material interface (spacing_relaxation only).
    With variable_h off, h is left as given and Omega = 1. With `omega_volume` Omega sums
    volumes, Omega_i = 1 + sum_j (m_j/rho_j) W_ij(h_i) (2 q^2 - 1), instead of masses over
    rho_i (eq. 12): the same in one material at uniform density, but not dominated by the
    heavy side next to a large density jump (numerics.omega = volume).
    Returns the number of pairs, or -1 when the pair buffers are too small.
    """
    p, omega, inv_h, grad, inv_rho, vol, cont, p_omega, grad_p, renorm, distance = work
    n = x.size
    for i in range(n):
        if len(variable_h):
            h[i] = eta * mass[i] / rho[i]
        p[i] = (rho[i] - rho0[i]) * inv_ca[i]
        inv_h[i] = 1.0 / h[i]
        grad[i] = 2.0 * INV_SQRT_PI * inv_h[i] ** 3
        inv_rho[i] = 1.0 / rho[i]
        vol[i] = mass[i] * inv_rho[i]
    weights = vol if len(omega_volume) else mass
    npairs = build_pairs(x, h, inv_h, kappa, weights, pairs, omega, variable_h)
    if npairs < 0:
        return npairs
    for i in range(n):
        if len(variable_h):
            omega[i] = 1.0 + (omega[i] if len(omega_volume) else omega[i] * inv_rho[i])
        else:
            omega[i] = 1.0
        cont[i] = rho[i] / omega[i]
        p_omega[i] = p[i] / omega[i]
    pair_rates(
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
        renorm,
        alpha_u,
        beta,
        alpha_rho,
        pairs,
        drho,
        du,
        viscosity,
        mass_flux,
        delta_diffusion,
    )
    if len(spacing_relaxation):
        relax_to_spacing_density(x, rho, h, mass, rho0, inv_ca, sound, alpha_rho, distance, drho)
    return npairs


@njit(cache=True, error_model="numpy")
def relax_to_spacing_density(x, rho, h, mass, rho0, inv_ca, sound, alpha_rho, distance, drho):
    """The `volume` form: D rho_i/Dt += f_i alpha_rho (c_i/h_i) (m_i/V_i - rho_i).

    In 1D a particle's volume is known from its neighbours: V_i = (x_{i+1} - x_{i-1})/2
    (one-sided at a free end). The mass flux (23) changes rho without moving particles;
    this term pulls the evolved density back, within a few h/c, to the density the
    particle spacing implies (a continuous form of the density re-initialisation of
    Colagrossi & Landrini 2003), so plateaus are not biased. Next to a material
    interface the SPH spacing is not uniform even in equilibrium, so there (23) acts
    alone: f_i ramps from 0 at 2 h_i from the nearest interface to 1 at 4 h_i.
    """
    n = x.size
    if n < 2:
        return
    # distance to the nearest material interface (midway between unlike neighbours)
    last = -np.inf
    for i in range(n):
        if i > 0 and (rho0[i - 1] != rho0[i] or inv_ca[i - 1] != inv_ca[i]):
            last = 0.5 * (x[i - 1] + x[i])
        distance[i] = x[i] - last
    last = np.inf
    for i in range(n - 1, -1, -1):
        if i < n - 1 and (rho0[i + 1] != rho0[i] or inv_ca[i + 1] != inv_ca[i]):
            last = 0.5 * (x[i + 1] + x[i])
        distance[i] = min(distance[i], last - x[i])
    for i in range(n):
        weight = min(1.0, max(0.0, 0.5 * distance[i] / h[i] - 1.0))
        if weight == 0.0:
            continue
        if i == 0:
            volume = x[1] - x[0]
        elif i == n - 1:
            volume = x[i] - x[i - 1]
        else:
            volume = 0.5 * (x[i + 1] - x[i - 1])
        drho[i] += weight * alpha_rho * sound[i] / h[i] * (mass[i] / volume - rho[i])


@njit(cache=True, error_model="numpy")
def check_particle(x, rho, u, h, i):
    """The first stability criterion particle i violates (STATUS_OK when none)."""
    if not (
        math.isfinite(x[i])
        and math.isfinite(rho[i])
        and math.isfinite(u[i])
        and math.isfinite(h[i])
    ):
        return STATUS_NONFINITE
    if rho[i] <= 0.0:
        return STATUS_RHO
    if h[i] <= 0.0:
        return STATUS_H
    if i > 0 and x[i] <= x[i - 1]:
        return STATUS_ORDER
    return STATUS_OK


@njit(cache=True, error_model="numpy")
def state_is_valid(x, rho, u, h):
    """True when no particle violates a stability criterion (branch-free, fast)."""
    ok = True
    for i in range(x.size):
        # v - v == 0 is False for inf and nan
        ok &= (x[i] - x[i] == 0.0) & (u[i] - u[i] == 0.0) & (rho[i] > 0.0) & (h[i] > 0.0)
        ok &= (rho[i] < math.inf) & (h[i] < math.inf)
    for i in range(1, x.size):
        ok &= x[i] > x[i - 1]
    return ok


@njit(cache=True, error_model="numpy")
def advance(
    x,
    rho_half,
    u_half,
    drho_prev,
    du_prev,
    dt_prev,
    dt,
    nsteps,
    mass,
    rho0,
    inv_ca,
    sound,
    eta,
    kappa,
    alpha_u,
    beta,
    alpha_rho,
    pairs,
    work,
    rho,
    u,
    h,
    drho,
    du,
    variable_h,
    viscosity,
    mass_flux,
    spacing_relaxation,
    delta_diffusion,
    omega_volume,
):
    """`nsteps` leapfrog steps of eqs. (19c-f), in place.

    State on entry: x^k, (rho, u)^(k-1/2) and the rates of step k-1 taken with
    step dt_prev (dt_prev = 0 on the very first step makes this eq. 19a-b).
    Per step: predict (rho, u)^k (19c), h^k (19d), rates^k, then
    (rho, u)^(k+1/2) (19e) and x^(k+1) (19f). The step length may change
    between calls; the kick then spans (dt_prev + dt)/2.
    The predicted state is checked before it is used.
    Returns (steps done, status, particle); status -1 asks for larger pair buffers.
    """
    n = x.size
    for step in range(nsteps):
        half = 0.5 * dt_prev
        for i in range(n):
            rho[i] = rho_half[i] + half * drho_prev[i]
            u[i] = u_half[i] + half * du_prev[i]
            if len(variable_h):
                h[i] = eta * mass[i] / rho[i]
        if not state_is_valid(x, rho, u, h):
            for i in range(n):
                status = check_particle(x, rho, u, h, i)
                if status != STATUS_OK:
                    return step, status, i
        npairs = compute_rates(
            x,
            u,
            rho,
            h,
            mass,
            rho0,
            inv_ca,
            sound,
            eta,
            kappa,
            alpha_u,
            beta,
            alpha_rho,
            pairs,
            work,
            drho,
            du,
            variable_h,
            viscosity,
            mass_flux,
            spacing_relaxation,
            delta_diffusion,
            omega_volume,
        )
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
