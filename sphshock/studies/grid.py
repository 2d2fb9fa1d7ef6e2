"""The study: a workflow config expanded into cases, each a scene, its overrides and a path.

A config (``config/config.yaml``, checked against
``sphshock/studies/config.schema.yaml``) declares

- ``layouts``: the layer geometries. Each names a base scene (a built-in name or a
  YAML path) and may replace its layers (``layers:`` a list, or ``stack:`` equal
  layers alternating between two materials). Layers of material ``alpha`` are the
  *outer* material, layers of ``beta`` the *inner* one.
- ``grids``: one or more products of the axes ``layout``, ``n_per_length``,
  ``Ca_ratio``, ``impedance_ratio``, ``scheme`` (``numerics.scheme``, default ``[paper]``),
  ``mass_flux_form`` (the paper scheme's interface treatment, default ``[paper]``; a
  ``riemann`` case takes only ``paper``, its own term having no forms) and ``alpha_rho``.
  The study is the union of the grids; a case that two grids share is run once.

How a case becomes a scene (the rule the workflow documents):

- the inner material's acoustic impedance rho0 c = rho0 / sqrt(Ca) relative to the
  outer one's is the axis ``impedance_ratio`` Z (it decides how strongly an alpha|beta
  interface reflects); the density ratio follows: ``density_ratio = Z sqrt(Ca_ratio)``
  (12 significant digits). The default Z = 1 keeps the impedance equal, as in the
  paper's benchmark (Ca ratio 0.25, density ratio 0.5). A grid may list
  ``density_ratio`` values instead; each becomes Z = density_ratio / sqrt(Ca_ratio);
- ``materials.beta.Ca = Ca_ratio * materials.alpha.Ca`` and
  ``materials.beta.rho0 = density_ratio * materials.alpha.rho0`` (alpha is
  rho0 = 1, Ca = 1 in every built-in scene, so the ratios are beta's values);
- ``numerics.scheme``, ``numerics.alpha_rho``, ``effects.mass_flux_form`` and
  ``n_per_length`` from the axes; the time step from ``time_step.cfl``: adaptive
  (``numerics.cfl``, eq. 20 on every step) for the schemes in ``time_step.adaptive``
  (default ``[riemann]``), else fixed at cfl times the limit (20) of the initial state
  (``numerics.dt``; cfl 0.1 gives dt = 1e-4 at n = 400 for zisis2013, as the paper);
- ``t_end`` and ``output_times`` of the config, then the layout's and the config's
  ``overrides`` (dotted scene keys).

Each case has one path,
``layout~L/n_per_length~N/Ca_ratio~C/impedance_ratio~Z/scheme~S/mass_flux_form~F/alpha_rho~A``
(values written as Python prints them), under ``results/runs/`` (``.nc``), ``logs/runs/``
and ``results/benchmarks/runs/``. This module never imports Snakemake; the
workflow calls it.
"""

from __future__ import annotations

import itertools
import math
import re
from dataclasses import asdict, dataclass
from functools import cached_property
from pathlib import Path
from typing import ClassVar

from sphshock.checks import RunTooLarge
from sphshock.scene import (
    MASS_FLUX_FORMS,
    SCHEMES,
    Scene,
    SceneError,
    builtin_names,
    scene_from_dict,
)
from sphshock.sph.memory import check_run, run_estimate

from .base import (  # noqa: F401 (the helpers of every study, also reached from here)
    CasePaths,
    StudyBase,
    axes_pattern,
    digest,
    format_value,
    override_arguments,
    read_base_scene,
    write_table,
    yaml_value,
)
from .config import StudyError, validated

AXES = (
    "layout",
    "n_per_length",
    "Ca_ratio",
    "impedance_ratio",
    "scheme",
    "mass_flux_form",
    "alpha_rho",
)
FLOAT_AXES = ("Ca_ratio", "impedance_ratio", "alpha_rho")
STRING_AXES = ("layout", "scheme", "mass_flux_form")
DEFAULT_FORM = "paper"
DEFAULT_SCHEME = "paper"
OUTER, INNER = "alpha", "beta"

RUN_DIR = "results/runs"
LOG_DIR = "logs/runs"
BENCHMARK_DIR = "results/benchmarks/runs"

# Numbers as they may appear in a path: what Python's repr of a float or int gives.
NUMBER_PATTERN = r"[0-9]+(\.[0-9]+)?(e[-+][0-9]+)?"

# Cost model for the scheduler's runtime request (SLURM): particle-steps per second
# a job is assumed to reach at least (the kernels reach ~1e7 on one core).
ASSUMED_PARTICLE_STEPS_PER_SECOND = 2.0e6


# --- values and paths --------------------------------------------------------------------


def _round12(value: float) -> float:
    return float(f"{value:.12g}")


def density_ratio(Ca_ratio: float, impedance_ratio: float) -> float:
    """The density ratio of an impedance ratio: Z sqrt(Ca_ratio), as Z = rho0 c, c = Ca^-1/2."""
    return _round12(impedance_ratio * math.sqrt(Ca_ratio))


def impedance_ratio(Ca_ratio: float, density_ratio: float) -> float:
    """The impedance ratio of a density ratio: density_ratio / sqrt(Ca_ratio)."""
    return _round12(density_ratio / math.sqrt(Ca_ratio))


@dataclass(frozen=True)
class Case(CasePaths):
    """One simulation: a point of the grid."""

    axes: ClassVar[tuple[str, ...]] = AXES
    run_dir: ClassVar[str] = RUN_DIR
    log_dir: ClassVar[str] = LOG_DIR
    benchmark_dir: ClassVar[str] = BENCHMARK_DIR

    layout: str
    n_per_length: int
    Ca_ratio: float
    impedance_ratio: float
    alpha_rho: float
    mass_flux_form: str = DEFAULT_FORM  # effects.mass_flux_form: the interface treatment
    scheme: str = DEFAULT_SCHEME  # numerics.scheme

    @property
    def density_ratio(self) -> float:
        """rho0 of beta over that of alpha: impedance_ratio sqrt(Ca_ratio)."""
        return density_ratio(self.Ca_ratio, self.impedance_ratio)

    def params(self) -> dict:
        return asdict(self)


def path_pattern(directory: str = RUN_DIR, suffix: str = ".nc") -> str:
    """The wildcard pattern of a case's path, e.g. for a Snakemake output."""
    return axes_pattern(AXES, directory, suffix)


def parse_stem(path: str | Path) -> dict:
    """The parameters named by a case's path (``.../layout~x/.../alpha_rho~0.4.nc``)."""
    values = {}
    for part in Path(path).with_suffix("").parts:
        key, sep, text = part.partition("~")
        if sep and key in AXES:
            values[key] = text
    missing = [axis for axis in AXES if axis not in values]
    if missing:
        raise StudyError(f"{path}: not a case path (missing {', '.join(missing)})")
    return {
        "layout": values["layout"],
        "n_per_length": int(values["n_per_length"]),
        **{axis: float(values[axis]) for axis in FLOAT_AXES},
        "mass_flux_form": values["mass_flux_form"],
        "scheme": values["scheme"],
    }


# --- the study ------------------------------------------------------------------------------


class Study(StudyBase):
    """The sweep: a validated config, its layouts, its cases and how each case is run.

    `config` is the workflow's config dictionary (after schema validation, which
    fills the defaults); `workdir` is where relative scene paths are resolved. The
    stability map, the treatments and the accuracy study are Studies of their own grids.
    """

    name = "sweep"
    case_type = Case
    float_axes = FLOAT_AXES
    summary_dir = "results"
    figure_verb = ("figure",)
    reference_section = "summary"  # the config block whose reference_cells the summary uses

    def __init__(self, config: dict, workdir: str | Path = "."):
        self.config = validated(config)
        self.workdir = Path(workdir)
        self.layouts = dict(self.config["layouts"])
        self._check_references()
        self.cases, self.grids_of = self._expand()
        self.check_scenes()

    # --- expansion ---------------------------------------------------------------------
    @property
    def layout_names(self) -> list[str]:
        return list(self.layouts)

    def _check_references(self) -> None:
        problems = []
        names = [grid["name"] for grid in self.config["grids"]]
        for name in sorted({n for n in names if names.count(n) > 1}):
            problems.append(f"grids: the name {name!r} is used twice; give each grid its own name")
        for k, grid in enumerate(self.config["grids"]):
            if "density_ratio" in grid and "impedance_ratio" in grid:
                problems.append(
                    f"grids[{k}] ({grid['name']}): give impedance_ratio or density_ratio, not both"
                )
            for layout in grid["layout"]:
                if layout not in self.layouts:
                    problems.append(
                        f"grids[{k}] ({grid['name']}).layout: unknown layout "
                        f"{layout!r}; define it under layouts (known: "
                        f"{', '.join(self.layouts)})"
                    )
        for name, layout in self.layouts.items():
            if not re.fullmatch(r"[A-Za-z0-9_-]+", name):
                problems.append(
                    f"layouts.{name}: use letters, digits, '-' and '_' in a layout "
                    "name (it becomes part of a path)"
                )
            if "layers" in layout and "stack" in layout:
                problems.append(f"layouts.{name}: give either layers or stack, not both")
        if problems:
            raise StudyError("; ".join(problems))

    def _expand(self) -> tuple[list[Case], dict]:
        cases, grids_of = [], {}
        for grid in self.config["grids"]:
            for layout, n, ca, scheme, form, alpha in itertools.product(
                grid["layout"],
                grid["n_per_length"],
                grid["Ca_ratio"],
                grid["scheme"],
                grid["mass_flux_form"],
                grid["alpha_rho"],
            ):
                if scheme != "paper" and form != DEFAULT_FORM:
                    continue  # the forms are the paper scheme's; riemann has its own term
                ca = float(ca)
                if "density_ratio" in grid:
                    zs = [impedance_ratio(ca, float(d)) for d in grid["density_ratio"]]
                else:
                    zs = [float(z) for z in grid.get("impedance_ratio", [1.0])]
                for z in zs:
                    case = Case(
                        layout=layout,
                        n_per_length=int(n),
                        Ca_ratio=ca,
                        impedance_ratio=z,
                        alpha_rho=float(alpha),
                        mass_flux_form=str(form),
                        scheme=str(scheme),
                    )
                    if case not in grids_of:
                        cases.append(case)
                        grids_of[case] = []
                    if grid["name"] not in grids_of[case]:
                        grids_of[case].append(grid["name"])
        return cases, grids_of

    def case_from_wildcards(self, wildcards) -> Case:
        """The case a path names, refusing a value written other than as Python prints it.

        `wildcards` is a mapping (or Snakemake's wildcards object) of the axes to text.
        """
        text = {axis: str(wildcards[axis]) for axis in AXES}
        if text["layout"] not in self.layouts:
            raise StudyError(
                f"layout~{text['layout']}: unknown layout; known: {', '.join(self.layouts)}"
            )
        if text["mass_flux_form"] not in MASS_FLUX_FORMS:
            raise StudyError(
                f"mass_flux_form~{text['mass_flux_form']}: unknown form; known: "
                f"{', '.join(MASS_FLUX_FORMS)}"
            )
        if text["scheme"] not in SCHEMES:
            raise StudyError(
                f"scheme~{text['scheme']}: unknown scheme; known: {', '.join(SCHEMES)}"
            )
        case = Case(
            layout=text["layout"],
            n_per_length=int(text["n_per_length"]),
            mass_flux_form=text["mass_flux_form"],
            scheme=text["scheme"],
            **{axis: float(text[axis]) for axis in FLOAT_AXES},
        )
        for axis in AXES[1:]:
            canonical = format_value(getattr(case, axis))
            if canonical != text[axis]:
                raise StudyError(
                    f"{axis}~{text[axis]}: write the value as {canonical} "
                    "(as Python prints it) so that each case has one path"
                )
        return case

    # --- scenes ------------------------------------------------------------------------
    def scene_source(self, layout: str | None = None) -> str:
        """The base scene of a layout: a built-in name, or a path (as given in the config)."""
        return str(self.layouts[layout]["scene"])

    def case_scene_source(self, case: Case) -> str:
        return self.scene_source(case.layout)

    def scene_file(self, layout: str) -> str | None:
        """The layout's scene file when it is a file, not a built-in (a workflow input)."""
        source = self.scene_source(layout)
        if source in builtin_names() and not (self.workdir / source).exists():
            return None
        return source

    @cached_property
    def _base_data(self) -> dict:
        """Each layout's base scene as written (what `sphshock run` reads)."""
        return {
            name: read_base_scene(self.workdir, self.scene_source(name), f"layouts.{name}.scene")
            for name in self.layouts
        }

    @cached_property
    def _base_scenes(self) -> dict:
        out = {}
        for name, data in self._base_data.items():
            try:
                out[name] = scene_from_dict(data, source=self.scene_source(name))
            except SceneError as err:
                raise StudyError(f"layouts.{name}.scene: {err}") from None
        return out

    def scene_digest(self, layout: str | None = None) -> str:
        """A fingerprint of the layout's base scene as validated (a Snakemake param: a
        case reruns when its own scene changes, not when a comment or another scene does)."""
        return digest(self._base_scenes[layout].model_dump(mode="json"))

    def layer_list(self, layout: str) -> list[dict] | None:
        """The layers a layout puts in place of its scene's, or None to keep them."""
        spec = self.layouts[layout]
        if "layers" in spec:
            return [dict(layer) for layer in spec["layers"]]
        if "stack" not in spec:
            return None
        stack = spec["stack"]
        x0, x1 = (float(v) for v in stack["x"])
        count = int(stack["layers"])
        materials = list(stack["materials"])
        kept = [
            layer.model_dump(mode="json")
            for layer in self._base_scenes[layout].layers
            if layer.x[1] <= x0
        ]
        edges = [round(x0 + k * (x1 - x0) / count, 12) for k in range(count + 1)]
        return kept + [
            {"material": materials[k % len(materials)], "x": [edges[k], edges[k + 1]]}
            for k in range(count)
        ]

    def overrides(self, case: Case) -> dict:
        """The scene overrides of a case, as dotted keys in the order they are applied."""
        base = self._base_scenes[case.layout]
        outer = base.materials.get(OUTER)
        alpha_rho0, alpha_ca = (outer.rho0, outer.Ca) if outer else (1.0, 1.0)
        out = {}
        layers = self.layer_list(case.layout)
        if layers is not None:
            out["layers"] = layers
        out["materials.beta.rho0"] = case.density_ratio * alpha_rho0
        out["materials.beta.Ca"] = case.Ca_ratio * alpha_ca
        out["n_per_length"] = case.n_per_length
        out["t_end"] = float(self.config["t_end"])
        out["output_times"] = [float(t) for t in self.config["output_times"]]
        out["numerics.scheme"] = case.scheme
        out["numerics.alpha_rho"] = case.alpha_rho
        out["effects.mass_flux_form"] = case.mass_flux_form
        step = self.config["time_step"]
        out["numerics.dt"] = None
        out["numerics.cfl"] = float(step["cfl"])
        if case.scheme not in step["adaptive"]:
            # a fixed step, cfl times the limit (20) on the initial state (as the paper did)
            out["numerics.dt"] = self._initial_step(case, out)
            out["numerics.cfl"] = None
        out.update(self.layouts[case.layout].get("overrides") or {})
        out.update(self.config["overrides"])
        return out

    def _initial_step(self, case: Case, overrides: dict) -> float:
        data = self._base_data[case.layout]
        # off-lattice edges: reported by check_scenes
        return scene_from_dict(data, overrides, case.layout, off_lattice="ignore").time_step()

    def scene(self, case: Case) -> Scene:
        """The validated scene of a case: the base scene as written with the case's overrides,
        as `sphshock run` builds it (a scheme set by an override brings its own defaults)."""
        data = self._base_data[case.layout]
        return scene_from_dict(data, self.overrides(case), case.layout, off_lattice="error")

    def check_scenes(self) -> None:
        """Build one scene per layout and resolution (the ratios cannot make a scene
        invalid: dt follows the CFL rule), so a bad layout stops the workflow before
        any job starts. Off-lattice layer edges are errors here, not warnings."""
        problems = []
        seen = set()
        largest = None  # (bytes, case, scene): the case with the most particles
        for case in self.cases:
            if (case.layout, case.n_per_length) in seen:
                continue
            seen.add((case.layout, case.n_per_length))
            try:
                scene = self.scene(case)
            except SceneError as err:
                problems.append(f"layouts.{case.layout} at n_per_length {case.n_per_length}: {err}")
                continue
            need = run_estimate(scene).bytes
            if largest is None or need > largest[0]:
                largest = (need, case, scene)
            if not any(layer.material == INNER for layer in scene.layers):
                problems.append(
                    f"layouts.{case.layout}: no layer of material {INNER!r} (the inner "
                    "material the Ca and density ratios act on)"
                )
            if not any(layer.material == OUTER for layer in scene.layers):
                problems.append(
                    f"layouts.{case.layout}: no layer of material {OUTER!r} (the outer material)"
                )
        if problems:
            raise StudyError("; ".join(problems))
        if largest is not None:  # each job's arrays fit in this machine's memory
            _, case, scene = largest
            try:
                check_run(scene)
            except RunTooLarge as err:
                raise RunTooLarge(
                    f"the study's largest case (layout {case.layout}, n_per_length "
                    f"{case.n_per_length}) of the grids: {err}"
                ) from None

    # --- cost estimates for the scheduler --------------------------------------------------
    def runtime_minutes(self, case: Case) -> int:
        """A generous wall-time request: particle-steps at a slow rate, plus start-up."""
        scene = self.scene(case)
        particles = sum(i1 - i0 for i0, i1 in scene.layer_index_ranges())
        steps = scene.t_end / scene.time_step()
        seconds = 60 + 3 * particles * steps / ASSUMED_PARTICLE_STEPS_PER_SECOND
        return max(5, math.ceil(seconds / 60))

    def memory_mb(self, case: Case) -> int:
        """Memory request: the interpreter (~300 MB) plus the stored outputs, doubled."""
        scene = self.scene(case)
        particles = sum(i1 - i0 for i0, i1 in scene.layer_index_ranges())
        outputs = len(set([0.0, *scene.output_times, scene.t_end]))
        return int(1000 + 2 * 8 * 8 * particles * outputs / 1e6)

    # --- the case table and the summary -------------------------------------------------
    def case_columns(self, case: Case) -> dict:
        return {
            **case.params(),
            "density_ratio": case.density_ratio,
            "grids": ";".join(self.grids_of[case]),
        }

    def summary_options(self) -> list[str]:
        """``--margin-h`` of ``summary:``, and ``--reference-cells`` of the study's config
        block (`reference_section`), else of ``summary:``, else none."""
        summary = self.config["summary"]
        cells = (
            self.config[self.reference_section].get("reference_cells") or summary["reference_cells"]
        )
        reference = ["--reference-cells", str(int(cells))] if cells else []
        return ["--margin-h", str(summary["margin_h"]), *reference]
