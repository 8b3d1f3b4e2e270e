"""Beyond the paper: a hose-aware station-keeping design (``design = "lqr-hose"``).

The paper's regulator (Eqs. 25-33) is designed on a free drogue pivoting about its joint.
In the plant the ball joint stays stuck by friction (``joint_slip_fraction`` 0 in the worst
case), so hose and drogue swing as one pendulum about the refueling point: the design model
and the plant differ in their dominant dynamics. This module designs on the plant itself.

Design model: the project's own N = 1 hose-drogue (``dynamics.integrate.state_derivative``,
``joint = "stick"``), linearised about the natural catenary (all struts at hole 9) in
minimal coordinates

    x_h = [phi_y rad, phi_z rad, w_y rad/s, w_z rad/s]

with the link attitude ``q = q_cat (x) exp([0, phi_y, phi_z] / 2)`` (small rotation about the
link's body y and z axes; the spin about the link axis is fixed by the no-spin constraint and
is left out), the link rates ``w = (w_y, w_z)`` (link body axes), the drogue locked to the link
(``q_d = q_link (x) q_rel``, rate slaved). phi_dot = w exactly at the equilibrium (zero rate), and
the rows of w_dot and the outputs are central finite differences of the compiled right-hand
side. The input is u - u_trim [deg] of the four struts (their actual angles).

Feedback: only the ball joint's position and velocity (z[0:4], the measurement of
docs/interfaces.md), which map one-to-one to x_h (``C_pv``, 4 x 4, invertible): the gains on
alpha, beta, q, r are zero (alpha and beta measured in turbulence carry the gust itself, and
the stuck pendulum has no other states). Optionally the integrals of e_E, e_D (z extended,
K (4, 10) / (4, 14)) against the slow drift of the Dryden gusts (L ~ 533 m), with conditional
integration (anti-windup) in the loop, and the actuator lag (lag-aware variant, as the paper
does for its own design).

Weights by Bryson's rule (stated, not fitted): 1 / (allowed excursion)^2 per output,

- joint position e_E, e_D: 5 cm (the paper's tolerance) -> 400 m^-2;
- joint velocity v_E, v_D: 5 cm over the pendulum's time scale, ``velocity_scale_mps``
  (default 0.25 m/s) -> 16 (m/s)^-2;
- integrals: 5 cm held for ``integral_time_s`` (default 2 s) -> 0.1 m s -> 100 (m s)^-2;
- inputs: the smaller travel from hole 9 (7.24 deg below, to hole 12 at 23.00 deg)
  -> 1 / 7.24^2 deg^-2 on u - u_trim (ideal actuators);
- lag-aware variant (``-lag``), the actuator rate in mind: the design input is the command's
  lead over the actuator, v = u_cmd - u_act, which the lag turns into the rate v / tau; its
  weight is 1 / (tau rate_max)^2 (the lead that drives the rate limit), and the actuator
  deviation u_act - u_trim takes the travel's 1 / 7.24^2 (+ ``q_actuator``). The loop's
  command is then u_cmd = u_act + v, i.e. K's lag columns are K_v's minus the identity.

The design is the discrete LQR (ZOH at the 0.1 s control period, ``lqr.design_lqr``); the
lag-aware variant is designed on the exact sampled loop (u_cmd held over the period, the lag
acting inside it), with v_k = u_cmd_k - u_act_k the decision variable at each sample.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from ..aero.struts import U_MAX_DEG, U_MIN_DEG
from ..dynamics.integrate import state_derivative
from ..dynamics.plant import PackedPlant
from ..dynamics.records import DiagView
from ..errors import InputError, check_positive
from ..frames import quat_conjugate, quat_exp, quat_multiply, quat_to_dcm
from ..paper import U0_DEG
from .actuators import ActuatorModel
from .lqr import LqrDesign, augment_with_lag, design_lqr, dlqr, zoh

HOSE_STATE_NAMES = ("phi_y", "phi_z", "w_y", "w_z")
HOSE_STATE_UNITS = ("rad", "rad", "rad/s", "rad/s")
Z_NAMES = ("e_E", "e_D", "v_E", "v_D", "dalpha", "beta", "q", "r")
Z_UNITS = ("m", "m", "m/s", "m/s", "rad", "rad", "rad/s", "rad/s")
INTEGRAL_NAMES = ("int_e_E", "int_e_D")
POSITION_TOLERANCE_M = 0.05  # the paper's +/- 5 cm
TRAVEL_BELOW_HOLE9_DEG = U0_DEG - U_MIN_DEG  # 7.24 deg, the smaller side of the travel




@dataclass(frozen=True)
class HoseLinearModel:
    """x_h_dot = A x_h + B (u - u_trim), z = C x_h (+ D (u - u_trim)) at the catenary."""

    A: np.ndarray  # (4, 4)
    B: np.ndarray  # (4, 4) per deg
    C: np.ndarray  # (8, 4): z rows per x_h
    D: np.ndarray  # (8, 4): z rows per deg
    x_eq: np.ndarray  # the full plant state at the equilibrium
    u_trim_deg: np.ndarray
    joint_eq_ned_m: np.ndarray  # ball joint at the equilibrium
    alpha_eq_rad: float
    plant: PackedPlant
    state_names: tuple[str, ...] = HOSE_STATE_NAMES
    state_units: tuple[str, ...] = HOSE_STATE_UNITS

    @property
    def C_pv(self) -> np.ndarray:
        """Rows e_E, e_D, v_E, v_D of C (4, 4)."""
        return self.C[:4]

    def full_state(self, xh, u_deg=None) -> np.ndarray:
        """The plant state (stuck joint) at minimal coordinates ``xh`` and struts ``u_deg``."""
        return full_state(self.plant, self.x_eq, xh, self.u_trim_deg if u_deg is None
                          else u_deg)


def stuck_state(plant: PackedPlant, x_eq: np.ndarray, phi, w, u_deg=None) -> np.ndarray:
    """Plant state from the minimal coordinates of the stuck-joint hose-drogue about the
    equilibrium ``x_eq``, for N links: ``phi`` (N, 2) small rotations [rad] of each link about
    its body y and z axes (``q_i = q_i,eq (x) exp([0, phi_y, phi_z] / 2)``, the exact
    exponential map; the spin about the link axis is held by the no-spin constraint), ``w``
    (N, 2) the link rates [rad/s] (link body y, z), the drogue locked to the last link
    (``q_d = q_N (x) q_rel``, its rate slaved). The one coordinate map of every stuck-hose
    linearisation (``linearise_hose``, ``linearise_stuck``, the finer-hose study)."""
    lay = plant.layout
    n = plant.n_links
    phi = np.asarray(phi, float).reshape(n, 2)
    w = np.asarray(w, float).reshape(n, 2)
    ql0 = np.asarray(x_eq[lay.q_link], float).reshape(n, 4)
    qd0 = x_eq[lay.q_drogue]
    q_rel = quat_multiply(quat_conjugate(ql0[-1]), qd0)
    ql = np.empty_like(ql0)
    for i in range(n):
        ql[i] = quat_multiply(ql0[i], quat_exp(np.array([0.0, phi[i, 0], phi[i, 1]])))
    qd = quat_multiply(ql[-1], q_rel)
    om_ned = quat_to_dcm(ql[-1]) @ np.array([0.0, w[-1, 0], w[-1, 1]])
    om_d = quat_to_dcm(qd).T @ om_ned
    u = x_eq[lay.u_act] if u_deg is None else np.asarray(u_deg, float)
    return plant.pack_state(ql, qd, w, om_d, u)


def full_state(plant: PackedPlant, x_eq: np.ndarray, xh, u_deg) -> np.ndarray:
    """Plant state from minimal coordinates (module doc), N = 1, drogue locked to the link."""
    xh = np.asarray(xh, float).reshape(4)
    return stuck_state(plant, x_eq, xh[0:2].reshape(1, 2), xh[2:4].reshape(1, 2), u_deg)


def linearise_stuck(plant: PackedPlant, x_eq: np.ndarray, h: float = 1e-6) -> np.ndarray:
    """The (4N, 4N) state matrix of the stuck-joint hose-drogue with N links about the
    equilibrium ``x_eq`` in the coordinates of :func:`stuck_state`,
    ``[phi (N x (y, z)) | w (N x (y, z))]``: phi_dot = w at zero rate, the w_dot rows by
    central differences of the compiled right-hand side (``joint = "stick"``)."""
    n = plant.n_links
    lay = plant.layout
    u = np.asarray(x_eq[lay.u_act], float)
    m = 2 * n
    a = np.zeros((2 * m, 2 * m))
    a[:m, m:] = np.eye(m)
    for j in range(2 * m):
        cols = []
        for sgn in (1.0, -1.0):
            v = np.zeros(2 * m)
            v[j] = sgn * h
            x = stuck_state(plant, x_eq, v[:m].reshape(n, 2), v[m:].reshape(n, 2), u)
            cols.append(state_derivative(plant, 0.0, x, u, "stick")[0][lay.w_link])
        a[m:, j] = (cols[0] - cols[1]) / (2.0 * h)
    return a


def _outputs(plant: PackedPlant, x: np.ndarray, u_deg, joint_eq: np.ndarray,
             alpha_eq: float) -> tuple[np.ndarray, np.ndarray]:
    """(w_dot (2,), z (8,)) at a full state."""
    lay = plant.layout
    xd, dg = state_derivative(plant, 0.0, x, u_deg, "stick")
    om = x[lay.omega_drogue]
    dv = DiagView(dg)
    z = np.array([dv.joint_ned_m[1] - joint_eq[1], dv.joint_ned_m[2] - joint_eq[2],
                  dv.joint_velocity_ned_mps[1], dv.joint_velocity_ned_mps[2],
                  dv.alpha_rad - alpha_eq, dv.beta_rad, om[1], om[2]])
    return xd[lay.w_link], z


def linearise_hose(plant: PackedPlant, x_eq: np.ndarray, u_trim_deg=None,
                   step_rad: float = 1e-6, step_deg: float = 1e-4) -> HoseLinearModel:
    """Central finite differences of the stuck-joint hose-drogue at the equilibrium
    ``x_eq`` (N = 1; a natural catenary from ``trim.static_equilibrium``)."""
    if plant.n_links != 1:
        raise InputError("hose.links", plant.n_links, "the hose-aware design linearises the "
                         "N = 1 hose-drogue (one rigid link with the stuck drogue)")
    x_eq = np.asarray(x_eq, float).reshape(-1)
    u0 = np.full(4, U0_DEG) if u_trim_deg is None else np.asarray(u_trim_deg, float)
    xd, dg = state_derivative(plant, 0.0, x_eq, u0, "stick")
    joint_eq = DiagView(dg).joint_ned_m.copy()
    alpha_eq = float(DiagView(dg).alpha_rad)
    w_dot_eq = np.abs(xd[plant.layout.w_link]).max()
    if w_dot_eq > 1e-6:
        raise InputError("x_eq", f"|w_dot| = {w_dot_eq:.3g} rad/s^2",
                         "not an equilibrium of the stuck-joint plant at u_trim")
    A = np.zeros((4, 4))
    A[0:2, 2:4] = np.eye(2)  # phi_dot = w at zero rate
    C = np.zeros((8, 4))
    for j in range(4):
        h = step_rad
        d = np.zeros(4)
        d[j] = h
        wp, zp = _outputs(plant, full_state(plant, x_eq, d, u0), u0, joint_eq, alpha_eq)
        wm, zm = _outputs(plant, full_state(plant, x_eq, -d, u0), u0, joint_eq, alpha_eq)
        A[2:4, j] = (wp - wm) / (2 * h)
        C[:, j] = (zp - zm) / (2 * h)
    B = np.zeros((4, 4))
    D = np.zeros((8, 4))
    for j in range(4):
        du = np.zeros(4)
        du[j] = step_deg
        wp, zp = _outputs(plant, full_state(plant, x_eq, np.zeros(4), u0 + du), u0 + du,
                          joint_eq, alpha_eq)
        wm, zm = _outputs(plant, full_state(plant, x_eq, np.zeros(4), u0 - du), u0 - du,
                          joint_eq, alpha_eq)
        B[2:4, j] = (wp - wm) / (2 * step_deg)
        D[:, j] = (zp - zm) / (2 * step_deg)
    return HoseLinearModel(A, B, C, D, full_state(plant, x_eq, np.zeros(4), u0), u0.copy(),
                           joint_eq, alpha_eq, plant)


@dataclass(frozen=True)
class HoseWeights:
    """Bryson's-rule scales (module doc): allowed excursions of each quantity."""

    position_m: float = POSITION_TOLERANCE_M
    velocity_scale_mps: float = 0.25
    integral_time_s: float = 2.0
    input_deg: float = TRAVEL_BELOW_HOLE9_DEG
    q_actuator: float = 0.0

    def __post_init__(self) -> None:
        for name in ("position_m", "velocity_scale_mps", "integral_time_s", "input_deg"):
            check_positive(f"HoseWeights.{name}", getattr(self, name))
        if not (math.isfinite(self.q_actuator) and self.q_actuator >= 0.0):
            raise InputError("HoseWeights.q_actuator", self.q_actuator, "must be >= 0")


@dataclass(frozen=True)
class HoseRegulator:
    """The hose-aware LQR in the controller-in-the-loop contract (docs/interfaces.md):
    K over z = [8 measurements (| 4 actuator states) (| int e_E, int e_D)]."""

    model: HoseLinearModel
    lqr: LqrDesign  # on [x_h (| int e) (| u_act - u_trim)]
    K: np.ndarray  # (4, 8 / 10 / 12 / 14) in z order
    integral: bool
    actuator: ActuatorModel | None
    weights: HoseWeights
    K_ff: np.ndarray | None = None  # (4, 8) gust feed-forward part of K (lqr-ff), or None

    @property
    def state_names(self) -> tuple[str, ...]:
        lag = ("du1_act", "du2_act", "du3_act", "du4_act") if self.actuator else ()
        return Z_NAMES + lag + (INTEGRAL_NAMES if self.integral else ())

    def closed_loop_eigenvalues_s(self) -> np.ndarray:
        return self.lqr.closed_loop_eigenvalues_s

    def position_gain_deg_per_m(self) -> float:
        """Largest |K| entry on e_E, e_D [deg/m] (the paper's design: about 35 deg/m)."""
        return float(np.abs(self.K[:, 0:2]).max())


def design_hose_regulator(model: HoseLinearModel, integral: bool = True,
                          actuator: ActuatorModel | None = None,
                          weights: HoseWeights | None = None,
                          control_period_s: float = 0.1) -> HoseRegulator:
    """Discrete LQR (ZOH at ``control_period_s``) on the hose linearisation, Bryson weights,
    optional integral action and actuator lag (module doc)."""
    w = HoseWeights() if weights is None else weights
    Cpv = model.C_pv
    if abs(np.linalg.det(Cpv)) < 1e-12 * max(np.abs(Cpv).max(), 1e-300) ** 4:
        raise InputError("hose linearisation", "C_pv singular",
                         "the joint position and velocity do not determine the link state")
    Ce = Cpv[0:2]
    Cv = Cpv[2:4]
    n = 4 + (2 if integral else 0)
    A = np.zeros((n, n))
    A[:4, :4] = model.A
    B = np.zeros((n, 4))
    B[:4] = model.B
    Q = np.zeros((n, n))
    Q[:4, :4] = Ce.T @ Ce / w.position_m**2 + Cv.T @ Cv / w.velocity_scale_mps**2
    if integral:
        A[4:6, :4] = Ce  # d/dt int e = e
        Q[4:6, 4:6] = np.eye(2) / (w.position_m * w.integral_time_s) ** 2
    lagged = actuator is not None and not actuator.is_ideal
    if not lagged:
        R = np.eye(4) / w.input_deg**2
        d = design_lqr(A, B, Q, R, method="discrete-zoh", control_period_s=control_period_s)
    else:
        # lag-aware, rate in mind: design input v = u_cmd - u_act, so that the lag's rate
        # (u_cmd - u_act) / tau is v / tau; R = 1 / (tau rate_max)^2 (Bryson on the rate),
        # the actuator deviation u_act - u_trim weighted by 1 / travel^2 (+ q_actuator)
        tau = actuator.tau_s
        rate = actuator.rate_max_deg_s if math.isfinite(actuator.rate_max_deg_s) else 1e4
        Aa = np.zeros((n + 4, n + 4))
        Aa[:n, :n] = A
        Aa[:n, n:] = B
        Ba = np.zeros((n + 4, 4))
        Ba[n:] = np.eye(4) / tau
        Qa = np.zeros((n + 4, n + 4))
        Qa[:n, :n] = Q
        Qa[n:, n:] = np.eye(4) * (1.0 / w.input_deg**2 + w.q_actuator)
        R = np.eye(4) / (tau * rate) ** 2
        # the loop holds u_cmd (not v) over the period and the lag acts inside it: design on
        # the exact sampled loop x_{k+1} = (Phi + Gam E) x_k + Gam v_k, (Phi, Gam) the ZOH of
        # the lag-augmented plant driven by u_cmd, E selecting u_act - u_trim
        phi, gam = zoh(*augment_with_lag(A, B, tau), control_period_s)
        phi[:, n:] += gam
        kd, s_, e_ = dlqr(phi, gam, Qa, R)
        d = LqrDesign(Aa, Ba, Qa, R, kd, s_, e_, "discrete-zoh", float(control_period_s), None)
    Kd = d.K
    Cinv = np.linalg.inv(Cpv)
    n_lag = 4 if lagged else 0
    K = np.zeros((4, 8 + n_lag + (2 if integral else 0)))
    K[:, 0:4] = Kd[:, 0:4] @ Cinv
    if lagged:  # u_cmd = u_act + v = u_trim + (u_act - u_trim) - K_v x
        K[:, 8:12] = Kd[:, n:n + 4] - np.eye(4)
    if integral:
        K[:, 8 + n_lag:10 + n_lag] = Kd[:, 4:6]
    return HoseRegulator(model, d, K, bool(integral), actuator if lagged else None, w)


def catenary_state(plant: PackedPlant, link_quat, drogue_quat, u_deg=None) -> np.ndarray:
    """The plant state at rest on the catenary attitudes (``trim.static_equilibrium``)."""
    u = np.full(4, U0_DEG) if u_deg is None else np.asarray(u_deg, float)
    return plant.pack_state(np.asarray(link_quat, float).reshape(plant.n_links, 4),
                            np.asarray(drogue_quat, float), u_act_deg=u)


__all__ = ["HoseLinearModel", "HoseWeights", "HoseRegulator", "linearise_hose",
           "design_hose_regulator", "full_state", "catenary_state", "HOSE_STATE_NAMES",
           "HOSE_STATE_UNITS", "POSITION_TOLERANCE_M", "TRAVEL_BELOW_HOLE9_DEG", "U_MAX_DEG",
           "HoseGustModel", "linearise_gust", "gust_feedforward_gain", "gust_estimate_gain",
           "design_hose_ff"]


# ---------------------------------------------------------------- gust feed-forward (lqr-ff)
@dataclass(frozen=True)
class HoseGustModel:
    """The gust's entry into the hose linearisation: a constant air-mass velocity
    ``g`` [m/s] (tanker NED; columns N, E, D) at the drogue (and, ``on_hose``, the hose),

        x_h_dot = A x_h + B (u - u_trim) + Bg g,     z = C x_h + D (u - u_trim) + G g.

    ``Bg`` (4, 3) rows 2:4 the w_dot rows, ``G`` (8, 3) the measurement rows (alpha, beta
    carry the gust; the joint position and velocity do not)."""

    Bg: np.ndarray  # (4, 3) per m/s
    G: np.ndarray  # (8, 3) per m/s
    on_hose: bool

    @property
    def G_ab(self) -> np.ndarray:
        """alpha, beta per east, down gust (2, 2): the estimator inverts it."""
        return self.G[4:6, 1:3]


def _with_constant_gust(plant: PackedPlant, g_ned_mps, on_hose: bool) -> PackedPlant:
    """``plant`` with a constant uniform gust ``g_ned_mps`` (kernel gust path, mode 1)."""
    from dataclasses import replace

    from ..dynamics.wind import pack_wind

    class _Const:  # a two-sample constant series (GustSeries interface: t_s, gust_ned_mps)
        t_s = np.array([-1.0e3, 1.0e3])
        gust_ned_mps = np.tile(np.asarray(g_ned_mps, float).reshape(1, 3), (2, 1))

    wp, gust = pack_wind(plant.param("true_airspeed_mps"), plant.param("steady_wind_ned_mps"),
                         _Const, 1, on_hose)
    return replace(plant, wp=wp, gust=gust)


def linearise_gust(model: HoseLinearModel, on_hose: bool = False,
                   step_mps: float = 1e-3) -> HoseGustModel:
    """Central differences of w_dot and z w.r.t. a uniform gust at the equilibrium of
    ``model`` (the plant's own gust path, ``dynamics.wind``), at the drogue only (the
    builtin scenarios' ``apply_to = "drogue"``, the paper's Sec. IV) or, ``on_hose``, on the
    hose too. The state and the struts stay at the equilibrium."""
    h = check_positive("linearise_gust.step_mps", step_mps, "m/s")
    x = model.x_eq
    u0 = model.u_trim_deg
    Bg = np.zeros((4, 3))
    G = np.zeros((8, 3))
    for j in range(3):
        g = np.zeros(3)
        g[j] = h
        wp, zp = _outputs(_with_constant_gust(model.plant, g, on_hose), x, u0,
                          model.joint_eq_ned_m, model.alpha_eq_rad)
        wm, zm = _outputs(_with_constant_gust(model.plant, -g, on_hose), x, u0,
                          model.joint_eq_ned_m, model.alpha_eq_rad)
        Bg[2:4, j] = (wp - wm) / (2 * h)
        G[:, j] = (zp - zm) / (2 * h)
    return HoseGustModel(Bg, G, bool(on_hose))


def gust_estimate_gain(model: HoseLinearModel, gust: HoseGustModel) -> np.ndarray:
    """E (2, 8): the east, down gust estimate ``g_est = E z[0:8]`` [m/s].

    The measured alpha, beta minus their kinematic part (the linear model's alpha, beta at
    the link state x_h = C_pv^-1 z[0:4]; D's alpha, beta rows are zero for the stuck drogue:
    the struts do not enter alpha, beta at a given state), mapped through G_ab^-1. The
    longitudinal gust barely moves alpha, beta and is not estimated."""
    S = np.zeros((2, 8))
    S[:, 4:6] = np.eye(2)
    S[:, 0:4] = -model.C[4:6] @ np.linalg.inv(model.C_pv)
    return np.linalg.solve(gust.G_ab, S)


def gust_feedforward_gain(model: HoseLinearModel, gust: HoseGustModel) -> np.ndarray:
    """K_ff (4, 8) with ``u_ff = -K_ff z[0:8]``: the estimated gust's generalised force
    cancelled through the pseudo-inverse of the control matrix,
    u_ff = -pinv(B_w) Bg_w g_est (B_w, Bg_w the w_dot rows of B and Bg; B_w has rank 2, so
    B_w u_ff = -Bg_w g_est exactly in the linear model, with the minimum-norm u_ff)."""
    Bw = model.B[2:4]
    return np.linalg.pinv(Bw) @ gust.Bg[2:4, 1:3] @ gust_estimate_gain(model, gust)


def design_hose_ff(model: HoseLinearModel, integral: bool = True,
                   actuator: ActuatorModel | None = None, weights: HoseWeights | None = None,
                   control_period_s: float = 0.1, gust_on_hose: bool = False) -> HoseRegulator:
    """The lqr-ff law: the hose regulator (:func:`design_hose_regulator`) plus the gust
    feed-forward on z[0:8], K = K_fb + [K_ff, 0] (``HoseRegulator.K_ff``), so that the loop
    is the existing u_cmd = u_trim - K z."""
    from dataclasses import replace

    reg = design_hose_regulator(model, integral, actuator, weights, control_period_s)
    kff = gust_feedforward_gain(model, linearise_gust(model, gust_on_hose))
    K = reg.K.copy()
    K[:, 0:8] += kff
    return replace(reg, K=K, K_ff=kff)


# ---------------------------------------------------------------- position weight rule (lqr-ff)
FF_POSITION_FLOOR_M = 0.005  # the heaviest position weight the rule considers (1/10 of 5 cm)
FF_LEAD_SIGMAS = 2.0  # the predicted lead's 2-sigma must stay within tau rate_max


def _sampled_closed_loop(reg: HoseRegulator, gust: HoseGustModel, control_period_s: float
                         ) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """(Phi_cl, Gam_g, L_x, L_g) of the linear sampled loop with the gust held over a period:
    X_{k+1} = Phi_cl X_k + Gam_g g_k, lead v_k = u_cmd - u_act = L_x X_k + L_g g_k, with
    X = [x_h, (int e), (u_act - u_trim)] and the law u_cmd = u_trim - K z of the kernel."""
    m = reg.model
    n_i = 2 if reg.integral else 0
    lagged = reg.actuator is not None
    n_a = 4 if lagged else 0
    n = 4 + n_i + n_a
    A = np.zeros((n, n))
    A[:4, :4] = m.A
    Bu = np.zeros((n, 4))
    Bgc = np.zeros((n, 3))
    Bgc[:4] = gust.Bg
    if n_i:
        A[4:6, :4] = m.C_pv[0:2]
    if lagged:  # u_act - u_trim drives the plant; the lag u_act_dot = (u_cmd - u_act) / tau
        A[:4, 4 + n_i:] = m.B
        A[4 + n_i:, 4 + n_i:] = -np.eye(4) / reg.actuator.tau_s
        Bu[4 + n_i:] = np.eye(4) / reg.actuator.tau_s
    else:
        Bu[:4] = m.B
    M = np.zeros((n + 7, n + 7))
    M[:n, :n] = A
    M[:n, n:n + 4] = Bu
    M[:n, n + 4:] = Bgc
    E = _expm(M * control_period_s)
    phi, gam, gam_g = E[:n, :n], E[:n, n:n + 4], E[:n, n + 4:]
    nz = reg.K.shape[1]
    Cz = np.zeros((nz, n))  # z = Cz X + Gz g (kernel order: z8, u_act - u_trim, integrals)
    Gz = np.zeros((nz, 3))
    Cz[:8, :4] = m.C
    Gz[:8] = gust.G
    if lagged:
        Cz[8:12, 4 + n_i:] = np.eye(4)
    if n_i:
        Cz[nz - 2:, 4:6] = np.eye(2)
    Kx, Kg = reg.K @ Cz, reg.K @ Gz  # u_cmd - u_trim = -Kx X - Kg g
    Lx, Lg = -Kx, -Kg
    if lagged:
        Lx = Lx.copy()
        Lx[:, 4 + n_i:] -= np.eye(4)
    return phi - gam @ Kx, gam_g - gam @ Kg, Lx, Lg


def _expm(M: np.ndarray) -> np.ndarray:
    import scipy.linalg as sla

    return sla.expm(M)


def predicted_lead_rms_deg(reg: HoseRegulator, gust: HoseGustModel, sigma_mps, time_s,
                           control_period_s: float = 0.1) -> np.ndarray:
    """RMS lead u_cmd - u_act [deg] per actuator (4,) of the linear sampled loop driven by a
    first-order Gauss-Markov gust (per NED axis: ``sigma_mps``, correlation time ``time_s``,
    e.g. the Dryden L / V_tas); ``inf`` if the linear loop is unstable."""
    import scipy.linalg as sla

    phi, gam_g, lx, lg = _sampled_closed_loop(reg, gust, control_period_s)
    if np.abs(np.linalg.eigvals(phi)).max() >= 1.0:
        return np.full(4, np.inf)
    n = phi.shape[0]
    a = np.exp(-control_period_s / np.asarray(time_s, float).reshape(3))
    s2 = np.asarray(sigma_mps, float).reshape(3) ** 2
    F = np.zeros((n + 3, n + 3))
    F[:n, :n] = phi
    F[:n, n:] = gam_g
    F[n:, n:] = np.diag(a)
    W = np.zeros((n + 3, n + 3))
    W[n:, n:] = np.diag(s2 * (1.0 - a**2))
    P = sla.solve_discrete_lyapunov(F, W)
    L = np.hstack([lx, lg])
    return np.sqrt(np.clip(np.diag(L @ P @ L.T), 0.0, None))


def ff_position_tolerance_m(model: HoseLinearModel, integral: bool,
                            actuator: ActuatorModel | None, gust_sigma_mps, gust_time_s,
                            control_period_s: float = 0.1, gust_on_hose: bool = False,
                            floor_m: float = FF_POSITION_FLOOR_M) -> float:
    """The lqr-ff position weight rule: the smallest Bryson position tolerance p in
    [``floor_m``, 5 cm] (the heaviest weight 1 / p^2) for which

    (a) every closed-loop pole is within half the Nyquist frequency, |s| <= pi / (2 T);
    (b) lagged actuators: the predicted lead's 2-sigma under the scenario's gusts
        (:func:`predicted_lead_rms_deg`) stays within tau rate_max, the lag's linear range
        (the rate limit binds rarely, so the design model holds);
    (c) lagged actuators: at the design's joint velocity scale (``velocity_scale_mps``,
        0.25 m/s) the position feedback alone asks for at most the rate limit,
        max |K_pos| v_s <= rate_max (a faster position loop cycles on the rate limit).

    Bisection on log p (both margins shrink monotonically as the weight grows); 5 cm (the
    hose design's tolerance) if even that violates them."""
    gust = linearise_gust(model, gust_on_hose)
    lagged = actuator is not None and not actuator.is_ideal
    w_nyq = math.pi / (2.0 * control_period_s)

    def ok(p: float) -> bool:
        reg = design_hose_ff(model, integral, actuator, HoseWeights(position_m=p),
                             control_period_s, gust_on_hose)
        if np.abs(reg.closed_loop_eigenvalues_s()).max() > w_nyq:
            return False
        if not lagged:
            return True
        if reg.position_gain_deg_per_m() * reg.weights.velocity_scale_mps > \
                actuator.rate_max_deg_s:
            return False
        lim = actuator.tau_s * actuator.rate_max_deg_s
        rms = predicted_lead_rms_deg(reg, gust, gust_sigma_mps, gust_time_s, control_period_s)
        return bool(FF_LEAD_SIGMAS * rms.max() <= lim)

    hi = POSITION_TOLERANCE_M
    lo = float(floor_m)
    if ok(lo):
        return lo
    if not ok(hi):
        return hi
    for _ in range(12):  # |log(hi / lo)| / 2^12: 0.06 % of p
        mid = math.sqrt(lo * hi)
        if ok(mid):
            hi = mid
        else:
            lo = mid
    return hi
