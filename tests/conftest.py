"""Shared fixtures: the paper's benchmark run once per test session and reused."""

import pytest
from helpers.runs import cached_run


@pytest.fixture(scope="session")
def paper_runs():
    """zisis2013 at n_l = 400 with viscosity only (alpha_rho = 0) and with alpha_rho = 0.4."""
    return {alpha: cached_run("zisis2013", f"numerics.alpha_rho={alpha}") for alpha in (0.0, 0.4)}
