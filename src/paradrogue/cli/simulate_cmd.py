"""`paradrogue simulate NAME|FILE [--no-control] [--seed N] [--out DIR] [--json]`."""

from __future__ import annotations

from pathlib import Path

import click

from ..io import check_file_names
from .common import OutPath, check_output, echo_json, progress_bar, progress_option, staged_dir

METRIC_KEYS = ("max_error_m", "max_error_after_5s_m", "time_within_5cm_s", "rms_error_m",
               "rms_error_after_5s_m", "max_actuator_rate_deg_s", "saturated_fraction",
               "authority_exhausted_fraction", "seed")


# --format name -> (SimulationResult method, file suffix)
_WRITERS = {"csv": ("to_csv", ".csv"), "hdf5": ("to_hdf5", ".h5"), "mat": ("to_mat", ".mat")}
# every file --out may receive (checked before the run: none may be a directory there)
OUT_FILES = ("timeseries.csv", "timeseries.h5", "timeseries.mat", "timeseries.png",
             "actuators.png", "timeseries-control.csv", "timeseries-no-control.csv",
             "fig12-error.png", "fig11-forebody.png", "capture.png", "contact.png")


def _num(v, fmt: str, scale: float = 1.0) -> str:
    """``v * scale`` formatted, or "n/a" for a metric the run has none of (a run shorter
    than 5 s has no "after 5 s" window)."""
    return "n/a" if v is None else format(v * scale, fmt)


def _summary_lines(name: str, summary: dict, m: dict, seed: int, wall: float) -> list[str]:
    """The text summary of a run (formatted before any file lands in --out)."""
    tw = summary["time_within_5cm_s"]
    mode = f"control {summary['controller']}" if summary["control"] else "no control"
    lines = [f"{name} ({mode}, "
             f"seed {seed}): {summary['duration_s']:g} s in {wall * 1e3:.1f} ms; "
             f"max error {_num(m['max_error_m'], '.3f')} m, after 5 s "
             f"{_num(m['max_error_after_5s_m'], '.3f')} m, "
             f"within 5 cm from {'never' if tw is None else f'{tw:.2f} s'}, "
             f"rms {_num(m['rms_error_m'], '.3f')} m, max rate "
             f"{_num(m['max_actuator_rate_deg_s'], '.1f')} deg/s, "
             f"rms after 5 s {_num(m['rms_error_after_5s_m'], '.3f')} m, "
             f"saturated {_num(m['saturated_fraction'], '.0f', 100)} % "
             f"(authority exhausted {_num(m['authority_exhausted_fraction'], '.0f', 100)} %)"]
    if summary.get("crossing") is not None:  # [receiver] enabled (docs/receiver.md)
        if summary["crossing"]:
            state = "captured" if summary["captured"] else "rim strike" if \
                summary["rim_strike"] else "miss"
            avoid = "" if summary.get("avoid_time_s") is None else \
                f"; avoidance from {summary['avoid_time_s']:.1f} s"
            lines.append(f"  probe: {state} at {summary['contact_time_s']:.2f} s, miss "
                         f"{summary['miss_distance_m']:.3f} m, closure "
                         f"{summary['closure_mps']:.2f} m/s, nearest the rim "
                         f"{summary['min_probe_rim_distance_m']:.3f} m{avoid}")
        else:
            lines.append("  probe: did not reach the drogue within the run")
    return lines


def _overview_plot(res, path: Path) -> None:
    from ..plots import new_figure, save_figure, tight_layout

    t = res.t_s
    fig, axs = new_figure(4, 1, figsize=(8, 10), sharex=True)
    axs[0].plot(t, res["error_e_m"], label="east")
    axs[0].plot(t, res["error_d_m"], label="down")
    axs[0].set_ylabel("ball joint minus\nreference [m]")
    axs[0].legend(loc="best")
    axs[1].plot(t, res["alpha_deg"], label="alpha")
    axs[1].plot(t, res["beta_deg"], label="beta")
    axs[1].set_ylabel("[deg]")
    axs[1].legend(loc="best")
    axs[2].plot(t, res["hose_tension_N"])
    axs[2].set_ylabel("hose tension\nat tanker [N]")
    axs[3].step(t, res["friction_mode"], where="post")
    axs[3].set_ylabel("joint mode\n0 stick 1 slip")
    axs[3].set_xlabel("time [s]")
    fig.suptitle(f"paradrogue simulate: {res.meta.get('scenario', '')}")
    tight_layout(fig)
    save_figure(fig, path, dpi=110)


@click.command("simulate")
@click.argument("scenario", type=str)
@click.option("--no-control", is_flag=True, help="Run with the controller off (actuators "
              "fixed at the trim setting), against the same reference.")
@click.option("--seed", type=click.IntRange(0, 2**63 - 1), default=None,
              help="Turbulence seed (default: the scenario's turbulence.seed).")
@click.option("--out", "out_dir", type=OutPath(file_okay=False, path_type=Path),
              default=None, help="Write time histories (see --format) and plots here.")
@click.option("--format", "formats", type=str, default="csv,hdf5", show_default=True,
              help="Time-history files written with --out, comma-separated: csv, hdf5, mat "
                   "(MATLAB v5: the channels, with units and descriptions as structs).")
@click.option("--json", "as_json", is_flag=True, help="Print the metrics as JSON.")
@click.option("--design", type=str, default=None,
              help="Override [controller] design (lqr-paper, lqr-paper-lag, lqr-hose, "
                   "lqr-hose-lag, lqr-ff, lqr-ff-lag, mpc, ...); "
                   "enables the controller.")
@click.option("--factory", type=str, default=None,
              help="Your own controller: 'mine.py:make' (a file, relative to the working "
                   "directory) or 'module:function'; make() returns the controller "
                   "(design 'python', enables the controller).")
@click.option("--rate-limit-deg-s", "rate_limit", type=float, default=None,
              help="Lagged, rate-limited actuators at this rate [deg/s], the bandwidth from "
                   "the paper's pairing (0.7/1.5/3 Hz at 10/25/50 deg/s, interpolated).")
@click.option("--record-every", "record_every", type=int, default=None,
              help="Record every N-th step (overrides run.record_every): long runs in less "
                   "memory; the metrics are computed from the records.")
@progress_option
def simulate(scenario: str, no_control: bool, seed: int | None, out_dir: Path | None,
             formats: str, as_json: bool, design: str | None, factory: str | None,
             rate_limit: float | None, record_every: int | None,
             show_progress: bool | None) -> None:
    """Run SCENARIO (a builtin name such as worst-case, or a TOML file).

    The error is the ball joint's position minus the reference (natural catenary plus the
    commanded offset) in the east-down plane (docs/closed_loop.md). With --out and a
    controller in the scenario, the controller-off run is made too for the Fig. 12 plot."""
    from ..scenarios.overrides import with_design, with_rate_limit
    from ..scenarios.run import check_run_resources, prepare, simulate_prepared
    from ..scenarios.run import resolve_scenario as resolve
    from ..studies.closed_loop import metrics

    fmts = [f.strip().lower() for f in formats.split(",") if f.strip()]
    bad = sorted(set(fmts) - set(_WRITERS))
    if bad or not fmts:
        raise click.BadParameter(f"{formats!r}: choose from {', '.join(_WRITERS)}",
                                 param_hint="--format")
    if out_dir is not None:
        check_output("out", out_dir, is_dir=True)   # before any work
        check_file_names("out", out_dir, list(OUT_FILES))
    sc = resolve(scenario)
    if record_every is not None:
        sc = sc.with_changes({"run": {"record_every": record_every}})
    if rate_limit is not None:
        sc = with_rate_limit(sc, rate_limit)
    if design is not None and factory is not None and design != "python":
        raise click.BadParameter(f"--design {design} with --factory: a factory is design "
                                 "'python'", param_hint="--factory")
    if design is not None:
        sc = with_design(sc, design)
    if factory is not None:
        from ..plugins import file_relative_ref
        from ..scenarios.controllers import make_controller

        ref = file_relative_ref(factory, Path.cwd())
        make_controller(ref, "factory")  # imported, called and checked before any work
        sc = with_design(sc, "python", factory=ref)
    # --out with a controller holds the run with and without control at once
    check_run_resources(sc, copies=2 if out_dir is not None and sc.controller.enabled else 1)
    with progress_bar(show_progress, f"simulate {sc.name}"):
        prep = prepare(sc, seed, control=not no_control)
        res, wall = simulate_prepared(prep)
    from ..metrics import run_summary

    m = metrics(res)
    full = run_summary(res)
    summary = {k: full[k] for k in METRIC_KEYS}
    for k in ("scenario", "control", "controller", "duration_s"):
        summary[k] = full[k]
    summary["wall_time_s"] = wall
    from ..capture import CAPTURE_KEYS

    summary.update({k: full[k] for k in CAPTURE_KEYS if k in full})
    for k in ("reference_joint_ned_m", "catenary_joint_ned_m", "u_trim_deg",
              "final_joint_ned_m", "max_abs_error_east_m", "max_abs_error_down_m",
              "max_abs_offset_east_m", "max_abs_offset_down_m", "joint_mode_switches",
              "joint_slip_fraction"):
        summary[k] = full[k]
    text = None if as_json else _summary_lines(sc.name, summary, m, prep.seed, wall)
    if out_dir is not None:
        from ..plots import closed_loop as cp
        from ..plots import save_figure

        out = Path(out_dir)
        files: dict[str, str] = {}
        # every file is written into a staging directory and moved into --out at the end:
        # a failure (or Ctrl-C) leaves none of this run's files half-written or mixed
        with staged_dir(out, "out") as tmp:
            def put(key: str, name: str, written: Path) -> None:
                files[key] = str(out / name)

            for f in fmts:
                meth, suffix = _WRITERS[f]
                put(f, f"timeseries{suffix}", getattr(res, meth)(tmp / f"timeseries{suffix}"))
            _overview_plot(res, tmp / "timeseries.png")
            put("plot", "timeseries.png", tmp / "timeseries.png")
            put("actuators_plot", "actuators.png", save_figure(
                cp.actuators(res, f"{sc.name}: actuators"), tmp / "actuators.png"))
            from ..viz import snapshot  # the hose and drogue in 3-D at the largest error

            put("snapshot_3d_plot", "snapshot-3d.png", snapshot(res, tmp / "snapshot-3d.png"))
            if sc.controller.enabled:
                with progress_bar(show_progress, f"simulate {sc.name} (other case)"):
                    other, _ = simulate_prepared(prepare(sc, prep.seed, control=no_control))
                off, on = (res, other) if no_control else (other, res)
                name = "timeseries-control.csv" if no_control else "timeseries-no-control.csv"
                put("csv_other", name, other.to_csv(tmp / name))
                put("fig12_plot", "fig12-error.png", save_figure(
                    cp.error_with_without_control(off, on, title=f"{sc.name}, seed {prep.seed}: "
                                                  "error without and with control (cf. Fig. 12)"),
                    tmp / "fig12-error.png"))
            if sc.forebody.enabled:
                put("fig11_plot", "fig11-forebody.png", save_figure(
                    cp.forebody_approach(res), tmp / "fig11-forebody.png"))
            if "probe_rim_distance_m" in res:
                from ..plots import receiver as rp

                put("capture_plot", "capture.png", save_figure(
                    rp.capture_approach(res), tmp / "capture.png"))
                if "contact_force_n_N" in res:
                    put("contact_plot", "contact.png", save_figure(
                        rp.contact_response(res), tmp / "contact.png"))
        summary["files"] = files
    if as_json:
        echo_json(summary)
        return
    for line in text:
        click.echo(line)
    for k, v in summary.get("files", {}).items():
        click.echo(f"  {k}: {v}")


COMMANDS = {"simulate": simulate}
