"""Run every study of the report and collect the sections.

Each section builder is ``fn(ctx) -> Section``; builders are listed in :data:`SECTIONS` in
the order the page shows them. ``ctx.quick`` asks for a reduced run (for the tests).

The studies' independent pieces run on the local process pool (``workers`` processes,
default one per CPU) or on the Dask scheduler at ``scheduler`` (``studies.pool``); the
results are those of a serial run. With a pool, up to :data:`SECTION_THREADS` sections run
side by side in threads of this process, so that one section's own work here (trims,
figures, a single bound) overlaps another's pooled pieces; the pool serves one map at a
time. Each section gets its own :class:`Context` (its seeds are its own defaults, as in a
serial run), and the sections' seeds and configurations are merged in page order. Each
section's result is kept in the study cache (``report.cache``) and read from it by a rerun
with nothing changed (``use_cache``).
"""

from __future__ import annotations

import concurrent.futures as _cf
import contextvars
import datetime as _dt
import os
import threading
import time
from collections.abc import Callable, Iterator
from contextlib import contextmanager
from typing import Any

from .. import __version__
from .. import progress as _progress
from . import warmup
from .context import Context, SectionBuilder, figure_png, make_figure  # noqa: F401
from .model import ReportData, Section

SECTION_THREADS = 3
"""Sections in flight at once when the studies run on a pool (module docstring)."""
STARTED_FIRST = ("station_keeping", "robustness")
"""The sections with the most pooled work, started first; the rest follow in page order
beside them, so that the sections' own work in this process (trims, figures, a single
bound) overlaps the pool's instead of being left for the end, when the pool would idle."""


SECTION_FINISHED = "report section finished"
"""Reported (``paradrogue.progress``) from a section's thread when the section ends."""


def section_builders() -> list[tuple[str, str, SectionBuilder]]:
    """(key, title, builder) for every study, in page order."""
    from . import sections

    return sections.SECTIONS


@contextmanager
def study_executor(workers: int | None = None, scheduler: str | None = None
                   ) -> Iterator[Any]:
    """The executor the studies' pieces run on for the block (``studies.pool.using``): Dask
    at ``scheduler``, else a persistent local pool of ``workers`` processes (default one per
    CPU); none (serial) for ``workers = 1``."""
    from ..campaign.executors import DaskExecutor, LocalPoolExecutor
    from ..studies import pool

    n = (os.cpu_count() or 1) if workers is None else int(workers)
    if scheduler:
        ex: Any = DaskExecutor(address=scheduler)
    elif n > 1:
        ex = LocalPoolExecutor(n, persistent=True)
    else:
        ex = None
    try:
        with pool.using(ex):
            yield ex
    finally:
        if ex is not None:
            ex.close()


def _run_section(quick: bool, key: str, title: str, fn: SectionBuilder,
                 use_cache: bool) -> tuple[Section, Context]:
    """One section in its own :class:`Context`, from the cache when it holds it
    (``use_cache``), else computed (and stored); returns the section and its context (the
    seeds and configuration it recorded). ``sec.seconds``: its wall time."""
    from . import cache

    t0 = time.perf_counter()
    ctx = Context(quick=quick)
    inputs: dict[str, Any] = {"seeds": {}}  # none given: each section's seeds are its defaults
    if use_cache:
        hit = cache.load(key, ctx.quick, inputs)
        if hit is not None:
            sec, seeds, config = hit
            ctx.seeds.update(seeds)
            ctx.config.update(config)
            sec.from_cache = True
            sec.seconds = time.perf_counter() - t0
            return sec, ctx
    sec = fn(ctx)
    sec.key, sec.title = key, title
    sec.compute_seconds = time.perf_counter() - t0
    if use_cache:
        cache.store(key, ctx.quick, (sec, dict(ctx.seeds), dict(ctx.config)), inputs)
    sec.seconds = time.perf_counter() - t0
    return sec, ctx


def _sections_side_by_side(builders: list[tuple[str, str, SectionBuilder]], quick: bool,
                           use_cache: bool, on_done: Callable[[int, str], None]
                           ) -> list[tuple[Section, Context]]:
    """Every section, up to :data:`SECTION_THREADS` at once in threads (each in a copy of
    this thread's context: the executor and the progress sink), :data:`STARTED_FIRST`
    first; the results in page order. A failure calls the others off
    (``studies.pool.Cancelled`` at their next pooled call) and is raised once they stopped.
    ``on_done(i, title)`` after the i-th finished."""
    from ..studies import pool

    cancel = threading.Event()

    def one(key: str, title: str, fn: SectionBuilder) -> tuple[Section, Context]:
        with pool.using(pool.installed(), cancel):
            try:
                return _run_section(quick, key, title, fn, use_cache)
            finally:  # from this thread: a listener may drop the section's bars
                _progress.report(SECTION_FINISHED, 1, 1)

    out: list[tuple[Section, Context] | None] = [None] * len(builders)
    first = {k: r for r, k in enumerate(STARTED_FIRST)}
    order = sorted(range(len(builders)),
                   key=lambda i: (first.get(builders[i][0], len(first)), i))
    with _cf.ThreadPoolExecutor(SECTION_THREADS, thread_name_prefix="report-section") as tp:
        futs = {tp.submit(contextvars.copy_context().run, one, *builders[i]): i
                for i in order}
        try:
            for n_done, f in enumerate(_cf.as_completed(futs), 1):
                i = futs[f]
                out[i] = f.result()
                on_done(n_done, builders[i][1])
        except BaseException:
            cancel.set()
            for f in futs:
                f.cancel()
            raise
    return [o for o in out if o is not None]


def build_report(quick: bool = False,
                 progress: Callable[[str, int, int], None] | None = None,
                 only: list[str] | None = None, workers: int | None = None,
                 scheduler: str | None = None, use_cache: bool = True) -> ReportData:
    """Run the studies and return the report data. ``progress(title, i, n)`` is called as
    the sections go (``i`` of ``n`` finished, ``title`` the last to finish; the count is
    reported to ``paradrogue.progress`` under ``"report sections"``). ``workers`` /
    ``scheduler``: where the studies' pieces run (:func:`study_executor`; with a pool the
    sections run side by side, module docstring); ``use_cache``: read and write the study
    cache."""
    import matplotlib

    matplotlib.use("Agg")
    builders = [b for b in section_builders() if only is None or b[0] in only]
    n = len(builders)

    def tell(title: str, i: int) -> None:
        if progress is not None:
            progress(title, i, n)
        _progress.report("report sections", i, n)

    done: list[tuple[Section, Context]] = []
    with study_executor(workers, scheduler) as ex:
        if ex is None or n < 2:
            for i, (key, title, fn) in enumerate(builders):
                tell(title, i)
                done.append(_run_section(quick, key, title, fn, use_cache))
        else:
            tell("starting", 0)
            # the full report: the optional-path kernels compiled beside the early sections
            # (report.warmup; the quick report needs too few of them to gain)
            ahead = warmup.start() if scheduler is None and not quick else None
            try:
                done = _sections_side_by_side(builders, quick, use_cache,
                                              lambda i, title: tell(title, i))
            finally:
                warmup.stop(ahead)
    tell("done", n)
    seeds: dict[str, int] = {}
    config: dict[str, Any] = {}
    for _, c in done:  # page order: the serial run's
        for k, v in c.seeds.items():
            seeds.setdefault(k, v)
        config.update(c.config)
    now = _dt.datetime.now(_dt.UTC).strftime("%Y-%m-%d %H:%M:%S UTC")
    return ReportData(__version__, now, quick, seeds, config, [sec for sec, _ in done])
