"""The scene model: a scene, its layers, its numerical settings and its effects.

A scene names its materials (`materials`), its layers, the resolution, the times and the
numerical settings. `Scene` validates all of it at once: each problem becomes one line
naming the field and the fix, joined by "; " into one ValueError (`loading` turns it into
a `SceneError`). Quantities with units and library materials are resolved before
validation (`quantities`).
"""

from __future__ import annotations

import math
from typing import Literal

import yaml
from pydantic import (
    Field,
    field_validator,
    model_serializer,
    model_validator,
)

from . import quantities
from .materials import Material, StrictModel, Units, drop_unset

# The on/off/auto words. PyYAML reads a bare `on`/`off` as a boolean (YAML 1.1),
# so booleans are accepted and turned back into words.
Switch = Literal["on", "off", "auto"]
# The forms of the mass-flux effect (effects.mass_flux_form; sphshock.sph.effects says what each is)
MASS_FLUX_FORMS = ("paper", "volume", "delta")

# Relative tolerance when a layer edge is compared with the particle lattice.
LATTICE_TOL = 1e-6


class Layer(StrictModel):
    material: str
    x: tuple[float, float] = Field(description="half-open interval [x0, x1)")
    u: float = Field(0.0, description="initial velocity")
    rho: float | None = Field(
        None, gt=0, description="initial density (default: the material's rho0)"
    )
    p: float | None = Field(None, description="initial pressure (default: the material's p0, or 0)")


# The schemes (numerics.scheme): the paper's eqs. (13), (14), (22), (23), or the
# impedance-weighted pair Riemann problems of docs/scheme.md.
SCHEMES = ("paper", "riemann")
# What a scheme takes when the scene does not say: numerics.alpha_rho, numerics.omega and
# the time step (`None`: fixed, cfl 0.1 on the initial state; a number: adaptive cfl).
SCHEME_DEFAULTS = {
    "paper": {"alpha_rho": 0.4, "beta": 2.0, "omega": "mass", "adaptive_cfl": None},
    "riemann": {"alpha_rho": 1.0, "beta": 4.0, "omega": "volume", "adaptive_cfl": 0.1},
}
DEFAULT_SCHEME = "paper"
# The treatments of tension (numerics.tension; docs/tension.md): none, or total-Lagrangian
# SPH with every layer a body and contact constraints between the bodies (riemann only).
TENSIONS = ("none", "total_lagrangian")
# The contact between two touching layers under total_lagrangian (numerics.contact): `bond`
# (tied, carries tension: the Godunov reference's closed faces) or `push` (unbonded: pushes
# only, opens when it would pull, closes when the faces meet). A gap at t = 0 is `push`.
CONTACTS = ("bond", "push")
# The reconstruction of riemann's pair states (numerics.reconstruction): none (first order)
# or limited linear reconstruction to the pair midpoint (docs/scheme.md).
RECONSTRUCTIONS = ("none", "van_albada")
# Settings of the energy equation's scheme (sph.schemes.EnergyScheme), unset without it.
ENERGY_NUMERICS = ("receding_dissipation", "spacing_relaxation")
# Settings left out of a scene's dump when unset, so that the digests of scenes that do not
# use them stay as they were before the settings existed.
UNSET_NUMERICS = (*ENERGY_NUMERICS, "reconstruction", "shock_mach")


class Numerics(StrictModel):
    scheme: Literal[SCHEMES] = DEFAULT_SCHEME
    alpha_rho: float = Field(
        None,
        ge=0,
        description="mass-flux strength, eq. (23), or the strength of the pressure-jump term "
        "of `riemann` (default 0.4 for paper, 1 for riemann)",
    )
    alpha_u: float = Field(1.0, ge=0, description="viscosity strength, eq. (22)")
    beta: float = Field(
        None,
        ge=0,
        description="signal-speed factor, eq. (21); in riemann the strong-shock growth of the "
        "impedance (default 2 for paper, 4 for riemann)",
    )
    eta: float = Field(1.2, gt=0, description="smoothing-length factor, eq. (11)")
    kappa: float = Field(4.0, gt=0, description="kernel support in units of h")
    dt: float | None = Field(None, gt=0, description="fixed time step")
    cfl: float | None = Field(None, gt=0, le=1, description="safety factor omega of eq. (20)")
    momentum_tolerance: float = Field(1e-10, gt=0, description="largest relative momentum drift")
    energy_tolerance: float = Field(1e-3, ge=0, description="largest relative energy rise")
    # Omega of eq. (12) summed over masses / rho_i (the paper) or over volumes m_j/rho_j:
    # equal in a uniform material; `volume` keeps large density jumps stable (docs/stability.md).
    omega: Literal["mass", "volume"] = None
    receding_dissipation: float = Field(
        None,
        ge=0,
        le=1,
        description="with the energy equation, the riemann scheme's pair dissipation on "
        "receding pairs, as a fraction (default 0: approaching pairs only, as eq. 22; 1: every "
        "pair, as the barotropic riemann scheme)",
    )
    spacing_relaxation: float = Field(
        None,
        ge=0,
        description="with the energy equation (default 1) or reconstruction (default 0: off), "
        "the rate (in c/h) at which rho relaxes to the density of the particle spacing away "
        "from layer boundaries",
    )
    reconstruction: Literal[RECONSTRUCTIONS] = Field(
        "none",
        description="riemann: the pair states reconstructed to the pair midpoint with a "
        "slope limiter (van_albada) before the Riemann problem, or the particle states (none)",
    )
    shock_mach: float = Field(
        None,
        ge=0,
        description="with reconstruction, the approach speed (in units of the pair's mean "
        "sound speed) from which a pair's share of the reconstruction falls, to none at twice "
        "it: a shock's pairs keep the particle states (default 0.2)",
    )
    tension: Literal[TENSIONS] = Field(
        "none",
        description="treatment of tension: none, or total_lagrangian (each layer a "
        "total-Lagrangian body, contacts between them; needs scheme riemann; docs/tension.md)",
    )
    contact: Literal[CONTACTS] = Field(
        "bond",
        description="with total_lagrangian, the contact of touching layers: bond (never opens) "
        "or push (unbonded: carries no tension, opens and closes); a gap is always push",
    )

    @model_serializer(mode="wrap")
    def _dump(self, handler):
        return drop_unset(handler(self), UNSET_NUMERICS)

    @model_validator(mode="before")
    @classmethod
    def _scheme_defaults(cls, data):
        """alpha_rho, beta and omega not given take the scheme's own (SCHEME_DEFAULTS)."""
        if isinstance(data, dict):
            scheme = data.get("scheme", DEFAULT_SCHEME)
            defaults = SCHEME_DEFAULTS.get(scheme, SCHEME_DEFAULTS[DEFAULT_SCHEME])
            data = {
                **{k: defaults[k] for k in ("alpha_rho", "beta", "omega") if data.get(k) is None},
                **{k: v for k, v in data.items() if v is not None or k in ("dt", "cfl")},
            }
        return data

    @property
    def adaptive_cfl(self) -> float | None:
        """The CFL factor re-evaluated every step (numerics.cfl, or the scheme's default when
        neither dt nor cfl is given), or None for a fixed step."""
        if self.cfl is not None:
            return self.cfl
        if self.dt is not None:
            return None
        return SCHEME_DEFAULTS[self.scheme]["adaptive_cfl"]

    @model_validator(mode="after")
    def _one_time_step_rule(self):
        if self.dt is not None and self.cfl is not None:
            raise ValueError(
                "give either numerics.dt or numerics.cfl, not both "
                "(set numerics.dt=null to use the CFL factor)"
            )
        return self


class Effects(StrictModel):
    variable_h: Switch = "on"
    viscosity: Switch = "on"
    mass_flux: Switch = "on"
    # The form of the dissipative density term when mass_flux is on: the paper's (23),
    # (23) keeping the particle volumes consistent, or delta-SPH diffusing pressure.
    mass_flux_form: Literal[MASS_FLUX_FORMS] = "paper"
    # `auto` keeps h constant when the predicted largest compression rho/rho0 - 1 is below this
    compression_threshold: float = Field(0.01, ge=0)

    @field_validator("variable_h", "viscosity", "mass_flux", mode="before")
    @classmethod
    def _yaml_booleans(cls, value):
        if value is True:
            return "on"
        if value is False:
            return "off"
        return value


class Scene(StrictModel):
    name: str
    description: str = ""
    units: Units | None = Field(
        None, description="base units of length, time and mass; none: non-dimensional"
    )
    materials: dict[str, Material] = Field(min_length=1)
    layers: list[Layer] = Field(min_length=1)
    n_per_length: int = Field(gt=0, description="particles per unit length, eq. (18)")
    t_end: float = Field(gt=0)
    output_times: list[float] = Field(default_factory=list)
    numerics: Numerics = Numerics()
    effects: Effects = Effects()

    @model_serializer(mode="wrap")
    def _dump(self, handler):
        return drop_unset(handler(self), ("units",))

    @model_validator(mode="before")
    @classmethod
    def _resolve_quantities(cls, data):
        """Library materials filled in, quantities with units converted (`quantities`);
        a scene with a material of energy-dependent EoS takes the riemann scheme by default
        (the paper's scheme has no energy equation)."""
        data = quantities.resolve(data)
        if isinstance(data, dict) and isinstance(data.get("materials"), dict):
            real = any(
                isinstance(m, dict) and m.get("eos", "barotropic") != "barotropic"
                for m in data["materials"].values()
            )
            numerics = data.get("numerics")
            if real and (numerics is None or isinstance(numerics, dict)):
                numerics = dict(numerics or {})
                numerics.setdefault("scheme", "riemann")
                if numerics.get("reconstruction", "none") == "none":
                    numerics.setdefault("receding_dissipation", 0.0)
                numerics.setdefault("spacing_relaxation", 1.0)
                data = {**data, "numerics": numerics}
        return data

    @model_validator(mode="after")
    def _check_layout(self):
        problems = []
        problems.extend(self._state_problems())
        for k, layer in enumerate(self.layers):
            if layer.material not in self.materials:
                problems.append(
                    f"layers.{k}.material: unknown material {layer.material!r}; "
                    f"define it under materials (known: {', '.join(self.materials)})"
                )
            x0, x1 = layer.x
            if not x1 > x0:
                problems.append(
                    f"layers.{k}.x: empty layer [{x0}, {x1}); the right edge "
                    "must be larger than the left edge"
                )
            elif x1 - x0 < (1 - LATTICE_TOL) / self.n_per_length:
                problems.append(
                    f"layers.{k}.x: layer [{x0}, {x1}) is thinner than one particle "
                    f"spacing 1/n_per_length = {1 / self.n_per_length:g}; make it "
                    "thicker or raise n_per_length"
                )
            if x0 < 0:
                problems.append(
                    f"layers.{k}.x: the lattice starts at x = 0 (eq. 18); "
                    f"move the layer [{x0}, {x1}) to x >= 0"
                )
        for k in range(1, len(self.layers)):
            left, right = self.layers[k - 1].x, self.layers[k].x
            if right[0] < left[1] - LATTICE_TOL / self.n_per_length:
                problems.append(
                    f"layers.{k}.x: layer [{right[0]}, {right[1]}) overlaps layer "
                    f"{k - 1} [{left[0]}, {left[1]}); list layers in order along x "
                    "without overlap"
                )
        for k, t in enumerate(self.output_times):
            if not 0 <= t <= self.t_end:
                problems.append(f"output_times.{k}: {t} is outside [0, t_end = {self.t_end}]")
        if list(self.output_times) != sorted(self.output_times):
            problems.append("output_times: list the times in increasing order")
        num = self.numerics
        if num.tension == "total_lagrangian" and num.scheme != "riemann":
            problems.append(
                f"numerics.tension: total_lagrangian needs numerics.scheme riemann (its pair "
                f"dissipation and adaptive step), not {num.scheme}: set numerics.scheme=riemann "
                "or numerics.tension=none"
            )
        if num.contact != "bond" and num.tension == "none":
            problems.append(
                f"numerics.contact: {num.contact} applies only to numerics.tension="
                "total_lagrangian: set numerics.tension=total_lagrangian (and "
                "numerics.scheme=riemann) or drop numerics.contact"
            )
        if self.numerics.dt is not None and not problems:
            limit = self.cfl_limit()
            if self.numerics.dt > limit:
                problems.append(
                    f"numerics.dt: {self.numerics.dt:g} is above the CFL limit (20) "
                    f"min h/(c + u_impact) = {limit:.4g} of this scene; use a smaller "
                    "dt or numerics.cfl (e.g. 0.1)"
                )
        if problems:
            raise ValueError("; ".join(problems))
        return self

    def _state_problems(self) -> list[str]:
        """The layers' initial states and what energy-dependent equations of state need."""
        out = []
        num = self.numerics
        if self.has_energy and num.scheme != "riemann":
            out.append(
                f"numerics.scheme: {num.scheme} has no energy equation, which the materials' "
                "equations of state need; set numerics.scheme=riemann"
            )
        reconstructed = num.reconstruction != "none"
        if reconstructed and num.scheme != "riemann":
            out.append(
                f"numerics.reconstruction: the {num.scheme} scheme has no reconstruction; "
                "set numerics.scheme=riemann or drop it"
            )
        if num.shock_mach is not None and not reconstructed:
            out.append(
                "numerics.shock_mach: applies only with reconstruction; set "
                "numerics.reconstruction=van_albada or drop it"
            )
        if num.receding_dissipation is not None and reconstructed:
            out.append(
                "numerics.receding_dissipation: with reconstruction every pair takes the "
                "dissipation of its reconstructed jump; drop it"
            )
        for name in ENERGY_NUMERICS:
            if name == "spacing_relaxation" and reconstructed:
                continue  # the reconstructed scheme relaxes within each layer
            if not self.has_energy and getattr(num, name) is not None:
                out.append(
                    f"numerics.{name}: applies only with the energy equation (a material "
                    "with eos other than barotropic) or reconstruction; drop it"
                )
        if self.has_energy and num.tension != "none":
            out.append(
                "numerics.tension: total_lagrangian is not built for energy-dependent "
                "equations of state; set numerics.tension=none"
            )
        for k, layer in enumerate(self.layers):
            mat = self.materials.get(layer.material)
            if mat is None:
                continue
            if mat.eos == "barotropic" and (layer.rho is not None or layer.p is not None):
                out.append(
                    f"layers.{k}: a barotropic material starts at rho0, p = 0; drop "
                    "layers.{k}.rho and .p".replace("{k}", str(k))
                )
                continue
            try:
                ok = math.isfinite(self.layer_sound_speed(k)) and self.layer_sound_speed(k) > 0
            except (ArithmeticError, ValueError):
                ok = False
            if not ok:
                out.append(
                    f"layers.{k}: no real sound speed at rho = {self.layer_density(k):g}, "
                    f"p = {self.layer_pressure(k):g}; give a state the EoS allows"
                )
        return out

    # --- derived quantities -------------------------------------------------------
    @property
    def material_names(self) -> list[str]:
        return list(self.materials)

    @property
    def has_energy(self) -> bool:
        """True when some material's pressure depends on its internal energy."""
        return any(m.has_energy for m in self.materials.values())

    def layer_density(self, k: int) -> float:
        layer = self.layers[k]
        return layer.rho if layer.rho is not None else self.materials[layer.material].rho0

    def layer_pressure(self, k: int) -> float:
        layer = self.layers[k]
        if layer.p is not None:
            return layer.p
        mat = self.materials[layer.material]
        if mat.eos == "barotropic":
            from ..thermo import eos

            return float(eos.pressure(self.layer_density(k), mat.rho0, mat.Ca))
        return mat.reference_pressure()

    def layer_sound_speed(self, k: int) -> float:
        mat = self.materials[self.layers[k].material]
        return mat.sound_speed(self.layer_density(k), self.layer_pressure(k))

    def layer_index_ranges(self) -> list[tuple[int, int]]:
        """Particle index range [i0, i1) of each layer: round(x*n)."""
        n = self.n_per_length
        return [(round(layer.x[0] * n), round(layer.x[1] * n)) for layer in self.layers]

    def impact_speed(self) -> float:
        """u_impact of eq. (20): the largest relative velocity between layers."""
        speeds = [layer.u for layer in self.layers]
        return max(speeds) - min(speeds)

    def cfl_limit(self) -> float:
        """The largest stable dt of eq. (20) with omega = 1, on the initial state.

        Initially h = eta * m/rho = eta/n_per_length for every particle (m = rho dx); c is
        each layer's initial sound speed.
        """
        c_max = max(self.layer_sound_speed(k) for k in range(len(self.layers)))
        h0 = self.numerics.eta / self.n_per_length
        return h0 / (c_max + self.impact_speed())

    def time_step(self) -> float:
        """The first dt of the run: the fixed one, or cfl (default 0.1) times the limit (20)
        on the initial state. A fixed step stays; an adaptive one (numerics.adaptive_cfl)
        follows the state from here on."""
        if self.numerics.dt is not None:
            return self.numerics.dt
        cfl = self.numerics.cfl if self.numerics.cfl is not None else 0.1
        return cfl * self.cfl_limit()

    def interfaces(self) -> list[dict]:
        """Material interfaces and free surfaces of the initial layout, left to right.

        Each entry: x, the materials on the left and right (None for vacuum), and
        whether the two sides differ in rho0 or Ca.
        """
        out = []
        prev = None
        for layer in self.layers:
            if prev is None or layer.x[0] > prev.x[1] + LATTICE_TOL / self.n_per_length:
                if prev is not None:
                    out.append({"x": prev.x[1], "left": prev.material, "right": None})
                out.append({"x": layer.x[0], "left": None, "right": layer.material})
            else:
                out.append({"x": layer.x[0], "left": prev.material, "right": layer.material})
            prev = layer
        out.append({"x": prev.x[1], "left": prev.material, "right": None})
        for entry in out:
            a, b = entry["left"], entry["right"]
            entry["material_jump"] = (
                a is not None and b is not None and self.materials[a] != self.materials[b]
            )
        return out

    def to_yaml(self) -> str:
        return yaml.safe_dump(self.model_dump(mode="json"), sort_keys=False)
