"""Exact references of scenes with real equations of state (issue 20).

A scene whose materials are gases (ideal or stiffened: `gas_riemann`) or Mie-Grueneisen
solids (`impedance`) starts as constant layers. Each contact of two layers is a Riemann
problem; each free edge a Riemann problem with vacuum (a solid at p = 0 sends nothing; a
gas under pressure expands into vacuum, its head at u -+ c). `RealSolution` superposes
these fans and is exact until two of them meet (`valid_until`), in the scene's own units
(the solvers work in any consistent units).

`plan_lines` prints the wave pattern for `sphshock plan`: per contact the star state and
the two waves, and for a solid flyer on a stack of solids the first shock through each
layer (`impedance.impact_chain`, which follows the transmitted shocks past that time).
Fans of solids (isentropic releases) are not sampled: `sample` gives NaN inside them.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from .base import CavitationError, RealMaterialError
from .gas_riemann import GasState, gas_riemann
from .impedance import Solid, SolidState, impact_chain, solid_riemann

GASES = ("ideal_gas", "stiffened_gas")


def supported(scene) -> bool:
    """True when every material is a gas or every material a Mie-Grueneisen solid."""
    kinds = {m.eos for m in scene.materials.values()}
    return kinds <= set(GASES) or kinds == {"mie_gruneisen"}


def _solid(scene, name: str) -> Solid:
    m = scene.materials[name]
    return Solid(m.rho0, m.C0, m.s, m.Gamma0, name)


def layer_state(scene, k: int):
    """The initial state of layer k: a GasState or a SolidState."""
    layer = scene.layers[k]
    m = scene.materials[layer.material]
    rho, p = scene.layer_density(k), scene.layer_pressure(k)
    if m.eos in GASES:
        return GasState(rho, layer.u, p, m.gamma, m.p_inf or 0.0)
    if m.eos == "mie_gruneisen":
        return SolidState(_solid(scene, layer.material), rho, m.energy(rho, p), layer.u)
    raise RealMaterialError(f"materials.{layer.material}: no exact reference for eos {m.eos} here")


@dataclass(frozen=True)
class Fan:
    """The waves of one Riemann problem at x0 (t = 0): sampled in xi = (x - x0)/t."""

    x0: float
    left_speed: float  # the slowest wave's speed (its head or tail, whichever is lower)
    right_speed: float
    solution: object
    gas: bool
    left_edge: bool = False  # a free edge: material only on the right
    right_edge: bool = False

    def sample(self, xi: np.ndarray) -> dict:
        if self.solution is None:  # no wave: the fan is empty
            return {k: np.full(xi.shape, np.nan) for k in ("rho", "u", "p", "e")}
        if self.gas and not (self.left_edge or self.right_edge):
            return self.solution.sample(xi)
        out = {k: np.full(xi.shape, np.nan) for k in ("rho", "u", "p", "e")}
        if self.gas:  # gas into vacuum: only the undisturbed side is sampled
            return out
        sol = self.solution
        for side, state, star, wave in (
            ("left", sol.left, sol.left_star, sol.left_wave),
            ("right", sol.right, sol.right_star, sol.right_wave),
        ):
            if state is None:
                continue
            on = xi < sol.u_star if side == "left" else xi >= sol.u_star
            lo, hi = sorted((wave.head, wave.tail))
            outside = on & ((xi < lo) if side == "left" else (xi >= hi))
            inside = on & ((xi >= hi) if side == "left" else (xi < lo))
            for where, s in ((outside, state), (inside, star)):
                out["rho"][where], out["u"][where] = s.rho, s.u
                out["p"][where], out["e"][where] = s.p, s.e
        return out


@dataclass(frozen=True)
class RealSolution:
    fans: tuple
    states: tuple  # the initial state of each layer
    edges: tuple  # the layer edges at t = 0 (fans sit on them)
    valid_until: float

    def sample(self, x, t: float) -> dict:
        """rho, u, p, e at positions x and time t (NaN outside the material and in the
        fans of solids)."""
        x = np.asarray(x, dtype=float)
        out = {k: np.full(x.shape, np.nan) for k in ("rho", "u", "p", "e")}
        for k, state in enumerate(self.states):
            # the layer's undisturbed part, between the fans on its two edges
            lo = self.fans[k].x0 + self.fans[k].right_speed * t
            hi = self.fans[k + 1].x0 + self.fans[k + 1].left_speed * t
            on = (x >= lo) & (x < hi)
            out["rho"][on], out["u"][on], out["p"][on] = state.rho, state.u, state.p
            out["e"][on] = state.e
        for fan in self.fans:
            if t <= 0:
                continue
            on = (x >= fan.x0 + fan.left_speed * t) & (x < fan.x0 + fan.right_speed * t)
            values = fan.sample((x[on] - fan.x0) / t)
            for key in out:
                out[key][on] = values[key]
        return out


def _gas_edge(state: GasState, side: str) -> tuple[float, float]:
    """The speeds bounding a gas expanding into vacuum on `side` of it."""
    if state.p <= 0.0 and state.p_inf == 0.0:
        return state.u, state.u
    c = state.c
    escape = 2.0 * c / (state.gamma - 1.0)
    if side == "right":  # vacuum on the right: the head runs into the gas at u - c
        return state.u - c, state.u + escape
    return state.u - escape, state.u + c


def _fan(x0, left, right) -> Fan:
    if left is not None and right is not None and (left.u, left.p) == (right.u, right.p):
        # two layers at one velocity and pressure: a contact that sends no wave
        return Fan(x0, left.u, left.u, None, isinstance(left, GasState))
    if isinstance(left or right, GasState):
        if left is None or right is None:
            state = left if right is None else right
            lo, hi = _gas_edge(state, "right" if right is None else "left")
            return Fan(x0, lo, hi, None, True, left is None, right is None)
        sol = gas_riemann(left, right)
        lw, rw = sol.left_wave, sol.right_wave
        return Fan(x0, min(lw.head, lw.tail), max(rw.head, rw.tail), sol, True)
    sol = solid_riemann(left, right)
    speeds = [w for w in (sol.left_wave, sol.right_wave) if w is not None]
    lo = min(min(w.head, w.tail) for w in speeds)
    hi = max(max(w.head, w.tail) for w in speeds)
    if left is None and sol.p_star == 0.0 and right.p == 0.0:  # a free solid at rest: none
        lo = hi = right.u
    if right is None and sol.p_star == 0.0 and left.p == 0.0:
        lo = hi = left.u
    return Fan(x0, lo, hi, sol, False, left is None, right is None)


def real_solution(scene) -> RealSolution:
    """The superposed Riemann fans of a scene's contacts and free edges (module text)."""
    if not supported(scene):
        raise RealMaterialError(
            f"scene {scene.name}: exact references are built for all-gas or all-Mie-Grueneisen "
            "scenes only"
        )
    states = tuple(layer_state(scene, k) for k in range(len(scene.layers)))
    for k in range(1, len(scene.layers)):
        if scene.layers[k].x[0] > scene.layers[k - 1].x[1] + 1e-12:
            raise RealMaterialError(
                f"scene {scene.name}: layers.{k}: gaps have no exact reference here; close the gap"
            )
    edges = [scene.layers[0].x[0]] + [layer.x[1] for layer in scene.layers]
    fans = [_fan(edges[0], None, states[0])]
    for k in range(1, len(states)):
        fans.append(_fan(edges[k], states[k - 1], states[k]))
    fans.append(_fan(edges[-1], states[-1], None))
    valid = math.inf
    for a, b in zip(fans[:-1], fans[1:]):
        closing = a.right_speed - b.left_speed
        if closing > 0:
            valid = min(valid, (b.x0 - a.x0) / closing)
    return RealSolution(tuple(fans), states, tuple(edges), valid)


def plan_lines(scene, label) -> list[str]:
    """The predicted wave pattern of a real-material scene, in its units (`label(kind)`)."""
    lines = []
    for k, m in scene.materials.items():
        params = ", ".join(
            f"{f} = {getattr(m, f):g}"
            for f in ("rho0", "C0", "s", "Gamma0", "gamma", "p_inf", "p0", "p_min")
            + ("A", "B", "E0", "a", "b", "alpha", "beta", "E_iv", "E_cv")
            if getattr(m, f) is not None
        )
        src = f"; {m.source}" if m.source else ""
        lines.append(f"  {k}: {m.eos} ({params}){src}")
    if not supported(scene):
        lines.append(
            "  no exact wave pattern for these equations of state (fans are built for all-gas or "
            "all-Mie-Grueneisen scenes); `sphshock exact` gives the Godunov reference"
        )
        return lines

    def q(value: float, kind: str, digits: int = 6) -> str:
        unit = label(kind)
        return f"{value:.{digits}g}" + (f" {unit}" if unit else "")

    try:
        sol = real_solution(scene)
    except (CavitationError, RealMaterialError) as err:
        return [*lines, f"  no exact wave pattern: {err}"]
    for k, fan in enumerate(sol.fans[1:-1], start=1):
        s = fan.solution
        a, b = scene.layers[k - 1].material, scene.layers[k].material
        if s is None:
            lines.append(f"  contact {a}|{b} at x = {q(fan.x0, 'length')}: in equilibrium, no wave")
            continue
        lw, rw = s.left_wave, s.right_wave
        if fan.gas:
            rl, rr = s.rho_star_left, s.rho_star_right
        else:
            rl, rr = s.left_star.rho, s.right_star.rho
        waves = [
            f"{side} {w.kind} "
            + (
                f"at {q(w.head, 'velocity', 5)}"
                if w.kind == "shock"
                else f"from {w.head:.5g} to {q(w.tail, 'velocity', 5)}"
            )
            for side, w in (("left", lw), ("right", rw))
        ]
        lines.append(
            f"  contact {a}|{b} at x = {q(fan.x0, 'length')}: p* = {q(s.p_star, 'pressure')}, "
            f"u* = {q(s.u_star, 'velocity')}, rho* = {rl:.6g} | {q(rr, 'density')}; "
            + ", ".join(waves)
        )
    lines.append(f"  exact until t = {q(sol.valid_until, 'time')} (two fans meet)")
    solids = {m.eos for m in scene.materials.values()} == {"mie_gruneisen"}
    if solids and len(scene.layers) > 2 and scene.layers[0].u > 0:
        flyer = _solid(scene, scene.layers[0].material)
        stack = [_solid(scene, layer.material) for layer in scene.layers[1:]]
        try:
            chain = impact_chain(flyer, scene.layers[0].u, stack)
        except (CavitationError, ValueError) as err:
            return [*lines, f"  no impact chain: {err}"]
        for r in chain.interfaces:
            lines.append(
                f"  first shock at {r.name}: transmitted {q(r.transmitted_stress, 'pressure')}, "
                f"reflected {r.reflected}"
            )
    return lines


def real_exact_dataset(scene, t: float, n_points: int = 2001, per_length: int = 400):
    """The exact solution of a real-material scene at time t as an xarray Dataset (x, rho,
    u, p, e on n_points over the material, with the scene's units): the superposed fans
    while they are exact (t <= valid_until), else `godunov_real.real_reference` with
    `per_length` cells per unit length and its self-convergence estimate."""
    import xarray as xr

    from sphshock.io import file_attributes
    from sphshock.scene.quantities import unit_system

    from .godunov_real import real_reference, self_convergence

    sol = real_solution(scene) if supported(scene) else None
    if sol is not None and t <= sol.valid_until:
        lo = min(fan.x0 + fan.left_speed * t for fan in sol.fans)
        hi = max(fan.x0 + fan.right_speed * t for fan in sol.fans)
        x = np.linspace(lo, hi, n_points)
        values = sol.sample(x, t)
        kind, note = "exact", f"superposed Riemann fans, exact until t = {sol.valid_until:.6g}"
    else:
        ref = real_reference(scene, [t], per_length)
        state = ref.states[0]
        x = state["x"]
        values = {k: state[k] for k in ("rho", "u", "p", "e")}
        conv = self_convergence(scene, t, per_length)
        kind = "reference"
        note = (
            f"Lagrangian Godunov reference, {ref.cells} cells (two-shock acoustic faces); L1 "
            f"against half the cells: p {conv['p']:.3g}, u {conv['u']:.3g} of their maxima"
        )
    system = unit_system(scene.units)
    label = system.label if system else (lambda kind: "1")
    kinds = {"x": "length", "rho": "density", "u": "velocity", "p": "pressure"}
    kinds["e"] = "specific_energy"
    data = {k: ("point", values[k], {"units": label(kinds[k])}) for k in ("rho", "u", "p", "e")}
    ds = xr.Dataset(data, coords={"x": ("point", x, {"units": label("length")})})
    for name, long_name in (
        ("x", "position"),
        ("rho", "density"),
        ("u", "velocity"),
        ("p", "pressure"),
        ("e", "specific internal energy"),
    ):
        ds[name].attrs["long_name"] = f"{long_name} ({kind})"
    ds.attrs.update(
        file_attributes(
            f"exact solution of scene {scene.name} at t = {t:g}", note, "sphshock exact"
        )
    )
    ds.attrs.update({"scene": scene.to_yaml(), "time": t, "solution": kind, "note": note})
    return ds
