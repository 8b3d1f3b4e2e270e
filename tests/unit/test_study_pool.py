"""The studies' pieces on the local pool (studies.pool) give exactly the serial results."""

from __future__ import annotations

import pytest

from paradrogue.campaign.executors import LocalPoolExecutor
from paradrogue.errors import ParadrogueError
from paradrogue.studies import pool
from paradrogue.studies import station_keeping as sk


def _no_timing(x):
    """``x`` without its wall-clock entries (``wall_time_s``: the run's own timing)."""
    if isinstance(x, dict):
        return {k: _no_timing(v) for k, v in x.items() if "wall" not in k}
    if isinstance(x, list | tuple):
        return type(x)(_no_timing(v) for v in x)
    return x


def _studies():
    from paradrogue.scenarios.run import resolve_scenario
    from paradrogue.studies.wake import station_keeping as wake_rows

    return _no_timing((sk.controller_runs("bandwidth-25", (1, 2), ("lqr-paper", "lqr-ff")),
                       sk.lag_mismatch_sweep((0.5, 1.5), (1, 2, 3), families=("lqr-ff",)),
                       sk.preview_study((0.0, 0.45), seeds=(1,)),
                       wake_rows(resolve_scenario("wake-pod"), (1,), ("lqr-paper", "lqr-ff"))))


def test_pooled_studies_equal_serial() -> None:
    serial = _studies()
    with LocalPoolExecutor(2, persistent=True) as ex, pool.using(ex):
        pooled = _studies()
        assert pool.workers() == 2
    assert pooled == serial  # every float bit for bit, the same structure
    with sk.shared_runs():  # and with the runs shared between the studies
        assert _studies() == serial


def test_a_repeated_design_run_is_made_once(monkeypatch: pytest.MonkeyPatch) -> None:
    """The studies share their runs: the same arguments are run once per process (the
    result a copy), other overrides or seeds are other runs."""
    made: list[tuple] = []

    def fake(case, family, scale, seed, overrides=None):
        made.append((case, family, scale, seed, overrides))
        return {"seed": seed, "over": overrides}

    monkeypatch.setattr(sk, "_design_run", fake)
    with sk.shared_runs():
        a = sk.design_runs([("c", "mpc", 1.0, 1), ("c", "mpc", 1.0, 2), ("c", "mpc", 1.0, 1)])
        b = sk.design_runs([("c", "mpc", 1.0, 2), ("c", "mpc", 1.0, 2, {"k": 1.0}),
                            ("c", "mpc", 1, 2, None)])
        assert [m["seed"] for m in a] == [1, 2, 1] and b[1]["over"] == {"k": 1.0}
        assert made == [("c", "mpc", 1.0, 1, None), ("c", "mpc", 1.0, 2, None),
                        ("c", "mpc", 1.0, 2, {"k": 1.0})]
        a[0]["seed"] = 99  # a copy: the stored run is not changed through it
        assert sk.design_runs([("c", "mpc", 1.0, 1)])[0]["seed"] == 1
    made.clear()
    sk.design_runs([("c", "mpc", 1.0, 1), ("c", "mpc", 1.0, 1)])  # outside: every call runs
    assert len(made) == 2
    # a cache that fills up while a call stores its runs still answers that call
    from paradrogue.memo import BoundedCache

    token = sk._RUNS.set(BoundedCache(1))
    try:
        sk.design_runs([("c", "mpc", 1.0, 1)])
        got = sk.design_runs([("c", "mpc", 1.0, 1), ("c", "mpc", 1.0, 2)])
    finally:
        sk._RUNS.reset(token)
    assert [m["seed"] for m in got] == [1, 2]


def test_worker_failure_names_the_call() -> None:
    with LocalPoolExecutor(2, persistent=True) as ex, pool.using(ex):
        with pytest.raises(ParadrogueError, match="case_with_design.*failed in a worker"):
            pool.map_calls(sk.case_with_design, [("worst-case", "lqr-paper"),
                                                 ("worst-case", "no-such-design")])


def test_needs_module_level_function() -> None:
    with LocalPoolExecutor(2) as ex, pool.using(ex), pytest.raises(ValueError):
        pool.map_calls(lambda x: x, [(1,), (2,)])



def test_persistent_pool_switches_its_workers_to_another_scenario() -> None:
    """A persistent pool serves a run with another scenario in the same processes, with the
    rows a fresh pool gives, and back."""
    from campaign_standin import comparable

    from paradrogue.campaign.executors import RunTask

    def rows(ex, spec):
        tasks = [RunTask(i, 100 + i, {"turbulence_scale": 0.5 + 0.1 * i}) for i in range(6)]
        return comparable(sorted(ex.run("campaign_standin:run_one", spec, tasks,
                                        batch_size=2), key=lambda r: r["run_id"]))

    a = {"kind": "standin"}
    b = {"kind": "standin", "duration_s": 6.0}
    with LocalPoolExecutor(2, persistent=True) as ex:
        first = rows(ex, a)
        pids = sorted(w.proc.pid for w in ex._workers)
        second = rows(ex, b)
        third = rows(ex, a)
        assert len(pids) == 2 and sorted(w.proc.pid for w in ex._workers) == pids
    with LocalPoolExecutor(2) as ex:
        assert second == rows(ex, b)
    assert first != second and third == first


class _RecordingExecutor:
    """An executor that runs the tasks here, in the order it is given them, and records it."""

    n_workers = 2

    def __init__(self) -> None:
        self.given: list[int] = []

    def run(self, runner, spec, tasks, batch_size=None):
        for t in tasks:
            self.given.append(t.run_id)
            out = pool.call_task(spec, t.overrides, t.seed)
            yield {"run_id": t.run_id, "status": "ok", "metric_result": out["result"]}


def test_an_order_sets_what_the_pool_gets_first_not_the_results_order() -> None:
    """``order``: the pool is given the calls in that order (e.g. the costliest first); the
    results come back in the calls' order, as without it and as the serial run makes them."""
    import math

    calls = [(float(x),) for x in (1, 4, 9, 16)]
    serial = pool.map_calls(math.sqrt, calls)
    ex = _RecordingExecutor()
    with pool.using(ex):
        pooled = pool.map_calls(math.sqrt, calls, order=[3, 1, 0, 2])
    assert ex.given == [3, 1, 0, 2]
    assert pooled == serial == [1.0, 2.0, 3.0, 4.0]
    for bad in ([0, 1, 2], [0, 1, 2, 2], [0, 1, 2, 4]):
        with pytest.raises(ValueError, match="permutation"):
            pool.map_calls(math.sqrt, calls, order=bad)
