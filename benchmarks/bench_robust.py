"""The targets of issue 27 (one robust scheme), today's `riemann` (first order,
numerics.reconstruction = none) beside the reconstructed one (van_albada) in one run, at the
scheme's own settings (kappa = 4, variable h, the adaptive step), against the exact solution.

Rows: the sandwich's first plateau and alpha*, beta* (n_l 200, 400, 800) and its alpha|beta
oscillation; the bilayers' worst headline plateau (Ca ratio 1, n_l 400); the L1 order of a
smooth acoustic pulse (n_l 100 ... 800); Sod's L1 rho at n 400 and the entropy rise at the
fan's tail; impacts into the same material at u = 3, 6, 10 (n_l 200); the cost per
particle-step of the sandwich at n_l 400 (medians of interleaved repeats, with the CPU).
Writes benchmarks/results/robust.json and robust.md.

Run: python benchmarks/bench_robust.py [--quick]   (about 2 minutes; --quick: n_l 400 only)
     python benchmarks/bench_robust.py --stability   (the bilayer grid's outcomes, n_l 100 ...
     400: benchmarks/results/robust_stability.json, about 4 minutes)
"""

import argparse
import json
import platform
import statistics
import subprocess
import time
from pathlib import Path

import numpy as np

from sphshock.analysis import acoustic_pulse
from sphshock.analysis import plateau_errors as errors
from sphshock.analysis.shock_tube import SOD_LEFT, SOD_RIGHT, sod_errors
from sphshock.exact.gas_riemann import gas_riemann
from sphshock.scene import load_scene
from sphshock.sph import output, solver
from sphshock.sph.effects import plan_effects

OUT = Path(__file__).parent / "results"
RIEMANN = {"scheme": "riemann", "dt": None}  # the scheme's own constants, the adaptive step
FIRST_ORDER = "riemann (first order)"
VARIANTS = {
    FIRST_ORDER: {**RIEMANN, "reconstruction": "none"},
    "riemann + van_albada": {**RIEMANN, "reconstruction": "van_albada"},
}


def cpu_model() -> str:
    try:
        out = subprocess.run(["lscpu"], capture_output=True, text=True, check=True).stdout
        return next(
            line.split(":", 1)[1].strip() for line in out.splitlines() if "Model name" in line
        )
    except (OSError, StopIteration, subprocess.CalledProcessError):
        return platform.processor() or "unknown"


def settings(variant, keys=None) -> list[str]:
    """The variant's numerics as --set overrides (only `keys` if given)."""
    numerics = VARIANTS[variant]
    return [
        f"numerics.{k}={'null' if v is None else v}"
        for k, v in numerics.items()
        if keys is None or k in keys
    ]


def run(name_or_scene, overrides=()):
    scene = load_scene(name_or_scene, list(overrides))
    return solver.run(scene, plan_effects(scene), progress=False)


def error_frame(result, times=None):
    return errors.error_table(output.run_dataset(result), times=times, n_cells=2000).to_dataframe()


def pick(frame, t, label):
    hit = frame[(abs(frame.time - t) < 1e-9) & frame.label.str.startswith(label)]
    return float(hit.iloc[0].rho_mean_bias if "plateau" in label else hit.iloc[0].oscillation)


def sandwich(variant, n):
    result = run("zisis2013", [*settings(variant), f"n_per_length={n}"])
    first = error_frame(result, [0.1])
    later = error_frame(result, [0.2])
    return {
        "first": pick(first, 0.1, "plateau 1 (gamma, shock | contact)"),
        "alpha*": pick(later, 0.2, "plateau 3 (alpha, rarefaction tail | contact)"),
        "beta*": pick(later, 0.2, "plateau 4 (beta, contact | shock)"),
        "oscillation": pick(later, 0.2, "interface alpha|beta"),
    }


def bilayer(variant, ratio, n=400):
    overrides = [*settings(variant), f"materials.beta.rho0={ratio!r}", "materials.beta.Ca=1.0"]
    overrides.append(f"n_per_length={n}")
    result = run("bilayer", overrides)
    if not result.completed:
        return {"worst": None, "failed": result.failure["message"]}
    frame = error_frame(result)
    plateaus = frame[(frame.kind == "plateau") & (frame.n_particles >= 5) & (frame.time > 0)]
    return {"worst": float(plateaus[plateaus.headline == 1].rho_mean_rel_error.max())}


def pulse_error(variant, n):
    return acoustic_pulse.l1_error(acoustic_pulse.run_pulse(n, VARIANTS[variant]))


def sod(variant, n, extra=()):
    result = run("sod", [f"n_per_length={n}", *settings(variant, ["reconstruction"]), *extra])
    state = result.states[-1]
    t = result.times[-1]
    err = sod_errors(state["x"], state["rho"], state["u"], state["p"], t, 1.0)
    fan = gas_riemann(SOD_LEFT, SOD_RIGHT).left_wave
    tail = 1.0 + fan.tail * t
    near = (state["x"] > tail - 0.04) & (state["x"] < tail)  # the fan's last 0.04
    entropy = state["p"][near] / state["rho"][near] ** 1.4 / (SOD_LEFT.p / SOD_LEFT.rho**1.4)
    return {"L1_rho": float(err["L1_rho"]), "entropy_rise_tail": float(entropy.mean() - 1.0)}


def impact(variant, u):
    result = run("homogeneous", [*settings(variant), f"layers.0.u={u}", "n_per_length=200"])
    return "ok" if result.completed else f"fails t = {result.failure['time']:.4f}"


def stability(variant) -> dict:
    """Each bilayer (rho0 ratio x Ca ratio) at n_l 100, 200, 400: ok, or how it stopped."""
    from sphshock.analysis.resolution import confirms

    out = {}
    for ratio in (1e-3, 1e-2, 0.1, 10.0, 100.0, 1000.0):
        for ca in (1e-4, 1.0, 100.0):
            cells = []
            for n in (100, 200, 400):
                beta = [f"materials.beta.rho0={ratio!r}", f"materials.beta.Ca={ca!r}"]
                result = run("bilayer", [*settings(variant), *beta, f"n_per_length={n}"])
                if result.completed:
                    cells.append("ok")
                    continue
                stop = result.failure
                flag = result.under_resolved
                exact = flag and confirms(result.scene, flag, n_cells=500)
                confirmed = " (the exact solution's too)" if exact else ""
                cells.append(f"{stop['status']} t = {stop['time']:.3f}{confirmed}")
            out[f"{ratio:g}:1, Ca ratio {ca:g}"] = cells
    return out


def cost(repeats=5):
    scenes = {v: load_scene("zisis2013", [*settings(v), "n_per_length=400"]) for v in VARIANTS}
    for scene in scenes.values():
        solver.run(scene, plan_effects(scene), progress=False)  # compile or load
    walls = {v: [] for v in scenes}
    work = {}
    for _ in range(repeats):
        for v, scene in scenes.items():
            start = time.perf_counter()
            result = solver.run(scene, plan_effects(scene), progress=False)
            walls[v].append(time.perf_counter() - start)
            work[v] = result.steps * result.particles.x.size
    return {v: 1e9 * statistics.median(w) / work[v] for v, w in walls.items()}


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--quick", action="store_true", help="n_l 400 only where n varies")
    parser.add_argument(
        "--stability", action="store_true", help="only the bilayer grid's outcomes (2 minutes)"
    )
    args = parser.parse_args()
    quick = args.quick
    if args.stability:
        rows = {v: stability(v) for v in VARIANTS}
        OUT.mkdir(exist_ok=True)
        (OUT / "robust_stability.json").write_text(json.dumps(rows, indent=1) + "\n")
        print(json.dumps(rows, indent=1))
        return
    ns = (400,) if quick else (200, 400, 800)
    rows = {"cpu": cpu_model(), "variants": list(VARIANTS)}
    for v in VARIANTS:
        rows[v] = {
            "sandwich": {n: sandwich(v, n) for n in ns},
            "bilayer": {r: bilayer(v, r) for r in (0.1, 0.01, 0.001, 10.0, 100.0, 1000.0)},
            "pulse_L1": {
                n: pulse_error(v, n) for n in ((200, 400) if quick else (100, 200, 400, 800))
            },
            "sod": {n: sod(v, n) for n in ((400,) if quick else (400, 800))},
            # the first-order energy scheme's knob: Pi on receding pairs too (0 by default)
            "sod_receding_on": sod(v, 400, ["numerics.receding_dissipation=1"])
            if v == FIRST_ORDER
            else None,
            "impact": {u: impact(v, u) for u in (3.0, 6.0, 10.0)},
        }
        print(v, json.dumps(rows[v], indent=1, default=str), flush=True)
    per_step = cost()
    for v in VARIANTS:
        rows[v]["ns_per_particle_step"] = per_step[v]
    OUT.mkdir(exist_ok=True)
    (OUT / "robust.json").write_text(json.dumps(rows, indent=1, default=str) + "\n")
    (OUT / "robust.md").write_text(table(rows, ns) + "\n")
    print(table(rows, ns))


def order(l1: dict) -> str:
    ns = sorted(l1)
    rates = [np.log2(l1[a] / l1[b]) for a, b in zip(ns, ns[1:])]
    return "/".join(f"{r:.2f}" for r in rates)


def percent(value):
    return "-" if value is None else f"{100 * value:+.3f} %"


def table(rows, ns) -> str:
    a, b = (rows[v] for v in VARIANTS)
    lines = [
        f"# Issue 27's targets, side by side (benchmarks/bench_robust.py; CPU: {rows['cpu']})",
        "",
        f"| measure | {' | '.join(VARIANTS)} |",
        "|---|---|---|",
    ]

    def add(name, fa, fb):
        lines.append(f"| {name} | {fa} | {fb} |")

    for n in ns:
        for key in ("first", "alpha*", "beta*"):
            add(
                f"sandwich {key} rho, n_l {n}",
                percent(a["sandwich"][n][key]),
                percent(b["sandwich"][n][key]),
            )
        osc = (a["sandwich"][n]["oscillation"], b["sandwich"][n]["oscillation"])
        add(f"sandwich alpha|beta oscillation, n_l {n}", f"{osc[0]:.4f}", f"{osc[1]:.4f}")
    for r in a["bilayer"]:
        add(
            f"bilayer {r:g}:1 worst plateau",
            percent(a["bilayer"][r]["worst"]),
            percent(b["bilayer"][r]["worst"]),
        )
    add("acoustic pulse L1 order", order(a["pulse_L1"]), order(b["pulse_L1"]))
    for n in a["sod"]:
        add(f"Sod L1 rho, n {n}", f"{a['sod'][n]['L1_rho']:.2e}", f"{b['sod'][n]['L1_rho']:.2e}")
        add(
            f"Sod entropy rise at the fan tail, n {n}",
            percent(a["sod"][n]["entropy_rise_tail"]),
            percent(b["sod"][n]["entropy_rise_tail"]),
        )
    on = a["sod_receding_on"]
    add(
        "Sod first order with Pi on receding pairs, n 400: L1 rho; entropy",
        f"{on['L1_rho']:.2e}; {percent(on['entropy_rise_tail'])}",
        "-",
    )
    for u in a["impact"]:
        add(f"impact u = {u:g}, n_l 200", a["impact"][u], b["impact"][u])
    ca, cb = a["ns_per_particle_step"], b["ns_per_particle_step"]
    add("ns per particle-step, sandwich n_l 400", f"{ca:.1f}", f"{cb:.1f} ({cb / ca:.2f}x)")
    return "\n".join(lines)


if __name__ == "__main__":
    main()
