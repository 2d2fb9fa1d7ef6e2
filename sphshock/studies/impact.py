"""The plate-impact study (config ``impact:``, part of the default sweep; docs/impact.md).

Grid axes: the flyer's material (library keys of ``sphshock/thermo/materials.yaml``), its
velocity and the layer stack (named lists of (library key, thickness)). Each case is one
``sphshock run`` of the block's base scene (default ``plate-impact``, with units mm, us, mg)
with these overrides, applied in order:

- ``description``: what the case is;
- ``materials``: ``flyer`` and ``layer1`` .. ``layerN`` (the stack from the impact face to
  the rear free surface), each ``{library: KEY, p_min: P}`` (the block's ``p_min``, the
  spall cut-off; left out when null);
- ``layers``: the flyer on [0, flyer_thickness) at the case's velocity, then the stack's
  layers touching one another, at rest;
- ``n_per_length``, ``t_end`` and ``output_times`` (every ``output_interval`` up to t_end:
  the face stresses are sampled only at output times);
- the block's ``overrides``.

Numbers (thicknesses, velocity, times) are in the base scene's units. Each case's path is
``results/impact/runs/stack~S/flyer~F/velocity~V.nc`` (V as Python prints the float), its
log under ``logs/impact/runs/`` and its benchmark under ``results/benchmarks/impact/runs/``.
`summarize` measures every run (`sphshock.analysis.impact`) into one Dataset along ``case``
and ``face``, with the exact chain's stresses on a fine velocity grid for the figures.
"""

from __future__ import annotations

import itertools
import math
from dataclasses import dataclass
from functools import cached_property
from pathlib import Path
from typing import ClassVar

import numpy as np
import xarray as xr

from sphshock.analysis.impact import (
    FACE_MEASURES,
    REAR_MEASURES,
    impact_measures,
    impact_setup,
)
from sphshock.analysis.plateau_errors import run_scene
from sphshock.exact.impedance import impact_chain
from sphshock.scene import SceneError, scene_from_dict
from sphshock.scene.quantities import unit_system
from sphshock.sph.memory import check_run
from sphshock.thermo.materials import load_materials

from .base import (
    CasePaths,
    StudyBase,
    axes_pattern,
    digest,
    format_value,
    option_words,
    read_base_scene,
)
from .config import StudyError, validated

IMPACT_DIR = "results/impact"
RUN_DIR = f"{IMPACT_DIR}/runs"
LOG_DIR = "logs/impact/runs"
BENCHMARK_DIR = "results/benchmarks/impact/runs"
AXES = ("stack", "flyer", "velocity")
CURVE_POINTS = 41  # velocities of the exact curves, from 0 to the largest of the grid


@dataclass(frozen=True)
class ImpactCase(CasePaths):
    """One plate impact: a stack, a flyer and its velocity."""

    axes: ClassVar[tuple[str, ...]] = AXES
    run_dir: ClassVar[str] = RUN_DIR
    log_dir: ClassVar[str] = LOG_DIR
    benchmark_dir: ClassVar[str] = BENCHMARK_DIR

    stack: str
    flyer: str
    velocity: float


def path_pattern(directory: str = RUN_DIR, suffix: str = ".nc") -> str:
    return axes_pattern(AXES, directory, suffix)


class ImpactStudy(StudyBase):
    """The cases of the config's ``impact:`` block (validated, defaults filled in): one
    base scene, whatever `layout` the interface's methods are given."""

    name = "impact"
    section = "impact"
    case_type = ImpactCase
    float_axes = ("velocity",)
    table_what = "impact cases"
    summary_verb = ("impact", "summarize")
    figure_verb = ("impact", "figure")

    def __init__(self, config: dict, workdir: str | Path = "."):
        self.config = validated(config)
        self.block = self.config.get("impact")
        if not self.block:
            raise StudyError("impact: the config has no impact block")
        self.workdir = Path(workdir)
        library = load_materials()
        problems = []
        for k, key in enumerate(self.block["flyer"]):
            if key not in library:
                problems.append(f"impact.flyer[{k}]: no material {key!r} in the library")
        for name, layers in self.block["stacks"].items():
            for k, (key, _) in enumerate(layers):
                if key not in library:
                    problems.append(
                        f"impact.stacks.{name}[{k}]: no material {key!r} in the library"
                    )
        if problems:
            raise StudyError("; ".join(problems) + f" (the library: {', '.join(sorted(library))})")
        self.cases = [
            ImpactCase(stack, flyer, float(v))
            for stack, flyer, v in itertools.product(
                self.block["stacks"], self.block["flyer"], self.block["velocity"]
            )
        ]
        self.check_scenes()

    # --- scenes ------------------------------------------------------------------------
    def scene_source(self, layout: str | None = None) -> str:
        return str(self.block["scene"])

    def case_scene_source(self, case: ImpactCase) -> str:
        return self.scene_source()

    @cached_property
    def _base_data(self) -> dict:
        return read_base_scene(self.workdir, self.scene_source(), "impact.scene")

    def scene_digest(self, layout: str | None = None) -> str:
        return digest(self._base_data)

    def output_times(self) -> list[float]:
        step, t_end = float(self.block["output_interval"]), float(self.block["t_end"])
        count = math.floor(t_end / step + 1e-9)
        return [float(f"{k * step:.12g}") for k in range(1, count + 1) if k * step < t_end - 1e-12]

    def overrides(self, case: ImpactCase) -> dict:
        """The scene overrides of a case, as dotted keys in the order they are applied."""
        block = self.block
        spall = {} if block.get("p_min") is None else {"p_min": float(block["p_min"])}
        materials = {"flyer": {"library": case.flyer, **spall}}
        edge = float(block["flyer_thickness"])
        layers = [{"material": "flyer", "x": [0.0, edge], "u": case.velocity}]
        for k, (key, thickness) in enumerate(block["stacks"][case.stack], start=1):
            materials[f"layer{k}"] = {"library": key, **spall}
            end = float(f"{edge + float(thickness):.12g}")
            layers.append({"material": f"layer{k}", "x": [edge, end]})
            edge = end
        stack = " | ".join(f"{key} {float(d):g}" for key, d in block["stacks"][case.stack])
        return {
            "description": f"impact study: {case.flyer} flyer {block['flyer_thickness']:g} thick "
            f"at {case.velocity:g} onto {stack} (scene units)",
            "materials": materials,
            "layers": layers,
            "n_per_length": int(block["n_per_length"]),
            "t_end": float(block["t_end"]),
            "output_times": self.output_times(),
            **block["overrides"],
        }

    def scene(self, case: ImpactCase):
        return scene_from_dict(
            self._base_data, self.overrides(case), case.stack, off_lattice="error"
        )

    def check_scenes(self) -> None:
        """Every case's scene built, so a bad block stops the workflow before any job."""
        problems = []
        for case in self.cases:
            try:
                scene = self.scene(case)
                if scene.units is None:
                    problems.append("impact.scene: a scene with units (e.g. plate-impact)")
                    break
                impact_setup(scene)
                check_run(scene)  # its arrays fit in this machine's memory (RunTooLarge)
            except (SceneError, ValueError) as err:
                problems.append(f"impact case {case.stem}: {err}")
        if problems:
            raise StudyError("; ".join(problems))

    def case_from_wildcards(self, wildcards) -> ImpactCase:
        """The case a path names; a value not written as Python prints it is refused."""
        try:
            case = ImpactCase(
                str(wildcards["stack"]), str(wildcards["flyer"]), float(wildcards["velocity"])
            )
        except ValueError:
            raise StudyError(f"velocity~{wildcards['velocity']}: not a number") from None
        if case not in self.cases:
            raise StudyError(f"{case.stem}: not a case of the impact block")
        if format_value(case.velocity) != str(wildcards["velocity"]):
            raise StudyError(
                f"velocity~{wildcards['velocity']}: write it as {format_value(case.velocity)}"
            )
        return case

    def runtime_minutes(self, case: ImpactCase) -> int:
        return 10

    def memory_mb(self, case: ImpactCase) -> int:
        return 2000

    # --- the case table and the summary -------------------------------------------------
    def case_columns(self, case: ImpactCase) -> dict:
        return {"stack": case.stack, "flyer": case.flyer, "velocity": case.velocity}

    def summary_options(self) -> list[str]:
        return option_words(("--margin-h", self.block["margin_h"]))


# --- the study's dataset ------------------------------------------------------------------


def summarize(run_paths, margin_h: float, read) -> xr.Dataset:
    """Every run's measures along ``case`` (and ``face``: 0 the impact face, k the interface
    before stack layer k + 1), with the exact chain's stress on a velocity grid per flyer,
    stack and face (``exact_stress_curve``). `read(path)` reads a run file."""
    rows, rears, cases, scenes, status = [], [], [], {}, []
    for path in run_paths:
        ds = read(path)
        scene = run_scene(ds)
        try:
            key = tuple(str(ds[a].item()) for a in ("stack", "flyer")) + (float(ds["velocity"]),)
        except KeyError:
            raise StudyError(
                f"{path}: no stack/flyer/velocity coordinates; not a run of the impact study"
            ) from None
        faces, rear = impact_measures(ds, scene, margin_h)
        rows.append(faces)
        rears.append(rear)
        cases.append(key)
        scenes[key[:2]] = scene
        status.append((ds.attrs.get("completed", 0), float(ds["time"].values[-1])))
    n_face = max(len(f) for f in rows)
    system = unit_system(next(iter(scenes.values())).units)

    def unit(kind):
        return system.label(kind) if system else "1"

    data = {}
    for name, (long_name, kind) in FACE_MEASURES.items():
        values = np.full((len(rows), n_face), np.nan)
        for i, faces in enumerate(rows):
            for r in faces:
                values[i, r["face"]] = r[name]
        data[name] = (("case", "face"), values, {"long_name": long_name, "units": unit(kind)})
    names = np.full((len(rows), n_face), "", dtype=object)
    for i, faces in enumerate(rows):
        for r in faces:
            names[i, r["face"]] = r["face_name"]
    data["face_name"] = (
        ("case", "face"),
        names.astype(str),
        {"long_name": "materials either side"},
    )
    for name, (long_name, kind) in REAR_MEASURES.items():
        values = np.array([r[name] for r in rears], dtype=float)
        data[name] = ("case", values, {"long_name": long_name, "units": unit(kind)})
    data["completed"] = (
        "case",
        np.array([int(s[0]) for s in status]),
        {"long_name": "1 if the run reached t_end", "units": "1"},
    )
    data["t_reached"] = (
        "case",
        np.array([s[1] for s in status]),
        {"long_name": "last output time of the run", "units": unit("time")},
    )
    coords = {
        "stack": ("case", [c[0] for c in cases], {"long_name": "layer stack (study axis)"}),
        "flyer": ("case", [c[1] for c in cases], {"long_name": "flyer material (study axis)"}),
        "velocity": (
            "case",
            [c[2] for c in cases],
            {"long_name": "flyer velocity", "units": unit("velocity")},
        ),
        "face": (
            "face",
            np.arange(n_face),
            {"long_name": "face of the chain: 0 the impact face", "units": "1"},
        ),
    }
    ds = xr.Dataset(data, coords=coords)
    ds.attrs["margin_h"] = margin_h
    ds.attrs["runs"] = " ".join(map(str, run_paths))
    return ds.merge(_curves(scenes, max(c[2] for c in cases), n_face, unit))


def _curves(scenes: dict, v_max: float, n_face: int, unit) -> xr.Dataset:
    """The exact transmitted stress of every (stack, flyer) and face on a velocity grid."""
    stacks = sorted({k[0] for k in scenes})
    flyers = sorted({k[1] for k in scenes})
    v = np.linspace(0.0, 1.05 * v_max, CURVE_POINTS)[1:]
    curve = np.full((len(stacks), len(flyers), n_face, len(v)), np.nan)
    for (stack, flyer), scene in scenes.items():
        chain, _ = impact_setup(scene)
        for j, vj in enumerate(v):
            stresses = impact_chain(chain.flyer, vj, chain.stack).peak_stress
            curve[stacks.index(stack), flyers.index(flyer), : len(stresses), j] = stresses
    return xr.Dataset(
        {
            "exact_stress_curve": (
                ("curve_stack", "curve_flyer", "face", "curve_velocity"),
                curve,
                {
                    "long_name": "exact transmitted stress of the first shock",
                    "units": unit("pressure"),
                },
            )
        },
        coords={
            "curve_stack": ("curve_stack", stacks, {"long_name": "layer stack"}),
            "curve_flyer": ("curve_flyer", flyers, {"long_name": "flyer material"}),
            "curve_velocity": (
                "curve_velocity",
                v,
                {"long_name": "flyer velocity", "units": unit("velocity")},
            ),
        },
    )


def summary_text(ds: xr.Dataset) -> str:
    """One line per case and face: exact and SPH stress, errors, times, plateau error."""
    P, T = ds["stress"].attrs["units"], ds["arrival_time"].attrs["units"]
    lines = [
        f"plate-impact study: {ds.sizes['case']} cases; stress in {P}, times in {T}; errors "
        "relative to the exact chain (docs/impact.md)",
        f"{'stack':<12}{'flyer':<8}{'v':>5} {'face':<16}{'exact':>9}{'stress':>9}{'err':>8}"
        f"{'peak':>9}{'err':>9}{'pulse':>7}{'plateau':>9}{'t_reach':>8}",
    ]
    for i in range(ds.sizes["case"]):
        c = ds.isel(case=i)
        for k in range(ds.sizes["face"]):
            f = c.isel(face=k)
            if not str(f["face_name"].item()):
                continue
            lines.append(
                f"{str(c['stack'].item()):<12}{str(c['flyer'].item()):<8}"
                f"{float(c['velocity']):>5g} "
                f"{str(f['face_name'].item()):<16}{float(f['exact_stress']):>9.4g}"
                f"{float(f['stress']):>9.4g}{float(f['stress_error']):>+8.2%}"
                f"{float(f['peak_stress']):>9.4g}{float(f['peak_stress_error']):>+9.2%}"
                f"{float(f['pulse_duration']):>7.3f}{float(f['plateau_p_error']):>+9.2%}"
                f"{float(c['t_reached']):>8.3g}"
            )
    return "\n".join(lines) + "\n"


def write_summary(ds: xr.Dataset, out, csv, text_path, command: str) -> str:
    """The study's netCDF (with provenance), its CSV (one row per case and face) and text
    table, each written atomically; returns the text."""
    from sphshock.io import file_attributes, write_csv, write_netcdf, write_text

    ds = ds.copy()
    ds.attrs.update(
        file_attributes(
            "sphshock plate-impact study: face stresses, pulses and plateaus against the "
            "exact chain",
            "sphshock impact summarize",
            command,
        )
    )
    write_netcdf(ds, out)
    table = ds.drop_dims(["curve_stack", "curve_flyer", "curve_velocity"]).to_dataframe()
    write_csv(table.reset_index(), csv)
    text = summary_text(ds)
    write_text(text, text_path)
    return text
