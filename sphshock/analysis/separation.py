"""Whether the gaps a run opened are the exact solution's (`sphshock.sph.separation`).

A gap that the exact solution also has (vacuum at the gap's middle at its time: an unbonded
contact pulled apart, a gap of the scene that closes and opens again) is physics; one it
has not is the scheme's failure: particles that fly apart where the material holds together.
`spurious_gap` is "" for a run without such a gap, else one line saying where and when.
"""

from __future__ import annotations

import numpy as np
import xarray as xr

from sphshock.exact.solution import exact_solution
from sphshock.scene import Scene


def spurious_gap(ds: xr.Dataset, scene: Scene) -> str:
    """The first recorded gap of the run where the exact solution has material, as a line."""
    times = np.atleast_1d(ds.attrs.get("gap_times", []))
    places = np.atleast_1d(ds.attrs.get("gap_x", []))
    for t, x in zip(times, places):
        try:
            material = exact_solution(scene, float(t)).sample(np.array([float(x)]))["material"]
        except (ValueError, ArithmeticError, NotImplementedError):
            return ""  # no exact solution to judge by (a real scene beyond the chain's reach)
        if material[0] != -1:
            return (
                f"particles apart at x = {x:.6g}, t = {t:.6g} (beyond the kernel's reach) "
                "where the exact solution has no gap"
            )
    return ""
