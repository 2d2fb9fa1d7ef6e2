"""The package's layers: every import inside `sphshock` runs downwards (read with `ast`).

From the bottom: the base modules (the scene and thermo packages, io, sources, checks,
console, numba_cache, the package itself), then exact, sph, analysis, studies, figures, the
Python API (api) and the command (cli, __main__) on top. A module may import its own layer
and those below, never one above. The rerun digests of the workflow (`sphshock.sources`)
follow the same imports, so the test also checks that a simulation's code holds no
analysis, study or figure module. The package re-exports the API lazily (PEP 562: a name,
not an import), so importing it, or a simulation's modules, loads none of the API.
"""

import ast
import subprocess
import sys
from pathlib import Path

import pytest

from sphshock import sources

PACKAGE = Path(sources.__file__).resolve().parent
LAYERS = {
    "sphshock": 0,
    "sphshock.scene": 0,
    "sphshock.io": 0,
    "sphshock._version": 0,
    "sphshock.sources": 0,
    "sphshock.checks": 0,
    "sphshock.console": 0,
    "sphshock.numba_cache": 0,
    "sphshock.yamlio": 0,
    "sphshock.thermo": 0,
    "sphshock.exact": 1,
    "sphshock.sph": 2,
    "sphshock.analysis": 3,
    "sphshock.studies": 4,
    "sphshock.figures": 5,
    "sphshock.api": 6,
    "sphshock.cli": 7,
    "sphshock.cli_parser": 7,
    "sphshock.cli_plumbing": 7,
    "sphshock.__main__": 7,
}


def module_name(path: Path) -> str:
    parts = path.relative_to(PACKAGE.parent).with_suffix("").parts
    return ".".join(parts[:-1] if parts[-1] == "__init__" else parts)


def layer(name: str) -> int:
    """The layer of a module: its own, or that of its subpackage (a subpackage's modules
    share its layer). The package itself is listed for its __init__ only: a new top-level
    module must be given a layer here."""
    prefix = name
    while prefix not in LAYERS:
        prefix = prefix.rpartition(".")[0]
        if prefix in ("", "sphshock"):
            raise KeyError(f"{name}: no layer; add the module to LAYERS")
    return LAYERS[prefix]


def package_imports(path: Path) -> list[tuple[int, str]]:
    """(line, module) of every import of a package module in a file, anywhere in it."""
    return sources.import_lines(module_name(path))


MODULES = sorted(PACKAGE.rglob("*.py"))


def test_every_module_has_a_layer():
    assert MODULES
    for path in MODULES:
        layer(module_name(path))


def test_every_layer_names_a_module():
    """No entry outlives its module (a module moved into a subpackage leaves none behind)."""
    stale = [name for name in LAYERS if sources.module_file(name) is None]
    assert not stale, stale


@pytest.mark.parametrize("path", MODULES, ids=lambda p: str(p.relative_to(PACKAGE)))
def test_imports_run_downwards(path):
    me = module_name(path)
    upward = [
        f"line {line}: {me} (layer {layer(me)}) imports {target} (layer {layer(target)})"
        for line, target in package_imports(path)
        if layer(target) > layer(me)
    ]
    assert not upward, "; ".join(upward)


def test_the_check_catches_an_upward_import(tmp_path, monkeypatch):
    """The test above fails on an import against the layering (here: sph importing
    figures, as a module-level and as a function-level import)."""
    fake = PACKAGE / "sph" / "solver.py"
    text = fake.read_text()
    for line in (
        "from sphshock.figures.style import pyplot\n",
        "def f():\n    from ..figures import style\n",
    ):
        monkeypatch.setattr(Path, "read_text", lambda self, *a, _t=text + line, **k: _t)
        targets = [t for _, t in package_imports(fake)]
        assert any(layer(t) > layer("sphshock.sph.solver") for t in targets), line


@pytest.mark.parametrize("module", sources.CLI_MODULES)
def test_only_the_verb_handlers_of_the_cli_import_lazily(module):
    """sources.verb_files reads the module-level imports of the command's modules (cli.py,
    cli_plumbing.py) and those inside the verb's handler cmd_<verb>; an import inside any
    other function of them would be missed by every digest."""
    tree = ast.parse(sources.module_file(module).read_text())
    hidden = [
        f"{node.name} (line {inner.lineno})"
        for node in ast.walk(tree)
        if isinstance(node, ast.FunctionDef) and not node.name.startswith("cmd_")
        for inner in ast.walk(node)
        if isinstance(inner, (ast.Import, ast.ImportFrom))
    ]
    assert not hidden, hidden


def test_a_run_does_not_load_analysis_studies_or_figures():
    files = {str(p.relative_to(PACKAGE)) for p in sources.verb_files("run")}
    assert "sph/kernels/riemann.py" in files and "sph/solver.py" in files
    assert not [f for f in files if f.startswith(("analysis/", "studies/", "figures/"))], files


def test_the_package_exports_the_api_lazily():
    """`from sphshock import open_runs` works, yet `import sphshock` (which every module
    of a run imports first) loads neither the API nor xarray: the digests' reading of
    imports rightly leaves the API out of every verb's code."""
    import sphshock
    from sphshock import api

    assert set(sphshock.LAZY) == set(api.__all__)
    assert all(getattr(sphshock, name) is getattr(api, name) for name in api.__all__)
    assert [m for _, m in package_imports(PACKAGE / "__init__.py")] == ["sphshock._version"]
    code = "import sys, sphshock; print(sorted({'sphshock.api', 'xarray'} & set(sys.modules)))"
    loaded = subprocess.run(
        [sys.executable, "-c", code], capture_output=True, text=True, check=True
    ).stdout.strip()
    assert loaded == "[]", loaded
