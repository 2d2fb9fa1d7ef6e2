"""Benchmark: particle-steps per second of every effect combination, side by side.

zisis2013 at n_l = 1600 to t = 0.1 (1000 steps of 1760 particles) with the
projectile slowed to u = 0.1: at u = 1 a run without viscosity loses particle
order within 8 steps (particles cross at the impact), which would time 8 steps,
not a run. Each of the eight combinations of variable_h, viscosity and mass_flux run in turn, three
rounds interleaved so that machine noise hits all alike; the best round counts.
Checks, and prints, that turning any effect off makes the run faster and that
the all-off kernel is at least 1.5x faster than all-on. Writes
benchmarks/results/effects.json.

Run: python benchmarks/bench_effects.py   (about half a minute)
"""

import itertools
import json
import time
from pathlib import Path

from sphshock.scene import load_scene
from sphshock.sph.effects import EFFECTS, plan_effects
from sphshock.sph.solver import run

RESULTS = Path(__file__).parent / "results"
ROUNDS = 3


def scene_for(switches):
    words = [f"effects.{name}={'on' if on else 'off'}" for name, on in zip(EFFECTS, switches)]
    return load_scene(
        "zisis2013", ["n_per_length=1600", "t_end=0.1", "output_times=[]", "layers.0.u=0.1", *words]
    )


def main() -> None:
    combos = list(itertools.product([True, False], repeat=3))
    scenes = {c: scene_for(c) for c in combos}
    for c in combos:  # compile or load every kernel first
        run(scenes[c].model_copy(update={"t_end": 0.001}), progress=False)
    best = {c: 0.0 for c in combos}
    for _ in range(ROUNDS):
        for c in combos:
            result = run(scenes[c], plan_effects(scenes[c]), progress=False)
            assert result.completed, result.failure
            best[c] = max(best[c], result.particle_steps_per_second)

    def label(c):
        return " ".join(f"{name}={'on' if on else 'off'}" for name, on in zip(EFFECTS, c))

    print(f"zisis2013 with u = 0.1, n_l = 1600, t = 0.1: best of {ROUNDS} rounds")
    print(f"{'effects':<48} {'Mpart-steps/s':>14} {'ns/part-step':>13} {'vs all-on':>10}")
    all_on = best[(True, True, True)]
    for c in combos:
        print(
            f"{label(c):<48} {best[c] / 1e6:>14.2f} {1e9 / best[c]:>13.1f} "
            f"{best[c] / all_on:>9.2f}x"
        )

    # every combination with one more effect off must be faster
    checks = []
    for c in combos:
        for k in range(3):
            if c[k]:
                off = tuple(False if i == k else v for i, v in enumerate(c))
                checks.append(
                    {
                        "on": label(c),
                        "off": label(off),
                        "speedup": best[off] / best[c],
                        "faster": best[off] > best[c],
                    }
                )
    slower = [ch for ch in checks if not ch["faster"]]
    ratio = best[(False, False, False)] / all_on
    print(
        f"turning one effect off is faster in {len(checks) - len(slower)} of {len(checks)} "
        f"cases"
        + (
            ""
            if not slower
            else ": not in "
            + "; ".join(f"{ch['on']} -> {ch['off']} ({ch['speedup']:.3f}x)" for ch in slower)
        )
    )
    print(f"all-off vs all-on: {ratio:.2f}x (goal >= 1.5x): {'met' if ratio >= 1.5 else 'NOT met'}")

    RESULTS.mkdir(exist_ok=True)
    out = RESULTS / "effects.json"
    out.write_text(
        json.dumps(
            {
                "particle_steps_per_second": {label(c): best[c] for c in combos},
                "checks": checks,
                "all_off_vs_all_on": ratio,
                "date": time.strftime("%Y-%m-%d %H:%M:%S"),
            },
            indent=2,
        )
    )
    print(f"wrote {out}")


if __name__ == "__main__":
    main()
