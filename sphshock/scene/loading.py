"""Scenes from files: the built-in scenes, YAML files, `--set` overrides.

Built-in scenes are the YAML files in ``sphshock/scene/builtin/``; any other scene is a
path. A scene's mapping, with its overrides (dotted keys, ``numerics.alpha_rho=0.1``)
applied, is validated as a `Scene`; all problems of a scene are reported together in one
`SceneError`, each as one line naming the field and the fix.
"""

from __future__ import annotations

import copy
import warnings
from importlib import resources
from pathlib import Path

import yaml
from pydantic import ValidationError

from .. import yamlio
from ..checks import InputError
from .model import LATTICE_TOL, Scene

BUILTIN_DIR = resources.files(__package__) / "builtin"


class SceneError(InputError):
    """A scene (or an override of it) that cannot be run, with the reasons."""


def builtin_names() -> list[str]:
    return sorted(p.name[:-5] for p in BUILTIN_DIR.iterdir() if p.name.endswith(".yaml"))


def builtin_scenes() -> dict[str, str]:
    """Built-in scene names and their one-line descriptions."""
    return {
        name: _read_yaml(BUILTIN_DIR / f"{name}.yaml", name).get("description", "")
        for name in builtin_names()
    }


def load_scene(name_or_path: str | Path, overrides: list[str] | dict | None = None) -> Scene:
    """Load a built-in scene by name or a YAML file by path, apply overrides, validate.

    `overrides` is a list of ``key=value`` strings (dotted keys, list indices as
    numbers, values in YAML: ``numerics.alpha_rho=0.1``, ``layers.1.x=[0.5,0.8]``)
    or a dict of dotted keys to values.
    """
    return scene_from_dict(read_scene_data(name_or_path), overrides, str(name_or_path))


def read_scene_data(name_or_path: str | Path) -> dict:
    """The mapping of a built-in scene or a YAML file as written, not yet validated (the
    defaults of its scheme not yet filled in)."""
    source = str(name_or_path)
    path = Path(source)
    if source in builtin_names() and not path.exists():
        return _read_yaml(BUILTIN_DIR / f"{source}.yaml", source)
    if path.exists():
        return _read_yaml(path, source)
    raise SceneError(
        f"scene {source!r}: no such built-in scene or file; built-in scenes: "
        f"{', '.join(builtin_names())}"
    )


def scene_from_dict(
    data: dict,
    overrides: list[str] | dict | None = None,
    source: str = "scene",
    off_lattice: str = "warn",
) -> Scene:
    """The validated scene of a mapping with overrides applied. A layer edge off the
    particle lattice is rounded onto it with a warning (`off_lattice` "warn"), or is a
    SceneError ("error"), or passes silently ("ignore"): chosen here, not by changing the
    process's warning filters, which threads of one process share."""
    data = copy.deepcopy(data)
    for key, value in _parse_overrides(overrides, source):
        _set_dotted(data, key, value, source)
    try:
        scene = Scene.model_validate(data)
    except ValidationError as err:
        raise SceneError(_format_validation_error(err, source)) from None
    if off_lattice != "ignore":
        _warn_off_lattice(scene, source, error=off_lattice == "error")
    return scene


def _read_yaml(path, source: str) -> dict:
    try:
        data = yamlio.load(
            Path(path).read_text() if isinstance(path, (str, Path)) else path.read_text()
        )
    except yaml.YAMLError as err:
        raise SceneError(f"scene {source!r}: not valid YAML: {err}".replace("\n", " ")) from None
    except UnicodeDecodeError:
        raise SceneError(
            f"scene {source!r}: not a text file (not UTF-8); give a YAML scene file"
        ) from None
    except IsADirectoryError:
        raise SceneError(f"scene {source!r}: is a directory; give a YAML scene file") from None
    except OSError as err:
        raise SceneError(f"scene {source!r}: cannot be read ({err.strerror})") from None
    if not isinstance(data, dict):
        raise SceneError(
            f"scene {source!r}: the file must hold a mapping (name:, materials:, layers:, ...)"
        )
    return data


def _parse_overrides(overrides, source):
    if not overrides:
        return []
    if isinstance(overrides, dict):
        return list(overrides.items())
    pairs = []
    for item in overrides:
        key, sep, text = item.partition("=")
        if not sep or not key:
            raise SceneError(
                f"scene {source!r}: override {item!r} must look like key=value, "
                "e.g. numerics.alpha_rho=0.1"
            )
        try:
            value = yamlio.load(text)
        except yaml.YAMLError:
            raise SceneError(
                f"scene {source!r}: override {item!r}: the value is not valid YAML"
            ) from None
        pairs.append((key.strip(), value))
    return pairs


def _set_dotted(data: dict, key: str, value, source: str) -> None:
    parts = key.split(".")
    node = data
    for depth, part in enumerate(parts):
        last = depth == len(parts) - 1
        where = ".".join(parts[: depth + 1])
        if isinstance(node, list):
            if not part.lstrip("-").isdigit() or not -len(node) <= int(part) < len(node):
                raise SceneError(
                    f"scene {source!r}: override {key}: {where} is not an index of a "
                    f"list of {len(node)}"
                )
            part = int(part)
        elif not isinstance(node, dict):
            raise SceneError(
                f"scene {source!r}: override {key}: {'.'.join(parts[:depth])} "
                "holds a value, not a mapping"
            )
        if last:
            node[part] = value
        else:
            if isinstance(node, dict) and part not in node:
                node[part] = {}
            node = node[part]


def _format_validation_error(err: ValidationError, source: str) -> str:
    lines = []
    for item in err.errors():
        field = ".".join(str(p) for p in item["loc"])
        message = item["msg"].removeprefix("Value error, ")
        if item["type"] == "extra_forbidden":
            message = "unknown key; check its spelling (see the built-in scenes for the keys)"
        if field:
            lines.append(f"{field}: {message}")
        else:
            lines.extend(message.split("; "))
    return f"scene {source!r}: " + "; ".join(lines)


def _warn_off_lattice(scene: Scene, source: str, error: bool = False) -> None:
    n = scene.n_per_length
    for k, layer in enumerate(scene.layers):
        for edge in layer.x:
            if abs(edge * n - round(edge * n)) > LATTICE_TOL * max(1.0, abs(edge * n)):
                message = (
                    f"scene {source!r}: layers.{k}.x edge {edge} is not on the particle "
                    f"lattice 1/{n}; it is rounded to {round(edge * n) / n:g}"
                )
                if error:
                    raise SceneError(message)
                warnings.warn(message, stacklevel=3)
