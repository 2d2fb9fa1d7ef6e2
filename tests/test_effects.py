"""Effects: `auto` decides from the scene and says why; an effect off costs nothing and
changes nothing beyond its coefficient; the output records the effects used."""

import json

import numpy as np
import pytest
import xarray as xr

from sphshock.cli import main
from sphshock.scene import load_scene
from sphshock.sph.effects import plan_effects
from sphshock.sph.solver import run

AUTO = ["effects.variable_h=auto", "effects.viscosity=auto", "effects.mass_flux=auto"]


def test_auto_homogeneous_target_gets_no_mass_flux():
    plan = plan_effects(load_scene("homogeneous", AUTO))
    assert not plan.mass_flux and plan.viscosity and plan.variable_h
    assert "no material interface" in plan.reasons["mass_flux"]


def test_auto_bilayer_impact_gets_all_three():
    plan = plan_effects(load_scene("bilayer", AUTO))
    assert plan.variable_h and plan.viscosity and plan.mass_flux
    assert "x = 0.7" in plan.reasons["mass_flux"]
    assert "approach" in plan.reasons["viscosity"]
    assert "compression" in plan.reasons["variable_h"]


def test_auto_weak_impact_gets_constant_h():
    plan = plan_effects(load_scene("bilayer", AUTO + ["layers.0.u=0.005"]))
    assert not plan.variable_h and plan.viscosity
    assert "below" in plan.reasons["variable_h"]


def test_auto_receding_layers_get_no_viscosity():
    plan = plan_effects(load_scene("homogeneous", AUTO + ["layers.0.u=-0.2"]))
    assert not plan.viscosity
    assert "no compressive wave" in plan.reasons["viscosity"]


def test_explicit_switches_are_kept_with_their_reason():
    plan = plan_effects(load_scene("zisis2013", ["effects.viscosity=off"]))
    assert plan.variable_h and not plan.viscosity and plan.mass_flux
    assert plan.reasons["viscosity"] == "set off in the scene"


SHORT = ["t_end=0.06", "output_times=[0.03, 0.06]", "n_per_length=200"]


def final_state(*overrides):
    result = run(load_scene("zisis2013", SHORT + list(overrides)), progress=False)
    assert result.completed
    return result.states[-1]


def assert_same(a, b):
    for key in ("x", "u", "rho", "h"):
        assert np.allclose(a[key], b[key], rtol=1e-14, atol=1e-14), key


def test_mass_flux_off_equals_alpha_rho_zero():
    assert_same(final_state("effects.mass_flux=off"), final_state("numerics.alpha_rho=0"))


def test_viscosity_off_equals_alpha_u_zero():
    weak = ["layers.0.u=0.1"]  # stays stable without viscosity
    assert_same(
        final_state("effects.viscosity=off", *weak), final_state("numerics.alpha_u=0", *weak)
    )


def test_constant_h_keeps_the_initial_smoothing_length():
    state = final_state("effects.variable_h=off")
    assert np.all(state["h"] == 1.2 / 200)


def test_effects_and_reasons_are_in_the_output(tmp_path):
    out = tmp_path / "run.nc"
    settings = [arg for override in SHORT + AUTO for arg in ("--set", override)]
    assert main(["run", "homogeneous", "--out", str(out), "--quiet", *settings]) == 0
    with xr.open_dataset(out) as ds:
        effects = json.loads(ds.attrs["effects"])
        assert ds.attrs["effects_used"] == "variable_h viscosity"
    assert effects["mass_flux"] == {
        "on": False,
        "reason": "auto: no material interface with a jump in rho0 or Ca",
    }


@pytest.mark.parametrize(
    "scene, overrides, advised",
    [
        ("zisis2013", [], False),  # density ratio 2, Ca ratio 4: the paper's scheme holds it
        ("hard-light-in-heavy", ["materials.beta.rho0=0.1"], False),  # 1:10 holds
        ("hard-light-in-heavy", ["materials.beta.rho0=0.05"], True),  # 1:20 does not
        ("hard-ca-ratio", ["materials.beta.Ca=100"], True),  # a layer beside a 100x softer one
        ("hard-ca-ratio", ["materials.beta.Ca=50"], False),
        ("hard-light-in-heavy", ["numerics.scheme=riemann"], False),  # already riemann
    ],
)
def test_plan_advises_riemann_beyond_the_paper_schemes_limits(scene, overrides, advised):
    """The limits of the stability map: a density contrast above 10 or a Ca contrast of 100."""
    plan = plan_effects(load_scene(scene, overrides))
    assert bool(plan.scheme_advice) == advised, plan.scheme_advice
    if advised:
        assert "numerics.scheme=riemann" in plan.scheme_advice
        assert "advice:" in plan.summary() and "alpha|beta" in plan.scheme_advice
