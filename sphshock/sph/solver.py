"""Particles from a scene, the leapfrog time loop, diagnostics and the stability guard.

`run(scene)` returns a `RunResult`: the particle states at the output times,
the diagnostics, the cost counters and the run's status. It never raises for a
run that becomes unstable: it stops, names time, step, particle and quantity,
and keeps every output reached before.
"""

from __future__ import annotations

import math
import resource
import sys
import time
from dataclasses import dataclass, field
from functools import cached_property

import numpy as np

from sphshock.scene import Scene
from sphshock.thermo import eos

from . import kernels, thermal
from .contacts import advance_bodies, build_bodies
from .effects import EffectsPlan, plan_effects
from .guard import conservation_failure, diagnostics, state_failure, step_failure
from .resolution import same_properties, under_resolved

# Diagnostics are sampled every this many steps (plus at every output time).
DIAGNOSTICS_EVERY = 50
# A progress line is printed when a run has taken this long, then at this interval.
PROGRESS_SECONDS = 5.0
# Initial pair buffer: pairs per particle (kappa * eta particles on one side, plus room).
PAIR_SLACK = 2.0
# The first of the kernel flags of a total-Lagrangian run (`kernel_flags`): it selects
# `kernels.advance_tl`; the second is the viscosity switch (ON or OFF).
TOTAL_LAGRANGIAN = "total_lagrangian"


@dataclass
class Particles:
    """The initial particles of a scene (eq. 18): x_i = i / n_per_length."""

    x: np.ndarray
    u: np.ndarray
    rho: np.ndarray
    mass: np.ndarray
    material: np.ndarray  # index into scene.material_names
    rho0: np.ndarray
    Ca: np.ndarray
    layer: np.ndarray  # index into scene.layers
    energy: np.ndarray | None = None  # specific internal energy e (scenes with p(rho, e))

    @cached_property
    def material_key(self) -> np.ndarray:
        """Equal for particles of equal rho0 and Ca (`resolution.same_properties`), for the
        under-resolution check of every diagnostics sample (found once: np.unique over
        the particles costs more than the check itself)."""
        return same_properties(self.rho0, self.Ca)

    @property
    def count(self) -> int:
        return self.x.size


def make_particles(scene: Scene) -> Particles:
    """Particles on the lattice x_i = i dx, dx = 1/n_l, with m_i = rho_k dx (eq. 18), rho_k
    the layer's initial density (rho0 of its material unless the layer gives rho). A scene
    with p(rho, e) gives each particle its e from the layer's (rho, p).

    A particle belongs to the layer whose index range holds it, so rounding
    never moves a particle across an interface.
    """
    dx = 1.0 / scene.n_per_length
    names = scene.material_names
    index, u, rho, material, layer_index = [], [], [], [], []
    for k, (layer, (i0, i1)) in enumerate(zip(scene.layers, scene.layer_index_ranges())):
        index.append(np.arange(i0, i1))
        u.append(np.full(i1 - i0, layer.u))
        rho.append(np.full(i1 - i0, scene.layer_density(k)))
        material.append(np.full(i1 - i0, names.index(layer.material), dtype=np.int32))
        layer_index.append(np.full(i1 - i0, k, dtype=np.int64))
    index = np.concatenate(index)
    material = np.concatenate(material)
    rho0 = np.array([scene.materials[n].rho0 for n in names])[material]
    Ca = np.array([scene.materials[n].Ca for n in names])[material]
    rho = np.concatenate(rho)
    layer_index = np.concatenate(layer_index)
    return Particles(
        x=index * dx,
        u=np.concatenate(u),
        rho=rho,
        mass=rho * dx,
        material=material,
        rho0=rho0,
        Ca=Ca,
        layer=layer_index,
        energy=thermal.initial_energy(scene, layer_index) if scene.has_energy else None,
    )


@dataclass
class RunResult:
    scene: Scene
    plan: EffectsPlan
    particles: Particles
    dt: float
    times: list = field(default_factory=list)  # output times reached
    states: list = field(default_factory=list)  # dicts of x, u, rho, p, h
    output_diagnostics: list = field(default_factory=list)
    history: list = field(default_factory=list)  # Diagnostics every few steps
    steps: int = 0
    wall_seconds: float = 0.0
    cpu_seconds: float = 0.0
    compile_seconds: float = 0.0
    peak_rss_mb: float = 0.0
    dt_history: np.ndarray = field(default_factory=lambda: np.empty(0))  # every step's dt
    failure: dict | None = None  # None when the run completed
    # the first state with a layer too thin for the kernels beside it (sph.resolution), if any:
    # a run may complete through it; a failure after it is `under-resolved`, not `unstable`
    under_resolved: dict | None = None
    # numerics.tension = total_lagrangian: per output time the contacts' lambda, gap, closed
    contacts: list = field(default_factory=list)
    bodies: object = None  # contacts.Bodies of a total-Lagrangian run

    @property
    def completed(self) -> bool:
        return self.failure is None

    @property
    def particle_steps_per_second(self) -> float:
        return self.particles.count * self.steps / self.wall_seconds if self.wall_seconds else 0.0


class _State:
    """The leapfrog state and the work arrays handed to the kernels."""

    def __init__(self, particles: Particles, scene: Scene):
        n = particles.count
        num = scene.numerics
        self.x = particles.x.copy()
        self.rho_half = particles.rho.copy()
        self.u_half = particles.u.copy()
        self.drho_prev = np.zeros(n)
        self.du_prev = np.zeros(n)
        self.dt_prev = 0.0
        self.mass = particles.mass
        self.rho0 = particles.rho0
        self.inv_ca = 1.0 / particles.Ca
        self.sound = eos.sound_speed(particles.Ca)
        self.impedance = particles.rho0 * self.sound  # Z = rho0 c, fixed per material
        self.layer = particles.layer
        self.params = (num.eta, num.kappa, num.alpha_u, num.beta, num.alpha_rho)
        self.rho = particles.rho.copy()
        self.u = particles.u.copy()
        self.h = num.eta * particles.mass / particles.rho
        self.work = kernels.new_work_arrays(n)
        self.drho = np.zeros(n)
        self.du = np.zeros(n)
        self.allocate_pairs(int(n * (num.kappa * num.eta + 1) * PAIR_SLACK) + 16)
        self.dt_log = []  # the step lengths taken, one array per kernel call
        self.eta = num.eta
        self.bodies = build_bodies(particles, scene) if num.tension == TOTAL_LAGRANGIAN else None
        self.energy = thermal.EnergyState.of(scene, particles) if scene.has_energy else None
        self.receding = num.receding_dissipation if scene.has_energy else 1.0
        self.relax = num.spacing_relaxation if scene.has_energy else 0.0
        if self.energy is not None:  # c and Z of the initial state (the kernel's own EoS)
            _, self.sound = thermal.pressure_and_sound(
                self.energy.kind, self.energy.params, self.rho, self.energy.e
            )

    def allocate_pairs(self, capacity: int) -> None:
        self.pairs = kernels.new_pair_buffers(self.x.size, capacity)

    def synchronised(self, plan: EffectsPlan, eta: float) -> dict:
        """(rho, u)^k from the half step and the last rates, as in eq. (19c)."""
        half = 0.5 * self.dt_prev
        rho = self.rho_half + half * self.drho_prev
        u = self.u_half + half * self.du_prev
        # total-Lagrangian: rho_half = rho0/F(x), drho_prev = 0, h = eta V0 F (advance_tl)
        h = eta * self.mass / rho if plan.variable_h or self.bodies else self.h.copy()
        if self.energy is not None:
            en = self.energy
            e = en.e_half + half * en.de_prev
            p, _ = thermal.pressure_and_sound(en.kind, en.params, rho, e)
            return {"x": self.x.copy(), "u": u, "rho": rho, "h": h, "p": p, "e": e}
        return {
            "x": self.x.copy(),
            "u": u,
            "rho": rho,
            "h": h,
            "p": eos.pressure(rho, self.rho0, 1.0 / self.inv_ca),
        }


def evaluate_rates(x, u, rho, mass, rho0, Ca, numerics, plan: EffectsPlan, h=None, layer=None):
    """The Numba rates (D rho/Dt, Du/Dt) and Omega of one state, outside the time loop.

    For tests and benchmarks; `h` is needed only when variable_h is off, `layer` (the layer
    index of each particle) only by the riemann scheme: by default a new layer starts
    wherever rho0 or Ca changes.
    """
    if getattr(numerics, "tension", "none") == TOTAL_LAGRANGIAN:
        raise ValueError(
            "evaluate_rates: the rates of numerics.tension=total_lagrangian depend on the t = 0 "
            "lattice (kernels.tl_rates over contacts.build_bodies), not on one state"
        )
    n = x.size
    h = np.array(h if h is not None else numerics.eta * mass / rho, dtype=float)
    rho0, Ca = np.asarray(rho0, float), np.asarray(Ca, float)
    if layer is None:
        layer = np.concatenate([[0], np.cumsum((np.diff(rho0) != 0) | (np.diff(Ca) != 0))])
    work = kernels.new_work_arrays(n)
    drho, du = np.zeros(n), np.zeros(n)
    capacity = n * 16
    while True:
        pairs = kernels.new_pair_buffers(n, capacity)
        npairs = kernels.compute_rates(
            np.asarray(x, float),
            np.asarray(u, float),
            np.asarray(rho, float),
            h,
            np.asarray(mass, float),
            rho0,
            1.0 / Ca,
            eos.sound_speed(Ca),
            rho0 * eos.sound_speed(Ca),
            np.asarray(layer, np.int64),
            numerics.eta,
            numerics.kappa,
            numerics.alpha_u,
            numerics.beta,
            numerics.alpha_rho,
            pairs,
            work,
            drho,
            du,
            *kernel_flags(plan, numerics),
        )
        if npairs >= 0:
            return drho, du, work[1].copy()
        capacity *= 4


def kernel_flags(plan: EffectsPlan, numerics) -> tuple:
    """The kernels' compile-time switches (see `_kernel_flags`); with the energy equation
    (plan.energy): `thermal.energy_flags`."""
    if plan.energy:
        return thermal.energy_flags(plan, numerics)
    return _kernel_flags(plan, numerics)


def _kernel_flags(plan: EffectsPlan, numerics) -> tuple:
    """The kernels' compile-time switches: the plan's effects, numerics.omega and
    numerics.scheme (with `riemann` the forms of the paper's mass flux do not apply).
    With numerics.tension = total_lagrangian: (TOTAL_LAGRANGIAN, viscosity), for
    `kernels.advance_tl` (no density equation: variable_h, mass_flux and omega do not apply)."""
    if getattr(numerics, "tension", "none") == TOTAL_LAGRANGIAN:
        return (TOTAL_LAGRANGIAN, kernels.ON if plan.viscosity else kernels.OFF)
    riemann = numerics.scheme == "riemann"
    switches = plan.switches()
    if riemann:
        switches.update(spacing_relaxation=False, delta_diffusion=False, mass_flux=plan.mass_flux)
    return kernels.switch_flags(
        {**switches, "omega_volume": numerics.omega == "volume", "riemann": riemann}
    )


def output_schedule(scene: Scene) -> list[float]:
    """The times written: t = 0, the scene's output times, and t_end."""
    return sorted(set([0.0, *scene.output_times, scene.t_end]))


def run(scene: Scene, plan: EffectsPlan | None = None, progress=None) -> RunResult:
    """Integrate a scene from t = 0 to t_end with the effects of `plan`.

    `progress` is a callable taking a line of text (default: stderr, for runs
    longer than a few seconds); pass `False` to silence it.
    """
    plan = plan or plan_effects(scene)
    particles = make_particles(scene)
    state = _State(particles, scene)
    flags = kernel_flags(plan, scene.numerics)
    dt_max = scene.time_step()
    result = RunResult(scene=scene, plan=plan, particles=particles, dt=dt_max)
    report = _progress_printer(progress)

    result.compile_seconds = warm_up(flags)
    wall0, cpu0 = time.perf_counter(), time.process_time()
    t, step = 0.0, 0
    schedule = output_schedule(scene)
    eta = scene.numerics.eta
    cfl = scene.numerics.adaptive_cfl
    for t_out in schedule:
        # a fixed step: the segment to t_out in n_seg equal steps; an adaptive one: the
        # kernel chooses each step and stops at t_out
        n_seg = 0 if cfl else max(0, math.ceil((t_out - t) / dt_max - 1e-9))
        dt = (t_out - t) / n_seg if n_seg else 0.0
        done = 0
        while (t < t_out) if cfl else (done < n_seg):
            if cfl:
                steps_done, status, bad, t = _advance(
                    state, 0.0, DIAGNOSTICS_EVERY, flags, t, t_out, cfl
                )
            else:
                chunk = min(DIAGNOSTICS_EVERY, n_seg - done)
                steps_done, status, bad, _ = _advance(state, dt, chunk, flags)
                done += steps_done
                t = t_out - (n_seg - done) * dt
            step += steps_done
            if status != kernels.STATUS_OK:
                result.failure = step_failure(status, bad, state, particles, scene, t, step)
                break
            synced = state.synchronised(plan, eta)
            sample = diagnostics(synced, particles, t, step, state)
            result.history.append(sample)
            # the kernel checks each state before it takes a step from it; this checks the
            # state reached, so that no output (nor the last state, at t_end) goes unchecked
            result.failure = state_failure(
                synced, particles, scene, t, step
            ) or conservation_failure(result.output_diagnostics[0], sample, scene)
            if result.failure:
                break
            result.under_resolved = result.under_resolved or under_resolved(
                synced, particles, scene, t, step
            )
            report(t, scene.t_end, step, time.perf_counter() - wall0)
        if result.failure:
            # a failure that follows a layer squeezed below the resolution is that
            thin = result.under_resolved or under_resolved(
                state.synchronised(plan, eta), particles, scene, t, step
            )
            if thin:
                result.under_resolved = thin
                result.failure = {
                    **result.failure,
                    "status": "under-resolved",
                    "layer": thin["layer"],
                    "message": f"{thin['message']}; then {result.failure['message']}",
                }
            break
        t = t_out
        snapshot = state.synchronised(plan, eta)
        result.times.append(t_out)
        result.states.append(snapshot)
        result.output_diagnostics.append(diagnostics(snapshot, particles, t_out, step, state))
        if state.bodies is not None:
            result.contacts.append(state.bodies.snapshot())
    result.bodies = state.bodies
    result.dt_history = np.concatenate(state.dt_log) if state.dt_log else np.empty(0)
    result.steps = step
    result.wall_seconds = time.perf_counter() - wall0
    result.cpu_seconds = time.process_time() - cpu0
    result.peak_rss_mb = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024.0
    return result


def _advance(
    state: _State, dt: float, nsteps: int, flags, t=0.0, t_out=0.0, cfl=None
) -> tuple[int, int, int, float]:
    """Call the kernel, growing the pair buffers when they overflow: `nsteps` steps of dt,
    or with `cfl` adaptive steps from t up to t_out (at most nsteps). Returns (steps,
    status, particle, t). The lengths of the steps taken go to state.dt_log."""
    if flags[0] == TOTAL_LAGRANGIAN:
        return advance_bodies(state, dt, nsteps, flags[1], t, t_out, cfl)
    if flags[0] == thermal.ENERGY:
        return thermal.advance_energy(state, dt, nsteps, flags, t, t_out, cfl)
    total = 0
    while True:
        dt_log = np.zeros(nsteps - total)
        steps, status, bad, t, dt_prev = kernels.advance(
            state.x,
            state.rho_half,
            state.u_half,
            state.drho_prev,
            state.du_prev,
            state.dt_prev,
            dt,
            nsteps - total,
            t,
            t_out,
            cfl or 0.0,
            dt_log,
            state.mass,
            state.rho0,
            state.inv_ca,
            state.sound,
            state.impedance,
            state.layer,
            *state.params,
            state.pairs,
            state.work,
            state.rho,
            state.u,
            state.h,
            state.drho,
            state.du,
            *flags,
        )
        total += steps
        state.dt_prev = dt_prev
        state.dt_log.append(dt_log[:steps])
        if status != -1:
            return total, status, bad, t
        state.allocate_pairs(2 * state.pairs[1].size)


def _progress_printer(progress):
    if progress is False:
        return lambda *args: None
    emit = progress or (lambda line: print(line, file=sys.stderr, flush=True))
    start = time.perf_counter()
    last = [start]

    def report(t, t_end, step, elapsed):
        now = time.perf_counter()
        if now - start < PROGRESS_SECONDS or now - last[0] < PROGRESS_SECONDS:
            return
        last[0] = now
        fraction = t / t_end
        remaining = elapsed * (1 - fraction) / fraction if fraction > 0 else float("nan")
        emit(
            f"sphshock: t = {t:.4g} / {t_end:g} ({100 * fraction:.0f}%), step {step}, "
            f"{elapsed:.0f} s elapsed, about {remaining:.0f} s left"
        )

    return report


def estimate_cost(scene: Scene, plan: EffectsPlan, calibration_steps: int = 30) -> dict:
    """Particles, steps and the predicted wall time of a run, before it runs.

    The rate comes from timing `calibration_steps` steps of this very scene with
    this plan's kernel (after compiling or loading it), so it reflects this
    machine, this resolution and these effects.
    """
    particles = make_particles(scene)
    flags = kernel_flags(plan, scene.numerics)
    warm_up(flags)
    state = _State(particles, scene)
    dt = scene.time_step()
    start = time.perf_counter()
    _advance(state, dt, calibration_steps, flags)
    seconds_per_step = (time.perf_counter() - start) / calibration_steps
    steps = sum(
        max(0, math.ceil((b - a) / dt - 1e-9))
        for a, b in zip([0.0, *output_schedule(scene)], output_schedule(scene))
    )
    return {
        "particles": particles.count,
        "steps": steps,
        "dt": dt,
        "ns_per_particle_step": 1e9 * seconds_per_step / particles.count,
        "seconds": steps * seconds_per_step,
    }


# --- compilation --------------------------------------------------------------------

_WARM = set()


def warm_up(flags) -> float:
    """Compile (or load from Numba's cache) the kernel for one effect combination.
    Processes starting at once compile one after the other and the later ones load what
    the first one wrote: every compile of a cached kernel holds the lock of
    `sphshock.numba_cache` in the cache directory. Returns the seconds spent.
    """
    key = tuple(f if isinstance(f, str) else len(f) for f in flags)
    if key in _WARM:
        return 0.0
    start = time.perf_counter()
    _tiny_run(flags)
    _WARM.add(key)
    return time.perf_counter() - start


def _tiny_run(flags) -> None:
    from sphshock.scene import scene_from_dict

    energy = flags[0] == thermal.ENERGY
    tiny = scene_from_dict(
        {
            "name": "warm-up",
            "materials": {
                "a": {"eos": "ideal_gas", "gamma": 1.4, "rho0": 1.0, "p0": 1.0}
                if energy
                else {"rho0": 1.0, "Ca": 1.0}
            },
            "layers": [
                {"material": "a", "x": [0.0, 0.1], "u": 1.0},
                {"material": "a", "x": [0.1, 0.2]},
            ],
            "n_per_length": 100,
            "t_end": 0.002,
            "numerics": {"dt": 1e-3, "scheme": "riemann", "tension": TOTAL_LAGRANGIAN}
            if flags[0] == TOTAL_LAGRANGIAN
            else {"dt": 1e-3, "scheme": "riemann"}
            if energy
            else {"dt": 1e-3},
        }
    )
    particles = make_particles(tiny)
    state = _State(particles, tiny)
    _advance(state, 1e-3, 2, flags)
