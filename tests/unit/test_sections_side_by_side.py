"""The report's sections side by side (report.build with a pool): the same report as one
section at a time, a failure calls the others off, the shared executor serves one map at a
time, and a bound asked for by two sections at once is computed once."""

from __future__ import annotations

import contextvars
import threading
import time
from pathlib import Path

import pytest
from report_results import comparable_results

from paradrogue.errors import ParadrogueError
from paradrogue.report import build
from paradrogue.studies import pool
from paradrogue.studies import station_keeping as sk


def test_side_by_side_equals_one_at_a_time(tmp_path: Path,
                                           monkeypatch: pytest.MonkeyPatch) -> None:
    """Sections that use the pool (bandwidth, hose_lqr) and some that do not, on a pool of 2
    with sections in threads, against the serial build: the same results, seeds and
    configuration (every float bit for bit), sections in page order."""
    monkeypatch.setenv("PARADROGUE_CACHE_DIR", str(tmp_path / "cache"))
    only = ["aero", "forebody", "bandwidth", "hose_lqr", "power"]
    serial = build.build_report(quick=True, only=only, workers=1, use_cache=False)
    side = build.build_report(quick=True, only=only, workers=2, use_cache=False)
    assert [s.key for s in side.sections] == [k for k, _, _ in build.section_builders()
                                              if k in only]
    assert comparable_results(side) == comparable_results(serial)
    assert list(side.seeds) == list(serial.seeds)


class _OneMapAtATime:
    """A stand-in executor that fails if two maps overlap, and records their order."""

    n_workers = 2

    def __init__(self) -> None:
        self.busy = False
        self.maps = 0

    def run(self, runner_ref, scenario_spec, tasks, batch_size=None):
        assert not self.busy, "two maps at once on one executor"
        self.busy = True
        try:
            for t in tasks:
                time.sleep(0.01)
                out = pool.call_task({}, t.overrides, 0)
                yield {"run_id": t.run_id, "status": "ok", "metric_result": out["result"]}
        finally:
            self.busy = False
            self.maps += 1


def test_threads_share_one_executor_one_map_at_a_time() -> None:
    ex = _OneMapAtATime()
    out: dict[int, list] = {}
    errors: list[BaseException] = []

    def work(k: int) -> None:
        try:
            with pool.using(ex):
                out[k] = pool.map_calls(sk.design_name, [("lqr-ff", bool(k % 2)),
                                                         ("mpc", True)] * 3)
        except BaseException as exc:  # noqa: BLE001 - reported below
            errors.append(exc)

    threads = [threading.Thread(target=work, args=(k,)) for k in range(4)]
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    assert not errors
    assert ex.maps == 4
    assert out[1] == ["lqr-ff-lag", "mpc"] * 3 and out[2] == ["lqr-ff", "mpc"] * 3


def test_cancelled_map_stops() -> None:
    cancel = threading.Event()
    cancel.set()
    with pool.using(None, cancel), pytest.raises(pool.Cancelled):
        pool.map_calls(sk.design_name, [("mpc", False), ("mpc", True)])


def test_a_failing_section_calls_the_others_off(monkeypatch: pytest.MonkeyPatch) -> None:
    """One section raises while another is in a long pooled map: the build raises the
    section's error soon, the other section's map stopping at its next row."""
    from paradrogue.report.model import Section

    started = threading.Event()

    def slow(ctx):
        started.set()
        pool.map_calls(time.sleep, [(0.05,)] * 400)  # 20 s if not called off
        return Section("", "", "never")

    def failing(ctx):
        started.wait(10.0)
        time.sleep(0.2)
        raise ParadrogueError("this section failed")

    monkeypatch.setattr(build, "section_builders",
                        lambda: [("slow", "Slow", slow), ("failing", "Failing", failing)])
    monkeypatch.setattr(build, "study_executor", _fake_executor)
    t0 = time.perf_counter()
    with pytest.raises(ParadrogueError, match="this section failed"):
        build.build_report(quick=True, use_cache=False)
    assert time.perf_counter() - t0 < 10.0


class _Serial:
    n_workers = 2

    def run(self, runner_ref, scenario_spec, tasks, batch_size=None):
        for t in tasks:
            out = pool.call_task({}, t.overrides, 0)
            yield {"run_id": t.run_id, "status": "ok", "metric_result": out["result"]}


def _fake_executor(workers=None, scheduler=None):
    from contextlib import contextmanager

    @contextmanager
    def cm():
        ex = _Serial()
        with pool.using(ex):
            yield ex

    return cm()


def test_a_bound_asked_for_twice_at_once_is_computed_once(
        monkeypatch: pytest.MonkeyPatch) -> None:
    calls: list[tuple] = []

    def fake_bound(case, seed, scale, minimax):
        calls.append((case, seed, scale, minimax))
        time.sleep(0.3)
        return {"rms_error_after_5s_m": 0.01 * seed, "minimax": minimax}

    monkeypatch.setattr(sk, "_bound_one", fake_bound)
    monkeypatch.setattr(sk, "_BOUNDS", {})
    got: dict[str, list] = {}

    def ask(name: str, minimax: bool) -> None:
        got[name] = sk.bound_runs("no-such-case-a", (7,), minimax=minimax)

    a = threading.Thread(target=ask, args=("minimax", True))
    a.start()
    time.sleep(0.05)
    b = threading.Thread(target=ask, args=("qp", False))  # the minimax one answers it
    b.start()
    a.join()
    b.join()
    assert calls == [("no-such-case-a", 7, 1.0, True)]
    assert got["qp"][0] is got["minimax"][0]


def test_a_bound_whose_computing_thread_failed_is_computed_by_the_waiter(
        monkeypatch: pytest.MonkeyPatch) -> None:
    calls: list[int] = []

    def fake_bound(case, seed, scale, minimax):
        calls.append(seed)
        time.sleep(0.2)
        if len(calls) == 1:
            raise ParadrogueError("first attempt fails")
        return {"seed": seed}

    monkeypatch.setattr(sk, "_bound_one", fake_bound)
    monkeypatch.setattr(sk, "_BOUNDS", {})
    out: dict[str, object] = {}

    def first() -> None:
        try:
            sk.bound_runs("no-such-case-b", (3,))
        except ParadrogueError as exc:
            out["first"] = exc

    a = threading.Thread(target=first)
    a.start()
    time.sleep(0.05)
    out["second"] = sk.bound_runs("no-such-case-b", (3,))
    a.join()
    assert isinstance(out["first"], ParadrogueError)
    assert out["second"] == [{"seed": 3}] and calls == [3, 3]


def test_a_single_call_takes_the_free_pool_else_runs_here() -> None:
    """One call goes to the executor when no other map holds it (this process is left to
    the other sections' work), and runs in this thread while another map holds it."""
    ex = _OneMapAtATime()
    with pool.using(ex):
        assert pool.map_calls(sk.design_name, [("mpc", True)]) == ["mpc"]
        assert ex.maps == 1
        held, release = threading.Event(), threading.Event()

        def hold() -> None:
            with pool.holding_executor():
                held.set()
                release.wait(10.0)

        t = threading.Thread(target=hold)
        t.start()
        held.wait(10.0)
        try:
            t0 = time.perf_counter()
            assert pool.map_calls(sk.design_name, [("lqr-ff", True)]) == ["lqr-ff-lag"]
            assert time.perf_counter() - t0 < 5.0 and ex.maps == 1  # not on the executor
        finally:
            release.set()
            t.join()


def test_the_bars_of_a_finished_section_go(capsys: pytest.CaptureFixture) -> None:
    """On a terminal each section's studies have their own bars, reported from the
    section's thread; a bar that never completes (an "at most" count) goes with its
    section, the bars of a section still running stay."""
    from paradrogue import progress
    from paradrogue.cli.report_cmd import report_progress

    with report_progress(True) as on_section:
        on_section("starting", 0, 2)

        def section() -> None:
            progress.report("iterations of a finished study (at most)", 2, 20)
            progress.report(build.SECTION_FINISHED, 1, 1)

        # as the report runs its sections: in a copy of this thread's context (the sink)
        t = threading.Thread(target=contextvars.copy_context().run, args=(section,))
        t.start()
        t.join()
        progress.report("runs of a running study", 1, 5)
        on_section("one", 1, 2)
    last = capsys.readouterr().err.rsplit("\x1b[2K", 1)[-1]  # the final frame
    assert "runs of a running study" in last
    assert "finished study" not in last
