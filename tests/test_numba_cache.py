"""Numba's cache with several processes compiling at once (`sphshock.numba_cache`).

Two processes compile different specialisations of one cached function at the same time;
each waits 1 s between choosing its data file and writing the index (a test hook on
`_save_index`), which makes the race of Numba's unlocked save certain: without the lock
both take data file 1 and the index maps a signature to the other's machine code. A third
process then loads both specialisations from the cache and must get each one's own result.
"""

import subprocess
import sys
import textwrap

MODULE = textwrap.dedent(
    """
    from numba import njit

    @njit(cache=True)
    def kind(x):
        # a different constant per specialisation: float64 -> 1.5, int64 -> 7
        if isinstance(x, float):
            return 1.5
        return 7
    """
)

COMPILE = textwrap.dedent(
    """
    import sys, time
    from pathlib import Path
    if sys.argv[2] == "locked":
        from sphshock import numba_cache
        numba_cache.install()
    from numba.core import caching
    original = caching.IndexDataCacheFile._save_index
    def slow(self, overloads):
        time.sleep(1.0)  # both processes have read the index and chosen a data file by now
        original(self, overloads)
    caching.IndexDataCacheFile._save_index = slow
    sys.path.insert(0, sys.argv[3])
    go = Path(sys.argv[3]) / "go"
    while not go.exists():
        time.sleep(0.01)
    import cachedmod
    print(cachedmod.kind(2.0 if sys.argv[1] == "float" else 2))
    """
)

LOAD = textwrap.dedent(
    """
    import sys
    sys.path.insert(0, sys.argv[1])
    import cachedmod
    print(cachedmod.kind(2.0), cachedmod.kind(2), len(cachedmod.kind.stats.cache_hits))
    """
)


def _race(tmp_path, mode):
    (tmp_path / "cachedmod.py").write_text(MODULE)
    procs = [
        subprocess.Popen(
            [sys.executable, "-c", COMPILE, kind, mode, str(tmp_path)],
            stdout=subprocess.PIPE,
            stderr=subprocess.PIPE,
            text=True,
        )
        for kind in ("float", "int")
    ]
    (tmp_path / "go").write_text("")
    for proc in procs:
        out, err = proc.communicate(timeout=120)
        assert proc.returncode == 0, err
    load = subprocess.run(
        [sys.executable, "-c", LOAD, str(tmp_path)], capture_output=True, text=True, timeout=120
    )
    return load


def test_two_processes_saving_one_function_at_once_keep_their_own_code(tmp_path):
    load = _race(tmp_path, "locked")
    assert load.returncode == 0, load.stderr
    # each signature loads its own code; both came from the cache (2 hits)
    assert load.stdout.split() == ["1.5", "7", "2"], load.stdout


def test_without_the_lock_the_race_is_real(tmp_path):
    """The same race with Numba's own save: the cache loses a specialisation or maps one
    signature to the other's code (wrong result, or a crash; measured: one of the two lost,
    1 cache hit). Shows that the test above reaches the race rather than passing by timing."""
    load = _race(tmp_path, "unlocked")
    assert load.returncode != 0 or load.stdout.split() != ["1.5", "7", "2"], load.stdout


def test_kernels_that_call_the_eos_are_cached_under_a_digest_of_it():
    """Numba's cache checks only the defining module's source: the SPH kernels, the exact
    kernels and the real Godunov reference call thermo/eos.py, so each is cached in a
    directory named after a digest of its own sources and eos.py (an edit of eos.py
    gives them a fresh cache)."""
    from pathlib import Path

    from sphshock import numba_cache
    from sphshock.exact import godunov_real
    from sphshock.exact import kernels as exact_kernels
    from sphshock.sph import kernels as sph_kernels
    from sphshock.thermo import eos

    for name, module, function in [
        ("godunov-real", godunov_real, godunov_real.godunov_real_run),
        ("exact", exact_kernels, exact_kernels.godunov_run),
    ]:
        files = (module.__file__, eos.__file__)
        expected = numba_cache.digest_cache_dir(name, files, Path(module.__file__).parent)
        assert Path(function._cache._cache_path).parent.name == Path(expected).name, name
    expected = numba_cache.digest_cache_dir("kernels", sph_kernels.sources(), Path("."))
    path = Path(sph_kernels.advance._cache._cache_path)
    assert path.parent.name == Path(expected).name
    assert Path(eos.__file__) in sph_kernels.sources()


GUARDED = textwrap.dedent(
    """
    import sys
    from pathlib import Path
    from numba.core import config, dispatcher
    from sphshock import numba_cache
    mode = numba_cache.install(version=sys.argv[1])
    sys.path.insert(0, sys.argv[2])
    import cachedmod
    assert cachedmod.kind(2.0) == 1.5
    patched = hasattr(dispatcher.Dispatcher.compile, "unlocked")
    print(mode, patched, Path(config.CACHE_DIR).name.startswith(numba_cache.PRIVATE_PREFIX))
    """
)


def test_the_patch_is_installed_only_on_a_tested_numba(tmp_path):
    """On the Numba versions of TESTED the locks replace Numba's private methods; on any
    other (a newer release whose internals may have changed) nothing is patched and the
    process caches in a directory of its own, removed at exit."""
    from sphshock.numba_cache import tested

    assert tested("0.68.1") and tested("0.59.0") and not tested("0.69.0")
    assert not tested("1.0.0") and not tested("0.58.1") and not tested("dev")
    (tmp_path / "cachedmod.py").write_text(MODULE)
    seen = {}
    for version in ("0.68.1", "0.70.0"):
        proc = subprocess.run(
            [sys.executable, "-c", GUARDED, version, str(tmp_path)],
            capture_output=True,
            text=True,
            timeout=120,
        )
        assert proc.returncode == 0, proc.stderr
        seen[version] = proc.stdout.split()
    assert seen["0.68.1"] == ["locked", "True", "False"]
    assert seen["0.70.0"] == ["private", "cache", "False", "True"]
