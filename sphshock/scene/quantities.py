"""The quantities of a scene as written: materials from the library, units converted.

Before a scene is validated (`sphshock.scene`), its mapping passes through `resolve`:

* a material `{library: cu}` takes the equation of state and parameters of the library's
  entry (`sphshock/thermo/materials.yaml`, in SI), converted into the scene's units; keys
  given beside `library` override the library's;
* with `units: {length, time, mass}`, every quantity written as a string with a unit
  ("2 mm", "1 km/s", "8.93 g/cm^3", "30 GPa") is converted into the scene's units; a bare
  number is taken as already in them;
* without `units`, the scene is non-dimensional (the paper's), and a quantity with a unit
  or a library material is an error naming the field and the fix.

Every problem is a ValueError of lines "field: problem and fix", joined by "; ".
"""

from __future__ import annotations

import copy

from ..thermo.units import UnitSystem

# The kind of each quantity of a scene (sphshock.thermo.units.DIMENSIONS).
MATERIAL_KINDS = {
    "rho0": "density",
    "Ca": "dimensionless",
    "C0": "velocity",
    "s": "dimensionless",
    "Gamma0": "dimensionless",
    "gamma": "dimensionless",
    "p_inf": "pressure",
    "p0": "pressure",
    "p_min": "pressure",
    "A": "pressure",
    "B": "pressure",
    "E0": "specific_energy",
    "a": "dimensionless",
    "b": "dimensionless",
    "alpha": "dimensionless",
    "beta": "dimensionless",
    "E_iv": "specific_energy",
    "E_cv": "specific_energy",
}
LAYER_KINDS = {"u": "velocity", "rho": "density", "p": "pressure"}


def resolve(data: dict) -> dict:
    """The scene mapping with library materials filled in and units converted."""
    if not isinstance(data, dict):
        return data
    data = copy.deepcopy(data)
    problems: list[str] = []
    system = _unit_system(data, problems)
    if problems:  # a bad unit system: the quantities cannot be read, say only that
        raise ValueError("; ".join(problems))
    materials = data.get("materials")
    if isinstance(materials, dict):
        for name, entry in materials.items():
            if isinstance(entry, dict):
                materials[name] = _material(name, entry, system, problems)
    layers = data.get("layers")
    if isinstance(layers, list):
        for k, layer in enumerate(layers):
            if not isinstance(layer, dict):
                continue
            where = f"layers.{k}"
            if isinstance(layer.get("x"), (list, tuple)):
                layer["x"] = [
                    _value(v, "length", f"{where}.x", system, problems) for v in layer["x"]
                ]
            for key, kind in LAYER_KINDS.items():
                if key in layer:
                    layer[key] = _value(layer[key], kind, f"{where}.{key}", system, problems)
    if "t_end" in data:
        data["t_end"] = _value(data["t_end"], "time", "t_end", system, problems)
    if isinstance(data.get("output_times"), list):
        data["output_times"] = [
            _value(t, "time", f"output_times.{k}", system, problems)
            for k, t in enumerate(data["output_times"])
        ]
    numerics = data.get("numerics")
    if isinstance(numerics, dict) and "dt" in numerics:
        numerics["dt"] = _value(numerics["dt"], "time", "numerics.dt", system, problems)
    if problems:
        raise ValueError("; ".join(problems))
    return data


def unit_system(units) -> UnitSystem | None:
    """The UnitSystem of a validated scene's `units` (None: non-dimensional)."""
    if units is None:
        return None
    return UnitSystem(units.length, units.time, units.mass)


def _unit_system(data: dict, problems: list[str]) -> UnitSystem | None:
    units = data.get("units")
    if units is None:
        return None
    if not isinstance(units, dict) or set(units) != {"length", "time", "mass"}:
        problems.append(
            "units: give the three base units, e.g. units: {length: mm, time: us, mass: mg}"
        )
        return None
    if not all(isinstance(v, str) for v in units.values()):
        problems.append("units: each base unit is a unit name, e.g. mm, us, mg")
        return None
    system = UnitSystem(units["length"], units["time"], units["mass"])
    try:
        system.check()
    except ValueError as err:
        problems.append(str(err))
        return None
    return system


def _material(name: str, entry: dict, system, problems: list[str]) -> dict:
    where = f"materials.{name}"
    out = dict(entry)
    key = out.get("library")
    if key is not None:
        from ..thermo.materials import material

        if system is None:
            problems.append(
                f"{where}.library: a library material is in SI units; give the scene "
                "units, e.g. units: {length: mm, time: us, mass: mg}"
            )
            return out
        try:
            found = material(str(key))
        except KeyError as err:
            problems.append(f"{where}.library: {err.args[0]}")
            return out
        merged = {"eos": found.eos}
        merged.update({f: system.from_si(v, MATERIAL_KINDS[f]) for f, v in found.params.items()})
        merged["source"] = found.source
        merged.update(out)
        out = merged
    for field, kind in MATERIAL_KINDS.items():
        if field in out:
            out[field] = _value(out[field], kind, f"{where}.{field}", system, problems)
    return out


def _value(value, kind: str, where: str, system, problems: list[str]):
    if isinstance(value, str) and system is None:
        problems.append(
            f"{where}: {value!r} carries a unit, but the scene is non-dimensional; give "
            "the scene units, e.g. units: {length: mm, time: us, mass: mg}, or a number"
        )
        return value
    if system is None or not isinstance(value, str):
        return value
    try:
        return system.value(value, kind, where)
    except ValueError as err:
        problems.append(str(err))
        return value
