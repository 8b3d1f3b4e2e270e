"""The clairvoyant reference of a scenario and seed (beyond the paper; docs/closed_loop.md,
"The clairvoyant bound"): the smallest station-keeping error an open-loop command sequence
achieves with that seed's gusts and the receiver's forebody known in advance, within the
actuators' travel, lag and rate (``paradrogue.control.bound``).

The plant, initial state, reference and trim come from ``scenarios.run.prepare(sc, seed,
control=False)``: the same plant (gusts, forebody, actuators) the closed loop flies, the
controller replaced by the command sequence.
"""

from __future__ import annotations

from typing import Any

import numpy as np

from ..control.bound import VARIANTS, BoundResult, clairvoyant_bound
from ..errors import InputError


def bound_for_scenario(sc, seed: int | None = None, variant: str = "rms",
                       u_init_deg: np.ndarray | None = None, **options: Any) -> BoundResult:
    """:func:`paradrogue.control.bound.clairvoyant_bound` for scenario ``sc`` and ``seed``
    (default: the scenario's turbulence seed). ``u_init_deg`` (n_periods, 4) warm start
    (default: the trim setting); ``options`` go to ``clairvoyant_bound``."""
    from ..scenarios.run import prepare

    if variant not in VARIANTS:
        raise InputError("variant", variant, f"must be one of {', '.join(VARIANTS)}")
    prep = prepare(sc, seed, control=False)
    u0 = prep.u_trim_deg if u_init_deg is None else u_init_deg
    return clairvoyant_bound(prep.plant, prep.x0, prep.reference_ned_m, sc.run.duration_s,
                             sc.run.dt_s, sc.controller.period_s, u0, variant=variant,
                             **options)


def bound_summary(sc, seed: int | None = None, minimax: bool = True,
                  **options: Any) -> dict[str, Any]:
    """Both variants (the minimax one warm-started from the RMS solution), JSON-ready:
    ``rms_error_after_5s_m`` the QP's replayed RMS, ``max_error_after_5s_m`` the minimax
    variant's replayed max, ``predicted_rms_error_after_5s_m`` / ``replay_...`` of the QP,
    ``iterations`` / ``solve_time_s`` of both together, ``converged`` both; per variant the
    full summaries under ``variants``. ``minimax = False`` solves the QP only (about half the
    time); ``max_error_after_5s_m`` is then the QP sequence's replayed max, an upper estimate
    of the smallest achievable max (``max_variant`` says which)."""
    seed_ = sc.turbulence.seed if seed is None else int(seed)
    r = bound_for_scenario(sc, seed_, "rms", **options)
    parts = [r]
    if minimax:
        parts.append(bound_for_scenario(sc, seed_, "minimax", u_init_deg=r.u_cmd_deg,
                                        **options))
    m = parts[-1]  # the sequence whose max is reported
    return {
        "scenario": sc.name, "seed": seed_, "max_variant": m.variant,
        "rms_error_after_5s_m": r.replay_rms_error_after_5s_m,
        "max_error_after_5s_m": m.replay_max_error_after_5s_m,
        "replay_rms_error_after_5s_m": r.replay_rms_error_after_5s_m,
        "predicted_rms_error_after_5s_m": r.predicted_rms_error_after_5s_m,
        "replay_max_error_after_5s_m": m.replay_max_error_after_5s_m,
        "predicted_max_error_after_5s_m": m.predicted_max_error_after_5s_m if minimax
        else None,
        "iterations": sum(x.iterations for x in parts),
        "solve_time_s": sum(x.solve_time_s for x in parts),
        "converged": all(bool(x.converged) for x in parts),
        "variants": {x.variant: x.summary() for x in parts},
    }


__all__ = ["bound_for_scenario", "bound_summary"]
