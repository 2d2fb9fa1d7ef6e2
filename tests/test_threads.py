"""The pair passes on two threads (`solver.run(threads=2)`, `sphshock run --threads 2`)."""

import numba
import numpy as np

from sphshock.scene import Numerics, load_scene
from sphshock.sph import solver
from sphshock.sph.solver import evaluate_rates, kernel_threads, run
from tests.test_kernels import plan, random_state


def test_two_threads_give_the_one_thread_rates_to_round_off():
    """Every scheme and form on a random state (the parts split at about half the pairs):
    Omega and the rates of two threads equal one thread's."""
    x, u, rho, mass, rho0, Ca = random_state(n=400, seed=7, layered=True)
    for numerics, form in (
        (Numerics(kappa=4.0, alpha_rho=0.4), "paper"),
        (Numerics(kappa=4.0, alpha_rho=0.4), "delta"),
        (Numerics(kappa=4.0, alpha_rho=1.0, scheme="riemann", omega="volume"), "paper"),
    ):
        effects = plan(form=form)
        one = evaluate_rates(x, u, rho, mass, rho0, Ca, numerics, effects, threads=1)
        two = evaluate_rates(x, u, rho, mass, rho0, Ca, numerics, effects, threads=2)
        for a, b in zip(one, two):
            error = np.abs(a - b).max() / np.abs(a).max()
            # measured at most 2.2e-16
            assert error <= 1e-15, (numerics.scheme, form, error)


def test_a_run_on_two_threads_equals_the_one_thread_run(monkeypatch):
    """zisis2013 at n_l = 400 to t = 0.05 (about 500 steps), the threshold lowered so that
    two threads are used: the states agree to round-off."""
    monkeypatch.setattr(solver, "PARALLEL_MIN_PARTICLES", 100)
    scene = load_scene("zisis2013", ["n_per_length=400", "t_end=0.05", "output_times=[]"])
    one = run(scene, progress=False, threads=1)
    two = run(scene, progress=False, threads=2)
    assert one.steps == two.steps
    for key in ("x", "u", "rho"):
        a, b = one.states[-1][key], two.states[-1][key]
        # measured 2.2e-16 (rho, relative to its largest value)
        assert np.abs(a - b).max() <= 1e-12 * np.abs(a).max(), key


def test_threads_are_used_only_for_big_runs_and_as_given():
    limit = solver.PARALLEL_MIN_PARTICLES
    assert kernel_threads(limit - 1, 2) == 1
    assert kernel_threads(10 * limit, 1) == 1
    numba.set_num_threads(1)
    assert kernel_threads(10 * limit, 2) == 1  # no more than numba's threads
    numba.set_num_threads(numba.config.NUMBA_NUM_THREADS)
    if numba.config.NUMBA_NUM_THREADS >= 2:
        assert kernel_threads(limit, 2) == 2


def test_workqueue_layer_falls_back_to_one_thread(monkeypatch):
    monkeypatch.setattr(solver, "_threading_layer", lambda: "workqueue")
    assert kernel_threads(10 * solver.PARALLEL_MIN_PARTICLES, 2) == 1
