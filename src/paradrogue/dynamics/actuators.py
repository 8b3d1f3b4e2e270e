"""Actuator dynamics (Eq. 22) as an ordered chain: first-order lag -> rate limit -> travel clip.

    u_dot = clip(-(u - u_cmd) / tau, -rate_max, +rate_max)         (Eq. 22 with rate limit)

then u is clipped to the travel (holes 12..1 = 23.00..50.03 deg). ``tau = 0`` means an ideal
actuator (u follows the clipped command). The time constant comes from the 3 dB bandwidth of
the lag: tau = 1 / (2 pi f_3dB) (Sec. IV: "the time constant ... corresponded to the
frequency at which a given command would be attenuated by 3 dB").

The compiled kernel ``actuator_rate_deg_s`` is what the simulator integrates; the Python
model (:class:`ActuatorModel`) carries the parameters, packs them for the kernel and has an
exact Python reference step (:meth:`ActuatorModel.step`) for tests.

Paper presets (Sec. II.D / IV): rate limits 10, 25, 50 deg/s of strut separation with 3 dB
bandwidths 0.7, 1.5, 3 Hz. For other rate limits the bandwidth is interpolated linearly in
the paper's pairs, and outside 10..50 deg/s scaled in proportion to the rate limit from the
nearest pair (0.07 Hz per deg/s below 10, 0.06 above 50): a stated assumption, not paper
data.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numba as nb
import numpy as np

from .. import paper
from ..aero.struts import U_MAX_DEG, U_MIN_DEG
from ..errors import InputError, check_finite, check_positive


@nb.njit(cache=True, no_cfunc_wrapper=True)
def actuator_rate_deg_s(u_deg, u_cmd_deg, tau_s, rate_max_deg_s):
    """Rate [deg/s] of one lagged, rate-limited actuator (Eq. 22). Requires tau_s > 0."""
    rate = (u_cmd_deg - u_deg) / tau_s
    if rate > rate_max_deg_s:
        return rate_max_deg_s
    if rate < -rate_max_deg_s:
        return -rate_max_deg_s
    return rate


def tau_from_bandwidth_s(bandwidth_hz: float) -> float:
    """Time constant [s] of a first-order lag with 3 dB bandwidth ``bandwidth_hz`` [Hz]."""
    return 1.0 / (2.0 * math.pi * bandwidth_hz)


def bandwidth_for_rate_hz(rate_max_deg_s: float) -> float:
    """3 dB bandwidth [Hz] paired with a rate limit [deg/s]: the paper's pairs (10, 0.7),
    (25, 1.5), (50, 3.0) Hz, linear between them, proportional to the rate outside."""
    r = check_positive("rate_limit_deg_s", rate_max_deg_s, "deg/s")
    rates = np.array(sorted(paper.ACTUATOR_RATE_BANDWIDTH))
    bws = np.array([paper.ACTUATOR_RATE_BANDWIDTH[k] for k in rates])
    if r < rates[0]:
        return float(bws[0] * r / rates[0])
    if r > rates[-1]:
        return float(bws[-1] * r / rates[-1])
    return float(np.interp(r, rates, bws))


def _no_faults() -> tuple[float | None, ...]:
    return (None, None, None, None)


@dataclass(frozen=True)
class ActuatorModel:
    """The four strut-separation actuators (all alike), with an optional stuck fault each.

    ``tau_s`` [s] lag time constant (0 = ideal: no lag), ``rate_max_deg_s`` [deg/s] rate
    limit (``inf`` = none), ``u_min_deg``/``u_max_deg`` travel [deg] (holes 12..1),
    ``stuck_deg[i]`` a separation angle [deg] at which actuator i is stuck (None = healthy),
    from ``stuck_time_s`` [s] on.

    This is the one actuator definition of the project: the simulator's plant takes it
    (``PlantConfig.actuators``) and packs it with :meth:`kernel_params`.
    """

    tau_s: float = 0.0
    rate_max_deg_s: float = math.inf
    u_min_deg: float = U_MIN_DEG
    u_max_deg: float = U_MAX_DEG
    stuck_deg: tuple[float | None, ...] = field(default_factory=_no_faults)
    name: str = "ideal"
    stuck_time_s: float = 0.0

    def __post_init__(self) -> None:
        tau = check_finite("tau_s", self.tau_s)
        if tau < 0.0:
            raise InputError("tau_s", self.tau_s, "actuator time constant must be >= 0 s")
        r = float(self.rate_max_deg_s)
        if not (r > 0.0) or math.isnan(r):
            raise InputError("rate_limit_deg_s", self.rate_max_deg_s,
                             "rate limit must be > 0 deg/s (inf for none)")
        lo = check_finite("u_min_deg", self.u_min_deg)
        hi = check_finite("u_max_deg", self.u_max_deg)
        if not lo < hi:
            raise InputError("u_max_deg", self.u_max_deg, f"travel must satisfy u_min < u_max "
                             f"(u_min = {lo})")
        if len(self.stuck_deg) != 4:
            raise InputError("stuck_deg", self.stuck_deg, "need one entry per actuator (4)")
        for i, s in enumerate(self.stuck_deg):
            if s is not None:
                v = check_finite(f"stuck_deg[{i}]", s)
                if not lo <= v <= hi:
                    raise InputError(f"stuck_deg[{i}]", s, f"must lie in the travel {lo}..{hi}")
        st = check_finite("stuck_time_s", self.stuck_time_s)
        if st < 0.0:
            raise InputError("stuck_time_s", self.stuck_time_s, "must be >= 0 s")
        if tau == 0.0 and math.isfinite(r):
            raise InputError("rate_limit_deg_s", self.rate_max_deg_s,
                             "a rate limit needs a lag (tau_s > 0); tau_s = 0 is the ideal "
                             "actuator (no lag, no rate limit)")

    # -- constructors -----------------------------------------------------------------
    @classmethod
    def ideal(cls) -> ActuatorModel:
        """No lag, no rate limit; travel limits still apply."""
        return cls()

    @classmethod
    def from_rate(cls, rate_max_deg_s: float, bandwidth_hz: float | None = None) -> ActuatorModel:
        """Lag + rate limit; bandwidth from the paper's pairing unless given."""
        r = check_positive("rate_limit_deg_s", rate_max_deg_s, "deg/s")
        bw = bandwidth_for_rate_hz(r) if bandwidth_hz is None else check_positive(
            "bandwidth_hz", bandwidth_hz, "Hz")
        return cls(tau_s=tau_from_bandwidth_s(bw), rate_max_deg_s=r,
                   name=f"{r:g} deg/s, {bw:g} Hz")

    @classmethod
    def paper_preset(cls, rate_max_deg_s: float) -> ActuatorModel:
        """One of the paper's three actuators: 10, 25 or 50 deg/s (0.7, 1.5, 3 Hz)."""
        r = float(rate_max_deg_s)
        if r not in paper.ACTUATOR_RATE_BANDWIDTH:
            raise InputError("rate_limit_deg_s", rate_max_deg_s,
                             f"paper presets are {sorted(paper.ACTUATOR_RATE_BANDWIDTH)} deg/s")
        return cls.from_rate(r, paper.ACTUATOR_RATE_BANDWIDTH[r])

    def with_stuck(self, index: int, angle_deg: float, time_s: float | None = None
                   ) -> ActuatorModel:
        """A copy with actuator ``index`` (0..3) stuck at ``angle_deg`` (from ``time_s``)."""
        if index not in range(4):
            raise InputError("stuck_actuator", index, "actuator index must be 0..3")
        s = list(self.stuck_deg)
        s[index] = float(angle_deg)
        return ActuatorModel(self.tau_s, self.rate_max_deg_s, self.u_min_deg, self.u_max_deg,
                             tuple(s), self.name + f", #{index + 1} stuck",
                             self.stuck_time_s if time_s is None else float(time_s))

    # -- properties ------------------------------------------------------------------
    @property
    def is_ideal(self) -> bool:
        return self.tau_s == 0.0

    @property
    def bandwidth_hz(self) -> float:
        return math.inf if self.is_ideal else 1.0 / (2.0 * math.pi * self.tau_s)

    def packed(self) -> tuple[np.ndarray, np.ndarray]:
        """(params[4] = tau_s, rate_max, u_min, u_max; stuck[4] = angle or NaN) for kernels."""
        params = np.array([self.tau_s, self.rate_max_deg_s, self.u_min_deg, self.u_max_deg])
        stuck = np.array([np.nan if s is None else float(s) for s in self.stuck_deg])
        return params, stuck

    def kernel_params(self) -> tuple[float, float, float, float, int, float, float]:
        """(tau_s, rate_max, u_min, u_max, stuck_index (-1 none), stuck angle, stuck time)
        for the simulation loop, which supports one stuck actuator."""
        stuck = [i for i, s in enumerate(self.stuck_deg) if s is not None]
        if len(stuck) > 1:
            raise InputError("stuck_deg", self.stuck_deg,
                             "the simulator supports at most one stuck actuator")
        idx = stuck[0] if stuck else -1
        val = float(self.stuck_deg[idx]) if stuck else float(paper.U0_DEG)
        return (float(self.tau_s), float(self.rate_max_deg_s), float(self.u_min_deg),
                float(self.u_max_deg), idx, val, float(self.stuck_time_s))

    def clip(self, u_deg) -> np.ndarray:
        """Travel clip of separation angles [deg]."""
        return np.clip(np.asarray(u_deg, dtype=float), self.u_min_deg, self.u_max_deg)

    def rate_deg_s(self, u_deg, u_cmd_deg) -> np.ndarray:
        """Actuator rates [deg/s] (4,) for a lagged model, stuck ones 0 (uses the kernel)."""
        if self.is_ideal:
            raise InputError("tau_s", 0.0, "an ideal actuator has no rate; use step()")
        u = np.asarray(u_deg, dtype=float)
        c = self.clip(u_cmd_deg)
        out = np.array([actuator_rate_deg_s(u[i], c[i], self.tau_s, self.rate_max_deg_s)
                        for i in range(4)])
        for i, s in enumerate(self.stuck_deg):
            if s is not None:
                out[i] = 0.0
        return out

    def step(self, u_deg, u_cmd_deg, dt_s: float) -> np.ndarray:
        """Exact state after ``dt_s`` [s] with the command held (reference for tests).

        Chain: the command is clipped to the travel; the lag error e = u - u_cmd closes at
        the rate limit while |e| > rate_max * tau, then decays as exp(-t / tau); stuck
        actuators stay at their stuck angle; the result is clipped to the travel.
        """
        dt = check_finite("dt_s", dt_s)
        if dt < 0.0:
            raise InputError("dt_s", dt_s, "time step must be >= 0 s")
        u = np.asarray(u_deg, dtype=float).reshape(4).copy()
        c = self.clip(np.asarray(u_cmd_deg, dtype=float).reshape(4))
        if self.is_ideal:
            out = c.copy()
        else:
            out = np.empty(4)
            e_lin = self.rate_max_deg_s * self.tau_s  # error below which the lag is linear
            for i in range(4):
                e = u[i] - c[i]
                t = dt
                if abs(e) > e_lin:
                    t_sat = (abs(e) - e_lin) / self.rate_max_deg_s
                    if t <= t_sat:
                        out[i] = u[i] - math.copysign(self.rate_max_deg_s * t, e)
                        continue
                    e = math.copysign(e_lin, e)
                    t -= t_sat
                out[i] = c[i] + e * math.exp(-t / self.tau_s)
        for i, s in enumerate(self.stuck_deg):
            if s is not None:
                out[i] = float(s)
        return self.clip(out)


PAPER_RATES_DEG_S = tuple(sorted(paper.ACTUATOR_RATE_BANDWIDTH))


@nb.njit(cache=True, no_cfunc_wrapper=True, inline="always")
def rotate_strut_pairs(v, c, s):
    """The strut pairs' differentials ``d13 = (v3 - v1) / 2``, ``d24 = (v4 - v2) / 2``
    rotated by ``[[c, -s], [s, c]]`` (their means kept): the struts' frame turned about the
    drogue's axis, in place (the compiled regulators' roll-aware allocation and
    control/roll.py)."""
    m13 = 0.5 * (v[0] + v[2])
    m24 = 0.5 * (v[1] + v[3])
    d13 = 0.5 * (v[2] - v[0])
    d24 = 0.5 * (v[3] - v[1])
    e13 = c * d13 - s * d24
    e24 = s * d13 + c * d24
    v[0] = m13 - e13
    v[2] = m13 + e13
    v[1] = m24 - e24
    v[3] = m24 + e24

__all__ = ["ActuatorModel", "actuator_rate_deg_s", "tau_from_bandwidth_s",
           "bandwidth_for_rate_hz", "PAPER_RATES_DEG_S", "rotate_strut_pairs"]
