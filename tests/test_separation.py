"""Gaps that the exact solution does not have (`sphshock.sph.separation`, issue 27): two
blocks of one material drawn apart at u = -/+0.4 stay together in the exact solution (the
material holds p* = -0.33); the paper's scheme lets them fly apart, and the run must say so
in its file, in the error table, in the summary and in the stability classification."""

import pytest
import yaml

from sphshock.analysis.plateau_errors import error_table
from sphshock.cli import main
from sphshock.scene import load_scene, scene_from_dict
from sphshock.sph.output import run_dataset
from sphshock.sph.solver import run
from sphshock.studies.summary import run_record

APART = {
    "name": "apart",
    "materials": {"a": {"rho0": 1.0, "Ca": 1.0}},
    "layers": [
        {"material": "a", "x": [0.0, 0.5], "u": -0.4},
        {"material": "a", "x": [0.5, 1.0], "u": 0.4},
    ],
    "n_per_length": 200,
    "t_end": 0.1,
    "output_times": [0.05],
}


@pytest.fixture(scope="module")
def paper_apart():
    return run(scene_from_dict(APART), progress=False)


def test_blocks_flying_apart_are_flagged_everywhere(paper_apart):
    """The paper's scheme: the middle pair is beyond 4 h at the sample of t = 0.0333
    (measured), where the exact solution is material at p* = -0.33."""
    gaps = paper_apart.gaps.gaps
    assert paper_apart.completed and len(gaps) == 1
    assert gaps[0]["time"] < 0.04 and abs(gaps[0]["x"] - 0.5) < 0.01  # measured 0.0333, 0.4975
    ds = run_dataset(paper_apart)
    assert "beyond the kernel's reach" in ds.attrs["gaps"]
    assert list(ds.attrs["gap_times"]) == [gaps[0]["time"]]
    assert "where the exact solution has no gap" in error_table(ds).attrs["spurious_gap"]
    assert run_record(ds)["outcome"] == "separated"


def test_held_together_by_total_lagrangian_tension():
    scene = scene_from_dict(
        {**APART, "numerics": {"scheme": "riemann", "tension": "total_lagrangian"}}
    )
    result = run(scene, progress=False)
    assert result.completed and not result.gaps.gaps
    assert run_record(run_dataset(result))["outcome"] == "completed"


def test_a_gap_the_exact_solution_has_is_no_failure():
    """An unbonded contact (push) carries no tension: the blocks part at once, in the exact
    solution too. And the gap layout: two free surfaces 0.2 apart that meet and stay in
    contact in compression; its gap at the start and while it closes is the exact one's."""
    scene = scene_from_dict(
        {
            **APART,
            "numerics": {"scheme": "riemann", "tension": "total_lagrangian", "contact": "push"},
        }
    )
    result = run(scene, progress=False)
    state = result.states[-1]
    assert state["x"][100] - state["x"][99] > 0.05  # apart: 0.08 at t = 0.1
    ds = run_dataset(result)
    assert result.completed and len(result.gaps.gaps) == 1
    assert error_table(ds).attrs["spurious_gap"] == ""
    assert run_record(ds)["outcome"] == "completed"
    result = run(load_scene("hard-gap-collision"), progress=False)
    assert result.completed and not result.gaps.gaps


def test_run_and_errors_say_so_on_the_command_line(tmp_path, capsys):
    scene, out = tmp_path / "apart.yaml", tmp_path / "apart.nc"
    scene.write_text(yaml.safe_dump(APART))
    assert main(["run", str(scene), "--out", str(out), "--quiet"]) == 0
    assert "beyond the kernel's reach" in capsys.readouterr().err
    assert main(["--quiet", "errors", str(out)]) == 0
    assert "where the exact solution has no gap" in capsys.readouterr().err
