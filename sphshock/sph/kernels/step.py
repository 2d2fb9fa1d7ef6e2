"""The one leapfrog time loop and the hooks it calls, with the stability guard.

`advance` is written once for every scheme: per step it calls `predict` (19c-d), checks the
predicted state, calls `rates` (the scheme's pair rates), `step_length` (20) cut to the
output time, `kick` (19e) and drifts (19f). The scheme is compiled in by the switches
(`state.Switches`, passed as types): `riemann` picks the pair Riemann rates over the
paper's, `energy` adds the internal-energy equation and its compatible update,
`total_lagrangian` the fixed-pair bodies and their contacts. Each `if len(switch)` is a
compile-time constant that LLVM removes, so a disabled term or scheme costs nothing.
A hook that picks between schemes takes the switch it picks by as an argument of its own
(`energy`, `riemann`, `total_lagrangian`): Numba prunes a branch on len() of an argument
before typing it, so the code of a scheme that is not compiled in is never typed or
compiled. A new scheme is a module of hooks (its pair rates, its particle state) called
from `particle_states` and `rates` under a switch of its own.
"""

import math

from numba import njit

from sphshock.thermo.eos import P_MIN, barotropic_pressure, eos_state

from .lagrangian import deformation, solve_contacts, tl_rates
from .pairs import INV_SQRT_PI, build_pairs
from .paper import pair_rates
from .riemann import compatible_energy_rates, riemann_pair_rates
from .spacing import relax_to_spacing

# Stability status codes returned by `advance` (0 = fine; -1 asks for larger pair buffers).
STATUS_OK = 0
STATUS_NONFINITE = 1
STATUS_RHO = 2
STATUS_H = 3
STATUS_ORDER = 4
STATUS_PAIRS_FULL = -1
STATUS_NAMES = {
    STATUS_NONFINITE: "non-finite value",
    STATUS_RHO: "density rho <= 0",
    STATUS_H: "smoothing length h <= 0",
    STATUS_ORDER: "particle order in x lost (x[i+1] <= x[i])",
}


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


@njit(cache=True, nogil=True, error_model="numpy", inline="always")
def first_failure(x, stage, energy):
    """(status, particle) of the first criterion the predicted state breaks, (STATUS_OK, -1)
    when none; with the energy equation a non-finite e is one too."""
    rho, u, h = stage.rho, stage.u, stage.h
    if not state_is_valid(x, rho, u, h):
        for i in range(x.size):
            status = check_particle(x, rho, u, h, i)
            if status != STATUS_OK:
                return status, i
    if len(energy):
        for i in range(x.size):
            if not math.isfinite(stage.e[i]):
                return STATUS_NONFINITE, i
    return STATUS_OK, -1


@njit(cache=True, nogil=True, error_model="numpy")
def step_length(u, h, sound, du, pair_start, pair_j, contact_left, contact_right, cfl, approach):
    """The time step of eq. (20) on the current state: cfl times the smallest of
    h_i/(c_i + v_i), v_i the fastest approach of particle i to a neighbour (the u_impact
    of eq. 20, now local and current), and the force criterion sqrt(h_i/|du_i/dt|)
    (Monaghan 1992). The neighbours are the pairs and the two particles facing each other
    across every contact of total-Lagrangian bodies (whose approach has no pair)."""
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
    for c in range(contact_left.size):
        a, b = contact_left[c], contact_right[c]
        speed = u[a] - u[b]
        if speed > approach[a]:
            approach[a] = speed
        if speed > approach[b]:
            approach[b] = speed
    smallest = math.inf
    for i in range(n):
        smallest = min(smallest, h[i] / (sound[i] + approach[i]))
        if du[i] != 0.0:
            smallest = min(smallest, math.sqrt(h[i] / abs(du[i])))
    return cfl * smallest


@njit(cache=True, nogil=True, error_model="numpy", inline="always")
def cut_to_output(dt, t, t_out):
    """The step cut so that t_out is hit exactly: a step that would leave less than itself
    is halved first."""
    remaining = t_out - t
    if dt >= remaining:
        return remaining
    if 2.0 * dt > remaining:
        return 0.5 * remaining
    return dt


@njit(cache=True, nogil=True, error_model="numpy")
def predict(lf, stage, fixed, work, bodies, par, half, variable_h, energy, total_lagrangian):
    """The state k from the half step and the last rates (19c), and h^k (19d): eq. (11), or
    with total-Lagrangian bodies rho = rho0/F and h = eta V0 F."""
    x, rho, u, h = lf.x, stage.rho, stage.u, stage.h
    n = x.size
    if len(total_lagrangian):
        F = work.F
        deformation(x, bodies, F)
        for i in range(n):
            rho[i] = fixed.rho0[i] / F[i]
            u[i] = lf.u_half[i] + half * lf.du_prev[i]
            h[i] = par.eta * bodies.vol0[i] * F[i]
        return
    for i in range(n):
        rho[i] = lf.rho_half[i] + half * lf.drho_prev[i]
        u[i] = lf.u_half[i] + half * lf.du_prev[i]
        if len(energy):
            stage.e[i] = lf.e_half[i] + half * lf.de_prev[i]
        if len(variable_h):
            h[i] = par.eta * fixed.mass[i] / rho[i]


@njit(cache=True, nogil=True, error_model="numpy")
def particle_states(stage, fixed, work, par, variable_h, energy):
    """Per particle: h (eq. 11), p (eq. 15, or the EoS p(rho, e) with its c and Z = rho c and
    whether p sits at p_min), and the factors of the pair loops."""
    rho, h, mass = stage.rho, stage.h, fixed.mass
    p, inv_h, grad, inv_rho, vol = work.p, work.inv_h, work.grad, work.inv_rho, work.vol
    for i in range(rho.size):
        if len(variable_h):
            h[i] = par.eta * mass[i] / rho[i]
        if len(energy):
            p[i], stage.sound[i] = eos_state(
                fixed.eos_kind[i], fixed.eos_params[i], rho[i], stage.e[i]
            )
            work.spalled[i] = 1.0 if p[i] <= fixed.eos_params[i, P_MIN] else 0.0
            stage.impedance[i] = rho[i] * stage.sound[i]
        else:
            p[i] = barotropic_pressure(rho[i], fixed.rho0[i], fixed.inv_ca[i])
        inv_h[i] = 1.0 / h[i]
        grad[i] = 2.0 * INV_SQRT_PI * inv_h[i] ** 3
        inv_rho[i] = 1.0 / rho[i]
        vol[i] = mass[i] * inv_rho[i]


@njit(cache=True, nogil=True, error_model="numpy")
def rates(x, stage, fixed, work, pairs, bodies, par, sw, riemann, total_lagrangian):
    """The rates of the state k: D rho/Dt, Du/Dt (and De/Dt's work shares) into `stage`.

    SPH: the particle states, the pairs and Omega (eq. 12; with `omega_volume` it sums
    volumes, Omega_i = 1 + sum_j (m_j/rho_j) W_ij(h_i) (2 q^2 - 1), instead of masses over
    rho_i: the same in one material at uniform density, but not dominated by the heavy side
    next to a large density jump, numerics.omega = volume), then the scheme's pair rates
    and the spacing relaxation. With variable_h off, h is left as given and Omega = 1.
    Total-Lagrangian: `lagrangian.tl_rates` over the fixed pairs.
    Returns the number of pairs, or STATUS_PAIRS_FULL when the pair buffers are too small.
    """
    if len(total_lagrangian):
        tl_rates(stage, fixed, work, bodies, par, sw)
        return bodies.pair_j.size
    particle_states(stage, fixed, work, par, sw.variable_h, sw.energy)
    omega, inv_rho = work.omega, work.inv_rho
    weights = work.vol if len(sw.omega_volume) else fixed.mass
    npairs = build_pairs(x, stage.h, work.inv_h, par.kappa, weights, pairs, omega, sw.variable_h)
    if npairs < 0:
        return STATUS_PAIRS_FULL
    for i in range(x.size):
        if len(sw.variable_h):
            omega[i] = 1.0 + (omega[i] if len(sw.omega_volume) else omega[i] * inv_rho[i])
        else:
            omega[i] = 1.0
        work.cont[i] = stage.rho[i] / omega[i]
        work.p_omega[i] = work.p[i] / omega[i]
    if len(riemann):
        riemann_pair_rates(x, stage, fixed, work, pairs, par, sw)
    else:
        pair_rates(x, stage, fixed, work, pairs, par, sw)
    if len(sw.spacing_relaxation):
        relax_to_spacing(x, stage, fixed, work, par)
    return npairs


@njit(cache=True, nogil=True, error_model="numpy")
def kick(lf, stage, fixed, work, pairs, bodies, dt, kick_dt, energy, total_lagrangian):
    """(rho, u, e)^(k+1/2) (19e) over kick_dt = (dt_prev + dt)/2, then x^(k+1) (19f). Before
    it: the energy's compatible rates, and the contacts' pressures so that the drift
    closes every closed contact."""
    if len(energy):
        compatible_energy_rates(lf, stage, work, pairs, kick_dt)
    if len(total_lagrangian):
        solve_contacts(lf.x, lf.u_half, stage.du, fixed.mass, dt, kick_dt, bodies)
    for i in range(lf.x.size):
        if not len(total_lagrangian):  # rho = rho0/F: no density equation
            lf.rho_half[i] += kick_dt * stage.drho[i]
            lf.drho_prev[i] = stage.drho[i]
        lf.u_half[i] += kick_dt * stage.du[i]
        lf.du_prev[i] = stage.du[i]
        if len(energy):
            lf.e_half[i] += kick_dt * stage.de[i]
            lf.de_prev[i] = stage.de[i]
        lf.x[i] += dt * lf.u_half[i]


@njit(cache=True, nogil=True, error_model="numpy")
def advance(lf, stage, fixed, work, pairs, bodies, par, sw, seg):
    """Up to `seg.nsteps` leapfrog steps of eqs. (19c-f) from time seg.t, in place.

    State on entry: x^k, (rho, u, e)^(k-1/2) and the rates of step k-1 taken with step
    seg.dt_prev (0 on the very first step makes this eq. 19a-b). Per step: predict the
    state k, check it, its rates, then the kick and the drift. The step length may change
    between steps; the kick then spans (dt_prev + dt)/2. With seg.cfl = 0 every step is
    seg.dt (numerics.dt); with cfl > 0 each step is `step_length` of state k, cut so that
    seg.t_out is hit exactly, and the loop stops at t_out. seg.dt_log[s] receives the length
    of step s of this call. Total-Lagrangian bodies: on return rho_half holds rho0/F of the
    current x and drho_prev is 0, so that the solver's synchronised state reads rho0/F.
    Returns (steps done, status, particle, t, dt_prev).
    """
    t, t_out, dt_prev, dt, cfl = seg.t, seg.t_out, seg.dt_prev, seg.dt, seg.cfl
    done, status, bad = seg.nsteps, STATUS_OK, -1
    energy, tl = sw.energy, sw.total_lagrangian
    neighbour_start, neighbour_j = neighbours(pairs, bodies, tl)
    for step in range(seg.nsteps):
        if cfl > 0.0 and t >= t_out:
            done = step
            break
        predict(lf, stage, fixed, work, bodies, par, 0.5 * dt_prev, sw.variable_h, energy, tl)
        status, bad = first_failure(lf.x, stage, energy)
        if status != STATUS_OK:
            done = step
            break
        if rates(lf.x, stage, fixed, work, pairs, bodies, par, sw, sw.riemann, tl) < 0:
            done, status = step, STATUS_PAIRS_FULL
            break
        if cfl > 0.0:
            dt = step_length(
                stage.u, stage.h, stage.sound, stage.du, neighbour_start, neighbour_j,
                bodies.left, bodies.right, cfl, work.approach,
            )  # fmt: skip
            dt = cut_to_output(dt, t, t_out)
        kick(lf, stage, fixed, work, pairs, bodies, dt, 0.5 * (dt_prev + dt), energy, tl)
        dt_prev = dt
        seg.dt_log[step] = dt
        t = t_out if cfl > 0.0 and dt == t_out - t else t + dt
    finish(lf, fixed, work, bodies, tl)
    return done, status, bad, t, dt_prev


@njit(cache=True, nogil=True, error_model="numpy", inline="always")
def neighbours(pairs, bodies, total_lagrangian):
    """The pairs the step length looks at: the pair list, or the bodies' fixed pairs."""
    if len(total_lagrangian):
        return bodies.pair_start, bodies.pair_j
    return pairs.start, pairs.j


@njit(cache=True, nogil=True, error_model="numpy")
def finish(lf, fixed, work, bodies, total_lagrangian):
    """After the steps of a call: total-Lagrangian bodies leave rho_half = rho0/F of the
    current x and drho_prev = 0, so that the solver's synchronised state reads rho0/F."""
    if len(total_lagrangian):
        deformation(lf.x, bodies, work.F)
        for i in range(lf.x.size):
            lf.rho_half[i] = fixed.rho0[i] / work.F[i]
            lf.drho_prev[i] = 0.0
