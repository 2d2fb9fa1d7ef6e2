"""The Numba kernels of the SPH solver: the named state, pairs, the schemes' rates, the loop.

- `state`: the named groups of arrays the kernels share, and the compile-time switches;
- `pairs`: the Gaussian kernel (17), the pair list and its exponentials, Omega (12);
- `paper`: the rates of the paper's scheme, (13), (14), (22), (23) and its variants;
- `riemann`: the rates of the `riemann` scheme (docs/scheme.md), barotropic or with the
  internal-energy equation and its compatible update;
- `spacing`: the density relaxed to the particle spacing;
- `lagrangian`: total-Lagrangian SPH with contacts between bodies (numerics.tension);
- `step`: the one leapfrog loop and its hooks (predict, rates, step length, kick), the
  stability guard.

Numba's cache checks only the source of the module that defines a cached function, not
the modules its callees live in: an edit of `riemann.py` would leave the cached `advance`
of `step.py` stale. So these modules are compiled into a cache directory named after a
digest of all of them (under NUMBA_CACHE_DIR if set, else this package's __pycache__):
an edit of any one gives every kernel a fresh cache. The equations of state the kernels
call (`sphshock/thermo/eos.py`) are in the digest too.
"""

from pathlib import Path

from numba.core import config as _numba_config

from sphshock import numba_cache

numba_cache.install()  # cache saves safe across processes, before any kernel is compiled


def sources() -> list[Path]:
    """The sources of every module of this package, and the EoS its kernels call."""
    here = Path(__file__).parent
    return [*sorted(here.glob("*.py")), here.parents[1] / "thermo" / "eos.py"]


_user_cache_dir = _numba_config.CACHE_DIR
_numba_config.CACHE_DIR = numba_cache.digest_cache_dir(  # read when each function is defined
    "kernels", sources(), Path(__file__).parent / "__pycache__"
)
try:
    from . import state  # noqa: E402
    from .pairs import build_pairs, exp_neg, gaussian  # noqa: E402
    from .state import OFF, ON, SWITCHES  # noqa: E402
    from .step import (  # noqa: E402
        STATUS_H,
        STATUS_NAMES,
        STATUS_NONFINITE,
        STATUS_OK,
        STATUS_ORDER,
        STATUS_PAIRS_FULL,
        STATUS_RHO,
        advance,
        check_particle,
        rates,
        state_is_valid,
        step_length,
    )
finally:
    _numba_config.CACHE_DIR = _user_cache_dir

__all__ = [
    "OFF",
    "ON",
    "STATUS_H",
    "STATUS_NAMES",
    "STATUS_NONFINITE",
    "STATUS_OK",
    "STATUS_ORDER",
    "STATUS_PAIRS_FULL",
    "STATUS_RHO",
    "SWITCHES",
    "advance",
    "build_pairs",
    "check_particle",
    "exp_neg",
    "gaussian",
    "rates",
    "state",
    "state_is_valid",
    "step_length",
]
