"""The benchmarks' NumPy/solve_ivp baseline (benchmarks/baseline.py) agrees with the compiled
closed loop on the same worst case (N = 1, moderate turbulence, forebody, 1 m offset, LQR at
10 Hz), so the speed ratio in benchmarks/run.py compares two codes computing the same thing."""

from __future__ import annotations

import sys
from pathlib import Path

import numpy as np

# appended, not prepended: benchmarks/control.py must not shadow python-control
sys.path.append(str(Path(__file__).resolve().parents[2] / "benchmarks"))

import baseline  # noqa: E402
import worst_case  # noqa: E402

from paradrogue.dynamics.records import DiagView  # noqa: E402


def test_baseline_matches_compiled_loop_over_2s():
    """Ball-joint position within 1 mm and the same joint mode (stick/slip) at every step
    over 2 s, which include the breakaway at t = 0 and the re-stick. Tolerance: the two codes
    integrate the same equations with different integrators (fixed-step RK4 at 0.025 s
    against adaptive RK45 at rtol 1e-6); measured 0.07 mm, so 1 mm leaves a margin for
    platform differences while a modelling difference (a load, a sign, a lever arm) moves
    the joint by centimetres within a second."""
    case = worst_case.build_case(1, seed=3, duration_s=2.0)
    raw = worst_case.run_case(case)
    base = baseline.run_baseline(case)
    assert raw.t_s.shape == base.t_s.shape
    np.testing.assert_allclose(raw.t_s, base.t_s, atol=1e-12)
    assert np.array_equal(raw.mode, base.mode)
    assert base.mode.min() == 0 and base.mode.max() == 1  # both stick and slip exercised
    r = DiagView(raw.diag).joint_ned_m
    diff = np.linalg.norm(r - base.r_joint_ned_m, axis=1)
    assert diff.max() < 1e-3, diff.max()
    # the sampled commands agree too (0.005 deg measured; the gain is ~1e4 deg/m-scale)
    assert np.abs(raw.u_cmd_deg - base.u_cmd_deg).max() < 0.05
