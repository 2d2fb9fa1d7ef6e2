"""The Numba code of the exact solutions, in one module (Numba's cache does not follow
changes in functions of other modules; the one callee elsewhere, the barotropic law of
`thermo.eos`, is in the digest that names the cache directory).

Status codes, the two-material star state (Newton on g(p) = f_L + f_R + u_R - u_L), the
Lagrangian Godunov scheme and the plateau detection of its profiles.
"""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
from numba import njit
from numba.core import config as numba_config

from sphshock import numba_cache
from sphshock.thermo import eos
from sphshock.thermo.eos import barotropic_pressure, barotropic_pressure_ca

numba_cache.install()  # cache saves safe across processes
# The kernels call the barotropic law of thermo/eos.py, whose source Numba's cache does not
# check: they are cached under a digest of both modules (CACHE_DIR restored at the end).
_user_cache_dir = numba_config.CACHE_DIR
numba_config.CACHE_DIR = numba_cache.digest_cache_dir(
    "exact", (__file__, eos.__file__), Path(__file__).parent / "__pycache__"
)

EPS = 2.220446049250313e-16

# Status codes of the Numba kernels.
STATUS_OK, STATUS_CAVITATION, STATUS_NO_CONVERGENCE, STATUS_BAD_STATE = 0, 1, 2, 3


@njit(cache=True, nogil=True)
def wave_curve(p, Ca, c, rho_s, p_s):
    """Toro's f_K(p) and its derivative for one side of a Riemann problem.

    u* = u_L - f_L(p*) and u* = u_R + f_R(p*). For this EoS, with
    rho = rho_s + Ca (p - p_s) and c = Ca**-1/2:
    shock (p > p_s):        f = c (rho - rho_s)/sqrt(rho rho_s),
                            f' = Ca c (rho + rho_s)/(2 sqrt(rho_s) rho**1.5);
    rarefaction (p <= p_s): f = c ln(rho/rho_s),  f' = Ca c / rho.
    """
    dp = p - p_s
    rho = rho_s + Ca * dp
    if dp > 0.0:
        sq = math.sqrt(rho * rho_s)
        f = c * Ca * dp / sq
        df = Ca * c * (rho + rho_s) / (2.0 * sq * rho)
    else:
        f = c * math.log1p(Ca * dp / rho_s)
        df = Ca * c / rho
    return f, df


@njit(cache=True, nogil=True)
def _star_core(rho0L, CaL, cL, rhoL, pL, uL, rho0R, CaR, cR, rhoR, pR, uR, floor):
    """`star_state` with the pressures and sound speeds of both sides given."""
    du = uR - uL
    ZL = rhoL * cL
    ZR = rhoR * cR
    Zs = ZL + ZR
    # Weak jumps: f_K(p) = (p - p_K)/Z_K (1 + O(Ca_K (p - p_K)/rho_K)), so the acoustic
    # solution errs by about Ca/rho (dp)^2 <= 1e-8 dp <= 1e-16 rho/Ca: exact to round-off.
    jump = abs(pL - pR) + ZL * ZR / Zs * abs(du)
    if jump * max(CaL / rhoL, CaR / rhoR) <= 1e-8:
        inv = 1.0 / Zs
        return (
            (ZR * pL + ZL * pR - ZL * ZR * du) * inv,
            (ZL * uL + ZR * uR + pL - pR) * inv,
            STATUS_OK,
            0,
        )
    Zh = ZL * ZR / Zs
    a = max(pL + (floor * rho0L - rhoL) / CaL, pR + (floor * rho0R - rhoR) / CaR)
    a_is_floor = True
    b = np.inf
    # the attainable accuracy of p*: round-off of the pressures and velocities involved
    scale = (
        abs(pL)
        + abs(pR)
        + Zh * (abs(uL) + abs(uR))
        + EPS * (max(rhoL, rho0L) / CaL + max(rhoR, rho0R) / CaR)
    )
    p = (ZR * pL + ZL * pR - ZL * ZR * du) / (ZL + ZR)  # acoustic guess
    if not p > a:
        p = a + 0.5 * (max(pL, pR) - a)
    for it in range(1, 101):
        fL, dfL = wave_curve(p, CaL, cL, rhoL, pL)
        fR, dfR = wave_curve(p, CaR, cR, rhoR, pR)
        g = fL + fR + du
        if g < 0.0:
            a = p
            a_is_floor = False
        else:
            b = p
        pn = p - g / (dfL + dfR)
        if abs(pn - p) <= 4.0 * EPS * (abs(pn) + scale):
            # u* at pn from the linearisation of both sides about p (exact to round-off)
            us = 0.5 * (uL - fL + uR + fR) + 0.5 * (dfR - dfL) * (pn - p)
            return pn, us, STATUS_OK, it
        if not (pn > a and pn < b):
            if a_is_floor:
                gaL, _ = wave_curve(a, CaL, cL, rhoL, pL)
                gaR, _ = wave_curve(a, CaR, cR, rhoR, pR)
                if gaL + gaR + du >= 0.0:
                    return a, np.nan, STATUS_CAVITATION, it
                a_is_floor = False
            if b < np.inf:
                pn = 0.5 * (a + b)
            else:  # (round-off only: g < 0 but no step up)
                pn = p + max(p - a, scale)
        p = pn
    return p, np.nan, STATUS_NO_CONVERGENCE, 100


@njit(cache=True, nogil=True)
def star_state(rho0L, CaL, rhoL, uL, rho0R, CaR, rhoR, uR, floor):
    """Star pressure and velocity of the two-material Riemann problem (bracketed Newton).

    Solves g(p) = f_L(p) + f_R(p) + u_R - u_L = 0 on the domain where both star densities
    stay above floor*rho0, from the acoustic guess. g is increasing and concave, so Newton
    converges from below without overshoot; from above one step lands below the root, and
    a step out of the bracket [a, b] is replaced by bisection. Returns
    (p*, u*, status, iterations); status 1 = cavitation (the root lies below the floor),
    2 = no convergence.
    """
    return _star_core(
        rho0L,
        CaL,
        1.0 / math.sqrt(CaL),
        rhoL,
        barotropic_pressure_ca(rhoL, rho0L, CaL),
        uL,
        rho0R,
        CaR,
        1.0 / math.sqrt(CaR),
        rhoR,
        barotropic_pressure_ca(rhoR, rho0R, CaR),
        uR,
        floor,
    )


@njit(cache=True, nogil=True)
def _mass_flux(p_star, Ca, c, rho_s, p_s):
    """Lagrangian speed (mass flux) of the wave on one side: c sqrt(rho_s rho*) for a
    shock, rho_s c for the head of a rarefaction."""
    if p_star > p_s:
        return c * math.sqrt(rho_s * (rho_s + Ca * (p_star - p_s)))
    return rho_s * c


@njit(cache=True, nogil=True)
def godunov_run(mass, rho0, Ca, rho, u, xa, xb, is_open, can_open, out_times, cfl, floor, dt_init):
    """First-order Lagrangian Godunov scheme for the layered 1D problem.

    Cells are mass elements (mass m_i, one material each). Face k lies between cells k-1
    and k; xa[k] is the right edge of cell k-1, xb[k] the left edge of cell k (equal on a
    closed face, apart on a free surface or an open gap; faces 0 and N are free ends).
    Each step solves the exact two-material Riemann problem at every closed face for the
    face pressure p* and velocity u*, and the vacuum problem (p* = 0) at free faces, then
        u_i   -= dt/m_i (p*_{i+1} - p*_i),
        tau_i += dt/m_i (u*_a[i+1] - u*_b[i]),   tau = 1/rho,
        x_face += dt u*_face.
    The CFL condition is max_i W_i dt / m_i <= cfl, W_i the largest Lagrangian wave speed
    (mass flux) entering cell i. dt stays at dt_init (or the first step's limit) and is cut,
    with a margin, only when the condition requires it: each change of dt reshapes the
    discrete shocks and sends small spurious waves into the plateaus. A gap closes exactly
    when its two faces meet. A closed face with `can_open` (an unbonded contact: scenes with
    numerics.contact = push, and a closed gap, under numerics.tension = total_lagrangian)
    opens when its Riemann problem would put it in tension (p* < 0, or no solution), and is
    then two free surfaces until they meet again. Returns the states at out_times
    and (status, step, cell or face, time) of a failure.
    """
    n = mass.size
    n_out = out_times.size
    tau = 1.0 / rho
    u = u.copy()
    xa = xa.copy()
    xb = xb.copy()
    is_open = is_open.copy()
    c = 1.0 / np.sqrt(Ca)
    inv_ca = 1.0 / Ca
    inv_m = 1.0 / mass
    r = np.empty(n)
    pc = np.empty(n)
    pf = np.zeros(n + 1)
    ua = np.zeros(n + 1)
    ub = np.zeros(n + 1)
    wl = np.zeros(n + 1)  # mass flux of the wave entering cell k-1 from face k
    wr = np.zeros(n + 1)  # mass flux of the wave entering cell k from face k
    out_rho = np.empty((n_out, n))
    out_u = np.empty((n_out, n))
    out_p = np.empty((n_out, n))
    out_xl = np.empty((n_out, n))
    out_xr = np.empty((n_out, n))
    out_open = np.zeros((n_out, n + 1), dtype=np.bool_)
    dt_run = dt_init
    any_gap = False
    for k in range(1, n):
        any_gap = any_gap or is_open[k]
    t = 0.0
    k_out = 0
    steps = 0
    while k_out < n_out:
        if t >= out_times[k_out]:
            for i in range(n):
                rr = 1.0 / tau[i]
                out_rho[k_out, i] = rr
                out_u[k_out, i] = u[i]
                out_p[k_out, i] = barotropic_pressure(rr, rho0[i], inv_ca[i])
                out_xl[k_out, i] = xb[i]
                out_xr[k_out, i] = xa[i + 1]
            for k in range(n + 1):
                out_open[k_out, k] = is_open[k]
            k_out += 1
            continue
        # pass 1: face states, and the wave rate of each cell once both its faces are known
        rate = 0.0
        for k in range(n + 1):
            if k < n:
                r[k] = 1.0 / tau[k]
                pc[k] = barotropic_pressure(r[k], rho0[k], inv_ca[k])
            i = k - 1
            if 0 < k < n and can_open[k] and not is_open[k]:
                # an unbonded contact cannot pull: it opens where it would carry tension
                ps, us, status, _ = _star_core(
                    rho0[i],
                    Ca[i],
                    c[i],
                    r[i],
                    pc[i],
                    u[i],
                    rho0[k],
                    Ca[k],
                    c[k],
                    r[k],
                    pc[k],
                    u[k],
                    floor,
                )
                if status != STATUS_OK or ps < 0.0:
                    is_open[k] = True
                    any_gap = True
            if k == 0 or k == n or is_open[k]:
                pf[k] = 0.0
                if k > 0:  # material on the left
                    f, _ = wave_curve(0.0, Ca[i], c[i], r[i], pc[i])
                    ua[k] = u[i] - f
                    wl[k] = _mass_flux(0.0, Ca[i], c[i], r[i], pc[i])
                if k < n:  # material on the right
                    f, _ = wave_curve(0.0, Ca[k], c[k], r[k], pc[k])
                    ub[k] = u[k] + f
                    wr[k] = _mass_flux(0.0, Ca[k], c[k], r[k], pc[k])
            elif pc[i] == pc[k] and u[i] == u[k]:
                pf[k] = pc[i]
                ua[k] = u[i]
                ub[k] = u[i]
                wl[k] = r[i] * c[i]
                wr[k] = r[k] * c[k]
            else:
                ps, us, status, _ = _star_core(
                    rho0[i],
                    Ca[i],
                    c[i],
                    r[i],
                    pc[i],
                    u[i],
                    rho0[k],
                    Ca[k],
                    c[k],
                    r[k],
                    pc[k],
                    u[k],
                    floor,
                )
                if status != STATUS_OK:
                    return (out_rho, out_u, out_p, out_xl, out_xr, out_open, status, steps, k, t)
                pf[k] = ps
                ua[k] = us
                ub[k] = us
                wl[k] = _mass_flux(ps, Ca[i], c[i], r[i], pc[i])
                wr[k] = _mass_flux(ps, Ca[k], c[k], r[k], pc[k])
            if k > 0:
                rate = max(rate, max(wr[i], wl[k]) * inv_m[i])
        if not dt_run > 0.0 or rate * dt_run > cfl:
            dt_run = 0.8 * cfl / rate
        dt = dt_run
        if any_gap:
            for k in range(1, n):
                if is_open[k] and ua[k] > ub[k]:
                    dt = min(dt, (xb[k] - xa[k]) / (ua[k] - ub[k]))
        last = False
        if dt >= out_times[k_out] - t:
            dt = out_times[k_out] - t
            last = True
        # pass 2: cells and faces
        for i in range(n):
            u[i] -= dt * inv_m[i] * (pf[i + 1] - pf[i])
            tau[i] += dt * inv_m[i] * (ua[i + 1] - ub[i])
            xa[i] += dt * ua[i]
            xb[i] += dt * ub[i]
            if not (tau[i] > 0.0 and tau[i] < np.inf and abs(u[i]) < np.inf):
                return (
                    out_rho,
                    out_u,
                    out_p,
                    out_xl,
                    out_xr,
                    out_open,
                    STATUS_BAD_STATE,
                    steps,
                    i,
                    t,
                )
        xa[n] += dt * ua[n]
        xb[n] += dt * ub[n]
        if any_gap:
            for k in range(1, n):
                if is_open[k] and xa[k] >= xb[k] - 1e-13 * (1.0 + abs(xb[k])):
                    xm = 0.5 * (xa[k] + xb[k])
                    xa[k] = xm
                    xb[k] = xm
                    is_open[k] = False
        t = out_times[k_out] if last else t + dt
        steps += 1
    return out_rho, out_u, out_p, out_xl, out_xr, out_open, STATUS_OK, steps, -1, t


@njit(cache=True, nogil=True)
def plateau_runs(rho, u, p, tol_rho, tol_u, tol_p, min_cells):
    """Runs [start, end) of cells whose rho, u, p each vary by less than the tolerances
    (rho relative, u and p absolute), at least min_cells long. Greedy from the left."""
    n = rho.size
    starts = np.empty(n, dtype=np.int64)
    ends = np.empty(n, dtype=np.int64)
    m = 0
    j0 = 0
    while j0 < n:
        rmin = rmax = rho[j0]
        umin = umax = u[j0]
        pmin = pmax = p[j0]
        j = j0 + 1
        while j < n:
            rmin2 = min(rmin, rho[j])
            rmax2 = max(rmax, rho[j])
            umin2 = min(umin, u[j])
            umax2 = max(umax, u[j])
            pmin2 = min(pmin, p[j])
            pmax2 = max(pmax, p[j])
            if rmax2 - rmin2 > tol_rho * rmin2 or umax2 - umin2 > tol_u or pmax2 - pmin2 > tol_p:
                break
            rmin, rmax, umin, umax, pmin, pmax = rmin2, rmax2, umin2, umax2, pmin2, pmax2
            j += 1
        if j - j0 >= min_cells:
            starts[m] = j0
            ends[m] = j
            m += 1
            j0 = j
        else:
            j0 += 1
    return starts[:m], ends[:m]


numba_config.CACHE_DIR = _user_cache_dir
