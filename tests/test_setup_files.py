"""The files a new user meets first (issue 29): the README's two set-up commands and the
locks they install, .ci/run doing the same, the README's scene and figure, CITATION.cff.

The locks: requirements.txt pins every package of a run and a sweep (pip's hash-checking
mode, which any hash turns on, refuses a lock that misses a dependency), and none of the
tools; requirements-dev.txt holds the same pins and the extras test, dev and docs.
"""

import re
import tomllib
from pathlib import Path

import pytest
import yaml

import sphshock

ROOT = Path(__file__).resolve().parents[1]
README = (ROOT / "README.md").read_text()
PROJECT = tomllib.loads((ROOT / "pyproject.toml").read_text())["project"]


def name_of(requirement: str) -> str:
    """The normalised distribution name of a requirement ("netCDF4>=1.6.5" -> "netcdf4")."""
    return re.sub(r"[-_.]+", "-", re.match(r"[A-Za-z0-9._-]+", requirement).group()).lower()


def lock(path: Path) -> dict[str, tuple[str, set[str]]]:
    """{name: (version, the packages it is there for)} of a pip-compile lock (its `# via`
    notes; "sphshock" for the package itself); each entry must be pinned and hashed."""
    entries = re.split(r"\n(?=[A-Za-z0-9])", path.read_text().split("\n\n", 1)[1].strip())
    pins = {}
    for entry in entries:
        m = re.match(r"([A-Za-z0-9._-]+)==(\S+) \\\n", entry)
        assert m and "--hash=sha256:" in entry, f"{path.name}: not pinned and hashed: {entry!r}"
        via = re.findall(r"^ *#(?: +via)? +(?:-c )?([A-Za-z0-9._-]+)", entry, flags=re.M)
        pins[name_of(m[1])] = (m[2], {name_of(v) for v in via})
    return pins


def setup_command(purpose: str) -> str:
    """The README's command after the comment line that starts with `purpose`."""
    m = re.search(rf"^# {purpose}.*\n(.+)$", README, flags=re.M)
    assert m, purpose
    return m[1]


def test_the_readme_is_short():
    assert len(README.splitlines()) <= 150


# Broken once: the sweep command with requirements-dev.txt (the tools for a sweep again).
# Printed: AssertionError: assert 'pip install -r requirements.txt ' in 'python3 -m venv
# .venv && . .venv/bin/activate && pip install -r requirements-dev.txt && ...'
def test_the_sweep_installs_the_runtime_and_the_tests_the_tools():
    sweep, tests = setup_command("run the default sweep"), setup_command("run the tests")
    assert "pip install -r requirements.txt " in sweep and "requirements-dev" not in sweep
    assert sweep.endswith("&& snakemake -j2")
    assert "pip install -r requirements-dev.txt " in tests and tests.endswith("python -m pytest")
    for command in (sweep, tests):  # pip refuses an editable install among hashed pins
        assert "pip install --no-deps -e ." in command
    ci = (ROOT / ".ci" / "run").read_text()
    assert tests.removesuffix(" && python -m pytest") in ci and "mkdocs build --strict" in ci


# Broken once: ruff==0.17.7 (and its hashes) added to requirements.txt. Printed:
# AssertionError: requirements.txt installs what no run needs: ['ruff']
def test_the_runtime_lock_holds_the_runtime_and_no_tool():
    runtime = lock(ROOT / "requirements.txt")
    needed = {name_of(r) for r in PROJECT["dependencies"]}
    needed |= {name_of(r) for r in PROJECT["optional-dependencies"]["workflow"]}
    assert needed <= set(runtime), needed - set(runtime)
    # every other entry is there for a package of the lock (nbformat for snakemake, ...)
    stray = [n for n, (_, via) in runtime.items() if n not in needed and not via & set(runtime)]
    assert not stray, f"requirements.txt installs what no run needs: {stray}"


# Broken once: numpy==2.4.5 in requirements-dev.txt. Printed: AssertionError:
# requirements-dev.txt moves numpy from 2.4.6 to 2.4.5
def test_the_dev_lock_adds_the_extras_at_the_runtimes_versions():
    runtime, dev = lock(ROOT / "requirements.txt"), lock(ROOT / "requirements-dev.txt")
    moved = {n: (v, dev.get(n, ("-",))[0]) for n, (v, _) in runtime.items()}
    moved = {n: (a, b) for n, (a, b) in moved.items() if a != b}
    assert not moved, "; ".join(
        f"requirements-dev.txt moves {n} from {a} to {b}" for n, (a, b) in moved.items()
    )
    extras = PROJECT["optional-dependencies"]
    wanted = {name_of(r) for key in ("test", "dev", "docs") for r in extras[key]}
    assert wanted <= set(dev), wanted - set(dev)


def test_the_readmes_scene_and_figure(tmp_path):
    block = re.search(r"```yaml\n(.*?)```", README, flags=re.S)[1]
    path = tmp_path / "my_scene.yaml"
    path.write_text(block)
    scene = sphshock.load_scene(path)
    assert scene.name == "my_scene" and len(scene.layers) == 2
    figure = re.search(r"!\[[^\]]*\]\(([^)]+)\)", README)[1]
    assert (ROOT / figure).stat().st_size > 10_000


def test_the_citation_names_the_package_and_the_paper():
    cff = yaml.safe_load((ROOT / "CITATION.cff").read_text())
    assert cff["cff-version"] == "1.2.0" and cff["type"] == "software"
    assert {"message", "title", "authors", "license", "version"} <= set(cff)
    (paper,) = cff["references"]
    assert paper["title"] == "Shock loading of layered materials with SPH"
    assert [a["family-names"] for a in paper["authors"]] == ["Zisis", "van der Linden"]
    assert paper["year"] == 2013 and paper["conference"]["country"] == "NO"


@pytest.mark.parametrize("path", ["requirements.txt", "requirements-dev.txt"])
def test_the_locks_name_no_local_index(path):
    """pip-compile writes this machine's index options unless told not to (scripts/lock.sh)."""
    assert not re.search(
        r"^--(extra-index-url|find-links|index-url)", (ROOT / path).read_text(), re.M
    )
