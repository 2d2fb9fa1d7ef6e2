"""Numba's on-disk cache, safe when several processes compile at once.

Numba saves a compiled specialisation (`numba.core.caching.IndexDataCacheFile.save`) by
reading the function's index, taking the first free data-file number, writing the index
and then the data, with no lock between processes. Two processes that compile different
specialisations of one function at the same time (two test workers, two jobs of a sweep)
both take number 1: the index keeps one signature, the data file the other's machine
code, and the next process to load it runs the wrong code and crashes (seen here: a
segmentation fault in a clean clone's test run; Numba issues #4807 and #10128). With
`install()`, every save holds an exclusive lock on a file beside the index, so reading
and writing the index and writing the data are one step per process. Nothing here
imports the rest of the package.
"""

from __future__ import annotations

import fcntl
from pathlib import Path

from numba.core import caching


def _locked(save):
    def locked_save(self, key, data):
        lock_path = Path(self._index_path + ".lock")
        lock_path.parent.mkdir(parents=True, exist_ok=True)
        with open(lock_path, "a") as lock:
            fcntl.flock(lock, fcntl.LOCK_EX)
            try:
                return save(self, key, data)
            finally:
                fcntl.flock(lock, fcntl.LOCK_UN)

    locked_save.unlocked = save
    return locked_save


def install() -> None:
    """Make Numba's cache saves take the lock (once per process; Numba 0.59-0.68 API)."""
    if not hasattr(caching.IndexDataCacheFile.save, "unlocked"):
        caching.IndexDataCacheFile.save = _locked(caching.IndexDataCacheFile.save)
