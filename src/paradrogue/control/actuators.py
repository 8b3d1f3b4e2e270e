"""The actuators (Eq. 22) are part of the plant: :mod:`paradrogue.dynamics.actuators` is
their home; re-exported here for the control designs that know them."""

from ..dynamics.actuators import (  # noqa: F401
    PAPER_RATES_DEG_S,
    ActuatorModel,
    actuator_rate_deg_s,
    bandwidth_for_rate_hz,
    tau_from_bandwidth_s,
)

__all__ = ["PAPER_RATES_DEG_S", "ActuatorModel", "actuator_rate_deg_s", "bandwidth_for_rate_hz",
           "tau_from_bandwidth_s"]
