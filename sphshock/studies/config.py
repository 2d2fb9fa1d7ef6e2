"""The workflow config: checked against its schema (``config.schema.yaml`` beside this
module), with the schema's defaults filled in. The schema is the one place that holds
the defaults; the workflow validates with it too."""

from __future__ import annotations

import copy
import functools
from pathlib import Path

import jsonschema
import yaml

from sphshock import yamlio
from sphshock.checks import InputError

SCHEMA_PATH = Path(__file__).with_name("config.schema.yaml")


class StudyError(InputError):
    """A config that cannot be expanded into runnable cases, with the reasons."""


@functools.cache
def _validator_class():
    schema = yamlio.load(SCHEMA_PATH.read_text())
    base = jsonschema.validators.validator_for(schema)
    check_properties = base.VALIDATORS["properties"]

    def fill_defaults(validator, properties, instance, subschema):
        # the recipe of jsonschema's FAQ: a missing property gets its schema default
        if validator.is_type(instance, "object"):
            for name, spec in properties.items():
                if "default" in spec:
                    instance.setdefault(name, copy.deepcopy(spec["default"]))
        yield from check_properties(validator, properties, instance, subschema)

    return jsonschema.validators.extend(base, {"properties": fill_defaults}), schema


def validated(config: dict) -> dict:
    """A copy of `config` with the schema's defaults filled in, or `StudyError` naming the
    first key that breaks the schema (validating twice gives the same dict)."""
    cls, schema = _validator_class()
    # a config Snakemake read (YAML 1.1) holds "4e-4" as text: the number sphshock reads
    config = yamlio.numbers_in(copy.deepcopy(config))
    error = jsonschema.exceptions.best_match(cls(schema).iter_errors(config))
    if error is not None:
        where = ".".join(str(p) for p in error.absolute_path) or "(top level)"
        message = error.message
        if error.validator == "additionalProperties" and "properties" in error.schema:
            message += f"; the keys allowed here: {', '.join(error.schema['properties'])}"
        raise StudyError(f"{where}: {message}")
    return config


def _read(path: Path) -> dict:
    try:
        data = yamlio.load(path.read_text())
    except (OSError, yaml.YAMLError) as err:
        raise StudyError(f"{path}: cannot read the config: {err}".replace("\n", " ")) from None
    if not isinstance(data, dict):
        raise StudyError(f"{path}: a config holds a mapping (t_end:, layouts:, grids:, ...)")
    return data


def merged(config: dict, overwrite: dict) -> dict:
    """A copy of `config` updated by `overwrite` as Snakemake updates a config: mappings
    merged key by key (a key new to a mapping goes last), any other value replaced."""
    out = copy.deepcopy(config)
    for key, value in overwrite.items():
        if isinstance(value, dict):
            base = out.get(key)
            out[key] = merged(base if isinstance(base, dict) else {}, value)
        else:
            out[key] = copy.deepcopy(value)
    return out


def load_config(path: str | Path, *more: str | Path, settings=()) -> dict:
    """A config file, validated (see `validated`). With `more` files, the config Snakemake
    makes of the Snakefile's ``configfile:`` `path` and ``--configfile`` `more` (in that
    order): those merged, updated by `path`, then by them again (so their keys come first),
    then ``KEY=VALUE`` `settings` (a top-level key and its value as YAML: what
    ``--config`` on Snakemake's command line gave)."""
    paths = [Path(p) for p in (path, *more)]
    data = _read(paths[0])
    if more:
        overwrite = {}
        for p in paths[1:]:
            overwrite = merged(overwrite, _read(p))
        data = merged(merged(overwrite, data), overwrite)
    for setting in settings:
        key, sep, text = setting.partition("=")
        if not sep or not key:
            raise StudyError(f"--config {setting!r}: give KEY=VALUE (the value as YAML)")
        try:
            data[key] = yamlio.load(text)
        except yaml.YAMLError as err:
            raise StudyError(f"--config {key}: {err}".replace("\n", " ")) from None
    try:
        return validated(data)
    except StudyError as err:
        raise StudyError(f"{', '.join(map(str, paths))}: {err}") from None


def config_arguments(config: dict, files) -> list[str]:
    """What `load_config` needs to rebuild the (validated) `config`: the config `files` (the
    Snakefile's first, then the command line's), then ``--config KEY=VALUE`` (the value as
    YAML) for each top-level key the files do not give as `config` has it, in the same
    order too (the order of the layouts and variants is the order of the tables)."""
    from .base import yaml_value

    rebuilt = load_config(*files) if files else {}
    words = [str(f) for f in files]
    for key, value in config.items():
        if key not in rebuilt or yaml_value(rebuilt[key]) != yaml_value(value):
            words += ["--config", f"{key}={yaml_value(value)}"]
    return words
