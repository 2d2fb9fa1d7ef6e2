"""The exact solutions: one Riemann problem, the chained wave pattern, the Godunov reference.

The checks are physics, computed independently where possible: the Rankine-Hugoniot
conditions, the Riemann invariants u +- c ln(rho), an independent bracketing solve of the
star pressure with scipy, conservation of mass and momentum by the chained solution, and
the agreement of the chain with the Godunov reference within the reference's own
self-convergence.
"""

import math

import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st
from scipy.optimize import brentq

from sphshock.exact.base import CavitationError
from sphshock.exact.godunov import reference_profiles
from sphshock.exact.riemann import MaterialState, riemann
from sphshock.exact.solution import exact_dataset, exact_solution, plateau_table
from sphshock.exact.waves import wave_pattern
from sphshock.scene import load_scene

# ----------------------------------------------------------------------------------------
# independent formulas (plain Python, written from the jump conditions and invariants)


def wave_curve(p, K: MaterialState):
    """u change across the wave of side K at star pressure p (Toro's f_K)."""
    rho = K.rho0 + K.Ca * p
    if p > K.p:  # shock: |du| = c (rho - rho_K)/sqrt(rho rho_K)
        return K.c * (rho - K.rho) / math.sqrt(rho * K.rho)
    return K.c * math.log(rho / K.rho)  # rarefaction: invariant u +- c ln rho


def wave_slope(p, K: MaterialState):
    """d f_K / dp: how strongly u* reacts to an error in p*."""
    rho = K.rho0 + K.Ca * p
    if p > K.p:
        return K.c * K.Ca * (rho + K.rho) / (2 * math.sqrt(K.rho) * rho**1.5)
    return K.c * K.Ca / rho


def assert_cavitates(L: MaterialState, R: MaterialState):
    """The root of g lies where a side is below 1e-6 rho0: g >= 0 already at that point
    (computed here with this file's own wave curves)."""
    p_floor = max(K.rho0 * (1e-6 - 1) / K.Ca for K in (L, R))
    g = wave_curve(p_floor, L) + wave_curve(p_floor, R) + R.u - L.u
    assert g >= -1e-12 * (abs(L.u) + abs(R.u) + L.c + R.c), (L, R, g)


def brentq_star(L: MaterialState, R: MaterialState):
    lo = max(-L.rho0 / L.Ca, -R.rho0 / R.Ca) * (1 - 1e-12)
    g = lambda p: wave_curve(p, L) + wave_curve(p, R) + R.u - L.u  # noqa: E731
    hi = max(L.p, R.p, 0.0) + 1.0
    while g(hi) < 0:
        hi *= 4
    return brentq(g, lo, hi, xtol=1e-300, rtol=1e-15, maxiter=500)


def rh_residuals(up: MaterialState, rho_b, u_b, p_b, S):
    """Residuals of [rho (u - S)] = 0 and [rho u (u - S) + p] = 0, each relative to the
    sum of the magnitudes of its terms (the scale of its round-off; p = (rho - rho0)/Ca
    carries a round-off of eps rho/Ca, hence the last term)."""
    m_a, m_b = up.rho * (up.u - S), rho_b * (u_b - S)
    mass = abs(m_a - m_b) / (up.rho * (abs(up.u) + abs(S)) + rho_b * (abs(u_b) + abs(S)))
    mom_a, mom_b = m_a * up.u + up.p, m_b * u_b + p_b
    scale = (
        up.rho * (abs(up.u) + abs(S)) * abs(up.u)
        + rho_b * (abs(u_b) + abs(S)) * abs(u_b)
        + abs(up.p)
        + abs(p_b)
        + 1e-3 * rho_b / up.Ca
    )
    return mass, abs(mom_a - mom_b) / scale


# hard range of the study: density ratios to 1:1000, Ca 1e-4 .. 1e2
rho0s = st.floats(1e-3, 1e3)
cas = st.floats(1e-4, 1e2)
compress = st.floats(0.5, 3.0)  # initial rho/rho0: tension (< 1) and pre-compression


def state(rho0, Ca, ratio, u_in_c):
    K = MaterialState(rho0, Ca, rho0 * ratio)
    return MaterialState(rho0, Ca, rho0 * ratio, u_in_c * K.c)


# ----------------------------------------------------------------------------------------


def test_paper_impact_numbers():
    """Zisis & van der Linden: rho* = 1.640, p* = 0.640 (and u* = 0.5, S = 1.281)."""
    sol = riemann(MaterialState(1.0, 1.0, 1.0, 1.0), MaterialState(1.0, 1.0, 1.0, 0.0))
    assert round(sol.rho_star_right, 3) == 1.640
    assert round(sol.rho_star_left, 3) == 1.640
    assert round(sol.p_star, 3) == 0.640
    assert sol.u_star == pytest.approx(0.5, abs=1e-15)
    assert sol.right_wave.kind == "shock" and sol.left_wave.kind == "shock"
    assert round(sol.right_wave.speed, 3) == 1.281
    # closed form for equal materials: sqrt(rho*) solves s^2 - s/2 - 1 = 0
    s = (0.5 + math.sqrt(0.25 + 4)) / 2
    assert sol.rho_star_right == pytest.approx(s * s, rel=1e-15)


@settings(max_examples=300, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(rho0s, cas, compress, rho0s, cas, compress, st.floats(-3, 3), st.floats(-3, 3))
def test_star_state_matches_independent_solve_and_jump_conditions(
    r0L, caL, qL, r0R, caR, qR, uL, uR
):
    L, R = state(r0L, caL, qL, uL), state(r0R, caR, qR, uR)
    try:
        sol = riemann(L, R)
    except CavitationError:
        assert_cavitates(L, R)
        return
    p_ref = brentq_star(L, R)
    # attainable accuracy: round-off of the pressures, momenta and of p = (rho - rho0)/Ca
    p_scale = (
        abs(L.p)
        + abs(R.p)
        + abs(p_ref)
        + L.rho * L.c * abs(L.u)
        + R.rho * R.c * abs(R.u)
        + 1e-3 * (L.rho / L.Ca + R.rho / R.Ca)
    )
    assert abs(sol.p_star - p_ref) <= 1e-12 * p_scale
    # pressure and velocity continuous at the contact (u from either side's wave curve);
    # near vacuum u* is ill-conditioned: a round-off in p* moves it by f'(p*) eps p_scale
    u_scale = (
        abs(L.u)
        + abs(R.u)
        + L.c
        + R.c
        + 1e-3 * p_scale * (wave_slope(sol.p_star, L) + wave_slope(sol.p_star, R))
    )
    assert abs((L.u - wave_curve(sol.p_star, L)) - sol.u_star) <= 1e-12 * u_scale
    assert abs((R.u + wave_curve(sol.p_star, R)) - sol.u_star) <= 1e-12 * u_scale
    # each shock satisfies the Rankine-Hugoniot conditions at round-off
    for K, wave, rho_star in (
        (L, sol.left_wave, sol.rho_star_left),
        (R, sol.right_wave, sol.rho_star_right),
    ):
        assert rho_star == pytest.approx(K.rho0 + K.Ca * sol.p_star, rel=1e-14)
        if wave.kind == "shock":
            # u behind this shock from its own side (continuity is checked above)
            sign = -1 if wave.family == "left" else 1
            u_behind = K.u + sign * wave_curve(sol.p_star, K)
            mass, mom = rh_residuals(K, rho_star, u_behind, sol.p_star, wave.speed)
            assert mass < 1e-12 and mom < 1e-12
            assert rho_star > K.rho  # compressive: entropy condition
            # the shock is faster than the sound speed ahead, slower than behind (Lax)
            sign = -1 if wave.family == "left" else 1
            assert sign * (wave.speed - K.u) >= K.c * (1 - 1e-12)
            assert sign * (wave.speed - sol.u_star) <= K.c * (1 + 1e-12)
        elif wave.kind == "rarefaction":
            # invariant across the fan: u + c ln rho (left) or u - c ln rho (right)
            sign = 1 if wave.family == "left" else -1
            lhs = K.u + sign * K.c * math.log(K.rho)
            rhs = sol.u_star + sign * K.c * math.log(rho_star)
            assert lhs == pytest.approx(rhs, abs=1e-11 * (u_scale + K.c * abs(math.log(K.rho))))


@settings(max_examples=100, deadline=None)
@given(rho0s, cas, compress, rho0s, cas, compress, st.floats(-3, 3), st.floats(-3, 3))
def test_mirror_symmetry(r0L, caL, qL, r0R, caR, qR, uL, uR):
    """Reflecting x -> -x swaps the sides and negates velocities and speeds."""
    L, R = state(r0L, caL, qL, uL), state(r0R, caR, qR, uR)
    mL, mR = MaterialState(R.rho0, R.Ca, R.rho, -R.u), MaterialState(L.rho0, L.Ca, L.rho, -L.u)
    try:
        a = riemann(L, R)
    except CavitationError:
        with pytest.raises(CavitationError):
            riemann(mL, mR)
        return
    b = riemann(mL, mR)
    p_scale = (
        abs(a.p_star)
        + abs(L.p)
        + abs(R.p)
        + L.rho * L.c * abs(L.u)
        + R.rho * R.c * abs(R.u)
        + 1e-3 * (L.rho / L.Ca + R.rho / R.Ca)
    )
    assert b.p_star == pytest.approx(a.p_star, abs=1e-12 * p_scale)
    assert b.u_star == pytest.approx(-a.u_star, abs=1e-12 * (abs(L.u) + abs(R.u) + L.c + R.c))
    assert b.rho_star_left == pytest.approx(a.rho_star_right, rel=1e-12)
    assert (b.left_wave.kind, b.right_wave.kind) == (a.right_wave.kind, a.left_wave.kind)
    if a.left_wave.kind != "none":
        assert b.right_wave.head == pytest.approx(-a.left_wave.head, rel=1e-11, abs=1e-11)
        assert b.right_wave.tail == pytest.approx(-a.left_wave.tail, rel=1e-11, abs=1e-11)


@pytest.mark.parametrize(
    "rho0, Ca, ratio, u",
    [(1.0, 1.0, 1.0, 0.0), (0.5, 0.25, 1.3, 0.7), (1e3, 1e-4, 0.9, -2.0), (1e-3, 1e2, 2.0, 5.0)],
)
def test_identical_states_give_no_waves(rho0, Ca, ratio, u):
    K = MaterialState(rho0, Ca, rho0 * ratio, u)
    sol = riemann(K, K)
    assert sol.left_wave.kind == "none" and sol.right_wave.kind == "none"
    assert sol.p_star == pytest.approx(K.p, abs=1e-15 * (abs(K.p) + rho0 / Ca))
    assert sol.u_star == pytest.approx(u, abs=1e-15 * (1 + abs(u)))
    xi = np.linspace(-3 * K.c - abs(u), 3 * K.c + abs(u), 101)
    s = sol.sample(xi)
    assert np.allclose(s["rho"], K.rho, rtol=1e-14) and np.allclose(s["u"], u, atol=1e-14)
    # a wave of no strength still travels at the sound speed, u - c and u + c
    for wave, speed in ((sol.left_wave, u - K.c), (sol.right_wave, u + K.c)):
        assert (wave.head, wave.tail, wave.speed) == pytest.approx((speed,) * 3, rel=1e-14)


def test_sample_gives_every_region_of_a_two_material_solution():
    """A compressed block at rest (material a) against a lighter, softer one (b): a
    rarefaction into a, a shock into b. Sampled across the whole xi line, each region has
    its state: a, the fan u = xi + c_a with rho = rho_a exp((u_a - u)/c_a), a's star density,
    b's star density, b; p from each side's own EoS."""
    a = MaterialState.at_pressure(1.0, 1.0, 0.5, 0.0)
    b = MaterialState(0.5, 0.25, 0.5, 0.0)
    sol = riemann(a, b)
    fan, shock = sol.left_wave, sol.right_wave
    assert fan.kind == "rarefaction" and shock.kind == "shock"
    assert sol.rho_star_left != pytest.approx(sol.rho_star_right, rel=1e-3)
    regions = {
        "a": np.linspace(fan.slowest - 1.0, fan.slowest, 7)[:-1],
        "fan": np.linspace(fan.slowest, fan.fastest, 9)[1:-1],
        "a star": np.linspace(fan.fastest, sol.u_star, 7)[1:-1],
        "b star": np.linspace(sol.u_star, shock.speed, 7)[1:-1],
        "b": np.linspace(shock.speed, shock.speed + 1.0, 7)[1:],
    }
    expected = {
        "a": lambda xi: (a.rho, a.u, -1),
        "fan": lambda xi: (a.rho * np.exp((a.u - (xi + a.c)) / a.c), xi + a.c, -1),
        "a star": lambda xi: (sol.rho_star_left, sol.u_star, -1),
        "b star": lambda xi: (sol.rho_star_right, sol.u_star, 1),
        "b": lambda xi: (b.rho, b.u, 1),
    }
    for name, xi in regions.items():
        s = sol.sample(xi)
        rho, u, side = expected[name](xi)
        K = a if side < 0 else b
        assert np.allclose(s["rho"], rho, rtol=1e-13, atol=0), name
        assert np.allclose(s["u"], u, rtol=1e-13, atol=1e-15), name
        assert np.all(s["side"] == side), name
        assert np.allclose(s["p"], (s["rho"] - K.rho0) / K.Ca, rtol=1e-13, atol=1e-15), name


def test_rarefaction_against_closed_form():
    """Two blocks pulled apart at +-U: u* = 0, rho* = rho0 exp(-U/c), u = xi + c in the fan."""
    rho0, Ca, U = 2.0, 0.25, 0.8  # c = 2
    c = 2.0
    sol = riemann(MaterialState(rho0, Ca, rho0, -U), MaterialState(rho0, Ca, rho0, U))
    assert sol.left_wave.kind == sol.right_wave.kind == "rarefaction"
    assert sol.u_star == pytest.approx(0.0, abs=1e-15)
    assert sol.rho_star_left == pytest.approx(rho0 * math.exp(-U / c), rel=1e-14)
    assert sol.p_star == pytest.approx(rho0 * (math.exp(-U / c) - 1) / Ca, rel=1e-13)
    assert (sol.left_wave.head, sol.left_wave.tail) == pytest.approx((-U - c, -c), rel=1e-14)
    xi = np.linspace(-U - c, -c, 50)[1:-1]
    s = sol.sample(xi)
    assert np.allclose(s["u"], xi + c, atol=1e-14)
    assert np.allclose(s["rho"], rho0 * np.exp((-U - (xi + c)) / c), rtol=1e-13)
    # release of a compressed block into vacuum: u_free = u + c ln(rho/rho0), p* = 0
    K = MaterialState(1.0, 1.0, 1.64, 0.5)
    free = riemann(K, None)
    assert free.p_star == 0.0 and free.left_wave.kind == "rarefaction"
    assert free.u_star == pytest.approx(0.5 + math.log(1.64), rel=1e-15)
    assert np.isnan(free.sample(np.array([free.u_star + 1.0]))["rho"][0])  # vacuum


def test_tensile_free_surface_recompresses_with_a_shock():
    K = MaterialState.at_pressure(1.0, 1.0, -0.3, 0.0)  # under tension
    sol = riemann(None, K)
    assert sol.right_wave.kind == "shock" and sol.p_star == 0.0
    mass, mom = rh_residuals(K, sol.rho_star_right, sol.u_star, 0.0, sol.right_wave.speed)
    assert mass < 1e-14 and mom < 1e-14


def test_cavitation_raises_a_clear_error():
    """Blocks receding at 20 c would need rho* = exp(-20) rho0 < 1e-6 rho0: no answer."""
    with pytest.raises(CavitationError, match="cavitation"):
        riemann(MaterialState(1.0, 1.0, 1.0, -20.0), MaterialState(1.0, 1.0, 1.0, 20.0))
    # a receding projectile at a moderate speed is tension, not cavitation
    sol = riemann(MaterialState(1.0, 1.0, 1.0, -1.0), MaterialState(1.0, 1.0, 1.0, 0.0))
    assert sol.p_star == pytest.approx(math.exp(-0.5) - 1.0, rel=1e-14)
    with pytest.raises(ValueError, match="positive"):
        riemann(MaterialState(1.0, 1.0, -1.0, 0.0), MaterialState(1.0, 1.0, 1.0, 0.0))


# ----------------------------------------------------------------------------------------
# the chained wave pattern


def totals(pattern, t):
    """Mass and momentum of the chained solution at t, integrated exactly over plateaus and
    numerically (fine midpoint rule) over fans."""
    mass = mom = 0.0
    for pl in pattern.plateaus(t, include_fans=True):
        if pl.kind == "plateau":
            mass += pl.rho * (pl.x_right - pl.x_left)
            mom += pl.rho * pl.u * (pl.x_right - pl.x_left)
        else:
            n, w = 20000, pl.x_right - pl.x_left
            xs = pl.x_left + w * (np.arange(n) + 0.5) / n
            s = pattern.sample(xs, t, np.full(n, pl.layer))
            mass += np.sum(s["rho"]) * w / n
            mom += np.sum(s["rho"] * s["u"]) * w / n
    return mass, mom


def initial_totals(scene):
    mass = sum(scene.materials[k.material].rho0 * (k.x[1] - k.x[0]) for k in scene.layers)
    mom = sum(scene.materials[k.material].rho0 * k.u * (k.x[1] - k.x[0]) for k in scene.layers)
    return mass, mom


@pytest.mark.parametrize(
    "name, overrides",
    [
        ("zisis2013", {}),
        ("bilayer", {}),
        ("homogeneous", {}),
        ("gap", {}),
        ("bilayer", {"materials.beta.rho0": 1000.0}),  # 1:1000
        ("bilayer", {"materials.beta.rho0": 0.001, "materials.beta.Ca": 100.0}),
        ("zisis2013", {"layers.0.u": -1.0}),  # receding: tension
    ],
)
def test_chain_conserves_mass_and_momentum(name, overrides):
    scene = load_scene(name, overrides)
    pattern = wave_pattern(scene)
    m0, j0 = initial_totals(scene)
    t_last = min(pattern.valid_until, 1.0)
    for t in np.linspace(0.0, t_last, 9):
        m, j = totals(pattern, t)
        assert m == pytest.approx(m0, rel=1e-9)
        assert j == pytest.approx(j0, abs=1e-9 * (m0 + abs(j0)))
        # pressure and velocity continuous at every contact
        for fr in pattern.fronts(t):
            if fr["kind"] == "contact" and fr["left"].kind == fr["right"].kind == "plateau":
                assert fr["left"].p == pytest.approx(fr["right"].p, abs=1e-12)
                assert fr["left"].u == pytest.approx(fr["right"].u, abs=1e-12)


@settings(max_examples=25, deadline=None)
@given(
    st.lists(
        st.tuples(
            st.floats(0.01, 100.0), st.floats(1e-2, 1e1), st.floats(0.1, 0.4), st.floats(-1.0, 1.0)
        ),
        min_size=2,
        max_size=5,
    )
)
def test_chain_of_random_layers_conserves(layers):
    """Random stacks (density 1:1e4, Ca 1e-2..10, moving layers): the chain conserves mass
    and momentum at all times it claims."""
    data = {
        "name": "random",
        "materials": {},
        "layers": [],
        "n_per_length": 100,
        "t_end": 1.0,
        "numerics": {"dt": None, "cfl": 0.1},
    }
    x = 0.0
    for k, (rho0, Ca, width, u) in enumerate(layers):
        width = round(width, 2)
        data["materials"][f"m{k}"] = {"rho0": rho0, "Ca": Ca}
        data["layers"].append(
            {"material": f"m{k}", "x": [round(x, 2), round(x + width, 2)], "u": u}
        )
        x += width
    from sphshock.scene import scene_from_dict

    scene = scene_from_dict(data)
    try:
        pattern = wave_pattern(scene)
    except CavitationError as err:
        # only a real cavitation may end the example: the Riemann problem it names has no
        # star state above 1e-6 rho0 on both sides
        assert err.left is not None and err.right is not None, str(err)
        assert_cavitates(err.left, err.right)
        return
    m0, j0 = initial_totals(scene)
    u_max = max(abs(u) for *_, u in layers)
    for t in np.linspace(0.0, min(pattern.valid_until, 2.0), 5):
        m, j = totals(pattern, t)
        assert m == pytest.approx(m0, rel=1e-8)
        assert j == pytest.approx(j0, abs=1e-8 * (m0 + abs(j0)) * (1 + u_max))


def test_zisis2013_chain_times_and_states():
    pattern = wave_pattern("zisis2013")
    S = riemann(MaterialState(1, 1, 1, 1), MaterialState(1, 1, 1, 0)).right_wave.speed
    # the shock reaches alpha|beta at 0.2/S; the reflected fan's head (u* - c = -0.5) meets
    # the gamma|alpha contact (0.5 + 0.5 t) at t = 0.2 + 0.5 (0.2/S)
    assert pattern.valid_until == pytest.approx(0.2 + 0.5 * 0.2 / S, rel=1e-13)
    assert "rarefaction" in pattern.reason
    plats = pattern.plateaus(0.1)
    first = [pl for pl in plats if pl.disturbed]
    assert [pl.material for pl in first] == ["gamma", "alpha"]
    for pl in first:
        assert (round(pl.rho, 3), round(pl.p, 3), pl.u) == (1.640, 0.640, pytest.approx(0.5))
    shock = [s for s in pattern.shocks(0.1) if s["family"] == "right"][0]
    assert shock["x"] == pytest.approx(0.5 + S * 0.1, rel=1e-14)
    # at t = 0.2: the beta plateau behind the transmitted shock has the same p and u as the
    # alpha plateau across the moving contact, with beta's own density
    beta = [pl for pl in pattern.plateaus(0.2) if pl.material == "beta" and pl.disturbed][0]
    left = [
        pl
        for pl in pattern.plateaus(0.2)
        if pl.right_wave == "contact" and pl.x_right == pytest.approx(beta.x_left)
    ][0]
    assert (beta.p, beta.u) == pytest.approx((left.p, left.u), abs=1e-14)
    assert beta.rho == pytest.approx(0.5 + 0.25 * beta.p, rel=1e-14)
    with pytest.raises(ValueError, match="exact only until"):
        pattern.plateaus(0.3)


def test_valid_until_of_the_builtin_scenes():
    S = riemann(MaterialState(1, 1, 1, 1), MaterialState(1, 1, 1, 0)).right_wave.speed
    t_fan = 0.2 + 0.5 * 0.2 / S  # alpha|beta or alpha|vacuum reflection reaches x(t)
    assert wave_pattern("bilayer").valid_until == pytest.approx(t_fan, rel=1e-12)
    assert wave_pattern("gap").valid_until == pytest.approx(t_fan, rel=1e-12)
    hom = wave_pattern("homogeneous")
    # left shock (speed 1 - S) meets gamma's free end (x = t) at 0.5/S; the reflected fan's
    # head (u* + c = 1.5) then meets the contact 0.5 + 0.5 t
    t1 = 0.5 / S
    assert hom.valid_until == pytest.approx((0.5 - t1 + 1.5 * t1) / 1.0, rel=1e-12)


def test_chain_agrees_with_godunov_reference_zisis2013_t02():
    """Plateau states of the chain against the reference at 8 000 and 4 000 cells.

    The reference is first order: its error at N cells is about its difference from N/2
    cells. On every plateau interior (20% margins) the largest deviation of the fine
    reference from the chain (relative to rho, u_impact and p*) must lie within twice the
    change from the coarse to the fine run (plus 1e-9 for the plateaus both runs hold at
    round-off), and below the fine run's own L1 self-convergence in p (4e-4). Measured at
    8 000 cells: 4e-7 on the impact plateaus, 5e-6 in shocked beta, 1.7e-4 in p on the thin
    alpha plateau behind the reflected fan (4.6e-4 at 4 000 cells), round-off elsewhere.
    """
    scene = load_scene("zisis2013")
    t = 0.2
    pattern = wave_pattern(scene)
    (fine,) = reference_profiles(scene, [t], n_cells=8000)
    (coarse,) = reference_profiles(scene, [t], n_cells=4000, convergence=False)
    p_scale = pattern.impact_pressure
    assert fine.self_convergence["l1_rho"] < 3e-4
    worst = 0.0
    for pl in pattern.plateaus(t):
        w = pl.x_right - pl.x_left
        inner = {
            id(ref): (ref.layer == pl.layer)
            & (ref.x > pl.x_left + 0.2 * w)
            & (ref.x < pl.x_right - 0.2 * w)
            for ref in (fine, coarse)
        }
        assert inner[id(fine)].sum() >= 20
        for var, scale in (("rho", pl.rho), ("u", 1.0), ("p", p_scale)):
            exact = getattr(pl, var)
            e_fine, e_coarse = (
                np.max(np.abs(getattr(ref, var)[inner[id(ref)]] - exact)) / scale
                for ref in (fine, coarse)
            )
            assert e_fine <= 2 * abs(e_coarse - e_fine) + 1e-9, (pl, var, e_fine, e_coarse)
            worst = max(worst, e_fine)
    assert worst < fine.self_convergence["l1_p"]


def test_exact_solution_switches_to_the_reference():
    scene = load_scene("zisis2013")
    early = exact_solution(scene, 0.1)
    assert early.kind == "chained" and early.uncertainty["l1_rho"] == 0.0
    late = exact_solution(scene, 0.35, n_cells=4000)
    assert late.kind == "reference"
    assert 0 < late.uncertainty["l1_rho"] < 1e-3
    assert "self-convergence" in late.note
    # the reference keeps the first shocked plateau and the gamma shock
    first = [pl for pl in late.plateaus if pl.material == "gamma" and pl.disturbed][0]
    assert first.rho == pytest.approx(1.640388, rel=1e-5)
    assert any(s["material"] == "gamma" for s in late.shocks)
    # the layer-aware sampler does not mix materials across the contact
    c = early.contacts[0]
    s = early.sample(np.array([c["x"] + 1e-3]), np.array([0]))  # a gamma point pushed right
    assert s["material"][0] == scene.material_names.index("gamma")


def test_dataset_and_table():
    ds = exact_dataset("zisis2013", [0.1, 0.35], n_points=501, n_cells=4000)
    assert dict(ds.sizes) == {"time": 2, "particle": 501}
    for name in ("x", "rho", "u", "p", "material"):
        assert ds[name].attrs["units"] == "1" and ds[name].attrs["long_name"]
    assert list(ds["solution"].values) == ["chained", "reference"]
    assert ds.attrs["valid_until"] == pytest.approx(wave_pattern("zisis2013").valid_until)
    assert np.all(np.isfinite(ds["rho"].values))
    text = plateau_table("zisis2013", 0.2)
    assert "1.640388" in text and "contact" in text and "shock" in text
    assert "rarefaction head" in text


def test_gap_closure_chain_and_reference():
    """A flyer plate crossing a gap: the two free surfaces meet at t = 0.1 and become a
    contact. The chain and the reference (whose gap faces close when they meet) agree on
    the shocked plateaus, and the reference conserves momentum (p = 0 at every free face)."""
    from sphshock.scene import scene_from_dict

    scene = scene_from_dict(
        {
            "name": "flyer",
            "n_per_length": 100,
            "t_end": 0.3,
            "materials": {"a": {"rho0": 1.0, "Ca": 1.0}, "b": {"rho0": 2.0, "Ca": 0.5}},
            "layers": [
                {"material": "a", "x": [0.0, 0.3], "u": 1.0},
                {"material": "b", "x": [0.4, 0.8]},
            ],
        }
    )
    pattern = wave_pattern(scene)
    assert pattern.events[0]["t"] == pytest.approx(0.1, rel=1e-14)
    assert "free surface and free surface" in pattern.events[0]["what"]
    t = 0.2
    (ref,) = reference_profiles(scene, [t], n_cells=4000)
    assert np.sum(ref.rho * (ref.x_right - ref.x_left) * ref.u) == pytest.approx(0.3, rel=1e-12)
    assert np.sum(ref.rho * (ref.x_right - ref.x_left)) == pytest.approx(0.3 + 0.8, rel=1e-12)
    shocked = [pl for pl in pattern.plateaus(t) if pl.disturbed]
    assert len(shocked) == 2 and {pl.material for pl in shocked} == {"a", "b"}
    for pl in shocked:
        w = pl.x_right - pl.x_left
        m = (ref.layer == pl.layer) & (ref.x > pl.x_left + 0.2 * w) & (ref.x < pl.x_right - 0.2 * w)
        # measured at 4 000 cells: rho 3e-6, p 1.4e-5 (the first-order reference's own error)
        assert np.max(np.abs(ref.rho[m] - pl.rho)) / pl.rho < 3e-5
        assert np.max(np.abs(ref.p[m] - pl.p)) / pattern.impact_pressure < 1e-4


def test_cavitating_impact_is_an_error():
    """A projectile receding at 30 c would tear the contact apart: no silent answer."""
    scene = load_scene("bilayer", {"layers.0.u": -30.0, "numerics.dt": None, "numerics.cfl": 0.1})
    with pytest.raises(CavitationError, match="cavitation"):
        wave_pattern(scene)
    with pytest.raises(CavitationError):
        reference_profiles(scene, [0.01], n_cells=200, convergence=False)
