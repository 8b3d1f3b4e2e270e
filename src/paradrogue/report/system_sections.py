"""Report sections of other systems: the flight-envelope study (studies.flight_envelope)."""

from __future__ import annotations

from typing import Any

from .context import Context, make_figure
from .model import Section, Table


def _cell(d: dict[str, Any]) -> str:
    """RMS / max of |e| after 5 s [m]."""
    if "error" in d:
        return "failed"
    r, m = d.get("rms_error_after_5s_m"), d.get("max_error_after_5s_m")
    return "-" if r is None or m is None else f"{r:.3f} / {m:.3f}"


def _bound_cell(d: dict[str, Any]) -> str:
    """The bound's cell: its RMS / max, marked where the optimiser did not converge (the
    last iterate's errors: an upper estimate, not the bound)."""
    c = _cell(d)
    return c if d.get("converged", True) or "error" in d else f"{c} (not converged)"


def flight_envelope_section(ctx: Context) -> Section:
    """The paper's drogue (extrapolated outside 90-130 KIAS) and a passive drogue from 100 to
    300 KIAS at two altitudes: catenary, envelope, and the worst case of MPC and lqr-ff
    against the clairvoyant bound (quick: one condition, no bound)."""
    from ..plots.flight_envelope import flight_envelope_figure
    from ..studies import flight_envelope as fe

    seed = ctx.seed("flight_envelope", 1)
    # 100, 200, 300 KIAS in the report (about 2 min each with the bound); the full grid is
    # `paradrogue flight-envelope`
    speeds = (200.0,) if ctx.quick else fe.AIRSPEEDS_KIAS[::2]
    alts = (fe.ALTITUDES_FT[0],) if ctx.quick else fe.ALTITUDES_FT
    study = fe.flight_envelope_study(speeds, alts, seed, with_bound=not ctx.quick)
    ctx.config["flight_envelope"] = {"airspeeds_kias": list(speeds),
                                     "altitudes_ft": list(alts), "seed": seed}
    rows = []
    for p in study["points"]:
        pc, vc, env = p["paper_catenary"], p["passive_catenary"], p["envelope"]
        rows.append([f"{p['airspeed_kias']:g}", f"{p['altitude_ft']:g}",
                     "yes" if p["aero_extrapolated"] else "no",
                     "failed" if "error" in pc else f"{pc['aft_m']:.2f} / {pc['below_m']:.2f}",
                     "failed" if "error" in vc else f"{vc['aft_m']:.2f} / {vc['below_m']:.2f}",
                     "failed" if "error" in env else
                     f"{env['east_max_m']:.2f} / {env['down_min_m']:.2f}..{env['down_max_m']:.2f}",
                     _bound_cell(p["bound"]) if "bound" in p else "not computed",
                     _cell(p["mpc"]), _cell(p["lqr-ff"]), _cell(p["passive"]),
                     "yes" if p["holds_5cm"] else "no"])
    tab = Table(f"Worst case (seed {seed}) across the flight envelope: hose end aft / below "
                "the exit [m] of the natural catenary for both drogues, the paper drogue's "
                "envelope (east half-width, down range) [m], and the RMS / max of |e| after 5 s "
                "[m] (the bound's max is its RMS-optimal sequence's: an upper estimate of the "
                "smallest max, which a controller can beat)",
                ["KIAS", "altitude [ft]", "paper data extrapolated", "paper drogue catenary",
                 "passive drogue catenary", "envelope", "clairvoyant bound (QP)", "MPC",
                 "lqr-ff", "passive (no control)", "holds 5 cm"], rows)
    held = [f"{p['airspeed_kias']:g} KIAS at {p['altitude_ft']:g} ft" for p in study["points"]
            if p["holds_5cm"]]
    text = ("Beyond the paper. Its drogue's aerodynamics come from a 90-130 KIAS wind tunnel; "
            "above that they are the same linear model extrapolated (flagged), so these rows "
            "say what the model predicts, not what a drogue would do. The passive drogue is "
            "aero.passive's drag body on the paper's hose (docs/validation.md). The worst case "
            "is the builtin's (1 m offset, moderate turbulence, the F-18 approach, ideal "
            "actuators); the bound is the smallest max error an open-loop command sequence "
            "with the whole record known reaches (its QP variant: an upper estimate). "
            + ("The 5 cm hold is met at " + ", ".join(held) + "." if held else
               "The 5 cm hold (max after 5 s) is met at none of these conditions."))
    return Section("flight_envelope", "", text=text, numbers={"points": study["points"]},
                   tables=[tab], figures=[make_figure(
                       "flight_envelope", "Catenary, envelope and worst-case station keeping "
                       "across the flight envelope", flight_envelope_figure(study))])
