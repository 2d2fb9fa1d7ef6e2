"""The one interface of a study, and what every study shares.

A study is a config block expanded into cases; each case is one `sphshock run` of a base
scene with overrides, at a path named by its axes. Every study (the sweep
`sphshock.studies.grid.Study`, the accuracy study, the stability map, the interface
treatments, the plate impacts; `sphshock.studies.registry` names them) is a `StudyBase`:

- **expansion**: ``cases`` (in the order of the config), ``case_from_wildcards`` (the case
  a path names, refusing a value not written as Python prints it), ``select``;
- **scenes**: ``scene_source`` and ``case_scene_source`` (the base scene, a built-in name
  or a path), ``scene_digest`` (a fingerprint of the base scene: the runs' Snakemake
  param), ``overrides`` (the case's dotted scene keys), ``scene`` (the validated scene)
  and ``check_scenes`` (every scene built before any job starts);
- **runs**: ``set_arguments`` and ``case_arguments`` (the ``--set`` and ``--case``
  arguments of `sphshock run`), ``runtime_minutes`` and ``memory_mb`` (the scheduler's
  requests);
- **the case table**: ``case_records`` (one record per case: ``case_columns``, the scene,
  the paths and the overrides), ``case_digest`` and ``write_case_table`` (what
  `sphshock cases --study NAME --out TABLE` writes);
- **summary and figures**: ``summary_verb`` and ``summary_options`` (the `sphshock` verb
  that summarises the study's runs, and its options from the config), ``figure_verb``
  and ``figure_options`` (the verb that draws it); the workflow's rules call them.

A subclass gives the case type (a dataclass with `CasePaths`), ``name``, ``section`` and
the methods marked as its own below. This module never imports Snakemake.
"""

from __future__ import annotations

import hashlib
import json
import math
import shlex
from pathlib import Path
from typing import ClassVar

from sphshock.scene import SceneError, read_scene_data

from .config import StudyError

# --- values, paths and tables ---------------------------------------------------------------


def format_value(value) -> str:
    """A grid value as it appears in a path: floats and ints as Python prints them."""
    if isinstance(value, bool):
        raise TypeError(f"{value!r}: a grid value cannot be a boolean")
    if isinstance(value, float):
        return repr(value)
    return str(value)


def yaml_value(value) -> str:
    """A value written so that YAML (as `sphshock run --set` parses it) reads it back.

    JSON is nearly YAML, except that PyYAML reads ``1e-05`` (no dot) as a string;
    such floats are written ``1.0e-05``.
    """
    if value is None:
        return "null"
    if isinstance(value, bool):
        return "true" if value else "false"
    if isinstance(value, float):
        if not math.isfinite(value):
            raise StudyError(f"{value!r}: not a finite number")
        text = repr(value)
        if "e" in text and "." not in text.split("e")[0]:
            mantissa, exponent = text.split("e")
            text = f"{mantissa}.0e{exponent}"
        return text
    if isinstance(value, int):
        return str(value)
    if isinstance(value, str):
        return json.dumps(value)
    if isinstance(value, (list, tuple)):
        return "[" + ", ".join(yaml_value(v) for v in value) + "]"
    if isinstance(value, dict):
        return (
            "{"
            + ", ".join(f"{json.dumps(str(k))}: {yaml_value(v)}" for k, v in value.items())
            + "}"
        )
    raise StudyError(f"{value!r}: cannot be written as a scene override")


def override_arguments(overrides: dict) -> list[str]:
    """``--set KEY=VALUE`` arguments of `sphshock run` for scene overrides (not quoted)."""
    return [
        arg for key, value in overrides.items() for arg in ("--set", f"{key}={yaml_value(value)}")
    ]


def digest(records) -> str:
    """A short fingerprint of JSON-able records (a Snakemake param that changes when, and
    only when, the records do)."""
    return hashlib.sha256(json.dumps(records, sort_keys=True).encode()).hexdigest()[:16]


def write_table(
    records: list[dict],
    path: str | Path,
    log: str | Path | None = None,
    what: str = "rows",
    columns: list[str] | None = None,
) -> Path:
    """Records as a tab-separated table, written atomically; `log` gets a line saying how
    many `what` it holds."""
    import pandas as pd

    from sphshock.io import write_csv

    write_csv(pd.DataFrame(records, columns=columns), path, sep="\t")
    if log:
        Path(log).parent.mkdir(parents=True, exist_ok=True)
        Path(log).write_text(f"{len(records)} {what} -> {path}\n")
    return Path(path)


def option_words(*pairs) -> list[str]:
    """The words of ``(option, value)`` pairs on a command line: ``--option VALUE`` each, the
    value as text (a list value: one word per item)."""
    words = []
    for option, value in pairs:
        values = value if isinstance(value, (list, tuple)) else [value]
        words += [option, *map(str, values)]
    return words


def axes_pattern(axes, directory: str, suffix: str) -> str:
    """The wildcard pattern of a case's path over `axes`, e.g. for a Snakemake output."""
    return f"{directory}/" + "/".join(f"{axis}~{{{axis}}}" for axis in axes) + suffix


class CasePaths:
    """The paths of a case (a frozen dataclass over `axes`): ``axis~value/...`` under the
    study's run, log and benchmark directories."""

    axes: ClassVar[tuple[str, ...]] = ()
    run_dir: ClassVar[str] = ""
    log_dir: ClassVar[str] = ""
    benchmark_dir: ClassVar[str] = ""

    @property
    def stem(self) -> str:
        """The path naming the parameters, without directory or suffix."""
        return "/".join(f"{axis}~{format_value(getattr(self, axis))}" for axis in self.axes)

    @property
    def run_path(self) -> str:
        return f"{self.run_dir}/{self.stem}.nc"

    @property
    def log_path(self) -> str:
        return f"{self.log_dir}/{self.stem}.log"

    @property
    def benchmark_path(self) -> str:
        return f"{self.benchmark_dir}/{self.stem}.tsv"


def read_base_scene(workdir: Path, source: str, where: str) -> dict:
    """A base scene as written (what `sphshock run` reads): a path relative to `workdir`
    when there is such a file, else a built-in name; an error names the config key `where`."""
    path = workdir / source
    try:
        return read_scene_data(path if path.exists() else source)
    except SceneError as err:
        raise StudyError(f"{where}: {err}") from None


# --- the interface ------------------------------------------------------------------------------


class StudyBase:
    """The interface of a study (see the module's doc); shared behaviour is written here."""

    name: ClassVar[str] = ""  # the registry's name (`sphshock cases --study NAME`)
    section: ClassVar[str | None] = None  # the config block (None: the top-level grids)
    case_type: ClassVar[type] = CasePaths
    float_axes: ClassVar[tuple[str, ...]] = ()  # axes compared as floats by `select`
    table_what: ClassVar[str] = "cases"  # what a row of the case table is
    # where the study's `sphshock summarize` summary goes (None: it is summarised otherwise)
    summary_dir: ClassVar[str | None] = None
    summary_verb: ClassVar[tuple[str, ...]] = ("summarize",)
    figure_verb: ClassVar[tuple[str, ...]] = ()

    config: dict
    workdir: Path
    cases: list

    @classmethod
    def configured(cls, config: dict) -> bool:
        """Whether the config has this study (its block is set)."""
        return cls.section is None or bool(config.get(cls.section))

    @property
    def axes(self) -> tuple[str, ...]:
        return self.case_type.axes

    # --- each study's own ------------------------------------------------------------------
    def case_from_wildcards(self, wildcards):
        """The case a path names (a mapping, or Snakemake's wildcards, of axes to text)."""
        raise NotImplementedError

    def scene_source(self, layout: str | None = None) -> str:
        """The base scene (of a layout, where the study has several)."""
        raise NotImplementedError

    def case_scene_source(self, case) -> str:
        """The base scene a case runs: a built-in name or a path."""
        raise NotImplementedError

    def scene_digest(self, layout: str | None = None) -> str:
        """A fingerprint of the base scene (of a layout): a case reruns when it changes."""
        raise NotImplementedError

    def overrides(self, case) -> dict:
        """The scene overrides of a case, as dotted keys in the order they are applied."""
        raise NotImplementedError

    def scene(self, case):
        """The validated scene of a case, as `sphshock run` builds it."""
        raise NotImplementedError

    def check_scenes(self) -> None:
        """Build the scenes, so that a bad config stops the workflow before any job."""
        raise NotImplementedError

    def runtime_minutes(self, case) -> int:
        """The scheduler's wall-time request of a case's run."""
        raise NotImplementedError

    def memory_mb(self, case) -> int:
        """The scheduler's memory request of a case's run."""
        raise NotImplementedError

    def case_columns(self, case) -> dict:
        """The case's axes (and values derived from them) in its row of the case table."""
        raise NotImplementedError

    def summary_options(self) -> list[str]:
        """The options of `summary_verb` taken from the config."""
        return []

    def figure_options(self) -> list[str]:
        """The options of `figure_verb` taken from the config."""
        return []

    # --- shared ----------------------------------------------------------------------------
    def used_layouts(self) -> list[str]:
        """The layouts that have cases, in the order of the config (none: no layouts)."""
        used = {getattr(case, "layout", None) for case in self.cases}
        return [name for name in getattr(self, "layouts", {}) if name in used]

    def set_arguments(self, case) -> list[str]:
        """``--set KEY=VALUE`` arguments of `sphshock run` for a case (not shell-quoted)."""
        return override_arguments(self.overrides(case))

    def case_arguments(self, case) -> list[str]:
        """``--case AXIS=VALUE`` arguments of `sphshock run`: the case's axes, stored as
        scalar coordinates of its file (sphshock.sph.output)."""
        out = []
        for axis in self.axes:
            out += ["--case", f"{axis}={format_value(getattr(case, axis))}"]
        return out

    def shell_arguments(self, case) -> str:
        """The case's `--set` and `--case` arguments of `sphshock run`, shell-quoted."""
        return shlex.join(self.set_arguments(case) + self.case_arguments(case))

    def select(self, **values) -> list:
        """The cases whose axes equal the given values (a list value means any of them)."""

        def matches(case):
            for axis, want in values.items():
                options = want if isinstance(want, (list, tuple)) else [want]
                have = getattr(case, axis)
                if not any(have == (float(o) if axis in self.float_axes else o) for o in options):
                    return False
            return True

        return [case for case in self.cases if matches(case)]

    def case_records(self, layout: str | None = None) -> list[dict]:
        """One record per case (of one layout, if given): axes, scene, paths, overrides."""
        return [
            {
                **self.case_columns(case),
                "scene": self.case_scene_source(case),
                "run": case.run_path,
                "benchmark": case.benchmark_path,
                "log": case.log_path,
                "overrides": json.dumps(self.overrides(case)),
            }
            for case in self.cases
            if layout is None or case.layout == layout
        ]

    def case_digest(self, layout: str | None = None) -> str:
        """A short fingerprint of the case records (a Snakemake param: the table is rewritten
        when, and only when, its cases change)."""
        return digest(self.case_records(layout))

    def write_case_table(
        self, path: str | Path, log: str | Path | None = None, layout: str | None = None
    ) -> Path:
        """The cases (of one layout, if given) as a tab-separated table, one row per case,
        written atomically; `log` gets a line saying how many."""
        return write_table(self.case_records(layout), path, log, self.table_what)
