"""The three forms of the dissipative density term (effects.mass_flux_form).

paper   the paper's eq. (23)
volume  (23) plus a relaxation of rho to the density the particle spacing implies
delta   delta-SPH density diffusion in pressure form (Antuono et al. 2010)

Each must conserve momentum to round-off, leave a uniform state at rest alone, not
diffuse across a contact in pressure equilibrium, and reach its stated plateau bound.
"""

import numpy as np
import pytest
from helpers.runs import cached_run, contact_spread, first_plateau_means

from sphshock.scene import load_scene
from sphshock.sph.effects import plan_effects
from sphshock.sph.solver import evaluate_rates, make_particles

FORMS = ["paper", "volume", "delta"]


def form_run(form, *overrides):
    return cached_run("zisis2013", f"effects.mass_flux_form={form}", *overrides)


@pytest.mark.parametrize("form", FORMS)
def test_momentum_is_conserved_to_round_off(form):
    result = form_run(form, "n_per_length=200", "numerics.alpha_rho=0.5")
    assert result.completed
    j = np.array([d.momentum for d in result.history])
    assert np.max(np.abs(j - j[0]) / abs(j[0])) <= 1e-13
    e = np.array([d.energy for d in result.output_diagnostics])
    assert np.all(e <= e[0] * (1 + 1e-12))


def term_rates(scene_name, overrides, x, rho, form):
    """The rate of rho with the form's term minus the rate without it."""
    scene = load_scene(scene_name, [f"effects.mass_flux_form={form}", *overrides])
    particles = make_particles(scene)
    on = plan_effects(scene)
    off = plan_effects(load_scene(scene_name, ["effects.mass_flux=off", *overrides]))
    args = (x, np.zeros_like(x), rho, particles.mass, particles.rho0, particles.Ca, scene.numerics)
    with_term, _, _ = evaluate_rates(*args, on)
    without, _, _ = evaluate_rates(*args, off)
    return with_term - without, particles


@pytest.mark.parametrize("form", FORMS)
def test_uniform_state_at_rest_is_left_alone(form):
    scene = load_scene("homogeneous", ["layers.0.u=0"])
    particles = make_particles(scene)
    drho, du, _ = evaluate_rates(
        particles.x,
        particles.u,
        particles.rho,
        particles.mass,
        particles.rho0,
        particles.Ca,
        scene.numerics,
        plan_effects(load_scene("homogeneous", ["layers.0.u=0", f"effects.mass_flux_form={form}"])),
    )
    # zero up to the round-off of the lattice x_i = i / n_l in the spacing volumes
    assert np.abs(drho).max() <= 1e-10 and np.all(du == 0.0)


@pytest.mark.parametrize("form", FORMS)
def test_no_diffusion_across_a_contact_in_pressure_equilibrium(form):
    """alpha | beta (rho0 1 | 0.5, Ca 1 | 0.25) at the common pressure p = 0.3: the density
    jumps from 1.3 to 0.575, and the treatment must not move density across it."""
    overrides = ["layers.0.u=0"]
    scene = load_scene("bilayer", overrides)
    particles = make_particles(scene)
    p = 0.3
    rho = particles.rho0 + particles.Ca * p
    # particles spaced so that m/V = rho on both sides (the volume form sees no bias)
    volume = particles.mass / rho
    x = np.concatenate([[0.0], np.cumsum(0.5 * (volume[1:] + volume[:-1]))])
    drho, _ = term_rates("bilayer", overrides, x, rho, form)
    assert np.abs(drho).max() <= 1e-10 * rho.max(), np.abs(drho).max()
    # while a pressure jump at the same place is diffused: the test can fail
    rho_jump = rho * np.where(x < x[x.size // 2], 1.01, 1.0)
    drho_jump, _ = term_rates("bilayer", overrides, x, rho_jump, form)
    assert np.abs(drho_jump).max() > 1e-3


# First-plateau bounds at n_l = 400, t = 0.1, margin 4 h (as measured; see
# docs/treatments.md): rho, p. The volume form's remaining error at 4 h is the viscous shock tails
# inside the margin; 10 h from the shocks it is below 0.05 % in rho.
PLATEAU_BOUNDS = {
    ("paper", 0.4): (0.0090, 0.023),
    ("volume", 0.4): (0.0020, 0.0050),
    ("delta", 0.5): (0.0030, 0.0080),
}


@pytest.mark.parametrize("form,alpha", list(PLATEAU_BOUNDS))
def test_first_plateau_bound(form, alpha):
    rho_tol, p_tol = PLATEAU_BOUNDS[(form, alpha)]
    rho, p, _ = first_plateau_means(form_run(form, f"numerics.alpha_rho={alpha}"))
    print(f"{form} alpha_rho={alpha}: rho {rho / 1.640 - 1:+.3%}, p {p / 0.640 - 1:+.3%}")
    assert abs(rho / 1.640 - 1) <= rho_tol and abs(p / 0.640 - 1) <= p_tol


def test_volume_form_removes_the_bias_and_keeps_interfaces_clean():
    paper = form_run("paper", "numerics.alpha_rho=0.4")
    volume = form_run("volume", "numerics.alpha_rho=0.4")
    rho_deep, p_deep, _ = first_plateau_means(volume, margin_h=10)
    rho_paper, _, _ = first_plateau_means(paper, margin_h=10)
    assert abs(rho_deep / 1.640 - 1) <= 0.0006 and abs(p_deep / 0.640 - 1) <= 0.0015
    assert abs(rho_paper / 1.640 - 1) >= 0.006  # the paper's bias, for contrast
    near_alpha_beta, near_gamma_alpha = slice(275, 285), slice(195, 205)
    for where, t, quantity in [(near_alpha_beta, 0.2, "p"), (near_gamma_alpha, 0.1, "rho")]:
        assert contact_spread(volume, t, where, quantity) <= contact_spread(
            paper, t, where, quantity
        )


def test_treatments_study_reduces_a_summary_per_case(tmp_path):
    """The comparison of `snakemake treatments` on two tiny real runs: one row per case,
    finite measures, the volume form's plateau below the paper's, the headline rows."""
    import pandas as pd

    from sphshock.io import write_netcdf
    from sphshock.sph.output import run_dataset
    from sphshock.sph.solver import run
    from sphshock.studies import config as st
    from sphshock.studies import summary as sm
    from sphshock.studies import treatments as tr

    config = {
        "layouts": {"sandwich": {"scene": "zisis2013"}},
        "t_end": 0.2,
        "output_times": [0.1, 0.2],
        "time_step": {"cfl": 0.1},
        "treatments": {
            "grids": [
                {
                    "name": "t",
                    "layout": ["sandwich"],
                    "Ca_ratio": [0.25],
                    "mass_flux_form": ["paper", "volume"],
                    "alpha_rho": [0.4],
                    "n_per_length": [200],
                }
            ]
        },
    }
    study = tr.treatments_study(config)
    rows = []
    for case in study.cases:
        path = tmp_path / case.run_path
        write_netcdf(run_dataset(run(study.scene(case), progress=False)), path)
        rows.append({**case.params(), "run": str(path), "benchmark": ""})
    ds, _ = sm.build_summary(pd.DataFrame(rows), log=lambda line: None)
    measures = tr.case_measures(ds).set_index("mass_flux_form")
    assert len(measures) == 2 and (measures["completed"] == 1).all()
    for name in tr.MEASURES:
        assert np.isfinite(measures[name]).all(), name
    assert measures.loc["volume", "plateau_rho_error"] < measures.loc["paper", "plateau_rho_error"]
    head = tr.headline(rows[1]["run"], margins=(4.0,))
    where = [row["where"] for row in head]
    assert where[0] == "t=0.1 first plateau" and len(where) == 3
    assert abs(head[0]["exact_rho"] - 1.6404) < 1e-3 and head[0]["rho_bias"] < 0
    with pytest.raises(st.StudyError, match="treatments.grids"):
        tr.treatments_study({**config, "treatments": {}})


def test_headline_skips_a_plateau_the_margins_leave_empty(tmp_path):
    """The treatments' headline on a run too coarse for its margins: a plateau with no
    particle left inside margin_h smoothing lengths of its ends is skipped, not divided by
    its zero weight (it raised ZeroDivisionError on a tiny grid)."""
    from sphshock.io import write_netcdf
    from sphshock.sph.output import run_dataset
    from sphshock.studies.treatments import headline

    result = cached_run("zisis2013", "n_per_length=50", "t_end=0.2", "output_times=[0.1]")
    path = write_netcdf(run_dataset(result), tmp_path / "run.nc")
    rows = headline(path, margins=(2.0, 40.0))
    assert {row["margin_h"] for row in rows} == {2.0}  # 40 h leaves every plateau empty
    assert all(row["n_particles"] > 0 for row in rows)
