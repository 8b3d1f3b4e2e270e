"""Frames and quaternions.

Frames: T = tanker-fixed north-east-down (NED), origin at the refueling point, tanker flying
north, the air moving aft (-x_T) at the true airspeed. B = a body frame (hose link or drogue):
x forward (toward the tanker / into the wind), y starboard, z down.

Quaternions are scalar-first ``q = [q0, q1, q2, q3]``, Hamilton product, and ``q`` maps body
to NED: ``v_T = C(q) v_B``. Kinematics (Eqs. 12, 15 with the misprinted Omega corrected):
``q_dot = 0.5 * q (x) [0, omega_B]``, omega_B the body rate relative to T in body axes.
"""

from __future__ import annotations

import math

import numba as nb
import numpy as np


@nb.njit(cache=True, no_cfunc_wrapper=True)
def quat_to_dcm_into(q, c):
    """Direction-cosine matrix C_B^T (body -> NED) of unit quaternion ``q`` into ``c`` (3,3)."""
    w, x, y, z = q[0], q[1], q[2], q[3]
    c[0, 0] = w * w + x * x - y * y - z * z
    c[0, 1] = 2.0 * (x * y - w * z)
    c[0, 2] = 2.0 * (x * z + w * y)
    c[1, 0] = 2.0 * (x * y + w * z)
    c[1, 1] = w * w - x * x + y * y - z * z
    c[1, 2] = 2.0 * (y * z - w * x)
    c[2, 0] = 2.0 * (x * z - w * y)
    c[2, 1] = 2.0 * (y * z + w * x)
    c[2, 2] = w * w - x * x - y * y + z * z


@nb.njit(cache=True, no_cfunc_wrapper=True)
def quat_to_dcm(q):
    """Direction-cosine matrix C_B^T (body -> NED) of a unit quaternion (scalar first)."""
    c = np.empty((3, 3))
    quat_to_dcm_into(q, c)
    return c


@nb.njit(cache=True, no_cfunc_wrapper=True)
def quat_derivative(q, omega_body_rad_s, out):
    """out = 0.5 * q (x) [0, omega] (standard kinematics, Eqs. 12/15 corrected)."""
    w, x, y, z = q[0], q[1], q[2], q[3]
    p, r_, s = omega_body_rad_s[0], omega_body_rad_s[1], omega_body_rad_s[2]
    out[0] = 0.5 * (-x * p - y * r_ - z * s)
    out[1] = 0.5 * (w * p + y * s - z * r_)
    out[2] = 0.5 * (w * r_ + z * p - x * s)
    out[3] = 0.5 * (w * s + x * r_ - y * p)


@nb.njit(cache=True, no_cfunc_wrapper=True)
def quat_multiply(a, b):
    """Hamilton product a (x) b."""
    out = np.empty(4)
    out[0] = a[0] * b[0] - a[1] * b[1] - a[2] * b[2] - a[3] * b[3]
    out[1] = a[0] * b[1] + a[1] * b[0] + a[2] * b[3] - a[3] * b[2]
    out[2] = a[0] * b[2] - a[1] * b[3] + a[2] * b[0] + a[3] * b[1]
    out[3] = a[0] * b[3] + a[1] * b[2] - a[2] * b[1] + a[3] * b[0]
    return out


@nb.njit(cache=True, no_cfunc_wrapper=True, inline="always")
def quat_multiply_parts(a0, a1, a2, a3, b0, b1, b2, b3):
    """:func:`quat_multiply` on the components (a tuple): the same operations, allocating
    nothing (for kernels compiled without reference counting)."""
    return (a0 * b0 - a1 * b1 - a2 * b2 - a3 * b3,
            a0 * b1 + a1 * b0 + a2 * b3 - a3 * b2,
            a0 * b2 - a1 * b3 + a2 * b0 + a3 * b1,
            a0 * b3 + a1 * b2 - a2 * b1 + a3 * b0)


@nb.njit(cache=True, no_cfunc_wrapper=True)
def quat_normalize(q):
    """Unit quaternion with non-negative scalar part (explicit norm control)."""
    n = math.sqrt(q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3])
    s = 1.0 / n if q[0] >= 0.0 else -1.0 / n
    return q * s


def quat_from_euler(roll_rad: float, pitch_rad: float, yaw_rad: float) -> np.ndarray:
    """Quaternion (body -> NED) of 3-2-1 Euler angles (yaw, then pitch, then roll)."""
    cr, sr = math.cos(roll_rad / 2), math.sin(roll_rad / 2)
    cp, sp = math.cos(pitch_rad / 2), math.sin(pitch_rad / 2)
    cy, sy = math.cos(yaw_rad / 2), math.sin(yaw_rad / 2)
    return np.array([
        cr * cp * cy + sr * sp * sy,
        sr * cp * cy - cr * sp * sy,
        cr * sp * cy + sr * cp * sy,
        cr * cp * sy - sr * sp * cy,
    ])


def euler_from_quat(q: np.ndarray) -> tuple[float, float, float]:
    """3-2-1 Euler angles (roll, pitch, yaw) [rad] of a body -> NED quaternion."""
    c = quat_to_dcm(np.asarray(q, dtype=float))
    pitch = -math.asin(max(-1.0, min(1.0, c[2, 0])))
    return math.atan2(c[2, 1], c[2, 2]), pitch, math.atan2(c[1, 0], c[0, 0])


def quat_from_dcm(c: np.ndarray) -> np.ndarray:
    """Unit quaternion (scalar first, q0 >= 0) of a body -> NED rotation matrix."""
    c = np.asarray(c, dtype=float)
    tr = np.trace(c)
    if tr > 0:
        s = 2.0 * math.sqrt(1.0 + tr)
        q = np.array([0.25 * s, (c[2, 1] - c[1, 2]) / s, (c[0, 2] - c[2, 0]) / s,
                      (c[1, 0] - c[0, 1]) / s])
    elif c[0, 0] > c[1, 1] and c[0, 0] > c[2, 2]:
        s = 2.0 * math.sqrt(1.0 + c[0, 0] - c[1, 1] - c[2, 2])
        q = np.array([(c[2, 1] - c[1, 2]) / s, 0.25 * s, (c[0, 1] + c[1, 0]) / s,
                      (c[0, 2] + c[2, 0]) / s])
    elif c[1, 1] > c[2, 2]:
        s = 2.0 * math.sqrt(1.0 + c[1, 1] - c[0, 0] - c[2, 2])
        q = np.array([(c[0, 2] - c[2, 0]) / s, (c[0, 1] + c[1, 0]) / s, 0.25 * s,
                      (c[1, 2] + c[2, 1]) / s])
    else:
        s = 2.0 * math.sqrt(1.0 + c[2, 2] - c[0, 0] - c[1, 1])
        q = np.array([(c[1, 0] - c[0, 1]) / s, (c[0, 2] + c[2, 0]) / s,
                      (c[1, 2] + c[2, 1]) / s, 0.25 * s])
    return quat_normalize(q)


# ---- vectorised helpers (NumPy, not compiled): linearisations and the bound
def quat_multiply_batch(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """Hamilton product (scalar first), broadcasting over leading axes."""
    a0, a1, a2, a3 = np.moveaxis(a, -1, 0)
    b0, b1, b2, b3 = np.moveaxis(b, -1, 0)
    return np.stack([a0 * b0 - a1 * b1 - a2 * b2 - a3 * b3,
                     a0 * b1 + a1 * b0 + a2 * b3 - a3 * b2,
                     a0 * b2 - a1 * b3 + a2 * b0 + a3 * b1,
                     a0 * b3 + a1 * b2 - a2 * b1 + a3 * b0], axis=-1)


def quat_exp(phi: np.ndarray) -> np.ndarray:
    """exp(phi / 2) as a unit quaternion (rotation by the vector phi [rad])."""
    ang = np.linalg.norm(phi, axis=-1, keepdims=True)
    half = 0.5 * ang
    s = np.where(ang > 1e-300, np.sin(half) / np.where(ang > 1e-300, ang, 1.0), 0.5)
    return np.concatenate([np.cos(half), s * phi], axis=-1)


def quat_log_relative(q_nom: np.ndarray, q: np.ndarray) -> np.ndarray:
    """phi with q = q_nom (x) exp(phi / 2) (small rotations; sign-safe)."""
    qc = q_nom * np.array([1.0, -1.0, -1.0, -1.0])
    d = quat_multiply_batch(qc, q)
    sgn = np.where(d[..., :1] < 0.0, -1.0, 1.0)
    d = d * sgn
    v = d[..., 1:]
    sn = np.linalg.norm(v, axis=-1, keepdims=True)
    ang = 2.0 * np.arctan2(sn, d[..., :1])
    scale = np.where(sn > 1e-300, ang / np.where(sn > 1e-300, sn, 1.0), 2.0)
    return scale * v


def quat_conjugate(q: np.ndarray) -> np.ndarray:
    """Conjugate (inverse of a unit quaternion), scalar first, broadcasting."""
    return np.asarray(q, float) * np.array([1.0, -1.0, -1.0, -1.0])


@nb.njit(cache=True, no_cfunc_wrapper=True)
def skew(v):
    """Cross-product matrix [v x]."""
    m = np.zeros((3, 3))
    m[0, 1] = -v[2]
    m[0, 2] = v[1]
    m[1, 0] = v[2]
    m[1, 2] = -v[0]
    m[2, 0] = -v[1]
    m[2, 1] = v[0]
    return m
