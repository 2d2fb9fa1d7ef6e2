"""The scheme on the paper's benchmark, conservation, symmetries, and the failure path."""

import numpy as np
import pytest
from helpers.runs import cached_run, contact_spread, first_plateau_means, state_at

from sphshock.scene import load_scene
from sphshock.sph.effects import plan_effects
from sphshock.sph.solver import make_particles, run


def test_particles_follow_eq_18():
    scene = load_scene("zisis2013")
    particles = make_particles(scene)
    assert particles.count == 440
    assert np.allclose(np.diff(particles.x), 1 / 400)
    beta = particles.material == scene.material_names.index("beta")
    assert np.allclose(particles.x[beta][[0, -1]], [0.7, 0.9 - 1 / 400])
    assert np.allclose(particles.mass[beta], 0.5 / 400)
    assert np.allclose(particles.u[particles.x < 0.5], 1.0)


def test_momentum_is_conserved_to_round_off(paper_runs):
    for result in paper_runs.values():
        assert result.completed
        assert result.times[-1] == pytest.approx(0.35)
        j = np.array([d.momentum for d in result.history])
        assert np.max(np.abs(j - j[0]) / abs(j[0])) <= 1e-12


def test_energy_is_only_dissipated(paper_runs):
    for result in paper_runs.values():
        e = np.array([d.energy for d in result.output_diagnostics])
        assert np.all(e <= e[0] * (1 + 1e-12))
        assert e[-1] < e[0]


def spacing_offset(result, t=0.1, x_range=(0.49, 0.53)):
    """Mean of rho / (m / spacing) - 1 between the reflected shock and the gamma|alpha
    contact (more than 8 h from both at t = 0.1), spacing = (x_(i+1) - x_(i-1)) / 2."""
    state = state_at(result, t)
    x, rho = state["x"], state["rho"]
    spacing_density = result.particles.mass[1:-1] / (0.5 * (x[2:] - x[:-2]))
    inside = (x[1:-1] > x_range[0]) & (x[1:-1] < x_range[1])
    return float(np.mean(rho[1:-1][inside] / spacing_density[inside] - 1.0))


def test_evolved_density_matches_the_spacing_only_with_the_omega_of_13(paper_runs):
    """Why the alpha_rho = 0 plateau reads low, with no mass flux at all.

    (13) sums volumes, rho_i sum_j (m_j/rho_j) u_ij dW_ij(h_i)/dx_i, but the grad-h factor
    of (12) sums masses over rho_i: (1/rho_i) sum_j m_j W_ij (2 q^2 - 1). The two agree at
    uniform density; inside the shock, where rho varies across the kernel, they differ at
    first order in the gradient, and the evolved rho leaves the shock below the density the
    particle spacing implies (m / spacing, which mass conservation fixes). Omega summed over
    volumes, as (13) is (numerics.omega = volume), keeps the two together.
    Measured at n_l = 400: -0.16% with eq. (12), -0.009% with the volume Omega; the
    plateau mean then reads rho -0.09%, p -0.23% against -0.24%, -0.61%.
    """
    volume = cached_run("zisis2013", "numerics.alpha_rho=0.0", "numerics.omega=volume")
    paper = spacing_offset(paper_runs[0.0])
    consistent = spacing_offset(volume)
    print(f"rho / spacing density - 1: Omega of (12) {paper:+.3%}, of volumes {consistent:+.3%}")
    assert paper < -0.001
    assert abs(consistent) < 0.0003
    rho, p, _ = first_plateau_means(volume)
    assert abs(rho / 1.640 - 1) <= 0.003 and abs(p / 0.640 - 1) <= 0.006


def test_mass_flux_removes_interface_oscillations(paper_runs):
    """Spread of p at the alpha|beta interface (t = 0.2) and of rho at gamma|alpha (t = 0.1)."""
    near_alpha_beta = slice(280 - 5, 280 + 5)  # particles within 5 of the interface
    near_gamma_alpha = slice(200 - 5, 200 + 5)
    p_spread = {a: contact_spread(r, 0.2, near_alpha_beta, "p") for a, r in paper_runs.items()}
    rho_spread = {a: contact_spread(r, 0.1, near_gamma_alpha, "rho") for a, r in paper_runs.items()}
    print(f"p spread at alpha|beta: {p_spread}; rho spread at gamma|alpha: {rho_spread}")
    assert p_spread[0.0] >= 3 * p_spread[0.4]
    assert rho_spread[0.0] >= 3 * rho_spread[0.4]


def symmetric_collision():
    return load_scene(
        "homogeneous",
        [
            "layers.0.x=[0.0, 0.5]",
            "layers.0.u=1.0",
            "layers.1.x=[0.5, 1.0]",
            "layers.1.u=-1.0",
            "t_end=0.1",
            "output_times=[0.05, 0.1]",
            "n_per_length=200",
        ],
    )


def test_mirror_symmetry_of_a_symmetric_impact():
    result = run(symmetric_collision(), progress=False)
    state = state_at(result, 0.1)
    centre = 0.5 * (1.0 - 1 / 200)  # particles sit at i/200, i = 0..199
    assert np.allclose(state["x"] - centre, -(state["x"][::-1] - centre), atol=1e-12)
    assert np.allclose(state["u"], -state["u"][::-1], atol=1e-11)
    assert np.allclose(state["rho"], state["rho"][::-1], rtol=1e-11)
    assert state["rho"].max() > 1.5  # there was a real collision


def test_galilean_invariance():
    base = symmetric_collision()
    shifted = load_scene(
        "homogeneous",
        [
            "layers.0.x=[0.0, 0.5]",
            "layers.0.u=1.75",
            "layers.1.x=[0.5, 1.0]",
            "layers.1.u=-0.25",
            "t_end=0.1",
            "output_times=[0.05, 0.1]",
            "n_per_length=200",
        ],
    )
    a = state_at(run(base, progress=False), 0.1)
    b = state_at(run(shifted, progress=False), 0.1)
    assert np.allclose(b["x"] - 0.75 * 0.1, a["x"], atol=1e-11)
    assert np.allclose(b["u"] - 0.75, a["u"], atol=1e-10)
    assert np.allclose(b["rho"], a["rho"], rtol=1e-10)


def test_time_step_above_the_limit_forced_past_validation_stops_clearly():
    scene = load_scene("zisis2013", ["n_per_length=100"])
    scene = scene.model_copy(update={"numerics": scene.numerics.model_copy(update={"dt": 0.05})})
    result = run(scene, plan_effects(scene), progress=False)
    assert not result.completed
    failure = result.failure
    assert "unstable at t =" in failure["message"] and "particle" in failure["message"]
    assert failure["step"] > 0 and 0 <= failure["particle"] < result.particles.count
    assert result.times and result.times[-1] < failure["time"]  # outputs before are kept
    assert all(np.isfinite(s["rho"]).all() for s in result.states)


def test_output_times_are_hit_exactly_with_a_cfl_time_step():
    scene = load_scene(
        "homogeneous",
        [
            "numerics.dt=null",
            "numerics.cfl=0.3",
            "t_end=0.05",
            "output_times=[0.0123, 0.05]",
            "n_per_length=100",
        ],
    )
    result = run(scene, progress=False)
    assert result.times == [0.0, 0.0123, 0.05]
    assert result.completed


# Signed relative errors of the first plateau's interior means (n_l = 400, t = 0.1) against
# the exact rho* = 1.64039, p* = 0.64039, as measured: alpha_rho = 0: rho -0.263 %,
# p -0.674 %; alpha_rho = 0.4: rho -0.840 %, p -2.153 %. The windows sit just outside: a
# mass flux 70 % too strong (alpha_rho = 0.68) reads rho -1.19 %, p -3.05 %, and 40 % too
# weak (0.24) rho -0.62 %, p -1.60 %; both fall outside the alpha_rho = 0.4 window.
FIRST_PLATEAU_WINDOWS = {
    0.0: {"rho": (-0.0030, -0.0023), "p": (-0.0075, -0.0060)},
    0.4: {"rho": (-0.0090, -0.0078), "p": (-0.0230, -0.0200)},
}


def test_paper_first_plateau_at_t_0_1(paper_runs):
    """The paper's rho* = 1.640, p* = 0.640 (its Fig. 3), read low by the scheme.

    With p = rho - 1 a density error becomes rho/(rho - 1) = 2.56 times larger in p. Most of
    the alpha_rho = 0 error is eq. (12)'s Omega, which does not match (13) (see
    `test_evolved_density_matches_the_spacing_only_with_the_omega_of_13`); the rest at
    alpha_rho = 0.4 is the mass flux's bias. The paper's scheme must stay as published, so
    the windows are two-sided.
    """
    for alpha, windows in FIRST_PLATEAU_WINDOWS.items():
        rho, p, exact = first_plateau_means(paper_runs[alpha])
        assert round(exact.rho, 3) == 1.640 and round(exact.p, 3) == 0.640
        errors = {"rho": rho / exact.rho - 1, "p": p / exact.p - 1}
        print(f"alpha_rho = {alpha}: rho {errors['rho']:+.3%}, p {errors['p']:+.3%}")
        for name, (low, high) in windows.items():
            assert low <= errors[name] <= high, (alpha, name, errors[name])


CHILD = """
import json
from sphshock.scene import load_scene
from sphshock.sph import kernels
from sphshock.sph.solver import run
scene = load_scene("zisis2013", {"n_per_length": 50, "t_end": 0.01, "output_times": []})
result = run(scene, progress=False)
print(json.dumps({"misses": sum(kernels.advance._cache_misses.values()),
                  "hits": sum(kernels.advance._cache_hits.values()),
                  "x": result.states[-1]["x"].tolist()}))
"""


@pytest.mark.slow
def test_two_cold_processes_compile_once_and_agree(tmp_path):
    """Two processes started at once on an empty Numba cache: the compile lock of
    `sphshock.numba_cache` makes one compile the kernel and the other load what it wrote
    (Numba's own counters: one cache miss, one hit), with identical results."""
    import json
    import os
    import subprocess
    import sys

    env = {**os.environ, "NUMBA_CACHE_DIR": str(tmp_path / "cache")}
    procs = [
        subprocess.Popen(
            [sys.executable, "-c", CHILD],
            env=env,
            stdout=subprocess.PIPE,
            stderr=subprocess.PIPE,
            text=True,
        )
        for _ in range(2)
    ]
    results = []
    for proc in procs:
        out, err = proc.communicate(timeout=300)
        assert proc.returncode == 0, err
        results.append(json.loads(out))
    assert sorted(r["misses"] for r in results) == [0, 1], results
    assert sorted(r["hits"] for r in results) == [0, 1], results
    assert results[0]["x"] == results[1]["x"]
