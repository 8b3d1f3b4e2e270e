"""Closed-form potential-flow kernels of the receiver's forebody (disturbances.forebody), on
the packed parameter vector its ``ForebodyModel.packed()`` writes: the wind field the compiled
loop evaluates at the drogue and on the hose (dynamics.wind). Layer 1: pure numerics, so
that the simulator does not import the disturbance models it is handed."""

from __future__ import annotations

import math

import numba as nb
import numpy as np

# packed layout
I_ENABLED = 0
I_V = 1
I_START = 2  # 3 values: probe-tip start, NED
I_VEL = 5  # 3 values: probe-tip velocity, NED
I_TBEGIN = 8
I_TARRIVE = 9
I_TIPOFF = 10  # 3 values: probe tip minus nose apex, NED
I_RIM_R = 13
I_RIM_N = 14
I_NSRC = 15
HEADER = 16  # then n_src rows of (north_a, north_b, strength) relative to the apex


@nb.njit(cache=True, no_cfunc_wrapper=True, inline="always")
def _end_point(s, rho2):
    """A segment end point at axial offset ``s``: ``r``, ``1/r``, ``1/(r (r + s))`` (s >= 0)
    and ``1/(r (r - s))`` (s <= 0); the reciprocals 0 where not defined or r < 1e-9."""
    r = math.sqrt(s * s + rho2)
    inv = 0.0
    p_ = 0.0
    m_ = 0.0
    if r >= 1e-9:
        inv = 1.0 / r
        if s >= 0.0:
            p_ = 1.0 / (r * (r + s))
        if s <= 0.0:
            m_ = 1.0 / (r * (r - s))
    return r, inv, p_, m_


@nb.njit(cache=True, no_cfunc_wrapper=True)
def _sources_at(params, dx, dy, dz, acc):
    """Add the induced velocity at offset (dx, dy, dz) from the apex to ``acc`` (3,).

    Contiguous segments (one's ``a`` the next one's ``b``, as ``ForebodyModel.sources``
    writes them) share their common end point's distance and reciprocals: the same
    floating-point operations on the same operands as evaluating each segment on its own,
    so the result is identical bit for bit, at about half the square roots and divisions."""
    rho2 = dy * dy + dz * dz
    rho = -1.0  # sqrt(rho2), computed when first needed (a segment across the point)
    ux = 0.0
    ur_over_rho = 0.0  # u_rho / rho
    n_src = int(params[I_NSRC])
    inv4pi = 1.0 / (4.0 * math.pi)
    have = False  # the previous segment's a end point is cached
    pa = 0.0
    ps = 0.0
    pr = 0.0
    pinv = 0.0
    pp_ = 0.0
    pm_ = 0.0
    for k in range(n_src):
        a = params[HEADER + 3 * k]
        b = params[HEADER + 3 * k + 1]
        q = params[HEADER + 3 * k + 2]
        if a == b:  # point source of volume flux q
            have = False
            sx = dx - a
            r2 = sx * sx + rho2
            if r2 < 1e-12:
                continue
            f = q * inv4pi / (r2 * math.sqrt(r2))
            ux += f * sx
            ur_over_rho += f
        else:  # segment a < b (north offsets) of constant density q
            s1 = dx - a
            r1, inv1, p1, m1 = _end_point(s1, rho2)
            if have and b == pa:
                s2, r2, inv2, p2, m2 = ps, pr, pinv, pp_, pm_
            else:
                s2 = dx - b
                r2, inv2, p2, m2 = _end_point(s2, rho2)
            have = True
            pa, ps, pr, pinv, pp_, pm_ = a, s1, r1, inv1, p1, m1
            if r1 < 1e-9 or r2 < 1e-9:
                continue
            ux += q * inv4pi * (inv2 - inv1)
            # u_rho = q/(4 pi rho) (s1/r1 - s2/r2), written without cancellation off the segment
            if s1 >= 0.0 and s2 >= 0.0:
                ur_over_rho += q * inv4pi * (p2 - p1)
            elif s1 <= 0.0 and s2 <= 0.0:
                ur_over_rho += q * inv4pi * (m1 - m2)
            else:
                if rho < 0.0:
                    rho = math.sqrt(rho2)
                if rho > 1e-9:
                    ur_over_rho += q * inv4pi * (s1 / r1 - s2 / r2) / rho2
    acc[0] += ux
    acc[1] += ur_over_rho * dy
    acc[2] += ur_over_rho * dz


@nb.njit(cache=True, no_cfunc_wrapper=True)
def forebody_wind_ned(params, t_s, r_ned_m, out):
    """Induced air velocity [m/s] in tanker NED at point ``r_ned_m`` and time ``t_s`` into ``out``.

    ``params`` from :meth:`ForebodyModel.packed`; ``params[0] == 0`` means disabled (out = 0).
    With ``canopy_points > 0`` the result is the mean over the point and that many points on a
    circle of ``canopy_radius_m`` about it, in the plane normal to north.
    """
    out[0] = 0.0
    out[1] = 0.0
    out[2] = 0.0
    if params[I_ENABLED] == 0.0:
        return
    tau = t_s - params[I_TBEGIN]
    t_move = params[I_TARRIVE] - params[I_TBEGIN]
    if tau < 0.0:
        tau = 0.0
    if tau > t_move:
        tau = t_move
    apex_n = params[I_START] + tau * params[I_VEL] - params[I_TIPOFF]
    apex_e = params[I_START + 1] + tau * params[I_VEL + 1] - params[I_TIPOFF + 1]
    apex_d = params[I_START + 2] + tau * params[I_VEL + 2] - params[I_TIPOFF + 2]
    dx = r_ned_m[0] - apex_n
    dy = r_ned_m[1] - apex_e
    dz = r_ned_m[2] - apex_d
    n_rim = int(params[I_RIM_N])
    _sources_at(params, dx, dy, dz, out)
    if n_rim > 0:
        rr = params[I_RIM_R]
        for k in range(n_rim):
            phi = 2.0 * math.pi * k / n_rim
            _sources_at(params, dx, dy + rr * math.cos(phi), dz + rr * math.sin(phi), out)
        w = 1.0 / (n_rim + 1)
        out[0] *= w
        out[1] *= w
        out[2] *= w


@nb.njit(cache=True, no_cfunc_wrapper=True)
def forebody_wind_ned_many(params, t_s, r_ned_m, out):
    """:func:`forebody_wind_ned` at times ``t_s`` (n,) and points ``r_ned_m`` (n, 3) into
    ``out`` (n, 3): the same kernel per point, in one compiled loop."""
    tmp = np.empty(3)
    for i in range(t_s.size):
        forebody_wind_ned(params, t_s[i], r_ned_m[i], tmp)
        for k in range(3):
            out[i, k] = tmp[k]


__all__ = ["forebody_wind_ned", "forebody_wind_ned_many", "I_ENABLED", "I_V", "I_START",
           "I_VEL", "I_TBEGIN", "I_TARRIVE", "I_TIPOFF", "I_RIM_R", "I_RIM_N", "I_NSRC",
           "HEADER"]
