"""The Numba kernels against mathematics and against a plain all-pairs NumPy evaluation."""

import math
from types import SimpleNamespace

import numpy as np
import pytest
from scipy.integrate import quad

from sphshock.scene import Numerics
from sphshock.sph import allpairs, kernels
from sphshock.sph.effects import EFFECTS, EffectsPlan
from sphshock.sph.solver import evaluate_rates


def test_gaussian_integrates_to_one_and_peaks_at_one_over_h_sqrt_pi():
    h = 0.37
    total, _ = quad(lambda r: kernels.gaussian(r, h), -10 * h, 10 * h)
    assert total == pytest.approx(1.0, abs=1e-12)
    assert kernels.gaussian(0.0, h) == pytest.approx(1 / (h * math.sqrt(math.pi)), rel=1e-15)


def test_vectorised_exp_matches_libm_to_a_few_ulp_over_the_whole_range():
    """kernels.exp_neg replaces math.exp in the pair scan; the kernel needs exp(-q^2)
    for q^2 from 0 (r = 0) to far beyond the support (h_j >> h_i at a density jump)."""
    q2 = np.concatenate(
        [
            np.linspace(0.0, 40.0, 200001),
            np.geomspace(40.0, 690.0, 5001),
            [0.0, 1e-300, 5e-324, np.log(2.0) / 2, 16.0, 700.0],
        ]
    )
    out = np.empty_like(q2)
    kernels.exp_neg(q2, out, np.empty(q2.size, np.int64), q2.size)
    assert np.abs(out / np.exp(-q2) - 1.0).max() <= 4 * np.finfo(float).eps
    beyond = np.array([700.0, 800.0, 1e6, np.inf])
    kernels.exp_neg(beyond, out, np.empty(4, np.int64), 4)
    assert np.all(out[:4] == out[0]) and 0.0 < out[0] < 1e-300  # W = 0 for the rates


def test_truncation_at_kappa_4_drops_less_than_e_minus_16():
    h = 1.0
    tail, _ = quad(lambda r: kernels.gaussian(r, h), 4 * h, 40 * h)
    assert 2 * tail < math.exp(-16)


def random_state(n=60, seed=1, layered=False):
    """A random state; `layered`: three layers of materials instead of a random mix."""
    rng = np.random.default_rng(seed)
    x = np.sort(rng.uniform(0.0, 1.0, n))
    x += np.arange(n) * 1e-3  # keep particles apart
    materials = np.repeat([0, 1, 2], -(-n // 3))[:n] if layered else rng.integers(0, 3, n)
    rho0 = np.array([1.0, 0.5, 2.0])[materials]
    Ca = np.array([1.0, 0.25, 4.0])[materials]
    rho = rho0 * rng.uniform(0.7, 1.6, n)
    u = rng.normal(0.0, 0.5, n)
    mass = rho0 * np.gradient(x)
    return x, u, rho, mass, rho0, Ca


def plan(variable_h=True, viscosity=True, mass_flux=True, form="paper"):
    return EffectsPlan(
        variable_h, viscosity, mass_flux, {e: "test" for e in EFFECTS}, mass_flux_form=form
    )


def reference_rates(x, u, rho, mass, rho0, Ca, numerics, effects, h):
    """The all-pairs NumPy rates of a random state (`allpairs.state_rates`, as for runs)."""
    state = {"x": x, "u": u, "rho": rho, "h": h}
    particles = SimpleNamespace(mass=mass, rho0=rho0, Ca=Ca)
    return allpairs.state_rates(state, particles, numerics, effects)


@pytest.mark.parametrize(
    "switches",
    [(True, True, True), (True, False, False), (False, True, True), (False, False, True)],
)
def test_numba_rates_equal_all_pairs_numpy(switches):
    x, u, rho, mass, rho0, Ca = random_state()
    numerics = Numerics(kappa=4.0, alpha_rho=0.4, alpha_u=1.0, beta=2.0, eta=1.2)
    h_fixed = 1.2 * mass / rho0
    drho, du, omega = evaluate_rates(
        x, u, rho, mass, rho0, Ca, numerics, plan(*switches), h=None if switches[0] else h_fixed
    )
    ref_drho, ref_du, ref_omega, _ = reference_rates(
        x, u, rho, mass, rho0, Ca, numerics, plan(*switches), h_fixed
    )
    scale_rho, scale_u = np.abs(ref_drho).max(), np.abs(ref_du).max()
    assert np.abs(drho - ref_drho).max() <= 1e-12 * scale_rho, np.abs(drho - ref_drho).max()
    assert np.abs(du - ref_du).max() <= 1e-12 * scale_u, np.abs(du - ref_du).max()
    assert np.allclose(omega, ref_omega, rtol=1e-12, atol=0)


@pytest.mark.parametrize("form", ["paper", "volume", "delta"])
@pytest.mark.parametrize("variable_h", [True, False])
def test_each_mass_flux_form_equals_all_pairs_numpy(form, variable_h):
    """Each form of the dissipative density term, on a layered random state (so that the
    volume form has particles far from an interface and near one)."""
    x, u, rho, mass, rho0, Ca = random_state(n=90, seed=3, layered=True)
    numerics = Numerics(kappa=4.0, alpha_rho=0.7, alpha_u=1.0, beta=2.0, eta=1.2)
    h_fixed = 1.2 * mass / rho0
    drho, du, _ = evaluate_rates(
        x,
        u,
        rho,
        mass,
        rho0,
        Ca,
        numerics,
        plan(variable_h, True, True, form),
        h=None if variable_h else h_fixed,
    )
    ref_drho, ref_du, _, _ = reference_rates(
        x, u, rho, mass, rho0, Ca, numerics, plan(variable_h, True, True, form), h_fixed
    )
    without, _, _, _ = reference_rates(
        x, u, rho, mass, rho0, Ca, numerics, plan(variable_h, True, False, form), h_fixed
    )
    assert np.abs(ref_drho - without).max() > 1e-3 * np.abs(ref_drho).max()  # the term acts
    assert np.abs(drho - ref_drho).max() <= 1e-12 * np.abs(ref_drho).max()
    assert np.abs(du - ref_du).max() <= 1e-12 * np.abs(ref_du).max()


def test_rates_conserve_momentum_pair_by_pair():
    x, u, rho, mass, rho0, Ca = random_state(seed=4)
    _, du, _ = evaluate_rates(x, u, rho, mass, rho0, Ca, Numerics(), plan())
    assert abs(np.sum(mass * du)) <= 1e-13 * np.sum(mass * np.abs(du))


def test_uniform_state_at_rest_does_not_move():
    n = 200
    x = np.arange(n) / n
    rho0 = np.ones(n)
    mass = rho0 / n
    drho, du, omega = evaluate_rates(
        x, np.zeros(n), rho0.copy(), mass, rho0, np.ones(n), Numerics(), plan()
    )
    assert np.all(drho == 0) and np.all(du == 0)
    interior = slice(20, -20)
    # Omega - 1 = -(h/rho) sum_j m_j dW/dh is the h-derivative of the lattice sum of W, which
    # differs from 1 only by aliasing, ~2 exp(-pi^2 eta^2) (Poisson summation): with
    # eta = 1.2 that gives Omega - 1 = -4 pi^2 eta^2 exp(-pi^2 eta^2) = -3.9e-5.
    eta = 1.2
    expected = 1 - 4 * np.pi**2 * eta**2 * np.exp(-(np.pi**2) * eta**2)
    assert np.allclose(omega[interior], expected, rtol=1e-6)


def test_pair_buffer_overflow_is_reported_not_written_past():
    x, u, rho, mass, rho0, Ca = random_state(n=30)
    h = 1.2 * mass / rho
    tiny = kernels.state.new_pairs(30, 3)
    npairs = kernels.build_pairs(x, h, 1 / h, 4.0, mass, tiny, np.zeros(30), kernels.ON)
    assert npairs == -1


def test_omega_from_volumes_equals_all_pairs_and_eq_12_in_a_uniform_material():
    """numerics.omega = volume: Omega_i = 1 + sum_j (m_j/rho_j) W_ij (2 q^2 - 1)."""
    x, u, rho, mass, rho0, Ca = random_state(n=90, seed=5, layered=True)
    numerics = Numerics(kappa=4.0, alpha_rho=0.4, omega="volume")
    drho, du, omega = evaluate_rates(x, u, rho, mass, rho0, Ca, numerics, plan())
    ref_drho, ref_du, ref_omega, _ = allpairs.rates(
        x, u, rho, mass, rho0, Ca, kappa=4.0, alpha_rho=0.4, omega_form="volume"
    )
    _, _, mass_omega, _ = allpairs.rates(x, u, rho, mass, rho0, Ca, kappa=4.0, alpha_rho=0.4)
    assert np.abs(omega - mass_omega).max() > 1e-3  # the two forms differ here
    assert np.allclose(omega, ref_omega, rtol=1e-12, atol=0)
    assert np.abs(drho - ref_drho).max() <= 1e-12 * np.abs(ref_drho).max()
    assert np.abs(du - ref_du).max() <= 1e-12 * np.abs(ref_du).max()
    # one material at uniform density: both forms are eq. (12)
    n = 80
    x, rho = np.arange(n) / 100.0, np.full(n, 1.3)
    mass, rho0, Ca = np.full(n, 1.3 / 100.0), np.ones(n), np.ones(n)
    _, _, by_volume = evaluate_rates(
        x, np.zeros(n), rho, mass, rho0, Ca, Numerics(omega="volume"), plan()
    )
    _, _, by_mass = evaluate_rates(x, np.zeros(n), rho, mass, rho0, Ca, Numerics(), plan())
    assert np.allclose(by_volume, by_mass, rtol=1e-14, atol=0)


# --- the scheme's own support, kappa = 4, on states where h varies strongly ----------------


@pytest.fixture(scope="module")
def run_states():
    """Synchronised states of real runs at the scheme's kappa = 4: the paper's sandwich at
    n_l = 100 behind the first shock (t = 0.1: shock, the 2:1 density jump alpha|beta, a
    free end) and after the reflections (t = 0.35), and a 1:100 light layer between heavy
    ones (hard-light-in-heavy at t = 0.05, where h jumps 100-fold across the contacts)."""
    from sphshock.scene import load_scene
    from sphshock.sph.effects import plan_effects
    from sphshock.sph.solver import run

    states = []
    for name, overrides, times in [
        ("zisis2013", {"n_per_length": 100}, (0.1, 0.35)),
        (
            "hard-light-in-heavy",
            {
                "n_per_length": 100,
                "t_end": 0.05,
                "output_times": [0.05],
                "numerics.omega": "volume",
            },
            (0.05,),
        ),
    ]:
        scene = load_scene(name, overrides)
        result = run(scene, plan_effects(scene), progress=False)
        assert result.completed, result.failure
        for t in times:
            states.append((f"{name}@{t:g}", result.states[result.times.index(t)], result.particles))
    return states


SWITCH_COMBINATIONS = [
    (variable_h, viscosity, form, omega)
    for variable_h in (True, False)
    for viscosity in (True, False)
    for form in (None, "paper", "volume", "delta")
    for omega in (("mass", "volume") if variable_h else ("mass",))  # Omega = 1 without h
]


@pytest.mark.parametrize(
    "variable_h, viscosity, form, omega",
    SWITCH_COMBINATIONS,
    ids=[
        f"h{int(v)}-visc{int(s)}-{f or 'nomassflux'}-omega_{o}"
        for v, s, f, o in SWITCH_COMBINATIONS
    ],
)
def test_numba_equals_all_pairs_at_kappa_4_on_run_states(
    run_states, variable_h, viscosity, form, omega
):
    """At kappa = 4 the kernel weight at the cut-off is e^-16 ~ 1e-7 of its peak, so the
    truncation at kappa max(h_i, h_j) (which pairs count, and with which h) shows in the
    rates far above 1e-12: every effect combination, mass-flux form and Omega form on
    states whose h varies several-fold."""
    numerics = Numerics(kappa=4.0, alpha_rho=0.4, alpha_u=1.0, beta=2.0, eta=1.2, omega=omega)
    effects = plan(variable_h, viscosity, form is not None, form or "paper")
    for label, state, particles in run_states:
        h_ratio = state["h"].max() / state["h"].min()
        assert h_ratio > 1.5 or not variable_h, (label, h_ratio)
        drho, du, omega_numba = numba_rates(state, particles, numerics, effects)
        ref_drho, ref_du, ref_omega, _ = allpairs.state_rates(state, particles, numerics, effects)
        scale_rho = np.abs(ref_drho).max() or 1.0
        scale_u = np.abs(ref_du).max() or 1.0
        assert np.abs(drho - ref_drho).max() <= 1e-12 * scale_rho, label
        assert np.abs(du - ref_du).max() <= 1e-12 * scale_u, label
        assert np.allclose(omega_numba, ref_omega, rtol=1e-12, atol=0), label


# --- the riemann scheme against its all-pairs NumPy form (allpairs.riemann_rates) ---------

# alpha_rho and alpha_u away from 1, so that a factor lost or doubled shows
RIEMANN = dict(scheme="riemann", kappa=4.0, alpha_rho=0.7, alpha_u=0.8, eta=1.2)
RIEMANN_SWITCHES = [(v, s, m) for v in (True, False) for s in (True, False) for m in (True, False)]
RIEMANN_IDS = [f"h{int(v)}-visc{int(s)}-chi{int(m)}" for v, s, m in RIEMANN_SWITCHES]


def layers_by_properties(rho0, Ca):
    """A new layer wherever rho0 or Ca changes (the default of `evaluate_rates`)."""
    return np.concatenate([[0], np.cumsum((np.diff(rho0) != 0) | (np.diff(Ca) != 0))])


def layered_state(materials, n=30, seed=7, equal_mass=False):
    """A random state of len(materials) layers of n particles, layer k of material
    materials[k] = (rho0, Ca); two equal entries are two layers of one material. Particles
    spaced equally (m = rho0 dx, h about equal across a density jump) or, with
    `equal_mass`, dx = m/rho0 (h jumps as rho0 does)."""
    rng = np.random.default_rng(seed)
    rho0 = np.repeat([m[0] for m in materials], n)
    Ca = np.repeat([m[1] for m in materials], n)
    dx = 0.01 * (rho0.max() / rho0 if equal_mass else np.ones_like(rho0))
    x = np.cumsum(dx * rng.uniform(0.7, 1.3, dx.size))
    mass = 0.01 * rho0.max() * np.ones_like(x) if equal_mass else rho0 * np.gradient(x)
    rho = rho0 * rng.uniform(0.7, 1.6, x.size)
    u = rng.normal(0.0, 0.5, x.size)
    return x, u, rho, mass, rho0, Ca, np.repeat(np.arange(len(materials)), n)


def riemann_random_states():
    """(label, state, particles) of the random states: the paper tests' mixed and layered
    ones, density jumps 1:100 and 1:1000 across two layer boundaries (h about equal, or
    jumping 100- and 1000-fold), and two adjacent layers of one material."""
    states = []
    for label, (x, u, rho, mass, rho0, Ca) in [
        ("mixed", random_state()),
        ("layered", random_state(n=90, seed=3, layered=True)),
    ]:
        states.append((label, x, u, rho, mass, rho0, Ca, layers_by_properties(rho0, Ca)))
    for ratio in (100, 1000):
        for equal_mass in (False, True):
            light = (1.0 / ratio, 1.0)
            state = layered_state([(1.0, 1.0), light, (1.0, 1.0)], equal_mass=equal_mass)
            states.append((f"jump1:{ratio}{'-h' if equal_mass else ''}", *state))
    states.append(("same-material", *layered_state([(1.0, 1.0), (1.0, 1.0), (0.5, 0.25)])))
    out = []
    for label, x, u, rho, mass, rho0, Ca, layer in states:
        state = {"x": x, "u": u, "rho": rho, "h": 1.2 * mass / rho0}
        out.append((label, state, SimpleNamespace(mass=mass, rho0=rho0, Ca=Ca, layer=layer)))
    return out


def numba_rates(state, particles, numerics, effects):
    return evaluate_rates(
        state["x"],
        state["u"],
        state["rho"],
        particles.mass,
        particles.rho0,
        particles.Ca,
        numerics,
        effects,
        h=state["h"],
        layer=particles.layer,
    )


def riemann_disagreement(state, particles, numerics, effects):
    """Numba against NumPy: the largest |difference| of each rate over its own round-off
    scale sum_j |pair term|, and of Omega relative; and the NumPy rates."""
    drho, du, omega = numba_rates(state, particles, numerics, effects)
    rho_ij, u_ij, ref_omega, _ = allpairs.state_rates(
        state, particles, numerics, effects, terms=True
    )
    ref_drho, ref_du = rho_ij.sum(axis=1), u_ij.sum(axis=1)
    with np.errstate(divide="ignore", invalid="ignore"):  # 0/0 where every term is 0
        e_rho = np.nan_to_num(np.abs(drho - ref_drho) / np.abs(rho_ij).sum(axis=1), nan=0.0)
        e_u = np.nan_to_num(np.abs(du - ref_du) / np.abs(u_ij).sum(axis=1), nan=0.0)
    return e_rho.max(), e_u.max(), np.abs(omega / ref_omega - 1).max(), (ref_drho, ref_du)


@pytest.fixture(scope="module")
def riemann_run_states():
    """States of riemann runs: the sandwich at t = 0.1 and a 1:1000 light layer
    (hard-light-in-heavy, materials.beta.rho0 = 0.001) at t = 0.05."""
    from sphshock.scene import load_scene
    from sphshock.sph.effects import plan_effects
    from sphshock.sph.solver import run

    states = []
    short = {"n_per_length": 100, "numerics.scheme": "riemann", "numerics.dt": None}
    for name, overrides, t in [
        ("zisis2013", {**short, "t_end": 0.1, "output_times": [0.1]}, 0.1),
        (
            "hard-light-in-heavy",
            {**short, "t_end": 0.05, "output_times": [0.05], "materials.beta.rho0": 0.001},
            0.05,
        ),
    ]:
        scene = load_scene(name, overrides)
        result = run(scene, plan_effects(scene), progress=False)
        assert result.completed, result.failure
        label = f"riemann-{name}@{t:g}"
        states.append((label, result.states[result.times.index(t)], result.particles))
    return states


def flipped(effects, index):
    switches = [effects.variable_h, effects.viscosity, effects.mass_flux]
    switches[index] = not switches[index]
    return plan(*switches)


@pytest.mark.parametrize("variable_h, viscosity, mass_flux", RIEMANN_SWITCHES, ids=RIEMANN_IDS)
def test_riemann_numba_equals_all_pairs_numpy_on_random_states(variable_h, viscosity, mass_flux):
    """kappa = 4; chi from the layer index; Omega over volumes (riemann's default)."""
    numerics = Numerics(**RIEMANN)
    assert numerics.omega == "volume"
    effects = plan(variable_h, viscosity, mass_flux)
    for label, state, particles in riemann_random_states():
        e_rho, e_u, e_omega, (ref_drho, ref_du) = riemann_disagreement(
            state, particles, numerics, effects
        )
        # measured at most: mixed 3.3e-14 (Omega = 0.01 at one particle, whose round-off
        # 3e-16 of 1 + sum carries into rho/Omega), the others 2.4e-15 (layered)
        tol = 5e-14 if label == "mixed" else 4e-15
        assert max(e_rho, e_u, e_omega) <= tol, (label, e_rho, e_u, e_omega)
        # each switch that is on acts on every state (viscosity, chi across the boundaries)
        for index in (1, 2):
            other_drho, other_du, _, _ = allpairs.state_rates(
                state, particles, numerics, flipped(effects, index)
            )
            change = max(np.abs(other_drho - ref_drho).max(), np.abs(other_du - ref_du).max())
            assert change > 1e-6 * max(np.abs(ref_drho).max(), np.abs(ref_du).max()), label


@pytest.mark.parametrize("runs", ["run_states", "riemann_run_states"])
@pytest.mark.parametrize("variable_h, viscosity, mass_flux", RIEMANN_SWITCHES, ids=RIEMANN_IDS)
def test_riemann_numba_equals_all_pairs_numpy_on_run_states(
    request, runs, variable_h, viscosity, mass_flux
):
    """The paper tests' run states, and riemann runs' states (apart: a broken kernel that
    makes the riemann runs fail leaves the comparison on the others), with the runs' layer
    indices (in zisis2013 gamma|alpha are two layers of equal rho0 and Ca: chi acts there)."""
    numerics = Numerics(**RIEMANN)
    effects = plan(variable_h, viscosity, mass_flux)
    for label, state, particles in request.getfixturevalue(runs):
        e_rho, e_u, e_omega, _ = riemann_disagreement(state, particles, numerics, effects)
        # measured at most 3.4e-15 (du, hard-light-in-heavy@0.05)
        assert max(e_rho, e_u, e_omega) <= 5e-15, (label, e_rho, e_u, e_omega)


@pytest.mark.parametrize("variable_h", [True, False])
def test_riemann_pressure_jump_term_follows_the_layer_not_the_material(variable_h):
    """Layers 0 | 1 | 2 of materials A | A | B: chi = 1 between layers 0 and 1 although their
    material is one, so the rates differ from those of layers by material, and Numba
    follows the layer index."""
    label, state, particles = riemann_random_states()[-1]
    assert label == "same-material"
    numerics = Numerics(**RIEMANN)
    effects = plan(variable_h, True, True)
    e_rho, e_u, _, (ref_drho, ref_du) = riemann_disagreement(state, particles, numerics, effects)
    # measured: 6.1e-16 and 8.8e-16 (variable h), 4.6e-16 and 4.9e-16 (fixed h)
    assert e_rho <= 1.5e-15 and e_u <= 1.5e-15, (e_rho, e_u)
    by_material = SimpleNamespace(
        **{**vars(particles), "layer": layers_by_properties(particles.rho0, particles.Ca)}
    )
    assert by_material.layer.max() == 1
    merged_drho, _, _, _ = allpairs.state_rates(state, by_material, numerics, effects)
    drho, _, _ = numba_rates(state, particles, numerics, effects)
    boundary = np.flatnonzero(np.diff(particles.layer) != 0)[0]  # the A|A boundary
    near = slice(boundary - 2, boundary + 4)
    scale = np.abs(ref_drho).max()
    assert np.abs(merged_drho - ref_drho)[near].max() > 0.1 * scale  # chi acts at A|A
    assert np.abs(drho - merged_drho)[near].max() > 0.1 * scale


def test_riemann_rates_conserve_momentum():
    """The pair force is antisymmetric: sum_i m_i Du_i/Dt = 0 to round-off, in Numba and
    pair by pair in NumPy, on every random state with all switches on."""
    numerics = Numerics(**RIEMANN)
    for label, state, particles in riemann_random_states():
        _, du, _ = numba_rates(state, particles, numerics, plan())
        m = particles.mass
        drift = abs(np.sum(m * du)) / np.sum(m * np.abs(du))
        _, u_ij, _, _ = allpairs.state_rates(state, particles, numerics, plan(), terms=True)
        force = m[:, None] * u_ij  # m_i (Du_i/Dt)_ij
        pair_drift = np.abs(force + force.T).max() / np.abs(force).max()
        # measured at most 4.9e-17 (Numba) and 4.3e-16 (NumPy pairs, layered: the strong-shock
        # impedances y_i y_j/(y_i + y_j) of a pair are formed from y and y.T)
        assert drift <= 1e-16 and pair_drift <= 5e-16, (label, drift, pair_drift)


def test_riemann_in_one_material_without_chi_or_viscosity_is_eqs_13_and_14():
    """Z_i = Z_j and chi = 0: u~ = (u_i + u_j)/2 and the pressure weights are 1, so the
    rates are eqs. (13)-(14) of the paper's scheme with Omega over volumes (its mass flux
    and viscosity off); chi = 0 either as one layer with mass_flux on, or two layers of the
    material with mass_flux off. In Numba and in NumPy."""
    x, u, rho, mass, rho0, Ca, _ = layered_state([(0.5, 0.25)] * 2, seed=11)
    state = {"x": x, "u": u, "rho": rho, "h": 1.2 * mass / rho0}
    paper_numerics = Numerics(kappa=4.0, eta=1.2, omega="volume")
    one_layer = SimpleNamespace(mass=mass, rho0=rho0, Ca=Ca, layer=np.zeros(x.size, int))
    two_layers = SimpleNamespace(**{**vars(one_layer), "layer": np.repeat([0, 1], x.size // 2)})
    for variable_h in (True, False):
        paper_effects = plan(variable_h, False, False)
        paper = numba_rates(state, one_layer, paper_numerics, paper_effects)
        ref_paper = allpairs.state_rates(state, one_layer, paper_numerics, paper_effects)
        for particles, mass_flux in ((one_layer, True), (two_layers, False)):
            effects = plan(variable_h, False, mass_flux)
            riemann = numba_rates(state, particles, Numerics(**RIEMANN), effects)
            ref = allpairs.state_rates(state, particles, Numerics(**RIEMANN), effects)
            for got, want in ((riemann, paper), (ref, ref_paper)):
                for k in (0, 1):  # drho, du
                    error = np.abs(got[k] - want[k]).max() / np.abs(want[k]).max()
                    # measured at most 2.3e-16 (du, fixed h), the same in Numba and NumPy
                    assert error <= 4e-16, (variable_h, mass_flux, k, error)
                assert np.array_equal(got[2], want[2])  # the same sum of Omega


def test_switches_take_exactly_the_named_switches():
    on = dict.fromkeys(kernels.SWITCHES, True)
    assert tuple(kernels.state.switches(**on)) == (kernels.ON,) * len(kernels.SWITCHES)
    flags = kernels.state.switches(**{**on, "viscosity": False})
    assert flags.viscosity == kernels.OFF
    for wrong in ({k: v for k, v in on.items() if k != "viscosity"}, {**on, "viscosty": True}):
        with pytest.raises(ValueError, match="give exactly"):
            kernels.state.switches(**wrong)


@pytest.mark.parametrize(
    "quantity, index, value, status",
    [
        ("x", 3, np.nan, kernels.STATUS_NONFINITE),
        ("x", 3, np.inf, kernels.STATUS_NONFINITE),
        ("u", 0, -np.inf, kernels.STATUS_NONFINITE),
        ("rho", 5, np.inf, kernels.STATUS_NONFINITE),
        ("h", 7, np.nan, kernels.STATUS_NONFINITE),
        ("rho", 2, 0.0, kernels.STATUS_RHO),
        ("rho", 2, -1e-3, kernels.STATUS_RHO),
        ("h", 9, 0.0, kernels.STATUS_H),
        ("x", 4, 0.3, kernels.STATUS_ORDER),  # x[4] = x[3]: order lost
    ],
)
def test_the_stability_guard_names_the_first_bad_particle(quantity, index, value, status):
    """state_is_valid (the fast check of every step) and check_particle (which particle,
    and why) agree on each criterion; a sound state passes both."""
    n = 10
    state = {"x": np.arange(n) / 10.0, "rho": np.ones(n), "u": np.zeros(n), "h": np.full(n, 0.1)}
    args = lambda s: (s["x"], s["rho"], s["u"], s["h"])  # noqa: E731
    assert kernels.state_is_valid(*args(state))
    assert all(kernels.check_particle(*args(state), i) == kernels.STATUS_OK for i in range(n))
    state[quantity][index] = value
    assert not kernels.state_is_valid(*args(state))
    codes = [kernels.check_particle(*args(state), i) for i in range(n)]
    first = next(i for i, c in enumerate(codes) if c != kernels.STATUS_OK)
    assert (first, codes[first]) == (index, status)
