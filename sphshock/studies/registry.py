"""Every study by name: what `sphshock cases --study NAME` and the workflow reach them by.

Each is a `sphshock.studies.base.StudyBase`: ``sweep`` (the top-level grids,
`sphshock.studies.grid.Study`), ``stability`` (the stability map), ``treatments`` (the
interface treatments), ``accuracy`` (the accuracy-cost study) and ``impact`` (the plate
impacts); each but the sweep is its config block's, and exists only where the block is set.
A new study is a `StudyBase` subclass with its ``name`` added to `STUDIES`.
"""

from __future__ import annotations

from pathlib import Path

from .accuracy import AccuracyStudy
from .base import StudyBase
from .config import StudyError
from .grid import Study
from .impact import ImpactStudy
from .stability import StabilityStudy
from .treatments import TreatmentsStudy

STUDIES: dict[str, type[StudyBase]] = {
    cls.name: cls for cls in (Study, StabilityStudy, TreatmentsStudy, AccuracyStudy, ImpactStudy)
}


def study_named(name: str, config: dict, workdir: str | Path = ".") -> StudyBase:
    """The study `name` of a config; `StudyError` when the config does not have it."""
    try:
        cls = STUDIES[name]
    except KeyError:
        raise StudyError(f"no study {name!r}; the studies: {', '.join(STUDIES)}") from None
    if not cls.configured(config):
        raise StudyError(f"{cls.section}: the config has no {cls.section} block")
    return cls(config, workdir)


def configured_studies(config: dict, workdir: str | Path = ".") -> dict[str, StudyBase]:
    """The studies the config has, by name (the sweep always)."""
    return {name: cls(config, workdir) for name, cls in STUDIES.items() if cls.configured(config)}
