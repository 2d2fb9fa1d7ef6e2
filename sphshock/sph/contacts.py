"""The bodies and contacts of total-Lagrangian SPH (numerics.tension = total_lagrangian),
set up once from the t = 0 lattice; the kernels are in `kernels.lagrangian`, the time loop
`kernels.step.advance`.

Every layer is a body: its pairs (|X_ij| < kappa h0, h0 = eta dx, both in the body), their
reference gradients g0_ij and 1/L_i are fixed here (Bonet & Kulasegaram 2000; Belytschko et
al. 2000; Ganzenmueller 2015). Taking F across a material interface mixes the two materials'
F and feeds the zero-energy (odd-even spacing) mode there; one body per layer keeps every F
one-sided (REPORT.md of the prototype, section 2.3).

Each pair of adjacent layers is joined by a contact: `numerics.contact` (`bond` or `push`)
when they touch at t = 0, `push` when a gap separates them. Its edge particles are those of
either body within two kernel supports of the face (and in the half of the body next to it);
their weights s_k are the force a uniform P = 1 puts on k (the free-surface traction), the
right body's taken as the mirror image of the left's (exact momentum).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from .kernels import state

SQPI = math.sqrt(math.pi)


@dataclass
class Bodies:
    """The bodies of a run: the kernels' `kernels.state.Bodies` (the fixed pairs in CSR,
    i < j, and the contacts with their state) and what the output says of them."""

    kernel: state.Bodies
    body: np.ndarray  # body (= layer) index per particle
    kinds: tuple  # "bond" | "push" per contact
    layers: tuple  # (left layer, right layer) per contact

    def snapshot(self) -> dict:
        k = self.kernel
        return {"lam": k.lam.copy(), "gap": k.gap.copy(), "closed": k.closed.copy()}


def fixed_pairs(X: np.ndarray, body: np.ndarray, h0: float, kappa: float):
    """(I, J, g0) of every pair I < J of one body with |X_J - X_I| < kappa h0, sorted by I."""
    n = X.size
    first, second = [], []
    for d in range(1, n):
        i, j = np.arange(n - d), np.arange(d, n)
        r = X[j] - X[i]
        if r.min() >= kappa * h0:
            break
        keep = (r < kappa * h0) & (body[i] == body[j])
        first.append(i[keep])
        second.append(j[keep])
    if not first:
        return np.zeros(0, np.int64), np.zeros(0, np.int64), np.zeros(0)
    ia, ja = np.concatenate(first), np.concatenate(second)
    order = np.lexsort((ja, ia))
    ia, ja = ia[order], ja[order]
    r0 = X[ja] - X[ia]
    g0 = 2.0 * r0 / h0**2 * np.exp(-((r0 / h0) ** 2)) / (h0 * SQPI)  # Gaussian (17)
    return ia, ja, g0


def build_bodies(particles, scene) -> Bodies:
    """Bodies (one per layer), fixed pairs and contacts of a scene's t = 0 particles."""
    num = scene.numerics
    X = particles.x
    n = X.size
    dx = 1.0 / scene.n_per_length
    h0 = num.eta * dx
    body = particles.layer.astype(np.int64)
    vol0 = particles.mass / particles.rho0
    ia, ja, g0 = fixed_pairs(X, body, h0, num.kappa)
    r0 = X[ja] - X[ia]
    L = np.bincount(ia, vol0[ja] * g0 * r0, n) + np.bincount(ja, vol0[ia] * g0 * r0, n)
    if np.any(L <= 0):
        raise ValueError("numerics.tension: a layer of one particle has no pairs; thicken it")
    inv_l = 1.0 / L
    pair_start = np.concatenate([[0], np.cumsum(np.bincount(ia, minlength=n))]).astype(np.int64)
    # s_k: the force of a uniform P = 1 (no dissipation) on each particle
    f = vol0[ia] * vol0[ja] * g0 * (inv_l[ia] + inv_l[ja])
    traction = np.bincount(ia, f, n) - np.bincount(ja, f, n)

    # [first, last + 1) particle index of each layer (not its lattice index: a gap has none)
    ranges = [
        (int(np.searchsorted(body, k)), int(np.searchsorted(body, k, side="right")))
        for k in range(len(scene.layers))
    ]
    reach = 2.0 * num.kappa * h0 + 1e-9 * dx
    starts = [0]
    idx, s, sigma, gap0, push, left, right, kinds, pairs, gaps = ([] for _ in range(10))
    for k in range(len(ranges) - 1):
        (a0, a1), (b0, b1) = ranges[k], ranges[k + 1]
        A = np.arange(a0, a1)
        B = np.arange(b0, b1)
        A = A[(X[A] > X[a1 - 1] - reach) & (X[A] >= 0.5 * (X[a0] + X[a1 - 1]))]
        B = B[(X[B] < X[b0] + reach) & (X[B] <= 0.5 * (X[b0] + X[b1 - 1]))]
        sA = traction[A]
        sB = -sA[::-1].copy() if A.size == B.size else traction[B] * (-sA.sum() / traction[B].sum())
        sig = -sA.sum()
        between = X[b0] - X[a1 - 1] - dx  # the vacuum between the faces, 0 when they touch
        touching = between < 1e-9 * dx
        kind = num.contact if touching else "push"
        g_ref = (sA @ X[A] + sB @ X[B]) / sig
        idx += [A, B]
        s += [sA, sB]
        starts.append(starts[-1] + A.size + B.size)
        sigma.append(sig)
        gap0.append(g_ref - between)
        push.append(kind == "push")
        left.append(a1 - 1)
        right.append(b0)
        kinds.append(kind)
        gaps.append(between)
        pairs.append((k, k + 1))
    nc = len(sigma)
    kernel = state.Bodies(
        vol0=vol0,
        inv_l=inv_l,
        pair_start=pair_start,
        pair_j=ja.astype(np.int64),
        g0=g0,
        edge_start=np.array(starts, np.int64),
        edge_idx=np.concatenate(idx).astype(np.int64) if idx else np.zeros(0, np.int64),
        edge_s=np.concatenate(s) if s else np.zeros(0),
        sigma=np.array(sigma, float),
        gap0=np.array(gap0, float),
        push=np.array(push, np.bool_),
        left=np.array(left, np.int64),
        right=np.array(right, np.int64),
        closed=np.array([g < 1e-9 * dx for g in gaps], np.bool_),
        lam=np.zeros(nc),
        gap=np.array(gaps, float),
        after=np.array(gaps, float),
    )
    return Bodies(kernel=kernel, body=body, kinds=tuple(kinds), layers=tuple(pairs))
