"""`paradrogue report`: run every study and write the HTML page, PNGs and results.json."""

from __future__ import annotations

import json
import threading
from collections.abc import Callable, Iterator
from contextlib import contextmanager
from pathlib import Path
from typing import Any

import click

from .common import OutPath

REPORT_FILES = frozenset({"report.html", "results.json", "figures"})  # what --out receives


@click.command("report")
@click.option("--out", "out_dir", default="report", show_default=True,
              type=OutPath(file_okay=False), help="Output directory.")
@click.option("--quick", is_flag=True, help="Reduced studies (about half a minute on 2 cores).")
@click.option("--progress/--no-progress", "show_progress", default=None,
              help="Progress bars with ETAs on stderr [default: when stderr is a terminal].")
@click.option("--no-cache", "no_cache", is_flag=True,
              help="Recompute every section (the study cache is neither read nor written).")
@click.option("--workers", type=click.IntRange(min=1), default=None,
              help="Processes for the studies' independent pieces [default: one per CPU].")
@click.option("--scheduler", default=None, metavar="ADDRESS",
              help="Run the studies' pieces on this Dask scheduler instead.")
def report(out_dir: str, quick: bool, show_progress: bool | None, no_cache: bool,
           workers: int | None, scheduler: str | None) -> None:
    """Reproduce the paper's studies and write report.html, figures and results.json.

    A rerun with nothing changed reads each section from the study cache under the user's
    cache directory ($PARADROGUE_CACHE_DIR overrides it); the page says which."""
    from ..errors import InputError
    from ..io import replaced_dir
    from ..report.build import build_report
    from ..report.html import render_html, results_json

    out = Path(out_dir)
    # the report replaces --out as a whole (no stale figures): refuse, before any study
    # runs, a directory that holds anything but a previous report's files (--out . or ~
    # would otherwise be deleted, with everything in it, after the studies)
    if out.is_dir():
        other = sorted(p.name for p in out.iterdir() if p.name not in REPORT_FILES)
        if other:
            shown = ", ".join(other[:3]) + (", ..." if len(other) > 3 else "")
            raise InputError("out", out_dir, f"exists and holds files that are not a "
                             f"report's ({shown}); the report replaces --out: give a new or "
                             "empty directory, or a previous report's")
    # the report is staged where it will land, made now, before any study (a read-only
    # mount, a path through a file, --out . are found here, not after the studies), and
    # replaces --out as a whole only when complete (io.replaced_dir)
    with replaced_dir(out_dir, "out", REPORT_FILES) as tmp:
        with report_progress(show_progress) as progress:
            data = build_report(quick=quick, progress=progress, workers=workers,
                                scheduler=scheduler, use_cache=not no_cache)
        (tmp / "figures").mkdir()
        for s in data.sections:
            for f in s.figures:
                (tmp / "figures" / f"{f.name}.png").write_bytes(f.png)
        (tmp / "report.html").write_text(render_html(data), encoding="utf-8")
        (tmp / "results.json").write_text(json.dumps(results_json(data), indent=2))
    paper_claims = [c for c in data.claims if not c.beyond_paper]
    n_ok = sum(1 for c in paper_claims if c.holds)
    n_no = sum(1 for c in paper_claims if c.holds is False)
    click.echo(f"wrote {out / 'report.html'}: {len(paper_claims)} claims of the paper, "
               f"{n_ok} hold, {n_no} do not, {len(paper_claims) - n_ok - n_no} not comparable")


@contextmanager
def report_progress(show_progress: bool | None) -> Iterator[Callable[[str, int, int], None]]:
    """Bars on stderr (when wanted, cli.common.progress_wanted): the sections, each with its
    elapsed time and an ETA (from the previous sections' pace), and the current study's
    pieces (the pooled runs and bounds, ``paradrogue.progress``) with theirs. Yields the
    ``progress(title, i, n)`` callback of ``build_report``."""
    import rich.progress as rp
    from rich.console import Console

    from .. import progress as _progress
    from ..report.build import SECTION_FINISHED
    from .common import progress_wanted

    if not progress_wanted(show_progress):
        with _progress.listening(None):
            yield lambda title, i, n: None
        return
    bars = rp.Progress(rp.TextColumn("{task.description}"), rp.BarColumn(),
                       rp.MofNCompleteColumn(), rp.TimeElapsedColumn(), rp.TextColumn("ETA"),
                       rp.TimeRemainingColumn(),
                       console=Console(stderr=True, force_terminal=show_progress or None),
                       transient=False)
    # (thread, label) -> its bar: the studies of every section in flight, each section
    # reporting from its own thread; a section's bars go when it ends
    steps: dict[tuple[int, str], Any] = {}
    lock = threading.Lock()
    sections = bars.add_task("report", total=None)

    def drop(keys: list[tuple[int, str]]) -> None:
        for k in keys:
            bars.remove_task(steps.pop(k))

    def on_section(title: str, i: int, n: int) -> None:
        what = "" if title in ("starting", "done") else f", last done: {title}"
        bars.update(sections, description=f"report [{i}/{n} sections{what}]", completed=i,
                    total=n)
        if title == "done":
            with lock:
                drop(list(steps))

    def sink(label: str, done: float, total: float | None) -> None:
        if label == "report sections":
            return
        me = threading.get_ident()
        with lock:
            if label == SECTION_FINISHED:
                drop([k for k in steps if k[0] == me])
                return
            if (me, label) not in steps:
                steps[(me, label)] = bars.add_task(f"  {label}", total=total)
            bars.update(steps[(me, label)], completed=done, total=total)
            if total is not None and done >= total:
                drop([(me, label)])

    with bars, _progress.listening(sink):
        yield on_section


COMMANDS = {"report": report}
