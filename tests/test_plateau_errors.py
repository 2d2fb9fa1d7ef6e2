"""Error measures on synthetic runs with known perturbations.

A synthetic run is the exact solution sampled at Lagrangian particle positions: particle
j of layer k carries the mass m = rho0_k / n_l and sits at the centre of its mass element
of the exact density field (minus the half spacing that eq. (18) puts between a particle
and the centre of its element), so an unperturbed synthetic run has zero error. Known
perturbations then must give known measures.
"""

import numpy as np
import pytest
import xarray as xr
from helpers.synthetic import ETA, synthetic_run

from sphshock.analysis.plateau_errors import error_table, particle_layers, write_error_table
from sphshock.exact.solution import exact_solution
from sphshock.scene import load_scene


def rows(table, kind, **match):
    sel = table["kind"].values == kind
    for key, value in match.items():
        col = table[key].values
        sel &= np.isclose(col, value) if col.dtype.kind == "f" else (col == value)
    return table.isel(row=np.flatnonzero(sel))


@pytest.fixture(scope="module")
def clean():
    ds = synthetic_run("zisis2013", [0.1, 0.2])
    return ds, error_table(ds)


def test_exact_synthetic_run_has_zero_error(clean):
    ds, table = clean
    plats = rows(table, "plateau")
    assert (plats["n_particles"].values > 0).sum() >= 8
    for var in ("rho", "u", "p"):
        err = plats[f"{var}_max_rel_error"].values
        assert np.nanmax(err) < 1e-12, var
    prof = rows(table, "profile")
    assert np.all(prof["l1_rho"].values < 1e-12) and np.all(prof["l1_p"].values < 1e-12)
    osc = rows(table, "interface")["oscillation"].values
    assert np.nanmax(osc) < 1e-12
    # the SPH interface (between the two layers' end particles) sits on the exact contact
    # to the accuracy of the synthetic positions (the equal compression on both sides at
    # gamma|alpha; rest elsewhere)
    assert np.nanmax(np.abs(rows(table, "interface")["position_error_dx"].values)) < 1e-3
    # each exact shock is a jump between two particles: the mid-value crossing lies within
    # half a particle spacing of it
    pos = rows(table, "shock")["position_error_dx"].values
    assert pos.size == 4 and np.all(np.abs(pos) <= 0.5 + 1e-9)
    assert set(table["solution"].values) == {"chained"}
    head = rows(table, "plateau", time=0.1, headline=1)
    assert sorted(head["material"].values) == ["alpha", "gamma"]


def test_uniform_bias_in_one_plateau_gives_that_mean_error():
    """+1% density and -2% pressure in the shocked gamma plateau at t = 0.1."""
    sol = exact_solution("zisis2013", 0.1)
    target = [pl for pl in sol.plateaus if pl.material == "gamma" and pl.disturbed][0]

    def perturb(t, X, layer, f):
        m = (layer == target.layer) & (X >= target.x_left) & (X < target.x_right)
        f["rho"][m] *= 1.01
        f["p"][m] *= 0.98

    table = error_table(synthetic_run("zisis2013", [0.1], perturb=perturb))
    row = rows(table, "plateau", x_left=target.x_left)
    assert row["rho_mean_rel_error"].item() == pytest.approx(0.01, rel=1e-9)
    assert row["rho_max_rel_error"].item() == pytest.approx(0.01, rel=1e-9)
    assert row["rho_mean_bias"].item() == pytest.approx(0.01, rel=1e-9)
    assert row["p_mean_rel_error"].item() == pytest.approx(0.02, rel=1e-9)
    assert row["p_mean_bias"].item() == pytest.approx(-0.02, rel=1e-9)
    assert row["u_max_rel_error"].item() < 1e-12
    others = rows(table, "plateau")
    others = others.isel(row=np.flatnonzero(~np.isclose(others["x_left"].values, target.x_left)))
    assert np.nanmax(others["rho_max_rel_error"].values) < 1e-12


def test_margin_excludes_particles_near_the_plateau_ends():
    """A spike on the last particle of a plateau counts only without the margin."""
    sol = exact_solution("zisis2013", 0.1)
    target = [pl for pl in sol.plateaus if pl.material == "alpha" and pl.disturbed][0]

    def perturb(t, X, layer, f):
        j = np.flatnonzero((layer == target.layer) & (X < target.x_right))[-1]
        f["rho"][j] *= 1.1

    ds = synthetic_run("zisis2013", [0.1], perturb=perturb)
    with_margin = rows(error_table(ds, margin_h=4), "plateau", x_left=target.x_left)
    no_margin = rows(error_table(ds, margin_h=0), "plateau", x_left=target.x_left)
    assert with_margin["rho_max_rel_error"].item() < 1e-12
    assert no_margin["rho_max_rel_error"].item() == pytest.approx(0.1, rel=1e-9)
    assert no_margin["n_particles"].item() > with_margin["n_particles"].item()


def test_interface_spike_gives_that_oscillation():
    sol = exact_solution("zisis2013", 0.1)
    c1, c2 = sol.contacts[0], sol.contacts[1]  # gamma|alpha (shocked), alpha|beta (rest)

    def perturb(t, X, layer, f):
        f["p"][np.argmin(np.abs(X - c1["x"]))] += 0.05
        f["p"][np.argmin(np.abs(X - c2["x"]))] -= 0.01

    table = error_table(synthetic_run("zisis2013", [0.1], perturb=perturb))
    first = rows(table, "interface", x_left=c1["x"])
    assert first["oscillation"].item() == pytest.approx(0.05 / c1["p"], rel=1e-9)
    assert first["scale_p"].item() == pytest.approx(0.6403882032022075, rel=1e-12)
    # at rest the contact pressure is 0: relative to the impact pressure instead
    second = rows(table, "interface", x_left=c2["x"])
    assert second["oscillation"].item() == pytest.approx(0.01 / sol.p_scale, rel=1e-9)


@pytest.mark.parametrize("shift_dx", [0.0, 1.7, -3.25])
def test_shifted_shock_gives_that_position_error(shift_dx):
    """Shocks replaced by ramps 8 spacings wide, centred shift_dx spacings off."""
    dx = 1 / 400
    table = error_table(synthetic_run("zisis2013", [0.1, 0.2], shock_ramp=(8 * dx, shift_dx * dx)))
    shocks = rows(table, "shock")
    assert shocks.sizes["row"] == 4
    assert np.allclose(shocks["position_error_dx"].values, shift_dx, atol=1e-6)
    assert np.allclose(shocks["position_error"].values, shift_dx * dx, atol=1e-8)


def test_profile_l1_of_uniform_offsets():
    def perturb(t, X, layer, f):
        f["rho"] *= 1.004
        f["u"] += 0.003
        f["p"] += 0.002 * 0.6403882032022075

    table = error_table(synthetic_run("zisis2013", [0.1, 0.2], perturb=perturb))
    prof = rows(table, "profile")
    assert np.allclose(prof["l1_rho"].values, 0.004, rtol=1e-9)
    assert np.allclose(prof["l1_u"].values, 0.003, rtol=1e-9)  # u_scale = |u_impact| = 1
    assert np.allclose(prof["l1_p"].values, 0.002, rtol=1e-9)  # p_scale = p* = 0.6404
    # in the layers at rest u_exact = 0: the velocity error is relative to u_impact
    rest = rows(table, "plateau", material="beta", time=0.1)
    assert rest["scale_u"].item() == 1.0
    assert rest["u_mean_rel_error"].item() == pytest.approx(0.003, rel=1e-9)


def test_a_nearly_pressure_free_plateau_is_measured_against_the_impact_pressure():
    """A very soft beta (impedance 0.004 of alpha's) takes p = 0.0051 from the shock, 0.8 %
    of the impact pressure: an error of 0.001 there is 0.16 % of p*, not 20 % of 0.0051."""
    overrides = ["materials.beta.rho0=0.002", "materials.beta.Ca=0.25"]
    sol = exact_solution(load_scene("bilayer", overrides), 0.2)
    weak = next(pl for pl in sol.plateaus if pl.material == "beta" and pl.p > 0)
    strong = next(pl for pl in sol.plateaus if pl.material == "gamma" and pl.p > 0)
    assert 0 < weak.p < 0.01 * sol.p_scale < strong.p

    def perturb(t, X, layer, f):
        f["p"] += 0.001

    table = error_table(synthetic_run("bilayer", [0.2], overrides, perturb=perturb))
    weak_row = rows(table, "plateau", x_left=weak.x_left)
    strong_row = rows(table, "plateau", x_left=strong.x_left)
    assert weak_row["scale_p"].item() == sol.p_scale
    assert weak_row["p_mean_rel_error"].item() == pytest.approx(0.001 / sol.p_scale, rel=1e-6)
    assert strong_row["scale_p"].item() == pytest.approx(strong.p, rel=1e-12)
    assert strong_row["p_mean_rel_error"].item() == pytest.approx(0.001 / strong.p, rel=1e-6)


def test_after_valid_until_the_reference_is_used():
    ds = synthetic_run("zisis2013", [0.1], perturb=None)
    ds = ds.assign_coords(time=[0.35])  # pretend the state is at t = 0.35
    table = error_table(ds, n_cells=4000)
    assert set(table["solution"].values) == {"reference"}
    assert 0 < table["exact_uncertainty_l1_rho"].values[0] < 1e-3
    assert rows(table, "plateau").sizes["row"] > 3


def test_particle_layers_and_bad_inputs(clean):
    ds, _ = clean
    scene = load_scene("zisis2013")
    layer = particle_layers(ds, scene)
    assert np.bincount(layer).tolist() == [200, 80, 80, 80]
    bad = ds.copy()
    bad["material"] = ("particle", np.roll(ds["material"].values, 1))
    with pytest.raises(ValueError, match="material"):
        error_table(bad)
    with pytest.raises(ValueError, match="not an output time"):
        error_table(ds, times=[0.15])
    # a run with fewer particles than the scene's layers hold cannot be split into them
    with pytest.raises(ValueError, match="particles but the scene's layers hold"):
        particle_layers(ds.isel(particle=slice(0, -1)), scene)


def test_rows_without_an_integer_measure_hold_minus_one(clean):
    """Integer columns are -1 where a row has no such value (no layer for the whole
    profile; headline only for plateaus), the fill value readers test for."""
    _, table = clean
    kind = table["kind"].values
    assert set(table["headline"].values[kind != "plateau"]) == {-1}
    assert set(table["layer"].values[kind == "profile"]) == {-1}


def test_write_error_table_nc_and_csv(clean, tmp_path):
    _, table = clean
    nc = write_error_table(table, tmp_path / "out" / "errors.nc")
    with xr.open_dataset(nc, engine="netcdf4") as back:
        back.load()
    assert back.sizes["row"] == table.sizes["row"]
    assert list(back["kind"].values) == list(table["kind"].values)
    assert back["rho_max_rel_error"].attrs["units"] == "1"
    assert back.attrs["margin_h"] == 4.0
    csv = write_error_table(table, tmp_path / "errors.csv")
    text = csv.read_text().splitlines()
    assert text[0].startswith("time,kind,plateau,label") and len(text) == table.sizes["row"] + 1
    assert not list(tmp_path.glob("**/*.tmp"))
    with pytest.raises(ValueError, match=".nc or .csv"):
        write_error_table(table, tmp_path / "errors.txt")


def test_profile_figure_draws(clean, tmp_path):
    pytest.importorskip("matplotlib")
    from sphshock.figures.profiles import profile_figure, sph_interpolation, wave_diagram

    ds, _ = clean
    path = profile_figure(ds, [0.1, 0.2], tmp_path / "profiles.png")
    assert path.exists() and path.stat().st_size > 10_000
    assert wave_diagram("zisis2013", tmp_path / "waves.png").exists()
    # the interpolation reproduces a uniform state away from the ends (the Gaussian summed
    # on a lattice with h = 1.2 dx errs by about 2 exp(-(pi eta)^2) = 1.3e-6)
    x = np.arange(400) / 400.0
    h = np.full(x.size, ETA / 400)
    m = np.full(x.size, 1 / 400)
    out = sph_interpolation(np.array([0.5]), x, h, m, np.ones(x.size), {"u": np.full(x.size, 2.0)})
    assert out["rho"][0] == pytest.approx(1.0, rel=2e-6) and out["u"][0] == pytest.approx(2.0)
