"""Benchmark of the solver: speed per particle-step, compile and cache, and all-pairs NumPy.

Prints, side by side in one run, and writes benchmarks/results/solver.json:
- particle-steps per second and ns per particle-step of the Numba solver on
  zisis2013 at n_l = 400 (to t = 0.35) and n_l = 1600;
- the JIT compile time in a new process with an empty Numba cache, the time a
  second new process needs to load the cache, and two processes started at once
  on an empty cache (both must finish, with the same result);
- the time per step of the all-pairs NumPy evaluation (`sphshock.allpairs`) on
  the same states, and the ratio.

Run: python benchmarks/bench_solver.py   (about a minute)
"""

import json
import os
import subprocess
import sys
import tempfile
import time
from pathlib import Path

from sphshock.scene import load_scene
from sphshock.sph import allpairs
from sphshock.sph.effects import plan_effects
from sphshock.sph.solver import run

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


def main() -> None:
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
