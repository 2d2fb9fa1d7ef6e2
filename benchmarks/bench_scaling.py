"""Benchmark: how the cost of a run grows with resolution, the solver against all-pairs NumPy.

zisis2013 to the fixed end time t = 0.35 with dt following h (numerics.cfl = 0.1, so
dt = 1e-4 at n_l = 400): the number of particles N and the number of steps both grow
like n_l. In one run, side by side at each n_l:

- the Numba solver (`sphshock.solver.run`), whole runs, best of ROUNDS (its neighbour
  search is O(N) per step, so its time should grow like n_l^2);
- the all-pairs NumPy rates (`sphshock.allpairs.rates`, dense N x N matrices, O(N^2) per
  step), timed over a few steps on the solver's own states and multiplied by the solver's
  step count (one rate evaluation per leapfrog step, eqs. 19a-f; the O(N) update of a
  step is left out), so its time should grow like n_l^3. Its largest n_l is lower: its
  matrices take about 30 N^2 doubles.

Fits the exponent e of time ~ n_l^e by least squares in log-log over n_l >= FIT_MIN_N
(the smallest runs are dominated by fixed per-step costs), prints a table and writes
benchmarks/results/scaling.json. A shared machine inflates every time; the exponents and
the ratios measured side by side in one run are what to compare.

Run: python benchmarks/bench_scaling.py   (about two minutes)
"""

import json
import time
from pathlib import Path

import numpy as np

from sphshock.analysis.work_precision import power_law_fit
from sphshock.scene import load_scene
from sphshock.sph import allpairs
from sphshock.sph.effects import plan_effects
from sphshock.sph.solver import run

RESULTS = Path(__file__).parent / "results"
SOLVER_N = (100, 200, 400, 800, 1600, 3200)
ALLPAIRS_N = (100, 200, 400, 800, 1600)
FIT_MIN_N = 200
ROUNDS = 2
ALLPAIRS_SECONDS = 1.0  # time at least this long (and at least 3 steps) per n_l


def scene_at(n: int):
    return load_scene("zisis2013", [f"n_per_length={n}", "numerics.dt=null", "numerics.cfl=0.1"])


def allpairs_seconds_per_step(scene, result) -> tuple[float, int]:
    """Mean time of one all-pairs rate evaluation over the run's output states."""
    num, plan, particles = scene.numerics, plan_effects(scene), result.particles
    states = result.states[1:] or result.states
    count, start = 0, time.perf_counter()
    while count < 3 or time.perf_counter() - start < ALLPAIRS_SECONDS:
        allpairs.state_rates(states[count % len(states)], particles, num, plan)
        count += 1
    return (time.perf_counter() - start) / count, count


def main() -> None:
    run(scene_at(100).model_copy(update={"t_end": 0.01}), progress=False)  # compile or load
    rows = {n: {"n_per_length": n, "solver_seconds": np.inf} for n in SOLVER_N}
    for _ in range(ROUNDS):
        for n in SOLVER_N:
            scene = scene_at(n)
            result = run(scene, progress=False)
            assert result.completed, result.failure
            row = rows[n]
            row.update(particles=result.particles.count, steps=result.steps, dt=result.dt)
            row["solver_seconds"] = min(row["solver_seconds"], result.wall_seconds)
            if n in ALLPAIRS_N and "allpairs_seconds_per_step" not in row:
                per_step, evaluations = allpairs_seconds_per_step(scene, result)
                row.update(
                    allpairs_seconds_per_step=per_step,
                    allpairs_steps_timed=evaluations,
                    allpairs_seconds=per_step * result.steps,
                )
    table = [rows[n] for n in SOLVER_N]
    for row in table:
        row["solver_seconds_per_step"] = row["solver_seconds"] / row["steps"]
        row["solver_ns_per_particle_step"] = 1e9 * row["solver_seconds_per_step"] / row["particles"]
        if "allpairs_seconds" in row:
            row["allpairs_over_solver"] = row["allpairs_seconds"] / row["solver_seconds"]

    def fit(key, ns):
        points = [
            (r["n_per_length"], r[key])
            for r in table
            if r["n_per_length"] in ns and r["n_per_length"] >= FIT_MIN_N and key in r
        ]
        slope, stderr, count = power_law_fit(*zip(*points))
        return {"exponent": slope, "stderr": stderr, "points": count}

    fits = {
        "solver_total": fit("solver_seconds", SOLVER_N),
        "solver_per_step": fit("solver_seconds_per_step", SOLVER_N),
        "allpairs_total": fit("allpairs_seconds", ALLPAIRS_N),
        "allpairs_per_step": fit("allpairs_seconds_per_step", ALLPAIRS_N),
        "steps": fit("steps", SOLVER_N),
    }

    print("sphshock scaling benchmark: zisis2013 to t = 0.35, dt following h (cfl 0.1), one core")
    print(
        f"{'n_l':>6} {'N':>6} {'steps':>6} {'solver s':>9} {'ns/part-step':>13} "
        f"{'all-pairs s/step':>17} {'all-pairs s (scaled)':>21} {'ratio':>8}"
    )
    for r in table:
        ap = (
            f"{r['allpairs_seconds_per_step']:>17.5f} {r['allpairs_seconds']:>21.1f} "
            f"{r['allpairs_over_solver']:>7.0f}x"
            if "allpairs_seconds" in r
            else f"{'-':>17} {'-':>21} {'-':>8}"
        )
        print(
            f"{r['n_per_length']:>6} {r['particles']:>6} {r['steps']:>6} "
            f"{r['solver_seconds']:>9.3f} {r['solver_ns_per_particle_step']:>13.1f} {ap}"
        )
    print(f"fitted exponents (time ~ n_l^e, n_l >= {FIT_MIN_N}, fixed end time):")
    for name, label in (
        ("solver_total", "solver, whole run (expect ~2)"),
        ("allpairs_total", "all-pairs NumPy, whole run (expect ~3)"),
        ("solver_per_step", "solver, one step (expect ~1)"),
        ("allpairs_per_step", "all-pairs NumPy, one step (expect ~2)"),
        ("steps", "steps (exactly 1)"),
    ):
        f = fits[name]
        print(
            f"  {label:<42} e = {f['exponent']:.2f} ± {f['stderr']:.2f} ({f['points']} resolutions)"
        )

    RESULTS.mkdir(exist_ok=True)
    out = RESULTS / "scaling.json"
    out.write_text(
        json.dumps(
            {
                "scene": "zisis2013",
                "t_end": 0.35,
                "cfl": 0.1,
                "fit_min_n_per_length": FIT_MIN_N,
                "rounds": ROUNDS,
                "runs": table,
                "fits": fits,
                "date": time.strftime("%Y-%m-%d %H:%M:%S"),
            },
            indent=2,
        )
    )
    print(f"wrote {out}")


if __name__ == "__main__":
    main()
