"""The `riemann` scheme's targets (issue 16), at the scheme's own settings: kappa = 4, eta = 1.2,
alpha_rho = 1 (the strength of its pressure-jump term), alpha_u = 1 and beta = 4 (its
dissipation and the strong-shock growth of it), the volume Omega and the adaptive step at
cfl = 0.1, against the exact solution.

Each bound sits just outside the value measured (in the comment beside it). Where a target of
the issue is not reached, the test states what the scheme reaches, and docs/scheme.md why.
"""

import numpy as np
import pytest
from helpers.runs import cached_run, conserves, row, table

from sphshock.analysis.resolution import confirms
from sphshock.exact.solution import exact_solution
from sphshock.scene import scene_from_dict
from sphshock.sph import output, solver
from sphshock.sph.solver import run

RIEMANN = ("numerics.scheme=riemann", "numerics.dt=null")  # alpha_rho: the scheme's own, 1


# --- the paper's sandwich ---------------------------------------------------------------------


@pytest.fixture(scope="module")
def sandwich():
    return {n: cached_run("zisis2013", *RIEMANN, f"n_per_length={n}") for n in (200, 400, 800)}


def test_sandwich_first_plateau_unbiased_and_converging(sandwich):
    """First plateau (gamma, shock | contact) at t = 0.1: the paper's scheme reads -0.76 %
    (alpha_rho = 0.4, the test below); riemann -0.214 / -0.077 / -0.031 % at n = 200/400/800."""
    bias = {
        n: row(table(r, [0.1]), 0.1, "plateau 1 (gamma, shock | contact)").rho_mean_bias
        for n, r in sandwich.items()
    }
    assert abs(bias[400]) <= 8e-4  # the target 1e-3; measured 7.7e-4
    assert abs(bias[800]) < abs(bias[400]) < abs(bias[200])  # converging
    assert abs(bias[800]) <= 3.3e-4  # measured 3.1e-4


def test_sandwich_alpha_beta_plateaus_and_interface_oscillation(sandwich, paper_runs):
    """t = 0.2, both sides of the alpha|beta contact: alpha* -0.102 %, beta* -0.243 % (the
    paper's alpha_rho = 0.4: -0.60, -0.66 %); the oscillation (max |p - p*|/p* within 5 h of
    the interface) 0.00812 against the paper's 0.02555: 3.1x lower (the target: 2.5x)."""
    frame = table(sandwich[400], [0.2])
    alpha = row(frame, 0.2, "plateau 3 (alpha, rarefaction tail | contact)").rho_mean_bias
    beta = row(frame, 0.2, "plateau 4 (beta, contact | shock)").rho_mean_bias
    assert abs(alpha) <= 0.0011 and abs(beta) <= 0.0025  # target 0.003; measured 1.02e-3, 2.43e-3
    riemann = row(frame, 0.2, "interface alpha|beta").oscillation
    paper = row(table(paper_runs[0.4], [0.2]), 0.2, "interface alpha|beta").oscillation
    assert riemann <= 0.0083  # measured 0.00812
    assert paper / riemann >= 3.1  # target 2.5; measured 3.15


def test_paper_scheme_keeps_its_published_bias(paper_runs):
    """The paper's scheme is unchanged: its first plateau at n = 400, dt = 1e-4, -0.759 %."""
    bias = row(table(paper_runs[0.4], [0.1]), 0.1, "plateau 1 (gamma, shock | contact)")
    assert -0.0077 <= bias.rho_mean_bias <= -0.0075  # measured -0.759 %


def test_sandwich_conserves_momentum_and_dissipates_energy(sandwich):
    for n, result in sandwich.items():
        ok, (drift, rise) = conserves(result)
        assert ok, (n, drift, rise)  # measured: drift <= 4.4e-16, energy falls at every sample


# --- the adaptive step ------------------------------------------------------------------------


def test_adaptive_step_hits_output_times_and_follows_the_state(sandwich):
    """Every output time is reached exactly; the steps vary with the state (eq. 20 on it) and
    are in the file; a fixed numerics.dt stays fixed."""
    result = sandwich[400]
    assert result.times == [0.0, 0.1, 0.2, 0.35]
    assert np.sum(result.dt_history) == pytest.approx(0.35, rel=1e-12)
    assert result.dt_history.size == result.steps
    assert result.dt_history.max() / result.dt_history.min() > 1.5
    ds = output.run_dataset(result)
    assert ds.dt_step.size == result.steps and "adaptive" in ds.attrs["time_step_rule"]
    fixed = cached_run("zisis2013", "numerics.scheme=riemann")
    assert np.allclose(fixed.dt_history, 1e-4, rtol=1e-12, atol=0) and fixed.steps == 3500


# --- bilayers -----------------------------------------------------------------------------------

RATIOS = (1e-3, 1e-2, 0.1, 10.0, 100.0, 1000.0)
CA_RATIOS = (1e-4, 1.0, 100.0)


def bilayer(ratio, ca, n):
    return cached_run(
        "bilayer",
        *RIEMANN,
        f"materials.beta.rho0={ratio!r}",
        f"materials.beta.Ca={ca!r}",
        f"n_per_length={n}",
    )


@pytest.mark.parametrize("ca", CA_RATIOS)
@pytest.mark.parametrize("ratio", RATIOS)
def test_bilayer_runs_to_the_end_or_is_under_resolved_as_the_exact_solution_says(ratio, ca):
    """Every bilayer at n = 100, 200, 400 either reaches t = 0.35 or stops as under-resolved,
    and then the exact solution has the same thin zone at that time: the compressed zone of a
    soft (Ca ratio 100) light layer, 10-100x denser than its neighbour and thinner than 2 h.
    Measured: all Ca ratio 1e-4 and 1 cases complete; Ca ratio 100 completes at 100:1 and
    1000:1 and is under-resolved at 1:1000 ... 10:1 from t = 0.158-0.174."""
    for n in (100, 200, 400):
        result = bilayer(ratio, ca, n)
        if result.completed:
            assert result.times[-1] == 0.35
            ok, detail = conserves(result, momentum=1e-12)
            assert ok, (n, detail)
            continue
        assert result.failure["status"] == "under-resolved", result.failure["message"]
        flag = result.under_resolved
        exact = confirms(result.scene, flag, n_cells=500)
        assert exact is not None, (n, flag["message"])
        assert exact["thickness"] < 2 * exact["h_beside"]


# The largest mean relative rho error over the headline plateaus (>= 5 particles) and output
# times at n = 400, measured, per (density ratio, Ca ratio) of a completed run.
BILAYER_PLATEAU_ERRORS = {
    (1e-3, 1.0): 0.02834,
    (1e-3, 100.0): 0.01366,
    (1e-2, 1.0): 0.03230,
    (1e-2, 100.0): 0.01223,
    (0.1, 1.0): 0.01465,
    (10.0, 1.0): 0.00460,
    (10.0, 100.0): 0.02614,
    (100.0, 1.0): 0.00297,
    (100.0, 100.0): 0.00854,
    (1000.0, 1.0): 0.00333,
    (1000.0, 100.0): 0.00574,
}


@pytest.mark.parametrize("ratio, ca", sorted(BILAYER_PLATEAU_ERRORS))
def test_bilayer_plateaus_at_400(ratio, ca):
    """The target, 0.5 %, is reached by the heavy layers at equal stiffness only (100:1 0.30 %,
    1000:1 0.33 %, 10:1 0.46 %). The light layers read 1.2-3.2 %, worst in the thin shocked
    light layer at t = 0.2 (17 particles between contact and shock), converging with n (1:10,
    Ca ratio 1: 1.5 %, 0.6 %, 0.4 % at n = 400, 800, 1600: docs/scheme.md); a soft heavy
    layer (10:1, Ca ratio 100) 2.6 %. Each bound sits 3 % above the value measured."""
    result = bilayer(ratio, ca, 400)
    assert result.completed, result.failure["message"]
    frame = table(result)
    plateaus = frame[(frame.kind == "plateau") & (frame.n_particles >= 5) & (frame.time > 0)]
    plateaus = plateaus[plateaus.headline == 1]
    assert len(plateaus) >= 3
    worst = plateaus.rho_mean_rel_error.max()
    assert worst <= 1.03 * BILAYER_PLATEAU_ERRORS[ratio, ca], worst


# --- thin stacks and strong impacts -------------------------------------------------------------


def stack_scene(ratio, layers=12, thickness_h=15, n=200):
    h = 1.2 / n
    edges = 0.5 + np.arange(layers + 1) * round(thickness_h * h * n) / n
    return scene_from_dict(
        {
            "name": f"stack-{ratio:g}",
            "materials": {
                "alpha": {"rho0": 1.0, "Ca": 1.0},
                "beta": {"rho0": ratio, "Ca": 1.0},
            },
            "layers": [{"material": "alpha", "x": [0.0, 0.5], "u": 1.0}]
            + [
                {"material": "alpha" if k % 2 else "beta", "x": [float(a), float(b)]}
                for k, (a, b) in enumerate(zip(edges[:-1], edges[1:]))
            ],
            "n_per_length": n,
            "t_end": 0.35,
            "output_times": [0.1, 0.2],
            "numerics": {"scheme": "riemann"},
        }
    )


@pytest.mark.parametrize("ratio", [0.1, 0.2, 5.0, 10.0])
def test_stacks_of_thin_layers_run_to_the_end(ratio):
    """12 layers of 15 h, density ratios 1:10 ... 10:1 (the paper's scheme loses particle
    order in such a stack at a ratio of 5, docs/stability.md)."""
    result = run(stack_scene(ratio), progress=False)
    assert result.completed, result.failure["message"]
    ok, detail = conserves(result, momentum=1e-12)
    assert ok, detail


@pytest.mark.parametrize("u, compression", [(3.0, 4.0), (6.0, 10.0)])
def test_strong_impacts_run_to_the_end(u, compression):
    """A projectile at u = 3 and 6 into the same material: compressions of 4.2x and 10.9x
    (exact rho*/rho0 = 1 + s u/2). The adaptive step follows h as it shrinks; the impedance
    growth with beta keeps the impacting particles apart (without it u = 3 crosses)."""
    result = strong_impact(u)
    assert result.completed, result.failure["message"]
    assert result.states[1]["rho"].max() > compression  # at t = 0.1, before any release
    ok, detail = conserves(result, momentum=1e-12)
    assert ok, detail


def strong_impact(u, n=200):
    return cached_run(
        "homogeneous",
        "numerics.scheme=riemann",
        "numerics.dt=null",
        f"layers.0.u={u}",
        f"n_per_length={n}",
    )


def test_strongest_impact_stops_at_the_impact_contact():
    """The limit as it is: at u = 10 (27x) the run holds the shock through the target, then
    rho < 0 at the gamma|alpha layer boundary (t = 0.116): the pressure-jump term divides a
    pressure jump of the 27x compressed matter by Z = rho0 c, 27x its impedance rho c there.
    Without that term the run goes on to t = 0.180 and fails at the projectile's free end,
    in its release (docs/scheme.md)."""
    result = strong_impact(10.0)
    assert not result.completed and result.failure["status"] == "unstable"
    assert 0.11 < result.failure["time"] < 0.12  # measured 0.1163
    assert result.states[1]["rho"].max() > 26.0  # the shocked target at t = 0.1


@pytest.mark.parametrize("u, ca, compression", [(2.0, 9.0, 13.2), (1.0, 25.0, 12.0)])
def test_soft_target_crushed_beyond_ten_times_is_under_resolved(u, ca, compression):
    """A stiff projectile into a soft target compressed 13x (Ca 9, u = 2) or 12x (Ca 25):
    the shocked zone of the target next to the contact starts thinner than 2 h of the
    projectile's particles, at a contrast of h of 9x; the run stops there (t = 0.03, 0.065),
    under-resolved, and the exact solution has the same thin zone at the flag's time."""
    result = cached_run(
        "hard-soft-target",
        "numerics.scheme=riemann",
        f"layers.0.u={u}",
        f"materials.alpha.Ca={ca}",
        "n_per_length=200",
    )
    assert not result.completed and result.failure["status"] == "under-resolved"
    exact = confirms(result.scene, result.under_resolved, n_cells=500)
    assert exact is not None and exact["what"] == "compressed zone"
    assert exact["thickness"] < 2 * exact["h_beside"]


# --- acoustics ----------------------------------------------------------------------------------

EPS = 1e-3


def pulse_scene(ratio, n=200):
    """A slab at u = 1e-3 hits material a at rest, which sends a pressure pulse of 5e-4 into
    the interface a|b at x = 1 (t = 0.5); b has rho0 = ratio rho0_a and the same Ca, so its
    impedance is `ratio` times a's and its sound speed the same."""
    return scene_from_dict(
        {
            "name": f"acoustic-{ratio:g}",
            "materials": {"a": {"rho0": 1.0, "Ca": 1.0}, "b": {"rho0": ratio, "Ca": 1.0}},
            "layers": [
                {"material": "a", "x": [0.0, 0.5], "u": EPS},
                {"material": "a", "x": [0.5, 1.0]},
                {"material": "b", "x": [1.0, 2.0]},
            ],
            "n_per_length": n,
            "t_end": 0.8,
            "output_times": [0.3, 0.8],
            "numerics": {"scheme": "riemann"},
        }
    )


@pytest.mark.parametrize("ratio", [1e-3, 1e-2, 0.1, 10.0, 100.0, 1e3])
def test_acoustic_pulse_reflects_and_transmits_by_the_impedances(ratio):
    """Pressure reflected and transmitted at t = 0.8, beside the interface (4 h to 0.12 from
    it: the fronts, 0.3 away, spread like sqrt(nu t) under the dissipation), over the incident
    pressure measured at t = 0.3 (exact to 1e-4): R = (Z2 - Z1)/(Z2 + Z1), T = 2 Z2/(Z1 + Z2).
    Measured at n = 200: |R - R_exact| <= 5.8e-4, |T/T_exact - 1| <= 3.9e-4 (target 1 %)."""
    result = run(pulse_scene(ratio), progress=False)
    assert result.completed, result.failure["message"]
    before, after = result.states[1], result.states[2]
    incident = before["p"][(before["x"] > 0.6) & (before["x"] < 0.7)].mean()
    exact = exact_solution(result.scene, 0.3).sample(np.array([0.65]))["p"][0]
    assert incident == pytest.approx(exact, rel=2e-4)  # measured 9.8e-5
    x, p, margin = after["x"], after["p"], 4 * after["h"].max()
    reflected = p[(x > 0.88) & (x < 1 - margin)].mean() / incident - 1
    transmitted = p[(x > 1 + margin) & (x < 1.12)].mean() / incident
    r_exact, t_exact = (ratio - 1) / (ratio + 1), 2 * ratio / (ratio + 1)
    assert abs(reflected - r_exact) <= 7e-4
    assert abs(transmitted / t_exact - 1) <= 5e-4


def test_pre_stressed_contact_at_rest_stays_at_rest(monkeypatch):
    """Both sides at p = 0.05 (rho = rho0 + Ca p), rho0 ratio 1:1000, particles spaced evenly
    (m = rho dx): the contact must not move. Until the releases from the free ends arrive
    (0.5 away, c = 1) |u| within 0.3 of it stays below 1e-6 c. Measured: 0 (exactly, by the
    symmetry of the split pressure term at equal h)."""
    scene = scene_from_dict(
        {
            "name": "pre-stressed",
            "materials": {"heavy": {"rho0": 1.0, "Ca": 1.0}, "light": {"rho0": 1e-3, "Ca": 1.0}},
            "layers": [
                {"material": "heavy", "x": [0.0, 1.0]},
                {"material": "light", "x": [1.0, 2.0]},
            ],
            "n_per_length": 200,
            "t_end": 0.4,
            "numerics": {"scheme": "riemann"},
        }
    )
    make = solver.make_particles

    def pre_stressed(scene):
        particles = make(scene)
        particles.rho = particles.rho0 + particles.Ca * 0.05
        particles.mass = particles.rho / scene.n_per_length
        return particles

    monkeypatch.setattr(solver, "make_particles", pre_stressed)
    result = run(scene, progress=False)
    assert result.completed
    state = result.states[-1]
    near = np.abs(state["x"] - 1.0) < 0.3
    assert np.abs(state["u"][near]).max() < 1e-6
