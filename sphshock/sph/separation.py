"""Gaps: neighbouring particles that move apart beyond the kernel's reach.

Once two neighbours are further apart than kappa max(h_i, h_j) no pair joins them: the
material has separated there. That is right where the exact solution opens a gap (a gap of
the scene closing and opening again, an unbonded contact pulled apart), and a failure of the
scheme everywhere else: the paper's scheme lets two blocks of one material drawn apart at
u = -/+0.4 fly apart at t = 0.03, although the material holds the tension (p* = -0.33) and
the exact solution keeps them together. The run records each gap that opens between
particles that started within reach of each other (`gap_times`, `gap_x` and `gaps` in the run
file); `sphshock.analysis.separation` asks the exact solution whether it has the gap too
(the run itself does not depend on the exact solutions, so that an edit of them reruns the
summaries, not the runs).
"""

from __future__ import annotations

import numpy as np

# at most this many gaps recorded per run: enough for a contact that opens a few times
MAX_GAPS = 8


def open_gaps(x, h, kappa: float) -> np.ndarray:
    """The indices i of the neighbours i, i + 1 (in x) further apart than the kernel's reach."""
    return np.flatnonzero(np.diff(x) >= kappa * np.maximum(h[:-1], h[1:]))


class GapWatch:
    """Records the gaps that open in a run's states between particles that started within
    reach of each other: each once, at the first sample that sees it open."""

    def __init__(self, kappa: float, x0, h0):
        self.kappa = kappa
        self.seen = set(open_gaps(x0, h0, kappa).tolist())  # apart at the start, or recorded
        self.gaps: list[dict] = []

    def check(self, state: dict, t: float, step: int) -> None:
        if len(self.gaps) >= MAX_GAPS:
            return
        x, h = state["x"], state["h"]
        for i in open_gaps(x, h, self.kappa).tolist():
            if i in self.seen or len(self.gaps) >= MAX_GAPS:
                continue
            self.seen.add(i)
            self.gaps.append(
                {
                    "time": float(t),
                    "x": float(0.5 * (x[i] + x[i + 1])),
                    "particle": int(i),
                    "step": int(step),
                    "width": float(x[i + 1] - x[i]),
                }
            )

    @property
    def message(self) -> str:
        if not self.gaps:
            return ""
        g = self.gaps[0]
        more = f" ({len(self.gaps)} gaps in all)" if len(self.gaps) > 1 else ""
        return (
            f"particles {g['particle']} and {g['particle'] + 1} are {g['width']:.3g} apart at "
            f"x = {g['x']:.6g}, t = {g['time']:.6g}, beyond the kernel's reach "
            f"({self.kappa:g} h){more}"
        )
