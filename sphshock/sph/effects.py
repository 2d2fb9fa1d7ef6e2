"""Which terms a scene needs, and why.

Each effect of a scene is `on`, `off` or `auto`; `plan_effects` turns the scene
into an `EffectsPlan` of booleans with a one-line reason for each. The plan
picks the Numba kernel compiled for exactly that combination, so an effect
that is off costs nothing.
"""

from __future__ import annotations

import json
from dataclasses import dataclass

from sphshock.scene import Scene

EFFECTS = ("variable_h", "viscosity", "mass_flux")
# The forms of the mass-flux effect (scene.MASS_FLUX_FORMS), each its own kernel switch
# (compiled only when used).
FORM_MEANING = {
    "paper": "the paper's eq. (23)",
    "volume": "eq. (23) with rho relaxed to the particle spacing (no plateau bias)",
    "delta": "delta-SPH density diffusion in pressure form (Antuono et al. 2010)",
}


# Where the paper's scheme stops holding an interface (the stability map, docs/stability.md):
# beyond a 1:10 density ratio at alpha_rho = 0.4, and a layer beside a much softer one.
PAPER_DENSITY_CONTRAST = 10.0
PAPER_CA_CONTRAST = 100.0


@dataclass(frozen=True)
class EffectsPlan:
    variable_h: bool
    viscosity: bool
    mass_flux: bool
    reasons: dict
    mass_flux_form: str = "paper"
    scheme: str = "paper"
    # why the scene calls for the riemann scheme, when it runs the paper's ("" otherwise)
    scheme_advice: str = ""
    # numerics.tension and numerics.contact (docs/tension.md)
    tension: str = "none"
    contact: str = "bond"
    # the energy equation: why the scene needs it ("" when its EoS are all barotropic)
    energy: str = ""

    def switches(self) -> dict:
        """The kernel switches this plan decides (`kernels.SWITCHES` but omega_volume, which
        numerics.omega decides): variable_h, viscosity, the term (23), the relaxation to
        the spacing density, and delta-SPH. The `volume` form is (23) plus the relaxation."""
        form = self.mass_flux_form if self.mass_flux else None
        return {
            "variable_h": self.variable_h,
            "viscosity": self.viscosity,
            "mass_flux": form in ("paper", "volume"),
            "spacing_relaxation": form == "volume",
            "delta_diffusion": form == "delta",
        }

    def as_dict(self) -> dict:
        plan = {name: {"on": getattr(self, name), "reason": self.reasons[name]} for name in EFFECTS}
        if self.mass_flux:
            plan["mass_flux"]["form"] = self.mass_flux_form
        return plan

    def to_json(self) -> str:
        return json.dumps(self.as_dict())

    def summary(self) -> str:
        """One readable block: effect, on/off, reason."""
        lines = [
            f"  {name:<11} {'on ' if getattr(self, name) else 'off'}  {self.reasons[name]}"
            for name in EFFECTS
        ]
        if self.mass_flux and self.scheme == "paper":
            lines.append(
                f"  {'':<11}      form {self.mass_flux_form}: {FORM_MEANING[self.mass_flux_form]}"
            )
        if self.energy:
            lines.append(f"  {'energy':<11} on   {self.energy}")
        if self.tension != "none":
            lines.append(f"  {'scheme':<11} {self.scheme}")
            lines.append(
                f"  {'tension':<11} {self.tension}: each layer a body, contacts {self.contact} "
                "(a gap: push); rho = rho0/F, so variable_h and mass_flux do not apply"
            )
            return "\n".join(lines)
        if self.scheme == "riemann" and self.mass_flux:
            lines.append(
                f"  {'':<11}      the riemann scheme's pressure-jump term on layer boundaries"
            )
        lines.append(f"  {'scheme':<11} {self.scheme}")
        if self.scheme_advice:
            lines.append(f"  {'':<11} advice: {self.scheme_advice}")
        return "\n".join(lines)


def plan_effects(scene: Scene) -> EffectsPlan:
    decided, reasons = {}, {}
    auto_rules = {
        "variable_h": _auto_variable_h,
        "viscosity": _auto_viscosity,
        "mass_flux": _auto_mass_flux,
    }
    for name in EFFECTS:
        switch = getattr(scene.effects, name)
        if switch == "auto":
            decided[name], reasons[name] = auto_rules[name](scene)
            reasons[name] = "auto: " + reasons[name]
        else:
            decided[name] = switch == "on"
            reasons[name] = f"set {switch} in the scene"
    return EffectsPlan(
        reasons=reasons,
        mass_flux_form=scene.effects.mass_flux_form,
        scheme=scene.numerics.scheme,
        scheme_advice=scheme_advice(scene) if scene.numerics.scheme == "paper" else "",
        tension=scene.numerics.tension,
        contact=scene.numerics.contact,
        energy=_energy_reason(scene),
        **decided,
    )


def _energy_reason(scene: Scene) -> str:
    real = [f"{n} ({m.eos})" for n, m in scene.materials.items() if m.has_energy]
    if not real:
        return ""
    return f"p(rho, e) of {', '.join(real)}: the internal-energy equation (schemes.EnergyScheme)"


def scheme_advice(scene: Scene) -> str:
    """Why the paper's scheme is known not to hold an interface of this scene ("" if none):
    a density contrast beyond PAPER_DENSITY_CONTRAST, or a Ca contrast of
    PAPER_CA_CONTRAST or more, across a contact of two layers (the stability map)."""
    for contact in scene.interfaces():
        a, b = contact["left"], contact["right"]
        if a is None or b is None:
            continue
        left, right = scene.materials[a], scene.materials[b]
        density = max(left.rho0 / right.rho0, right.rho0 / left.rho0)
        stiffness = max(left.Ca / right.Ca, right.Ca / left.Ca)
        if density > PAPER_DENSITY_CONTRAST or stiffness >= PAPER_CA_CONTRAST:
            what = (
                f"density ratio {density:g}:1"
                if density > PAPER_DENSITY_CONTRAST
                else f"Ca ratio {stiffness:g}:1"
            )
            return (
                f"the interface {a}|{b} at x = {contact['x']:g} has a {what}, beyond what the "
                "paper's scheme holds (docs/stability.md); use numerics.scheme=riemann"
            )
    return ""


def _approaching_layers(scene: Scene) -> list[tuple[int, int]]:
    """Pairs of layers (k < l) whose matter approaches: u_k > u_l."""
    layers = scene.layers
    return [
        (k, m)
        for k in range(len(layers))
        for m in range(k + 1, len(layers))
        if layers[k].u > layers[m].u
    ]


def _auto_viscosity(scene: Scene):
    if scene.has_energy:
        for k in range(1, len(scene.layers)):
            if scene.layer_pressure(k - 1) != scene.layer_pressure(k):
                return True, f"layers {k - 1} and {k} start at different pressures: a shock forms"
    pairs = _approaching_layers(scene)
    if pairs:
        k, m = pairs[0]
        return True, (
            f"layers {k} and {m} approach (u = {scene.layers[k].u:g} > "
            f"{scene.layers[m].u:g}): a compressive wave forms"
        )
    return False, "no layers approach each other: no compressive wave"


def _auto_mass_flux(scene: Scene):
    jumps = [f["x"] for f in scene.interfaces() if f["material_jump"]]
    if jumps:
        return True, f"material interface with a jump in rho0 or Ca at x = {jumps[0]:g}"
    return False, "no material interface with a jump in rho0 or Ca"


def _auto_variable_h(scene: Scene):
    if scene.has_energy:
        return True, "an energy-dependent EoS: compression is not predicted here"
    compression = predicted_compression(scene)
    threshold = scene.effects.compression_threshold
    verdict = compression >= threshold
    word = "at or above" if verdict else "below"
    return verdict, (
        f"predicted compression rho/rho0 - 1 = {compression:.3g} is {word} "
        f"effects.compression_threshold = {threshold:g}"
    )


def predicted_compression(scene: Scene) -> float:
    """Largest rho/rho0 - 1 of the first impacts between approaching layers.

    From the exact two-material Riemann problem of each pair of approaching
    layers (u_k > u_l), both at rest density: the pre-analysis of the impact.
    """
    from sphshock.exact.riemann import MaterialState, riemann

    largest = 0.0
    for k, m in _approaching_layers(scene):
        a = scene.materials[scene.layers[k].material]
        b = scene.materials[scene.layers[m].material]
        solution = riemann(
            MaterialState(a.rho0, a.Ca, a.rho0, scene.layers[k].u),
            MaterialState(b.rho0, b.Ca, b.rho0, scene.layers[m].u),
        )
        largest = max(
            largest, solution.rho_star_left / a.rho0 - 1, solution.rho_star_right / b.rho0 - 1
        )
    return largest
