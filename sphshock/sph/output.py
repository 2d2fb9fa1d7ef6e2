"""A run as an xarray Dataset: particle states, diagnostics, settings, cost and status.

Dimensions `time` (output times) and `particle`, plus `step` for the diagnostics
sampled during the run and `time_step` for every step's length. The particle positions `x`
and the times of the samples and steps are coordinates (CF auxiliary coordinates), so that
``ds.rho.sel(time=0.1).plot(x="x")`` works. The run's parameters (the scene's scheme,
n_per_length, alpha_rho and mass_flux_form, and the study's grid axes given as `case`) are
scalar coordinates, which `sphshock.open_runs` indexes a study's runs by. `write_run`
writes a run in its file form (`sphshock.io.run_file_form`: no index on the counting
dimensions, the whole output schedule), which the plain ``xr.open_mfdataset`` of a
study's files refuses; `sphshock.checks.read_run` reads it back as this Dataset. Every
variable has `long_name` and `units` ("1": the equations are non-dimensional); the global
attributes hold the scene as YAML, the settings, the effects and why, the provenance, and
the run's cost and status.
"""

from __future__ import annotations

import json
import platform

import numpy as np
import xarray as xr

from sphshock.console import command
from sphshock.io import RUN_COUNTS, file_attributes, run_file_form, write_netcdf

from .solver import RunResult, output_schedule

PARTICLE_VARIABLES = {
    "x": "particle position",
    "u": "particle velocity",
    "rho": "particle density",
    "p": "pressure",
    "h": "smoothing length",
}
# with the energy equation (scene.has_energy)
ENERGY_VARIABLES = {"e": "specific internal energy"}
# The kind of each variable's quantity (sphshock.thermo.units.DIMENSIONS), for its units in
# a scene with units; a scene without them is non-dimensional ("1").
KINDS = {
    "x": "length",
    "u": "velocity",
    "rho": "density",
    "p": "pressure",
    "h": "length",
    "e": "specific_energy",
    "mass": "areal_mass",
    "momentum": "areal_momentum",
    "total_mass": "areal_mass",
    "energy": "areal_energy",
    "energy_leapfrog": "areal_energy",
    "rho_min": "density",
    "rho_max": "density",
    "h_min": "length",
    "h_max": "length",
    "dt_step": "time",
    "time": "time",
    "time_history": "time",
    "time_step_end": "time",
}
DIAGNOSTIC_VARIABLES = {
    "momentum": "total momentum J = sum m u",
    "momentum_change": "relative momentum change |J(t) - J(0)| / |J(0)|, eq. (24)",
    "total_mass": "total mass",
    "energy": "mechanical energy E = sum m (u^2/2 + e(rho))",
    "rho_min": "smallest density",
    "rho_max": "largest density",
    "h_min": "smallest smoothing length",
    "h_max": "largest smoothing length",
}


def _relative_change(values: np.ndarray, reference: float) -> np.ndarray:
    scale = abs(reference) if reference != 0 else 1.0
    return np.abs(values - reference) / scale


# The scalar coordinates every run has, from its scene: name -> (long_name, getter).
SCENE_COORDINATES = {
    "scheme": ("numerics.scheme", lambda s: s.numerics.scheme),
    "n_per_length": ("particles per unit length, eq. (18)", lambda s: int(s.n_per_length)),
    "alpha_rho": (
        "strength alpha_rho of the dissipative mass flux, eq. (23)",
        lambda s: float(s.numerics.alpha_rho),
    ),
    "mass_flux_form": ("effects.mass_flux_form", lambda s: s.effects.mass_flux_form),
}


def case_coordinates(scene, case: dict | None = None) -> dict:
    """The run's scalar coordinates: its scene's (SCENE_COORDINATES), then `case` (a study's
    grid axes, e.g. layout and Ca_ratio; a value given there wins)."""
    coords = {
        name: ((), np.asarray(get(scene)), {"long_name": long_name, "units": _units(get(scene))})
        for name, (long_name, get) in SCENE_COORDINATES.items()
    }
    for name, value in (case or {}).items():
        attrs = {"long_name": f"study grid axis {name}", "units": _units(value)}
        coords[name] = ((), np.asarray(value), attrs)
    return coords


def _units(value) -> str:
    return "" if isinstance(value, str) else "1"


def run_dataset(result: RunResult, case: dict | None = None) -> xr.Dataset:
    """The run as a Dataset; `case`: the study's grid coordinates of this run (scalars)."""
    scene, particles = result.scene, result.particles
    times = np.array(result.times, dtype=float)
    data = {}
    particle_variables = dict(PARTICLE_VARIABLES)
    diagnostic_variables = dict(DIAGNOSTIC_VARIABLES)
    if scene.has_energy:
        particle_variables.update(ENERGY_VARIABLES)
        diagnostic_variables["energy"] = "total energy E = sum m (u^2/2 + e)"
        diagnostic_variables["energy_leapfrog"] = (
            "total energy of the half-step leapfrog state, conserved by the compatible "
            "energy update to round-off"
        )
    for name, long_name in particle_variables.items():
        values = (
            np.array([s[name] for s in result.states])
            if result.states
            else np.empty((0, particles.count))
        )
        data[name] = (("time", "particle"), values, {"long_name": long_name, "units": "1"})
    data["mass"] = ("particle", particles.mass, {"long_name": "particle mass", "units": "1"})
    data["material"] = (
        "particle",
        particles.material,
        {
            "long_name": "material index",
            "units": "1",
            "flag_values": np.arange(len(scene.material_names), dtype=np.int32),
            "flag_meanings": " ".join(scene.material_names),
        },
    )

    j0 = result.output_diagnostics[0].momentum if result.output_diagnostics else 0.0
    for dim, records in (("time", result.output_diagnostics), ("step", result.history)):
        suffix = "" if dim == "time" else "_history"
        for name, long_name in diagnostic_variables.items():
            if name == "momentum_change":
                values = _relative_change(np.array([r.momentum for r in records]), j0)
            else:
                key = "mass" if name == "total_mass" else name
                values = np.array([getattr(r, key) for r in records], dtype=float)
            data[name + suffix] = (dim, values, {"long_name": long_name, "units": "1"})
    data["dt_step"] = (
        "time_step",
        result.dt_history,
        {
            "long_name": "length of each time step taken (fixed, or adaptive: eq. 20 each step)",
            "units": "1",
        },
    )

    coords = {
        "x": data.pop("x"),
        "time_history": (
            "step",
            np.array([r.time for r in result.history], dtype=float),
            {"long_name": "time of the diagnostics sample", "units": "1"},
        ),
        "time_step_end": (
            "time_step",
            np.cumsum(result.dt_history, dtype=float),
            {"long_name": "time at the end of the step", "units": "1"},
        ),
        "time": ("time", times, {"long_name": "time", "units": "1"}),
        "particle": _count("particle", particles.count),
        "step": (
            "step",
            np.array([r.step for r in result.history], dtype=np.int64),
            {"long_name": "time step number", "units": "1"},
        ),
        "time_step": _count("time_step", result.dt_history.size),
        **case_coordinates(scene, case),
    }
    if result.bodies is not None:
        _contact_variables(result, data, coords)
    ds = xr.Dataset(data, coords=coords)
    _apply_units(ds, scene)
    ds.attrs.update(run_attributes(result))
    return ds


def _count(dim: str, size: int):
    """The index coordinate of a counting dimension (`sphshock.io.RUN_COUNTS`)."""
    long_name, first = RUN_COUNTS[dim]
    values = np.arange(first, first + size, dtype=np.int64)
    return (dim, values, {"long_name": long_name, "units": "1"})


def write_run(ds: xr.Dataset, path, scene):
    """Write a run (`run_dataset`) of `scene` in its file form (`sphshock.io.run_file_form`:
    the plain multi-file open of a study's files is refused), netCDF4, atomically."""
    return write_netcdf(run_file_form(ds, output_schedule(scene)), path)


def _apply_units(ds: xr.Dataset, scene) -> None:
    """The units of a scene with units (scene.units) on every variable of KINDS."""
    from sphshock.scene.quantities import unit_system

    system = unit_system(scene.units)
    if system is None:
        return
    for name, kind in KINDS.items():
        for key in (name, name + "_history"):
            if key in ds.variables:
                ds[key].attrs["units"] = system.label(kind)
    ds.attrs["unit_system"] = (
        f"length {system.length}, time {system.time}, mass {system.mass}; per unit "
        "cross-section area for mass, momentum and energy (1D)"
    )


# variable -> (its key in the contacts' snapshot, long_name)
CONTACT_VARIABLES = {
    "contact_lambda": ("lam", "contact pressure lambda of the last step (total_lagrangian)"),
    "contact_gap": ("gap", "face gap G of the contact before the last step's drift (0: closed)"),
    "contact_closed": ("closed", "1 when the contact is closed"),
}


def _contact_variables(result: RunResult, data: dict, coords: dict) -> None:
    """Per output time and contact (numerics.tension = total_lagrangian): lambda, gap, closed;
    the contact coordinate names the layers it joins and its kind (bond or push)."""
    bodies = result.bodies
    nc = len(bodies.kinds)
    for name, (key, long_name) in CONTACT_VARIABLES.items():
        values = np.array([c[key] for c in result.contacts], dtype=float)
        values = values.reshape(len(result.contacts), nc)
        data[name] = (("time", "contact"), values, {"long_name": long_name, "units": "1"})
    coords["contact"] = _count("contact", nc)
    coords["contact_kind"] = (
        "contact",
        np.array(bodies.kinds),
        {"long_name": "kind of the contact: bond (numerics.contact) or push", "units": ""},
    )
    for name, side in (("left_layer", 0), ("right_layer", 1)):
        coords[name] = (
            "contact",
            np.array([pair[side] for pair in bodies.layers], np.int64),
            {"long_name": f"index of the layer on the {name[:-6]} of the contact", "units": "1"},
        )


def run_attributes(result: RunResult) -> dict:
    scene = result.scene
    num = scene.numerics
    failure = result.failure or {}
    return {
        **file_attributes(
            f"sphshock run of scene {scene.name}",
            f"SPH, scheme {num.scheme}: Zisis & van der Linden 2013"
            + ("" if num.scheme == "paper" else ", docs/scheme.md"),
            command("sphshock run"),
        ),
        "scene_name": scene.name,
        "scene": scene.to_yaml(),
        "settings": json.dumps(
            {
                "dt": result.dt,
                "cfl_limit": scene.cfl_limit(),
                "n_per_length": scene.n_per_length,
                "t_end": scene.t_end,
                **num.model_dump(),
            }
        ),
        "effects": result.plan.to_json(),
        "effects_used": " ".join(
            name + (f"({v['form']})" if "form" in v else "")
            for name, v in result.plan.as_dict().items()
            if v["on"]
        ),
        "material_names": ",".join(scene.material_names),
        "kernel": f"Gaussian, truncated at |x_ij| < kappa max(h_i, h_j), kappa = {num.kappa:g}"
        if num.tension == "none"
        else f"Gaussian in the reference coordinates (total-Lagrangian), pairs of one layer "
        f"fixed at t = 0 within kappa h0, kappa = {num.kappa:g}; contacts {num.contact}",
        "tension": num.tension,
        "dt": result.dt,
        "time_step_rule": (
            f"adaptive, cfl = {num.adaptive_cfl:g} (eq. 20 on each step's state)"
            if num.adaptive_cfl
            else "fixed"
        ),
        "dt_min": float(result.dt_history.min()) if result.dt_history.size else result.dt,
        "dt_max": float(result.dt_history.max()) if result.dt_history.size else result.dt,
        "scheme": num.scheme,
        "n_particles": result.particles.count,
        "n_steps": result.steps,
        "wall_seconds": result.wall_seconds,
        "cpu_seconds": result.cpu_seconds,
        "compile_seconds": result.compile_seconds,
        "peak_rss_mb": result.peak_rss_mb,
        "run_array_mb": result.run_array_bytes / 2**20,
        "particle_steps_per_second": result.particle_steps_per_second,
        "ns_per_particle_step": (
            1e9 / result.particle_steps_per_second if result.particle_steps_per_second else 0.0
        ),
        # failed: unstable or under-resolved (failure_status says which)
        "status": "completed" if result.completed else "failed",
        "failure_status": failure.get("status", ""),
        "failure_layer": failure.get("layer", -1),
        "under_resolved_time": (result.under_resolved or {}).get("time", np.nan),
        "under_resolved_layer": (result.under_resolved or {}).get("layer", -1),
        "under_resolved": (result.under_resolved or {}).get("message", ""),
        # gaps opened between particles that started within reach (sph.separation); their
        # times and places in gap_times, gap_x where there are any
        "gaps": result.gaps.message if result.gaps else "",
        "completed": int(result.completed),
        "failure_message": failure.get("message", ""),
        "failure_time": failure.get("time", np.nan),
        "failure_step": failure.get("step", -1),
        "failure_particle": failure.get("particle", -1),
        "failure_criterion": failure.get("criterion", ""),
        "python": platform.python_version(),
        "host": platform.node(),
        **gap_attributes(result),
    }


def gap_attributes(result: RunResult) -> dict:
    """gap_times, gap_x: where and when each recorded gap opened (absent without gaps)."""
    gaps = result.gaps.gaps if result.gaps else []
    if not gaps:
        return {}
    return {
        "gap_times": np.array([g["time"] for g in gaps]),
        "gap_x": np.array([g["x"] for g in gaps]),
    }
