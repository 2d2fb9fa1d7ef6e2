"""The schemes as the solver sees them: one object per scheme (after PySPH's `Scheme` and
Spheral's `Physics`) that says which kernel switches and numbers it compiles in, which
per-particle data it needs, how its sound speed and synchronised state read, and which tiny
scene compiles it. The time loop is the same for all (`kernels.step.advance`).

- `PaperScheme`: eqs. (11)-(23) as published, with the effects plan's terms and forms;
- `RiemannScheme`: the pair Riemann rates (numerics.scheme = riemann);
- `EnergyScheme`: riemann with the internal-energy equation, for p(rho, e) (docs/energy.md);
- `TotalLagrangianScheme`: riemann's dissipation on fixed-pair bodies with contacts
  (numerics.tension = total_lagrangian, docs/tension.md).

Adding a scheme: a subclass here and a module of kernel hooks under a switch of its own.
"""

from __future__ import annotations

import numpy as np

from sphshock.thermo import eos

from .kernels import state as ks

# numerics.tension that selects `TotalLagrangianScheme`
TOTAL_LAGRANGIAN = "total_lagrangian"
# With reconstruction, a pair approaching faster than this many mean sound speeds takes a
# falling share of the reconstruction, none from twice it on (numerics.shock_mach): the pairs
# of a shock's front and of an impact's start-up, where a reconstruction from one-sided
# slopes would under-dissipate. A step at 0.2 instead, or a ramp from 0.1, 0.15 or 0.3:
# docs/scheme.md.
SHOCK_MACH = 0.2


def _boundaries(*keys: np.ndarray) -> np.ndarray:
    """An int64 label per particle, advanced wherever any of `keys` changes between
    neighbours (the regions of the spacing relaxation)."""
    change = np.zeros(keys[0].size - 1, bool) if keys[0].size else np.zeros(0, bool)
    for key in keys:
        change |= key[1:] != key[:-1]
    return np.concatenate([[0], np.cumsum(change)]).astype(np.int64)


class PaperScheme:
    """The paper's scheme (numerics.scheme = paper)."""

    name = "paper"
    energy = False
    total_lagrangian = False

    def __init__(self, numerics, plan):
        self.numerics = numerics
        self.plan = plan

    def switch_values(self) -> dict:
        """The kernel switches by name, as truth values."""
        return {
            **self.plan.switches(),
            "omega_volume": self.numerics.omega == "volume",
            "riemann": False,
            "energy": False,
            "total_lagrangian": False,
            "reconstruction": False,
        }

    def switches(self) -> ks.Switches:
        return ks.switches(**self.switch_values())

    def variant(self) -> str:
        """The compiled variant's name: its switches, on or off."""
        on = self.switch_values()
        return ",".join(f"{name}={'on' if on[name] else 'off'}" for name in ks.SWITCHES)

    def params(self) -> ks.Params:
        num = self.numerics
        return ks.Params(
            eta=num.eta,
            kappa=num.kappa,
            alpha_u=num.alpha_u,
            beta=num.beta,
            alpha_rho=num.alpha_rho,
            receding=1.0,
            relax=num.alpha_rho,  # the `volume` form relaxes at alpha_rho c/h
            relax_ends=True,
            shock_mach=0.0,
        )

    def fixed(self, particles, scene=None) -> ks.Fixed:
        """Per-particle data; the spacing relaxation's regions end where rho0 or Ca change."""
        inv_ca = 1.0 / particles.Ca
        return ks.Fixed(
            particles.mass,
            particles.rho0,
            inv_ca,
            np.asarray(particles.layer, np.int64),
            _boundaries(particles.rho0, inv_ca),
            *ks.no_eos(),
        )

    def initial_energy(self, particles) -> np.ndarray:
        return np.zeros(0)

    def sound_and_impedance(self, particles, fixed, rho, e) -> tuple[np.ndarray, np.ndarray]:
        """c = Ca^-1/2 (eq. 8) and Z = rho0 c, fixed per material."""
        sound = eos.sound_speed(particles.Ca)
        return sound, particles.rho0 * sound

    def bodies(self, particles, scene):
        """(the kernels' `Bodies`, their description or None)."""
        return ks.no_bodies(), None

    def synchronised(self, lf, stage, fixed, dt_prev) -> dict:
        """(rho, u, e)^k from the half step and the last rates, as in eq. (19c)."""
        half = 0.5 * dt_prev
        rho = lf.rho_half + half * lf.drho_prev
        u = lf.u_half + half * lf.du_prev
        variable_h = self.plan.variable_h or self.total_lagrangian
        h = self.numerics.eta * fixed.mass / rho if variable_h else stage.h.copy()
        state = {"x": lf.x.copy(), "u": u, "rho": rho, "h": h}
        return {**state, **self.pressure(lf, fixed, rho, half)}

    def pressure(self, lf, fixed, rho, half) -> dict:
        return {"p": eos.pressure(rho, fixed.rho0, 1.0 / fixed.inv_ca)}

    def warm_up_data(self) -> dict:
        """The scene that compiles this scheme's kernels in two steps (`solver.warm_up`)."""
        return {
            "name": "warm-up",
            "materials": {"a": {"rho0": 1.0, "Ca": 1.0}},
            "layers": [
                {"material": "a", "x": [0.0, 0.1], "u": 1.0},
                {"material": "a", "x": [0.1, 0.2]},
            ],
            "n_per_length": 100,
            "t_end": 0.002,
            "numerics": {"dt": 1e-3},
        }


class RiemannScheme(PaperScheme):
    """Impedance-weighted pair Riemann problems (numerics.scheme = riemann); the paper's
    forms of the mass flux do not apply."""

    name = "riemann"

    def switch_values(self) -> dict:
        return {
            **super().switch_values(),
            "spacing_relaxation": self.relaxed,
            "delta_diffusion": False,
            "mass_flux": self.plan.mass_flux,
            "riemann": True,
            "reconstruction": self.reconstructed,
        }

    @property
    def reconstructed(self) -> bool:
        """numerics.reconstruction: the pair states reconstructed to the midpoint, limited
        (docs/scheme.md)."""
        return self.numerics.reconstruction != "none"

    @property
    def relaxed(self) -> bool:
        """With reconstruction, the continuity density relaxed to the spacing's within each
        layer at numerics.spacing_relaxation c/h: off unless a scene asks (it biased the
        sandwich's beta* by -0.1 % and sets rho without work; docs/scheme.md)."""
        return self.reconstructed and bool(self.numerics.spacing_relaxation)

    def params(self) -> ks.Params:
        if not self.reconstructed:
            return super().params()
        rate, mach = self.numerics.spacing_relaxation, self.numerics.shock_mach
        return (
            super()
            .params()
            ._replace(
                relax=rate or 0.0,
                relax_ends=False,
                shock_mach=SHOCK_MACH if mach is None else mach,
            )
        )

    def fixed(self, particles, scene=None) -> ks.Fixed:
        """With the relaxation its regions are the layers."""
        fixed = super().fixed(particles, scene)
        return fixed._replace(interface=fixed.layer) if self.relaxed else fixed

    def warm_up_data(self) -> dict:
        data = super().warm_up_data()
        return {**data, "numerics": {"dt": 1e-3, "scheme": "riemann"}}


class EnergyScheme(RiemannScheme):
    """riemann with the internal-energy equation: each particle carries its EoS as a kind and
    a row of parameters (`Material.eos_row`), its specific internal energy e from the layer's
    initial (rho, p) through the inverse of the EoS, and e's leapfrog state beside rho's
    and u's. The spacing relaxation always runs (at numerics.spacing_relaxation c/h, within
    each layer, not at the free ends)."""

    name = "energy"
    energy = True

    def switch_values(self) -> dict:
        return {
            **super().switch_values(),
            "spacing_relaxation": True,
            "energy": True,
        }

    def params(self) -> ks.Params:
        return (
            super()
            .params()
            ._replace(
                # reconstructed jumps need no tuning of Pi on receding pairs
                receding=1.0 if self.reconstructed else self.numerics.receding_dissipation,
                relax=self.numerics.spacing_relaxation,
                relax_ends=False,
            )
        )

    def fixed(self, particles, scene=None) -> ks.Fixed:
        """With the EoS rows of `eos_arrays`; the relaxation's regions are the layers."""
        kind, params = eos_arrays(scene, particles.material)
        layer = np.asarray(particles.layer, np.int64)
        return super().fixed(particles)._replace(interface=layer, eos_kind=kind, eos_params=params)

    def initial_energy(self, particles) -> np.ndarray:
        return particles.energy.copy()

    def sound_and_impedance(self, particles, fixed, rho, e):
        """c and Z = rho c of the initial state by the kernels' own EoS (the kernel
        recomputes both for every state)."""
        _, sound = pressure_and_sound(fixed.eos_kind, fixed.eos_params, rho, e)
        return sound, rho * sound

    def pressure(self, lf, fixed, rho, half) -> dict:
        e = lf.e_half + half * lf.de_prev
        p, _ = pressure_and_sound(fixed.eos_kind, fixed.eos_params, rho, e)
        return {"p": p, "e": e}

    def warm_up_data(self) -> dict:
        data = super().warm_up_data()
        gas = {"eos": "ideal_gas", "gamma": 1.4, "rho0": 1.0, "p0": 1.0}
        return {**data, "materials": {"a": gas}}


class TotalLagrangianScheme(RiemannScheme):
    """Every layer a body with fixed pairs, contacts between them (numerics.tension =
    total_lagrangian): no density equation, so variable_h, the mass flux and Omega do not
    apply; riemann's pair dissipation with the plan's viscosity."""

    name = "total_lagrangian"
    total_lagrangian = True

    def switch_values(self) -> dict:
        off = dict.fromkeys(ks.SWITCHES, False)
        return {**off, "viscosity": self.plan.viscosity, "total_lagrangian": True}

    def bodies(self, particles, scene):
        from .contacts import build_bodies  # the contacts import the kernels' groups only

        description = build_bodies(particles, scene)
        return description.kernel, description

    def warm_up_data(self) -> dict:
        data = super().warm_up_data()
        numerics = {"dt": 1e-3, "scheme": "riemann", "tension": TOTAL_LAGRANGIAN}
        return {**data, "numerics": numerics}


def scheme_for(numerics, plan) -> PaperScheme:
    """The scheme object of a scene's numerics and its effects plan."""
    if getattr(numerics, "tension", "none") == TOTAL_LAGRANGIAN:
        return TotalLagrangianScheme(numerics, plan)
    if plan.energy:
        return EnergyScheme(numerics, plan)
    if numerics.scheme == "riemann":
        return RiemannScheme(numerics, plan)
    return PaperScheme(numerics, plan)


# --- the energy equation's per-particle data -------------------------------------------


def eos_arrays(scene, material: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Per particle the EoS kind and its row of parameters (`Material.eos_row`), as
    `thermo.eos.eos_state` takes them."""
    rows = [scene.materials[name].eos_row() for name in scene.material_names]
    return (
        np.asarray([kind for kind, _ in rows], dtype=np.int64)[material],
        np.asarray([row for _, row in rows], dtype=float)[material],
    )


def initial_energy(scene, layer: np.ndarray) -> np.ndarray:
    """e of every particle from its layer's initial density and pressure."""
    per_layer = np.array(
        [
            scene.materials[lay.material].energy(scene.layer_density(k), scene.layer_pressure(k))
            for k, lay in enumerate(scene.layers)
        ]
    )
    return per_layer[layer]


def pressure_and_sound(kind, params, rho, e) -> tuple[np.ndarray, np.ndarray]:
    """p and c of every particle (NumPy arrays), by the kernels' own `eos_state`."""
    p, c = np.empty(rho.size), np.empty(rho.size)
    eos.eos_states(kind, params, np.asarray(rho, float), np.asarray(e, float), p, c)
    return p, c


__all__ = [
    "EnergyScheme",
    "PaperScheme",
    "RiemannScheme",
    "TOTAL_LAGRANGIAN",
    "TotalLagrangianScheme",
    "scheme_for",
]
