"""Across the refueling flight envelope (beyond the paper; docs/validation.md): the paper's
drogue (its 90-130 KIAS data extrapolated, flagged) and a passive drogue on the paper's hose,
100-300 KIAS at two altitudes.

Per flight condition: the natural catenary of both drogues (hose-end position, tension, drag),
the paper drogue's reachable envelope (the 37 settings of Figs. 8-9), and the worst case
(``worst-case``: 1 m offset, moderate turbulence, the F-18 approach, ideal actuators) flown
by MPC and by lqr-ff against the clairvoyant bound (its QP variant, ``studies.bound``), and by
the passive drogue with nothing to fly it (its error from its natural catenary). Figures of
merit as the station-keeping study: the max and RMS of |e| after 5 s of one seed; whether the
5 cm hold is met.
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from typing import Any

from .. import paper
from ..atmosphere import altitude_ft_to_m, flight_condition
from ..errors import InputError
from ..metrics import HOLD_TOLERANCE_M
from ..units import FT_M

AIRSPEEDS_KIAS = (100.0, 150.0, 200.0, 250.0, 300.0)
ALTITUDES_FT = (2600.0, 20000.0)
FAMILIES = ("mpc", "lqr-ff")


def _base(kias: float, altitude_ft: float):
    from ..scenarios.lookup import resolve_scenario

    return resolve_scenario("worst-case").with_changes(
        {"flight": {"airspeed_kias": float(kias), "altitude_ft": float(altitude_ft)}})


def passive_scenario(sc):
    """``sc`` with a passive drogue (aero.passive's defaults) and nothing to fly it."""
    from ..scenarios.schema import scenario_from_dict

    d = sc.model_dump(exclude_none=True)
    d["drogue"] = {"model": "passive"}
    d["controller"] = {"enabled": False}
    d["actuators"] = {k: v for k, v in d["actuators"].items()
                      if k not in ("holes", "separation_deg")}
    return scenario_from_dict(d)


def _catenary(sc) -> dict[str, Any]:
    from ..scenarios.build import scenario_catenary

    st = scenario_catenary(sc)
    n, _, d = (float(v) for v in st.joint_ned_m)
    return {"aft_m": -n, "below_m": d, "tension_N": float(st.tension_tanker_N),
            "drag_N": float(st.drag_N), "alpha_deg": float(st.alpha_deg),
            "hose_angle_deg": float(st.hose_angle_chord_deg)}


def _guarded(fn: Callable[[], dict[str, Any]]) -> dict[str, Any]:
    """A study cell, or the one-line reason it could not be computed there."""
    from ..errors import ParadrogueError

    try:
        return fn()
    except (ParadrogueError, ValueError, RuntimeError) as exc:
        return {"error": f"{type(exc).__name__}: {' '.join(str(exc).split())}"}


def _keep(m: dict[str, Any]) -> dict[str, Any]:
    return {k: m.get(k) for k in ("max_error_after_5s_m", "rms_error_after_5s_m")}


def flight_point(kias: float, altitude_ft: float, seed: int = 1,
                 with_bound: bool = True) -> dict[str, Any]:
    """Every figure of one flight condition (module doc). The runs' warning that the paper's
    drogue data are extrapolated here is not repeated per run: the point says so
    (``aero_extrapolated``) and :func:`flight_envelope_study` warns once."""
    import warnings

    from ..scenarios.run import extrapolation_warning

    said = extrapolation_warning(float(kias))
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        out = _point(kias, altitude_ft, seed, with_bound)
    for w in caught:
        if str(w.message) != said:
            warnings.warn_explicit(w.message, w.category, w.filename, w.lineno)
    return out


def _point(kias: float, altitude_ft: float, seed: int, with_bound: bool) -> dict[str, Any]:
    from ..dynamics.hose_aero import HoseAeroCoefficients
    from ..scenarios.overrides import with_design
    from .bound import bound_summary
    from .envelope import envelope
    from .station_keeping import run_metrics

    sc = _base(kias, altitude_ft)
    pas = passive_scenario(sc)
    out: dict[str, Any] = {"airspeed_kias": float(kias), "altitude_ft": float(altitude_ft),
                           "aero_extrapolated": sc.aero_extrapolated, "seed": int(seed)}
    out["paper_catenary"] = _guarded(lambda: _catenary(sc))
    out["passive_catenary"] = _guarded(lambda: _catenary(pas))

    def env() -> dict[str, Any]:
        e = envelope(struts=sc.drogue.struts, airspeed_kias=float(kias),
                     altitude_m=float(altitude_ft) * FT_M, n_links=sc.hose.links,
                     hose_aero=HoseAeroCoefficients(sc.hose.cd_normal, sc.hose.cf_tangent))
        d = e.to_dict()
        return {k: d[k] for k in ("east_min_m", "east_max_m", "down_min_m", "down_max_m")}

    out["envelope"] = _guarded(env)
    for fam in FAMILIES:
        out[fam] = _guarded(lambda fam=fam: _keep(run_metrics(with_design(sc, fam), seed)))
    out["passive"] = _guarded(lambda: _keep(run_metrics(pas, seed)))
    if with_bound:
        def bound() -> dict[str, Any]:
            b = bound_summary(sc, seed, minimax=False)
            return {**_keep(b), "converged": bool(b["converged"])}

        # not converged: the last iterate's errors, an upper estimate (the cell says so)
        out["bound"] = _guarded(bound)
    best = [out[f]["max_error_after_5s_m"] for f in FAMILIES
            if out[f].get("max_error_after_5s_m") is not None]
    out["holds_5cm"] = bool(best) and min(best) <= HOLD_TOLERANCE_M
    return out


def flight_envelope_study(airspeeds_kias: Sequence[float] = AIRSPEEDS_KIAS,
                          altitudes_ft: Sequence[float] = ALTITUDES_FT, seed: int = 1,
                          with_bound: bool = True,
                          progress: Callable[[str], None] | None = None) -> dict[str, Any]:
    """:func:`flight_point` over the grid (about 1 min per point on this machine with the
    bound, most of it MPC and the bound), the points on the installed study executor
    (``studies.pool``); one warning names the airspeeds whose paper drogue data are
    extrapolated (each point's ``aero_extrapolated``)."""
    from ..errors import warn
    from .pool import map_calls

    lo, hi = paper.SUPPORTED_KIAS
    if not airspeeds_kias or not altitudes_ft:
        raise InputError("airspeeds_kias", list(airspeeds_kias), "no flight condition")
    for v in airspeeds_kias:
        if not lo <= float(v) <= hi:
            raise InputError("airspeeds_kias", v, f"outside the supported {lo:g}-{hi:g} KIAS")
    grid = [(float(v), float(h), int(seed), bool(with_bound)) for h in altitudes_ft
            for v in airspeeds_kias]
    if progress is not None:
        progress(f"{len(grid)} flight conditions")
    # the pool is given the fastest true airspeeds first: the costliest points (measured:
    # 11 s at 300 KIAS / 20,000 ft, where the bound stalls, 1-2 s at the others), so that
    # none of them is left running alone at the end while the other worker waits
    # (a condition the atmosphere refuses keeps the grid's order: its point names the field)
    try:
        tas = [flight_condition(v, altitude_ft_to_m(h)).true_airspeed_mps
               for v, h, _, _ in grid]
        order = sorted(range(len(grid)), key=lambda i: (-tas[i], i))
    except (InputError, ValueError):
        order = None
    points = map_calls(flight_point, grid, "flight conditions", order=order)
    out_kias = sorted({p["airspeed_kias"] for p in points if p["aero_extrapolated"]})
    if out_kias:
        lo_d, hi_d = paper.AIRSPEED_RANGE_KIAS
        warn(f"{', '.join(f'{v:g}' for v in out_kias)} KIAS "
             f"{'is' if len(out_kias) == 1 else 'are'} outside the paper's {lo_d:g}-{hi_d:g} "
             "KIAS drogue data: the paper drogue's aerodynamics are extrapolated there "
             "(those points' aero_extrapolated = true)")
    return {"airspeeds_kias": [float(v) for v in airspeeds_kias],
            "altitudes_ft": [float(h) for h in altitudes_ft], "seed": int(seed),
            "wind_tunnel_kias": list(paper.AIRSPEED_RANGE_KIAS), "points": points}


__all__ = ["AIRSPEEDS_KIAS", "ALTITUDES_FT", "flight_point", "flight_envelope_study",
           "passive_scenario"]
