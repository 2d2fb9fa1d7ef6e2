"""One Riemann problem between two materials (or a material and vacuum)."""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from .base import DEFAULT_MIN_DENSITY_FRACTION, ZERO_STRENGTH, CavitationError, ExactSolutionError
from .kernels import STATUS_CAVITATION, STATUS_OK, star_state, wave_curve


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
    def at_pressure(cls, rho0: float, Ca: float, p: float, u: float = 0.0) -> MaterialState:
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
        for K, wave, mask, sign in (
            (self.left, self.left_wave, left_of_contact, -1),
            (self.right, self.right_wave, ~left_of_contact, 1),
        ):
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


def riemann(
    left: MaterialState | None,
    right: MaterialState | None,
    *,
    min_density_fraction: float = DEFAULT_MIN_DENSITY_FRACTION,
) -> RiemannSolution:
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
        f, _ = wave_curve(0.0, K.Ca, K.c, K.rho, K.p)
        u_star = K.u + f if left is None else K.u - f
        wave = _outer_wave(K, 0.0, u_star, family)
        return RiemannSolution(
            left,
            right,
            0.0,
            u_star,
            K.rho0 if left is not None else np.nan,
            K.rho0 if right is not None else np.nan,
            wave if left is not None else None,
            wave if right is not None else None,
        )
    p, u, status, it = star_state(
        left.rho0,
        left.Ca,
        left.rho,
        left.u,
        right.rho0,
        right.Ca,
        right.rho,
        right.u,
        min_density_fraction,
    )
    if status == STATUS_CAVITATION:
        raise CavitationError(
            f"no physical solution of the Riemann problem between left {left} and right "
            f"{right}: the materials are pulled apart (u_R - u_L = {right.u - left.u:.6g}, "
            f"p_L = {left.p:.6g}, p_R = {right.p:.6g}) so hard that the rarefactions would "
            f"stretch a material below {min_density_fraction:g} of its rho0 (cavitation); the "
            f"linear EoS with unlimited tension does not describe such a state",
            left=left,
            right=right,
        )
    if status != STATUS_OK:
        raise ExactSolutionError(
            f"the star-pressure iteration did not converge for left {left} and right {right}"
        )
    rho_l = left.rho + left.Ca * (p - left.p)
    rho_r = right.rho + right.Ca * (p - right.p)
    return RiemannSolution(
        left,
        right,
        p,
        u,
        rho_l,
        rho_r,
        _outer_wave(left, p, u, "left"),
        _outer_wave(right, p, u, "right"),
        it,
    )
