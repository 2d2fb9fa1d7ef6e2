"""A smooth acoustic pulse in one barotropic material: the order of accuracy of a scheme
where nothing is discontinuous.

The right-going simple wave of linear acoustics, u = A g(x - c t), p = Z u and rho = 1 + p
(rho0 = Ca = 1: c = Z = 1, eqs. 3 and 8), g a Gaussian of width 0.1, A = 1e-5:
the pulse's own nonlinear steepening moves it by about A t, which at A = 1e-3 read 4e-4 of
L1 at t = 0.5 by itself (the error of n_l 400) and stalled the order beyond. The L1 error
of u falls as h^2 for a second-order scheme and as h for a first-order one; a limiter that
clips the pulse's extremum shows as an order between.
"""

import numpy as np

from sphshock.scene import Scene, scene_from_dict
from sphshock.sph import solver
from sphshock.sph.effects import plan_effects

AMPLITUDE = 1e-5  # u at the peak, in units of c
CENTRE, WIDTH = 1.0, 0.1  # of the pulse at t = 0
LENGTH = 3.0  # the material's extent, [0, LENGTH]: the free ends stay out of reach


def pulse_scene(n_per_length: int, numerics: dict, t_end: float = 0.5) -> Scene:
    return scene_from_dict(
        {
            "name": "acoustic-pulse",
            "description": "A smooth right-going acoustic pulse in one material",
            "materials": {"a": {"rho0": 1.0, "Ca": 1.0}},
            "layers": [{"material": "a", "x": [0.0, LENGTH]}],
            "n_per_length": n_per_length,
            "t_end": t_end,
            "numerics": numerics,
        }
    )


def exact_u(x, t: float) -> np.ndarray:
    return AMPLITUDE * np.exp(-(((np.asarray(x) - CENTRE - t) / WIDTH) ** 2))


def run_pulse(n_per_length: int, numerics: dict, t_end: float = 0.5):
    """The pulse run to t_end: particles on the scene's lattice with the wave's u and rho
    (and m = rho dx, so that the summed and the continuity density agree)."""
    scene = pulse_scene(n_per_length, numerics, t_end)
    particles = solver.make_particles(scene)
    particles.u = exact_u(particles.x, 0.0)
    particles.rho = 1.0 + particles.u  # rho0 + Ca p, p = Z u
    particles.mass = particles.rho / n_per_length
    return solver.run(scene, plan_effects(scene), progress=False, particles=particles)


def l1_error(result) -> float:
    """L1 of u against the exact pulse at the run's last time, over |x - x_peak| < 5 widths,
    relative to the amplitude (a particle stands for dx = 1/n_l)."""
    state, t = result.states[-1], result.times[-1]
    near = np.abs(state["x"] - CENTRE - t) < 5 * WIDTH
    error = np.abs(state["u"] - exact_u(state["x"], t))[near]
    return float(error.sum() / result.scene.n_per_length / AMPLITUDE)
