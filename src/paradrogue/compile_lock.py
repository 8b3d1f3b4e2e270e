"""Each compiled kernel compiled once across processes, then loaded from numba's cache.

With an empty numba cache every process that needs a kernel compiles it: the report's main
process and its pool workers, or the test suite's workers, each spend the same 40-50 s on the
first closed-loop run's kernels at once, and on two cores three such compiles take half as
long again as one. :func:`install` wraps numba's ``Dispatcher.compile`` for this package's
cached dispatchers (``cache=True``) in an exclusive ``flock`` on a lock file beside the
function's cache index: the first process to need a kernel compiles it and writes the cache
while the others wait, and then they load it from the cache (numba's own first step of a
compile). The lock is taken inside numba's process-wide compiler lock, so the threads of one
process never contend for it, and a kernel's callees are compiled (and locked) while the
caller's lock is held, in the call graph's order, which has no cycles. Where the lock file
cannot be made or ``flock`` is refused, or the holder has not finished within
:data:`LOCK_WAIT_S`, the compile goes on unlocked, as numba's own.
Nothing changes in what is compiled, or in the results: only who compiles.
"""

from __future__ import annotations

import os
from collections.abc import Callable
from typing import Any

# the modules whose cached dispatchers are compiled under the lock
LOCKED_PREFIXES: tuple[str, ...] = ("paradrogue.",)
# the longest wait for another process's compile of a kernel (the longest takes about 50 s
# on two busy cores); then this process compiles it too, as without the lock
LOCK_WAIT_S = 600.0


def cache_index_path(dispatcher: Any) -> str | None:
    """The path of ``dispatcher``'s numba cache index (which need not exist yet), or None:
    not cached (numba's NullCache, ``cache=False``)."""
    cache = getattr(dispatcher, "_cache", None)
    directory = getattr(cache, "_cache_path", None)
    index = getattr(getattr(cache, "_cache_file", None), "_index_name", None)
    if not directory or not index:
        return None
    return os.path.join(directory, index)


def lock_path(dispatcher: Any) -> str | None:
    """The lock file of ``dispatcher``'s compiles (beside its cache index), or None: not one
    of :data:`LOCKED_PREFIXES`' dispatchers, or not cached."""
    mod = getattr(getattr(dispatcher, "py_func", None), "__module__", None) or ""
    if not mod.startswith(LOCKED_PREFIXES):
        return None
    index = cache_index_path(dispatcher)
    return None if index is None else os.path.splitext(index)[0] + ".compile-lock"


def _acquire(fd: int, wait_s: float | None = None) -> bool:
    """Take the exclusive lock on ``fd``, waiting at most ``wait_s`` (default
    :data:`LOCK_WAIT_S`) for a holder to finish its compile. False (and the compile goes on
    unlocked) where ``flock`` is refused, or the holder did not finish in time: a process
    stopped mid-compile must not stop the others."""
    import time

    try:
        import fcntl
    except ImportError:  # pragma: no cover - no flock on this platform
        return False
    deadline = time.monotonic() + (LOCK_WAIT_S if wait_s is None else wait_s)
    while True:
        try:
            fcntl.flock(fd, fcntl.LOCK_EX | fcntl.LOCK_NB)
            return True
        except BlockingIOError:
            if time.monotonic() >= deadline:
                return False
            time.sleep(0.02)
        except OSError:
            return False


def _locked(compile_fn: Callable, compiler_lock: Any) -> Callable:
    def compile(self, sig):  # noqa: A001 - numba's method name
        path = lock_path(self)
        if path is None:
            return compile_fn(self, sig)
        with compiler_lock:  # re-entrant; numba's compile takes it again
            try:
                fd = os.open(path, os.O_RDWR | os.O_CREAT, 0o644)
            except OSError:
                return compile_fn(self, sig)
            try:
                _acquire(fd)
                return compile_fn(self, sig)
            finally:
                os.close(fd)  # releases the lock

    compile.paradrogue_locked = True  # type: ignore[attr-defined]
    return compile


def install() -> bool:
    """Put the lock around this package's compiles (once per process; idempotent). False
    where numba's dispatcher is not the one this was written for (then nothing changes)."""
    try:
        from numba.core.compiler_lock import global_compiler_lock
        from numba.core.dispatcher import Dispatcher
    except ImportError:  # pragma: no cover - numba without these modules
        return False
    current = Dispatcher.compile
    if not getattr(current, "paradrogue_locked", False):  # not installed yet
        Dispatcher.compile = _locked(current, global_compiler_lock)
    return True


__all__ = ["install", "lock_path", "cache_index_path", "LOCKED_PREFIXES", "LOCK_WAIT_S"]
