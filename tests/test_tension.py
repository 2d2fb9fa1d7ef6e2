"""Layers under tension (issue 17): numerics.tension = total_lagrangian (docs/tension.md).

Total-Lagrangian SPH, each layer a body, contacts between the bodies (`bond` or `push`), at
the riemann scheme's settings. Each bound sits just outside the value measured (in the
comment beside it); where a target of the issue is missed the test asserts what is reached
and says so (the n_l = 200 long run at t = 2).
"""

import subprocess
import sys

import numpy as np
import pytest
from helpers.runs import cached_run, conserves, row, table

from sphshock.exact.solution import exact_solutions
from sphshock.scene import SceneError, load_scene
from sphshock.sph import output

RIEMANN = ("numerics.scheme=riemann", "numerics.dt=null")
TL = (*RIEMANN, "numerics.tension=total_lagrangian")
PUSH = (*TL, "numerics.contact=push")
# samples every 0.01 for the odd-even mode (they are output times: the step is cut to them)
# one reference run for every test of hard-long-run (cached per process under these times)
REFERENCE_TIMES = (1.0, 2.0)
SAMPLES = "output_times=[" + ", ".join(f"{0.01 * k:.2f}" for k in range(1, 201)) + "]"


def l1_errors(result, t, n_cells=4000):
    """L1 of rho (relative), u (over u_impact) and p (over the impact plateau pressure)
    against the Godunov reference, sampled at x_i + dx/2 in each particle's own layer and
    weighted by volume (the prototype's measure, docs/prototypes/issue17/tlsph/measure.py)."""
    sol = exact_solutions(result.scene, REFERENCE_TIMES, n_cells=n_cells)
    return _l1(result, sol[REFERENCE_TIMES.index(t)], t)


def _l1(result, sol, t):
    state = result.states[result.times.index(t)]
    layer = result.particles.layer
    exact = sol.sample(state["x"] + 0.5 / result.scene.n_per_length, layer)
    vol = result.particles.mass / state["rho"]
    mean = lambda v: float(np.sum(vol * v) / vol.sum())  # noqa: E731
    return (
        mean(np.abs(state["rho"] - exact["rho"]) / exact["rho"]),
        mean(np.abs(state["u"] - exact["u"])) / sol.u_scale,
        mean(np.abs(state["p"] - exact["p"])) / sol.p_scale,
    )


def odd_even(result):
    """(times, A): RMS over particles with both neighbours in their layer of
    (rho_(i+1) - 2 rho_i + rho_(i-1)) / (4 rho_i), the odd-even mode of issue 17."""
    layer = result.particles.layer
    same = (layer[2:] == layer[1:-1]) & (layer[:-2] == layer[1:-1])
    amplitude = []
    for state in result.states:
        rho = state["rho"]
        a = (rho[2:] - 2 * rho[1:-1] + rho[:-2]) / (4 * rho[1:-1])
        amplitude.append(np.sqrt(np.mean(a[same] ** 2)))
    return np.array(result.times), np.array(amplitude)


def growth_rate(t, A, window):
    sel = (t >= window[0] - 1e-9) & (t <= window[1] + 1e-9)
    return float(np.polyfit(t[sel], np.log(A[sel]), 1)[0])


def contact_spacing(state, result, left_layer):
    """The spacing across the contact after layer `left_layer` over the mean of three spacings
    on either side: 1 when the contact holds."""
    a = np.flatnonzero(result.particles.layer == left_layer)[-1]
    x = state["x"]
    side = np.concatenate([np.diff(x[a - 3 : a + 1]), np.diff(x[a + 1 : a + 5])])
    return (x[a + 1] - x[a]) / side.mean()


def between_the_fans(result, t, rho_star):
    """Mean SPH rho and u over particles where the reference sits at rho* and stays there
    within 4 h on both sides."""
    sol = exact_solutions(result.scene, (t,), n_cells=4000)[0]
    state = result.states[result.times.index(t)]
    exact = sol.sample(state["x"] + 0.5 / result.scene.n_per_length, result.particles.layer)
    at = np.abs(exact["rho"] - rho_star) < 1e-3
    margin = int(np.ceil(4 * result.scene.numerics.eta))
    keep = np.array([at[max(0, i - margin) : i + margin + 1].all() for i in range(at.size)])
    assert keep.sum() > 20
    return state["rho"][keep].mean(), state["u"][keep].mean()


# --- the setting ---------------------------------------------------------------------------


def test_total_lagrangian_needs_the_riemann_scheme_one_line_exit_2(tmp_path):
    with pytest.raises(SceneError) as err:
        load_scene("hard-long-run", ["numerics.tension=total_lagrangian"])
    message = str(err.value)
    assert "numerics.tension" in message and "numerics.scheme=riemann" in message
    assert "\n" not in message
    with pytest.raises(SceneError, match="numerics.contact"):
        load_scene("hard-long-run", [*TL, "numerics.contact=glue"])
    with pytest.raises(SceneError, match="numerics.contact: push applies only"):
        load_scene("hard-long-run", [*RIEMANN, "numerics.contact=push"])
    done = subprocess.run(
        [sys.executable, "-m", "sphshock", "run", "hard-long-run", "--set",
         "numerics.tension=total_lagrangian", "--out", str(tmp_path / "run.nc")],
        capture_output=True, text=True, timeout=120,
    )  # fmt: skip
    assert done.returncode == 2, done.stderr
    assert len(done.stderr.strip().splitlines()) == 1 and "numerics.tension" in done.stderr
    assert not (tmp_path / "run.nc").exists()


def test_default_is_no_treatment_and_the_file_records_the_settings():
    scene = load_scene("hard-receding", list(RIEMANN))
    assert (scene.numerics.tension, scene.numerics.contact) == ("none", "bond")
    result = cached_run("hard-receding", *TL, "t_end=0.05", "output_times=[]")
    ds = output.run_dataset(result)
    assert '"tension": "total_lagrangian"' in ds.attrs["settings"]
    assert '"contact": "bond"' in ds.attrs["settings"]
    assert list(ds.contact_kind.values) == ["bond"] * 3
    assert ds.contact_lambda.shape == (2, 3) and ds.contact_closed.values.all()
    # rho and h as every run has them: h = eta m / rho = eta V0 F
    last = result.states[-1]
    assert np.allclose(last["h"], 1.2 * result.particles.mass / last["rho"], rtol=0, atol=0)


# --- hard-long-run to t = 2 ----------------------------------------------------------------


@pytest.fixture(scope="module")
def long_200():
    return cached_run("hard-long-run", *TL, SAMPLES)


def test_long_run_200_reaches_t_2_conserving(long_200):
    """n_l = 200: no crossing to t = 2; mass exact, momentum to round-off (measured 4.4e-16 of
    sum m), energy never rising (largest change between samples -8.9e-6 of E0)."""
    result = long_200
    assert result.completed and result.times[-1] == 2.0
    d = result.output_diagnostics
    assert abs(d[-1].mass - d[0].mass) <= 1e-13
    ok, (drift, rise) = conserves(result, momentum=1e-14)
    assert ok, (drift, rise)
    energy = np.array([q.energy for q in d])
    assert np.diff(energy).max() / energy[0] <= -8e-6  # measured -8.93e-6


def test_long_run_200_errors_miss_two_percent_at_t_2(long_200):
    """L1 % at n_l = 200 (rho/u/p): t = 1: 1.827/1.735/2.338, t = 2: 1.953/2.741/2.934. The
    target (2 %) is missed for p at t = 1 and for u and p at t = 2: the pair dissipation
    smooths the reference's sharp p dips at t = 2 (first order; n_l = 400 meets it)."""
    e1 = l1_errors(long_200, 1.0)
    e2 = l1_errors(long_200, 2.0)
    assert np.all(np.array(e1) <= [0.0184, 0.0175, 0.0235]), e1
    assert np.all(np.array(e2) <= [0.0196, 0.0276, 0.0295]), e2
    assert e2[1] > 0.02 and e2[2] > 0.02  # the miss, recorded


@pytest.mark.slow
def test_long_run_400_within_two_percent_at_t_1_and_2():
    """n_l = 400: L1 % t = 1: 1.009/0.967/1.309, t = 2: 1.258/1.440/1.866 (the target 2 %)."""
    result = cached_run("hard-long-run", *TL, "n_per_length=400")
    assert result.completed and result.times[-1] == 2.0
    d = result.output_diagnostics
    assert abs(d[-1].mass - d[0].mass) <= 1e-13
    assert conserves(result, momentum=1e-14)[0]
    e1 = l1_errors(result, 1.0)
    e2 = l1_errors(result, 2.0)
    assert np.all(np.array(e1) <= [0.0102, 0.0098, 0.0132]), e1
    assert np.all(np.array(e2) <= [0.0127, 0.0145, 0.0188]), e2


def test_odd_even_mode_does_not_grow_with_the_treatment(long_200):
    """The riemann scheme without the treatment (the control) loses particle order at
    t = 1.052 (n_l = 200), its odd-even mode growing at 1/A dA/dt = 52 over t = 0.86-0.92;
    with it the rate over that window is 1.1 and A stays below 0.0023 to t = 2."""
    base = cached_run("hard-long-run", *RIEMANN, SAMPLES)
    assert not base.completed and "order" in base.failure["criterion"]
    assert 1.04 < base.failure["time"] < 1.06  # measured 1.0523
    t0, A0 = odd_even(base)
    t1, A1 = odd_even(long_200)
    window = (0.86, 0.92)
    assert growth_rate(t0, A0, window) >= 45  # measured 52
    assert growth_rate(t1, A1, window) <= 3  # measured 1.1
    assert A1.max() <= 0.0025  # measured 0.0022


def test_without_dissipation_the_energy_is_conserved_to_the_leapfrog_error():
    """The pressure force is -dE/dx of the package's mechanical energy and a closed contact is
    workless: hard-receding (rarefactions only) with viscosity off. The first steps bond the
    faces moving apart (an impulse: E falls by 7.2e-4 of E0 by the first sample, t = 0.015);
    from there |E/E(t_1) - 1| stays below 1.7e-6 to t = 0.35 (measured 1.64e-6)."""
    result = cached_run("hard-receding", *TL, "effects.viscosity=off")
    assert result.completed
    samples = sorted(result.output_diagnostics + result.history, key=lambda d: d.time)
    energy = np.array([d.energy for d in samples if d.time >= 0.01])
    assert np.abs(energy / energy[0] - 1).max() <= 1.7e-6


# --- receding contacts ----------------------------------------------------------------------


@pytest.mark.parametrize(
    "scene, extra, rho_star, u_star",
    [
        ("hard-receding", (), 0.6065, -0.5),
        ("bilayer", ("n_per_length=200", "layers.0.u=-0.5", "numerics.cfl=0.1"), 0.7788, -0.25),
    ],
)
def test_receding_contact_holds_when_bonded_and_opens_when_pushed(scene, extra, rho_star, u_star):
    """Bonded: the spacing across gamma|alpha stays 1.000 and between the fans rho, u read
    hard-receding 0.6051, -0.4995 (exact 0.6065, -0.5), the bilayer pulled at u = -0.5
    0.7783, -0.2499 (exact 0.7788, -0.25) at t = 0.35. push: the contact opens (spacing ratio
    71 and 36)."""
    bond = cached_run(scene, *TL, *extra)
    push = cached_run(scene, *PUSH, *extra)
    assert bond.completed and push.completed
    assert abs(contact_spacing(bond.states[-1], bond, 0) - 1) <= 0.01
    assert contact_spacing(push.states[-1], push, 0) > 20
    rho, u = between_the_fans(bond, 0.35, rho_star)
    assert abs(rho / rho_star - 1) <= 0.0025 and abs(u - u_star) <= 0.0008, (rho, u)


# --- the paper sandwich with the treatment --------------------------------------------------


def test_sandwich_plateaus_and_interface_oscillation_with_the_treatment():
    """zisis2013, n_l = 400, t = 0.1: first plateau rho +0.075 % (target 0.1 %; riemann
    -0.077 %); t = 0.2: alpha* -0.002 %, beta* -0.115 %, the alpha|beta oscillation 0.0014
    (riemann 0.0081)."""
    result = cached_run("zisis2013", *TL)
    frame = table(result, [0.1, 0.2])
    assert abs(row(frame, 0.1, "plateau 1 (gamma, shock | contact)").rho_mean_bias) <= 0.001
    alpha = row(frame, 0.2, "plateau 3 (alpha, rarefaction tail | contact)").rho_mean_bias
    beta = row(frame, 0.2, "plateau 4 (beta, contact | shock)").rho_mean_bias
    assert abs(alpha) <= 0.0003 and abs(beta) <= 0.0013, (alpha, beta)
    assert row(frame, 0.2, "interface alpha|beta").oscillation <= 0.0016


# --- a gap closes ---------------------------------------------------------------------------


def test_gap_layout_collides_on_time():
    """hard-gap-collision: alpha|beta is a push contact across the vacuum; it closes at
    t = 0.36 (exact 0.356): open at 0.35, closed at 0.37; beta at rest before (round-off: F = 1
    to 1e-16 at t = 0)."""
    times = "output_times=[0.3, 0.35, 0.37, 0.4, 0.5]"
    result = cached_run("hard-gap-collision", *TL, times)
    assert result.completed
    closed = {t: bool(c["closed"][1]) for t, c in zip(result.times, result.contacts)}
    assert not closed[0.35] and closed[0.37] and closed[0.5]
    beta = result.particles.layer == 2
    before = result.states[result.times.index(0.3)]
    assert np.abs(before["u"][beta]).max() <= 1e-14  # measured 4.9e-16


# --- the reference itself to t = 2 ----------------------------------------------------------


def test_godunov_reference_converges_to_t_2_with_repeated_reflections():
    """hard-long-run's Godunov reference, 2000 against 4000 cells (its own self-convergence
    check): L1 rho / u / p differ by 0.157 / 0.159 / 0.212 % at t = 1 and 0.223 / 0.229 /
    0.329 % at t = 2, an order below the 2 % target and below the SPH errors it judges."""
    scene = load_scene("hard-long-run", list(TL))
    one, two = exact_solutions(scene, REFERENCE_TIMES, n_cells=4000)
    assert one.kind == two.kind == "reference"
    bounds = {1.0: (0.0016, 0.0016, 0.0022), 2.0: (0.0023, 0.0024, 0.0034)}
    for sol in (one, two):
        sc = sol.uncertainty
        assert (sc["n_coarse"], sc["n_fine"]) == (2001, 4002)
        measured = (sc["l1_rho"], sc["l1_u"], sc["l1_p"])
        assert np.all(np.array(measured) <= bounds[sol.t]), (sol.t, measured)


# --- the reference of unbonded contacts ---------------------------------------------------


def test_only_unbonded_contacts_of_total_lagrangian_scenes_can_open_in_the_reference():
    from sphshock.exact.godunov import openable_contacts

    tl = {"numerics.scheme": "riemann", "numerics.dt": None, "numerics.tension": "total_lagrangian"}
    assert openable_contacts(load_scene("hard-long-run")) == (False, False, False)
    assert openable_contacts(load_scene("hard-long-run", tl)) == (False, False, False)
    push = {**tl, "numerics.contact": "push"}
    assert openable_contacts(load_scene("hard-long-run", push)) == (True, True, True)
    # a gap is a push contact of total_lagrangian also when the others are bonded
    assert openable_contacts(load_scene("hard-gap-collision", tl)) == (False, True)
    assert openable_contacts(load_scene("hard-gap-collision")) == (False, False)


def l1_at(result, t, n_cells=4000):
    """`l1_errors` at one time, against a reference run to that time alone."""
    return _l1(result, exact_solutions(result.scene, [t], n_cells=n_cells)[0], t)


@pytest.mark.slow
def test_push_runs_follow_a_reference_whose_contacts_open():
    """The Godunov reference of a push scene opens a closed face where it would pull
    (exact/kernels.godunov_run, can_open). `hard-receding`: the projectile leaves at once,
    nothing moves but it, and the run is exact (against the bonded reference, 1.5/1.6/3.5 %).
    `hard-long-run` at n_l = 400: the projectile rebounds at t = 0.80; measured L1 ρ/u/p
    0.79/1.23/1.19 % at t = 1 and 1.04/2.06/1.57 % at t = 2 (u just above 2 %: the
    projectile's flight after the rebound)."""
    receding = cached_run("hard-receding", *PUSH)
    assert max(l1_at(receding, 0.35)) <= 1e-12  # measured 0.0
    long_run = cached_run("hard-long-run", *PUSH, "n_per_length=400")
    for t, bounds in ((1.0, (0.0085, 0.0130, 0.0125)), (2.0, (0.0110, 0.0215, 0.0165))):
        errors = l1_at(long_run, t)
        assert all(e <= b for e, b in zip(errors, bounds)), (t, errors)
