"""`paradrogue campaign FILE --runs N --out DIR` and `paradrogue campaign replay DIR RUN_ID`."""

from __future__ import annotations

import json
import sys
from pathlib import Path
from typing import Any

import click

from ..errors import InputError, check_finite, check_positive, warn
from .common import OutPath, atomic_path, check_output, echo_json, progress_wanted, to_jsonable

EXIT_ALL_FAILED = 3  # a campaign none of whose stored runs succeeded


class _DefaultRunGroup(click.Group):
    """A group whose first argument, when it is not a subcommand, is the campaign FILE of
    the default subcommand ``run``."""

    def parse_args(self, ctx: click.Context, args: list[str]) -> list[str]:
        if args and args[0] not in self.commands and args[0] not in ("-h", "--help"):
            args = ["run", *args]
        return super().parse_args(ctx, args)


@click.group("campaign", cls=_DefaultRunGroup, invoke_without_command=False)
def campaign() -> None:
    """Monte Carlo campaigns: `campaign FILE --runs N --out DIR` runs one (the default
    subcommand `run`), `campaign replay DIR RUN_ID` re-runs one run and checks its metrics."""


def _summary_figure(rows: list[dict[str, Any]], summary: dict[str, Any]):
    from ..campaign.summary import HEADLINE_METRICS
    from ..plots import new_figure, tight_layout

    ok = [r for r in rows if r.get("status") == "ok"]
    fig, axes = new_figure(2, 2, figsize=(10, 7))
    tol = summary["hold_tolerance_m"]
    for ax, (name, label) in zip(axes.flat, HEADLINE_METRICS.items(), strict=True):
        vals = [r.get(f"metric_{name}") for r in ok]
        x = [v for v in vals if isinstance(v, int | float)]
        n_null = len(vals) - len(x)
        if x:
            ax.hist(x, bins=min(40, max(5, len(x) // 5)), color="tab:blue", alpha=0.8)
        else:
            ax.text(0.5, 0.5, "not reported", ha="center", va="center",
                    transform=ax.transAxes)
        if name == "max_error_after_5s_m":
            ax.axvline(tol, color="tab:red", ls="--", label=f"{tol:g} m")
            ax.legend()
        extra = f" ({n_null} never)" if name == "time_within_5cm_s" and n_null else ""
        ax.set_xlabel(label)
        ax.set_ylabel("runs")
        ax.set_title(f"{name}{extra}", fontsize=9)
    hold = summary.get("hold")
    title = f"{summary['n_runs']} runs, {summary['n_failed']} failed"
    if hold:
        lo, hi = hold["ci95"]
        title += (f"; P(hold {tol * 100:g} cm after 5 s) = {hold['probability']:.3f} "
                  f"[{lo:.3f}, {hi:.3f}]")
    fig.suptitle(title, fontsize=10)
    tight_layout(fig)
    return fig


def write_summary(out_dir: Path, hold_tolerance_m: float, headline: str = "hold",
                  **limits: float) -> dict[str, Any]:
    """Write summary.json and summary.png into ``out_dir`` from the stored runs (``limits``:
    the campaign file's contact load limits, campaign.summary.summarize)."""
    from ..campaign.store import RunStore
    from ..campaign.summary import summarize
    from ..plots import save_figure

    rows = RunStore(out_dir).read_rows()
    summary = summarize(rows, hold_tolerance_m, headline, **limits)
    with atomic_path(out_dir / "summary.json") as tmp:
        tmp.write_text(json.dumps(to_jsonable(summary), indent=2, allow_nan=False),
                       encoding="utf-8")
    save_figure(_summary_figure(rows, summary), out_dir / "summary.png", dpi=110)
    return summary


def _print_summary(summary: dict[str, Any], out_dir: Path) -> None:
    hold = summary.get("hold")
    click.echo(f"{summary['n_runs']} runs stored in {out_dir}: {summary['n_ok']} ok, "
               f"{summary['n_failed']} failed")
    head = summary.get("headline")
    if head and head["name"] != "hold":  # the campaign's own headline ([summary] headline)
        lo, hi = head["ci95"]
        click.echo(f"{head['label']} = {head['probability']:.4f}  (95% CI {lo:.4f}..{hi:.4f};"
                   f" {head['k']} of {head['n']})")
    elif hold:
        lo, hi = hold["ci95"]
        click.echo(f"P(error <= {summary['hold_tolerance_m']:g} m after 5 s) = "
                   f"{hold['probability']:.4f}  (95% CI {lo:.4f}..{hi:.4f}; "
                   f"{hold['n_holding']} of {summary['n_runs']})")
    for name, d in summary["metrics"].items():
        if "median" in d:
            null = f", {d['n_null']} null" if d["n_null"] else ""
            click.echo(f"  {name:28s} median {d['median']:.4g}  p95 {d['p95']:.4g}  "
                       f"max {d['max']:.4g}{null}")
    cap = summary.get("capture")
    if cap:  # [receiver] runs: P(capture) per (mode, turbulence) (campaign.summary)
        for c in cap["cells"]:
            lab = ", ".join(str(c[g]) for g in cap["groups"]) or "all runs"
            lo, hi = c["ci95"]
            med = c["miss_distance_m"].get("median")
            med_txt = "" if med is None else f"; median miss {med:.3f} m"
            click.echo(f"  P(capture | {lab}) = {c['p_capture']:.3f}  (95% CI {lo:.3f}.."
                       f"{hi:.3f}; {c['n_captured']} of {c['n']}, {c['n_rim_strike']} rim "
                       f"strikes{med_txt})")
    for t, k in summary["failures"]["by_type"].items():
        click.echo(f"  failed: {k} x {t}")


def _report_failures(summary: dict[str, Any], out_dir: Path) -> None:
    """A warning on stderr whenever runs failed; exit 3 when none succeeded."""
    n_failed, n = summary["n_failed"], summary["n_runs"]
    if n_failed:
        kinds = ", ".join(f"{k} x {t}" for t, k in summary["failures"]["by_type"].items())
        warn(f"{n_failed} of {n} runs stored in {out_dir} failed ({kinds}); their errors are "
             "in the error column and summary.json")
    if n and not summary["n_ok"]:
        click.echo(f"error: every run failed ({n_failed} of {n})", err=True)
        sys.exit(EXIT_ALL_FAILED)


@campaign.command("run")
@click.argument("file", type=click.Path(dir_okay=False))
@click.option("--runs", "n_runs", type=int, required=True, help="Number of runs N.")
@click.option("--out", "out_dir", type=OutPath(file_okay=False), required=True,
              help="Campaign directory (manifest, runs/*.parquet, summary).")
@click.option("--workers", type=int, default=None,
              help="Local worker processes [default: number of CPUs].")
@click.option("--scheduler", default=None, help="Dask scheduler address (tcp://host:8786).")
@click.option("--dask-local", "dask_local", type=int, default=None,
              help="Start a local Dask cluster of K worker processes.")
@click.option("--resume", is_flag=True, help="Continue the campaign stored in --out.")
@click.option("--seed", type=click.IntRange(min=0), default=None,
              help="Root entropy, an integer >= 0 (overrides the file's `seed`).")
@click.option("--batch-size", type=int, default=None, help="Runs per task [auto].")
@click.option("--max-attempts", type=int, default=3, show_default=True,
              help="Attempts for a run whose worker process dies (local pool).")
@click.option("--connect-timeout", "connect_timeout_s", type=float, default=5.0,
              show_default=True, help="Seconds to wait for the Dask scheduler.")
@click.option("--progress/--no-progress", "show_progress", default=None,
              help="Progress bar on stderr [default: when stderr is a terminal].")
@click.option("--json", "as_json", is_flag=True, help="Print the summary as JSON.")
def run_cmd(file: str, n_runs: int, out_dir: str, workers: int | None, scheduler: str | None,
            dask_local: int | None, resume: bool, seed: int | None, batch_size: int | None,
            max_attempts: int, connect_timeout_s: float, show_progress: bool | None,
            as_json: bool) -> None:
    """Run campaign FILE: N seeded runs, streamed to DIR/runs/*.parquet, then a summary."""
    from ..campaign.executors import DaskExecutor, LocalPoolExecutor
    from ..campaign.runner import open_store, prepare_file, run_campaign

    if n_runs < 1:
        raise InputError("runs", n_runs, "must be >= 1")
    if scheduler is not None and dask_local is not None:
        raise InputError("scheduler", scheduler, "give --scheduler or --dask-local, not both")
    if (scheduler or dask_local is not None) and workers is not None:
        raise InputError("workers", workers, "applies to the local pool; a Dask run takes "
                         "its workers from the cluster")
    if batch_size is not None and batch_size < 1:
        raise InputError("batch_size", batch_size, "must be >= 1")
    if max_attempts < 1:
        raise InputError("max_attempts", max_attempts, "must be >= 1")
    if workers is not None and workers < 1:
        raise InputError("workers", workers, "must be >= 1")
    if dask_local is not None and dask_local < 1:
        raise InputError("dask_local", dask_local, "must be >= 1")
    check_positive("connect_timeout", connect_timeout_s, "s")
    check_output("out", out_dir, is_dir=True)
    out = Path(out_dir)
    prepared = prepare_file(file, seed=seed)
    open_store(prepared, out, resume, seed is not None)   # refuse a bad --out before any work
    from ..campaign.runner import check_campaign_resources

    check_campaign_resources(prepared, out, n_runs)
    if scheduler is not None or dask_local is not None:
        executor: Any = DaskExecutor(scheduler, dask_local, connect_timeout_s=connect_timeout_s)
    else:
        executor = LocalPoolExecutor(workers, max_attempts=max_attempts)

    from rich.console import Console
    from rich.progress import (
        BarColumn,
        MofNCompleteColumn,
        Progress,
        TextColumn,
        TimeElapsedColumn,
        TimeRemainingColumn,
    )

    console = Console(stderr=True, force_terminal=show_progress or None)
    progress = Progress(TextColumn("campaign"), BarColumn(), MofNCompleteColumn(),
                        TextColumn("{task.fields[failed]} failed"), TimeElapsedColumn(),
                        TimeRemainingColumn(), console=console,
                        disable=not progress_wanted(show_progress))
    state: dict[str, Any] = {"failed": 0}

    def on_start(n_before: int, n_todo: int) -> None:
        state["task"] = progress.add_task("runs", total=n_before + n_todo,
                                          completed=n_before, failed=0)

    def on_row(row: dict[str, Any]) -> None:
        state["failed"] += row["status"] != "ok"
        progress.update(state["task"], advance=1, failed=state["failed"])

    try:
        with executor, progress:
            outcome = run_campaign(prepared, out, n_runs, executor, resume=resume,
                                   seed_given=seed is not None, batch_size=batch_size,
                                   on_start=on_start, on_row=on_row)
    except KeyboardInterrupt:   # Ctrl-C: say what the store holds and how to go on
        from ..campaign.store import RunStore

        held = len(RunStore(out).completed_ids()) if RunStore(out).exists() else 0
        click.echo(f"interrupted: {held} of {n_runs} runs stored in {out}; `paradrogue "
                   f"campaign {file} --runs {n_runs} --out {out} --resume` runs the rest",
                   err=True)
        raise
    summary = write_summary(out, prepared.spec.summary.hold_tolerance_m,
                            prepared.spec.summary.headline, **prepared.spec.summary.limits())
    summary["new_runs"] = outcome.n_new
    summary["root_entropy"] = str(outcome.root)
    if as_json:
        echo_json(summary)
    else:
        click.echo(f"ran {outcome.n_new} runs ({outcome.n_failed_new} failed), "
                   f"{outcome.n_before} already stored; root entropy {outcome.root}")
        _print_summary(summary, out)
        click.echo(f"wrote {out / 'summary.json'} and {out / 'summary.png'}")
    _report_failures(summary, out)


@campaign.command("replay", context_settings={"ignore_unknown_options": True})
@click.argument("out_dir", type=click.Path(file_okay=False))
@click.argument("run_id", type=int)   # "-1" reaches here (not an option) and is refused below
@click.option("--rtol", type=float, default=1e-9, show_default=True,
              help="Relative tolerance of the metric comparison.")
@click.option("--json", "as_json", is_flag=True, help="Print the comparison as JSON.")
def replay_cmd(out_dir: str, run_id: int, rtol: float, as_json: bool) -> None:
    """Re-run RUN_ID of the campaign in OUT_DIR; exit 1 if its metrics differ."""
    from ..campaign.runner import replay_run

    if run_id < 0:
        raise InputError("run_id", run_id, "must be >= 0 (the runs are numbered 0..N-1)")
    if check_finite("rtol", rtol) < 0.0:
        raise InputError("rtol", rtol, "must be >= 0")
    rep = replay_run(out_dir, run_id, rtol=rtol)
    if as_json:
        echo_json({"run_id": rep.run_id, "seed": rep.seed, "matches": rep.matches,
                   "checks": [{"name": n, "stored": a, "replayed": b, "match": ok}
                              for n, a, b, ok in rep.checks],
                   "error": rep.replayed.get("error")})
    else:
        click.echo(f"run {rep.run_id} (seed {rep.seed}):")
        for n, a, b, ok in rep.checks:
            click.echo(f"  {'ok  ' if ok else 'DIFF'} {n:36s} stored {a!r:>24}  "
                       f"replayed {b!r:>24}")
        click.echo("replay matches" if rep.matches else "replay DIFFERS from the stored run")
    if not rep.matches:
        sys.exit(1)


COMMANDS = {"campaign": campaign}
