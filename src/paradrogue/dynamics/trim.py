"""Static equilibrium of the hose-drogue chain at fixed actuator settings (the catenary).

The model is the one the simulator integrates (Sec. III.B, Eqs. 8-11, generalised to N hose
links): N rigid links joined by spherical joints, the first pinned at the refueling point, the
drogue on a ball joint at the last link's lower end, gravity on every body, the drogue
aerodynamics (Eq. 1 or the table lookup) with alpha and beta from the local relative wind
(Eqs. 18-20; everything is at rest, so the relative wind is the steady wind), and the
cross-flow/skin-friction hose aerodynamics of :mod:`paradrogue.dynamics.hose_aero` on each link.

Joints. Every joint is frictionless in pitch and yaw (no bending moment), but roll is held: a
frictionless spherical chain has no roll equilibrium once the drogue has a rolling moment. The
stuck ball joint holds the drogue's roll and the hose carries the resulting moment in torsion
to the reel. So

- the ball joint transmits a force and a moment along the drogue's body x axis only;
- each hose joint transmits a force and a moment along the axis of the link below it;
- the drogue and every link keep zero 3-2-1 Euler roll (body y horizontal: "no twist").
  The drogue's roll relative to the last link is then zero up to second order in the joint
  angles (the two frames differ by a swing about an axis normal to the drogue's x axis plus a
  twist of order sin(pitch) * (yaw difference)).

Solution, O(N), exact for this model:
1. the drogue's attitude (pitch, yaw) from its own moment balance about the ball joint, the
   body y and z components of aero moment + c.g. lever x weight (Eq. 11 with M_F = 0 in
   pitch and yaw) vanishing. It does not depend on the hose, since the joint force has no
   moment about the joint. The x component is the roll moment the joint carries.
2. the force the drogue applies to the hose, F = C_Bd^T F_aero + m_d g (Eq. 10);
3. marching up the hose, each link's direction from its moment balance about its upper end,
   given the force and torsion from below, its weight and its own aerodynamic force (which
   depends on its direction: a 2-D Newton root per link); its upper joint force follows from
   its force balance. The force at the tanker is Eq. 8 for N links.

Elastic hose (``hose_axial_stiffness_N`` = EA, docs/dynamics.md "Hose axial elasticity"): the
dynamics' model, each link a rigid body of length l whose lower joint sits on a spring along
its axis, stretched by ``s = T l / EA`` with T the axial component of the force from below.
The force from below then acts at ``(l + s) e``; ``s`` depends on the link's direction
through T, which the same 2-D Newton root takes in (``s / l = -F_k . e / EA``).
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass, field, replace
from typing import Any

import numpy as np

from .. import paper
from ..aero.linear import COEFF_TO_SI, aero_loads, alpha_beta_from_air_velocity
from ..aero.models import aero_name, kernel_aero, resolve_aero
from ..aero.struts import check_separation_angles, strut_scale
from ..atmosphere import flight_condition
from ..errors import InputError, ParadrogueError, check_finite, check_range
from ..frames import quat_from_euler, quat_to_dcm
from ..mass import drogue_mass_properties, hose_properties, paper_g
from ..units import RAD_DEG
from .hose_aero import HoseAeroCoefficients, segment_aero_force
from .limits import MAX_LINKS, check_links
from .vec3 import cross3

N_LINKS_MAX = MAX_LINKS  # one limit for every command (dynamics.limits)
_TOL = 1e-11  # relative residual of the moment balances (moment / (lever * force))


class StaticsError(ParadrogueError, RuntimeError):
    """The static solver did not converge (no equilibrium in the model's range)."""


@dataclass(frozen=True)
class StaticState:
    """A static equilibrium of the hose-drogue chain. Frames: tanker NED, origin at the
    refueling point; body frames x toward the tanker, y starboard, z down."""

    # inputs
    u_deg: np.ndarray  # (4,) [deg] strut separation angles
    airspeed_kias: float  # [kt]
    altitude_m: float  # [m]
    true_airspeed_mps: float  # [m/s]
    density_kgpm3: float  # [kg/m^3]
    qbar_Pa: float  # [Pa] of the local relative wind at the drogue
    wind_ned_mps: np.ndarray  # (3,) steady air-mass velocity perturbation
    n_links: int
    link_length_m: float  # [m]
    aero_name: str
    # attitudes (body -> NED, scalar first)
    link_quat: np.ndarray  # (N, 4)
    drogue_quat: np.ndarray  # (4,)
    # positions
    node_ned_m: np.ndarray  # (N+1, 3): node 0 = refueling point, node N = ball joint
    drogue_cg_ned_m: np.ndarray  # (3,)
    # angles
    link_angle_below_horizontal_deg: np.ndarray  # (N,) each link's elevation (Euler pitch)
    hose_angle_chord_deg: float  # chord refueling point -> ball joint, below horizontal
    hose_angle_first_link_deg: float  # first link, below horizontal
    alpha_deg: float
    beta_deg: float
    # loads
    drogue_aero_force_body_N: np.ndarray  # (3,)
    drogue_aero_moment_body_Nm: np.ndarray  # (3,) about the ball joint
    drag_N: float  # drogue aero force along the relative wind
    link_aero_force_ned_N: np.ndarray  # (N, 3) at each link's midpoint
    joint_force_ned_N: np.ndarray  # (N+1, 3) on the body below node k by the body above
    joint_moment_ned_Nm: np.ndarray  # (N+1, 3) on the body below node k (torsion only)
    roll_moment_carried_Nm: float  # joint moment on the drogue about its body x axis
    iterations: int = 0
    extras: dict[str, Any] = field(default_factory=dict)
    # elastic hose: each link's stretch [m] (T l / EA) and axial spring tension [N] (T also
    # for rigid links, whose stretch is zero)
    link_stretch_m: np.ndarray | None = None
    link_axial_tension_N: np.ndarray | None = None

    @property
    def joint_ned_m(self) -> np.ndarray:
        """Ball-joint (coupling) position [m], tanker NED relative to the refueling point."""
        return self.node_ned_m[-1]

    @property
    def tension_tanker_ned_N(self) -> np.ndarray:
        """Force [N] the hose applies to the tanker at the refueling point (Eq. 8)."""
        return -self.joint_force_ned_N[0]

    @property
    def tension_tanker_N(self) -> float:
        return float(np.linalg.norm(self.tension_tanker_ned_N))

    @property
    def tension_drogue_ned_N(self) -> np.ndarray:
        """Force [N] the drogue applies to the hose at the ball joint (Eq. 10)."""
        return -self.joint_force_ned_N[-1]

    @property
    def tension_drogue_N(self) -> float:
        return float(np.linalg.norm(self.tension_drogue_ned_N))

    @property
    def exit_tension_N(self) -> float:
        """The hose tension [N] at the exit: the tanker's force on the hose along the first
        link (what a reel's drum holds)."""
        return float(self.joint_force_ned_N[0] @ quat_to_dcm(self.link_quat[0])[:, 0])

    @property
    def link_lengths_m(self) -> np.ndarray:
        """(N,) each link's length [m] (a reel's own first link differs; unstretched)."""
        lengths = np.full(self.n_links, self.link_length_m)
        lengths[0] = self.extras.get("first_link_length_m", self.link_length_m)
        return lengths

    @property
    def torsion_tanker_Nm(self) -> float:
        """Torsion [N m] the reel holds about the first link's axis."""
        e0 = quat_to_dcm(self.link_quat[0])[:, 0]
        return float(-self.joint_moment_ned_Nm[0] @ e0)

    def summary(self) -> dict[str, Any]:
        """Plain-data summary (SI, degrees), the `trim` command's JSON."""
        return {
            "drogue_position_ned_m": self.joint_ned_m.tolist(),
            "drogue_cg_ned_m": self.drogue_cg_ned_m.tolist(),
            "hose_angle_deg": self.hose_angle_chord_deg,
            "first_link_angle_deg": self.hose_angle_first_link_deg,
            "alpha_deg": self.alpha_deg,
            "beta_deg": self.beta_deg,
            "drag_N": self.drag_N,
            "tension_N": self.tension_tanker_N,
            "tension_tanker_ned_N": self.tension_tanker_ned_N.tolist(),
            "tension_drogue_N": self.tension_drogue_N,
            "roll_moment_carried_Nm": self.roll_moment_carried_Nm,
            "u_deg": self.u_deg.tolist(),
            "airspeed_kias": self.airspeed_kias,
            "altitude_m": self.altitude_m,
            "true_airspeed_mps": self.true_airspeed_mps,
            "qbar_Pa": self.qbar_Pa,
            "links": self.n_links,
            "aero": self.aero_name,
        }


# ---------------------------------------------------------------------------------------
# drogue aerodynamics: one callable (qbar, u, alpha, beta) -> (force_body, moment_body)
# ---------------------------------------------------------------------------------------
def make_aero(aero: Any = "linear", struts: int = 2) -> tuple[str, Any]:
    """(name, model) for ``aero`` = "linear", "table", "fit:PATH" or a model object with
    ``coefficients(u_deg, alpha_deg, beta_deg)`` (the protocol of :mod:`paradrogue.aero.models`)."""
    if isinstance(aero, str):
        try:
            return aero, resolve_aero(aero, struts)
        except InputError as exc:  # name this function's parameter
            if exc.field != "drogue.aero":
                raise
            raise InputError("aero", aero, exc.why) from None
    if hasattr(aero, "coefficients") or hasattr(aero, "loads"):
        return aero_name(aero), aero
    raise InputError("aero", type(aero).__name__, "needs a coefficients(u_deg, alpha_deg, "
                     "beta_deg) method (paradrogue.aero.models)")


def _aero_evaluator(model: Any):
    """(qbar, u, alpha, beta) -> (force_body_N, moment_body_Nm) through the model's compiled
    evaluator (aero.models.kernel_aero), or its own ``loads`` if it has no coefficients."""
    if callable(getattr(model, "coefficients", None)):
        ka = kernel_aero(model, "aero")
        out = np.empty(6)
        if ka.code == 0:
            c0, cu, ca, cb = ka.linear
            u0, a0 = float(ka.u0_deg), float(ka.alpha0_deg)

            def f(qbar, u, alpha_rad, beta_rad):
                aero_loads(c0, cu, ca, cb, u, u0, a0, alpha_rad, beta_rad, qbar, COEFF_TO_SI,
                           out)
                return out[:3].copy(), out[3:].copy()

            return f
        from ..aero.table import table_loads

        ug, ag, bg, base, delta = ka.table

        def t(qbar, u, alpha_rad, beta_rad):
            table_loads(ug, ag, bg, base, delta, u, alpha_rad, beta_rad, qbar, COEFF_TO_SI,
                        out)
            return out[:3].copy(), out[3:].copy()

        return t

    def g(qbar, u, alpha_rad, beta_rad):
        ld = model.loads(qbar, u, alpha_rad * RAD_DEG, beta_rad * RAD_DEG)
        return np.asarray(ld.force_body_N, float), np.asarray(ld.moment_body_Nm, float)

    return g


def _body_axes(theta: float, psi: float) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """x, y, z body axes in NED of a zero-roll frame with pitch theta and yaw psi."""
    ct, st, cp, sp = math.cos(theta), math.sin(theta), math.cos(psi), math.sin(psi)
    return (np.array([ct * cp, ct * sp, -st]), np.array([-sp, cp, 0.0]),
            np.array([st * cp, st * sp, ct]))


def _newton2(fun, x0, scale: float, max_iter: int = 60) -> tuple[np.ndarray, int]:
    """Damped Newton for 2 equations, finite-difference Jacobian. ``fun`` returns a residual
    already normalised so that |r| < _TOL is converged."""
    x = np.array(x0, dtype=float)
    r = fun(x)
    for it in range(1, max_iter + 1):
        if np.max(np.abs(r)) < _TOL:
            return x, it - 1
        jac = np.empty((2, 2))
        for j in range(2):
            h = 1e-7 * scale
            xp = x.copy()
            xp[j] += h
            jac[:, j] = (fun(xp) - r) / h
        try:
            dx = -np.linalg.solve(jac, r)
        except np.linalg.LinAlgError:
            break
        step = 1.0
        nr = np.max(np.abs(r))
        while step > 1e-4:
            xn = x + step * dx
            rn = fun(xn)
            if np.all(np.isfinite(rn)) and np.max(np.abs(rn)) < nr:
                break
            step *= 0.5
        else:
            break
        x, r = xn, rn
    if np.max(np.abs(r)) < _TOL:
        return x, max_iter
    raise StaticsError(f"static solver did not converge (residual {np.max(np.abs(r)):.3g})")


def _pulled_root(r_link, fb: np.ndarray, guess) -> tuple[np.ndarray, int]:
    """The root of a link's moment balance with the link in tension (the force from below
    pulls it): Newton from elevations 85..-85 deg below horizontal at the guessed heading,
    the first converged root with ``fb . e < 0``."""
    total = 0
    for th in np.radians(np.arange(85.0, -86.0, -10.0)):
        try:
            x, it = _newton2(r_link, (th, guess[1]), 1.0)
        except StaticsError:
            continue
        total += it
        if float(fb @ _body_axes(x[0], x[1])[0]) < 0.0:
            return x, total
    raise StaticsError("no static state with the hose link in tension")


def _bracket_root(f, x_c: float, first: float, widest: float) -> float:
    """Root of a scalar f near x_c: widen a symmetric bracket from ``first`` to ``widest``
    [rad] until the sign changes (both ways from the centre), then Brent."""
    from scipy.optimize import brentq

    f_c = f(x_c)
    if f_c == 0.0:
        return x_c
    w = first
    while w <= widest * (1 + 1e-12):
        for a, b in ((x_c - w, x_c), (x_c, x_c + w)):
            fa, fb = (f(a), f_c) if b == x_c else (f_c, f(b))
            if fa * fb <= 0.0:
                return brentq(f, a, b, xtol=1e-15, rtol=1e-15)
        w *= 1.6
    raise StaticsError(f"no drogue trim within {math.degrees(widest):.0f} deg of "
                       f"{math.degrees(x_c):.2f} deg")


def _nested_bracket(fun, theta_c: float, psi_c: float) -> tuple[np.ndarray, int]:
    """Robust fallback for the drogue's (pitch, yaw) root when the moments are only piecewise
    smooth (a table lookup with flat or steep cells): for each yaw, the pitch root of the
    pitch moment (restoring, so bracketed near the relative wind), then the yaw root of the
    yaw moment along that curve."""
    count = [0]
    last = [theta_c]

    def theta_of(psi):
        def f(th):
            count[0] += 1
            return fun(np.array([th, psi]))[0]

        last[0] = _bracket_root(f, last[0], math.radians(1.0), math.radians(25.0))
        return last[0]

    def g(psi):
        return fun(np.array([theta_of(psi), psi]))[1]

    psi = _bracket_root(g, psi_c, math.radians(1.0), math.radians(25.0))
    x = np.array([theta_of(psi), psi])
    r = fun(x)
    if not np.max(np.abs(r)) < 1e3 * _TOL:
        raise StaticsError(f"drogue trim did not converge (residual {np.max(np.abs(r)):.3g})")
    return x, count[0]


# ---------------------------------------------------------------------------------------
# the solver
# ---------------------------------------------------------------------------------------
def check_airspeed_kias(airspeed_kias: float, field: str = "airspeed_kias") -> float:
    """The refueling airspeeds the statics accept, 80-350 KIAS (``paper.SUPPORTED_KIAS``);
    outside 90-130 KIAS the paper's drogue data are extrapolated (``aero_extrapolated``)."""
    lo, hi = paper.SUPPORTED_KIAS
    return check_range(field, airspeed_kias, lo, hi, "KIAS (the refueling airspeeds "
                       "supported)")


def aero_extrapolated(airspeed_kias: float) -> bool:
    """True outside the paper's 90-130 KIAS wind-tunnel range (Sec. II)."""
    lo, hi = paper.AIRSPEED_RANGE_KIAS
    return not lo <= airspeed_kias <= hi


def static_equilibrium(
    u_deg,
    *,
    airspeed_kias: float = paper.WIND_TUNNEL_KIAS,
    altitude_m: float = 0.0,
    n_links: int = 1,
    struts: int = 2,
    aero: Any = "linear",
    hose_full: bool = True,
    hose_aero: HoseAeroCoefficients | None = None,
    wind_ned_mps=(0.0, 0.0, 0.0),
    hose_length_m: float | None = None,
    drogue_mass_at_u: bool = False,
    hose_axial_stiffness_N: float | None = None,
    flow: Callable[[np.ndarray], np.ndarray] | None = None,
    isa_delta_K: float = 0.0,
    hose_mass_per_length_kg_m: float | None = None,
    hose_outer_diameter_m: float | None = None,
    drogue_mass: Any = None,
    first_link_length_m: float | None = None,
) -> StaticState:
    """Static equilibrium at fixed separation angles ``u_deg`` (4,) [deg].

    ``n_links`` rigid hose links (1 = the paper's two-bar pendulum), ``struts`` arms per
    quadrant (1, 2, 3; scales Table 3), ``aero`` "linear" (Eq. 1), "table", or a model object,
    ``hose_full`` (Table 6, full of fuel as in the paper's runs), ``hose_aero`` coefficients,
    ``wind_ned_mps`` a steady, uniform air-mass velocity added to the freestream (-V_tas, 0, 0).
    ``drogue_mass_at_u``: drogue mass properties with the control struts at ``u_deg``; by
    default at hole 9, as the simulator's plant (the difference moves the drogue < 0.5 mm).
    ``hose_axial_stiffness_N``: EA [N] of an elastic hose (module doc); None: rigid links.
    ``flow``: a steady, position-dependent air-mass velocity [m/s] added to the uniform air,
    ``flow(points_ned_m (n, 3)) -> (n, 3)`` (e.g. the tanker's wake), taken at the drogue's
    ball joint and at each link's two Gauss points (the dynamics' quadrature, dynamics.chain);
    the equilibrium in it is a fixed point over the positions where it is sampled.
    Another system: ``isa_delta_K`` (a hot or cold day), ``hose_length_m``,
    ``hose_mass_per_length_kg_m`` (as flown; replaces Table 6's), ``hose_outer_diameter_m``,
    ``drogue_mass`` (a :class:`~paradrogue.mass.DrogueMassProperties`; None: Tables 6-7).
    ``first_link_length_m``: a reel's first link of this length, the other N - 1 links
    sharing the rest of ``hose_length_m`` (a hose of length ``l_total`` paid out by ``ell``:
    ``hose_length_m = l_total``, ``first_link_length_m = l_0 + ell``; docs/dynamics.md
    "The hose drum unit"); None: N equal links.
    """
    u = check_separation_angles(u_deg)
    kias = check_airspeed_kias(airspeed_kias)
    if isinstance(n_links, bool) or not isinstance(n_links, int | np.integer):
        raise InputError("links", n_links, "must be an integer number of hose links")
    n = check_links(int(n_links), "links")
    strut_scale(struts)
    if not isinstance(hose_full, bool | np.bool_):
        raise InputError("hose_full", hose_full, "must be true or false")
    ha = HoseAeroCoefficients() if hose_aero is None else hose_aero
    try:
        wind = np.asarray(wind_ned_mps, dtype=float).reshape(-1)
    except (TypeError, ValueError) as exc:
        raise InputError("wind_ned_mps", wind_ned_mps, "must be 3 numbers [m/s]") from exc
    if wind.shape != (3,):
        raise InputError("wind_ned_mps", wind_ned_mps, "must be 3 numbers [m/s]")
    for i, w in enumerate(wind):
        check_finite(f"wind_ned_mps[{i}]", w)
    ea = hose_axial_stiffness_N
    if ea is not None:
        ea = check_finite("hose_axial_stiffness_N", ea)
        if ea <= 0.0:
            raise InputError("hose_axial_stiffness_N", ea, "must be > 0 N (None: rigid)")
    fc = flight_condition(kias, altitude_m, isa_delta_K)
    aero_name, model = make_aero(aero, struts)
    loads = _aero_evaluator(model)

    hose = hose_properties(hose_full, hose_length_m, hose_mass_per_length_kg_m,
                           hose_outer_diameter_m)
    own = getattr(model, "mass_properties", None)
    if drogue_mass is not None:
        drogue = drogue_mass
    elif callable(own):  # a drogue model with its own mass properties (aero.passive)
        drogue = own()
    else:
        drogue = drogue_mass_properties(u if drogue_mass_at_u else None)
    g = paper_g()
    l_first = None
    if first_link_length_m is not None:
        l0 = check_finite("first_link_length_m", first_link_length_m)
        if not (l0 > 0.0 and (l0 < hose.length_m if n > 1
                              else abs(l0 - hose.length_m) <= 1e-9 * hose.length_m)):
            raise InputError("first_link_length_m", l0, f"must be > 0 and shorter than the "
                             f"hose ({hose.length_m:g} m; one link: the hose itself)")
        if ea is not None:
            raise InputError("first_link_length_m", l0, "needs rigid links")
        l_first = l0
    v_air = np.array([-fc.true_airspeed_mps, 0.0, 0.0]) + wind  # air velocity, NED
    vmag = float(np.linalg.norm(v_air))
    if vmag < 0.5 * fc.true_airspeed_mps:
        raise InputError("wind_ned_mps", wind.tolist(), "leaves less than half the airspeed")
    if flow is None:
        return _solve(u, kias, fc, ha, wind, n, hose, drogue, g, loads, aero_name, ea,
                      hose_full, struts, drogue_mass_at_u, v_air, None, isa_delta_K, l_first)
    # in a position-dependent flow: sample it where the previous equilibrium put the points
    st = _solve(u, kias, fc, ha, wind, n, hose, drogue, g, loads, aero_name, ea, hose_full,
                struts, drogue_mass_at_u, v_air, None, isa_delta_K, l_first)
    iters = st.iterations
    for _ in range(60):
        pts = _flow_points(st)
        air = v_air + np.asarray(flow(pts), dtype=float).reshape(-1, 3)
        new = _solve(u, kias, fc, ha, wind, n, hose, drogue, g, loads, aero_name, ea,
                     hose_full, struts, drogue_mass_at_u, air[0], air[1:].reshape(n, 2, 3),
                     isa_delta_K, l_first)
        iters += new.iterations
        moved = float(np.max(np.abs(new.node_ned_m - st.node_ned_m)))
        st = new
        if moved < 1e-10 * max(1.0, float(np.max(np.abs(st.node_ned_m)))):
            return replace(st, iterations=iters)
    raise StaticsError(f"the statics in the flow field did not converge (moved {moved:.3g} m)")


def _flow_points(st: StaticState) -> np.ndarray:
    """(1 + 2 N, 3): the ball joint, then each link's two Gauss points (upper, lower)."""
    n = st.n_links
    pts = [st.node_ned_m[-1]]
    for k, l in zip(range(n), st.link_lengths_m, strict=True):
        gp = 0.5 * l / math.sqrt(3.0)
        e = quat_to_dcm(st.link_quat[k])[:, 0]
        for xi in (0.5 * l - gp, 0.5 * l + gp):
            pts.append(st.node_ned_m[k] - xi * e)
    return np.array(pts)


def _solve(u, kias, fc, ha, wind, n, hose, drogue, g, loads, aero_name, ea, hose_full, struts,
           drogue_mass_at_u, v_air, link_air, isa_delta_K: float = 0.0,
           l_first: float | None = None) -> StaticState:
    """The equilibrium with the air ``v_air`` at the drogue and, if ``link_air`` (N, 2, 3) is
    given, that air at each link's Gauss points (else ``v_air`` everywhere); ``l_first`` a
    reel's first link length (the others share the rest)."""
    vmag = float(np.linalg.norm(v_air))
    qbar = 0.5 * fc.density_kgpm3 * vmag * vmag  # local dynamic pressure (= fc.qbar if calm)
    w_d = np.array([0.0, 0.0, drogue.mass_kg * g])

    # 1. drogue attitude: body y, z moments about the joint vanish (Eq. 11, M_F = 0 there)
    def drogue_moment(theta, psi):
        x, y, z = _body_axes(theta, psi)
        c = np.column_stack((x, y, z))  # body -> NED
        a, b = alpha_beta_from_air_velocity(c.T @ v_air)
        f_b, m_b = loads(qbar, u, a, b)
        m_tot = m_b + cross3(drogue.cg_body_m, c.T @ w_d)
        return m_tot, f_b, m_b, c, a, b

    mscale = qbar * paper.TABLE4_CALPHA[4] * COEFF_TO_SI[4] * RAD_DEG  # |dM/dalpha| per rad
    mscale = abs(mscale)
    psi_air = math.atan2(-v_air[1], -v_air[0])
    theta_air = math.atan2(v_air[2], math.hypot(v_air[0], v_air[1]))

    def r_drogue(x):
        m_tot = drogue_moment(x[0], x[1])[0]
        return m_tot[1:] / mscale

    try:
        x_d, it_d = _newton2(r_drogue, (theta_air + math.radians(3.0), psi_air), 1.0)
    except StaticsError:  # kinks of a table lookup: nested bracketing instead
        x_d, it_d = _nested_bracket(r_drogue, theta_air + math.radians(3.0), psi_air)
    m_tot, f_aero_b, m_aero_b, c_d, alpha, beta = drogue_moment(x_d[0], x_d[1])
    f_aero_ned = c_d @ f_aero_b
    drag = float(f_aero_ned @ (v_air / vmag))
    # joint on drogue: force balance (Eq. 10) and the roll moment along body x
    f_joint_drogue = -(f_aero_ned + w_d)
    roll_carried = -float(m_tot[0])
    m_joint_drogue = roll_carried * c_d[:, 0]

    # 2-3. march up the hose: link k has upper end node k, lower end node k+1
    l = hose.length_m / n
    lens = np.full(n, l)
    if l_first is not None:
        l = (hose.length_m - l_first) / (n - 1) if n > 1 else l_first
        lens[:] = l
        lens[0] = l_first
    diam, rho = hose.outer_diameter_m, fc.density_kgpm3
    f_below = -f_joint_drogue  # force on the link from the body below
    m_below = -m_joint_drogue
    link_angles = np.empty((n, 2))
    stretch = np.zeros(n)
    tension_ax = np.zeros(n)
    link_aero = np.empty((n, 3))
    joint_f = np.empty((n + 1, 3))
    joint_m = np.empty((n + 1, 3))
    joint_f[n], joint_m[n] = f_joint_drogue, m_joint_drogue
    a_buf = np.empty(3)
    iters = it_d

    gp_arm = (0.5 - 0.5 / math.sqrt(3.0), 0.5 + 0.5 / math.sqrt(3.0))  # Gauss points / l

    def link_aero_force(e, lk):
        segment_aero_force(e, v_air, lk, diam, rho, ha.cd_normal, ha.cf_tangent, a_buf)
        return a_buf.copy()

    def link_loads(e, k):
        """(force, its moment arm's share): each Gauss point's force on half the link, in
        its own air, and sum (xi_q / l) f_q, the force at the link's end with that moment."""
        if link_air is None:
            a = link_aero_force(e, lens[k])
            return a, 0.5 * a
        a, m = np.zeros(3), np.zeros(3)
        for q in range(2):
            segment_aero_force(e, link_air[k, q], 0.5 * lens[k], diam, rho, ha.cd_normal,
                               ha.cf_tangent, a_buf)
            a += a_buf
            m += gp_arm[q] * a_buf
        return a, m

    guess = None
    for k in range(n - 1, -1, -1):
        fb, mb = f_below, m_below
        lk = float(lens[k])
        w_l = np.array([0.0, 0.0, hose.mass_per_length_kg_m * lk * g])

        def r_link(x, fb=fb, mb=mb, k=k, lk=lk, w_l=w_l):
            e, y, z = _body_axes(x[0], x[1])
            if link_air is not None:
                arm = link_loads(e, k)[1]
                gvec = (fb if ea is None else fb * (1.0 - float(fb @ e) / ea)) \
                    + 0.5 * w_l + arm
            elif ea is None:
                gvec = fb + 0.5 * (w_l + link_aero_force(e, lk))
            else:  # the force from below at (l + s) e, s / l = T / EA, T = -fb . e
                gvec = fb * (1.0 - float(fb @ e) / ea) + 0.5 * (w_l + link_aero_force(e, lk))
            mom = -lk * cross3(e, gvec) + mb  # about the upper end, torsion part dropped
            s = lk * np.linalg.norm(gvec)
            return np.array([mom @ y, mom @ z]) / s

        if guess is None:
            g0 = fb + 0.5 * w_l
            guess = (math.atan2(g0[2], math.hypot(g0[0], g0[1])),
                     math.atan2(-g0[1], -g0[0]))
        x_k, it_k = _newton2(r_link, guess, 1.0)
        if float(fb @ _body_axes(x_k[0], x_k[1])[0]) > 0.0:
            # the inverted root (the link pushed, not pulled: its moment vanishes there too),
            # met when the hose's weight dwarfs a light drogue's drag: the pulled root instead
            x_k, it_k = _pulled_root(r_link, fb, guess)
        iters += it_k
        guess = x_k
        e = _body_axes(x_k[0], x_k[1])[0]
        a_k = link_loads(e, k)[0]
        link_angles[k], link_aero[k] = x_k, a_k
        tension_ax[k] = -float(fb @ e)
        if ea is not None:
            stretch[k] = tension_ax[k] * lk / ea
        joint_f[k] = -(fb + w_l + a_k)
        joint_m[k] = -float(mb @ e) * e  # torsion the joint above applies: cancels mb . e
        f_below, m_below = -joint_f[k], -joint_m[k]

    link_q = np.array([quat_from_euler(0.0, th, ps) for th, ps in link_angles])
    nodes = np.zeros((n + 1, 3))
    for k in range(n):
        nodes[k + 1] = nodes[k] - (lens[k] + stretch[k]) * _body_axes(*link_angles[k])[0]
    joint = nodes[-1]
    chord = math.degrees(math.atan2(joint[2], math.hypot(joint[0], joint[1])))
    return StaticState(
        u_deg=u, airspeed_kias=kias, altitude_m=fc.altitude_m,
        true_airspeed_mps=fc.true_airspeed_mps, density_kgpm3=fc.density_kgpm3, qbar_Pa=qbar,
        wind_ned_mps=wind, n_links=n, link_length_m=l, aero_name=aero_name,
        link_quat=link_q, drogue_quat=quat_from_euler(0.0, float(x_d[0]), float(x_d[1])),
        node_ned_m=nodes, drogue_cg_ned_m=joint + c_d @ drogue.cg_body_m,
        link_angle_below_horizontal_deg=np.degrees(link_angles[:, 0]),
        hose_angle_chord_deg=chord, hose_angle_first_link_deg=math.degrees(link_angles[0, 0]),
        alpha_deg=math.degrees(alpha), beta_deg=math.degrees(beta),
        drogue_aero_force_body_N=f_aero_b, drogue_aero_moment_body_Nm=m_aero_b, drag_N=drag,
        link_aero_force_ned_N=link_aero, joint_force_ned_N=joint_f, joint_moment_ned_Nm=joint_m,
        roll_moment_carried_Nm=roll_carried, iterations=iters,
        extras={"struts": struts, "hose_full": bool(hose_full), "hose_cd_normal": ha.cd_normal,
                "hose_cf_tangent": ha.cf_tangent, "drogue_mass_kg": drogue.mass_kg,
                "hose_mass_kg": hose.mass_kg, "drogue_mass_at_u": bool(drogue_mass_at_u),
                "hose_axial_stiffness_N": ea, "isa_delta_K": isa_delta_K,
                "hose_length_m": hose.length_m,
                "hose_mass_per_length_kg_m": hose.mass_per_length_kg_m,
                "hose_outer_diameter_m": hose.outer_diameter_m,
                **({} if l_first is None else {"first_link_length_m": l_first})},
        link_stretch_m=stretch, link_axial_tension_N=tension_ax,
    )


def natural_catenary(**kwargs: Any) -> StaticState:
    """The natural catenary: :func:`static_equilibrium` with all four actuators at hole 9
    (u0 = 30.24 deg, Table 1). Keyword arguments as for :func:`static_equilibrium`."""
    return static_equilibrium(np.full(4, paper.U0_DEG), **kwargs)


def natural_joint_position_ned_m(airspeed_kias: float = 125.0, altitude_m: float = 0.0
                                 ) -> np.ndarray:
    """The ball joint's (coupling's) natural-catenary position [m] in tanker NED (all struts
    at hole 9, N = 1): where the receiver aims (disturbances.forebody)."""
    res = natural_catenary(airspeed_kias=airspeed_kias, altitude_m=altitude_m)
    return np.asarray(res.node_ned_m, dtype=float)[-1].reshape(3).copy()


def trim_for_offset(static: Callable[[np.ndarray], StaticState], offset_east_m: float,
                    offset_down_m: float, tol_m: float = 1e-4,
                    field: str = "reference_offset_m") -> tuple[np.ndarray, StaticState]:
    """Actuator setting u_trim [deg] whose static equilibrium puts the ball joint at the
    natural catenary plus (east, down) offset: the smallest deviation from hole 9 (2-norm)
    within the travel, found by Newton steps on the statics with a minimum-norm, bounded
    linear step (SLSQP). ``static(u_deg)`` is the static equilibrium at a setting (e.g.
    :func:`static_equilibrium` with the flight condition bound). Raises InputError naming
    ``field`` if the offset is outside the reachable envelope."""
    from scipy.optimize import minimize

    from ..aero.struts import U_MAX_DEG, U_MIN_DEG
    from ..paper import U0_DEG

    u0 = np.full(4, U0_DEG)
    st0 = static(u0)
    target = st0.joint_ned_m[1:] + np.array([offset_east_m, offset_down_m])
    if offset_east_m == 0.0 and offset_down_m == 0.0:
        return u0, st0
    u = u0.copy()
    st = st0
    for _ in range(8):
        r = target - st.joint_ned_m[1:]
        if np.linalg.norm(r) < tol_m:
            return u, st
        J = np.zeros((2, 4))
        h = 0.05
        for k in range(4):
            du = np.zeros(4)
            du[k] = h if u[k] + h <= U_MAX_DEG else -h
            J[:, k] = (static(u + du).joint_ned_m[1:] - st.joint_ned_m[1:]) / du[k]
        lo, hi = U_MIN_DEG - u, U_MAX_DEG - u
        base = u - u0  # minimise |u + d - u0|^2 subject to J d = r and the travel

        res = minimize(lambda d, b=base: float(np.sum((b + d) ** 2)), np.zeros(4),
                       jac=lambda d, b=base: 2.0 * (b + d), method="SLSQP",
                       bounds=list(zip(lo, hi, strict=True)),
                       constraints=[{"type": "eq", "fun": lambda d, J=J, r=r: J @ d - r,
                                     "jac": lambda d, J=J: J}])
        d = res.x
        if not res.success or np.linalg.norm(J @ d - r) > 1e-3 * max(1.0, np.linalg.norm(r)):
            raise InputError(field, (offset_east_m, offset_down_m),
                             "outside the envelope reachable within the actuator travel "
                             "(docs/envelope.md)")
        u = np.clip(u + d, U_MIN_DEG, U_MAX_DEG)
        st = static(u)
    if np.linalg.norm(target - st.joint_ned_m[1:]) > 10 * tol_m:
        raise InputError(field, (offset_east_m, offset_down_m),
                         "the statics did not converge to this offset within the travel")
    return u, st


__all__ = ["StaticState", "StaticsError", "static_equilibrium", "natural_catenary",
           "make_aero", "check_airspeed_kias", "natural_joint_position_ned_m",
           "trim_for_offset"]
