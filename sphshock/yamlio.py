"""YAML as the package reads it: every number that Python's ``float()`` reads is a number.

YAML 1.1 (PyYAML's `SafeLoader`) reads a float only with a dot (``1.0e-4``): ``4e-4``,
``5E-1`` or ``1e3`` are strings, and a scene or a ``--set`` value written so would reach
the unit parser as a quantity with a unit. `Loader` is `yaml.SafeLoader` with one more
implicit resolver: a plain (unquoted) scalar that Python's ``float()`` reads (``4e-4``,
``+1E3``, ``1_000.5``, ``inf``, ``nan``) is a float. What SafeLoader reads already is read
as before (``400`` an int, ``1.0e-4`` a float, ``on`` a bool); a quoted scalar stays text;
"2 km/s" stays text. Every YAML read of the package goes through `load`.

Snakemake reads the workflow's config files itself (with YAML 1.1): `numbers_in` gives
such a mapping the numbers this loader would have read (`sphshock.studies.config.validated`
applies it).
"""

from __future__ import annotations

import re

import yaml

# Python's float() grammar (the digits with single underscores between them, a fraction,
# an exponent; or inf, infinity, nan), for a plain scalar (YAML strips the blanks around it)
_DIGITS = r"[0-9](?:_?[0-9])*"
FLOAT_TEXT = re.compile(
    rf"""^[-+]?(?:
        (?:{_DIGITS}(?:\.(?:{_DIGITS})?)?|\.{_DIGITS})(?:[eE][-+]?{_DIGITS})?
        |(?:inf|infinity|nan)
    )$""",
    re.X | re.I,
)


class Loader(yaml.SafeLoader):
    """`yaml.SafeLoader` that reads every form of ``float()`` (see the module)."""


# after SafeLoader's own resolvers: an int stays an int, a bool a bool
Loader.add_implicit_resolver("tag:yaml.org,2002:float", FLOAT_TEXT, list("-+.0123456789iInN"))


def load(text):
    """The data of YAML `text` (a string or a file), read by `Loader`."""
    return yaml.load(text, Loader=Loader)  # noqa: S506 (a SafeLoader)


def numbers_in(data):
    """`data` (mappings, lists, scalars) with each string that `Loader` would have read as a
    float, as that float (for data read by another YAML 1.1 loader: Snakemake's config)."""
    if isinstance(data, dict):
        return type(data)((key, numbers_in(value)) for key, value in data.items())
    if isinstance(data, list):
        return [numbers_in(value) for value in data]
    if isinstance(data, str) and FLOAT_TEXT.match(data.strip()):
        return load(data.strip())
    return data
