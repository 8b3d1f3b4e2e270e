"""Verification of the sensors and the steady-state filter in the loop (docs/estimation.md)."""

import math

import numpy as np
import pytest

from paradrogue.dynamics.integrate import run
from paradrogue.dynamics.records import DiagView
from paradrogue.estimation.kalman import design_axis, run_filter
from paradrogue.scenarios.run import prepare, resolve_scenario, run_scenario
from paradrogue.scenarios.schema import scenario_from_dict
from paradrogue.studies.closed_loop import metrics

ZERO = {"position_sigma_m": 0.0, "velocity_sigma_mps": 0.0, "gyro_noise_rad_s_rthz": 0.0,
        "gyro_bias_sigma_rad_s": 0.0, "air_data_sigma_deg": 0.0}


def _sc(design: str, **sens) -> object:
    d = resolve_scenario("worst-case").model_dump(exclude_none=True)
    d["controller"]["design"] = design
    d["run"]["duration_s"] = 12.0
    if sens:
        d["sensors"] = {"enabled": True, **sens}
    return scenario_from_dict(d)


@pytest.mark.parametrize("design", ["lqr-paper", "lqr-hose"])
def test_zero_noise_measured_velocity_reproduces_perfect_loop(design):
    """With every error zero and the velocity measured, L = I and the filtered loop is the
    perfect-measurement loop: joint trajectory equal within 1e-9 m (round-off of
    x_pred + (y - x_pred))."""
    r0, _ = run_scenario(_sc(design), 1)
    r1, _ = run_scenario(_sc(design, velocity="measured", **ZERO), 1)
    for ch in ("joint_e_m", "joint_d_m"):
        assert np.abs(r0[ch] - r1[ch]).max() < 1e-9


@pytest.mark.parametrize("design", ["lqr-paper", "lqr-hose"])
def test_zero_noise_filtered_velocity_close_to_perfect_loop(design):
    """With zero errors and the velocity from the filter (position sigma floored at 1 mm in
    the design), the estimated velocity lags by about half a sample; the loop stays within
    5 cm of the perfect one and its max error after 5 s within 5 % (measured: 1.4-1.8 cm,
    <= 1 % on seed 1 over 20 s)."""
    r0, _ = run_scenario(_sc(design), 1)
    r2, _ = run_scenario(_sc(design, **ZERO), 1)
    d = np.hypot(r0["joint_e_m"] - r2["joint_e_m"], r0["joint_d_m"] - r2["joint_d_m"])
    assert d.max() < 0.05
    m0, m2 = metrics(r0)["max_error_after_5s_m"], metrics(r2)["max_error_after_5s_m"]
    assert abs(m2 / m0 - 1) < 0.05


@pytest.mark.parametrize("vel", [None, 0.05])
def test_filter_error_covariance_matches_steady_state(vel):
    """On the filter's own linear model (white-acceleration CV, T = 0.1 s, q = 0.3,
    sigma_p = 5 cm, optionally sigma_v = 5 cm/s), the estimation error's sample covariance
    equals the predicted a-posteriori steady-state P: 400 independent runs, error taken at
    4 samples 100 steps apart (decorrelated: |eig(F - LHF)|^100 < 1e-4), n = 1600; variances
    within 4 sqrt(2/n) relative, the correlation within 4 (1 - rho^2)/sqrt(n)."""
    T, q, sp = 0.1, 0.3, 0.05
    f = design_axis(T, q, sp, vel)
    M = (np.eye(2) - f.L @ f.H) @ f.F
    assert np.abs(np.linalg.eigvals(M)).max() ** 100 < 1e-4
    rng = np.random.default_rng(11)
    Lq = np.linalg.cholesky(f.Q)
    errs = []
    for _ in range(400):
        x = np.zeros((401, 2))
        x[0] = [0.0, rng.normal(0, 1.0)]
        for k in range(400):
            x[k + 1] = f.F @ x[k] + Lq @ rng.standard_normal(2)
        y = x[:, :1] + sp * rng.standard_normal((401, 1))
        if vel is not None:
            y = np.column_stack([y, x[:, 1] + vel * rng.standard_normal(401)])
        xh = run_filter(y, f.gain_2x2(), T)
        errs.append((xh - x)[[100, 200, 300, 400]])
    e = np.concatenate(errs)
    n = e.shape[0]
    C = np.cov(e.T)
    P = f.P_post
    for i in range(2):
        assert abs(C[i, i] / P[i, i] - 1) < 4 * math.sqrt(2 / n), (i, C, P)
    rho_p = P[0, 1] / math.sqrt(P[0, 0] * P[1, 1])
    rho_s = C[0, 1] / math.sqrt(C[0, 0] * C[1, 1])
    assert abs(rho_s - rho_p) < 4 * (1 - rho_p**2) / math.sqrt(n)


@pytest.mark.parametrize("opts", [
    {"position_sigma_m": 0.05},
    {"position_sigma_m": 0.05, "velocity": "measured", "position_bias_sigma_m": 0.02},
    {"position_sigma_m": 0.03, "position_rate_hz": 20.0, "position_latency_s": 0.1},
])
def test_kernel_filter_equals_python_reference(opts):
    """The compiled loop's filter is the steady-state filter of ``run_filter`` applied to the
    true joint position (and velocity) plus the pre-generated errors, predicted over the
    latency: the controller's position and velocity inputs agree to 1e-12; the air-data
    error sequence is what the controller's alpha input carries."""
    sc = _sc("lqr-hose", **opts)
    p = prepare(sc, 2)
    raw = run(p.plant, p.x0, sc.run.duration_s, sc.run.dt_s, u_open_deg=p.u_deg,
              controller=p.controller)
    sa = raw.sensor_arrays
    n_sens, lat, velm = int(sa["ints"][1]), int(sa["ints"][2]), int(sa["ints"][3])
    Ts = n_sens * sc.run.dt_s
    steps = np.arange(0, raw.t_s.size, n_sens)
    ns = steps.size
    n_ctrl = int(round(sc.controller.period_s / sc.run.dt_s))
    for a in range(2):
        y = DiagView(raw.diag[steps]).joint_ned_m[:, 1 + a] + sa["position_m"][:ns, a]
        if velm:
            y = np.column_stack([y, DiagView(raw.diag[steps]).joint_velocity_ned_mps[:, 1 + a]
                                 + sa["velocity_mps"][:ns, a]])
        xh = run_filter(y, sa["gain"][a], Ts)
        for kc, st in enumerate(range(0, raw.t_s.size, n_ctrl)):
            ks = st // n_sens
            j = ks - lat
            if j < 0:
                assert raw.z_ctrl[st, a] == 0.0
                continue
            pe = xh[j, 0] + lat * Ts * xh[j, 1] - p.reference_ned_m[1 + a]
            assert abs(raw.z_ctrl[st, a] - pe) < 1e-12
            assert abs(raw.z_ctrl[st, 2 + a] - xh[j, 1]) < 1e-12
            if a == 0:  # the air-data error is added to alpha - alpha_ref
                da = DiagView(raw.diag[st]).alpha_rad - p.controller.alpha_ref_rad
                assert abs(raw.z_ctrl[st, 4] - da - sa["control"][kc, 0]) < 1e-12
