"""Runs of built-in scenes, cached per test session, and the measures several test files
take of them."""

import functools

import numpy as np

from sphshock.analysis import plateau_errors as errors
from sphshock.scene import load_scene
from sphshock.sph import output
from sphshock.sph.effects import plan_effects
from sphshock.sph.solver import run


@functools.cache
def cached_run(name: str, *overrides: str):
    scene = load_scene(name, list(overrides))
    return run(scene, plan_effects(scene), progress=False)


def state_at(result, t):
    return result.states[result.times.index(t)]


def contact_spread(result, t, particles, quantity):
    state = state_at(result, t)
    values = state[quantity][particles]
    return values.max() - values.min()


def first_plateau_means(result, t=0.1, margin_h=4.0):
    """Mean rho and p over the interior of the first shocked plateau at t = 0.1.

    gamma and alpha are one material, so the gamma|alpha contact bounds nothing
    in the exact solution: the plateau runs from the reflected to the transmitted
    shock, less margin_h smoothing lengths at each end.
    """
    from sphshock.exact.solution import exact_solution

    solution = exact_solution(result.scene, t)
    shocked = [
        pl
        for pl in solution.plateaus
        if pl.kind == "plateau"
        and pl.disturbed
        and pl.material in ("gamma", "alpha")
        and pl.x_left < 0.6
    ]
    assert {pl.right_wave for pl in shocked} == {"contact", "shock"}
    x_left, x_right = shocked[0].x_left, shocked[-1].x_right
    state = state_at(result, t)
    margin = margin_h * np.median(state["h"][(state["x"] > x_left) & (state["x"] < x_right)])
    inside = (state["x"] > x_left + margin) & (state["x"] < x_right - margin)
    assert inside.sum() > 30
    return state["rho"][inside].mean(), state["p"][inside].mean(), shocked[0]


def table(result, times=None, n_cells=2000):
    return errors.error_table(
        output.run_dataset(result), times=times, n_cells=n_cells
    ).to_dataframe()


def row(frame, t, label):
    """The error-table row at time t whose label starts with `label`."""
    hit = frame[(abs(frame.time - t) < 1e-9) & frame.label.str.startswith(label)]
    assert len(hit) == 1, (t, label, list(frame.label[abs(frame.time - t) < 1e-9]))
    return hit.iloc[0]


def conserves(result, momentum=1e-13):
    """Momentum to round-off, and the mechanical energy never above any earlier value."""
    samples = sorted(result.output_diagnostics + result.history, key=lambda d: d.time)
    first = samples[0]
    scale = abs(first.momentum) or first.mass * max(abs(la.u) for la in result.scene.layers)
    drift = max(abs(d.momentum - first.momentum) for d in samples) / scale
    energy = np.array([d.energy for d in samples])
    rise = np.max(np.diff(energy)) / energy[0]
    return drift <= momentum and rise <= 0.0, (drift, rise)
