"""Benchmark of the solver: speed per particle-step, compile and cache, and all-pairs NumPy.

Prints, side by side in one run, and writes benchmarks/results/solver.json:
- particle-steps per second and ns per particle-step of the Numba solver on
  zisis2013 at n_l = 400 (to t = 0.35) and n_l = 1600;
- the JIT compile time in a new process with an empty Numba cache, the time a
  second new process needs to load the cache, and two processes started at once
  on an empty cache (both must finish, with the same result);
- the time per step of the all-pairs NumPy evaluation (`sphshock.allpairs`) on
  the same states, and the ratio;
- the two schemes side by side (numerics.scheme = paper and riemann, both with the fixed
  step numerics.dt = 1e-4, so only their rates differ; riemann with its own alpha_rho and
  omega), and the adaptive step (riemann with numerics.dt = null: cfl 0.1, one more pair
  loop, `step_length`, per step), on zisis2013 at n_l = 400 and 1600: ns per particle-step
  of whole runs (solver.run), and of the pair kernels alone (`pair_rates`,
  `riemann_pair_rates`, `step_length`, each called in a compiled loop on one state, the
  t = 0.2 state of the paper run). The repetitions of the variants are interleaved (a
  noisy machine slows all alike) and their medians compared; written to
  benchmarks/results/solver_schemes.json and .md.

Run: python benchmarks/bench_solver.py   (about two minutes)
     python benchmarks/bench_solver.py --schemes-only   (the schemes alone, about a minute)
"""

import argparse
import json
import os
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import numpy as np
from numba import njit

from sphshock.scene import load_scene
from sphshock.sph import allpairs
from sphshock.sph.effects import plan_effects
from sphshock.sph.kernels import SWITCHES, rates, step_length
from sphshock.sph.kernels.paper import pair_rates
from sphshock.sph.kernels.riemann import riemann_pair_rates
from sphshock.sph.run_state import RunState
from sphshock.sph.schemes import scheme_for
from sphshock.sph.solver import make_particles, run

RESULTS = Path(__file__).parent / "results"

CHILD = """
import json, sys, time
t0 = time.perf_counter()
from sphshock.scene import load_scene
from sphshock.sph.solver import run
scene = load_scene("zisis2013", ["n_per_length=100", "t_end=0.01", "output_times=[]"])
result = run(scene, progress=False)
print(json.dumps({"compile_seconds": result.compile_seconds,
                  "process_seconds": time.perf_counter() - t0,
                  "rho_sum": float(result.states[-1]["rho"].sum())}))
"""


def child_run(cache_dir: str, count: int = 1) -> list[dict]:
    """Start `count` new Python processes at once on one Numba cache directory."""
    env = dict(os.environ, NUMBA_CACHE_DIR=cache_dir)
    procs = [
        subprocess.Popen([sys.executable, "-c", CHILD], env=env, stdout=subprocess.PIPE, text=True)
        for _ in range(count)
    ]
    out = []
    for proc in procs:
        stdout, _ = proc.communicate()
        if proc.returncode != 0:
            raise SystemExit(f"a benchmark child process failed (exit {proc.returncode})")
        out.append(json.loads(stdout))
    return out


def solver_speed(n_per_length: int, repeats: int = 5) -> dict:
    """The fastest of `repeats` runs (after one to warm up): a shared machine only ever
    makes a run slower, so the minimum is the machine's speed."""
    scene = load_scene("zisis2013", [f"n_per_length={n_per_length}"])
    run(scene, progress=False)  # warm
    result = min((run(scene, progress=False) for _ in range(repeats)), key=lambda r: r.wall_seconds)
    return {
        "n_per_length": n_per_length,
        "particles": result.particles.count,
        "steps": result.steps,
        "wall_seconds": result.wall_seconds,
        "particle_steps_per_second": result.particle_steps_per_second,
        "ns_per_particle_step": 1e9 / result.particle_steps_per_second,
        "seconds_per_step": result.wall_seconds / result.steps,
        "states": result.states,
        "particles_obj": result.particles,
        "scene": scene,
    }


def allpairs_seconds_per_step(bench: dict, repeats: int) -> float:
    """Time the all-pairs rates on the run's own output states."""
    scene, particles = bench["scene"], bench["particles_obj"]
    num = scene.numerics
    plan = plan_effects(scene)
    states = bench["states"]
    start = time.perf_counter()
    for k in range(repeats):
        allpairs.state_rates(states[k % len(states)], particles, num, plan)
    return (time.perf_counter() - start) / repeats


# The variants of the scheme comparison: overrides of zisis2013 (n_per_length added).
FIXED_DT = 1e-4  # the scene's own; below the CFL limit (20) at n_l = 1600 (2.5e-4)
VARIANTS = {
    "paper": [f"numerics.dt={FIXED_DT}"],
    "riemann": ["numerics.scheme=riemann", "numerics.alpha_rho=null", f"numerics.dt={FIXED_DT}"],
    "riemann_adaptive": ["numerics.scheme=riemann", "numerics.alpha_rho=null", "numerics.dt=null"],
}
KERNEL_STATE_TIME = 0.2  # the state the kernels alone are timed on (shocks in every layer)


def run_ns_per_particle_step(scene) -> tuple[float, object]:
    result = run(scene, progress=False)
    if not result.completed:
        raise SystemExit(f"benchmark run failed: {result.failure['message']}")
    return 1e9 * result.wall_seconds / (result.steps * result.particles.count), result


def interleaved(timers: dict, rounds: int) -> dict:
    """Call each timer (no argument, returns a time) once per round, in an order rotated from
    round to round, after one call each to warm up: {name: list of times}."""
    names = list(timers)
    for name in names:
        timers[name]()
    times = {name: [] for name in names}
    for r in range(rounds):
        for name in names[r % len(names) :] + names[: r % len(names)]:
            times[name].append(timers[name]())
    return times


@njit
def _loop_pair_rates(reps, x, stage, fixed, work, pairs, par, sw):
    for _ in range(reps):
        pair_rates(x, stage, fixed, work, pairs, par, sw)


@njit
def _loop_riemann_pair_rates(reps, x, stage, fixed, work, pairs, par, sw):
    for _ in range(reps):
        riemann_pair_rates(x, stage, fixed, work, pairs, par, sw)


@njit
def _loop_step_length(reps, stage, pairs, contacts, cfl, approach):
    smallest = np.inf
    for _ in range(reps):
        length = step_length(
            stage.u, stage.h, stage.sound, stage.du, pairs.start, pairs.j, contacts, contacts,
            cfl, approach,
        )  # fmt: skip
        smallest = min(smallest, length)
    return smallest


def kernel_timers(n_per_length: int, target_calls: float = 2e6) -> tuple[dict, dict]:
    """Timers (ns per particle per call) of the pair kernels alone, on one state: the paper
    run's state at KERNEL_STATE_TIME, its rates' inputs prepared by `kernels.rates` with
    each scheme's own switches and parameters. Returns (timers, facts)."""
    base = [f"n_per_length={n_per_length}", f"t_end={KERNEL_STATE_TIME}", "output_times=[]"]
    scenes = {name: load_scene("zisis2013", base + VARIANTS[name]) for name in VARIANTS}
    snapshot = run(scenes["paper"], progress=False).states[-1]
    prepared = {}
    for name in ("paper", "riemann"):
        scene = scenes[name]
        scheme = scheme_for(scene.numerics, plan_effects(scene))
        state = RunState(make_particles(scene), scene, scheme)
        stage = state.stage._replace(**{k: snapshot[k].copy() for k in ("u", "rho")})
        x = snapshot["x"].copy()
        sw = state.switches
        npairs = rates(
            x, stage, state.fixed, state.work, state.pairs, state.bodies, state.params, sw,
            sw.riemann, sw.total_lagrangian,
        )  # fmt: skip
        if npairs < 0:
            raise SystemExit("benchmark: pair buffers too small")
        prepared[name] = (state, stage, x, npairs)

    count = prepared["paper"][2].size
    reps = max(1, int(target_calls / count))

    def args(name):
        state, stage, x, _ = prepared[name]
        return x, stage, state.fixed, state.work, state.pairs, state.params, state.switches

    def timed(call):
        def timer():
            start = time.perf_counter()
            call()
            return 1e9 * (time.perf_counter() - start) / (reps * count)

        return timer

    state, stage, _, _ = prepared["riemann"]
    none = np.zeros(0, np.int64)
    timers = {
        "paper": timed(lambda: _loop_pair_rates(reps, *args("paper"))),
        "riemann": timed(lambda: _loop_riemann_pair_rates(reps, *args("riemann"))),
        "step_length": timed(
            lambda: _loop_step_length(reps, stage, state.pairs, none, 0.1, state.work.approach)
        ),
    }
    facts = {
        "pairs": prepared["paper"][3],
        "calls_per_timing": reps,
        "switches": {
            name: [s for s in SWITCHES if getattr(prepared[name][0].switches, s)]
            for name in prepared
        },
    }
    return timers, facts


def median(values) -> float:
    return float(np.median(values))


def paired_median(times: dict, a: str, b: str) -> float:
    """The median over rounds of time a / time b within one round: both were taken within
    moments of each other, so a slow spell of the machine mostly cancels."""
    return median(np.array(times[a]) / np.array(times[b]))


def scheme_comparison(n_per_length: int, run_rounds: int, kernel_rounds: int = 31) -> dict:
    """The schemes and the adaptive step side by side at one n_per_length: whole runs and
    the kernels alone, each timed in interleaved rounds."""
    scenes = {
        name: load_scene("zisis2013", [f"n_per_length={n_per_length}", *overrides])
        for name, overrides in VARIANTS.items()
    }
    last = {}

    def run_timer(name):
        def timer():
            ns, last[name] = run_ns_per_particle_step(scenes[name])
            return ns

        return timer

    runs = interleaved({name: run_timer(name) for name in scenes}, run_rounds)
    timers, facts = kernel_timers(n_per_length)
    kernel = interleaved(timers, kernel_rounds)

    run_med = {name: median(v) for name, v in runs.items()}
    kernel_med = {name: median(v) for name, v in kernel.items()}
    adaptive = paired_median(runs, "riemann_adaptive", "riemann")
    return {
        "n_per_length": n_per_length,
        "particles": last["paper"].particles.count,
        "steps": {name: last[name].steps for name in scenes},
        "dt_fixed": FIXED_DT,
        "alpha_rho": {name: scenes[name].numerics.alpha_rho for name in scenes},
        "omega": {name: scenes[name].numerics.omega for name in scenes},
        "run_rounds": run_rounds,
        "kernel_rounds": kernel_rounds,
        "kernel_state_time": KERNEL_STATE_TIME,
        **facts,
        # whole runs: solver.run wall time / (steps * particles), medians and per-round ratios
        "run_ns_per_particle_step": run_med,
        "run_ns_per_particle_step_all": runs,
        "run_ratio_riemann_to_paper": paired_median(runs, "riemann", "paper"),
        "adaptive_overhead_fraction": adaptive - 1.0,
        "adaptive_overhead_ns_per_particle_step": (adaptive - 1.0) * run_med["riemann"],
        # the kernels alone: ns per particle per call
        "kernel_ns_per_particle": kernel_med,
        "kernel_ns_per_particle_all": kernel,
        "kernel_ratio_riemann_to_paper": paired_median(kernel, "riemann", "paper"),
        "kernel_step_length_to_riemann": paired_median(kernel, "step_length", "riemann"),
    }


def schemes_table(rows: list[dict]) -> list[str]:
    """The comparison as Markdown table lines (printed and written to the .md)."""
    lines = [
        "| n_l | N | paper run | riemann run | ratio | adaptive run | adaptive overhead "
        "| paper kernel | riemann kernel | ratio | step_length kernel |",
        "|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|",
    ]
    for r in rows:
        run_ns, kern = r["run_ns_per_particle_step"], r["kernel_ns_per_particle"]
        lines.append(
            f"| {r['n_per_length']} | {r['particles']} | {run_ns['paper']:.1f} "
            f"| {run_ns['riemann']:.1f} | {r['run_ratio_riemann_to_paper']:.3f} "
            f"| {run_ns['riemann_adaptive']:.1f} "
            f"| {r['adaptive_overhead_ns_per_particle_step']:+.1f} "
            f"({100 * r['adaptive_overhead_fraction']:+.0f}%) "
            f"| {kern['paper']:.1f} | {kern['riemann']:.1f} "
            f"| {r['kernel_ratio_riemann_to_paper']:.3f} | {kern['step_length']:.1f} |"
        )
    return lines


def run_scheme_comparison() -> None:
    rows = [scheme_comparison(400, run_rounds=11), scheme_comparison(1600, run_rounds=5)]
    title = (
        f"sphshock schemes (zisis2013 to t = 0.35, one core): ns per particle-step, medians "
        f"of interleaved repetitions; runs: solver.run, paper and riemann at dt = {FIXED_DT:g}, "
        f"adaptive = riemann with numerics.dt = null (cfl 0.1, plus `step_length`); kernels: "
        f"the pair loop alone on the t = {KERNEL_STATE_TIME} state (ns per particle per call); "
        f"ratios and the overhead: medians of the ratios within each round"
    )
    table = schemes_table(rows)
    print(title)
    print("\n".join(table))
    for r in rows:
        steps = ", ".join(f"{k} {v}" for k, v in r["steps"].items())
        share = (
            r["kernel_ns_per_particle"]["step_length"] / r["run_ns_per_particle_step"]["riemann"]
        )
        print(
            f"  n_l = {r['n_per_length']}: steps {steps}; {r['pairs']} pairs; step_length alone "
            f"{100 * share:.0f}% of a fixed riemann step; riemann kernel within 1.1x of paper: "
            f"{'yes' if r['kernel_ratio_riemann_to_paper'] <= 1.1 else 'NO'} (kernel), "
            f"{'yes' if r['run_ratio_riemann_to_paper'] <= 1.1 else 'NO'} (run)"
        )

    RESULTS.mkdir(exist_ok=True)
    date = time.strftime("%Y-%m-%d %H:%M:%S")
    out = RESULTS / "solver_schemes.json"
    out.write_text(json.dumps({"runs": rows, "date": date}, indent=2))
    md = RESULTS / "solver_schemes.md"
    md.write_text(
        f"{title}\n\nMeasured {date}; `python benchmarks/bench_solver.py`.\n\n"
        + "\n".join(table)
        + "\n"
    )
    print(f"wrote {out} and {md}")


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument(
        "--schemes-only", action="store_true", help="only the paper/riemann/adaptive comparison"
    )
    if not parser.parse_args().schemes_only:
        solver_benchmark()
    run_scheme_comparison()


def solver_benchmark() -> None:
    with tempfile.TemporaryDirectory() as cold, tempfile.TemporaryDirectory() as shared:
        first = child_run(cold)[0]
        second = child_run(cold)[0]
        together = child_run(shared, count=2)
    cache = {
        "cold_compile_seconds": first["compile_seconds"],
        "cached_load_seconds": second["compile_seconds"],
        "concurrent_compile_seconds": [c["compile_seconds"] for c in together],
        "concurrent_results_equal": len({c["rho_sum"] for c in together + [first]}) == 1,
    }

    rows = []
    for n, repeats in ((400, 200), (1600, 30)):
        bench = solver_speed(n)
        np_step = allpairs_seconds_per_step(bench, repeats)
        rows.append(
            {k: v for k, v in bench.items() if k not in ("states", "particles_obj", "scene")}
            | {
                "allpairs_seconds_per_step": np_step,
                "speedup_vs_allpairs": np_step / bench["seconds_per_step"],
            }
        )

    print("sphshock solver benchmark (zisis2013 to t = 0.35, dt = 1e-4, one core)")
    print(
        f"{'n_l':>6} {'N':>6} {'steps':>6} {'wall s':>8} {'Mpart-steps/s':>14} "
        f"{'ns/part-step':>13} {'all-pairs s/step':>17} {'speed-up':>9}"
    )
    for r in rows:
        print(
            f"{r['n_per_length']:>6} {r['particles']:>6} {r['steps']:>6} "
            f"{r['wall_seconds']:>8.3f} {r['particle_steps_per_second'] / 1e6:>14.2f} "
            f"{r['ns_per_particle_step']:>13.1f} {r['allpairs_seconds_per_step']:>17.5f} "
            f"{r['speedup_vs_allpairs']:>8.0f}x"
        )
    print(
        f"JIT compile, new process, empty cache: {cache['cold_compile_seconds']:.2f} s; "
        f"new process, warm cache: {cache['cached_load_seconds']:.2f} s"
    )
    print(
        f"two processes at once on an empty cache: compile/load "
        f"{', '.join(f'{s:.2f} s' for s in cache['concurrent_compile_seconds'])}; "
        f"identical results: {cache['concurrent_results_equal']}"
    )

    RESULTS.mkdir(exist_ok=True)
    out = RESULTS / "solver.json"
    out.write_text(
        json.dumps(
            {"runs": rows, "cache": cache, "date": time.strftime("%Y-%m-%d %H:%M:%S")}, indent=2
        )
    )
    print(f"wrote {out}")


if __name__ == "__main__":
    main()
