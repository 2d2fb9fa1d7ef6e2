"""Two versions of the package side by side: speed per particle-step and cold compile time.

For a refactor that must not change speed (issue 26): this checkout against another (a
clone at an earlier commit, with the Python that has its dependencies), on the cases of
bench_solver (zisis2013, paper and riemann, fixed and adaptive step, n_l 400 and 1600),
bench_energy (homogeneous, barotropic, stiffened gas and Mie-Grueneisen, riemann adaptive)
and bench_effects (the eight effect combinations of zisis2013 at n_l 1600, u = 0.1), and a
total-Lagrangian run (hard-receding). Only the public API both versions share is used
(`scene.load_scene`, `sph.solver.run`).

Each round starts one process per version (in alternating order), which runs every case
three times after a warm-up run and prints its ns per particle-step of CPU time (the
fastest of the three; the run is one thread, so its CPU time is what a busy machine
disturbs least, and the wall time is recorded beside it); the ratio this/other is taken
within each round and its median over the rounds reported. The cold compile: one process
per version on an empty Numba cache compiles the variants of paper, riemann, the energy
equation and total-Lagrangian SPH in turn (`RunResult.compile_seconds` of a short run of each).
Every case must give the same final state in both versions (its rho summed, as hex).

Writes benchmarks/results/versions.json and .md, with the CPU model and load averages.
Run: python benchmarks/bench_versions.py --other /path/to/clone [--other-python PY]
     [--rounds 5]   (about three minutes)
"""

import argparse
import json
import os
import platform
import subprocess
import sys
import tempfile
from pathlib import Path

import numpy as np

RESULTS = Path(__file__).parent / "results"
STIFFENED = '{"eos": "stiffened_gas", "gamma": 2.0, "p_inf": 0.5, "rho0": 1.0, "p0": 0.0}'
SOLID = '{"eos": "mie_gruneisen", "rho0": 1.0, "C0": 1.0, "s": 1.5, "Gamma0": 2.0}'
RIEMANN_ADAPTIVE = ["numerics.scheme=riemann", "numerics.alpha_rho=null", "numerics.dt=null"]
ENERGY_BASE = ["numerics.scheme=riemann", "numerics.dt=null", "n_per_length=400"]
EFFECTS_BASE = ["n_per_length=1600", "t_end=0.1", "output_times=[]", "layers.0.u=0.1"]
CASES = {
    "solver: paper n400": ("zisis2013", ["n_per_length=400"]),
    "solver: paper n1600": ("zisis2013", ["n_per_length=1600", "t_end=0.1", "output_times=[]"]),
    "solver: riemann dt n400": (
        "zisis2013",
        ["n_per_length=400", "numerics.scheme=riemann", "numerics.alpha_rho=null"],
    ),
    "solver: riemann adaptive n400": ("zisis2013", ["n_per_length=400", *RIEMANN_ADAPTIVE]),
    "solver: riemann adaptive n1600": (
        "zisis2013",
        ["n_per_length=1600", "t_end=0.1", "output_times=[]", *RIEMANN_ADAPTIVE],
    ),
    "energy: barotropic": ("homogeneous", ENERGY_BASE),
    "energy: stiffened gas": (
        "homogeneous",
        [*ENERGY_BASE, f"materials.alpha={STIFFENED}", f"materials.gamma={STIFFENED}"],
    ),
    "energy: Mie-Grueneisen": (
        "homogeneous",
        [*ENERGY_BASE, f"materials.alpha={SOLID}", f"materials.gamma={SOLID}"],
    ),
    "tension: total-Lagrangian": (
        "hard-receding",
        ["numerics.scheme=riemann", "numerics.tension=total_lagrangian"],
    ),
}
for _combo in range(8):
    _words = [
        f"effects.{name}={'on' if not (_combo >> k) & 1 else 'off'}"
        for k, name in enumerate(("variable_h", "viscosity", "mass_flux"))
    ]
    CASES["effects: " + " ".join(w.split(".")[1] for w in _words)] = (
        "zisis2013",
        [*EFFECTS_BASE, *_words],
    )
SHORT = ["n_per_length=50", "t_end=0.01", "output_times=[]"]
COMPILE_CASES = {
    "paper": ("zisis2013", SHORT),
    "riemann": ("zisis2013", [*SHORT, *RIEMANN_ADAPTIVE]),
    "energy": ("sod", SHORT),
    "total_lagrangian": ("hard-receding", [*SHORT, *CASES["tension: total-Lagrangian"][1]]),
}

CHILD = """
import json, sys
from sphshock.scene import load_scene
from sphshock.sph.solver import run
cases = json.loads(sys.argv[1])
REPEATS = 3
out = {}
for name, (scene, sets) in cases.items():
    scene = load_scene(scene, sets)
    run(scene, progress=False)
    results = [run(scene, progress=False) for _ in range(REPEATS)]
    result = min(results, key=lambda r: r.cpu_seconds)
    assert result.completed, (name, result.failure)
    per = 1e9 / (result.steps * result.particles.count)
    out[name] = {
        "ns": per * result.cpu_seconds,
        "wall_ns": per * min(r.wall_seconds for r in results),
        "rho": float(result.states[-1]["rho"].sum()).hex(),
    }
print(json.dumps(out))
"""

COMPILE_CHILD = """
import json, sys
from sphshock.scene import load_scene
from sphshock.sph.solver import run
out = {}
for name, (scene, sets) in json.loads(sys.argv[1]).items():
    out[name] = run(load_scene(scene, sets), progress=False).compile_seconds
print(json.dumps(out))
"""


def child(python: str, root: Path, code: str, cases: dict, env=None) -> dict:
    env = {**os.environ, **(env or {}), "PYTHONPATH": str(root)}
    done = subprocess.run(
        [python, "-c", code, json.dumps(cases)], env=env, capture_output=True, text=True
    )
    if done.returncode:
        raise SystemExit(f"benchmark child of {root} failed:\n{done.stderr[-2000:]}")
    return json.loads(done.stdout)


def cpu_model() -> str:
    for line in Path("/proc/cpuinfo").read_text().splitlines():
        if line.startswith("model name"):
            return line.split(":", 1)[1].strip()
    return platform.processor()


def git_head(root: Path) -> str:
    done = subprocess.run(["git", "-C", str(root), "rev-parse", "--short", "HEAD"], **PIPE)
    return done.stdout.strip() or "?"


PIPE = {"capture_output": True, "text": True}


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--other", type=Path, required=True, help="the other checkout")
    parser.add_argument("--other-python", default=sys.executable)
    parser.add_argument("--rounds", type=int, default=5)
    args = parser.parse_args()
    here = Path(__file__).resolve().parents[1]
    versions = {"this": (sys.executable, here), "other": (args.other_python, args.other)}
    load = [os.getloadavg()]
    compile_seconds = {}
    for name, (python, root) in versions.items():
        with tempfile.TemporaryDirectory() as cache:
            env = {"NUMBA_CACHE_DIR": cache}
            compile_seconds[name] = child(python, root, COMPILE_CHILD, COMPILE_CASES, env)
    times = {name: [] for name in versions}
    for r in range(args.rounds):
        order = list(versions) if r % 2 == 0 else list(versions)[::-1]
        for name in order:
            times[name].append(child(*versions[name], CHILD, CASES))
        load.append(os.getloadavg())
        print(f"round {r + 1}/{args.rounds} done, load {load[-1][0]:.2f}", file=sys.stderr)
    rows = {}
    for case in CASES:
        this = np.array([t[case]["ns"] for t in times["this"]])
        other = np.array([t[case]["ns"] for t in times["other"]])
        same = {t[case]["rho"] for t in times["this"]} == {t[case]["rho"] for t in times["other"]}
        wall = np.array([t[case]["wall_ns"] for t in times["this"]]) / np.array(
            [t[case]["wall_ns"] for t in times["other"]]
        )
        rows[case] = {
            "this_ns_median": float(np.median(this)),
            "other_ns_median": float(np.median(other)),
            "ratio_median": float(np.median(this / other)),
            "ratio_range": [float((this / other).min()), float((this / other).max())],
            "wall_ratio_median": float(np.median(wall)),
            "same_result": same,
        }
    report = {
        "cpu": cpu_model(),
        "cores": os.cpu_count(),
        "load_average_1_5_15": load,
        "this": f"{here} @ {git_head(here)}",
        "other": f"{args.other} @ {git_head(args.other)}",
        "rounds": args.rounds,
        "cases": rows,
        "cold_compile_seconds": compile_seconds,
    }
    RESULTS.mkdir(exist_ok=True)
    (RESULTS / "versions.json").write_text(json.dumps(report, indent=2) + "\n")
    lines = [
        f"CPU {report['cpu']}, {report['cores']} cores; this {report['this']}, "
        f"other {report['other']}; {args.rounds} rounds; load average (1 min) "
        + ", ".join(f"{x[0]:.2f}" for x in load),
        "",
        "| case | this ns/particle-step (CPU) | other | this/other (median, range) | "
        "wall this/other | same result |",
        "|---|---|---|---|---|---|",
    ]
    for case, row in rows.items():
        low, high = row["ratio_range"]
        lines.append(
            f"| {case} | {row['this_ns_median']:.1f} | {row['other_ns_median']:.1f} | "
            f"{row['ratio_median']:.3f} ({low:.3f}-{high:.3f}) | {row['wall_ratio_median']:.3f} | "
            f"{row['same_result']} |"
        )
    lines += ["", "| cold compile (s) | this | other |", "|---|---|---|"]
    for variant in COMPILE_CASES:
        this, other = compile_seconds["this"][variant], compile_seconds["other"][variant]
        lines.append(f"| {variant} | {this:.2f} | {other:.2f} |")
    total = {k: sum(v.values()) for k, v in compile_seconds.items()}
    lines.append(f"| total | {total['this']:.2f} | {total['other']:.2f} |")
    text = "\n".join(lines) + "\n"
    (RESULTS / "versions.md").write_text(text)
    print(text)


if __name__ == "__main__":
    main()
