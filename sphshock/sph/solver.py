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

from sphshock.scene import Scene, scene_from_dict

from . import kernels
from .effects import EffectsPlan, plan_effects
from .guard import conservation_failure, diagnostics, state_failure, step_failure
from .kernels import state as ks
from .memory import check_run, run_array_bytes
from .resolution import same_properties, under_resolved
from .run_state import RunState
from .schemes import initial_energy, scheme_for
from .separation import GapWatch

# Diagnostics are sampled every this many steps (plus at every output time).
DIAGNOSTICS_EVERY = 50
# A progress line is printed when a run has taken this long, then at this interval.
PROGRESS_SECONDS = 5.0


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
        energy=initial_energy(scene, layer_index) if scene.has_energy else None,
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
    # the CPU time of the thread that ran the time loop (time.thread_time): the run's own,
    # also when jobs run as threads of one Snakemake process
    cpu_seconds: float = 0.0
    compile_seconds: float = 0.0
    # the peak resident memory of the whole process at the run's end (ru_maxrss): with
    # in-process jobs, that of every job so far, not this run's
    peak_rss_mb: float = 0.0
    # the bytes of the arrays of this run (`memory.run_array_bytes`): its own memory
    run_array_bytes: int = 0
    dt_history: np.ndarray = field(default_factory=lambda: np.empty(0))  # every step's dt
    failure: dict | None = None  # None when the run completed
    # the first state with a layer too thin for the kernels beside it (sph.resolution), if any:
    # a run may complete through it; a failure after it is `under-resolved`, not `unstable`
    under_resolved: dict | None = None
    # gaps opened between particles that started within reach (`separation`)
    gaps: GapWatch | None = None
    # numerics.tension = total_lagrangian: per output time the contacts' lambda, gap, closed
    contacts: list = field(default_factory=list)
    bodies: object = None  # contacts.Bodies of a total-Lagrangian run

    @property
    def completed(self) -> bool:
        return self.failure is None

    @property
    def particle_steps_per_second(self) -> float:
        return self.particles.count * self.steps / self.wall_seconds if self.wall_seconds else 0.0


def evaluate_rates(x, u, rho, mass, rho0, Ca, numerics, plan: EffectsPlan, h=None, layer=None):
    """The Numba rates (D rho/Dt, Du/Dt) and Omega of one state, outside the time loop.

    For tests and benchmarks; `h` is needed only when variable_h is off, `layer` (the layer
    index of each particle) only by the riemann scheme: by default a new layer starts
    wherever rho0 or Ca changes.
    """
    scheme = scheme_for(numerics, plan)
    if scheme.total_lagrangian or scheme.energy:
        raise ValueError(
            f"evaluate_rates: the rates of the {scheme.name} scheme depend on more than one "
            "barotropic state (the t = 0 lattice of contacts.build_bodies, or e)"
        )
    n = x.size
    h = np.array(h if h is not None else numerics.eta * mass / rho, dtype=float)
    rho0, Ca = np.asarray(rho0, float), np.asarray(Ca, float)
    if layer is None:
        layer = np.concatenate([[0], np.cumsum((np.diff(rho0) != 0) | (np.diff(Ca) != 0))])
    particles = Particles(
        x=np.asarray(x, float),
        u=np.asarray(u, float),
        rho=np.asarray(rho, float),
        mass=np.asarray(mass, float),
        material=np.zeros(n, np.int32),
        rho0=rho0,
        Ca=Ca,
        layer=np.asarray(layer, np.int64),
    )
    fixed = scheme.fixed(particles)
    sound, impedance = scheme.sound_and_impedance(particles, fixed, particles.rho, np.zeros(0))
    no_e = np.zeros(0)
    drho, du = np.zeros(n), np.zeros(n)
    stage = ks.Stage(particles.rho, particles.u, no_e, h, sound, impedance, drho, du, no_e)
    work = ks.new_work(n)
    capacity = n * 16
    while True:
        pairs = ks.new_pairs(n, capacity)
        sw = scheme.switches()
        npairs = kernels.rates(
            particles.x, stage, fixed, work, pairs, ks.no_bodies(), scheme.params(), sw,
            sw.riemann, sw.total_lagrangian,
        )  # fmt: skip
        if npairs >= 0:
            return stage.drho, stage.du, work.omega.copy()
        capacity *= 4


def output_schedule(scene: Scene) -> list[float]:
    """The times written: t = 0, the scene's output times, and t_end."""
    return sorted(set([0.0, *scene.output_times, scene.t_end]))


def run(
    scene: Scene,
    plan: EffectsPlan | None = None,
    progress=None,
    particles: Particles | None = None,
    on_step=None,
) -> RunResult:
    """Integrate a scene from t = 0 to t_end with the effects of `plan`.

    `progress` is a callable taking a line of text (default: stderr, for runs
    longer than a few seconds); pass `False` to silence it. `particles`: an initial state
    of the scene's particles other than its layers' uniform one (`make_particles(scene)`
    changed in place, e.g. a smooth pulse: `sphshock.analysis.acoustic_pulse`).
    `on_step(t, t_end, step, elapsed_seconds)`, if given, is called instead at every
    diagnostics sample (a progress bar's update).
    """
    plan = plan or plan_effects(scene)
    check_run(scene, plan)  # RunTooLarge before anything is allocated
    particles = make_particles(scene) if particles is None else particles
    scheme = scheme_for(scene.numerics, plan)
    state = RunState(particles, scene, scheme)
    dt_max = scene.time_step()
    result = RunResult(scene=scene, plan=plan, particles=particles, dt=dt_max)
    report = on_step or _progress_printer(progress)
    gaps = GapWatch(scene.numerics.kappa, particles.x, state.stage.h)

    result.compile_seconds = warm_up(scheme)
    wall0, cpu0 = time.perf_counter(), time.thread_time()
    t, step = 0.0, 0
    schedule = output_schedule(scene)
    cfl = scene.numerics.adaptive_cfl
    for t_out in schedule:
        # a fixed step: the segment to t_out in n_seg equal steps; an adaptive one: the
        # kernel chooses each step and stops at t_out
        n_seg = 0 if cfl else max(0, math.ceil((t_out - t) / dt_max - 1e-9))
        dt = (t_out - t) / n_seg if n_seg else 0.0
        done = 0
        while (t < t_out) if cfl else (done < n_seg):
            if cfl:
                steps_done, status, bad, t = state.advance(0.0, DIAGNOSTICS_EVERY, t, t_out, cfl)
            else:
                chunk = min(DIAGNOSTICS_EVERY, n_seg - done)
                steps_done, status, bad, _ = state.advance(dt, chunk)
                done += steps_done
                t = t_out - (n_seg - done) * dt
            step += steps_done
            if status != kernels.STATUS_OK:
                result.failure = step_failure(status, bad, state.checked, particles, scene, t, step)
                break
            synced = state.synchronised()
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
            gaps.check(synced, t, step)
            report(t, scene.t_end, step, time.perf_counter() - wall0)
        if result.failure:
            # a failure that follows a layer squeezed below the resolution is that
            thin = result.under_resolved or under_resolved(
                state.synchronised(), particles, scene, t, step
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
        snapshot = state.synchronised()
        result.times.append(t_out)
        result.states.append(snapshot)
        result.output_diagnostics.append(diagnostics(snapshot, particles, t_out, step, state))
        if state.contacts is not None:
            result.contacts.append(state.contacts.snapshot())
    result.bodies = state.contacts
    result.gaps = gaps
    result.dt_history = np.concatenate(state.dt_log) if state.dt_log else np.empty(0)
    result.steps = step
    result.wall_seconds = time.perf_counter() - wall0
    result.cpu_seconds = time.thread_time() - cpu0
    result.peak_rss_mb = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024.0
    result.run_array_bytes = run_array_bytes(
        state, result.states, result.dt_history, particles=particles
    )
    return result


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
    check_run(scene, plan, "calibration")
    particles = make_particles(scene)
    scheme = scheme_for(scene.numerics, plan)
    warm_up(scheme)
    state = RunState(particles, scene, scheme)
    dt = scene.time_step()
    start = time.perf_counter()
    state.advance(dt, calibration_steps)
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


def warm_up(scheme) -> float:
    """Compile (or load from Numba's cache) the kernels of one scheme and its switches.
    Processes starting at once compile one after the other and the later ones load what
    the first one wrote: every compile of a cached kernel holds the lock of
    `sphshock.numba_cache` in the cache directory. Returns the seconds spent.
    """
    key = scheme.variant()
    if key in _WARM:
        return 0.0
    start = time.perf_counter()
    tiny = scene_from_dict(scheme.warm_up_data())
    state = RunState(make_particles(tiny), tiny, scheme_for(tiny.numerics, plan_effects(tiny)))
    state.switches = scheme.switches()  # the variant of the run, on the tiny scene's state
    state.advance(1e-3, 2)
    _WARM.add(key)
    return time.perf_counter() - start
