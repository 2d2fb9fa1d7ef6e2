"""Cost of the energy equation (issue 20): one compiled run of the barotropic riemann scheme
against the same impact with an energy-dependent EoS (schemes.EnergyScheme).

The scene is `homogeneous` (a projectile at u = 1 on a target of the same material, n_l 400,
t = 0.35, adaptive step cfl 0.1): barotropic (rho0 = 1, Ca = 1, c = 1), then a stiffened gas
and a Mie-Grueneisen solid with the same reference density and sound speed (gamma = 2,
p_inf = 1/2; C0 = 1, s = 1.5, Gamma0 = 2). The shock differs (the EoS are not the same
beyond the acoustic limit), so the cost compared is per particle-step. Each variant is
compiled (warmed) first; the repetitions are interleaved and the medians compared. Writes
the ratios (not timed assertions) to benchmarks/results/energy.json and .md.

Run: python benchmarks/bench_energy.py   (about half a minute)
"""

import json
import statistics
import time
from pathlib import Path

from sphshock.scene import load_scene
from sphshock.sph.effects import plan_effects
from sphshock.sph.solver import run

OUT = Path(__file__).parent / "results"
REPEATS = 5
BASE = {"numerics.scheme": "riemann", "numerics.dt": None, "n_per_length": 400}
STIFFENED = {"eos": "stiffened_gas", "gamma": 2.0, "p_inf": 0.5, "rho0": 1.0, "p0": 0.0}
SOLID = {"eos": "mie_gruneisen", "rho0": 1.0, "C0": 1.0, "s": 1.5, "Gamma0": 2.0}
VARIANTS = {
    "barotropic (riemann)": {},
    "stiffened gas (riemann + energy)": {
        "materials.alpha": STIFFENED,
        "materials.gamma": STIFFENED,
    },
    "Mie-Grueneisen (riemann + energy)": {"materials.alpha": SOLID, "materials.gamma": SOLID},
}


def main():
    scenes = {}
    for name, materials in VARIANTS.items():
        scenes[name] = load_scene("homogeneous", {**BASE, **materials})
    walls = {v: [] for v in scenes}
    steps, particles = {}, {}
    for scene in scenes.values():
        run(scene, plan_effects(scene), progress=False)  # compile or load
    for _ in range(REPEATS):
        for v, scene in scenes.items():
            start = time.perf_counter()
            result = run(scene, plan_effects(scene), progress=False)
            walls[v].append(time.perf_counter() - start)
            steps[v], particles[v] = result.steps, result.particles.count
            assert result.completed, result.failure
    base = "barotropic (riemann)"
    rows = {}
    for v in scenes:
        med = statistics.median(walls[v])
        rows[v] = {
            "wall_seconds_median": med,
            "steps": steps[v],
            "ns_per_particle_step": 1e9 * med / (steps[v] * particles[v]),
        }
    for v in rows:
        rows[v]["cost_ratio_per_particle_step"] = (
            rows[v]["ns_per_particle_step"] / rows[base]["ns_per_particle_step"]
        )
    OUT.mkdir(exist_ok=True)
    (OUT / "energy.json").write_text(json.dumps(rows, indent=1) + "\n")
    lines = [
        "| variant | steps | wall [s] | ns per particle-step | ratio |",
        "|---|---|---|---|---|",
    ]
    lines += [
        f"| {v} | {r['steps']} | {r['wall_seconds_median']:.3f} | "
        f"{r['ns_per_particle_step']:.0f} | {r['cost_ratio_per_particle_step']:.2f} |"
        for v, r in rows.items()
    ]
    (OUT / "energy.md").write_text("\n".join(lines) + "\n")
    print("\n".join(lines))


if __name__ == "__main__":
    main()
