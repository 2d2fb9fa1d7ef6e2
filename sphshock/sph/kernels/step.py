"""One state's rates and the leapfrog time loop, with the stability guard.

Effect switches are passed as *types*, not values: ``ON = (1,)`` and
``OFF = ()`` are tuples of different types, so Numba compiles (and caches) one
specialisation per combination of effects, and each ``if len(flag)`` below is a
compile-time constant that LLVM removes. A disabled term costs nothing in the
pair loops.
"""

import math

import numpy as np
from numba import njit

from .pairs import INV_SQRT_PI, build_pairs
from .paper import pair_rates, relax_to_spacing_density
from .riemann import riemann_pair_rates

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
    "riemann",
)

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


def new_work_arrays(n: int) -> tuple:
    """The per-particle work arrays of `compute_rates` (11) and `step_length` (1), for n
    particles."""
    return tuple(np.zeros(n) for _ in range(12))


@njit(cache=True, nogil=True, error_model="numpy")
def compute_rates(
    x,
    u,
    rho,
    h,
    mass,
    rho0,
    inv_ca,
    sound,
    impedance,
    layer,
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
    riemann,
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
    With `riemann` the rates are those of `riemann_pair_rates` (numerics.scheme = riemann);
    `impedance` (Z = rho0 c per particle) and `layer` (its layer index) are read only then.
    Returns the number of pairs, or -1 when the pair buffers are too small.
    """
    p, omega, inv_h, grad, inv_rho, vol, cont, p_omega, grad_p, renorm, distance, _ = work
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
    if len(riemann):
        riemann_pair_rates(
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
        )
        return npairs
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


@njit(cache=True, nogil=True, error_model="numpy")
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


@njit(cache=True, nogil=True, error_model="numpy")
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


@njit(cache=True, nogil=True, error_model="numpy")
def step_length(u, h, sound, du, pairs, cfl, approach):
    """The time step of eq. (20) on the current state: cfl times the smallest of
    h_i/(c_i + v_i), v_i the fastest approach of particle i to a neighbour (the u_impact
    of eq. 20, now local and current), and the force criterion sqrt(h_i/|du_i/dt|)
    (Monaghan 1992)."""
    pair_start, pair_j, _, _, _, _, _ = pairs
    n = u.size
    for i in range(n):
        approach[i] = 0.0
    for i in range(n):
        for k in range(pair_start[i], pair_start[i + 1]):
            j = pair_j[k]
            speed = u[i] - u[j]  # > 0 when i (left) approaches j
            if speed > approach[i]:
                approach[i] = speed
            if speed > approach[j]:
                approach[j] = speed
    smallest = math.inf
    for i in range(n):
        smallest = min(smallest, h[i] / (sound[i] + approach[i]))
        if du[i] != 0.0:
            smallest = min(smallest, math.sqrt(h[i] / abs(du[i])))
    return cfl * smallest


@njit(cache=True, nogil=True, error_model="numpy")
def advance(
    x,
    rho_half,
    u_half,
    drho_prev,
    du_prev,
    dt_prev,
    dt,
    nsteps,
    t,
    t_out,
    cfl,
    dt_log,
    mass,
    rho0,
    inv_ca,
    sound,
    impedance,
    layer,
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
    riemann,
):
    """Up to `nsteps` leapfrog steps of eqs. (19c-f) from time t, in place.

    State on entry: x^k, (rho, u)^(k-1/2) and the rates of step k-1 taken with
    step dt_prev (dt_prev = 0 on the very first step makes this eq. 19a-b).
    Per step: predict (rho, u)^k (19c), h^k (19d), rates^k, then
    (rho, u)^(k+1/2) (19e) and x^(k+1) (19f). The step length may change
    between steps; the kick then spans (dt_prev + dt)/2.
    With cfl = 0 every step is `dt` (numerics.dt). With cfl > 0 each step is
    `step_length` of state k, cut so that t_out is hit exactly (a step that would
    leave less than itself is halved first), and the loop stops at t_out.
    dt_log[s] receives the length of step s of this call.
    The predicted state is checked before it is used.
    Returns (steps done, status, particle, t, dt_prev); status -1 asks for larger
    pair buffers.
    """
    n = x.size
    for step in range(nsteps):
        if cfl > 0.0 and t >= t_out:
            return step, STATUS_OK, -1, t, dt_prev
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
                    return step, status, i, t, dt_prev
        npairs = compute_rates(
            x,
            u,
            rho,
            h,
            mass,
            rho0,
            inv_ca,
            sound,
            impedance,
            layer,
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
            riemann,
        )
        if npairs < 0:
            return step, -1, -1, t, dt_prev
        if cfl > 0.0:
            dt = step_length(u, h, sound, du, pairs, cfl, work[11])
            remaining = t_out - t
            if dt >= remaining:
                dt = remaining
            elif 2.0 * dt > remaining:
                dt = 0.5 * remaining
        kick = 0.5 * (dt_prev + dt)
        for i in range(n):
            rho_half[i] += kick * drho[i]
            u_half[i] += kick * du[i]
            drho_prev[i] = drho[i]
            du_prev[i] = du[i]
            x[i] += dt * u_half[i]
        dt_prev = dt
        dt_log[step] = dt
        t = t_out if cfl > 0.0 and dt == t_out - t else t + dt
    return nsteps, STATUS_OK, -1, t, dt_prev
