"""Ball-joint stick-slip friction: holding below the static limit, kinetic decay above it,
clean transitions."""

import math

import numpy as np
import pytest

from paradrogue.dynamics.friction import JointFriction
from paradrogue.dynamics.integrate import run
from paradrogue.dynamics.plant import PlantConfig, build_plant
from paradrogue.dynamics.records import DiagView
from paradrogue.frames import quat_from_euler
from paradrogue.units import IN_M, LBF_N


def test_paper_friction_limits():
    """Verifies M_s = mu_s F r = 0.74 * 300 lbf * 4 in = 100.3 N m and M_k = 77.3 N m."""
    j = JointFriction()
    assert j.static_limit_Nm == pytest.approx(0.74 * 300 * LBF_N * 4 * IN_M)
    assert j.static_limit_Nm == pytest.approx(100.33, abs=0.01)
    assert j.kinetic_Nm == pytest.approx(77.28, abs=0.01)


def _bent_equilibrium(ratio):
    """Link and drogue at rest under gravity with the composite c.g. straight below the pin
    and the drogue bent on the joint so that its weight moment about the joint is
    ``ratio * M_s``: returns (plant, x0, expected holding moment [N m])."""
    plant = build_plant(PlantConfig(n_links=1, aero_model="none", hose_aero_on=False))
    pp = plant.param
    md, cx, g = pp("drogue_mass_kg"), pp("drogue_cg_body_m")[0], pp("gravity_mps2")
    L, ml = pp("link_length_m"), pp("link_mass_kg")
    m_hold = ratio * pp("static_limit_Nm")
    s_psi = m_hold / (md * g * abs(cx))  # drogue axis angle psi from the upward vertical
    psi = math.asin(s_psi)
    phi = math.asin(md * cx * s_psi / (ml * L / 2 + md * L))  # link angle: c.g. under pin
    ql = quat_from_euler(0.0, math.pi / 2 - phi, 0.0)
    qd = quat_from_euler(0.0, math.pi / 2 - psi, 0.0)
    return plant, plant.pack_state([ql], qd), m_hold


def test_no_relative_motion_below_static_limit():
    """Verifies that a joint loaded to 80 % of M_s stays stuck: the bent hose-drogue at rest
    stays at rest for 5 s (rates < 1e-12 rad/s), and the solved holding moment equals the
    drogue's weight moment about the joint, m_d g |c| sin(psi) (1e-9 relative)."""
    plant, x0, m_hold = _bent_equilibrium(0.8)
    raw = run(plant, x0, 5.0)
    assert np.all(raw.mode == 0)
    assert np.abs(raw.x[:, plant.layout.w_link]).max() < 1e-12
    hm = np.linalg.norm(DiagView(raw.diag).joint_moment_ned_Nm, axis=1)
    assert hm == pytest.approx(np.full(hm.size, m_hold), rel=1e-9)


def test_breakaway_above_static_limit_then_clean_restick():
    """Verifies that a joint loaded to 130 % of M_s breaks away on the first step, transmits
    exactly the kinetic moment M_k while slipping, and re-sticks once with a holding moment
    below M_s: exactly two mode changes over 10 s (stick -> slip -> stick), no chatter."""
    plant, x0, _ = _bent_equilibrium(1.3)
    raw = run(plant, x0, 10.0)
    assert raw.mode[0] == 1
    hm = np.linalg.norm(DiagView(raw.diag).joint_moment_ned_Nm, axis=1)
    slip = raw.mode == 1
    assert hm[slip] == pytest.approx(np.full(slip.sum(), plant.param("kinetic_Nm")), rel=1e-12)
    assert np.all(hm[~slip] <= plant.param("static_limit_Nm"))
    assert np.count_nonzero(np.diff(raw.mode)) == 1  # the breakaway is at t = 0
    assert raw.mode[-1] == 0


def test_relative_rate_decays_at_kinetic_moment():
    """Verifies slip dynamics against the closed form: a drogue rolling at 10 rad/s on a
    resting link (no gravity, no aero) decelerates at M_k / I_xx (77.3 N m / 0.993 kg m^2),
    i.e. linearly, and sticks within one step of t* = p0 I_xx / M_k; after that the relative
    rate is exactly zero and the joint stays stuck (one mode change)."""
    plant = build_plant(PlantConfig(n_links=1, aero_model="none", hose_aero_on=False,
                                    gravity_mps2=0.0))
    q = np.array([1.0, 0.0, 0.0, 0.0])
    p0 = 10.0
    raw = run(plant, plant.pack_state([q], q, [[0.0, 0.0]], [p0, 0.0, 0.0]), 0.5,
              stick_at_start=False)
    i_xx = plant.param("drogue_inertia_joint_body_kg_m2")[0, 0]
    m_k = plant.param("kinetic_Nm")
    p = raw.x[:, plant.layout.omega_drogue][:, 0]
    slip = raw.mode == 1
    assert p[slip] == pytest.approx(p0 - m_k / i_xx * raw.t_s[slip], rel=1e-3)
    t_star = p0 * i_xx / m_k
    t_stick = raw.t_s[np.argmax(raw.mode == 0)]
    assert t_star <= t_stick <= t_star + 0.025 + 1e-12
    assert np.count_nonzero(np.diff(raw.mode)) == 1
    assert np.all(p[~slip] == 0.0) or np.abs(p[~slip]).max() < 1e-12


def test_viscous_joint_decay_rate():
    """Verifies the viscous option M = -b_f w_rel: the roll rate decays as
    exp(-b_f t / I_xx) (b_f = 5 N m s/rad, 1 s; RK4 at dt = 0.025 with lambda dt = 0.13:
    5e-5 relative, measured 1.2e-5)."""
    plant = build_plant(PlantConfig(n_links=1, aero_model="none", hose_aero_on=False,
                                    gravity_mps2=0.0,
                                    joint=JointFriction("viscous", b_f_Nms_rad=5.0)))
    q = np.array([1.0, 0.0, 0.0, 0.0])
    raw = run(plant, plant.pack_state([q], q, [[0.0, 0.0]], [2.0, 0.0, 0.0]), 1.0,
              stick_at_start=False)
    p = raw.x[:, plant.layout.omega_drogue][:, 0]
    expected = 2.0 * np.exp(-5.0 * raw.t_s / plant.param("drogue_inertia_joint_body_kg_m2")[0, 0])
    assert p == pytest.approx(expected, rel=5e-5)


def test_no_chatter_in_aero_run_with_offsets():
    """Verifies clean switching in a realistic run: at 125 KIAS with a 5 m lateral initial
    offset (N = 1, stick-slip) the joint breaks away and re-sticks several times (measured:
    7 changes), each mode lasting at least 3 steps (no flip-flop at the fixed step), and the
    stuck phases hold |M_h| <= M_s."""
    from paradrogue.dynamics.plant import initial_state
    from paradrogue.dynamics.trim import natural_catenary

    st = natural_catenary(n_links=1)
    plant = build_plant(PlantConfig(n_links=1))
    x0 = initial_state(plant, st.link_quat, st.drogue_quat, st.u_deg, 5.0, 0.0)
    raw = run(plant, x0, 20.0)
    sw = np.flatnonzero(np.diff(raw.mode))
    assert sw.size >= 3
    assert np.diff(sw).min() >= 3
    hm = np.linalg.norm(DiagView(raw.diag).joint_moment_ned_Nm, axis=1)
    assert np.all(hm[raw.mode == 0] <= plant.param("static_limit_Nm") + 1e-9)
