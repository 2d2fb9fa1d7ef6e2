"""Compile the kernels of the usual effect combinations once, before parallel jobs start."""

from __future__ import annotations

import itertools
import time
from pathlib import Path

import numba

from sphshock.io import write_flag
from sphshock.scene import Numerics

from .effects import EffectsPlan
from .solver import kernel_flags, warm_up


def warm_usual_kernels(out: str | Path | None = None, forms=("paper",)) -> dict:
    """Compile (or load) the kernels of the usual effect combinations, once.

    The 8 combinations of variable_h, viscosity and mass_flux (off, or on in each of
    `forms`; by default the paper's form) with the paper's Omega: compiling them (~15 s
    from a cold cache) before the simulations start means that the usual jobs only read
    the cache. The other treatments and numerics.omega = volume compile on first use
    (~2 s each). `solver.warm_up` holds a file lock while compiling, so concurrent jobs
    (or a warm-up and a job started by hand) never write the cache together.
    `out`, if given, is a flag file naming the variants (no timings: see `io.write_flag`).
    """
    timings = {}
    start = time.perf_counter()
    for variable_h, viscosity, form in itertools.product(
        (True, False), (True, False), (None, *forms)
    ):
        plan = EffectsPlan(
            variable_h, viscosity, form is not None, {}, mass_flux_form=form or "paper"
        )
        name = (
            f"variable_h={'on' if variable_h else 'off'},"
            f"viscosity={'on' if viscosity else 'off'},mass_flux={form or 'off'}"
        )
        timings[name] = warm_up(kernel_flags(plan, Numerics()))  # the default numerics
    if out:
        write_flag({"numba": numba.__version__, "variants": sorted(timings)}, out)
    return {"total_seconds": time.perf_counter() - start, "variants": timings}
