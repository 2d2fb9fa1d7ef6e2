"""Exact solutions: the two-material Riemann problem, chained plateaus, a Godunov reference.

Physics (SPEC.md, "Exact solutions"). Each material k has the EoS
``p = (rho - rho0_k)/Ca_k`` with the constant sound speed ``c_k = Ca_k**-1/2``.

* **Shocks** follow from the Rankine-Hugoniot conditions ``[rho (u - S)] = 0`` and
  ``[rho u (u - S) + p] = 0``. With ``p_b - p_a = c^2 (rho_b - rho_a)`` they give the mass
  flux through the shock ``|rho (u - S)| = c sqrt(rho_a rho_b)`` and the velocity jump
  ``|u_b - u_a| = c (rho_b - rho_a)/sqrt(rho_a rho_b)``.
* **Rarefactions** keep the Riemann invariants ``u +- c ln(rho)`` (c constant per material);
  inside a fan ``u -+ c = (x - x0)/t``.
* The star pressure p* solves ``g(p) = f_L(p) + f_R(p) + u_R - u_L = 0`` (Toro's structure),
  with ``f_K(p) = c_K (rho - rho_K)/sqrt(rho rho_K)`` for ``p > p_K`` (shock) and
  ``f_K(p) = c_K ln(rho/rho_K)`` for ``p <= p_K`` (rarefaction), ``rho = rho_K + Ca_K (p - p_K)``.
  g is increasing and concave (f_K is C^2 across p = p_K), so Newton's method from below
  converges monotonically; a bracket makes it safe from above.
* **Tension** is allowed down to ``p = -rho0/Ca`` (rho = 0). Because the invariants are
  logarithmic, rho* > 0 exists for any finite velocity difference, but it falls like
  ``exp(-du/(c_L + c_R))``: a receding pair at a few sound speeds stretches the material to
  a tiny fraction of rho0, where the linear EoS with unlimited tension has no meaning and rho
  computed from p loses all digits. Below ``min_density_fraction`` (default 1e-6) of rho0 on
  either side the problem is treated as cavitation and `CavitationError` is raised.

Three solutions of a layered scene, from the most exact to the most general:

1. `riemann` - one Riemann problem between two materials, or a material and vacuum.
2. `wave_pattern` - the chain of Riemann problems of a layered scene: the impact, each
   wave meeting an interface, a free surface or another shock. Exact (to round-off) until
   the first time a rarefaction fan meets anything (`WavePattern.valid_until`).
3. `reference_profile` - a Lagrangian Godunov finite-volume scheme (Numba; exact two-material
   Riemann solver at every face, p = 0 at free ends, gaps close when their faces meet) for
   any time, with a self-convergence estimate from a run at half the resolution.

`exact_solution(scene, t)` picks the chained solution when ``t <= valid_until`` and the
reference otherwise, and says which. `exact_dataset` and `plateau_table` present it.
"""

from __future__ import annotations

import math
import time as _time
from dataclasses import dataclass, field, replace
from typing import Callable, Sequence

import numpy as np
from numba import njit

from .scene import Scene, load_scene

DEFAULT_MIN_DENSITY_FRACTION = 1e-6
# A wave whose relative density jump is below this is reported as "none" (zero strength).
ZERO_STRENGTH = 1e-12
# Default fine resolution of the Godunov reference (cells over the whole target): at most
# this many, fewer when the stiffest material would make the run long (see
# `default_reference_cells`).
DEFAULT_REFERENCE_CELLS = 16000
# Budget of the default reference: N^2 c_max t_max; zisis2013 to t = 0.35 (c_max = 2) takes
# the full 16 000 cells (about 3 s with the half-resolution run).
_REFERENCE_BUDGET = DEFAULT_REFERENCE_CELLS ** 2 * 2.0 * 0.35
_EPS = 2.220446049250313e-16

# Status codes of the Numba kernels.
_OK, _CAVITATION, _NO_CONVERGENCE, _BAD_STATE = 0, 1, 2, 3


class CavitationError(ValueError):
    """The Riemann problem has no physical solution: a material would be torn apart."""


class ExactSolutionError(RuntimeError):
    """The reference scheme or the wave chain met a state it cannot continue from."""


# =====================================================================================
# Numba kernels (kept in this module: Numba's cache does not follow other modules)
# =====================================================================================

@njit(cache=True)
def _wave_curve(p, Ca, c, rho_s, p_s):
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


@njit(cache=True)
def _star_core(rho0L, CaL, cL, rhoL, pL, uL, rho0R, CaR, cR, rhoR, pR, uR, floor):
    """`_star_state` with the pressures and sound speeds of both sides given."""
    du = uR - uL
    ZL = rhoL * cL
    ZR = rhoR * cR
    Zs = ZL + ZR
    # Weak jumps: f_K(p) = (p - p_K)/Z_K (1 + O(Ca_K (p - p_K)/rho_K)), so the acoustic
    # solution errs by about Ca/rho (dp)^2 <= 1e-8 dp <= 1e-16 rho/Ca: exact to round-off.
    jump = abs(pL - pR) + ZL * ZR / Zs * abs(du)
    if jump * max(CaL / rhoL, CaR / rhoR) <= 1e-8:
        inv = 1.0 / Zs
        return ((ZR * pL + ZL * pR - ZL * ZR * du) * inv, (ZL * uL + ZR * uR + pL - pR) * inv,
                _OK, 0)
    Zh = ZL * ZR / Zs
    a = max(pL + (floor * rho0L - rhoL) / CaL, pR + (floor * rho0R - rhoR) / CaR)
    a_is_floor = True
    b = np.inf
    # the attainable accuracy of p*: round-off of the pressures and velocities involved
    scale = (abs(pL) + abs(pR) + Zh * (abs(uL) + abs(uR))
             + _EPS * (max(rhoL, rho0L) / CaL + max(rhoR, rho0R) / CaR))
    p = (ZR * pL + ZL * pR - ZL * ZR * du) / (ZL + ZR)        # acoustic guess
    if not p > a:
        p = a + 0.5 * (max(pL, pR) - a)
    for it in range(1, 101):
        fL, dfL = _wave_curve(p, CaL, cL, rhoL, pL)
        fR, dfR = _wave_curve(p, CaR, cR, rhoR, pR)
        g = fL + fR + du
        if g < 0.0:
            a = p
            a_is_floor = False
        else:
            b = p
        pn = p - g / (dfL + dfR)
        if abs(pn - p) <= 4.0 * _EPS * (abs(pn) + scale):
            # u* at pn from the linearisation of both sides about p (exact to round-off)
            us = 0.5 * (uL - fL + uR + fR) + 0.5 * (dfR - dfL) * (pn - p)
            return pn, us, _OK, it
        if not (pn > a and pn < b):
            if a_is_floor:
                gaL, _ = _wave_curve(a, CaL, cL, rhoL, pL)
                gaR, _ = _wave_curve(a, CaR, cR, rhoR, pR)
                if gaL + gaR + du >= 0.0:
                    return a, np.nan, _CAVITATION, it
                a_is_floor = False
            if b < np.inf:
                pn = 0.5 * (a + b)
            else:                         # (round-off only: g < 0 but no step up)
                pn = p + max(p - a, scale)
        p = pn
    return p, np.nan, _NO_CONVERGENCE, 100


@njit(cache=True)
def _star_state(rho0L, CaL, rhoL, uL, rho0R, CaR, rhoR, uR, floor):
    """Star pressure and velocity of the two-material Riemann problem (bracketed Newton).

    Solves g(p) = f_L(p) + f_R(p) + u_R - u_L = 0 on the domain where both star densities
    stay above floor*rho0, from the acoustic guess. g is increasing and concave, so Newton
    converges from below without overshoot; from above one step lands below the root, and
    a step out of the bracket [a, b] is replaced by bisection. Returns
    (p*, u*, status, iterations); status 1 = cavitation (the root lies below the floor),
    2 = no convergence.
    """
    return _star_core(rho0L, CaL, 1.0 / math.sqrt(CaL), rhoL, (rhoL - rho0L) / CaL, uL,
                      rho0R, CaR, 1.0 / math.sqrt(CaR), rhoR, (rhoR - rho0R) / CaR, uR, floor)


@njit(cache=True)
def _mass_flux(p_star, Ca, c, rho_s, p_s):
    """Lagrangian speed (mass flux) of the wave on one side: c sqrt(rho_s rho*) for a
    shock, rho_s c for the head of a rarefaction."""
    if p_star > p_s:
        return c * math.sqrt(rho_s * (rho_s + Ca * (p_star - p_s)))
    return rho_s * c


@njit(cache=True)
def _godunov(mass, rho0, Ca, rho, u, xa, xb, is_open, out_times, cfl, floor, dt_init):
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
    when its two faces meet. Returns the states at out_times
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
    wl = np.zeros(n + 1)    # mass flux of the wave entering cell k-1 from face k
    wr = np.zeros(n + 1)    # mass flux of the wave entering cell k from face k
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
                out_p[k_out, i] = (rr - rho0[i]) * inv_ca[i]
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
                pc[k] = (r[k] - rho0[k]) * inv_ca[k]
            i = k - 1
            if k == 0 or k == n or is_open[k]:
                pf[k] = 0.0
                if k > 0:                                   # material on the left
                    f, _ = _wave_curve(0.0, Ca[i], c[i], r[i], pc[i])
                    ua[k] = u[i] - f
                    wl[k] = _mass_flux(0.0, Ca[i], c[i], r[i], pc[i])
                if k < n:                                   # material on the right
                    f, _ = _wave_curve(0.0, Ca[k], c[k], r[k], pc[k])
                    ub[k] = u[k] + f
                    wr[k] = _mass_flux(0.0, Ca[k], c[k], r[k], pc[k])
            elif pc[i] == pc[k] and u[i] == u[k]:
                pf[k] = pc[i]
                ua[k] = u[i]
                ub[k] = u[i]
                wl[k] = r[i] * c[i]
                wr[k] = r[k] * c[k]
            else:
                ps, us, status, _ = _star_core(rho0[i], Ca[i], c[i], r[i], pc[i], u[i],
                                               rho0[k], Ca[k], c[k], r[k], pc[k], u[k], floor)
                if status != _OK:
                    return (out_rho, out_u, out_p, out_xl, out_xr, out_open,
                            status, steps, k, t)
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
                return (out_rho, out_u, out_p, out_xl, out_xr, out_open,
                        _BAD_STATE, steps, i, t)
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
    return out_rho, out_u, out_p, out_xl, out_xr, out_open, _OK, steps, -1, t


@njit(cache=True)
def _plateau_runs(rho, u, p, tol_rho, tol_u, tol_p, min_cells):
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
            if (rmax2 - rmin2 > tol_rho * rmin2 or umax2 - umin2 > tol_u
                    or pmax2 - pmin2 > tol_p):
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


# =====================================================================================
# One Riemann problem
# =====================================================================================

@dataclass(frozen=True)
class MaterialState:
    """A constant state of one material: reference density, Cauchy number, rho and u."""
    rho0: float
    Ca: float
    rho: float
    u: float = 0.0

    @property
    def p(self) -> float:
        return (self.rho - self.rho0) / self.Ca

    @property
    def c(self) -> float:
        return 1.0 / math.sqrt(self.Ca)

    @classmethod
    def at_pressure(cls, rho0: float, Ca: float, p: float, u: float = 0.0) -> "MaterialState":
        return cls(rho0, Ca, rho0 + Ca * p, u)

    def check(self, side: str) -> None:
        values = (self.rho0, self.Ca, self.rho, self.u)
        if not all(math.isfinite(v) for v in values):
            raise ValueError(f"{side} state {self}: every value must be finite")
        if not (self.rho0 > 0 and self.Ca > 0 and self.rho > 0):
            raise ValueError(f"{side} state {self}: rho0, Ca and rho must be positive")


@dataclass(frozen=True)
class Wave:
    """One outer wave of a Riemann problem.

    family: "left" (the 1-wave, moving left relative to the fluid) or "right" (3-wave).
    kind: "shock", "rarefaction" or "none" (zero strength; it moves on the characteristic).
    speed: the shock speed (lab frame); for a rarefaction the speed of its head.
    head, tail: the speeds of the fan's first and last characteristics (= speed for a shock).
    """
    family: str
    kind: str
    speed: float
    head: float
    tail: float

    @property
    def slowest(self) -> float:
        return min(self.head, self.tail)

    @property
    def fastest(self) -> float:
        return max(self.head, self.tail)


@dataclass(frozen=True)
class RiemannSolution:
    """The self-similar solution of a Riemann problem (x - x0)/t = xi.

    left/right: the initial states (None: vacuum on that side, p* = 0 there).
    p_star, u_star: pressure and velocity between the waves (continuous at the contact).
    rho_star_left/right: the densities left and right of the contact (NaN on a vacuum side).
    left_wave/right_wave: the outer waves (None on a vacuum side); the contact (or the free
    surface) moves with u_star.
    """
    left: MaterialState | None
    right: MaterialState | None
    p_star: float
    u_star: float
    rho_star_left: float
    rho_star_right: float
    left_wave: Wave | None
    right_wave: Wave | None
    iterations: int = 0

    @property
    def contact_speed(self) -> float:
        return self.u_star

    def sample(self, xi) -> dict:
        """rho, u, p at xi = (x - x0)/t, and `side` (-1 left material, +1 right, 0 vacuum)."""
        xi = np.asarray(xi, dtype=float)
        rho = np.full(xi.shape, np.nan)
        u = np.full(xi.shape, np.nan)
        side = np.zeros(xi.shape, dtype=np.int8)
        left_of_contact = xi < self.u_star
        for K, wave, mask, sign in ((self.left, self.left_wave, left_of_contact, -1),
                                    (self.right, self.right_wave, ~left_of_contact, 1)):
            if K is None:
                continue
            side[mask] = sign
            rho_star = self.rho_star_left if sign < 0 else self.rho_star_right
            outer = mask & ((xi < wave.slowest) if sign < 0 else (xi >= wave.fastest))
            star = mask & ~outer
            rho[outer], u[outer] = K.rho, K.u
            rho[star], u[star] = rho_star, self.u_star
            if wave.kind == "rarefaction":
                fan = mask & (xi >= wave.slowest) & (xi < wave.fastest)
                uf = xi[fan] - sign * K.c
                u[fan] = uf
                rho[fan] = K.rho * np.exp(sign * (uf - K.u) / K.c)
        p = np.full(xi.shape, np.nan)
        for K, sign in ((self.left, -1), (self.right, 1)):
            if K is not None:
                m = side == sign
                p[m] = (rho[m] - K.rho0) / K.Ca
        return {"rho": rho, "u": u, "p": p, "side": side}


def _outer_wave(K: MaterialState, p_star: float, u_star: float, family: str) -> Wave:
    sign = -1.0 if family == "left" else 1.0
    rho_star = K.rho + K.Ca * (p_star - K.p)
    if abs(rho_star - K.rho) <= ZERO_STRENGTH * K.rho:
        s = K.u + sign * K.c
        return Wave(family, "none", s, s, s)
    if p_star > K.p:
        s = K.u + sign * K.c * math.sqrt(rho_star / K.rho)
        return Wave(family, "shock", s, s, s)
    head = K.u + sign * K.c
    return Wave(family, "rarefaction", head, head, u_star + sign * K.c)


def riemann(left: MaterialState | None, right: MaterialState | None, *,
            min_density_fraction: float = DEFAULT_MIN_DENSITY_FRACTION) -> RiemannSolution:
    """Solve the Riemann problem between two materials (or a material and vacuum).

    Raises `CavitationError` when the rarefactions would stretch a material below
    `min_density_fraction` of its rho0 (no physical solution for this EoS; see the
    module docstring), ValueError for invalid states.
    """
    if left is None and right is None:
        raise ValueError("a Riemann problem needs material on at least one side")
    for K, side in ((left, "left"), (right, "right")):
        if K is not None:
            K.check(side)
    if left is None or right is None:
        K = right if left is None else left
        family = "right" if left is None else "left"
        f, _ = _wave_curve(0.0, K.Ca, K.c, K.rho, K.p)
        u_star = K.u + f if left is None else K.u - f
        wave = _outer_wave(K, 0.0, u_star, family)
        return RiemannSolution(left, right, 0.0, u_star,
                               K.rho0 if left is not None else np.nan,
                               K.rho0 if right is not None else np.nan,
                               wave if left is not None else None,
                               wave if right is not None else None)
    p, u, status, it = _star_state(left.rho0, left.Ca, left.rho, left.u,
                                   right.rho0, right.Ca, right.rho, right.u,
                                   min_density_fraction)
    if status == _CAVITATION:
        raise CavitationError(
            f"no physical solution of the Riemann problem between left {left} and right "
            f"{right}: the materials are pulled apart (u_R - u_L = {right.u - left.u:.6g}, "
            f"p_L = {left.p:.6g}, p_R = {right.p:.6g}) so hard that the rarefactions would "
            f"stretch a material below {min_density_fraction:g} of its rho0 (cavitation); the "
            f"linear EoS with unlimited tension does not describe such a state")
    if status != _OK:
        raise ExactSolutionError(f"the star-pressure iteration did not converge for left "
                                 f"{left} and right {right}")
    rho_l = left.rho + left.Ca * (p - left.p)
    rho_r = right.rho + right.Ca * (p - right.p)
    return RiemannSolution(left, right, p, u, rho_l, rho_r,
                           _outer_wave(left, p, u, "left"), _outer_wave(right, p, u, "right"),
                           it)


# =====================================================================================
# The chained wave pattern of a layered scene
# =====================================================================================

@dataclass(frozen=True)
class _Front:
    kind: str          # "shock", "contact", "free surface", "rarefaction head"/"... tail"
    x0: float
    t0: float
    speed: float
    family: str = ""   # "left"/"right" for waves

    def x(self, t: float) -> float:
        return self.x0 + self.speed * (t - self.t0)


@dataclass(frozen=True)
class _Region:
    id: int
    kind: str                  # "vacuum", "plateau" or "fan"
    material: str | None = None
    layer: int = -1
    rho: float = np.nan
    u: float = np.nan
    p: float = np.nan
    family: str = ""           # fan: "left" (u - c = xi) or "right" (u + c = xi)
    x0: float = np.nan         # fan origin
    t0: float = np.nan
    rho_a: float = np.nan      # fan: the state ahead of its head
    u_a: float = np.nan


@dataclass(frozen=True)
class Plateau:
    """A region of the exact solution at one time.

    region: a stable id of the region; index: its position from the left at this time.
    layer: the index of the initial layer whose material fills it.
    x_left, x_right: its extent [x_left, x_right) at this time.
    left_wave, right_wave: what bounds it ("shock", "contact", "free surface",
    "rarefaction head", "rarefaction tail"; for the reference "wave").
    kind: "plateau" (constant state) or "fan" (rho, u, p NaN; see the sampler).
    disturbed: the state differs from the layer's initial one (a wave has passed).
    """
    region: int
    index: int
    material: str
    layer: int
    x_left: float
    x_right: float
    rho: float
    u: float
    p: float
    left_wave: str
    right_wave: str
    kind: str = "plateau"
    disturbed: bool = True


@dataclass
class _Epoch:
    t: float
    fronts: list
    regions: list


class WavePattern:
    """The chained exact solution of a layered scene (built by `wave_pattern`).

    valid_until: the first time the chain stops being exact (a rarefaction fan meets
    another wave, an interface or a free surface; or cavitation); inf if never.
    reason: why it stops. events: a log of the interactions that were solved.
    impact_pressure: the largest |p*| of the Riemann problems at t = 0, or of the first
    impact if it comes later (a flyer crossing a gap): the scale of p.
    """

    def __init__(self, scene: Scene, epochs: list, valid_until: float, reason: str,
                 events: list, impact_pressure: float):
        self.scene = scene
        self.epochs = epochs
        self.valid_until = valid_until
        self.reason = reason
        self.events = events
        self.impact_pressure = impact_pressure

    def _epoch(self, t: float) -> _Epoch:
        if t < 0:
            raise ValueError(f"t = {t} < 0")
        if t > self.valid_until * (1 + 1e-12):
            raise ValueError(f"the chained solution of scene {self.scene.name!r} is exact only "
                             f"until t = {self.valid_until:.6g} ({self.reason}); t = {t} is "
                             "later: use exact_solution (it switches to the reference)")
        times = [e.t for e in self.epochs]
        return self.epochs[int(np.searchsorted(times, t, side="right")) - 1]

    def _front_positions(self, epoch: _Epoch, t: float) -> np.ndarray:
        return np.maximum.accumulate(np.array([f.x(t) for f in epoch.fronts]))

    def plateaus(self, t: float, include_fans: bool = False) -> list[Plateau]:
        epoch = self._epoch(t)
        xf = self._front_positions(epoch, t)
        out = []
        for j, reg in enumerate(epoch.regions):
            if reg.kind == "vacuum" or (reg.kind == "fan" and not include_fans):
                continue
            xa, xb = xf[j - 1], xf[j]
            if not xb > xa:
                continue
            layer = self.scene.layers[reg.layer]
            disturbed = (reg.kind == "fan" or abs(reg.p) > ZERO_STRENGTH
                         or abs(reg.u - layer.u) > ZERO_STRENGTH * max(1.0, abs(layer.u)))
            out.append(Plateau(reg.id, len(out), reg.material, reg.layer, float(xa), float(xb),
                               reg.rho, reg.u, reg.p, epoch.fronts[j - 1].kind,
                               epoch.fronts[j].kind, reg.kind, bool(disturbed)))
        return out

    def fronts(self, t: float) -> list[dict]:
        """The fronts at time t: kind, family, x, speed, and the regions on each side."""
        epoch = self._epoch(t)
        xf = self._front_positions(epoch, t)
        return [{"kind": f.kind, "family": f.family, "x": float(x), "speed": f.speed,
                 "left": epoch.regions[j], "right": epoch.regions[j + 1]}
                for j, (f, x) in enumerate(zip(epoch.fronts, xf))]

    def contacts(self, t: float) -> list[dict]:
        return [_contact_record(fr["x"], fr["left"], fr["right"])
                for fr in self.fronts(t) if fr["kind"] == "contact"]

    def shocks(self, t: float) -> list[dict]:
        out = []
        for fr in self.fronts(t):
            if fr["kind"] != "shock":
                continue
            up, down = ((fr["left"], fr["right"]) if fr["family"] == "left"
                        else (fr["right"], fr["left"]))
            out.append({"x": fr["x"], "family": fr["family"], "speed": fr["speed"],
                        "layer": up.layer, "material": up.material,
                        "rho_left": fr["left"].rho, "rho_right": fr["right"].rho,
                        "p_left": fr["left"].p, "p_right": fr["right"].p,
                        "upstream_rho": up.rho, "downstream_rho": down.rho})
        return out

    def sample(self, x, t: float, layer=None) -> dict:
        """rho, u, p and material index (-1: vacuum) at positions x and time t.

        With `layer` (the initial layer index of each point), each point is sampled inside
        the current extent of its own layer (clamped to it), so a point that the approximate
        solution has put just across an interface is compared with its own material.
        """
        epoch = self._epoch(t)
        x = np.asarray(x, dtype=float)
        xf = self._front_positions(epoch, t)
        idx = np.searchsorted(xf, x, side="right")
        if layer is not None:
            layer = np.broadcast_to(np.asarray(layer), x.shape)
            reg_layer = np.array([r.layer for r in epoch.regions])
            lo = np.full(len(self.scene.layers), -1)
            hi = np.full(len(self.scene.layers), -1)
            for j, k in enumerate(reg_layer):
                if k >= 0:
                    hi[k] = j
                    if lo[k] < 0:
                        lo[k] = j
            idx = np.clip(idx, lo[layer], hi[layer])
            xf_ext = np.concatenate(([-np.inf], xf, [np.inf]))
            x = np.clip(x, xf_ext[idx], xf_ext[idx + 1])
        return _sample_regions(self.scene, epoch.regions, idx, x, t)


def _contact_record(x, left: _Region, right: _Region) -> dict:
    return {"x": float(x), "left_layer": left.layer, "right_layer": right.layer,
            "left_material": left.material, "right_material": right.material,
            "p": 0.5 * (left.p + right.p), "u": 0.5 * (left.u + right.u),
            "rho_left": left.rho, "rho_right": right.rho}


def _sample_regions(scene: Scene, regions: list, idx: np.ndarray, x: np.ndarray,
                    t: float) -> dict:
    names = scene.material_names
    table = np.array([[r.rho, r.u, r.p, names.index(r.material) if r.material else -1]
                      for r in regions])
    rho, u, p = (table[idx, j].copy() for j in range(3))
    material = table[idx, 3].astype(np.int32)
    for j, reg in enumerate(regions):
        if reg.kind != "fan":
            continue
        m = idx == j
        if not m.any():
            continue
        mat = scene.materials[reg.material]
        c = 1.0 / math.sqrt(mat.Ca)
        sign = -1.0 if reg.family == "left" else 1.0
        xi = (x[m] - reg.x0) / (t - reg.t0) if t > reg.t0 else np.full(m.sum(), reg.u_a)
        uf = xi - sign * c
        u[m] = uf
        rho[m] = reg.rho_a * np.exp(sign * (uf - reg.u_a) / c)
        p[m] = (rho[m] - mat.rho0) / mat.Ca
    return {"rho": rho, "u": u, "p": p, "material": material}


_PATTERN_CACHE: dict = {}


def wave_pattern(scene: Scene | str, *, max_events: int = 10000, horizon: float = 1e6,
                 min_density_fraction: float = DEFAULT_MIN_DENSITY_FRACTION) -> WavePattern:
    """Chain Riemann problems through the layers of a scene (cached per scene).

    Start: constant layers (rho = rho0, p = 0, their u) bounded by contacts, free surfaces
    and vacuum gaps. Every time two neighbouring fronts meet, the regions between them have
    shrunk to a point: solve the Riemann problem between the states on the two outer sides
    (a contact between two layers moves with the material and stays a contact; a free
    surface against vacuum gives p* = 0; two free surfaces meeting close the gap). Shocks are
    straight lines in x-t; a rarefaction fan is a head and a tail line. The chain stops at
    the first meeting that involves a fan (`valid_until`), after `max_events` meetings, or
    at `horizon` (zero-strength waves are dropped, which leaves velocity mismatches below
    1e-12 c that would close a layer only after ~1e9 time units).
    """
    scene = _as_scene(scene)
    key = (_physics_key(scene), max_events, horizon, min_density_fraction)
    if key in _PATTERN_CACHE:
        return _PATTERN_CACHE[key]
    pattern = _build_pattern(scene, max_events, horizon, min_density_fraction)
    if len(_PATTERN_CACHE) > 64:
        _PATTERN_CACHE.clear()
    _PATTERN_CACHE[key] = pattern
    return pattern


def _build_pattern(scene: Scene, max_events: int, horizon: float,
                   floor: float) -> WavePattern:
    ids = iter(range(1 << 60))
    vac = lambda: _Region(next(ids), "vacuum")                       # noqa: E731
    regions, fronts = [vac()], []
    for k, layer in enumerate(scene.layers):
        x0, x1 = layer.x
        if fronts:
            prev_x1 = scene.layers[k - 1].x[1]
            if x0 > prev_x1 + 1e-6 / scene.n_per_length:
                fronts.append(_Front("free surface", prev_x1, 0.0, scene.layers[k - 1].u))
                regions.append(vac())
                fronts.append(_Front("free surface", x0, 0.0, layer.u))
            else:
                fronts.append(_Front("contact", x0, 0.0, 0.5 * (layer.u + scene.layers[k - 1].u)))
        else:
            fronts.append(_Front("free surface", x0, 0.0, layer.u))
        regions.append(_Region(next(ids), "plateau", layer.material, k,
                               scene.materials[layer.material].rho0, layer.u, 0.0))
    fronts.append(_Front("free surface", scene.layers[-1].x[1], 0.0, scene.layers[-1].u))
    regions.append(vac())

    events = []
    impact_pressure = 0.0
    # t = 0: every front is its own Riemann problem (trivial ones give the same front back)
    for j in range(len(fronts) - 1, -1, -1):
        f = fronts[j]
        sol, new_f, new_r = _resolve(scene, regions[j], regions[j + 1], f.x0, 0.0, ids, floor)
        impact_pressure = max(impact_pressure, abs(sol.p_star))
        fronts[j:j + 1] = new_f
        regions[j:j + 2] = new_r
        if len(new_f) > 1:
            events.append({"t": 0.0, "x": f.x0, "what": f"impact at the {f.kind}: "
                           + _describe(sol)})
    epochs = [_Epoch(0.0, list(fronts), list(regions))]
    valid_until, reason = np.inf, "no fan ever meets another front"
    t_now = 0.0
    for _ in range(max_events):
        meet = np.full(len(fronts) - 1, np.inf)
        for j in range(len(fronts) - 1):
            a, b = fronts[j], fronts[j + 1]
            if a.speed > b.speed:
                gap = max(b.x(t_now) - a.x(t_now), 0.0)
                meet[j] = t_now + gap / (a.speed - b.speed)
        if not meet.size or not np.isfinite(meet.min()):
            break
        t_e = float(meet.min())
        if t_e > horizon:
            valid_until, reason = horizon, f"followed up to the horizon t = {horizon:g}"
            break
        pairs = np.flatnonzero(meet <= t_e + 1e-11 * max(1.0, t_e))
        clusters = []
        for j in pairs:
            if clusters and clusters[-1][1] == j:
                clusters[-1][1] = j + 1
            else:
                clusters.append([j, j + 1])
        fan_hit = [(i, j) for i, j in clusters
                   if any(fronts[q].kind.startswith("rarefaction") for q in range(i, j + 1))]
        if fan_hit:
            i, j = fan_hit[0]
            kinds = " and ".join(f"{fronts[q].kind}" for q in range(i, j + 1))
            valid_until = t_e
            reason = (f"a rarefaction fan interacts ({kinds} meet at x = "
                      f"{fronts[i].x(t_e):.6g}, t = {t_e:.6g})")
            break
        try:
            for i, j in reversed(clusters):
                inner = regions[i + 1:j + 1]
                L, R = regions[i], regions[j + 1]
                _check_cluster(inner, L, R, t_e)
                x_e = float(np.mean([fronts[q].x(t_e) for q in range(i, j + 1)]))
                what = " and ".join(fronts[q].kind for q in range(i, j + 1))
                sol, new_f, new_r = _resolve(scene, L, R, x_e, t_e, ids, floor)
                if impact_pressure == 0.0:         # the first impact comes after a gap closes
                    impact_pressure = abs(sol.p_star)
                fronts[i:j + 1] = new_f
                regions[i:j + 2] = new_r
                events.append({"t": t_e, "x": x_e, "what": f"{what} meet: {_describe(sol)}"})
        except CavitationError as err:
            valid_until, reason = t_e, f"cavitation at t = {t_e:.6g}: {err}"
            break
        t_now = t_e
        epochs.append(_Epoch(t_e, list(fronts), list(regions)))
    else:
        valid_until, reason = t_now, f"stopped after {max_events} events"
    return WavePattern(scene, epochs, valid_until, reason, events, impact_pressure)


def _check_cluster(inner, L, R, t):
    layers = {r.layer for r in inner if r.kind != "vacuum"} | {L.layer, R.layer}
    n_vac = sum(r.kind == "vacuum" for r in inner)
    if L.kind == "vacuum" and R.kind == "vacuum":
        raise ExactSolutionError(f"t = {t:.6g}: a layer has shrunk to nothing")
    if len(layers - {-1}) > 2 or n_vac > 1 or (n_vac and L.layer == R.layer):
        raise ExactSolutionError(f"t = {t:.6g}: fronts meeting across more than one interface")


def _resolve(scene: Scene, L: _Region, R: _Region, x: float, t: float, ids, floor):
    """Riemann problem between regions L and R at (x, t): the new fronts and regions.

    Returns (solution, fronts, regions) with regions = [L, ..., R] (len(fronts) + 1).
    A zero-strength wave adds nothing: the outer region bounds the contact directly.
    """
    def state(reg):
        if reg.kind == "vacuum":
            return None
        mat = scene.materials[reg.material]
        return MaterialState(mat.rho0, mat.Ca, reg.rho, reg.u)

    sol = riemann(state(L), state(R), min_density_fraction=floor)
    left_part_f, left_part_r = [], []
    if L.kind != "vacuum":
        star = _Region(next(ids), "plateau", L.material, L.layer, sol.rho_star_left,
                       sol.u_star, sol.p_star)
        left_part_f, left_part_r = _wave_fronts(sol.left_wave, L, star, x, t, ids)
    right_part_f, right_part_r = [], []
    if R.kind != "vacuum":
        star = _Region(next(ids), "plateau", R.material, R.layer, sol.rho_star_right,
                       sol.u_star, sol.p_star)
        right_part_f, right_part_r = _wave_fronts(sol.right_wave, R, star, x, t, ids)
        right_part_f, right_part_r = right_part_f[::-1], right_part_r[::-1]
    # left_part_r = [L, ..., starL]; right_part_r = [starR, ..., R]
    if L.kind == "vacuum" or R.kind == "vacuum" or L.layer != R.layer:
        kind = "free surface" if (L.kind == "vacuum" or R.kind == "vacuum") else "contact"
        middle_f = [_Front(kind, x, t, sol.u_star)]
        lr = left_part_r if L.kind != "vacuum" else [L]
        rr = right_part_r if R.kind != "vacuum" else [R]
        return sol, left_part_f + middle_f + right_part_f, lr + rr
    # the same layer on both sides (e.g. two shocks colliding): one star region, no contact;
    # a zero-strength wave leaves its outer region as the star region
    lr, rr = left_part_r, right_part_r
    if left_part_f and right_part_f:
        merged = lr + rr[1:]
    elif left_part_f:
        merged = lr[:-1] + [R]
    elif right_part_f:
        merged = [L] + rr[1:]
    else:
        merged = [L]
    return sol, left_part_f + right_part_f, merged


def _wave_fronts(wave: Wave, outer: _Region, star: _Region, x, t, ids):
    """Fronts and regions of one outer wave, ordered from the outer state to the star state."""
    if wave.kind == "none":
        return [], [outer]
    if wave.kind == "shock":
        return [_Front("shock", x, t, wave.speed, wave.family)], [outer, star]
    fan = _Region(next(ids), "fan", outer.material, outer.layer, family=wave.family,
                  x0=x, t0=t, rho_a=outer.rho, u_a=outer.u)
    return ([_Front("rarefaction head", x, t, wave.head, wave.family),
             _Front("rarefaction tail", x, t, wave.tail, wave.family)],
            [outer, fan, star])


def _describe(sol: RiemannSolution) -> str:
    parts = []
    for w in (sol.left_wave, sol.right_wave):
        if w is not None and w.kind != "none":
            parts.append(f"{w.family}-facing {w.kind}")
    state = f"p* = {sol.p_star:.6g}, u* = {sol.u_star:.6g}"
    return (", ".join(parts) or "no waves") + f" ({state})"


# =====================================================================================
# Lagrangian Godunov reference
# =====================================================================================

@dataclass
class ReferenceProfile:
    """A Godunov reference at one time: cell centres x, rho, u, p, material and layer index.

    self_convergence: L1 differences against the run with half the cells (averaged in mass
    coordinates, pairs of fine cells against one coarse cell), normalised like the errors
    module: rho relative to the local rho, u by u_scale, p by p_scale. For this first-order
    scheme the difference estimates the error of the finer run.
    """
    scene: Scene
    t: float
    x: np.ndarray
    rho: np.ndarray
    u: np.ndarray
    p: np.ndarray
    material: np.ndarray
    layer: np.ndarray
    x_left: np.ndarray
    x_right: np.ndarray
    face_open: np.ndarray
    n_cells: int
    steps: int
    wall_seconds: float
    self_convergence: dict = field(default_factory=dict)

    def sample(self, x, layer=None) -> dict:
        """Piecewise-linear interpolation of the cell values, within each layer.

        Without `layer` a point takes the layer whose current extent holds it (NaN in a
        gap or outside); with it, each point is interpolated in its own layer (clamped).
        """
        x = np.asarray(x, dtype=float)
        out = {k: np.full(x.shape, np.nan) for k in ("rho", "u", "p")}
        material = np.full(x.shape, -1, dtype=np.int32)
        n_layers = len(self.scene.layers)
        if layer is None:
            lo = np.array([self.x_left[self.layer == k][0] for k in range(n_layers)])
            hi = np.array([self.x_right[self.layer == k][-1] for k in range(n_layers)])
            k_of = np.searchsorted(lo, x, side="right") - 1
            inside = (k_of >= 0) & (x < hi[np.clip(k_of, 0, None)])
            layer = np.where(inside, k_of, -1)
        layer = np.broadcast_to(np.asarray(layer), x.shape)
        for k in range(n_layers):
            m = layer == k
            if not m.any():
                continue
            cells = self.layer == k
            for name in ("rho", "u", "p"):
                out[name][m] = np.interp(x[m], self.x[cells], getattr(self, name)[cells])
            material[m] = self.material[cells][0]
        out["material"] = material
        return out


_REFERENCE_CACHE: dict = {}


def _layer_counts(scene: Scene, n_cells: int) -> list[int]:
    """Cells per layer, proportional to the layer's length, at least 2."""
    total = sum(layer.x[1] - layer.x[0] for layer in scene.layers)
    return [max(2, round((layer.x[1] - layer.x[0]) / total * n_cells)) for layer in scene.layers]


def _reference_cells(scene: Scene, counts: list[int]):
    """Arrays of the Godunov kernel for equal cells within each layer (see `_godunov`)."""
    names = scene.material_names
    cols = {k: [] for k in ("mass", "rho0", "Ca", "u", "material", "layer", "xa", "xb", "open")}
    for k, (layer, nk) in enumerate(zip(scene.layers, counts)):
        x0, x1 = layer.x
        edges = x0 + (x1 - x0) * np.arange(nk + 1) / nk
        m = scene.materials[layer.material]
        gap = k > 0 and x0 > scene.layers[k - 1].x[1] + 1e-6 / scene.n_per_length
        cols["mass"].append(m.rho0 * np.diff(edges))
        cols["rho0"].append(np.full(nk, m.rho0))
        cols["Ca"].append(np.full(nk, m.Ca))
        cols["u"].append(np.full(nk, layer.u))
        cols["material"].append(np.full(nk, names.index(layer.material), dtype=np.int32))
        cols["layer"].append(np.full(nk, k, dtype=np.int32))
        # face k of the kernel: xa = right edge of the cell before, xb = left edge of the cell
        cols["xb"].append(edges[:-1])
        cols["xa"].append(np.concatenate(([scene.layers[k - 1].x[1] if gap else x0],
                                          edges[1:-1])))
        cols["open"].append(np.concatenate(([k == 0 or gap], np.zeros(nk - 1, bool))))
    x_end = scene.layers[-1].x[1]
    cols["xa"].append([x_end])
    cols["xb"].append([x_end])
    cols["open"].append([True])
    return {k: np.concatenate(v) for k, v in cols.items()}


def _steady_time_step(scene: Scene, counts: list[int], cfl: float) -> float:
    """A time step that the whole chained solution allows: cfl m_k/(rho c) of every plateau
    (a shock's mass flux c sqrt(rho_a rho_b) and a fan's lie below those of the plateaus
    beside them), with a 5% margin; 0 (the kernel decides) if the chain fails."""
    try:
        pattern = wave_pattern(scene)
    except (CavitationError, ExactSolutionError):
        return 0.0
    cell_mass = [scene.materials[layer.material].rho0 * (layer.x[1] - layer.x[0]) / n
                 for layer, n in zip(scene.layers, counts)]
    rate = max(reg.rho / math.sqrt(scene.materials[reg.material].Ca) / cell_mass[reg.layer]
               for epoch in pattern.epochs for reg in epoch.regions if reg.kind == "plateau")
    return 0.95 * cfl / rate


def _run_reference(scene: Scene, times: np.ndarray, counts: list[int], cfl: float, floor: float):
    c = _reference_cells(scene, counts)
    start = _time.perf_counter()
    (rho, uu, p, xl, xr, fopen, status, steps, where, t_fail) = _godunov(
        c["mass"], c["rho0"], c["Ca"], c["rho0"].copy(), c["u"], c["xa"], c["xb"], c["open"],
        np.asarray(times, float), cfl, floor, _steady_time_step(scene, counts, cfl))
    wall = _time.perf_counter() - start
    n = c["mass"].size
    if status != _OK:
        what = {_CAVITATION: "cavitation at a face (a material torn below "
                             f"{floor:g} of its rho0)",
                _NO_CONVERGENCE: "the face Riemann solver did not converge",
                _BAD_STATE: "a cell reached a non-positive or non-finite state"}[status]
        raise (CavitationError if status == _CAVITATION else ExactSolutionError)(
            f"Godunov reference of scene {scene.name!r} ({n} cells) stopped at "
            f"t = {t_fail:.6g}, step {steps}, {'cell' if status == _BAD_STATE else 'face'} "
            f"{where}: {what}")
    return [ReferenceProfile(scene, float(t), 0.5 * (xl[j] + xr[j]), rho[j], uu[j], p[j],
                             c["material"], c["layer"], xl[j], xr[j], fopen[j], n, steps, wall)
            for j, t in enumerate(times)]


def _scales(scene: Scene, pattern: WavePattern | None = None) -> tuple[float, float]:
    """u_scale = |u_impact| and p_scale = the impact plateau pressure (fallbacks: 1, rho0 c u)."""
    u_scale = scene.impact_speed() or 1.0
    pattern = pattern or wave_pattern(scene)
    p_scale = pattern.impact_pressure
    if not p_scale > 0:
        p_scale = max(m.rho0 / math.sqrt(m.Ca) for m in scene.materials.values()) * u_scale
    return u_scale, p_scale


def default_reference_cells(scene: Scene, t_max: float) -> int:
    """Cells of the default reference: DEFAULT_REFERENCE_CELLS, or fewer (not below 2 000)
    so that N^2 c_max t_max stays within the budget (the cost of an explicit run grows with
    N^2 and with the largest sound speed)."""
    c_max = max(1.0 / math.sqrt(m.Ca) for m in scene.materials.values())
    n = math.sqrt(_REFERENCE_BUDGET / (c_max * max(t_max, 1e-12)))
    return int(min(DEFAULT_REFERENCE_CELLS, max(2000, n)))


def reference_profiles(scene: Scene | str, times: Sequence[float], *,
                       n_cells: int | None = None, cfl: float = 0.9,
                       convergence: bool = True,
                       min_density_fraction: float = DEFAULT_MIN_DENSITY_FRACTION
                       ) -> list[ReferenceProfile]:
    """Godunov reference profiles at several times from one run (cached).

    With `convergence`, a second run with half the cells per layer gives the
    self-convergence estimate of each profile (`ReferenceProfile.self_convergence`).
    Cost: about N^2 c_max t / cfl face solutions (N cells); 16 000 cells of zisis2013 to
    t = 0.35 take a few seconds. n_cells None: `default_reference_cells`.
    """
    scene = _as_scene(scene)
    times = np.array(sorted(float(t) for t in times))
    if times.size == 0 or times[0] < 0:
        raise ValueError(f"times {times}: give one or more times >= 0")
    if n_cells is None:
        n_cells = default_reference_cells(scene, float(times[-1]))
    n_cells = 2 * max(2, int(n_cells) // 2)
    key = (_physics_key(scene), tuple(times), n_cells, cfl, convergence, min_density_fraction)
    if key in _REFERENCE_CACHE:
        return _REFERENCE_CACHE[key]
    counts = _layer_counts(scene, n_cells // 2)
    fine = _run_reference(scene, times, [2 * n for n in counts], cfl, min_density_fraction)
    if convergence:
        coarse = _run_reference(scene, times, counts, cfl, min_density_fraction)
        u_scale, p_scale = _scales(scene)
        for f, c in zip(fine, coarse):
            f.self_convergence = _self_convergence(f, c, u_scale, p_scale)
    if len(_REFERENCE_CACHE) > 16:
        _REFERENCE_CACHE.clear()
    _REFERENCE_CACHE[key] = fine
    return fine


def _self_convergence(fine: ReferenceProfile, coarse: ReferenceProfile, u_scale: float,
                      p_scale: float) -> dict:
    """L1 differences of a run and the run with half the cells, in mass coordinates: each
    coarse cell against the mean of its two fine cells, weighted by the coarse cell width."""
    w = coarse.x_right - coarse.x_left
    pair = lambda a: 0.5 * (a[0::2] + a[1::2])                        # noqa: E731
    d_rho = np.abs(coarse.rho - pair(fine.rho)) / coarse.rho
    return {"l1_rho": float(np.sum(w * d_rho) / np.sum(w)),
            "l1_u": float(np.sum(w * np.abs(coarse.u - pair(fine.u))) / np.sum(w) / u_scale),
            "l1_p": float(np.sum(w * np.abs(coarse.p - pair(fine.p))) / np.sum(w) / p_scale),
            "max_rho": float(d_rho.max()),
            "n_coarse": int(coarse.n_cells), "n_fine": int(fine.n_cells)}


def reference_profile(scene: Scene | str, t: float, *, n_cells: int | None = None,
                      cfl: float = 0.9) -> ReferenceProfile:
    """The Godunov reference at time t with its self-convergence estimate (see
    `reference_profiles`)."""
    return reference_profiles(scene, [t], n_cells=n_cells, cfl=cfl)[0]


def level_crossings(x: np.ndarray, y: np.ndarray, level: float) -> np.ndarray:
    """Positions where the piecewise-linear y(x) crosses `level` (x increasing)."""
    x, d = np.asarray(x, float), np.asarray(y, float) - level
    j = np.flatnonzero((d[:-1] < 0) != (d[1:] < 0))
    frac = d[j] / (d[j] - d[j + 1])
    return x[j] + frac * (x[j + 1] - x[j])


def _reference_plateaus(ref: ReferenceProfile, u_scale: float, p_scale: float,
                        tol: float = 2e-4, min_width: float = 5e-3):
    """Constant regions of a reference profile and the shocks and contacts between them.

    A plateau is a run of cells of one layer, at least `min_width` (and 8 cells) long,
    over which rho varies by less than tol relative and u, p by less than tol times their
    scales; its value is the median over the run. Two plateaus of one layer with a
    pressure jump across at most 30 cells are taken as a shock, placed where rho crosses
    the mean of the two plateau densities.
    """
    scene = ref.scene
    plateaus, shocks, contacts = [], [], []
    n_layers = len(scene.layers)
    first = [int(np.flatnonzero(ref.layer == k)[0]) for k in range(n_layers)]
    last = [int(np.flatnonzero(ref.layer == k)[-1]) for k in range(n_layers)]

    def bound(cell, k, left):
        if cell != (first[k] if left else last[k]):
            return "wave"
        return "free surface" if ref.face_open[cell if left else cell + 1] else "contact"

    for k, layer in enumerate(scene.layers):
        i0 = first[k]
        cells = slice(i0, last[k] + 1)
        rho, u, p = ref.rho[cells], ref.u[cells], ref.p[cells]
        width = float(np.median(ref.x_right[cells] - ref.x_left[cells]))
        min_cells = max(8, int(min_width / max(width, 1e-300)))
        starts, ends = _plateau_runs(rho, u, p, tol, tol * u_scale, tol * p_scale, min_cells)
        found = []
        for s, e in zip(starts, ends):
            rv, uv, pv = (float(np.median(v[s:e])) for v in (rho, u, p))
            found.append(Plateau(0, 0, layer.material, k, float(ref.x_left[i0 + s]),
                                 float(ref.x_right[i0 + e - 1]), rv, uv, pv,
                                 bound(i0 + s, k, True), bound(i0 + e - 1, k, False), "plateau",
                                 bool(abs(pv) > tol * p_scale
                                      or abs(uv - layer.u) > tol * u_scale)))
        for a, b in zip(found[:-1], found[1:]):
            sel = (ref.x > a.x_right) & (ref.x < b.x_left) & (ref.layer == k)
            if abs(b.p - a.p) > 10 * tol * p_scale and sel.sum() <= 30:
                xs = np.concatenate(([a.x_right], ref.x[sel], [b.x_left]))
                rs = np.concatenate(([a.rho], ref.rho[sel], [b.rho]))
                x_mid = level_crossings(xs, rs, 0.5 * (a.rho + b.rho))
                family = "right" if a.p > b.p else "left"
                up, down = (a, b) if family == "left" else (b, a)
                shocks.append({"x": float(x_mid[0]) if x_mid.size else 0.5 * (a.x_right + b.x_left),
                               "family": family, "speed": np.nan, "layer": k,
                               "material": layer.material, "rho_left": a.rho, "rho_right": b.rho,
                               "p_left": a.p, "p_right": b.p,
                               "upstream_rho": up.rho, "downstream_rho": down.rho})
        plateaus.extend(found)
        if k + 1 < n_layers and not ref.face_open[last[k] + 1]:
            i, j = last[k], first[k + 1]
            contacts.append({"x": float(ref.x_right[i]), "left_layer": k, "right_layer": k + 1,
                             "left_material": layer.material,
                             "right_material": scene.layers[k + 1].material,
                             "p": 0.5 * (ref.p[i] + ref.p[j]), "u": 0.5 * (ref.u[i] + ref.u[j]),
                             "rho_left": ref.rho[i], "rho_right": ref.rho[j]})
    plateaus = [replace(pl, region=n, index=n) for n, pl in enumerate(plateaus)]
    return plateaus, shocks, contacts


# =====================================================================================
# The combined exact solution, its dataset and table
# =====================================================================================

@dataclass
class ExactSolution:
    """The exact solution of a scene at one time, as the rest of the package uses it.

    kind: "chained" (exact to round-off, t <= valid_until) or "reference" (Godunov).
    plateaus: the constant regions; contacts, shocks: the interfaces and shocks at t.
    uncertainty: {l1_rho, l1_u, l1_p, max_rho} of the solution itself (0 for the chain, the
    self-convergence of the reference otherwise). u_scale, p_scale: the impact scales.
    sample(x, layer=None): rho, u, p, material at positions x (see `WavePattern.sample`).
    """
    scene: Scene
    t: float
    kind: str
    valid_until: float
    reason: str
    plateaus: list[Plateau]
    contacts: list[dict]
    shocks: list[dict]
    uncertainty: dict
    u_scale: float
    p_scale: float
    sampler: Callable
    reference: ReferenceProfile | None = None

    def sample(self, x, layer=None) -> dict:
        return self.sampler(x, layer)

    @property
    def note(self) -> str:
        if self.kind == "chained":
            return (f"chained Riemann problems (exact to round-off; valid until "
                    f"t = {self.valid_until:.6g})")
        sc = self.uncertainty
        return (f"Godunov reference with {sc.get('n_fine')} cells (t = {self.t:g} is after the "
                f"chain's valid_until = {self.valid_until:.6g}: {self.reason}); "
                f"self-convergence against {sc.get('n_coarse')} cells: L1 rho {sc['l1_rho']:.2e}, "
                f"u {sc['l1_u']:.2e}, p {sc['l1_p']:.2e}")


def exact_solutions(scene: Scene | str, times: Sequence[float], *,
                    n_cells: int | None = None) -> list[ExactSolution]:
    """`exact_solution` at several times, with one reference run for all times that need it."""
    scene = _as_scene(scene)
    pattern = wave_pattern(scene)
    u_scale, p_scale = _scales(scene, pattern)
    times = [float(t) for t in times]
    late = sorted({t for t in times if t > pattern.valid_until})
    refs = dict(zip(late, reference_profiles(scene, late, n_cells=n_cells))) if late else {}
    out = []
    for t in times:
        if t in refs:
            ref = refs[t]
            plats, shocks, contacts = _reference_plateaus(ref, u_scale, p_scale)
            out.append(ExactSolution(scene, t, "reference", pattern.valid_until, pattern.reason,
                                     plats, contacts, shocks, dict(ref.self_convergence),
                                     u_scale, p_scale, ref.sample, ref))
        else:
            out.append(ExactSolution(
                scene, t, "chained", pattern.valid_until, pattern.reason, pattern.plateaus(t),
                pattern.contacts(t), pattern.shocks(t),
                {"l1_rho": 0.0, "l1_u": 0.0, "l1_p": 0.0, "max_rho": 0.0},
                u_scale, p_scale, lambda x, layer=None, t=t: pattern.sample(x, t, layer)))
    return out


def exact_solution(scene: Scene | str, t: float, *,
                   n_cells: int | None = None) -> ExactSolution:
    """The exact solution at time t: chained when t <= valid_until, else the reference."""
    return exact_solutions(scene, [t], n_cells=n_cells)[0]


def exact_dataset(scene: Scene | str, t, x=None, layer=None, *, n_points: int = 2201,
                  n_cells: int | None = None):
    """The exact solution as an xarray Dataset with dims (time, particle).

    t: one time or several. x: sample positions, 1D (the same at every time) or
    (time, particle); by default n_points evenly over the extent of the material at each
    time. layer: the initial layer of each point (see `WavePattern.sample`).
    Variables x, rho, u, p, material (index into attrs material_names; -1 vacuum), and per
    time the solution kind and its uncertainty; attrs valid_until and its reason.
    """
    import xarray as xr

    scene = _as_scene(scene)
    times = np.atleast_1d(np.asarray(t, dtype=float))
    sols = exact_solutions(scene, times, n_cells=n_cells)
    rows = {k: [] for k in ("x", "rho", "u", "p", "material")}
    for j, sol in enumerate(sols):
        if x is None:
            if sol.reference is not None:
                lo, hi = sol.reference.x_left[0], sol.reference.x_right[-1]
            else:
                xf = [f["x"] for f in wave_pattern(scene).fronts(sol.t)]
                lo, hi = xf[0], xf[-1]
            xs = lo + (hi - lo) * (np.arange(n_points) + 0.5) / n_points
        else:
            xa = np.asarray(x, dtype=float)
            xs = xa[j] if xa.ndim == 2 else xa
        lay = None
        if layer is not None:
            la = np.asarray(layer)
            lay = la[j] if la.ndim == 2 else la
        s = sol.sample(xs, lay)
        rows["x"].append(xs)
        for k in ("rho", "u", "p", "material"):
            rows[k].append(s[k])
    attrs = {
        "x": "position", "rho": "exact density", "u": "exact velocity", "p": "exact pressure",
        "material": "material index (-1: vacuum)"}
    data = {k: (("time", "particle"), np.array(v), {"long_name": attrs[k], "units": "1"})
            for k, v in rows.items()}
    data["material"][2]["flag_meanings"] = " ".join(scene.material_names)
    data["solution"] = ("time", np.array([s.kind for s in sols], dtype=object),
                        {"long_name": "chained Riemann problems or Godunov reference",
                         "units": "1"})
    for name in ("l1_rho", "l1_u", "l1_p"):
        data[f"uncertainty_{name}"] = ("time", np.array([s.uncertainty[name] for s in sols]), {
            "long_name": f"self-convergence estimate of the solution, {name} (0: exact chain)",
            "units": "1"})
    pattern = wave_pattern(scene)
    ds = xr.Dataset(data, coords={"time": ("time", times, {"long_name": "time", "units": "1"})})
    ds.attrs.update({
        "title": f"exact solution of scene {scene.name}",
        "scene_name": scene.name, "scene": scene.to_yaml(),
        "material_names": ",".join(scene.material_names),
        "valid_until": float(pattern.valid_until),
        "valid_until_reason": pattern.reason,
        "solution_kinds": ",".join(s.kind for s in sols),
        "notes": " | ".join(s.note for s in sols),
    })
    return ds


def plateau_table(scene: Scene | str, t: float, *, n_cells: int | None = None,
                  include_fans: bool = True) -> str:
    """A text table of the plateaus at time t (region, material, x-range, rho, u, p, waves)."""
    scene = _as_scene(scene)
    sol = exact_solution(scene, t, n_cells=n_cells)
    plats = (wave_pattern(scene).plateaus(t, include_fans=include_fans)
             if sol.kind == "chained" else sol.plateaus)
    lines = [f"scene {scene.name}, t = {t:g}: {sol.note}",
             f"{'region':>6}  {'material':<9} {'x from':>9} {'x to':>9} {'rho':>10} {'u':>10} "
             f"{'p':>10}  bounded by (left | right)"]
    for pl in plats:
        vals = (f"{'fan':>10} {'fan':>10} {'fan':>10}" if pl.kind == "fan"
                else f"{pl.rho:10.6f} {pl.u:10.6f} {pl.p:10.6f}")
        lines.append(f"{pl.index:>6}  {pl.material:<9} {pl.x_left:9.5f} {pl.x_right:9.5f} {vals}"
                     f"  {pl.left_wave} | {pl.right_wave}")
    if sol.shocks:
        lines.append("shocks: " + ", ".join(
            f"x = {s['x']:.5f} ({s['family']}-facing in {s['material']}"
            + (f", speed {s['speed']:.5f})" if np.isfinite(s["speed"]) else ")")
            for s in sol.shocks))
    return "\n".join(lines)


def _physics_key(scene: Scene) -> str:
    """What the exact solution depends on: materials and layers (not numerics or name)."""
    return repr((scene.model_dump(include={"materials", "layers"}), scene.n_per_length))


def _as_scene(scene: Scene | str) -> Scene:
    return load_scene(scene) if isinstance(scene, str) else scene
