"""Compile the kernels of the usual effect combinations once, before parallel jobs start."""

from __future__ import annotations

import time
from pathlib import Path

import numba

from sphshock.io import write_flag
from sphshock.scene import SCHEMES, load_scene

from .effects import plan_effects
from .schemes import scheme_for
from .solver import warm_up


def warm_usual_kernels(out: str | Path | None = None) -> dict:
    """Compile (or load) the kernels of the usual effect combinations, once.

    The usual combinations are those of the paper's benchmark (zisis2013) under each scheme:
    nearly every case of the studies runs one of them. Compiling them (about 3 s each from
    a cold cache) before the simulations start means that those jobs only read the cache;
    a case of another combination compiles it on first use (about 3 s), holding the lock
    of `sphshock.numba_cache`, so jobs never write the cache together.
    The list is fixed, not taken from the grid: re-making the flag re-makes every run
    that depends on it. `out`, if given, is a flag file naming the variants (no timings:
    see `io.write_flag`).
    """
    timings = {}
    start = time.perf_counter()
    for scheme in SCHEMES:
        scene = load_scene("zisis2013", [f"numerics.scheme={scheme}"])
        variant = scheme_for(scene.numerics, plan_effects(scene))
        timings[variant.variant()] = warm_up(variant)
    if out:
        write_flag({"numba": numba.__version__, "variants": sorted(timings)}, out)
    return {"total_seconds": time.perf_counter() - start, "variants": timings}
