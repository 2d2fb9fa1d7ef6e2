"""The material library (`materials.yaml`) and the parsing of quantities with units.

A quantity is a number (taken as SI) or a string with its unit, parsed by pint
("2.703 g/cm^3", "5.24 km/s", "6e8 Pa", "1 bar") and converted to the SI unit of its
field; a string of the wrong dimension is a ValueError of one line naming the field.

    >>> material("cu").params["C0"]
    3940.0
"""

from __future__ import annotations

import functools
import math
from dataclasses import dataclass, field
from pathlib import Path

from .. import yamlio
from .units import parse_quantity, registry

LIBRARY = Path(__file__).with_name("materials.yaml")

# The SI unit of every field, per equation of state; fields marked optional may be left out.
SI_UNITS = {
    "rho0": "kg/m^3",
    "C0": "m/s",
    "s": "dimensionless",
    "Gamma0": "dimensionless",
    "gamma": "dimensionless",
    "p_inf": "Pa",
    "p0": "Pa",
    "A": "Pa",
    "B": "Pa",
    "E0": "J/kg",
    "a": "dimensionless",
    "b": "dimensionless",
    "alpha": "dimensionless",
    "beta": "dimensionless",
    "E_iv": "J/kg",
    "E_cv": "J/kg",
}
TILLOTSON = ("rho0", "A", "B", "E0", "a", "b", "alpha", "beta", "E_iv", "E_cv")
EOS_FIELDS = {
    "mie_gruneisen": (("rho0", "C0", "s", "Gamma0"), ()),
    "stiffened_gas": (("gamma", "p_inf"), ("rho0", "p0")),
    "ideal_gas": (("gamma",), ("rho0", "p0")),
    "tillotson": (TILLOTSON, ()),
}
TEXT_FIELDS = ("name", "eos", "source")


def quantity(value, unit: str, where: str) -> float:
    """`value` (a number in SI, or a string with a unit) in `unit`, as a finite float.

    ValueError (one line naming `where`) for a wrong dimension, an unknown unit, a string
    that is not a quantity, or a value that is not finite (`units.parse_quantity`)."""
    if isinstance(value, bool):
        raise ValueError(f"{where}: {value!r} is not a number")
    if isinstance(value, str):
        want = registry().Quantity(1.0, unit).dimensionality
        return parse_quantity(value, unit, where, f"{want} ({unit})")
    if not isinstance(value, (int, float)):
        raise ValueError(f"{where}: {value!r} is neither a number nor a quantity string")
    if not math.isfinite(float(value)):
        raise ValueError(f"{where}: {value!r} is not finite")
    return float(value)


@dataclass(frozen=True)
class Material:
    """A named material: its equation of state, parameters in SI, and their source."""

    key: str
    name: str
    eos: str
    params: dict = field(default_factory=dict)
    source: str = ""

    def __getitem__(self, item: str) -> float:
        return self.params[item]


def parse_material(key: str, entry: dict) -> Material:
    """One entry of a material file -> Material (SI). ValueError naming the field."""
    if not isinstance(entry, dict):
        raise ValueError(f"materials.{key}: expected a mapping, got {entry!r}")
    eos = entry.get("eos")
    if eos not in EOS_FIELDS:
        raise ValueError(f"materials.{key}.eos: {eos!r} is not one of {sorted(EOS_FIELDS)}")
    required, optional = EOS_FIELDS[eos]
    unknown = sorted(set(entry) - set(required) - set(optional) - set(TEXT_FIELDS))
    if unknown:
        raise ValueError(f"materials.{key}.{unknown[0]}: unknown field for eos {eos}")
    missing = [f for f in required if f not in entry]
    if missing:
        raise ValueError(f"materials.{key}.{missing[0]}: missing (eos {eos} needs {required})")
    params = {
        f: quantity(entry[f], SI_UNITS[f], f"materials.{key}.{f}")
        for f in required + optional
        if f in entry
    }
    for f in ("rho0", "C0", "gamma"):
        if f in params and not params[f] > 0:
            raise ValueError(f"materials.{key}.{f}: must be positive, got {params[f]}")
    if "gamma" in params and not params["gamma"] > 1:
        raise ValueError(f"materials.{key}.gamma: must exceed 1, got {params['gamma']}")
    return Material(key, str(entry.get("name", key)), eos, params, str(entry.get("source", "")))


def load_materials(path: str | Path | None = None) -> dict[str, Material]:
    """Every material of a library file (default: the package's `materials.yaml`)."""
    text = Path(path or LIBRARY).read_text(encoding="utf-8")
    data = yamlio.load(text) or {}
    return {key: parse_material(key, entry) for key, entry in data.items()}


@functools.cache
def _library() -> dict[str, Material]:
    return load_materials()


def material(key: str) -> Material:
    """A material of the package's library by its key (e.g. "cu", "al6061", "water_sg")."""
    lib = _library()
    if key not in lib:
        raise KeyError(f"no material {key!r}; the library has {sorted(lib)}")
    return lib[key]
