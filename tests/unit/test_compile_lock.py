"""``paradrogue.compile_lock``: a kernel needed by two processes at once with an empty numba
cache is compiled by one of them and loaded from the cache by the other."""

from __future__ import annotations

import os
import subprocess
import sys
import textwrap
import time
from pathlib import Path

import numba as nb

from paradrogue import compile_lock

_CHILD = textwrap.dedent("""
    import os, sys, time
    sys.path.insert(0, sys.argv[1])
    import paradrogue.compile_lock as cl   # paradrogue's import installs the lock
    cl.LOCKED_PREFIXES = cl.LOCKED_PREFIXES + (sys.argv[3],) if sys.argv[4] == "1" else ()
    open(sys.argv[2] + "." + str(os.getpid()), "w").close()   # ready
    while not os.path.exists(sys.argv[2]):
        time.sleep(0.002)
    import lockprobe
    lockprobe.f(1.0)
    print(sum(lockprobe.f.stats.cache_misses.values()),
          sum(lockprobe.f.stats.cache_hits.values()))
""")


def _probe_module(directory: Path) -> None:
    """A cached kernel that takes about a second to compile (a long chain of arithmetic)."""
    body = "\n".join(f"    a = a * 1.0000001 + {i}.5 / (1.0 + a * a)" for i in range(120))
    (directory / "lockprobe.py").write_text(
        "import numba as nb\n\n\n@nb.njit(cache=True)\ndef f(x):\n    a = x\n"
        f"{body}\n    return a\n")


def _two_at_once(tmp_path: Path, locked: bool) -> list[tuple[int, int]]:
    _probe_module(tmp_path)
    go = tmp_path / "go"
    env = dict(os.environ)
    env.pop("NUMBA_CACHE_DIR", None)  # the cache beside the probe, empty
    procs = [subprocess.Popen([sys.executable, "-c", _CHILD, str(tmp_path), str(go),
                               "lockprobe", "1" if locked else "0"],
                              stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True,
                              env=env) for _ in range(2)]
    deadline = time.monotonic() + 120.0
    while len(list(tmp_path.glob("go.*"))) < 2 and time.monotonic() < deadline:
        time.sleep(0.01)
    go.touch()
    out = []
    for p in procs:
        stdout, stderr = p.communicate(timeout=180)
        assert p.returncode == 0, stderr[-2000:]
        misses, hits = (int(v) for v in stdout.split())
        out.append((misses, hits))
    return out


def test_a_kernel_needed_by_two_processes_is_compiled_once(tmp_path):
    """Verifies: two processes calling the same uncompiled cached kernel at the same moment,
    with the lock: one compiles it (a cache miss), the other waits and loads it (a hit)."""
    counts = _two_at_once(tmp_path, locked=True)
    assert sorted(counts) == [(0, 1), (1, 0)], counts


def test_lock_path_only_for_this_package_s_cached_kernels():
    """Verifies: the lock file sits beside a cached kernel's index; a kernel of another
    package, or one compiled without a cache, has none (compiled as numba would)."""
    from paradrogue.dynamics.integrate import _run_loop

    path = compile_lock.lock_path(_run_loop)
    assert path is not None and path.endswith(".compile-lock")
    assert Path(path).parent.name == "__pycache__" or "NUMBA_CACHE_DIR" in os.environ

    @nb.njit(cache=False)
    def uncached(x):
        return x

    assert compile_lock.lock_path(uncached) is None  # this test module: not paradrogue's
    assert compile_lock.install() is True  # idempotent


def test_a_held_lock_is_waited_for_at_most_the_limit(tmp_path):
    """Verifies: a lock another holder keeps is given up after the wait limit (the compile
    then goes on unlocked), and taken at once when free."""
    import fcntl

    path = tmp_path / "k.compile-lock"
    holder = os.open(path, os.O_RDWR | os.O_CREAT)
    fcntl.flock(holder, fcntl.LOCK_EX)
    fd = os.open(path, os.O_RDWR)
    try:
        t0 = time.monotonic()
        assert compile_lock._acquire(fd, wait_s=0.2) is False
        assert 0.15 <= time.monotonic() - t0 < 5.0
        os.close(holder)
        assert compile_lock._acquire(fd, wait_s=0.2) is True
    finally:
        os.close(fd)
