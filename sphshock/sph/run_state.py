"""The arrays of one run as the kernels take them, and the one call of the time loop.

`RunState` holds the named groups of `kernels.state` (fixed data, leapfrog state, stage,
work arrays, pairs, bodies, parameters, switches), filled by the run's scheme object
(`schemes`), and calls `kernels.advance`, growing the pair buffers when they overflow.
"""

from __future__ import annotations

import numpy as np

from . import kernels
from .kernels import state as ks

# Initial pair buffer: pairs per particle (kappa * eta particles on one side, plus room).
PAIR_SLACK = 2.0


class RunState:
    """The state of a run of `scheme` on a scene's `particles`, handed to the kernels."""

    def __init__(self, particles, scene, scheme):
        n = particles.count
        num = scene.numerics
        self.scheme = scheme
        self.fixed = scheme.fixed(particles, scene)
        e0 = scheme.initial_energy(particles)
        self.lf = ks.Leapfrog(
            particles.x.copy(),
            particles.rho.copy(),
            particles.u.copy(),
            e0,
            np.zeros(n),
            np.zeros(n),
            np.zeros(e0.size),
        )
        rho, e = particles.rho.copy(), e0.copy()
        sound, impedance = scheme.sound_and_impedance(particles, self.fixed, rho, e)
        self.stage = ks.Stage(
            rho,
            particles.u.copy(),
            e,
            num.eta * particles.mass / particles.rho,
            sound,
            impedance,
            np.zeros(n),
            np.zeros(n),
            np.zeros(e0.size),
        )
        self.work = ks.new_work(n)
        self.params = scheme.params()
        self.switches = scheme.switches()
        self.bodies, self.contacts = scheme.bodies(particles, scene)
        self.dt_prev = 0.0
        self.dt_log = []  # the step lengths taken, one array per kernel call
        self.allocate_pairs(int(n * (num.kappa * num.eta + 1) * PAIR_SLACK) + 16)

    def allocate_pairs(self, capacity: int) -> None:
        self.pairs = ks.new_pairs(self.lf.x.size, capacity, shares=self.scheme.energy)

    def advance(self, dt: float, nsteps: int, t=0.0, t_out=0.0, cfl=None):
        """`nsteps` steps of dt, or with `cfl` adaptive steps from t up to t_out (at most
        nsteps). Returns (steps, status, particle, t); the lengths of the steps taken go to
        dt_log."""
        total = 0
        while True:
            dt_log = np.zeros(nsteps - total)
            segment = ks.Segment(
                float(t), float(t_out), float(self.dt_prev), float(dt), int(nsteps - total),
                float(cfl or 0.0), dt_log,
            )  # fmt: skip
            steps, status, bad, t, dt_prev = kernels.advance(
                self.lf, self.stage, self.fixed, self.work, self.pairs, self.bodies,
                self.params, self.switches, segment,
            )  # fmt: skip
            total += steps
            self.dt_prev = dt_prev
            self.dt_log.append(dt_log[:steps])
            if status != kernels.STATUS_PAIRS_FULL:
                return total, status, bad, t
            self.allocate_pairs(2 * self.pairs.j.size)

    def synchronised(self) -> dict:
        """The state k (x, u, rho, h, p and e) from the half step, as in eq. (19c)."""
        return self.scheme.synchronised(self.lf, self.stage, self.fixed, self.dt_prev)

    @property
    def checked(self) -> dict:
        """x and the predicted rho, u, h: the state the kernel's stability guard checked."""
        stage = self.stage
        return {"x": self.lf.x, "rho": stage.rho, "u": stage.u, "h": stage.h}

    @property
    def energy_leapfrog(self) -> float | None:
        """sum m (u^2/2 + e) of the half-step state (the energy equation's invariant)."""
        if not self.scheme.energy:
            return None
        lf = self.lf
        return float(np.sum(self.fixed.mass * (0.5 * lf.u_half**2 + lf.e_half)))
