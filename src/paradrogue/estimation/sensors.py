"""Sensor models of ``[sensors]`` (beyond the paper) and their error sequences.

The paper assumes perfect measurements (Sec. IV) and proposes DGPS or an electro-optical
system for the relative position, an IMU for the rates and shroud pressure ports for the air
data (Sec. III.C). Here, per control-loop channel (docs/estimation.md for the defaults and
their sources):

- relative position of the ball joint, east and down (DGPS/RTK-like), sampled at
  ``position_rate_hz``: white noise ``position_sigma_m`` per axis plus an optional slowly
  varying bias, a first-order Gauss-Markov process (stationary sigma
  ``position_bias_sigma_m``, time constant ``position_bias_tau_s``); latency
  ``position_latency_s`` (a whole number of sensor periods);
- velocity: from the filter (``velocity = "filter"``) or measured with the position
  (``"measured"``, Doppler-like white noise ``velocity_sigma_mps``, same rate and latency);
- gyro (q, r, drogue body rates): white rate noise of density ``gyro_noise_rad_s_rthz``
  (angle random walk N; averaged over the control period T the sample's sigma is
  N / sqrt(T), IEEE Std 952: Allan deviation N / sqrt(tau)) plus a Gauss-Markov bias
  (``gyro_bias_sigma_rad_s``, ``gyro_bias_tau_s``);
- air data (alpha, beta): white noise ``air_data_sigma_deg`` per sample.

All errors are additive and drawn before the run from the run's seed (its own stream,
independent of the turbulence's), so a run replays exactly. The discrete Gauss-Markov
process is ``b_{k+1} = phi b_k + sqrt(1 - phi^2) sigma w_k``, ``phi = exp(-T / tau)``,
started from its stationary distribution ``b_0 ~ N(0, sigma^2)``.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from ..errors import InputError
from .kalman import AxisFilter, design_axis

SENSOR_STREAM = 0x5E45  # spawn key of the sensor errors' random stream (vs. the gusts')


def gauss_markov(rng: np.random.Generator, n: int, period_s: float, sigma: float,
                 tau_s: float, width: int = 1) -> np.ndarray:
    """(n, width) samples of a stationary first-order Gauss-Markov process (module doc)."""
    out = np.zeros((n, width))
    if sigma == 0.0 or n == 0:
        return out
    phi = math.exp(-period_s / tau_s)
    drive = math.sqrt(1.0 - phi * phi) * sigma
    w = rng.standard_normal((n, width))
    out[0] = sigma * w[0]
    for k in range(1, n):
        out[k] = phi * out[k - 1] + drive * w[k]
    return out


@dataclass(frozen=True)
class SensorModel:
    """The sensors of ``[sensors]`` in SI (module doc). Defaults: docs/estimation.md."""

    position_sigma_m: float = 0.02
    position_bias_sigma_m: float = 0.0
    position_bias_tau_s: float = 60.0
    position_rate_hz: float = 10.0
    position_latency_s: float = 0.0
    velocity: str = "filter"  # "filter" | "measured"
    velocity_sigma_mps: float = 0.02
    filter_accel_psd_m2_s3: float = 0.3
    gyro_noise_rad_s_rthz: float = 8.7e-5
    gyro_bias_sigma_rad_s: float = 4.8e-5
    gyro_bias_tau_s: float = 300.0
    air_data_sigma_deg: float = 0.5

    @property
    def velocity_measured(self) -> bool:
        return self.velocity == "measured"

    def periods(self, dt_s: float, control_period_s: float) -> tuple[int, int]:
        """(sim steps per sensor sample, latency in sensor samples); checks the rates."""
        ts = 1.0 / self.position_rate_hz
        n_sens = int(round(ts / dt_s))
        if n_sens < 1 or abs(n_sens * dt_s - ts) > 1e-9:
            raise InputError("sensors.position_rate_hz", self.position_rate_hz,
                             f"the sensor period must be a multiple of dt_s = {dt_s}")
        m = control_period_s / ts
        if abs(m - round(m)) > 1e-9 or round(m) < 1:
            raise InputError("sensors.position_rate_hz", self.position_rate_hz,
                             f"the control period {control_period_s} s must be a whole "
                             "number of sensor periods")
        lat = self.position_latency_s / ts
        if abs(lat - round(lat)) > 1e-9:
            raise InputError("sensors.position_latency_s", self.position_latency_s,
                             f"must be a whole number of sensor periods ({ts:g} s)")
        return n_sens, int(round(lat))

    def axis_filter(self, dt_s: float, control_period_s: float) -> AxisFilter:
        """The steady-state filter of one axis (both axes share it)."""
        n_sens, _ = self.periods(dt_s, control_period_s)
        return design_axis(n_sens * dt_s, self.filter_accel_psd_m2_s3, self.position_sigma_m,
                           self.velocity_sigma_mps if self.velocity_measured else None)

    def errors(self, seed: int, n_sensor: int, sensor_period_s: float, n_control: int,
               control_period_s: float) -> dict[str, np.ndarray]:
        """The error sequences of one run: ``position_m`` (n_sensor, 2) [east, down] white +
        bias, ``position_bias_m`` (its bias part), ``velocity_mps`` (n_sensor, 2),
        ``control`` (n_control, 4) [alpha rad, beta rad, q rad/s, r rad/s] and
        ``gyro_bias_rad_s`` (n_control, 2)."""
        ss = np.random.SeedSequence(int(seed), spawn_key=(SENSOR_STREAM,))
        r_pos, r_bias, r_vel, r_gyro, r_gbias, r_air = (np.random.default_rng(s)
                                                        for s in ss.spawn(6))
        white = self.position_sigma_m * r_pos.standard_normal((n_sensor, 2))
        bias = gauss_markov(r_bias, n_sensor, sensor_period_s, self.position_bias_sigma_m,
                            self.position_bias_tau_s, 2)
        vel = np.zeros((n_sensor, 2))
        if self.velocity_measured:
            vel = self.velocity_sigma_mps * r_vel.standard_normal((n_sensor, 2))
        ctl = np.zeros((n_control, 4))
        ctl[:, 0:2] = math.radians(self.air_data_sigma_deg) * r_air.standard_normal(
            (n_control, 2))
        gb = gauss_markov(r_gbias, n_control, control_period_s, self.gyro_bias_sigma_rad_s,
                          self.gyro_bias_tau_s, 2)
        ctl[:, 2:4] = (self.gyro_noise_rad_s_rthz / math.sqrt(control_period_s)
                       * r_gyro.standard_normal((n_control, 2)) + gb)
        return {"position_m": white + bias, "position_bias_m": bias, "velocity_mps": vel,
                "control": ctl, "gyro_bias_rad_s": gb}


@dataclass(frozen=True)
class LoopSensors:
    """Sensors and filter of one run: the model and the seed of its error sequences."""

    model: SensorModel
    seed: int

    def kernel_arrays(self, n_steps: int, dt_s: float, control_period_s: float) -> dict:
        """Everything the compiled loop needs (docs/estimation.md): ints
        ``[on, steps per sensor sample, latency samples, velocity measured]``, the padded
        gain (2 axes, 2, 2), the error sequences."""
        n_sens, lat = self.model.periods(dt_s, control_period_s)
        n_ctrl = int(round(control_period_s / dt_s))
        ns = n_steps // n_sens + 2
        nc = n_steps // n_ctrl + 2
        f = self.model.axis_filter(dt_s, control_period_s)
        g = f.gain_2x2()
        err = self.model.errors(self.seed, ns, n_sens * dt_s, nc, control_period_s)
        ints = np.array([1, n_sens, lat, 1 if self.model.velocity_measured else 0],
                        dtype=np.int64)
        return {"ints": ints, "gain": np.ascontiguousarray(np.stack([g, g])),
                "position_m": np.ascontiguousarray(err["position_m"]),
                "velocity_mps": np.ascontiguousarray(err["velocity_mps"]),
                "control": np.ascontiguousarray(err["control"]), "filter": f, "errors": err}


__all__ = ["SensorModel", "LoopSensors", "gauss_markov", "SENSOR_STREAM"]
