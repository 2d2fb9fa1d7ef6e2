"""A scene's materials: their equations of state and parameters, and the scene's units.

Part of the scene model (`sphshock.scene` re-exports `Material` and `Units`): `Material` is
one entry of ``materials:``, validated per equation of state (the paper's barotropic
(3)/(5), or one of `sphshock.thermo.eos`, which need the energy equation), with its
reference state, sound speed and the inverse of its EoS for a layer's initial (rho, p).
"""

from __future__ import annotations

import math
from typing import Literal

from pydantic import BaseModel, ConfigDict, Field, model_serializer, model_validator


class StrictModel(BaseModel):
    # unknown keys, and infinite or NaN numbers (t_end = .inf, u = .nan), are refused
    model_config = ConfigDict(extra="forbid", frozen=True, allow_inf_nan=False)


# Fields added for real materials (issue 20), left out of a dump while unset, so that the
# dump (and every digest of it) of a scene of the paper's model is what it was before.
_UNSET_WHEN = {"eos": "barotropic", "source": "", "units": None, "reconstruction": "none"}


def drop_unset(data: dict, names) -> dict:
    return {
        k: v
        for k, v in data.items()
        if not (k in names and (v is None or _UNSET_WHEN.get(k, None) == v))
    }


# The equations of state of a material (materials.*.eos): the paper's barotropic (3)/(5),
# or one of sphshock.thermo.eos, which need the energy equation; with their parameters.
EOS_PARAMETERS = {
    "barotropic": ("rho0", "Ca"),
    "ideal_gas": ("gamma", "rho0", "p0"),
    "stiffened_gas": ("gamma", "p_inf", "rho0", "p0"),
    "mie_gruneisen": ("rho0", "C0", "s", "Gamma0"),
    "tillotson": ("rho0", "A", "B", "E0", "a", "b", "alpha", "beta", "E_iv", "E_cv"),
}
TILLOTSON_PARAMETERS = EOS_PARAMETERS["tillotson"][1:]


class Units(StrictModel):
    """The scene's base units (sphshock.thermo.units); every number is in them."""

    length: str
    time: str
    mass: str


class Material(StrictModel):
    eos: Literal[tuple(EOS_PARAMETERS)] = Field(
        "barotropic", description="equation of state (sphshock.thermo.eos; docs/materials.md)"
    )
    rho0: float = Field(gt=0, description="reference density")
    Ca: float | None = Field(
        None,
        gt=0,
        description="Cauchy number, eq. (6); for the other EoS derived: 1/c^2 at the "
        "reference state (their acoustic stiffness)",
    )
    C0: float | None = Field(None, gt=0, description="Mie-Grueneisen: Us = C0 + s up")
    s: float | None = Field(None, ge=0, description="Mie-Grueneisen: Us = C0 + s up")
    Gamma0: float | None = Field(None, ge=0, description="Mie-Grueneisen: Grueneisen Gamma0")
    gamma: float | None = Field(None, gt=1, description="gas: ratio of specific heats")
    p_inf: float | None = Field(None, ge=0, description="stiffened gas: p_inf")
    p0: float | None = Field(None, description="gas: the reference pressure")
    A: float | None = Field(None, gt=0, description="Tillotson: A (the bulk modulus)")
    B: float | None = Field(None, description="Tillotson: B")
    E0: float | None = Field(None, gt=0, description="Tillotson: E0")
    a: float | None = Field(None, ge=0, description="Tillotson: a")
    b: float | None = Field(None, ge=0, description="Tillotson: b")
    alpha: float | None = Field(None, ge=0, description="Tillotson: alpha")
    beta: float | None = Field(None, ge=0, description="Tillotson: beta")
    E_iv: float | None = Field(None, gt=0, description="Tillotson: incipient vaporisation")
    E_cv: float | None = Field(None, gt=0, description="Tillotson: complete vaporisation")
    p_min: float | None = Field(
        None,
        le=0,
        description="with the energy equation, the spall (cavitation) pressure: p is cut at "
        "it, so the material carries no more tension (default: none, any tension)",
    )
    library: str | None = Field(None, description="the entry of thermo/materials.yaml used")
    source: str = ""

    @model_serializer(mode="wrap")
    def _dump(self, handler):
        names = (
            *("eos", "C0", "s", "Gamma0", "gamma", "p_inf", "p0", "p_min", "library", "source"),
            *TILLOTSON_PARAMETERS,
        )
        out = drop_unset(handler(self), names)
        if self.eos != "barotropic":
            out.pop("Ca", None)  # derived
        return out

    @model_validator(mode="after")
    def _eos_parameters(self):
        needed = EOS_PARAMETERS[self.eos]
        missing = [f for f in needed if getattr(self, f) is None]
        if missing:
            raise ValueError(f"eos {self.eos} needs {', '.join(needed)}: give {missing[0]}")
        given = {f for fs in EOS_PARAMETERS.values() for f in fs} - set(needed) - {"Ca"}
        extra = sorted(f for f in given if getattr(self, f) is not None)
        if extra:
            raise ValueError(f"{extra[0]} is not a parameter of eos {self.eos}; drop it")
        if self.eos == "barotropic" and self.p_min is not None:
            raise ValueError("p_min applies to the energy equation's EoS, not barotropic; drop it")
        if self.eos != "barotropic":
            derived = 1.0 / self.reference_sound_speed() ** 2
            if self.Ca is not None and abs(self.Ca - derived) > 1e-9 * derived:
                raise ValueError(
                    f"Ca is derived for eos {self.eos} (1/c^2 = {derived:.6g}); drop it"
                )
            object.__setattr__(self, "Ca", derived)
        return self

    def tillotson_parameters(self) -> tuple:
        """rho0, A, B, E0, a, b, alpha, beta, E_iv, E_cv (thermo.eos.tillotson_pressure)."""
        return tuple(getattr(self, f) for f in EOS_PARAMETERS["tillotson"])

    def eos_row(self) -> tuple[int, tuple]:
        """The EoS as the compiled loops take it (`thermo.eos.eos_state`): its kind and a row
        of N_PARAMS numbers, its own parameters first, then the reference sound speed (the
        floor of c) at C_REF and p_min (-inf without one) at P_MIN."""
        from ..thermo import eos as thermo_eos

        own = {
            "barotropic": (thermo_eos.BAROTROPIC, (self.rho0, 1.0 / self.Ca)),
            "mie_gruneisen": (thermo_eos.MIE_GRUNEISEN, (self.rho0, self.C0, self.s, self.Gamma0)),
            "tillotson": (thermo_eos.TILLOTSON, self.tillotson_parameters()),
        }.get(self.eos, (thermo_eos.STIFFENED_GAS, (self.gamma, self.p_inf or 0.0)))
        kind, values = own
        row = [0.0] * thermo_eos.N_PARAMS
        row[: len(values)] = values
        row[thermo_eos.C_REF] = self.reference_sound_speed()
        row[thermo_eos.P_MIN] = -math.inf if self.p_min is None else self.p_min
        return kind, tuple(row)

    @property
    def has_energy(self) -> bool:
        """True when p depends on the internal energy (the energy equation is needed)."""
        return self.eos != "barotropic"

    def reference_sound_speed(self) -> float:
        """c at the reference state (rho0, p0; e = 0 for Mie-Grueneisen)."""
        return self.sound_speed(self.rho0, self.reference_pressure())

    def reference_pressure(self) -> float:
        return self.p0 if self.p0 is not None else 0.0

    def energy(self, rho: float, p: float) -> float:
        """The specific internal energy at (rho, p): the inverse of the EoS (barotropic:
        the elastic energy of the paper's model, `thermo.eos.specific_energy`)."""
        from ..thermo import eos as thermo_eos

        if self.eos == "barotropic":
            return float(thermo_eos.specific_energy(rho, self.rho0, self.Ca))
        if self.eos == "mie_gruneisen":
            return float(
                thermo_eos.mie_gruneisen_energy(rho, p, self.rho0, self.C0, self.s, self.Gamma0)
            )
        if self.eos == "tillotson":
            return float(thermo_eos.tillotson_energy(rho, p, *self.tillotson_parameters()))
        return float(thermo_eos.stiffened_energy(rho, p, self.gamma, self.p_inf or 0.0))

    def sound_speed(self, rho: float, p: float) -> float:
        """c at (rho, p)."""
        from ..thermo import eos as thermo_eos

        if self.eos == "barotropic":
            return 1.0 / math.sqrt(self.Ca)
        e = self.energy(rho, p)
        if self.eos == "mie_gruneisen":
            return float(
                thermo_eos.mie_gruneisen_sound_speed(
                    rho, e, self.rho0, self.C0, self.s, self.Gamma0
                )
            )
        if self.eos == "tillotson":
            return float(thermo_eos.tillotson_sound_speed(rho, e, *self.tillotson_parameters()))
        return float(thermo_eos.stiffened_sound_speed(rho, e, self.gamma, self.p_inf or 0.0))
