"""sphshock: SPH for shock loading of layered materials (Zisis & van der Linden 2013).

From Python (`sphshock.api`, loaded on first use: ``import sphshock`` stays light):

- ``open_run(path)``, ``open_runs("results/runs")``, ``open_summary()``: results, ready to
  ``.sel`` by any parameter;
- ``load_scene(name, **overrides)``, ``run_scene(scene)``: what ``sphshock run`` does;
- ``exact_dataset(scene, time)``, ``error_table(run)``: ``sphshock exact`` and ``errors``.
"""

import importlib

try:  # written at install by setuptools-scm, from git: "0.2.1.dev5+g2efd7d4"
    from ._version import __version__
except ImportError:  # a source tree that was never installed
    __version__ = "0.0.0+unknown"

# name -> the module that defines it; imported on first use (PEP 562), so that importing
# the package, or a simulation's modules, loads neither the API nor xarray
LAZY = dict.fromkeys(
    (
        "error_table",
        "exact_dataset",
        "load_scene",
        "open_run",
        "open_runs",
        "open_summary",
        "run_scene",
    ),
    "sphshock.api",
)
__all__ = ["__version__", *LAZY]


def __getattr__(name: str):
    if name in LAZY:
        return getattr(importlib.import_module(LAZY[name]), name)
    raise AttributeError(f"module {__name__!r} has no attribute {name!r}")


def __dir__():
    return sorted({*globals(), *LAZY})
