"""Gaps: neighbouring particles that move apart beyond the kernel's reach.

Once two neighbours are further apart than kappa max(h_i, h_j) no pair joins them: the
material has separated there, as if it had spalled. That is right where the exact solution
opens a gap (a gap of the scene closing and opening again, an unbonded contact pulled
apart), and a failure of the scheme everywhere else: the paper's scheme lets two blocks of
one material drawn apart at u = -/+0.4 fly apart at t = 0.03, although the material holds
the tension (p* = -0.33) and the exact solution keeps them together. A run that opens a gap
where the exact solution has none is flagged (`spurious_gap*` in the run file): it is not
`status: ok` whatever else it reaches, and the stability study counts it as unstable.
"""

from __future__ import annotations

import numpy as np

from sphshock.exact.solution import exact_solution

# at most this many exact solutions per run spent on gaps the exact solution also has (each
# may be a Godunov reference): enough for a gap that opens and closes a few times
MAX_CONFIRMATIONS = 8


def open_gaps(x, h, kappa: float) -> np.ndarray:
    """The indices i of the neighbours i, i + 1 (in x) further apart than the kernel's reach."""
    return np.flatnonzero(np.diff(x) >= kappa * np.maximum(h[:-1], h[1:]))


class GapWatch:
    """Watches a run's states for gaps that open between particles that started within reach
    of each other, and checks each against the exact solution at its time."""

    def __init__(self, scene, x0, h0):
        self.scene = scene
        self.kappa = scene.numerics.kappa
        self.apart_at_start = set(open_gaps(x0, h0, self.kappa).tolist())
        self.confirmed = set()  # gaps the exact solution also has, by left particle
        self.confirmations = 0
        self.spurious: dict | None = None

    def check(self, state: dict, t: float, step: int) -> dict | None:
        """The first spurious gap seen so far ({time, x, particle, message}), or None."""
        if self.spurious is not None or self.confirmations >= MAX_CONFIRMATIONS:
            return self.spurious
        x, h = state["x"], state["h"]
        new = [
            i
            for i in open_gaps(x, h, self.kappa).tolist()
            if i not in self.apart_at_start and i not in self.confirmed
        ]
        if not new:
            return None
        middles = np.array([0.5 * (x[i] + x[i + 1]) for i in new])
        self.confirmations += 1
        try:
            vacuum = exact_solution(self.scene, t).sample(middles)["material"] == -1
        except Exception:  # noqa: BLE001 - a scene without an exact solution: not judged
            self.confirmations = MAX_CONFIRMATIONS
            return None
        self.confirmed.update(i for i, v in zip(new, vacuum) if v)
        for i, mid, v in zip(new, middles, vacuum):
            if not v:
                width = x[i + 1] - x[i]
                self.spurious = {
                    "time": float(t),
                    "x": float(mid),
                    "particle": int(i),
                    "step": int(step),
                    "message": (
                        f"particles {i} and {i + 1} are {width:.3g} apart at x = {mid:.6g}, "
                        f"t = {t:.6g} (beyond the kernel's reach, {self.kappa:g} h): a gap "
                        "where the exact solution has none"
                    ),
                }
                break
        return self.spurious
