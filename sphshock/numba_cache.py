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
"""

from __future__ import annotations

import fcntl
import hashlib
import os
import threading
from contextlib import contextmanager
from pathlib import Path

from numba.core import caching, config, dispatcher
from numba.core.compiler_lock import global_compiler_lock

_COMPILING = threading.local()  # this thread already holds the compile lock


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
        with global_compiler_lock, _file_lock(Path(cache_path) / "sphshock-compile.lock"):
            _COMPILING.held = True
            try:
                return compile_(self, sig)
            finally:
                _COMPILING.held = False

    locked_compile.unlocked = compile_
    return locked_compile


def install() -> None:
    """Lock Numba's compiles and cache saves across processes (once per process; the
    Numba 0.59-0.68 internals)."""
    index = caching.IndexDataCacheFile
    if not hasattr(index.save, "unlocked"):
        index.save = _locked_save(index.save)
    jit = dispatcher.Dispatcher
    if not hasattr(jit.compile, "unlocked"):
        jit.compile = _locked_compile(jit.compile)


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
