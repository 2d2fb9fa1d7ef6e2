"""The Lagrangian Godunov reference for any time, with its self-convergence estimate."""

from __future__ import annotations

import math
import time
from collections.abc import Sequence
from dataclasses import dataclass, field, replace

import numpy as np

from sphshock.checks import RunTooLarge, check_memory
from sphshock.scene import Scene

from .base import (
    DEFAULT_MIN_DENSITY_FRACTION,
    CavitationError,
    ExactSolutionError,
    as_scene,
    physics_key,
)
from .kernels import (
    STATUS_BAD_STATE,
    STATUS_CAVITATION,
    STATUS_NO_CONVERGENCE,
    STATUS_OK,
    godunov_run,
    plateau_runs,
)
from .waves import Plateau, WavePattern, wave_pattern

# Default fine resolution of the Godunov reference (cells over the whole target): at most
# this many, fewer when the stiffest material would make the run long (see
# `default_reference_cells`).
DEFAULT_REFERENCE_CELLS = 16000
# Budget of the default reference: N^2 c_max t_max; zisis2013 to t = 0.35 (c_max = 2) takes
# the full 16 000 cells (about 3 s with the half-resolution run).
_REFERENCE_BUDGET = DEFAULT_REFERENCE_CELLS**2 * 2.0 * 0.35


@dataclass
class ReferenceProfile:
    """A Godunov reference at one time: cell centres x, rho, u, p, material and layer index.

    self_convergence: L1 differences against the run with half the cells (averaged in mass
    coordinates, pairs of fine cells against one coarse cell), normalised like the errors
    module: rho relative to the local rho, u by u_scale, p by p_scale. For this first-order
    scheme the difference estimates the error of the finer run.
    """

    scene: Scene
    t: float
    x: np.ndarray
    rho: np.ndarray
    u: np.ndarray
    p: np.ndarray
    material: np.ndarray
    layer: np.ndarray
    x_left: np.ndarray
    x_right: np.ndarray
    face_open: np.ndarray
    n_cells: int
    steps: int
    wall_seconds: float
    self_convergence: dict = field(default_factory=dict)

    def sample(self, x, layer=None) -> dict:
        """Piecewise-linear interpolation of the cell values, within each layer.

        Without `layer` a point takes the layer whose current extent holds it (NaN in a
        gap or outside); with it, each point is interpolated in its own layer (clamped).
        """
        x = np.asarray(x, dtype=float)
        out = {k: np.full(x.shape, np.nan) for k in ("rho", "u", "p")}
        material = np.full(x.shape, -1, dtype=np.int32)
        n_layers = len(self.scene.layers)
        if layer is None:
            lo = np.array([self.x_left[self.layer == k][0] for k in range(n_layers)])
            hi = np.array([self.x_right[self.layer == k][-1] for k in range(n_layers)])
            k_of = np.searchsorted(lo, x, side="right") - 1
            inside = (k_of >= 0) & (x < hi[np.clip(k_of, 0, None)])
            layer = np.where(inside, k_of, -1)
        layer = np.broadcast_to(np.asarray(layer), x.shape)
        for k in range(n_layers):
            m = layer == k
            if not m.any():
                continue
            cells = self.layer == k
            for name in ("rho", "u", "p"):
                out[name][m] = np.interp(x[m], self.x[cells], getattr(self, name)[cells])
            material[m] = self.material[cells][0]
        out["material"] = material
        return out


_REFERENCE_CACHE: dict = {}


def _layer_counts(scene: Scene, n_cells: int) -> list[int]:
    """Cells per layer, proportional to the layer's length, at least 2."""
    total = sum(layer.x[1] - layer.x[0] for layer in scene.layers)
    return [max(2, round((layer.x[1] - layer.x[0]) / total * n_cells)) for layer in scene.layers]


def _reference_cells(scene: Scene, counts: list[int]):
    """Arrays of the Godunov kernel for equal cells within each layer (see `godunov_run`)."""
    names = scene.material_names
    cols = {k: [] for k in ("mass", "rho0", "Ca", "u", "material", "layer", "xa", "xb", "open")}
    cols["can_open"] = []
    unbonded = openable_contacts(scene)
    for k, (layer, nk) in enumerate(zip(scene.layers, counts)):
        x0, x1 = layer.x
        edges = x0 + (x1 - x0) * np.arange(nk + 1) / nk
        m = scene.materials[layer.material]
        gap = k > 0 and x0 > scene.layers[k - 1].x[1] + 1e-6 / scene.n_per_length
        cols["mass"].append(m.rho0 * np.diff(edges))
        cols["rho0"].append(np.full(nk, m.rho0))
        cols["Ca"].append(np.full(nk, m.Ca))
        cols["u"].append(np.full(nk, layer.u))
        cols["material"].append(np.full(nk, names.index(layer.material), dtype=np.int32))
        cols["layer"].append(np.full(nk, k, dtype=np.int32))
        # face k of the kernel: xa = right edge of the cell before, xb = left edge of the cell
        cols["xb"].append(edges[:-1])
        cols["xa"].append(np.concatenate(([scene.layers[k - 1].x[1] if gap else x0], edges[1:-1])))
        cols["open"].append(np.concatenate(([k == 0 or gap], np.zeros(nk - 1, bool))))
        cols["can_open"].append(
            np.concatenate(([k > 0 and unbonded[k - 1]], np.zeros(nk - 1, bool)))
        )
    x_end = scene.layers[-1].x[1]
    cols["xa"].append([x_end])
    cols["xb"].append([x_end])
    cols["open"].append([True])
    cols["can_open"].append([False])
    return {k: np.concatenate(v) for k, v in cols.items()}


def openable_contacts(scene: Scene) -> tuple[bool, ...]:
    """For each contact between layer k and k+1: can it open (an unbonded contact)? Only
    under numerics.tension = total_lagrangian (sphshock.sph.contacts): with
    numerics.contact = push every contact, with bond those across a gap at t = 0. Every
    other scene's reference keeps a closed face closed, as the SPH schemes do."""
    num = scene.numerics
    if getattr(num, "tension", "none") != "total_lagrangian":
        return (False,) * (len(scene.layers) - 1)
    out = []
    for left, right in zip(scene.layers, scene.layers[1:]):
        gap = right.x[0] > left.x[1] + 1e-6 / scene.n_per_length
        out.append(num.contact == "push" or gap)
    return tuple(out)


def _steady_time_step(scene: Scene, counts: list[int], cfl: float) -> float:
    """A time step that the whole chained solution allows: cfl m_k/(rho c) of every plateau
    (a shock's mass flux c sqrt(rho_a rho_b) and a fan's lie below those of the plateaus
    beside them), with a 5% margin; 0 (the kernel decides) if the chain fails."""
    try:
        pattern = wave_pattern(scene)
    except (CavitationError, ExactSolutionError):
        return 0.0
    cell_mass = [
        scene.materials[layer.material].rho0 * (layer.x[1] - layer.x[0]) / n
        for layer, n in zip(scene.layers, counts)
    ]
    rate = max(
        reg.rho / math.sqrt(scene.materials[reg.material].Ca) / cell_mass[reg.layer]
        for epoch in pattern.epochs
        for reg in epoch.regions
        if reg.kind == "plateau"
    )
    return 0.95 * cfl / rate


def _run_reference(scene: Scene, times: np.ndarray, counts: list[int], cfl: float, floor: float):
    c = _reference_cells(scene, counts)
    start = time.perf_counter()
    (rho, uu, p, xl, xr, fopen, status, steps, where, t_fail) = godunov_run(
        c["mass"],
        c["rho0"],
        c["Ca"],
        c["rho0"].copy(),
        c["u"],
        c["xa"],
        c["xb"],
        c["open"],
        c["can_open"],
        np.asarray(times, float),
        cfl,
        floor,
        _steady_time_step(scene, counts, cfl),
    )
    wall = time.perf_counter() - start
    n = c["mass"].size
    if status != STATUS_OK:
        what = {
            STATUS_CAVITATION: "cavitation at a face (a material torn below "
            f"{floor:g} of its rho0)",
            STATUS_NO_CONVERGENCE: "the face Riemann solver did not converge",
            STATUS_BAD_STATE: "a cell reached a non-positive or non-finite state",
        }[status]
        raise (CavitationError if status == STATUS_CAVITATION else ExactSolutionError)(
            f"Godunov reference of scene {scene.name!r} ({n} cells) stopped at "
            f"t = {t_fail:.6g}, step {steps}, {'cell' if status == STATUS_BAD_STATE else 'face'} "
            f"{where}: {what}"
        )
    return [
        ReferenceProfile(
            scene,
            float(t),
            0.5 * (xl[j] + xr[j]),
            rho[j],
            uu[j],
            p[j],
            c["material"],
            c["layer"],
            xl[j],
            xr[j],
            fopen[j],
            n,
            steps,
            wall,
        )
        for j, t in enumerate(times)
    ]


def impact_scales(scene: Scene, pattern: WavePattern | None = None) -> tuple[float, float]:
    """u_scale = |u_impact| and p_scale = the impact plateau pressure (fallbacks: 1, rho0 c u)."""
    u_scale = scene.impact_speed() or 1.0
    pattern = pattern or wave_pattern(scene)
    p_scale = pattern.impact_pressure
    if not p_scale > 0:
        p_scale = max(m.rho0 / math.sqrt(m.Ca) for m in scene.materials.values()) * u_scale
    return u_scale, p_scale


def default_reference_cells(scene: Scene, t_max: float) -> int:
    """Cells of the default reference: DEFAULT_REFERENCE_CELLS, or fewer (not below 2 000)
    so that N^2 c_max t_max stays within the budget (the cost of an explicit run grows with
    N^2 and with the largest sound speed)."""
    c_max = max(1.0 / math.sqrt(m.Ca) for m in scene.materials.values())
    n = math.sqrt(_REFERENCE_BUDGET / (c_max * max(t_max, 1e-12)))
    return int(min(DEFAULT_REFERENCE_CELLS, max(2000, n)))


# arrays per cell of a reference run: the cells' columns (`_reference_cells`) and the
# kernel's own, then per output time rho, u, p, x_left, x_right and the open faces
REFERENCE_ARRAYS_PER_CELL = 24
REFERENCE_ARRAYS_PER_CELL_AND_TIME = 6
# more face solutions than this cannot finish (16 000 cells of zisis2013 to t = 0.35, about
# 2e8 of them, take a few seconds: 1e13 are a few days)
MAX_FACE_SOLUTIONS = 1e13


def reference_bytes(n_cells: int, n_times: int) -> int:
    """The bytes of the arrays of a reference with `n_cells` and its half-cells run."""
    per_cell = REFERENCE_ARRAYS_PER_CELL + REFERENCE_ARRAYS_PER_CELL_AND_TIME * n_times
    return int(8 * 1.5 * n_cells * per_cell)


def check_reference(scene: Scene, n_cells: int, times, cfl: float = 0.9) -> None:
    """`RunTooLarge` (one line, exit status 2) for a Godunov reference whose arrays would
    not fit in memory or whose face solutions (about N^2 c_max t / (cfl L) to the last of
    `times`) could not finish."""
    check_memory(
        reference_bytes(n_cells, len(times)),
        f"scene {scene.name!r}: a Godunov reference of {n_cells} cells",
        "lower --reference-cells (summary.reference_cells of the config)",
    )
    length = sum(layer.x[1] - layer.x[0] for layer in scene.layers)
    c_max = max(1.0 / math.sqrt(m.Ca) for m in scene.materials.values())
    # steps c_max t N / (cfl L), each of N face solutions, for the run and its half
    work = 1.25 * c_max * max(times) * n_cells**2 / (cfl * length)
    if work > MAX_FACE_SOLUTIONS:
        raise RunTooLarge(
            f"scene {scene.name!r}: a Godunov reference of {n_cells} cells takes about "
            f"{work:.3g} face solutions, more than could finish ({MAX_FACE_SOLUTIONS:.0e}); "
            "lower --reference-cells (summary.reference_cells of the config)"
        )


def reference_profiles(
    scene: Scene | str,
    times: Sequence[float],
    *,
    n_cells: int | None = None,
    cfl: float = 0.9,
    convergence: bool = True,
    min_density_fraction: float = DEFAULT_MIN_DENSITY_FRACTION,
) -> list[ReferenceProfile]:
    """Godunov reference profiles at several times from one run (cached).

    With `convergence`, a second run with half the cells per layer gives the
    self-convergence estimate of each profile (`ReferenceProfile.self_convergence`).
    Cost: about N^2 c_max t / cfl face solutions (N cells); 16 000 cells of zisis2013 to
    t = 0.35 take a few seconds. n_cells None: `default_reference_cells`.
    """
    scene = as_scene(scene)
    times = np.array(sorted(float(t) for t in times))
    if times.size == 0 or times[0] < 0:
        raise ValueError(f"times {times}: give one or more times >= 0")
    if n_cells is None:
        n_cells = default_reference_cells(scene, float(times[-1]))
    n_cells = 2 * max(2, int(n_cells) // 2)
    key = (physics_key(scene), openable_contacts(scene), tuple(times), n_cells, cfl)
    key += (convergence, min_density_fraction)
    if key in _REFERENCE_CACHE:
        return _REFERENCE_CACHE[key]
    check_reference(scene, n_cells, times, cfl)
    counts = _layer_counts(scene, n_cells // 2)
    fine = _run_reference(scene, times, [2 * n for n in counts], cfl, min_density_fraction)
    if convergence:
        coarse = _run_reference(scene, times, counts, cfl, min_density_fraction)
        u_scale, p_scale = impact_scales(scene)
        for f, c in zip(fine, coarse):
            f.self_convergence = _self_convergence(f, c, u_scale, p_scale)
    if len(_REFERENCE_CACHE) > 16:
        _REFERENCE_CACHE.clear()
    _REFERENCE_CACHE[key] = fine
    return fine


def _self_convergence(
    fine: ReferenceProfile, coarse: ReferenceProfile, u_scale: float, p_scale: float
) -> dict:
    """L1 differences of a run and the run with half the cells, in mass coordinates: each
    coarse cell against the mean of its two fine cells, weighted by the coarse cell width."""
    w = coarse.x_right - coarse.x_left
    pair = lambda a: 0.5 * (a[0::2] + a[1::2])  # noqa: E731
    d_rho = np.abs(coarse.rho - pair(fine.rho)) / coarse.rho
    return {
        "l1_rho": float(np.sum(w * d_rho) / np.sum(w)),
        "l1_u": float(np.sum(w * np.abs(coarse.u - pair(fine.u))) / np.sum(w) / u_scale),
        "l1_p": float(np.sum(w * np.abs(coarse.p - pair(fine.p))) / np.sum(w) / p_scale),
        "max_rho": float(d_rho.max()),
        "n_coarse": int(coarse.n_cells),
        "n_fine": int(fine.n_cells),
    }


def reference_profile(
    scene: Scene | str, t: float, *, n_cells: int | None = None, cfl: float = 0.9
) -> ReferenceProfile:
    """The Godunov reference at time t with its self-convergence estimate (see
    `reference_profiles`)."""
    return reference_profiles(scene, [t], n_cells=n_cells, cfl=cfl)[0]


def level_crossings(x: np.ndarray, y: np.ndarray, level: float) -> np.ndarray:
    """Positions where the piecewise-linear y(x) crosses `level` (x increasing)."""
    x, d = np.asarray(x, float), np.asarray(y, float) - level
    j = np.flatnonzero((d[:-1] < 0) != (d[1:] < 0))
    frac = d[j] / (d[j] - d[j + 1])
    return x[j] + frac * (x[j + 1] - x[j])


def reference_plateaus(
    ref: ReferenceProfile,
    u_scale: float,
    p_scale: float,
    tol: float = 2e-4,
    min_width: float = 5e-3,
):
    """Constant regions of a reference profile and the shocks and contacts between them.

    A plateau is a run of cells of one layer, at least `min_width` (and 8 cells) long,
    over which rho varies by less than tol relative and u, p by less than tol times their
    scales; its value is the median over the run. Two plateaus of one layer with a
    pressure jump across at most 30 cells are taken as a shock, placed where rho crosses
    the mean of the two plateau densities.
    """
    scene = ref.scene
    plateaus, shocks, contacts = [], [], []
    n_layers = len(scene.layers)
    first = [int(np.flatnonzero(ref.layer == k)[0]) for k in range(n_layers)]
    last = [int(np.flatnonzero(ref.layer == k)[-1]) for k in range(n_layers)]

    def bound(cell, k, left):
        if cell != (first[k] if left else last[k]):
            return "wave"
        return "free surface" if ref.face_open[cell if left else cell + 1] else "contact"

    for k, layer in enumerate(scene.layers):
        i0 = first[k]
        cells = slice(i0, last[k] + 1)
        rho, u, p = ref.rho[cells], ref.u[cells], ref.p[cells]
        width = float(np.median(ref.x_right[cells] - ref.x_left[cells]))
        min_cells = max(8, int(min_width / max(width, 1e-300)))
        starts, ends = plateau_runs(rho, u, p, tol, tol * u_scale, tol * p_scale, min_cells)
        found = []
        for s, e in zip(starts, ends):
            rv, uv, pv = (float(np.median(v[s:e])) for v in (rho, u, p))
            found.append(
                Plateau(
                    0,
                    0,
                    layer.material,
                    k,
                    float(ref.x_left[i0 + s]),
                    float(ref.x_right[i0 + e - 1]),
                    rv,
                    uv,
                    pv,
                    bound(i0 + s, k, True),
                    bound(i0 + e - 1, k, False),
                    "plateau",
                    bool(abs(pv) > tol * p_scale or abs(uv - layer.u) > tol * u_scale),
                )
            )
        for a, b in zip(found[:-1], found[1:]):
            sel = (ref.x > a.x_right) & (ref.x < b.x_left) & (ref.layer == k)
            if abs(b.p - a.p) > 10 * tol * p_scale and sel.sum() <= 30:
                xs = np.concatenate(([a.x_right], ref.x[sel], [b.x_left]))
                rs = np.concatenate(([a.rho], ref.rho[sel], [b.rho]))
                x_mid = level_crossings(xs, rs, 0.5 * (a.rho + b.rho))
                family = "right" if a.p > b.p else "left"
                up, down = (a, b) if family == "left" else (b, a)
                shocks.append(
                    {
                        "x": float(x_mid[0]) if x_mid.size else 0.5 * (a.x_right + b.x_left),
                        "family": family,
                        "speed": np.nan,
                        "layer": k,
                        "material": layer.material,
                        "rho_left": a.rho,
                        "rho_right": b.rho,
                        "p_left": a.p,
                        "p_right": b.p,
                        "upstream_rho": up.rho,
                        "downstream_rho": down.rho,
                    }
                )
        plateaus.extend(found)
        if k + 1 < n_layers and not ref.face_open[last[k] + 1]:
            i, j = last[k], first[k + 1]
            contacts.append(
                {
                    "x": float(ref.x_right[i]),
                    "left_layer": k,
                    "right_layer": k + 1,
                    "left_material": layer.material,
                    "right_material": scene.layers[k + 1].material,
                    "p": 0.5 * (ref.p[i] + ref.p[j]),
                    "u": 0.5 * (ref.u[i] + ref.u[j]),
                    "rho_left": ref.rho[i],
                    "rho_right": ref.rho[j],
                }
            )
    plateaus = [replace(pl, region=n, index=n) for n, pl in enumerate(plateaus)]
    return plateaus, shocks, contacts
