"""Numba's on-disk cache, safe when several processes compile at once.

Numba's cache is not safe for processes that compile at the same time (two test workers,
two jobs of a sweep, two jobs on a cluster sharing one file system):

- a save (`numba.core.caching.IndexDataCacheFile.save`) reads the function's index, takes
  the first free data-file number, writes the index, then the data, with no lock: two
  processes saving different specialisations of one function both take number 1, and the
  index keeps one signature with the other's machine code;
- the native names of the functions a process compiles depend on the order it compiled
  them in, so pieces cached by two processes compiling at once need not fit together
  (Numba issues #4807 and #10128).

Both were seen here as segmentation faults in a clean clone's test run, in a process that
loaded a cache two test workers had written. `install()` makes every compile of a cached
function (the outermost one of a thread, with the functions it compiles along) hold an
exclusive lock on a file in that function's cache directory, after Numba's own compiler
lock: processes compile one after the other, and a process that waited finds in the cache
what the other compiled and loads it. Every save holds a lock beside the index too.
`digest_cache_dir` names a cache directory after the sources of kernels and of the
functions of other modules they call, which Numba's cache does not check. Nothing here
imports the rest of the package.

The locks replace two private methods of Numba (`IndexDataCacheFile.save`,
`Dispatcher.compile`, and read `Dispatcher._cache._cache_path`): they are installed only on
the Numba versions they were tested with (`TESTED`, the half-open range [0.59, 0.69)) and
only where those internals are there. On any other Numba, `install()` patches nothing and
gives this process a cache directory of its own instead (`PRIVATE_PREFIX`, removed at
exit): no process can load what another is writing, at the cost of compiling the kernels
once in every process. `MODE` says which was done.
"""

from __future__ import annotations

import atexit
import fcntl
import hashlib
import logging
import os
import shutil
import tempfile
import threading
from contextlib import contextmanager
from pathlib import Path

import numba
from numba.core import config

# The Numba versions whose internals the locks were tested with: [first, end).
TESTED = ((0, 59), (0, 69))
PRIVATE_PREFIX = "sphshock-numba-"
MODE = None  # after install(): "locked" or "private cache"
_COMPILING = threading.local()  # this thread already holds the compile lock
log = logging.getLogger("sphshock.numba_cache")


def tested(version: str) -> bool:
    """Whether Numba `version` ("0.68.1", "0.70.0rc1") lies in the range TESTED."""
    try:
        major_minor = tuple(int(part) for part in version.split(".")[:2])
    except ValueError:
        return False
    return TESTED[0] <= major_minor < TESTED[1]


@contextmanager
def _file_lock(path: Path):
    path.parent.mkdir(parents=True, exist_ok=True)
    with open(path, "a") as lock:
        fcntl.flock(lock, fcntl.LOCK_EX)
        try:
            yield
        finally:
            fcntl.flock(lock, fcntl.LOCK_UN)


def _locked_save(save):
    def locked_save(self, key, data):
        with _file_lock(Path(self._index_path + ".lock")):
            return save(self, key, data)

    locked_save.unlocked = save
    return locked_save


def _locked_compile(compile_):
    def locked_compile(self, sig):
        cache_path = getattr(self._cache, "_cache_path", None)  # None: not cached
        if cache_path is None or getattr(_COMPILING, "held", False):
            return compile_(self, sig)
        # Numba's lock first, always: a thread holding it never waits for the file lock
        # while another holds the file lock and waits for Numba's
        from numba.core.compiler_lock import global_compiler_lock

        with global_compiler_lock, _file_lock(Path(cache_path) / "sphshock-compile.lock"):
            _COMPILING.held = True
            try:
                return compile_(self, sig)
            finally:
                _COMPILING.held = False

    locked_compile.unlocked = compile_
    return locked_compile


def _internals():
    """Numba's classes whose private methods the locks replace, or None where they are not
    as tested."""
    try:
        from numba.core import caching, dispatcher
        from numba.core.compiler_lock import global_compiler_lock  # noqa: F401
    except ImportError:
        return None
    index = getattr(caching, "IndexDataCacheFile", None)
    jit = getattr(dispatcher, "Dispatcher", None)
    if not (callable(getattr(index, "save", None)) and callable(getattr(jit, "compile", None))):
        return None
    return index, jit


def install(version: str | None = None) -> str:
    """Make Numba's cache safe for processes compiling at once (once per process): on a
    TESTED Numba (`version`, default the installed one) lock its compiles and saves;
    on any other, give this process a cache directory of its own. Returns `MODE`."""
    global MODE
    if MODE is not None:
        return MODE
    internals = _internals() if tested(version or numba.__version__) else None
    if internals is None:
        private = tempfile.mkdtemp(prefix=f"{PRIVATE_PREFIX}{os.getpid()}-")
        atexit.register(shutil.rmtree, private, ignore_errors=True)
        config.CACHE_DIR = private  # read when each cached function is defined
        MODE = "private cache"
        log.debug(
            "numba %s is not in the tested range %s: no cache locks; this process caches in %s",
            version or numba.__version__,
            TESTED,
            private,
        )
        return MODE
    index, jit = internals
    if not hasattr(index.save, "unlocked"):
        index.save = _locked_save(index.save)
    if not hasattr(jit.compile, "unlocked"):
        jit.compile = _locked_compile(jit.compile)
    MODE = "locked"
    return MODE


def digest_cache_dir(name: str, files, base: Path) -> str:
    """A cache directory for kernels that call cached functions of other modules, named
    after a digest of the sources of all of them (`files`), under NUMBA_CACHE_DIR if set,
    else under `base`. Numba's cache checks only the source of the module that defines a
    cached function, not those of its callees: in this directory an edit of any of
    `files` gives the kernels a fresh cache. Set numba's CACHE_DIR to it before the
    kernels are defined (it is read then), and back afterwards."""
    digest = hashlib.sha256()
    for path in map(Path, files):
        digest.update(path.name.encode() + b"\0" + path.read_bytes())
    return os.path.join(config.CACHE_DIR or str(base), f"sphshock-{name}-{digest.hexdigest()[:16]}")
