"""What a run will hold in memory and how many steps it will take, before it allocates.

`run_estimate(scene, plan)` counts the arrays of a run from the named groups of
`kernels.state` (the fields of `Fixed`, `Leapfrog`, `Stage`, `Work`, `Pairs`, and `Bodies`
of a total-Lagrangian run), sized by the particles of the scene's layers, the pair buffers
at their first size n (kappa eta + 1) PAIR_SLACK (`run_state`), the initial particles, the
stored output states and the run's Dataset built from them, and the log of every step's
length. `check_run(scene, plan)` refuses a run whose arrays do not fit in the memory the
machine has (`checks.check_memory`), or whose step count cannot finish (more than
MAX_STEPS), in one line naming the setting to lower: an `InputError`, exit status 2.

The same counts, taken of a run's arrays as allocated (`run_array_bytes`), are the run's
own memory in its output (`run_array_mb`).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from sphshock.checks import RunTooLarge, check_memory, format_bytes

from .kernels import state as ks
from .run_state import PAIR_SLACK

FLOAT = 8  # bytes of a float64 and of an int64
# More steps than this cannot finish in any time a run is given (at 10 ns per
# particle-step, 1e8 steps of 1000 particles are twelve days).
MAX_STEPS = 10**8
# the fields of a group that exist only with the energy equation (else length 0)
ENERGY_FIELDS = {
    "Fixed": ("eos_kind", "eos_params"),
    "Leapfrog": ("e_half", "de_prev"),
    "Stage": ("e", "de"),
    "Pairs": ("share_i", "share_j"),
}
# the fields of Pairs with one entry per pair; `start` has n + 1
PAIR_FIELDS = tuple(f for f in ks.Pairs._fields if f != "start")


@dataclass(frozen=True)
class RunEstimate:
    """The particles, steps and bytes of a run before it runs (see the module)."""

    particles: int
    steps: int
    dt: float
    bytes_by_part: dict

    @property
    def bytes(self) -> int:
        return sum(self.bytes_by_part.values())

    @property
    def held_bytes(self) -> int:
        """The bytes of the run's own arrays at its end (what `run_array_bytes` measures):
        without the Dataset made of the outputs and the step log's concatenation."""
        copies = (self.bytes_by_part["outputs"] + self.bytes_by_part["step log"]) // 2
        return self.bytes - copies

    def summary(self) -> str:
        parts = ", ".join(f"{k} {format_bytes(v)}" for k, v in self.bytes_by_part.items())
        return f"{format_bytes(self.bytes)} ({parts})"


def output_state_fields(energy: bool) -> int:
    """The arrays of one stored state (`schemes.synchronised`): x, u, rho, h, p (and e)."""
    return 5 + int(energy)


def group_floats(group, energy: bool) -> int:
    """Per-particle arrays of one named group of `kernels.state` (eos_params counts its
    N_PARAMS columns)."""
    name = group.__name__
    fields = [f for f in group._fields if energy or f not in ENERGY_FIELDS.get(name, ())]
    width = {"eos_params": ks.N_PARAMS}
    return sum(width.get(f, 1) for f in fields)


def run_estimate(scene, plan=None) -> RunEstimate:
    """The particles, steps and bytes of a run of `scene` (see the module); `plan` the
    effects plan (default: the scene's)."""
    from .effects import plan_effects
    from .schemes import scheme_for
    from .solver import output_schedule

    plan = plan or plan_effects(scene)
    scheme = scheme_for(scene.numerics, plan)
    energy, bodies = bool(scheme.energy), bool(scheme.total_lagrangian)
    n = sum(i1 - i0 for i0, i1 in scene.layer_index_ranges())
    num = scene.numerics
    capacity = int(n * (num.kappa * num.eta + 1) * PAIR_SLACK) + 16
    per_particle = sum(group_floats(g, energy) for g in (ks.Fixed, ks.Leapfrog, ks.Stage, ks.Work))
    pair_fields = len([f for f in PAIR_FIELDS if energy or f not in ENERGY_FIELDS["Pairs"]])
    times = output_schedule(scene)
    dt = scene.time_step()
    steps = sum(max(0, math.ceil((b - a) / dt - 1e-9)) for a, b in zip([0.0, *times], times))
    parts = {
        "particles": FLOAT * n * (9 + int(energy)),  # `solver.Particles`
        "state": FLOAT * n * per_particle,
        "pairs": FLOAT * ((n + 1) + capacity * pair_fields),
        # the stored states, then the Dataset of them (`output.run_dataset`)
        "outputs": 2 * FLOAT * n * len(times) * output_state_fields(energy),
        "step log": 2 * FLOAT * steps,  # each step's dt, then the run's dt_history
    }
    if bodies:  # the fixed pairs (about as many as the pairs) and per-particle data
        parts["bodies"] = FLOAT * (4 * n + 3 * capacity)
    return RunEstimate(n, steps, dt, parts)


def check_run(scene, plan=None, what: str = "run") -> RunEstimate:
    """The estimate of a run of `scene`, or `RunTooLarge` (one line: what it needs, what the
    machine has, the setting to lower) if its arrays do not fit or its steps cannot end."""
    est = run_estimate(scene, plan)
    largest = max(est.bytes_by_part, key=est.bytes_by_part.get)
    check_memory(
        est.bytes,
        f"scene {scene.name!r}: a {what} of {est.particles} particles and {est.steps:.3g} steps",
        "raise numerics.dt (or numerics.cfl) or lower t_end"
        if largest == "step log"
        else "lower n_per_length (or the output_times, numerics.kappa)",
    )
    if est.steps > MAX_STEPS:
        limit = scene.cfl_limit()
        raise RunTooLarge(
            f"scene {scene.name!r}: dt = {est.dt:.3g} takes {est.steps:.3g} steps to t_end = "
            f"{scene.t_end:g}, more than {MAX_STEPS:.0e} that could finish (the CFL limit "
            f"(20) is {limit:.3g}); raise numerics.dt or numerics.cfl, or lower n_per_length "
            "or t_end"
        )
    return est


def run_array_bytes(state, outputs=(), history=None, particles=None) -> int:
    """The bytes of a run's arrays as allocated: every array of the named groups of its
    `RunState` (the pair buffers at their present size, which is their largest: they only
    grow), the stored output states, the step log, the initial `particles`."""
    total = 0
    if particles is not None:
        total += sum(
            getattr(particles, f).nbytes
            for f in particles.__dataclass_fields__
            if isinstance(getattr(particles, f), np.ndarray)
        )
    for group in (state.fixed, state.lf, state.stage, state.work, state.pairs, state.bodies):
        total += sum(a.nbytes for a in group if isinstance(a, np.ndarray))
    for snapshot in outputs:
        total += sum(a.nbytes for a in snapshot.values() if isinstance(a, np.ndarray))
    if history is not None:
        total += history.nbytes
    return total
