"""Small oscillations of one hose link with the drogue against closed-form frequencies."""

import math

import numpy as np
import pytest

from paradrogue.dynamics.friction import JointFriction
from paradrogue.dynamics.integrate import run
from paradrogue.dynamics.plant import PlantConfig, build_plant
from paradrogue.dynamics.records import DiagView
from paradrogue.frames import quat_from_euler, quat_multiply


def _hanging(plant, amp_rad, axis):
    """Link and drogue hanging straight down (x axes up), tilted by amp about ``axis``."""
    q = quat_from_euler(0.0, math.pi / 2 - amp_rad, 0.0)  # swing in the north-down plane
    if axis == "yaw":  # swing in the east-down plane: hanging, then turned about north
        rot = np.array([math.cos(amp_rad / 2), math.sin(amp_rad / 2), 0.0, 0.0])
        q = quat_multiply(rot, quat_from_euler(0.0, math.pi / 2, 0.0))
    return plant.pack_state([q], q)


def _period(t, y):
    s = np.signbit(y)
    idx = np.flatnonzero(s[1:] != s[:-1])
    tz = t[idx] - y[idx] * (t[idx + 1] - t[idx]) / (y[idx + 1] - y[idx])
    return 2.0 * float(np.mean(np.diff(tz)))


@pytest.mark.parametrize("axis", ["pitch", "yaw"])
def test_compound_pendulum_stuck_joint(axis):
    """Verifies the period of link + stuck drogue swinging under gravity (0.5 deg amplitude)
    against the compound pendulum T = 2 pi sqrt(I_pin / (m g l_cg)) built by hand from the
    link (uniform rod) and drogue (mass, c.g., inertia about the ball joint) properties.
    Tolerance 1e-4 relative (amplitude correction theta^2/16 ~ 5e-6; dt = 0.005 s)."""
    plant = build_plant(PlantConfig(n_links=1, aero_model="none", hose_aero_on=False,
                                    joint=JointFriction("stick-slip", preload_N=1e5)))
    pp = plant.param
    L, ml, md = pp("link_length_m"), pp("link_mass_kg"), pp("drogue_mass_kg")
    c = abs(pp("drogue_cg_body_m")[0])
    jd = pp("drogue_inertia_joint_body_kg_m2")
    i_link = pp("link_transverse_inertia_kg_m2")
    i_drogue_joint = jd[1, 1] if axis == "pitch" else jd[2, 2]
    i_pin = i_link + i_drogue_joint + md * (L**2 + 2.0 * L * c)
    m_l_cg = ml * L / 2 + md * (L + c)
    t_closed = 2.0 * math.pi * math.sqrt(i_pin / (m_l_cg * pp("gravity_mps2")))
    raw = run(plant, _hanging(plant, math.radians(0.5), axis), 30.0, 0.005)
    y = DiagView(raw.diag).joint_ned_m[:, 0 if axis == "pitch" else 1]
    assert raw.mode.max() == 0
    assert _period(raw.t_s, y) == pytest.approx(t_closed, rel=1e-4)


def test_double_pendulum_normal_modes_free_joint():
    """Verifies the two in-plane normal-mode frequencies of the link + free (frictionless)
    drogue double pendulum, hanging, against the eigenvalues of the linearised 2-DOF
    Lagrangian M q'' + K q = 0 (M, K by hand from the rod and drogue properties). Each mode
    is excited alone (eigenvector initial shape); tolerance 2e-4 relative."""
    plant = build_plant(PlantConfig(n_links=1, aero_model="none", hose_aero_on=False,
                                    joint=JointFriction("frictionless")))
    pp = plant.param
    L, ml, md, g = pp("link_length_m"), pp("link_mass_kg"), pp("drogue_mass_kg"), pp("gravity_mps2")
    c = abs(pp("drogue_cg_body_m")[0])
    jd_yy = pp("drogue_inertia_joint_body_kg_m2")[1, 1]
    # angles th1 (link), th2 (drogue) from the downward vertical, small
    m = np.array([[pp("link_transverse_inertia_kg_m2") + md * L**2, md * L * c],
                  [md * L * c, jd_yy]])
    k = np.diag([(ml * L / 2 + md * L) * g, md * c * g])
    lam, vec = np.linalg.eig(np.linalg.solve(m, k))
    for j in range(2):
        v = vec[:, j] / np.max(np.abs(vec[:, j])) * math.radians(0.3)
        ql = quat_from_euler(0.0, math.pi / 2 - v[0], 0.0)
        qd = quat_from_euler(0.0, math.pi / 2 - v[1], 0.0)
        t_closed = 2.0 * math.pi / math.sqrt(lam[j])
        dt = min(0.005, t_closed / 200)
        raw = run(plant, plant.pack_state([ql], qd), round(8 * t_closed / dt) * dt, dt,
                  stick_at_start=False)
        w, x, y, z = raw.x[:, plant.layout.q_drogue].T
        north = w * w + x * x - y * y - z * z  # north component of the drogue x axis
        assert _period(raw.t_s, north) == pytest.approx(t_closed, rel=2e-4)
