"""Scenes: what one simulation is, read, checked and overridden before any work starts.

* `model` - `Scene` and its parts (`Layer`, `Numerics`, `Effects`), the schemes and their
  defaults, the derived quantities of a layout (sound speeds, the CFL limit, interfaces);
* `loading` - the built-in scenes (`builtin/*.yaml`), YAML files, `--set` overrides, and
  `SceneError`, which reports every problem of a scene together;
* `materials` - one entry of ``materials:`` (`Material`, per equation of state) and the
  scene's `Units`;
* `quantities` - library materials and quantities with units, resolved before validation.

Layer 0: imports nothing of the package but `checks` and `thermo`. The names other modules
use are re-exported here (``from sphshock.scene import Scene, load_scene``).
"""

from .loading import (
    SceneError,
    builtin_names,
    builtin_scenes,
    load_scene,
    read_scene_data,
    scene_from_dict,
)
from .materials import Material, Units
from .model import (
    CONTACTS,
    DEFAULT_SCHEME,
    MASS_FLUX_FORMS,
    SCHEME_DEFAULTS,
    SCHEMES,
    TENSIONS,
    Effects,
    Layer,
    Numerics,
    Scene,
)

__all__ = [
    "CONTACTS",
    "DEFAULT_SCHEME",
    "MASS_FLUX_FORMS",
    "SCHEME_DEFAULTS",
    "SCHEMES",
    "TENSIONS",
    "Effects",
    "Layer",
    "Material",
    "Numerics",
    "Scene",
    "SceneError",
    "Units",
    "builtin_names",
    "builtin_scenes",
    "load_scene",
    "read_scene_data",
    "scene_from_dict",
]
