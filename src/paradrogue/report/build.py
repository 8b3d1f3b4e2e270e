"""Run every study of the report and collect the sections.

Each section builder is ``fn(ctx) -> Section``; builders are listed in :data:`SECTIONS` in
the order the page shows them. ``ctx.quick`` asks for a reduced run (for the tests).
"""

from __future__ import annotations

import datetime as _dt
import time
from collections.abc import Callable

from .. import __version__
from .context import Context, SectionBuilder, figure_png, make_figure  # noqa: F401
from .model import ReportData, Section


def section_builders() -> list[tuple[str, str, SectionBuilder]]:
    """(key, title, builder) for every study, in page order."""
    from . import sections

    return sections.SECTIONS


def build_report(quick: bool = False,
                 progress: Callable[[str, int, int], None] | None = None,
                 only: list[str] | None = None) -> ReportData:
    """Run the studies and return the report data. ``progress(title, i, n)`` is called before
    each section."""
    import matplotlib

    matplotlib.use("Agg")
    ctx = Context(quick=quick)
    builders = [b for b in section_builders() if only is None or b[0] in only]
    out: list[Section] = []
    for i, (key, title, fn) in enumerate(builders):
        if progress is not None:
            progress(title, i, len(builders))
        t0 = time.perf_counter()
        sec = fn(ctx)
        sec.key, sec.title = key, title
        sec.seconds = time.perf_counter() - t0
        out.append(sec)
    if progress is not None:
        progress("done", len(builders), len(builders))
    now = _dt.datetime.now(_dt.UTC).strftime("%Y-%m-%d %H:%M:%S UTC")
    return ReportData(__version__, now, quick, dict(ctx.seeds), dict(ctx.config), out)
