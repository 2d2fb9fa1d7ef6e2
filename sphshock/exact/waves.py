"""The chained wave pattern of a layered scene: exact until a rarefaction fan meets anything."""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from sphshock.scene import Scene

from .base import (
    DEFAULT_MIN_DENSITY_FRACTION,
    ZERO_STRENGTH,
    CavitationError,
    ExactSolutionError,
    as_scene,
    physics_key,
)
from .riemann import MaterialState, RiemannSolution, Wave, riemann


@dataclass(frozen=True)
class _Front:
    kind: str  # "shock", "contact", "free surface", "rarefaction head"/"... tail"
    x0: float
    t0: float
    speed: float
    family: str = ""  # "left"/"right" for waves

    def x(self, t: float) -> float:
        return self.x0 + self.speed * (t - self.t0)


@dataclass(frozen=True)
class _Region:
    id: int
    kind: str  # "vacuum", "plateau" or "fan"
    material: str | None = None
    layer: int = -1
    rho: float = np.nan
    u: float = np.nan
    p: float = np.nan
    family: str = ""  # fan: "left" (u - c = xi) or "right" (u + c = xi)
    x0: float = np.nan  # fan origin
    t0: float = np.nan
    rho_a: float = np.nan  # fan: the state ahead of its head
    u_a: float = np.nan


@dataclass(frozen=True)
class Plateau:
    """A region of the exact solution at one time.

    region: a stable id of the region; index: its position from the left at this time.
    layer: the index of the initial layer whose material fills it.
    x_left, x_right: its extent [x_left, x_right) at this time.
    left_wave, right_wave: what bounds it ("shock", "contact", "free surface",
    "rarefaction head", "rarefaction tail"; for the reference "wave").
    kind: "plateau" (constant state) or "fan" (rho, u, p NaN; see the sampler).
    disturbed: the state differs from the layer's initial one (a wave has passed).
    """

    region: int
    index: int
    material: str
    layer: int
    x_left: float
    x_right: float
    rho: float
    u: float
    p: float
    left_wave: str
    right_wave: str
    kind: str = "plateau"
    disturbed: bool = True


@dataclass
class _Epoch:
    t: float
    fronts: list
    regions: list


class WavePattern:
    """The chained exact solution of a layered scene (built by `wave_pattern`).

    valid_until: the first time the chain stops being exact (a rarefaction fan meets
    another wave, an interface or a free surface; or cavitation); inf if never.
    reason: why it stops. events: a log of the interactions that were solved.
    impact_pressure: the largest |p*| of the Riemann problems at t = 0, or of the first
    impact if it comes later (a flyer crossing a gap): the scale of p.
    """

    def __init__(
        self,
        scene: Scene,
        epochs: list,
        valid_until: float,
        reason: str,
        events: list,
        impact_pressure: float,
    ):
        self.scene = scene
        self.epochs = epochs
        self.valid_until = valid_until
        self.reason = reason
        self.events = events
        self.impact_pressure = impact_pressure

    def _epoch(self, t: float) -> _Epoch:
        if t < 0:
            raise ValueError(f"t = {t} < 0")
        if t > self.valid_until * (1 + 1e-12):
            raise ValueError(
                f"the chained solution of scene {self.scene.name!r} is exact only "
                f"until t = {self.valid_until:.6g} ({self.reason}); t = {t} is "
                "later: use exact_solution (it switches to the reference)"
            )
        times = [e.t for e in self.epochs]
        return self.epochs[int(np.searchsorted(times, t, side="right")) - 1]

    def _front_positions(self, epoch: _Epoch, t: float) -> np.ndarray:
        return np.maximum.accumulate(np.array([f.x(t) for f in epoch.fronts]))

    def plateaus(self, t: float, include_fans: bool = False) -> list[Plateau]:
        epoch = self._epoch(t)
        xf = self._front_positions(epoch, t)
        out = []
        for j, reg in enumerate(epoch.regions):
            if reg.kind == "vacuum" or (reg.kind == "fan" and not include_fans):
                continue
            xa, xb = xf[j - 1], xf[j]
            if not xb > xa:
                continue
            layer = self.scene.layers[reg.layer]
            disturbed = (
                reg.kind == "fan"
                or abs(reg.p) > ZERO_STRENGTH
                or abs(reg.u - layer.u) > ZERO_STRENGTH * max(1.0, abs(layer.u))
            )
            out.append(
                Plateau(
                    reg.id,
                    len(out),
                    reg.material,
                    reg.layer,
                    float(xa),
                    float(xb),
                    reg.rho,
                    reg.u,
                    reg.p,
                    epoch.fronts[j - 1].kind,
                    epoch.fronts[j].kind,
                    reg.kind,
                    bool(disturbed),
                )
            )
        return out

    def fronts(self, t: float) -> list[dict]:
        """The fronts at time t: kind, family, x, speed, and the regions on each side."""
        epoch = self._epoch(t)
        xf = self._front_positions(epoch, t)
        return [
            {
                "kind": f.kind,
                "family": f.family,
                "x": float(x),
                "speed": f.speed,
                "left": epoch.regions[j],
                "right": epoch.regions[j + 1],
            }
            for j, (f, x) in enumerate(zip(epoch.fronts, xf))
        ]

    def contacts(self, t: float) -> list[dict]:
        return [
            _contact_record(fr["x"], fr["left"], fr["right"])
            for fr in self.fronts(t)
            if fr["kind"] == "contact"
        ]

    def shocks(self, t: float) -> list[dict]:
        out = []
        for fr in self.fronts(t):
            if fr["kind"] != "shock":
                continue
            up, down = (
                (fr["left"], fr["right"]) if fr["family"] == "left" else (fr["right"], fr["left"])
            )
            out.append(
                {
                    "x": fr["x"],
                    "family": fr["family"],
                    "speed": fr["speed"],
                    "layer": up.layer,
                    "material": up.material,
                    "rho_left": fr["left"].rho,
                    "rho_right": fr["right"].rho,
                    "p_left": fr["left"].p,
                    "p_right": fr["right"].p,
                    "upstream_rho": up.rho,
                    "downstream_rho": down.rho,
                }
            )
        return out

    def sample(self, x, t: float, layer=None) -> dict:
        """rho, u, p and material index (-1: vacuum) at positions x and time t.

        With `layer` (the initial layer index of each point), each point is sampled inside
        the current extent of its own layer (clamped to it), so a point that the approximate
        solution has put just across an interface is compared with its own material.
        """
        epoch = self._epoch(t)
        x = np.asarray(x, dtype=float)
        xf = self._front_positions(epoch, t)
        idx = np.searchsorted(xf, x, side="right")
        if layer is not None:
            layer = np.broadcast_to(np.asarray(layer), x.shape)
            reg_layer = np.array([r.layer for r in epoch.regions])
            lo = np.full(len(self.scene.layers), -1)
            hi = np.full(len(self.scene.layers), -1)
            for j, k in enumerate(reg_layer):
                if k >= 0:
                    hi[k] = j
                    if lo[k] < 0:
                        lo[k] = j
            idx = np.clip(idx, lo[layer], hi[layer])
            xf_ext = np.concatenate(([-np.inf], xf, [np.inf]))
            x = np.clip(x, xf_ext[idx], xf_ext[idx + 1])
        return _sample_regions(self.scene, epoch.regions, idx, x, t)


def _contact_record(x, left: _Region, right: _Region) -> dict:
    return {
        "x": float(x),
        "left_layer": left.layer,
        "right_layer": right.layer,
        "left_material": left.material,
        "right_material": right.material,
        "p": 0.5 * (left.p + right.p),
        "u": 0.5 * (left.u + right.u),
        "rho_left": left.rho,
        "rho_right": right.rho,
    }


def _sample_regions(scene: Scene, regions: list, idx: np.ndarray, x: np.ndarray, t: float) -> dict:
    names = scene.material_names
    table = np.array(
        [[r.rho, r.u, r.p, names.index(r.material) if r.material else -1] for r in regions]
    )
    rho, u, p = (table[idx, j].copy() for j in range(3))
    material = table[idx, 3].astype(np.int32)
    for j, reg in enumerate(regions):
        if reg.kind != "fan":
            continue
        m = idx == j
        if not m.any():
            continue
        mat = scene.materials[reg.material]
        c = 1.0 / math.sqrt(mat.Ca)
        sign = -1.0 if reg.family == "left" else 1.0
        xi = (x[m] - reg.x0) / (t - reg.t0) if t > reg.t0 else np.full(m.sum(), reg.u_a)
        uf = xi - sign * c
        u[m] = uf
        rho[m] = reg.rho_a * np.exp(sign * (uf - reg.u_a) / c)
        p[m] = (rho[m] - mat.rho0) / mat.Ca
    return {"rho": rho, "u": u, "p": p, "material": material}


_PATTERN_CACHE: dict = {}


def wave_pattern(
    scene: Scene | str,
    *,
    max_events: int = 10000,
    horizon: float = 1e6,
    min_density_fraction: float = DEFAULT_MIN_DENSITY_FRACTION,
) -> WavePattern:
    """Chain Riemann problems through the layers of a scene (cached per scene).

    Start: constant layers (rho = rho0, p = 0, their u) bounded by contacts, free surfaces
    and vacuum gaps. Every time two neighbouring fronts meet, the regions between them have
    shrunk to a point: solve the Riemann problem between the states on the two outer sides
    (a contact between two layers moves with the material and stays a contact; a free
    surface against vacuum gives p* = 0; two free surfaces meeting close the gap). Shocks are
    straight lines in x-t; a rarefaction fan is a head and a tail line. The chain stops at
    the first meeting that involves a fan (`valid_until`), after `max_events` meetings, or
    at `horizon` (zero-strength waves are dropped, which leaves velocity mismatches below
    1e-12 c that would close a layer only after ~1e9 time units).
    """
    scene = as_scene(scene)
    key = (physics_key(scene), max_events, horizon, min_density_fraction)
    if key in _PATTERN_CACHE:
        return _PATTERN_CACHE[key]
    pattern = _build_pattern(scene, max_events, horizon, min_density_fraction)
    if len(_PATTERN_CACHE) > 64:
        _PATTERN_CACHE.clear()
    _PATTERN_CACHE[key] = pattern
    return pattern


def _build_pattern(scene: Scene, max_events: int, horizon: float, floor: float) -> WavePattern:
    ids = iter(range(1 << 60))
    vac = lambda: _Region(next(ids), "vacuum")  # noqa: E731
    regions, fronts = [vac()], []
    for k, layer in enumerate(scene.layers):
        x0, x1 = layer.x
        if fronts:
            prev_x1 = scene.layers[k - 1].x[1]
            if x0 > prev_x1 + 1e-6 / scene.n_per_length:
                fronts.append(_Front("free surface", prev_x1, 0.0, scene.layers[k - 1].u))
                regions.append(vac())
                fronts.append(_Front("free surface", x0, 0.0, layer.u))
            else:
                fronts.append(_Front("contact", x0, 0.0, 0.5 * (layer.u + scene.layers[k - 1].u)))
        else:
            fronts.append(_Front("free surface", x0, 0.0, layer.u))
        regions.append(
            _Region(
                next(ids),
                "plateau",
                layer.material,
                k,
                scene.materials[layer.material].rho0,
                layer.u,
                0.0,
            )
        )
    fronts.append(_Front("free surface", scene.layers[-1].x[1], 0.0, scene.layers[-1].u))
    regions.append(vac())

    events = []
    impact_pressure = 0.0
    # t = 0: every front is its own Riemann problem (trivial ones give the same front back)
    for j in range(len(fronts) - 1, -1, -1):
        f = fronts[j]
        sol, new_f, new_r = _resolve(scene, regions[j], regions[j + 1], f.x0, 0.0, ids, floor)
        impact_pressure = max(impact_pressure, abs(sol.p_star))
        fronts[j : j + 1] = new_f
        regions[j : j + 2] = new_r
        if len(new_f) > 1:
            events.append(
                {"t": 0.0, "x": f.x0, "what": f"impact at the {f.kind}: " + _describe(sol)}
            )
    epochs = [_Epoch(0.0, list(fronts), list(regions))]
    valid_until, reason = np.inf, "no fan ever meets another front"
    t_now = 0.0
    for _ in range(max_events):
        meet = np.full(len(fronts) - 1, np.inf)
        for j in range(len(fronts) - 1):
            a, b = fronts[j], fronts[j + 1]
            if a.speed > b.speed:
                gap = max(b.x(t_now) - a.x(t_now), 0.0)
                meet[j] = t_now + gap / (a.speed - b.speed)
        if not meet.size or not np.isfinite(meet.min()):
            break
        t_e = float(meet.min())
        if t_e > horizon:
            valid_until, reason = horizon, f"followed up to the horizon t = {horizon:g}"
            break
        pairs = np.flatnonzero(meet <= t_e + 1e-11 * max(1.0, t_e))
        clusters = []
        for j in pairs:
            if clusters and clusters[-1][1] == j:
                clusters[-1][1] = j + 1
            else:
                clusters.append([j, j + 1])
        fan_hit = [
            (i, j)
            for i, j in clusters
            if any(fronts[q].kind.startswith("rarefaction") for q in range(i, j + 1))
        ]
        if fan_hit:
            i, j = fan_hit[0]
            kinds = " and ".join(f"{fronts[q].kind}" for q in range(i, j + 1))
            valid_until = t_e
            reason = (
                f"a rarefaction fan interacts ({kinds} meet at x = "
                f"{fronts[i].x(t_e):.6g}, t = {t_e:.6g})"
            )
            break
        try:
            for i, j in reversed(clusters):
                inner = regions[i + 1 : j + 1]
                L, R = regions[i], regions[j + 1]
                _check_cluster(inner, L, R, t_e)
                x_e = float(np.mean([fronts[q].x(t_e) for q in range(i, j + 1)]))
                what = " and ".join(fronts[q].kind for q in range(i, j + 1))
                sol, new_f, new_r = _resolve(scene, L, R, x_e, t_e, ids, floor)
                if impact_pressure == 0.0:  # the first impact comes after a gap closes
                    impact_pressure = abs(sol.p_star)
                fronts[i : j + 1] = new_f
                regions[i : j + 2] = new_r
                events.append({"t": t_e, "x": x_e, "what": f"{what} meet: {_describe(sol)}"})
        except CavitationError as err:
            valid_until, reason = t_e, f"cavitation at t = {t_e:.6g}: {err}"
            break
        t_now = t_e
        epochs.append(_Epoch(t_e, list(fronts), list(regions)))
    else:
        valid_until, reason = t_now, f"stopped after {max_events} events"
    return WavePattern(scene, epochs, valid_until, reason, events, impact_pressure)


def _check_cluster(inner, L, R, t):
    layers = {r.layer for r in inner if r.kind != "vacuum"} | {L.layer, R.layer}
    n_vac = sum(r.kind == "vacuum" for r in inner)
    if L.kind == "vacuum" and R.kind == "vacuum":
        raise ExactSolutionError(f"t = {t:.6g}: a layer has shrunk to nothing")
    if len(layers - {-1}) > 2 or n_vac > 1 or (n_vac and L.layer == R.layer):
        raise ExactSolutionError(f"t = {t:.6g}: fronts meeting across more than one interface")


def _resolve(scene: Scene, L: _Region, R: _Region, x: float, t: float, ids, floor):
    """Riemann problem between regions L and R at (x, t): the new fronts and regions.

    Returns (solution, fronts, regions) with regions = [L, ..., R] (len(fronts) + 1).
    A zero-strength wave adds nothing: the outer region bounds the contact directly.
    """

    def state(reg):
        if reg.kind == "vacuum":
            return None
        mat = scene.materials[reg.material]
        return MaterialState(mat.rho0, mat.Ca, reg.rho, reg.u)

    sol = riemann(state(L), state(R), min_density_fraction=floor)
    left_part_f, left_part_r = [], []
    if L.kind != "vacuum":
        star = _Region(
            next(ids), "plateau", L.material, L.layer, sol.rho_star_left, sol.u_star, sol.p_star
        )
        left_part_f, left_part_r = _wave_fronts(sol.left_wave, L, star, x, t, ids)
    right_part_f, right_part_r = [], []
    if R.kind != "vacuum":
        star = _Region(
            next(ids), "plateau", R.material, R.layer, sol.rho_star_right, sol.u_star, sol.p_star
        )
        right_part_f, right_part_r = _wave_fronts(sol.right_wave, R, star, x, t, ids)
        right_part_f, right_part_r = right_part_f[::-1], right_part_r[::-1]
    # left_part_r = [L, ..., starL]; right_part_r = [starR, ..., R]
    if L.kind == "vacuum" or R.kind == "vacuum" or L.layer != R.layer:
        kind = "free surface" if (L.kind == "vacuum" or R.kind == "vacuum") else "contact"
        middle_f = [_Front(kind, x, t, sol.u_star)]
        lr = left_part_r if L.kind != "vacuum" else [L]
        rr = right_part_r if R.kind != "vacuum" else [R]
        return sol, left_part_f + middle_f + right_part_f, lr + rr
    # the same layer on both sides (e.g. two shocks colliding): one star region, no contact;
    # a zero-strength wave leaves its outer region as the star region
    lr, rr = left_part_r, right_part_r
    if left_part_f and right_part_f:
        merged = lr + rr[1:]
    elif left_part_f:
        merged = lr[:-1] + [R]
    elif right_part_f:
        merged = [L] + rr[1:]
    else:
        merged = [L]
    return sol, left_part_f + right_part_f, merged


def _wave_fronts(wave: Wave, outer: _Region, star: _Region, x, t, ids):
    """Fronts and regions of one outer wave, ordered from the outer state to the star state."""
    if wave.kind == "none":
        return [], [outer]
    if wave.kind == "shock":
        return [_Front("shock", x, t, wave.speed, wave.family)], [outer, star]
    fan = _Region(
        next(ids),
        "fan",
        outer.material,
        outer.layer,
        family=wave.family,
        x0=x,
        t0=t,
        rho_a=outer.rho,
        u_a=outer.u,
    )
    return (
        [
            _Front("rarefaction head", x, t, wave.head, wave.family),
            _Front("rarefaction tail", x, t, wave.tail, wave.family),
        ],
        [outer, fan, star],
    )


def _describe(sol: RiemannSolution) -> str:
    parts = []
    for w in (sol.left_wave, sol.right_wave):
        if w is not None and w.kind != "none":
            parts.append(f"{w.family}-facing {w.kind}")
    state = f"p* = {sol.p_star:.6g}, u* = {sol.u_star:.6g}"
    return (", ".join(parts) or "no waves") + f" ({state})"
