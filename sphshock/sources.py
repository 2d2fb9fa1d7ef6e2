"""Which package files each `sphshock` verb runs, and a digest of them.

The workflow's rules carry the digest of their verb as a parameter, so that a result is
made again when, and only when, the code that makes it changes: a kernel edit reruns the
simulations, a figure edit only the figures. The files are found by reading imports
(`ast`), not by a list kept by hand: the module-level imports of the command's modules
(`CLI_MODULES`: `sphshock.cli`, and `sphshock.cli_plumbing` with the workflow's verbs) and
those inside the verb's handler ``cmd_<verb>`` (and the functions of those modules it
names, in either), then everything those import, transitively,
with the ``__init__.py`` of every package on the way. The files are those of the
package this module belongs to, i.e. the installed copy that the jobs run; files an install
generates (`GENERATED`: setuptools-scm's ``_version.py``) are not code and stay out.

Nothing here imports the rest of the package: the workflow reads it cheaply.
"""

from __future__ import annotations

import ast
import functools
import hashlib
from pathlib import Path

PACKAGE_DIR = Path(__file__).resolve().parent
PACKAGE = PACKAGE_DIR.name
CLI_MODULE = f"{PACKAGE}.cli"
# the modules of the command, whose handlers cmd_<verb> are read one by one: the user's verbs
# and main (cli), the workflow's steps (cli_plumbing)
CLI_MODULES = (CLI_MODULE, f"{PACKAGE}.cli_plumbing")
# Files that an install writes, not code: setuptools-scm writes the version (with the
# commit) into _version.py at every install (pyproject.toml: tool.setuptools_scm), so a
# reinstall after a docs-only pull would change the digests and rerun every job.
GENERATED = frozenset({"_version.py"})


def module_file(name: str) -> Path | None:
    """The source file of a module of the package (``sphshock.sph.solver``), or None."""
    parts = name.split(".")
    if parts[0] != PACKAGE:
        return None
    base = PACKAGE_DIR.joinpath(*parts[1:])
    for candidate in (base.with_suffix(".py"), base / "__init__.py"):
        if candidate.is_file():
            return candidate
    return None


def _package_of(name: str, path: Path) -> str:
    return name if path.name == "__init__.py" else name.rpartition(".")[0]


def import_lines(name: str, nodes=None) -> list[tuple[int, str]]:
    """(line, module) of each import of a package module by module `name`, anywhere in it
    (or only within the given AST `nodes`); ``from a import b`` counts ``a.b`` where that
    is a module."""
    path = module_file(name)
    if nodes is None:
        nodes = [ast.parse(path.read_text(), str(path))]
    package = _package_of(name, path)
    found = []
    for node in (n for top in nodes for n in ast.walk(top)):
        if isinstance(node, ast.Import):
            found += [(node.lineno, alias.name) for alias in node.names]
        elif isinstance(node, ast.ImportFrom):
            if node.level:
                anchor = package.split(".")
                anchor = anchor[: len(anchor) - node.level + 1]
                base = ".".join(anchor + ([node.module] if node.module else []))
            else:
                base = node.module or ""
            found.append((node.lineno, base))
            found += [(node.lineno, f"{base}.{alias.name}") for alias in node.names]
    return [(line, m) for line, m in found if module_file(m) is not None]


def imported_modules(name: str, nodes=None) -> set[str]:
    """The package's modules imported by module `name` (see `import_lines`)."""
    return {module for _, module in import_lines(name, nodes)}


def closure(modules, leaves=()) -> set[str]:
    """The modules and everything they import, with the packages that contain them; the
    imports of `leaves` are not followed."""
    todo, seen = list(modules), set()
    while todo:
        name = todo.pop()
        if name in seen:
            continue
        seen.add(name)
        parts = name.split(".")
        todo.extend(".".join(parts[:k]) for k in range(1, len(parts)))  # parent packages
        if name not in leaves:
            todo.extend(imported_modules(name))
    return seen


def handler_nodes(verb: str) -> dict[str, list]:
    """Per module of `CLI_MODULES`: its module-level imports, and the handler of `verb` and
    the functions it names, where they stand (transitively and across the modules:
    `accuracy timed-run`, in cli_plumbing, runs `cmd_run` of cli)."""
    handler = "cmd_" + verb.replace("-", "_")
    nodes, functions = {}, {}
    for module in CLI_MODULES:
        tree = ast.parse(module_file(module).read_text())
        nodes[module] = [n for n in tree.body if isinstance(n, (ast.Import, ast.ImportFrom))]
        for node in tree.body:
            if isinstance(node, ast.FunctionDef):
                functions.setdefault(node.name, (module, node))
    if handler not in functions:
        modules = " or ".join(CLI_MODULES)
        raise ValueError(f"sphshock has no verb {verb!r} (no {handler} in {modules})")
    mine, named = [functions[handler]], {handler}
    for _, node in mine:  # grows while it is read
        for name in ast.walk(node):
            if isinstance(name, ast.Name) and name.id in functions and name.id not in named:
                named.add(name.id)
                mine.append(functions[name.id])
    for module, node in mine:
        nodes[module].append(node)
    return nodes


def data_files(path: Path) -> set[Path]:
    """The data files beside a module that it names in a string literal (e.g. the material
    library "materials.yaml" of `thermo.materials`): what they hold changes results too."""
    tree = ast.parse(path.read_text(), str(path))
    names = {
        node.value
        for node in ast.walk(tree)
        if isinstance(node, ast.Constant)
        and isinstance(node.value, str)
        and node.value.endswith((".yaml", ".json", ".csv"))
        and "/" not in node.value
    }
    return {path.parent / name for name in names if (path.parent / name).is_file()}


@functools.cache
def verb_files(verb: str) -> tuple[Path, ...]:
    """The package files that `sphshock <verb>` runs, with their data files, sorted."""
    modules = {*CLI_MODULES, f"{PACKAGE}.__main__"}
    for module, nodes in handler_nodes(verb).items():
        modules |= imported_modules(module, nodes)
    files = {module_file(m) for m in closure(modules, leaves=CLI_MODULES)}
    files = {f for f in files if str(f.relative_to(PACKAGE_DIR)) not in GENERATED}
    return tuple(sorted(files | {d for f in files for d in data_files(f)}))


@functools.cache
def code_digest(verb: str) -> str:
    """A short fingerprint of the files of `verb` (their paths in the package and bytes)."""
    digest = hashlib.sha256()
    for path in verb_files(verb):
        digest.update(str(path.relative_to(PACKAGE_DIR)).encode() + b"\0")
        digest.update(path.read_bytes() + b"\0")
    return digest.hexdigest()[:16]
