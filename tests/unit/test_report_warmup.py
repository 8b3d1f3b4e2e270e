"""Unit tests: the report's warm-up of the optional-path kernels (``report.warmup``). Verified
here: each warm-up run is a valid scenario whose plant needs the optional-path kernels, one
under the compiled regulator and one under a Python-side controller (the two run loops);
``needed`` reads the kernels' numba cache indexes; nothing is started when they are cached;
``stop`` ends a process that is still running, and passes over None."""

from __future__ import annotations

import subprocess
import sys
import time
from types import SimpleNamespace

from paradrogue.dynamics import integrate
from paradrogue.report import warmup
from paradrogue.scenarios.run import prepare, resolve_scenario


def test_warmup_runs_need_the_optional_path_kernels_of_both_loops():
    kinds = set()
    for case, changes in warmup.RUNS:
        sc = resolve_scenario(case).with_changes(
            {**changes, "run": {"duration_s": warmup.DURATION_S}})
        prep = prepare(sc, 1)
        assert integrate.needs_full_kernel(prep.plant.arrays), (case, changes)
        kinds.add("python" if prep.py_controller is not None else "compiled")
    assert kinds == {"python", "compiled"}


def _fake_kernel(directory, index="k-1.py311.nbi"):
    return SimpleNamespace(_cache=SimpleNamespace(
        _cache_path=str(directory), _cache_file=SimpleNamespace(_index_name=index)))


def test_needed_reads_the_cache_indexes(tmp_path, monkeypatch):
    a, b = _fake_kernel(tmp_path, "a.nbi"), _fake_kernel(tmp_path, "b.nbi")
    monkeypatch.setattr(warmup, "kernels", lambda: [a, b])
    assert warmup.needed()
    (tmp_path / "a.nbi").write_bytes(b"")
    assert warmup.needed()  # b still missing
    (tmp_path / "b.nbi").write_bytes(b"")
    assert not warmup.needed()
    assert warmup.start() is None  # cached: nothing started
    # an uncached dispatcher (numba's NullCache has no index) counts as not cached
    monkeypatch.setattr(warmup, "kernels", lambda: [SimpleNamespace(_cache=None)])
    assert warmup.needed()


def test_stop_ends_a_running_process():
    warmup.stop(None)
    p = subprocess.Popen([sys.executable, "-c", "import time; time.sleep(60)"])
    t0 = time.monotonic()
    warmup.stop(p)
    assert p.poll() is not None and time.monotonic() - t0 < 10.0
