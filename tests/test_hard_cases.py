"""Hard cases stay numerically stable, or stop clearly.

One test per hard case of the built-in scenes ``hard-*`` at a fast resolution (mostly
n_per_length = 100). Each asserts the stability criteria on every output and diagnostics
sample (finite values, rho > 0, h > 0, particle order kept, momentum at round-off, the
mechanical energy never above its start, the mass unchanged) and, where the exact solution
(`sphshock.exact`) reaches, the plateau errors within bounds stated beside the values
measured at that resolution. Where the scheme is beyond its limit, the test asserts the
limit as it is: the run stops with the criterion, time, step and particle, at the place the
diagnosis names (see docs/stability.md), and keeps its outputs up to then.

Errors come from `sphshock.analysis.plateau_errors.error_table`; where the chained exact
solution stops, the
Godunov reference runs with 2000 cells (its self-convergence is well below these errors).
"""

import numpy as np
import pytest
import xarray as xr
from helpers.runs import cached_run

from sphshock import io
from sphshock.analysis import plateau_errors as errors
from sphshock.checks import read_run
from sphshock.cli import main
from sphshock.scene import load_scene
from sphshock.sph import output
from sphshock.sph.effects import plan_effects
from sphshock.sph.solver import run
from sphshock.studies import stability

N = "n_per_length=100"
REFERENCE_CELLS = 2000


# --- helpers --------------------------------------------------------------------------------


def assert_stable(result, momentum_tol=1e-13):
    """Every stability criterion, on everything the run kept (the guard checks them too; this
    checks the guard's verdict against the data)."""
    scene = result.scene
    assert result.completed, result.failure["message"]
    assert result.times[-1] == pytest.approx(scene.t_end)
    for t, state in zip(result.times, result.states):
        for name in ("x", "u", "rho", "h", "p"):
            assert np.isfinite(state[name]).all(), (t, name)
        assert (state["rho"] > 0).all() and (state["h"] > 0).all(), t
        assert (np.diff(state["x"]) > 0).all(), f"particle order lost at t = {t}"
    samples = result.output_diagnostics + result.history
    first = result.output_diagnostics[0]
    scale = abs(first.momentum) or first.mass * max(abs(layer.u) for layer in scene.layers)
    drift = max(abs(d.momentum - first.momentum) for d in samples) / scale
    rise = max(d.energy - first.energy for d in samples) / abs(first.energy)
    assert drift <= momentum_tol, f"momentum drift {drift:.3g}"
    assert rise <= 1e-12, f"mechanical energy rose by {rise:.3g} of E(0)"
    assert all(d.mass == first.mass for d in samples)
    assert result.output_diagnostics[-1].energy < first.energy  # dissipation did work


def error_rows(result, times, headline=True):
    """The error table's plateau rows (headline ones with >= 5 particles measured) and its
    whole-profile rows, at the given output times."""
    table = errors.error_table(
        output.run_dataset(result), times=times, n_cells=REFERENCE_CELLS
    ).to_dataframe()
    plateaus = table[(table.kind == "plateau") & (table.n_particles >= 5)]
    if headline:
        plateaus = plateaus[plateaus.headline == 1]
    return plateaus, table[table.kind == "profile"]


def interface_particles(scene):
    """Indices of the particles on either side of each material interface."""
    out = set()
    for (_, a1), (b0, _) in zip(scene.layer_index_ranges(), scene.layer_index_ranges()[1:]):
        if a1 == b0:
            out |= {a1 - 1, a1}
    return out


def assert_stops_clearly(result, criteria=None, status="unstable"):
    """A run beyond the limit: the failure names time, step, particle and criterion, and the
    outputs it kept are complete, earlier and clean. `under-resolved`: the message starts
    with the layer found too thin, then says how the run failed."""
    assert not result.completed
    failure = result.failure
    assert failure["status"] == status, failure["message"]
    assert f"unstable at t = {failure['time']:.6g} (step {failure['step']})" in failure["message"]
    assert failure["message"].startswith(status)
    assert failure["criterion"] in failure["message"]
    if criteria is not None:
        assert any(failure["criterion"].startswith(c) for c in criteria), failure["criterion"]
    assert result.times and result.times[-1] < failure["time"] < result.scene.t_end
    for state in result.states:
        assert np.isfinite(state["rho"]).all() and (np.diff(state["x"]) > 0).all()
    return failure


# --- density ratios (both orders) ----------------------------------------------------------


@pytest.mark.parametrize(
    "scene, rho0, bound",
    [
        # measured (n = 100): first plateau at t = 0.2 p 2.9 %, rho 1.1 %; no headline plateau of
        # >= 5 particles beside the alpha|beta interfaces by t = 0.35 (the light layer is thin)
        ("hard-light-in-heavy", 0.1, 0.045),
        # measured: t = 0.35 beside the 10:1 interface p 4.1, 2.2, 5.8 %, rho 2.4, 1.2, 0.7 %
        ("hard-heavy-in-light", 10.0, 0.08),
    ],
)
def test_density_ratio_10_is_stable_with_the_paper_alpha_rho(scene, rho0, bound):
    result = cached_run(scene, N, f"materials.beta.rho0={rho0}")
    assert_stable(result)
    plateaus, profiles = error_rows(result, [0.2, 0.35])
    print(plateaus[["time", "label", "n_particles", "rho_mean_rel_error", "p_mean_rel_error"]])
    assert len(plateaus) >= 1
    assert plateaus.p_mean_rel_error.max() <= bound
    assert plateaus.rho_mean_rel_error.max() <= bound / 2
    assert profiles.l1_rho.max() <= 0.06  # measured 0.041 and 0.035


@pytest.mark.parametrize(
    "scene, rho0",
    [
        ("hard-light-in-heavy", 0.01),
        ("hard-light-in-heavy", 0.001),
        ("hard-heavy-in-light", 100.0),
        ("hard-heavy-in-light", 1000.0),
    ],
)
def test_density_ratio_100_and_1000_stop_at_the_interface(scene, rho0):
    """Beyond the limit of alpha_rho = 0.4: the run stops at the density jump. Particle order
    is lost (or, at 1000:1, the energy rises) next to an alpha|beta interface, where Omega of
    eq. (12) on the light side grows like the density ratio (docs/stability.md)."""
    result = cached_run(scene, N, f"materials.beta.rho0={rho0}")
    failure = assert_stops_clearly(
        result, ("particle order", "density rho", "mechanical energy rose")
    )
    if failure["particle"] >= 0:
        near = {i + k for i in interface_particles(result.scene) for k in range(-6, 7)}
        assert failure["particle"] in near, failure["message"]
    if rho0 in (0.001, 1000.0):
        assert failure["time"] < 0.156  # before the shock reaches the interface at 0.7


def test_density_ratio_100_heavy_layer_is_stable_with_alpha_rho_0_8():
    """Stronger mass flux carries the heavy layer 100:1 (and the light order 1:100 with the
    adaptive step; it stopped at t = 0.34 with the fixed one), but the plateaus beside the
    interface are far off: the map's 'inaccurate'. Measured at t = 0.35: p 7.1, 15.8, 20.4 %."""
    result = cached_run("hard-heavy-in-light", N, "numerics.alpha_rho=0.8")
    assert_stable(result)
    plateaus, _ = error_rows(result, [0.35])
    assert plateaus.p_mean_rel_error.max() > 0.1
    light = cached_run("hard-light-in-heavy", N, "numerics.alpha_rho=0.8")
    # it completes, flagged: the light layer is crushed below 2 h of its neighbours at t = 0.327
    assert_stable(light)
    assert 0.3 < light.under_resolved["time"] < 0.34 and light.under_resolved["layer"] == 2


# --- Ca ratios -------------------------------------------------------------------------------


@pytest.mark.parametrize("ca", [1.0e-4, 0.01, 1.0, 100.0])
def test_ca_ratio_from_stiff_to_soft_inner_layer_is_stable(ca):
    """Same density, Ca ratio 1e-4 (c = 100: 29 000 steps) to 100 (c = 0.1). Measured: the
    headline plateaus at t = 0.2 (and 0.35 where the chain reaches) p 1.7-2.9 %, rho <= 1.1 %;
    L1 rho of the whole profile <= 0.069."""
    result = cached_run("hard-ca-ratio", N, f"materials.beta.Ca={ca!r}")
    assert_stable(result)
    if ca == 1.0e-4:  # the reference at c = 100 costs a minute: chain only
        _, profiles = error_rows(result, [0.1])
        assert profiles.l1_rho.max() <= 0.03  # measured 0.018
        return
    plateaus, profiles = error_rows(result, [0.2, 0.35] if ca == 1.0 else [0.2])
    assert len(plateaus) >= 1
    assert plateaus.p_mean_rel_error.max() <= 0.045
    assert plateaus.rho_mean_rel_error.max() <= 0.02
    assert profiles.l1_rho.max() <= 0.06


# --- a strong impact into a soft target -----------------------------------------------------


def test_soft_target_compressed_five_times_is_stable_and_its_projectile_accurate():
    result = cached_run("hard-soft-target", N)
    assert_stable(result)
    target = result.states[-1]["rho"][result.particles.material == 0]
    assert target.max() > 4.5  # compressed several times (5.2)
    plateaus, profiles = error_rows(result, [0.2, 0.35])
    projectile = plateaus[plateaus.label.str.contains("gamma")]
    assert projectile.p_mean_rel_error.max() <= 0.05  # measured 3.3 %, 1.4 %
    assert projectile.rho_mean_rel_error.max() <= 0.016  # measured 1.0 %, 0.45 %
    assert profiles.l1_rho.max() <= 0.05  # measured 0.035


@pytest.mark.parametrize("alpha_rho, low, high", [(0.0, 0.06, 0.08), (0.4, 0.11, 0.13)])
def test_soft_target_plateau_keeps_the_paper_schemes_omega_bias(alpha_rho, low, high):
    """What this guards: the paper's scheme as published, including its known error. The
    compressed target (exact rho = 5.204) reads 6.8 % low with viscosity only and 12.1 % low
    with alpha_rho = 0.4, at n = 100 as at 200 and 400 (measured): no convergence, so the
    error is the scheme's, not the resolution's. Its cause is eq. (12)'s Omega, summed over
    masses, which sees the 3.5x denser target across the contact: the same runs with
    Omega from the neighbours' volumes (numerics.omega = volume) are within 1 % at
    alpha_rho = 0 (measured +0.68 %, +0.89 %), and only the mass flux's bias remains at
    alpha_rho = 0.4 (-8.2 %, -7.4 %). A change of the paper's scheme that moved this bias
    fails here; a better scheme belongs beside it (numerics options), not in its place.
    """
    biases, volume_biases = [], []
    for n in (100, 200):
        for omega, out in (("mass", biases), ("volume", volume_biases)):
            result = cached_run(
                "hard-soft-target",
                f"n_per_length={n}",
                f"numerics.alpha_rho={alpha_rho}",
                f"numerics.omega={omega}",
            )
            assert_stable(result)
            plateaus, _ = error_rows(result, [0.35])
            target = plateaus[plateaus.label.str.contains("alpha")]
            assert len(target) == 1
            out.append(float(target.rho_mean_bias.iloc[0]))
    print(
        f"alpha_rho = {alpha_rho}: compressed-target rho bias at n = 100, 200: {biases}; "
        f"with Omega from volumes {volume_biases}"
    )
    assert all(-high <= b <= -low for b in biases)
    assert abs(biases[1] - biases[0]) < 0.01  # not a resolution error
    if alpha_rho == 0.0:
        assert all(0.005 <= b <= 0.011 for b in volume_biases)  # the cause is Omega
    else:
        assert all(-0.09 <= b <= -0.07 for b in volume_biases)  # the mass flux's share


# --- many thin layers -------------------------------------------------------------------------


def test_sixteen_layers_a_few_smoothing_lengths_thick_are_stable():
    """16 layers of 5 particles (4.2 h) at n = 200. Measured L1 rho against the Godunov
    reference 0.011, 0.016, 0.023 at t = 0.1, 0.2, 0.35 (no plateau keeps 5 particles beyond
    the 4 h margins of such thin layers)."""
    result = cached_run("hard-thin-layers")
    assert_stable(result)
    scene = result.scene
    assert len(scene.layers) == 18
    h = scene.numerics.eta / scene.n_per_length
    assert all((layer.x[1] - layer.x[0]) / h < 5 for layer in scene.layers[1:-1])
    _, profiles = error_rows(result, [0.1, 0.2, 0.35], headline=False)
    assert (profiles.solution == "reference").all()
    assert profiles.l1_rho.max() <= 0.035
    assert profiles.l1_p.max() <= 0.08  # measured 0.056


# --- the free-surface gap, before and after the surfaces meet -----------------------------------


def test_gap_layout_stays_stable_through_the_collision_of_its_free_surfaces():
    """alpha's free surface flies off at u = 0.995 once the shock reaches it (t = 0.156) and
    meets beta at t = 0.356. Before, beta lies untouched; after, it moves. Measured L1 rho
    against the reference 0.028, 0.027, 0.041, 0.040 at t = 0.2, 0.3, 0.4, 0.5."""
    result = cached_run("hard-gap-collision", N)
    assert_stable(result)
    beta = result.particles.material == result.scene.material_names.index("beta")
    before = result.states[result.times.index(0.3)]
    after = result.states[result.times.index(0.5)]
    assert np.abs(before["u"][beta]).max() < 1e-12  # no kernel reaches across the gap
    assert (
        before["x"][beta][0] - before["x"][~beta & (before["x"] < 0.9)].max()
        > result.scene.numerics.kappa * before["h"].max()
    )
    assert after["u"][beta].mean() > 0.05  # the collision set beta moving
    _, profiles = error_rows(result, [0.2, 0.3, 0.4, 0.5], headline=False)
    assert profiles.l1_rho.max() <= 0.06


# --- a receding projectile: tension -------------------------------------------------------------


def test_receding_projectile_is_stable_but_the_contact_opens_instead_of_holding_tension():
    """The exact solution keeps the bodies bonded (unlimited tension): between two fans
    rho* = 0.607, p* = -0.393 at t = 0.1. The scheme stays stable, but the contact opens: the
    pair across it drifts apart before the rarefaction can build up, the tension stays below
    5 % of p* and the whole-profile L1 rho is 0.087 at t = 0.1 (n = 100; the same at u = -0.1
    and at n = 200, measured). A documented limit, not a crash."""
    result = cached_run("hard-receding", N)
    assert_stable(result)
    state = result.states[result.times.index(0.1)]
    contact = result.scene.layer_index_ranges()[0][1]
    gap = state["x"][contact] - state["x"][contact - 1]
    assert gap * result.scene.n_per_length > 8  # measured 11 spacings
    assert -0.02 < state["p"].min() < 0  # some tension, far from -0.39
    _, profiles = error_rows(result, [0.1], headline=False)
    assert profiles.l1_rho.iloc[0] > 0.05


# --- a long run with repeated reflections ---------------------------------------------------------


def test_long_run_is_stable_through_the_first_reflections_then_stops_in_tension():
    """To t = 0.75 the shocks reflect from both free ends and cross back: all criteria hold.
    Later the reflected rarefactions put the shocked material under tension and, once p is
    below about -0.25, particle noise grows there (the tensile instability of SPH: the
    odd-even mode of rho stayed at 4e-4 to t = 0.86, then grew 5-fold every 0.02 to 0.13 at
    t = 0.94, n = 200, measured) until particles cross near the gamma|alpha contact at
    t = 1.09 (n = 100)."""
    short = cached_run("hard-long-run", N, "t_end=0.75", "output_times=[0.35, 0.5]")
    assert_stable(short)
    result = cached_run("hard-long-run", N)
    failure = assert_stops_clearly(result, ("particle order",))
    assert 0.75 < failure["time"] < 1.5
    assert result.times[-1] >= 1.0
    last = result.states[-1]
    near = slice(max(0, failure["particle"] - 5), failure["particle"] + 5)
    assert (last["p"][near] < -0.2).all()  # the failure is in tension


# --- the failure path ---------------------------------------------------------------------------


def test_no_viscosity_strength_with_a_strong_shock_is_caught_and_keeps_a_partial_file(
    tmp_path, capsys
):
    """alpha_u = 0 (viscosity switched on, with zero strength) at the soft-target impact:
    the particles at the contact cross at step 18. Through the CLI with --accept-unstable:
    exit 0, one message naming time, step, particle and quantity, and a netCDF marked failed
    that holds the outputs before the failure, readable by the error table."""
    out = tmp_path / "unstable.nc"
    code = main(
        [
            "run",
            "hard-soft-target",
            "--out",
            str(out),
            "--quiet",
            "--accept-unstable",
            "--set",
            "n_per_length=100",
            "--set",
            "numerics.alpha_u=0.0",
            "--set",
            "output_times=[0.002, 0.005, 0.02]",
        ]
    )
    err = capsys.readouterr().err
    assert code == 0
    with xr.open_dataset(out, engine="netcdf4") as ds:
        ds.load()
    # on disk the whole output schedule, the states at the times not reached missing
    # (io.run_file_form); read_run gives the run as it ended
    assert ds.attrs["output_times_reached"] == 3 and ds.sizes["time"] == 5
    assert np.isnan(ds.rho.isel(time=slice(3, None))).all()
    ds = read_run(out)
    attrs = ds.attrs
    assert attrs["status"] == "failed" and attrs["completed"] == 0
    t, step, particle = attrs["failure_time"], attrs["failure_step"], attrs["failure_particle"]
    assert (
        f"unstable at t = {t:.6g} (step {step}): {attrs['failure_criterion']} at particle "
        f"{particle}" in err
    )
    assert attrs["failure_criterion"] == "particle order in x lost (x[i+1] <= x[i])"
    assert 0.005 < t < 0.02 and step > 0 and 0 <= particle < ds.sizes["particle"]
    assert list(ds.time.values) == [0.0, 0.002, 0.005]  # up to the last good output
    assert np.isfinite(ds.rho.values).all() and (np.diff(ds.x.values, axis=1) > 0).all()
    assert ds.step.size == 0 or int(ds.step.max()) <= step
    table = errors.error_table(ds)
    assert set(table.time.values) == {0.0, 0.002, 0.005}


def test_a_state_that_goes_bad_on_the_last_step_is_caught():
    """The kernel checks a state before it steps from it, so the state reached at t_end was
    once unchecked: a run could end 'completed' with particles crossed. The solver now checks
    every state it reaches. Found: the step at which a too-large dt (forced past validation)
    first breaks a criterion; then the same run is ended exactly there."""
    base = load_scene("zisis2013", ["n_per_length=100", "output_times=[]"])
    forced = base.model_copy(update={"numerics": base.numerics.model_copy(update={"dt": 0.05})})
    first = run(forced, plan_effects(forced), progress=False)
    assert not first.completed
    k = first.failure["step"]
    ending = forced.model_copy(update={"t_end": k * 0.05})
    result = run(ending, plan_effects(ending), progress=False)
    assert result.steps == k
    assert not result.completed, "the bad final state went unchecked"
    assert result.failure["criterion"] == first.failure["criterion"]
    assert result.failure["particle"] == first.failure["particle"]
    assert result.failure["time"] == pytest.approx(ending.t_end)
    assert result.times == [0.0]  # t_end was not written


# --- the stability map's logic on real runs -----------------------------------------------------


def test_stability_map_reads_the_limit_off_real_runs(tmp_path, monkeypatch):
    """Eight bilayer runs at n = 100 (density ratio 1:10 ... 100:1, alpha_rho 0 and 0.8, Ca
    ratio 1), summarised as the workflow does: with viscosity only every contrast of 10 stops;
    alpha_rho = 0.8 carries 1:10 and 100:1. The map, the tables and the answer are written."""
    monkeypatch.chdir(tmp_path)
    from sphshock.studies.summary import build_summary, read_case_table

    config = {
        "t_end": 0.35,
        "output_times": [0.1, 0.2, 0.35],
        "time_step": {"cfl": 0.1},
        "layouts": {"bilayer": {"scene": "bilayer"}},
        "grids": [
            {
                "name": "unused",
                "layout": ["bilayer"],
                "Ca_ratio": [1.0],
                "alpha_rho": [0.4],
                "n_per_length": [100],
            }
        ],
        "stability": {
            "grids": [
                {
                    "name": "map",
                    "layout": ["bilayer"],
                    "Ca_ratio": [1.0],
                    "density_ratio": [0.1, 1.0, 10.0, 100.0],
                    "alpha_rho": [0.0, 0.8],
                    "n_per_length": [100],
                }
            ]
        },
    }
    study = stability.stability_study(config)
    assert len(study.cases) == 8
    for case in study.cases:
        scene = study.scene(case)
        io.write_netcdf(output.run_dataset(run(scene, progress=False)), case.run_path)
    study.write_case_table("cases.tsv")

    def chained(ds, margin_h):
        return errors.error_table(ds, times=[0.1, 0.2], margin_h=margin_h)

    summary, _ = build_summary(
        read_case_table("cases.tsv"), error_table=chained, log=lambda line: None
    )
    table = stability.classify(summary, "p_mean_rel_error", 0.1)
    status = {(c.alpha_rho, c.density_ratio): c.category for c in table.itertuples()}
    assert status[(0.0, 1.0)] == "stable"
    assert all(status[(0.0, d)] == "unstable" for d in (0.1, 10.0, 100.0))
    assert all(status[(0.8, d)] in ("stable", "inaccurate") for d in (0.1, 1.0, 10.0, 100.0))
    lim = stability.limits(table).set_index(["alpha_rho", "order"])
    assert lim.loc[(0.0, "heavier"), "stable_up_to"] == 1.0
    assert lim.loc[(0.0, "heavier"), "unstable_at"] == 10.0
    assert lim.loc[(0.8, "heavier"), "stable_up_to"] == 100.0
    assert lim.loc[(0.8, "lighter"), "stable_up_to"] == 10.0
    summary_path = tmp_path / "summary.nc"
    from sphshock.studies.summary import write_summary

    write_summary(summary, summary_path)
    assert (
        main(
            [
                "stability-map",
                str(summary_path),
                "--measure",
                "p_mean_rel_error",
                "--threshold",
                "0.1",
                "--cases",
                "c.csv",
                "--limits",
                "l.csv",
                "--text",
                "l.txt",
                "--figure",
                "map.png",
            ]
        )
        == 0
    )
    text = (tmp_path / "l.txt").read_text()
    assert "alpha_rho = 0: light layer 1:1 (1:10 fails); heavy layer 1:1 (10:1 fails)" in text
    assert "alpha_rho = 0.8:" in text and (tmp_path / "map.png").stat().st_size > 10000


@pytest.mark.parametrize(
    "scene, rho0, p_bound, rho_bound",
    [
        # measured (n = 200, alpha_rho = 0.4): worst headline plateau at t = 0.2, 0.35
        ("hard-light-in-heavy", 0.01, 0.06, 0.055),  # p 4.5 %, rho 4.2 %
        ("hard-heavy-in-light", 100.0, 0.12, 0.055),  # p 9.9 %, rho 4.2 %
    ],
)
def test_omega_from_volumes_carries_density_ratio_100(scene, rho0, p_bound, rho_bound):
    """numerics.omega = volume (Omega of eq. 12 summed over volumes, not masses over rho_i):
    the 1:100 and 100:1 layers that stop with the paper's Omega run to the end, inside
    stated plateau bounds; 1:1000 still stops (docs/stability.md)."""
    paper = cached_run(scene, "n_per_length=200", f"materials.beta.rho0={rho0}")
    assert not paper.completed
    result = cached_run(
        scene, "n_per_length=200", f"materials.beta.rho0={rho0}", "numerics.omega=volume"
    )
    assert_stable(result)
    plateaus, _ = error_rows(result, [0.2, 0.35])
    assert len(plateaus) >= 1
    assert plateaus.p_mean_rel_error.max() <= p_bound
    assert plateaus.rho_mean_rel_error.max() <= rho_bound
    beyond = cached_run(
        "hard-light-in-heavy",
        "n_per_length=200",
        "materials.beta.rho0=0.001",
        "numerics.omega=volume",
    )
    assert_stops_clearly(beyond, ("particle order",))
