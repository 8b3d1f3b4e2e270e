"""`paradrogue flight-envelope`: the paper's drogue (extrapolated) and a passive drogue across
the refueling flight envelope (studies.flight_envelope)."""

from __future__ import annotations

from pathlib import Path

import click

from .common import check_output, comma_list, echo_json, progress_bar, progress_option


@click.command("flight-envelope")
@click.option("--airspeeds-kias", default="100,150,200,250,300", show_default=True,
              help="Airspeeds [KIAS], 80-350.")
@click.option("--altitudes-ft", default="2600,20000", show_default=True,
              help="Altitudes [ft].")
@click.option("--seed", type=click.IntRange(0, 2**31 - 1), default=1, show_default=True,
              help="Turbulence seed of the worst case.")
@click.option("--no-bound", is_flag=True, help="Skip the clairvoyant bound (most of the time).")
@click.option("--plot", "plot_file", type=click.Path(dir_okay=False, path_type=Path),
              default=None, help="Write the study's figure (PNG).")
@click.option("--json", "as_json", is_flag=True, help="Print the results as JSON.")
@progress_option
def flight_envelope(airspeeds_kias: str, altitudes_ft: str, seed: int, no_bound: bool,
                    plot_file: Path | None, as_json: bool, show_progress: bool | None) -> None:
    """Beyond the paper: catenary, envelope and worst-case station keeping (MPC, lqr-ff, the
    clairvoyant bound, a passive drogue) from 100 to 300 KIAS at two altitudes; the paper's
    drogue data are extrapolated outside 90-130 KIAS (flagged). About a minute per condition."""
    from ..errors import InputError
    from ..studies.flight_envelope import flight_envelope_study

    if plot_file is not None:
        check_output("plot", plot_file)
    speeds = comma_list("--airspeeds-kias", airspeeds_kias)
    alts = comma_list("--altitudes-ft", altitudes_ft)
    for h in alts:
        if not 0.0 <= h <= 50000.0:
            raise InputError("--altitudes-ft", h, "must be within 0..50000 ft")
    with progress_bar(show_progress, "flight-envelope"):
        res = flight_envelope_study(speeds, alts, seed, with_bound=not no_bound)
    if plot_file is not None:
        from ..plots import save_figure
        from ..plots.flight_envelope import flight_envelope_figure

        save_figure(flight_envelope_figure(res), plot_file)
    if as_json:
        echo_json(res)
        return
    click.echo("worst case, max |e| after 5 s [m] (bound / MPC / lqr-ff / passive); hose end "
               "below the exit [m] (paper / passive drogue)")
    def m(p: dict, part: str) -> str:
        v = p.get(part, {}).get("max_error_after_5s_m")
        if v is None:
            return "-"
        # a bound whose optimiser did not converge: the last iterate's, an upper estimate
        return f"{v:.3f}" + (" (not converged)" if p[part].get("converged") is False else "")

    def b(p: dict, part: str) -> str:
        v = p[part].get("below_m")
        return "-" if v is None else f"{v:.2f}"

    for p in res["points"]:
        click.echo(f"  {p['airspeed_kias']:5.0f} KIAS {p['altitude_ft']:7.0f} ft"
                   f"{' (extrapolated)' if p['aero_extrapolated'] else '               '}: "
                   f"{m(p, 'bound')} / {m(p, 'mpc')} / {m(p, 'lqr-ff')} / {m(p, 'passive')}; "
                   f"{b(p, 'paper_catenary')} / {b(p, 'passive_catenary')}"
                   f"{'  holds 5 cm' if p['holds_5cm'] else ''}")
    if plot_file is not None:
        click.echo(f"wrote {plot_file}")


COMMANDS = {"flight-envelope": flight_envelope}
