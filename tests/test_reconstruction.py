"""The `riemann` scheme with its pair states reconstructed to the midpoint
(numerics.reconstruction = van_albada; issue 27), at the scheme's own settings: kappa = 4,
variable h, the adaptive step. The limiter's properties, the slopes, the order on a smooth
pulse, and the targets it reaches beside the first-order scheme (the same runs, side by side:
`python benchmarks/bench_robust.py`). Each bound sits just outside the value measured, in
the comment beside it.
"""

import numpy as np
import pytest
from helpers.runs import cached_run, conserves, row, table
from test_riemann_scheme import stack_scene

from sphshock.analysis import acoustic_pulse
from sphshock.analysis.resolution import confirms
from sphshock.scene import scene_from_dict
from sphshock.sph.effects import plan_effects
from sphshock.sph.kernels import rates
from sphshock.sph.kernels.riemann import layer_slopes, limited
from sphshock.sph.run_state import RunState
from sphshock.sph.schemes import scheme_for
from sphshock.sph.solver import make_particles, run

RIEMANN = {"scheme": "riemann", "dt": None}
RECONSTRUCTED = {**RIEMANN, "reconstruction": "van_albada"}
SETS = ("numerics.scheme=riemann", "numerics.dt=null", "numerics.reconstruction=van_albada")


# --- the limiter and the slopes ---------------------------------------------------------------


def test_limiter_is_van_albada_capped_and_never_crosses_the_states():
    """phi(r) = (r^2 + r)/(r^2 + 1) below r = 1, 1 above, 0 for opposite signs; the
    reconstructed jump 2 d - phi_i - phi_j keeps the sign of the raw jump 2 d and is no
    larger, so the pair dissipation stays non-negative."""
    d = 0.5
    for r, phi in [(-1.0, 0.0), (0.0, 0.0), (0.5, 0.6), (1.0, 1.0), (3.0, 1.0)]:
        assert limited(r * d, d) == pytest.approx(phi * d, rel=1e-15)
        assert limited(-r * d, -d) == pytest.approx(-phi * d, rel=1e-15)  # odd
    rng = np.random.default_rng(1)
    for s_i, s_j, half in rng.normal(size=(2000, 3)) * [1.0, 1.0, 1.0]:
        jump = 2 * half - limited(s_i, half) - limited(s_j, half)
        assert jump * half >= 0.0 and abs(jump) <= 2 * abs(half)


def slopes_of(u, p, layers, n=100):
    """du/dx and dp/dx of `layer_slopes` for particles on a lattice of 1/n over [0, 1] with
    the given fields, after the rates' own preparation (pairs, volumes, gradients)."""
    scene = scene_from_dict(
        {
            "name": "slopes",
            "materials": {"a": {"rho0": 1.0, "Ca": 1.0}},
            "layers": [{"material": "a", "x": list(edge)} for edge in layers],
            "n_per_length": n,
            "t_end": 0.1,
            "numerics": RECONSTRUCTED,
        }
    )
    particles = make_particles(scene)
    state = RunState(particles, scene, scheme_for(scene.numerics, plan_effects(scene)))
    x = particles.x.copy()
    stage = state.stage._replace(u=u(x), rho=1.0 + p(x))  # barotropic: p = rho - 1
    sw = state.switches
    rates(x, stage, state.fixed, state.work, state.pairs, state.bodies, state.params, sw,
          sw.riemann, sw.total_lagrangian)  # fmt: skip
    layer_slopes(x, stage, state.fixed, state.work, state.pairs)
    return x, state.work.slope_u.copy(), state.work.slope_p.copy()


def test_slopes_are_exact_for_a_linear_field_and_stop_at_layer_boundaries():
    """The normalised gradient of a linear u and p is exact at every particle, the free ends
    and the layer boundary included (measured 1e-15 relative); a step of u at the boundary
    of two layers is no slope at all on either side."""
    x, su, sp = slopes_of(lambda x: 0.3 - 2.0 * x, lambda x: 1e-3 * x, [(0, 0.5), (0.5, 1.0)])
    assert np.abs(su + 2.0).max() < 1e-12
    assert np.abs(sp / 1e-3 - 1.0).max() < 1e-10
    x, su, _ = slopes_of(
        lambda x: np.where(x < 0.5, 1.0, 0.0), lambda x: 0 * x, [(0, 0.5), (0.5, 1)]
    )
    assert np.abs(su).max() == 0.0


# --- smooth flow: the order ----------------------------------------------------------------


@pytest.fixture(scope="module")
def pulse_errors():
    return {
        scheme: {
            n: acoustic_pulse.l1_error(acoustic_pulse.run_pulse(n, numerics))
            for n in (100, 200, 400)
        }
        for scheme, numerics in (("first order", RIEMANN), ("reconstructed", RECONSTRUCTED))
    }


def test_smooth_pulse_is_second_order(pulse_errors):
    """L1 of u over the pulse at t = 0.5, n_l 100, 200, 400: first order 4.48e-2, 2.52e-2,
    1.35e-2 (orders 0.83, 0.90); reconstructed 1.315e-2, 3.36e-3, 8.93e-4 (orders 1.97,
    1.91; the target is 1.8; n_l 800 2.27e-4, 1.97: benchmarks/bench_robust.py)."""
    first, second = pulse_errors["first order"], pulse_errors["reconstructed"]
    orders = [np.log2(second[a] / second[b]) for a, b in ((100, 200), (200, 400))]
    assert min(orders) >= 1.9, orders  # measured 1.97, 1.91
    assert second[400] <= 9.0e-4  # measured 8.93e-4
    assert first[400] / second[400] >= 15.0  # measured 15.2


# --- the sandwich and the bilayers ----------------------------------------------------------


@pytest.fixture(scope="module")
def sandwich():
    return cached_run("zisis2013", *SETS, "n_per_length=400")


def test_sandwich_plateaus_reach_their_targets(sandwich):
    """n_l 400: first plateau +0.0040 % (first order -0.077 %; target 0.05 %), alpha*
    -0.0389 %, beta* -0.0378 % (-0.102, -0.243 %; target 0.1 %). The alpha|beta oscillation
    reads 0.0101 (first order 0.0081; 0.0063 with the pressure-jump term on rho0 c, which
    fails the 27x impact): the target, 0.004, is missed."""
    first = row(table(sandwich, [0.1]), 0.1, "plateau 1 (gamma, shock | contact)").rho_mean_bias
    later = table(sandwich, [0.2])
    alpha = row(later, 0.2, "plateau 3 (alpha, rarefaction tail | contact)").rho_mean_bias
    beta = row(later, 0.2, "plateau 4 (beta, contact | shock)").rho_mean_bias
    assert abs(first) <= 5e-5  # measured 4.0e-5
    assert abs(alpha) <= 4.0e-4 and abs(beta) <= 3.9e-4  # measured 3.89e-4, 3.78e-4
    assert row(later, 0.2, "interface alpha|beta").oscillation <= 0.0104  # measured 0.01015


def test_sandwich_conserves_momentum_and_dissipates_energy(sandwich):
    """The limiter keeps each pair's dissipation >= 0: the mechanical energy never rises."""
    ok, detail = conserves(sandwich, momentum=1e-12)
    assert ok, detail


# The worst headline plateau (mean |rho error|, >= 5 particles) at n_l 400, Ca ratio 1:
# (first order, reconstructed), measured.
BILAYERS = {0.1: (0.01465, 0.00670), 0.01: (0.03230, 0.01346), 0.001: (0.02834, 0.01155)}


@pytest.mark.parametrize("ratio", sorted(BILAYERS))
def test_light_layers_are_closer_than_first_order(ratio):
    """Light layers 1:10, 1:100, 1:1000: 0.67, 1.35, 1.16 % against first order's 1.47, 3.23,
    2.83 % (targets 0.5 % and 1 %: missed; docs/scheme.md says where the rest comes from)."""
    result = cached_run(
        "bilayer",
        *SETS,
        f"materials.beta.rho0={ratio!r}",
        "materials.beta.Ca=1.0",
        "n_per_length=400",
    )
    assert result.completed, result.failure["message"]
    frame = table(result)
    plateaus = frame[(frame.kind == "plateau") & (frame.n_particles >= 5) & (frame.time > 0)]
    worst = plateaus[plateaus.headline == 1].rho_mean_rel_error.max()
    assert worst <= 1.03 * BILAYERS[ratio][1], worst


# --- strong shocks and contacts at rest -------------------------------------------------------


@pytest.mark.parametrize("u", [3.0, 6.0, 10.0])
def test_strong_impacts_run_to_the_end(u):
    """u = 3, 6 and 10 into the same material (4.2x, 10.9x, 27x compressed; first order fails
    at u = 10, t = 0.116, where the pressure-jump term divides by rho0 c): the pairs of the impact's
    start-up approach at more than 2 shock_mach c and keep their full dissipation (with
    reconstruction there too, u = 6 crossed particles at t = 0.0024)."""
    result = cached_run("homogeneous", *SETS, f"layers.0.u={u}", "n_per_length=200")
    assert result.completed, result.failure["message"]
    ok, detail = conserves(result, momentum=1e-12)
    assert ok, detail


# --- stability: bilayers and thin stacks ----------------------------------------------------


@pytest.mark.parametrize("ca", (1e-4, 1.0, 100.0))
@pytest.mark.parametrize("ratio", (1e-3, 1e-2, 0.1, 10.0, 100.0, 1000.0))
def test_bilayers_run_to_the_end_or_are_under_resolved_as_the_exact_solution_says(ratio, ca):
    """rho0 ratios 1:1000 ... 1000:1 x Ca ratios 1e-4, 1, 100 at n_l 100 and 200 (and 400,
    measured, not run here): every one reaches t = 0.35, except 1:10 at Ca ratio 100, whose
    soft light layer is crushed thinner than 2 h at t = 0.33, 0.24, 0.20 (n_l 100, 200, 400)
    as in the exact solution. Momentum to round-off; the energy never rises."""
    for n in (100, 200):
        result = cached_run(
            "bilayer", *SETS, f"materials.beta.rho0={ratio!r}", f"materials.beta.Ca={ca!r}",
            f"n_per_length={n}",
        )  # fmt: skip
        if result.completed:
            ok, detail = conserves(result, momentum=1e-12)
            assert ok, (n, detail)
            continue
        assert (ratio, ca) == (0.1, 100.0), result.failure["message"]
        assert result.failure["status"] == "under-resolved", result.failure["message"]
        exact = confirms(result.scene, result.under_resolved, n_cells=500)
        assert exact is not None and exact["thickness"] < 2 * exact["h_beside"]


@pytest.mark.parametrize("ratio", [0.1, 0.2, 5.0, 10.0])
def test_stacks_of_thin_layers_run_to_the_end(ratio):
    """12 layers of 15 h, rho0 ratios 1:10 ... 10:1 (the paper's scheme loses particle order
    at 5). Momentum to round-off. The energy rises in the 1:10 stack, by 7.1e-5 of itself at
    t = 0.345: the pressure-jump term sets rho without work (with numerics.alpha_rho = 0 it
    never rises; at cfl 0.05 it still does), which the reconstructed Pi no longer outweighs."""
    data = stack_scene(ratio).model_dump()
    data["numerics"] = {**data["numerics"], **RECONSTRUCTED}
    result = run(scene_from_dict(data), progress=False)
    assert result.completed, result.failure["message"]
    ok, (drift, rise) = conserves(result, momentum=1e-12)
    assert drift <= 1e-12 and rise <= (7.5e-5 if ratio == 0.1 else 0.0), (drift, rise)
