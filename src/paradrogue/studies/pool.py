"""The studies' independent pieces (one closed-loop run, the bound of one seed, ...) on every
core: :func:`map_calls` runs ``fn(*args)`` for each argument tuple on the executor installed
with :func:`using` (the campaign executors: the local process pool, or Dask when a scheduler
is given), in this process when none is installed, or for a single call while another
thread's map holds the executor. Results come back in argument order and are the very
objects the call returned (pickled), so a pooled study returns what the serial one does.

``fn`` must be a module-level function (the workers import it by name). A call that raises
in a worker raises :class:`paradrogue.errors.ParadrogueError` here, naming the call.

Several threads may share one installed executor (the report's sections run side by side):
one map holds it at a time (a lock), the others wait for it, and a map of a thread whose
work was called off (the ``cancel`` event of :func:`using`) stops at its next call or row
with :class:`Cancelled`.
"""

from __future__ import annotations

import base64
import pickle
import threading
from collections.abc import Callable, Iterator, Sequence
from contextlib import contextmanager
from contextvars import ContextVar
from typing import Any

from .. import progress
from ..errors import ParadrogueError

RUNNER = "paradrogue.studies.pool:call_task"
_EXECUTOR: ContextVar[Any] = ContextVar("paradrogue_study_executor", default=None)
_CANCEL: ContextVar[threading.Event | None] = ContextVar("paradrogue_study_cancel",
                                                          default=None)
# one map at a time on an executor shared by threads (the executors are not re-entrant)
_EXECUTOR_LOCK = threading.Lock()


class Cancelled(ParadrogueError):
    """The work of this thread was called off (another section failed, or an interrupt)."""


@contextmanager
def using(executor: Any, cancel: threading.Event | None = None) -> Iterator[None]:
    """Run the :func:`map_calls` of the block on ``executor`` (a campaign ``Executor``; None:
    serially in this process). ``cancel``: when set, the block's maps stop at their next call
    or row (:class:`Cancelled`)."""
    token = _EXECUTOR.set(executor)
    ctoken = _CANCEL.set(cancel if cancel is not None else _CANCEL.get())
    try:
        yield
    finally:
        _CANCEL.reset(ctoken)
        _EXECUTOR.reset(token)


def check_cancelled() -> None:
    """Raise :class:`Cancelled` if this thread's work was called off (:func:`using`)."""
    ev = _CANCEL.get()
    if ev is not None and ev.is_set():
        raise Cancelled("called off")


@contextmanager
def holding_executor() -> Iterator[None]:
    """Hold the shared executor for one map (or one campaign run on it), waiting for another
    thread's to finish (and stopping the wait if this thread's work is called off)."""
    while not _EXECUTOR_LOCK.acquire(timeout=0.2):
        check_cancelled()
    try:
        yield
    finally:
        _EXECUTOR_LOCK.release()


def installed() -> Any:
    """The executor installed with :func:`using` (None: none, the calls run serially)."""
    return _EXECUTOR.get()


def workers() -> int:
    """How many processes the installed executor runs (1 when none is installed)."""
    ex = _EXECUTOR.get()
    return 1 if ex is None else max(1, int(getattr(ex, "n_workers", 1)))


def _ref(fn: Callable) -> str:
    ref = f"{fn.__module__}:{fn.__qualname__}"
    if "<" in fn.__qualname__ or "." in fn.__qualname__:
        raise ValueError(f"map_calls needs a module-level function, not {ref}")
    return ref


def call_task(scenario_spec: dict, overrides: dict, seed: int) -> dict[str, str]:
    """The executors' run function: ``overrides = {"fn": "module:function", "args": [...]}``;
    the call's result, pickled, under ``result`` (a string, as the executors' rows hold)."""
    from ..campaign.executors import resolve_runner

    out = resolve_runner(overrides["fn"])(*overrides["args"])
    return {"result": base64.b64encode(pickle.dumps(out, protocol=pickle.HIGHEST_PROTOCOL)
                                       ).decode("ascii")}


def _check_order(order: Sequence[int] | None, n: int) -> list[int] | None:
    if order is None:
        return None
    out = [int(i) for i in order]
    if sorted(out) != list(range(n)):
        raise ValueError(f"order must be a permutation of range({n}), not {list(order)!r}")
    return out


def run_calls(pairs: Sequence[tuple[Callable, Sequence[Any]]], label: str | None = None,
              workers: int | None = None, order: Sequence[int] | None = None) -> list[Any]:
    """``[fn(*args) for fn, args in pairs]``, on the installed executor when there is one
    (a single call only while no other thread's map holds it; module docstring); with none
    installed, ``workers`` > 1 runs them on a local pool of that many processes started for
    this call. ``label``: progress is reported under it, one unit per finished call.
    ``order``: the order the pool is given the calls in (a permutation of their indices;
    default as given), e.g. the costliest first, so that no long call runs alone at the end
    of the map while the other workers wait; the results are in the calls' order either
    way, and a serial run makes them as given."""
    pairs = [(fn, tuple(a)) for fn, a in pairs]
    sequence = _check_order(order, len(pairs))
    name = label or "study runs"
    ex = _EXECUTOR.get()
    if ex is None and workers is not None and workers > 1 and len(pairs) > 1:
        from ..campaign.executors import LocalPoolExecutor

        with LocalPoolExecutor(min(int(workers), len(pairs))) as own, using(own):
            return run_calls(pairs, label, order=sequence)
    if ex is not None and len(pairs) == 1 and getattr(ex, "n_workers", 1) >= 2 and \
            _EXECUTOR_LOCK.acquire(blocking=False):
        # a single call goes to the pool when no other thread's map holds it: this thread
        # (the report's main process) is left to the other sections' work meanwhile
        try:
            return _on_executor(ex, pairs, name)
        finally:
            _EXECUTOR_LOCK.release()
    if ex is None or len(pairs) < 2 or getattr(ex, "n_workers", 1) < 2:
        out = []
        for k, (fn, a) in enumerate(pairs):
            check_cancelled()
            out.append(fn(*a))
            progress.report(name, k + 1, len(pairs))
        return out
    with holding_executor():
        return _on_executor(ex, pairs, name, sequence)


def _on_executor(ex: Any, pairs: list[tuple[Callable, tuple]], name: str,
                 order: list[int] | None = None) -> list[Any]:
    """The calls on ``ex``, whose lock the caller holds, given to it in ``order``."""
    from ..campaign.executors import RunTask

    refs = [_ref(fn) for fn, _ in pairs]
    tasks = [RunTask(i, 0, {"fn": refs[i], "args": list(pairs[i][1])})
             for i in (range(len(pairs)) if order is None else order)]
    res: list[Any] = [None] * len(pairs)
    done = 0
    progress.report(name, 0, len(pairs))
    check_cancelled()
    for row in ex.run(RUNNER, {}, tasks, batch_size=1):
        check_cancelled()
        i = int(row["run_id"])
        if row["status"] != "ok":
            raise ParadrogueError(f"{refs[i]}{pairs[i][1]!r} failed in a worker: "
                                  f"{row['error_type']}: {row['error']}")
        res[i] = pickle.loads(base64.b64decode(row["metric_result"]))
        done += 1
        progress.report(name, done, len(pairs))
    return res


def map_calls(fn: Callable, calls: Sequence[Sequence[Any]], label: str | None = None,
              workers: int | None = None, order: Sequence[int] | None = None) -> list[Any]:
    """``[fn(*args) for args in calls]`` (:func:`run_calls`)."""
    return run_calls([(fn, a) for a in calls], label or fn.__name__, workers, order)


__all__ = ["map_calls", "run_calls", "using", "installed", "workers", "call_task", "RUNNER",
           "Cancelled", "holding_executor", "check_cancelled"]
