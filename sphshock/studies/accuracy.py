"""What accuracy costs in time: work-precision, convergence orders, cost scaling, effects.

The accuracy study (``accuracy:`` in the workflow config, ``snakemake -j2 accuracy_cost``)
runs chosen layouts (scenes) over a resolution axis, with the time step following the
smoothing length through the CFL factor and alpha_rho on a few values, and answers
"what does an error of 0.5 % cost":

- **Work-precision.** Per case the plateau error (mean and largest relative error of
  ``variable`` on the headline plateaus, worst over the output times; the same measure as
  `sphshock.analysis.selection.worst_over_table`), the whole-profile L1 error and the interface
  oscillation (all from `sphshock.analysis.plateau_errors.error_table` against the exact
  solution), against
  the solver's wall time of the time loop. One curve per scene and alpha_rho; per curve the
  fitted convergence order q (error ~ n^-q, least squares in log-log over
  n >= ``fit_min_n_per_length``); per scene and measure the Pareto front (no other setting
  is both faster and more accurate).
- **Cost.** Wall time against n_per_length with the fitted exponent (about 2 at a fixed
  end time: N particles x N steps), the job's wall, CPU and memory from Snakemake's
  ``benchmark:`` files and the run's own counters (particle-steps per second, steps).
- **The cheapest setting** per scene that reaches each error threshold (or "not reached").
- **The cost of each effect.** One layout at a few resolutions, each of variable_h,
  viscosity and mass_flux switched off in turn (``variants`` may change the scene, e.g. a
  weaker impact where the run without viscosity stays stable): the time each saves and
  the error it costs or saves. A run that becomes unstable is recorded as such (its
  time, step and criterion), not hidden.

Runs of the resolution grid are ordinary cases (`sphshock.studies.grid.Case`, made by the
workflow's ``simulate`` rule under ``results/runs/``); the effect runs, whose switches a
case path does not encode, have paths of their own under ``results/accuracy/effects/``.
Everything is written to ``results/accuracy_cost.nc`` (the numbers behind every figure)
and a text table. Timings depend on the machine and its load: compare ratios measured
side by side. Run as ``sphshock accuracy {summarize,figures,table} ...``.
"""

from __future__ import annotations

import json
from dataclasses import dataclass
from pathlib import Path
from typing import ClassVar

from sphshock.scene import SceneError

from .base import CasePaths, axes_pattern
from .grid import AXES, Case, Study, StudyError, digest, override_arguments, write_table
from .summary_schema import CASE_VARIABLES

# the axes along a curve; every other axis of a case has one value per scene (a layout and
# a scheme: "sandwich" for the paper's, "sandwich, riemann" for the riemann scheme's)
CURVE_AXES = ("n_per_length", "alpha_rho")
SCENE_AXES = ("layout", "scheme")


def scene_key(layout: str, scheme: str) -> str:
    """The name of an accuracy scene: the layout, with the scheme unless it is the paper's."""
    return layout if scheme == "paper" else f"{layout}, {scheme}"


SWITCHES = ("variable_h", "viscosity", "mass_flux")
BASELINE = "none"  # the effect run with every switch of the study on
EFFECTS_DIR = "results/accuracy/effects"
EFFECTS_LOG_DIR = "logs/accuracy/effects"
EFFECTS_BENCHMARK_DIR = "results/benchmarks/accuracy/effects"

# measure -> (error-table variable, with {v} the variable; description)
MEASURES = {
    "plateau_mean": ("{v}_mean_rel_error", "mean relative error of {v} on the plateau"),
    "plateau_max": ("{v}_max_rel_error", "largest relative error of {v} on the plateau"),
    "l1": ("l1_{v}", "L1 error of the whole {v} profile"),
    "oscillation": ("oscillation", "largest |p - p_exact| near an interface, relative"),
}
WORK_PRECISION_MEASURES = ("plateau_mean", "plateau_max", "l1", "oscillation")
# the cost and status variables of a case, described as in the study's summary
COST_VARIABLES = {
    name: CASE_VARIABLES[name]
    for name in (
        "wall_seconds",
        "cpu_seconds",
        "job_wall_seconds",
        "job_cpu_seconds",
        "job_max_rss_mb",
        "peak_rss_mb",
        "run_array_mb",
        "particle_steps_per_second",
        "n_steps",
        "n_particles",
        "dt",
        "completed",
    )
}


def fixed_axes() -> list[str]:
    """The case axes other than those of the scene (layout, scheme) and the curves."""
    return [a for a in AXES if a not in SCENE_AXES and a not in CURVE_AXES]


# --- the study --------------------------------------------------------------------------


EFFECT_AXES = ("variant", "n_per_length", "off")


@dataclass(frozen=True)
class EffectCase(CasePaths):
    """One run of the effect study: a variant of the effect layout, a resolution, and the
    effect switched off (`BASELINE`: none)."""

    axes: ClassVar[tuple[str, ...]] = EFFECT_AXES
    run_dir: ClassVar[str] = EFFECTS_DIR
    log_dir: ClassVar[str] = EFFECTS_LOG_DIR
    benchmark_dir: ClassVar[str] = EFFECTS_BENCHMARK_DIR

    variant: str
    n_per_length: int
    off: str


def effect_path_pattern(directory: str = EFFECTS_DIR, suffix: str = ".nc") -> str:
    return axes_pattern(EFFECT_AXES, directory, suffix)


class AccuracyStudy(Study):
    """The cases of the config's ``accuracy`` block: its grids, expanded as the study's.

    Differences from `Study`: a layout need not have a layer of the inner material beta
    (``homogeneous`` is a single-material target), and each layout must have one value
    of every axis but n_per_length and alpha_rho (one material pair: Ca ratio, impedance
    ratio), so that a layout is one scene of the work-precision figure. Its effect runs
    (`effect_cases`) have a table of their own (`write_effect_table`).
    """

    name = "accuracy"
    section = "accuracy"
    summary_dir = None  # summarised by `sphshock accuracy summarize`, not `summarize`
    summary_verb = ("accuracy", "summarize")
    figure_verb = ("accuracy", "figures")

    def __init__(self, config: dict, workdir: str | Path = "."):
        if not config.get("accuracy"):
            raise StudyError("the config has no accuracy block")
        super().__init__({**config, "grids": config["accuracy"]["grids"]}, workdir)
        self.block = self.config["accuracy"]  # with the schema's defaults
        problems = []
        for layout, scheme in sorted({(c.layout, c.scheme) for c in self.cases}):
            for axis in fixed_axes():
                chosen = self.select(layout=layout, scheme=scheme)
                values = {getattr(c, axis) for c in chosen}
                if len(values) > 1:
                    problems.append(
                        f"accuracy.grids: layout {layout} ({scheme} scheme) has {len(values)} "
                        f"values of {axis}; give it one (define another layout for another)"
                    )
        effects = self.block.get("effects")
        if effects and effects["layout"] not in self.scenes:
            problems.append(
                f"accuracy.effects.layout: {effects['layout']!r} is not a layout of "
                f"the accuracy grids ({', '.join(self.scenes)})"
            )
        if problems:
            raise StudyError("; ".join(problems))

    def check_scenes(self) -> None:
        problems = []
        for layout, n in sorted({(c.layout, c.n_per_length) for c in self.cases}):
            case = next(c for c in self.cases if (c.layout, c.n_per_length) == (layout, n))
            try:
                self.scene(case)
            except SceneError as err:
                problems.append(f"layouts.{layout} at n_per_length {n}: {err}")
        if problems:
            raise StudyError("; ".join(problems))

    @property
    def scenes(self) -> list[str]:
        """The layouts of the study, in the order of the config."""
        used = {c.layout for c in self.cases}
        return [name for name in self.layouts if name in used]

    def fixed_values(self, layout: str, scheme: str = "paper") -> dict:
        """The values of the axes that do not vary along a curve (Ca ratio, ...)."""
        case = self.select(layout=layout, scheme=scheme)[0]
        return {axis: getattr(case, axis) for axis in fixed_axes()}

    # --- the effect runs ---------------------------------------------------------------
    def effect_cases(self) -> list[EffectCase]:
        spec = self.block.get("effects")
        if not spec:
            return []
        return [
            EffectCase(variant, int(n), off)
            for variant in spec["variants"]
            for n in spec["n_per_length"]
            for off in (BASELINE, *spec["switches"])
        ]

    def effect_base_case(self, n_per_length: int) -> Case:
        spec = self.block["effects"]
        return Case(
            layout=spec["layout"],
            n_per_length=int(n_per_length),
            alpha_rho=float(spec["alpha_rho"]),
            **self.fixed_values(spec["layout"]),
        )

    def effect_from_wildcards(self, wildcards) -> EffectCase:
        wanted = EffectCase(
            str(wildcards["variant"]), int(wildcards["n_per_length"]), str(wildcards["off"])
        )
        if wanted not in self.effect_cases():
            raise StudyError(f"{wanted.stem}: not an effect run of the accuracy block")
        return wanted

    def effect_overrides(self, effect: EffectCase) -> dict:
        """The case's overrides, then the variant's, then every switch of the study ``on``
        but ``effects.<off> = off`` (the baseline, off = none, has them all on)."""
        spec = self.block["effects"]
        out = self.overrides(self.effect_base_case(effect.n_per_length))
        out.update(spec["variants"][effect.variant] or {})
        for switch in spec["switches"]:
            out[f"effects.{switch}"] = "off" if switch == effect.off else "on"
        return out

    def effect_set_arguments(self, effect: EffectCase) -> list[str]:
        """``--set KEY=VALUE`` arguments of `sphshock run` for an effect run."""
        return override_arguments(self.effect_overrides(effect))

    def effect_repeats(self) -> int:
        return int(self.block["effects"]["repeats"]) if "effects" in self.block else 1

    def effect_scene_source(self) -> str:
        return self.scene_source(self.block["effects"]["layout"])

    def write_effect_table(self, path: str | Path, log: str | Path | None = None) -> Path:
        """The effect runs as a tab-separated table (variant, n_per_length, off, paths)."""
        rows = [
            {
                "variant": e.variant,
                "n_per_length": e.n_per_length,
                "off": e.off,
                "run": e.run_path,
                "benchmark": e.benchmark_path,
                "log": e.log_path,
                "overrides": json.dumps(self.effect_overrides(e)),
            }
            for e in self.effect_cases()
        ]
        return write_table(
            rows,
            path,
            log,
            "effect runs",
            columns=["variant", "n_per_length", "off", "run", "benchmark", "log", "overrides"],
        )

    def summary_options(self) -> list[str]:
        """The options of ``sphshock accuracy summarize`` from the block (and the margin of
        ``summary:``)."""
        return self.summary_arguments(self.config["summary"]["margin_h"])

    def summary_arguments(self, margin_h: float) -> list[str]:
        """The options of ``sphshock accuracy summarize`` from the block."""
        block = self.block
        words = ["--thresholds", *(repr(float(t)) for t in block["thresholds"])]
        for key, flag in (
            ("variable", "--variable"),
            ("target", "--target"),
            ("fit_min_n_per_length", "--fit-min-n"),
            ("cost", "--cost"),
            ("reference_cells", "--reference-cells"),
        ):
            if block.get(key) is not None:
                words += [flag, str(block[key])]
        return words + ["--margin-h", repr(float(margin_h))]

    def effects_digest(self) -> str:
        return digest([[e.stem, self.effect_overrides(e)] for e in self.effect_cases()])
