"""The one study interface (sphshock.studies.base, .registry), the case tables written by
`sphshock cases --out`, the config handed to it, and `sphshock accuracy timed-run`."""

import copy
from pathlib import Path

import pandas as pd
import pytest
import yaml

from sphshock.cli import main
from sphshock.cli_parser import STUDY_NAMES
from sphshock.io import read_netcdf
from sphshock.sources import verb_files
from sphshock.studies.base import StudyBase
from sphshock.studies.config import StudyError, config_arguments, load_config, merged
from sphshock.studies.impact import ImpactStudy
from sphshock.studies.registry import STUDIES, configured_studies, study_named

ROOT = Path(__file__).resolve().parents[1]
CONFIGS = [ROOT / "config" / "config.yaml", ROOT / "config" / "test.yaml"]
# written by the study itself before the case tables had a verb
SHARED = ("set_arguments", "case_arguments", "case_records", "case_digest", "write_case_table")


@pytest.fixture(scope="module")
def config():
    return load_config(*CONFIGS)


@pytest.fixture(scope="module")
def studies():
    """Every study of the shipped config (config/test.yaml has no impact block)."""
    return configured_studies(load_config(CONFIGS[0]), ROOT)


def test_every_study_is_one_interface_reached_by_name(studies):
    assert tuple(STUDIES) == STUDY_NAMES  # the choices of `sphshock cases --study`
    assert set(studies) == set(STUDIES)  # the shipped config has every block
    for name, study in studies.items():
        assert isinstance(study, StudyBase) and study.name == name
        case = study.cases[0]
        assert study.case_from_wildcards({a: str(getattr(case, a)) for a in study.axes}) == case
        assert study.case_arguments(case)[:2] == [
            "--case",
            f"{study.axes[0]}={study.axes and getattr(case, study.axes[0])}",
        ]
        assert study.set_arguments(case) and study.runtime_minutes(case) > 0
        assert study.memory_mb(case) > 0 and study.summary_verb
        assert len(study.case_records()) == len(study.cases)
    # the plate impacts no longer copy the shared behaviour
    assert not any(name in vars(ImpactStudy) for name in SHARED)


def test_a_study_without_its_block_is_refused(config):
    with pytest.raises(StudyError, match="impact"):
        study_named("impact", {**config, "impact": None})
    with pytest.raises(StudyError, match="no study"):
        study_named("nonesuch", config)


def test_configs_merge_as_snakemake_merges_them(config):
    assert merged({"a": {"b": 1, "c": [1]}, "d": 1}, {"a": {"c": [2]}, "d": 2}) == {
        "a": {"b": 1, "c": [2]},
        "d": 2,
    }
    assert config["t_end"] == 0.2 and "sandwich" in config["layouts"]  # test over default
    assert config_arguments(config, CONFIGS) == [str(p) for p in CONFIGS]
    changed = {**copy.deepcopy(config), "t_end": 1e-05}
    words = config_arguments(changed, CONFIGS)
    assert words[len(CONFIGS) :] == ["--config", "t_end=1.0e-05"]
    assert load_config(*CONFIGS, settings=[words[-1]]) == changed


@pytest.mark.parametrize(
    "name, extra",
    [("sweep", []), ("sweep", ["--layout", "stack"]), ("impact", []), ("accuracy", [])],
)
def test_cases_verb_writes_the_study_s_case_table(studies, tmp_path, monkeypatch, name, extra):
    monkeypatch.chdir(ROOT)
    out = tmp_path / "cases.tsv"
    log = tmp_path / "cases.log"
    argv = ["--log", str(log), "cases", str(CONFIGS[0]), "--study", name, *extra]
    assert main([*argv, "--out", str(out)]) == 0
    study = studies[name]
    layout = extra[1] if extra else None
    study.write_case_table(tmp_path / "direct.tsv", layout=layout)
    assert out.read_bytes() == (tmp_path / "direct.tsv").read_bytes()
    count = len(study.case_records(layout))
    assert f"{count} {study.table_what} -> {out}" in log.read_text()


def test_cases_verb_writes_the_effect_table(studies, tmp_path, monkeypatch):
    monkeypatch.chdir(ROOT)
    out = tmp_path / "effects.tsv"
    argv = ["cases", str(CONFIGS[0]), "--study", "accuracy", "--effects", "--out", str(out)]
    assert main(argv) == 0
    studies["accuracy"].write_effect_table(tmp_path / "direct.tsv")
    assert out.read_bytes() == (tmp_path / "direct.tsv").read_bytes()
    assert main(["cases", str(CONFIGS[0]), "--effects", "--out", str(out)]) == 2


def test_accuracy_digest_covers_the_runs_it_times():
    assert set(verb_files("run")) <= set(verb_files("accuracy"))


def test_timed_run_keeps_one_run_of_the_repeats(tmp_path):
    out = tmp_path / "kept.nc"
    sets = ["--set", "n_per_length=50", "--set", "t_end=0.05", "--set", "output_times=[0.05]"]
    argv = ["accuracy", "timed-run", "sod", *sets, "--repeats", "2", "--out", str(out)]
    assert main(argv) == 0
    ds = read_netcdf(out)
    assert ds.attrs["timing_repeats"] == 2
    assert not Path(f"{out}.runs").exists()
    assert main(["accuracy", "timed-run", "sod", "--repeats", "0", "--out", str(out)]) == 2


def test_case_table_reads_back_as_the_summary_reads_it(studies, tmp_path):
    from sphshock.studies.summary import read_case_table

    path = studies["sweep"].write_case_table(tmp_path / "cases.tsv")
    table = read_case_table(path)
    assert len(table) == len(studies["sweep"].cases)
    assert isinstance(pd.read_csv(path, sep="\t"), pd.DataFrame)
    assert yaml.safe_load(table["overrides"].iloc[0])


def test_case_digest_follows_the_cases(config):
    """The case tables' Snakemake param: equal for equal cases, changed with the grid (a
    constant digest would never rewrite a table whose cases changed)."""
    from sphshock.studies.grid import Study

    same = Study(copy.deepcopy(config))
    assert Study(config).case_digest() == same.case_digest()
    fewer = copy.deepcopy(config)
    fewer["grids"][0]["alpha_rho"] = fewer["grids"][0]["alpha_rho"][:1]
    assert Study(fewer).case_digest() != same.case_digest()
