"""Shared fixtures: the paper's benchmark run once per test session and reused."""

import functools

import pytest

from sphshock.scene import load_scene
from sphshock.sph.effects import plan_effects
from sphshock.sph.solver import run


@functools.cache
def cached_run(name: str, *overrides: str):
    scene = load_scene(name, list(overrides))
    return run(scene, plan_effects(scene), progress=False)


@pytest.fixture(scope="session")
def paper_runs():
    """zisis2013 at n_l = 400 with viscosity only (alpha_rho = 0) and with alpha_rho = 0.4."""
    return {alpha: cached_run("zisis2013", f"numerics.alpha_rho={alpha}") for alpha in (0.0, 0.4)}
