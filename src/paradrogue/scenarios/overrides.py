"""Named changes to a scenario, validated exactly as a file is (the CLI's ``--design`` and
``--rate-limit-deg-s``, and the studies' cases)."""

from __future__ import annotations

from ..errors import InputError, check_positive
from .schema import Scenario

# fields that belong to one design only, cleared when the design changes
_DESIGN_FIELDS = ("q_diag", "r_diag", "lag", "integral_action", "factory")


def with_design(sc: Scenario, design: str) -> Scenario:
    """``sc`` with ``[controller] design = design`` (enabled; the design-specific fields of
    the previous design dropped)."""
    upd: dict = {"enabled": True, "design": design}
    if design != sc.controller.design:
        upd.update({k: None for k in _DESIGN_FIELDS})
        upd["lag"] = False
    return sc.with_changes({"controller": upd})


def with_rate_limit(sc: Scenario, rate_limit_deg_s: float) -> Scenario:
    """``sc`` with lagged, rate-limited actuators: ``rate_limit_deg_s`` and the paper's
    bandwidth pairing (10/25/50 deg/s with 0.7/1.5/3 Hz, interpolated between them,
    ``control.actuators.bandwidth_for_rate_hz``)."""
    r = check_positive("rate_limit_deg_s", rate_limit_deg_s, "deg/s")
    if r > 1e4:
        raise InputError("rate_limit_deg_s", rate_limit_deg_s, "must be <= 1e4 deg/s")
    return sc.with_changes({"actuators": {"dynamics": "lag-rate-limit",
                                          "rate_limit_deg_s": r, "bandwidth_hz": None}})


__all__ = ["with_design", "with_rate_limit"]
