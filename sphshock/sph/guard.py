"""The stability guard's records: the diagnostics of a synchronised state and the failure of
a run (a particle that breaks a criterion of `kernels.check_particle`, or momentum and energy
that stop being conserved), as `solver.run` records them."""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from sphshock.scene import Scene
from sphshock.thermo import eos

from . import kernels


@dataclass
class Diagnostics:
    """Conserved and bounded quantities of one synchronised state."""

    time: float
    step: int
    momentum: float
    mass: float
    energy: float
    rho_min: float
    rho_max: float
    h_min: float
    h_max: float
    # with the energy equation: sum m (u^2/2 + e) of the half-step state, which the
    # compatible update (kernels.riemann) conserves to round-off
    energy_leapfrog: float = math.nan


def diagnostics(state: dict, particles, t: float, step: int, leapfrog=None) -> Diagnostics:
    """Momentum, mass and energy: kinetic plus the paper model's elastic energy, or with the
    energy equation kinetic plus internal, sum m (u^2/2 + e); then also the half-step
    state's energy (of `leapfrog`, the run's state)."""
    m = particles.mass
    if "e" in state:
        internal = state["e"]
    else:
        internal = eos.specific_energy(state["rho"], particles.rho0, particles.Ca)
    energy = np.sum(m * (0.5 * state["u"] ** 2 + internal))
    return Diagnostics(
        time=t,
        step=step,
        momentum=float(np.sum(m * state["u"])),
        mass=float(np.sum(m)),
        energy=float(energy),
        rho_min=float(state["rho"].min()),
        rho_max=float(state["rho"].max()),
        h_min=float(state["h"].min()),
        h_max=float(state["h"].max()),
        energy_leapfrog=(
            leapfrog.energy_leapfrog
            if leapfrog is not None and leapfrog.energy_leapfrog is not None
            else math.nan
        ),
    )


def step_failure(status, bad, arrays: dict, particles, scene: Scene, t, step) -> dict:
    """The failure record of particle `bad` breaking criterion `status`; `arrays` holds the
    state's x, rho, u and h (`RunState.checked`, or a synchronised state)."""
    quantity = kernels.STATUS_NAMES[status]
    values = {k: arrays[k][bad] for k in ("x", "rho", "u", "h")}
    material = scene.material_names[particles.material[bad]]
    detail = ", ".join(f"{k} = {v:.6g}" for k, v in values.items())
    message = (
        f"unstable at t = {t:.6g} (step {step}): {quantity} at particle {bad} "
        f"(material {material}; {detail}); outputs up to the last good output time kept"
    )
    return {
        "status": "unstable",
        "time": float(t),
        "step": int(step),
        "particle": int(bad),
        "criterion": quantity,
        "message": message,
    }


def state_failure(snapshot: dict, particles, scene: Scene, t, step) -> dict | None:
    """The criteria of `kernels.check_particle` on a synchronised state, in NumPy.

    The first particle (in index order) that breaks one, with the first criterion it breaks
    in the kernel's order: finite x, rho, u, h; rho > 0; h > 0; x_i > x_(i-1).
    """
    x, rho, u, h = (snapshot[k] for k in ("x", "rho", "u", "h"))
    checks = [
        (
            kernels.STATUS_NONFINITE,
            ~(np.isfinite(x) & np.isfinite(rho) & np.isfinite(u) & np.isfinite(h)),
        ),
        (kernels.STATUS_RHO, ~(rho > 0.0)),
        (kernels.STATUS_H, ~(h > 0.0)),
        (kernels.STATUS_ORDER, np.concatenate([[False], ~(x[1:] > x[:-1])])),
    ]
    broken = np.logical_or.reduce([bad for _, bad in checks])
    if not broken.any():
        return None
    bad = int(np.argmax(broken))
    status = next(code for code, where in checks if where[bad])
    return step_failure(status, bad, snapshot, particles, scene, t, step)


def conservation_failure(first: Diagnostics, now: Diagnostics, scene: Scene) -> dict | None:
    """Momentum must stay at round-off, and energy may only be dissipated.

    Momentum drift is measured against |J(0)|, or against the impact momentum
    scale sum m |u| when J(0) = 0; energy against E(0) (or that same scale).
    """
    num = scene.numerics
    scale = first.mass * max(abs(layer.u) for layer in scene.layers) or 1.0
    drift = abs(now.momentum - first.momentum) / (abs(first.momentum) or scale)
    rise = (now.energy - first.energy) / (abs(first.energy) or scale)
    if not (math.isfinite(drift) and math.isfinite(rise)):
        criterion = "momentum or mechanical energy not finite"
    elif drift > num.momentum_tolerance:
        criterion = f"momentum drift {drift:.3g} above numerics.momentum_tolerance"
    elif rise > num.energy_tolerance:
        criterion = f"mechanical energy rose by {rise:.3g} of E(0), above numerics.energy_tolerance"
    else:
        return None
    return {
        "status": "unstable",
        "time": now.time,
        "step": now.step,
        "particle": -1,
        "criterion": criterion,
        "message": f"unstable at t = {now.time:.6g} (step {now.step}): {criterion}; "
        "outputs up to the last good output time kept",
    }
