"""Beyond the paper: a constraint-aware linear MPC for station keeping (``design = "mpc"``).

Prediction model (docs/closed_loop.md, "Constraint-aware MPC"): the stuck-joint N = 1
hose-drogue of :mod:`paradrogue.control.hose_design` (``linearise_hose``) in joint
coordinates ``y = [e_E, e_D, v_E, v_D]`` (ball joint minus its catenary position, and its
velocity, tanker NED; ``y = C_pv x_h``), discretised by the zero-order hold at the control
period T (0.1 s), with

- the first-order actuator lag (Eq. 22 without the rate limit) as four more states
  ``u_act - u_trim`` for lagged actuators (the exact sampled lag with u_cmd held over T, as
  ``hose_design``'s lag-aware design); none for ideal actuators;
- the gust at the drogue as a known input ``G g`` (:mod:`paradrogue.control.gust_model`):
  without preview the east and down components are read from the measured alpha and beta
  minus their kinematic part (the linear model's alpha, beta rows of the joint state and the
  struts), held over the horizon; with ``preview_s`` = p > 0 the record of the next p s
  (``ctx.extras["gust_series"]``) adds the gust's change (and its north component);
- an offset-free input disturbance ``d`` (2, m/s^2 on the joint acceleration), estimated
  from the one-step prediction residual of the measured joint state (it takes up the north
  gust, the forebody's flow beyond the alpha/beta estimate and the model's nonlinearity).
  Default deadbeat (``MpcWeights.disturbance_time_s = 0``, gain 1): the MPC measures the
  joint state, actuators and air data exactly (no sensor models with a Python controller),
  and for a random-walk ``d`` seen without measurement noise the steady-state Kalman gain
  is the full correction; ``disturbance_time_s`` > 0 gives a first-order filter of that
  time constant instead.

Decision variables: the predicted states and the commands ``u_cmd`` of N = horizon / T steps.
Cost (Bryson: 1 / allowed^2), relative to the steady-state target (x_ss, u_ss) of the
predicted disturbance (``y = [r, 0]``, the minimum-norm strut setting):

- joint position 5 cm (the paper's tolerance) -> 400 m^-2; joint velocity 0.25 m/s -> 16;
- strut command deviation from u_ss 7.24 deg (the travel below hole 9) -> 0.019 deg^-2;
- command move per sample 7.24 deg -> 0.019 deg^-2 (the rate is a hard constraint, not a
  weight);
- terminal cost: the DARE solution of the same problem on z = [x, u_cmd_prev] with the move
  as input, so that without active constraints the first move is the infinite-horizon LQR's.

Hard constraints at every predicted step: travel ``lo <= u_cmd <= hi`` (``ctx.travel_deg``)
and, for lagged actuators, a bound on the model's lead ``|u_cmd - u_act|`` by
``rate_model``:

- ``"move"`` (default): the exact reach of the rate-limited lag (Eq. 22) in one period.
  With u_cmd held over T the actuator moves at most rate_max T; the linear lag moves
  ``lead (1 - exp(-T/tau))``, so the model's lead is bounded by
  ``rate_max T / (1 - exp(-T/tau))`` and the command sent is the one whose rate-limited
  one-period response is the model's move (``_command_of_move``: identical inside the lag's
  linear range |lead| <= tau rate_max, larger beyond it, up to rate_max (tau + T)). The
  sampled actuator positions are then predicted exactly; only the shape within a period
  (a ramp, then the lag) differs from the model's exponential.
- ``"lag"``: ``|u_cmd - u_act| <= tau * rate_max`` (the lag's rate ``(u_cmd - u_act) / tau``
  is largest at the start of a hold, so the plant's rate limit never acts; but the actuator
  then moves only ``tau rate_max (1 - exp(-T/tau))`` per period, 45-81 % of rate_max T at
  50-10 deg/s). The QP (OSQP, sparse) is built once per actuator setting; each step only
updates q, l, u and warm-starts. A failed solve falls back to the previous plan's next move
(or, without a plan, the clipped unconstrained LQR move) and is counted (``n_fallback``).
"""

from __future__ import annotations

import math
import time
from dataclasses import dataclass

import numpy as np
import scipy.linalg as sla
import scipy.sparse as sp

from ..errors import InputError, check_positive
from ..protocols import ControllerContext, Measurement
from .gust_model import GustInputModel, linearise_gust_at_drogue
from .hose_design import POSITION_TOLERANCE_M, TRAVEL_BELOW_HOLE9_DEG, HoseLinearModel
from .lqr import augment_with_lag, zoh

# tolerances: 1e-3 (OSQP's default) changes the closed-loop errors by < 3 mm against 1e-6
# with polishing (bandwidth-50 and worst case, seeds 1-4) at a quarter of the solve time; the
# returned command is then clipped exactly onto the hard constraints (n_clipped counts it).
# max_iter is the real-time budget, deterministic (a wall-clock limit would make runs
# irreproducible): about 8-10 us per iteration of the lagged QP on the 2-core machine, so
# 300 iterations stay within 3 ms of the 5 ms per-step target with room for the machine's
# jitter; the capped iterate is used (n_capped) and warm-starts the next step. Seeds
# 101-106, every case: capped on <= 0.1 % of the steps, medians unchanged to 0.1 mm.
MAX_ITER = 300
OSQP_SETTINGS = {"verbose": False, "eps_abs": 1e-3, "eps_rel": 1e-3, "max_iter": MAX_ITER,
                 "polishing": False, "warm_starting": True}
SLIP_RATE_TOL_RAD_S = 0.05  # 3 deg/s of drogue rate beyond the locked drogue's: slipping
MIN_HORIZON_S = 2.0  # at least 20 steps of 0.1 s
MAX_HORIZON_S = 10.0


@dataclass(frozen=True)
class MpcWeights:
    """Bryson scales (module docstring) and the disturbance observer's time constant."""

    position_m: float = POSITION_TOLERANCE_M
    velocity_mps: float = 0.25
    input_deg: float = TRAVEL_BELOW_HOLE9_DEG
    move_deg: float = TRAVEL_BELOW_HOLE9_DEG
    disturbance_time_s: float = 0.0  # 0: deadbeat (the zero-noise Kalman gain, docstring)

    def __post_init__(self) -> None:
        for name in ("position_m", "velocity_mps", "input_deg", "move_deg"):
            x = check_positive(f"MpcWeights.{name}", getattr(self, name))
            if not 1e-100 <= x <= 1e100:   # its weight 1 / x**2 would under- or overflow
                raise InputError(f"MpcWeights.{name}", x, "a Bryson scale must lie within "
                                 "1e-100..1e100")
        td = float(self.disturbance_time_s)
        if not (math.isfinite(td) and td >= 0.0):
            raise InputError("MpcWeights.disturbance_time_s", self.disturbance_time_s,
                             "must be >= 0 s (0: deadbeat)")


@dataclass(frozen=True)
class PredictionModel:
    """x_{k+1} = Ad x_k + Bd du_k + Gd g_k + Ed d (x = y (| u_act - u_trim)), and the
    continuous matrices of the same model for the steady-state target."""

    Ad: np.ndarray
    Bd: np.ndarray
    Gd: np.ndarray  # per m/s of gust at the drogue (NED)
    Ed: np.ndarray  # per m/s^2 of joint acceleration disturbance (E, D)
    Ac: np.ndarray
    Bc: np.ndarray
    Gc: np.ndarray
    Ec: np.ndarray
    period_s: float
    tau_s: float  # 0: ideal actuators (no lag states)

    @property
    def n(self) -> int:
        return self.Ad.shape[0]

    @property
    def lagged(self) -> bool:
        return self.tau_s > 0.0

    def steady_state(self, r_m: np.ndarray, w_c: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """(x_ss, du_ss) of y = [r, 0, 0] under a constant continuous disturbance ``w_c``
        (n,): the minimum-norm strut deviation solving the joint-state rows."""
        return self._ss(np.atleast_2d(r_m), np.atleast_2d(w_c))

    def _ss(self, r: np.ndarray, w: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """Row-wise (many targets): r (k, 2), w (k, n)."""
        y = np.zeros((r.shape[0], 4))
        y[:, 0:2] = r
        return self._ss_rows(y, y @ self.Ac[:4, :4].T, w)

    def _ss_rows(self, y: np.ndarray, yA: np.ndarray, w: np.ndarray
                 ) -> tuple[np.ndarray, np.ndarray]:
        """:meth:`_ss` with the reference rows ``y`` (k, 4) and their ``y @ Ac[:4, :4].T``
        ``yA`` given (the same operations: a controller's fixed reference)."""
        rhs = -(yA + w[:, :4])
        du = rhs @ self._B_pinv.T
        x = y if not self.lagged else np.hstack([y, du])
        return x, du

    def __post_init__(self) -> None:
        object.__setattr__(self, "_B_pinv", np.linalg.pinv(self.Bc[:4, :4] if not self.lagged
                                                           else self._b_joint()))

    def _b_joint(self) -> np.ndarray:
        # lagged: at steady state u_act = u_cmd, so the joint rows see Ac[:4, 4:]
        return self.Ac[:4, 4:8]


def prediction_model(model: HoseLinearModel, gust: GustInputModel, period_s: float = 0.1,
                     tau_s: float = 0.0) -> PredictionModel:
    """The MPC's prediction model (module docstring) at sample period ``period_s``."""
    T = check_positive("controller.period_s", period_s, "s")
    Tm = model.C_pv  # y = Tm x_h
    Ti = np.linalg.inv(Tm)
    Ay, By, Gy = Tm @ model.A @ Ti, Tm @ model.B, Tm @ gust.G
    Ey = np.zeros((4, 2))
    Ey[2:4] = np.eye(2)
    if tau_s > 0.0:
        Ac, Bc = augment_with_lag(Ay, By, tau_s)
        Gc = np.vstack([Gy, np.zeros((4, 3))])
        Ec = np.vstack([Ey, np.zeros((4, 2))])
    else:
        Ac, Bc, Gc, Ec = Ay, By, Gy, Ey
    Ad, BGE = zoh(Ac, np.hstack([Bc, Gc, Ec]), T)
    return PredictionModel(Ad, BGE[:, :4], BGE[:, 4:7], BGE[:, 7:9], Ac, Bc, Gc, Ec, T,
                           float(tau_s))


@dataclass
class MpcQp:
    """The sparse QP of N steps: v = [x_0 .. x_N, u_0 .. u_{N-1}] (deviations), cost
    0.5 v' P v + q' v, constraints l <= A v <= u (rows: x_0, dynamics, travel (, rate))."""

    P: sp.csc_matrix
    A: sp.csc_matrix
    l0: np.ndarray
    u0: np.ndarray
    Ht: sp.csr_matrix  # the target-tracking part of the Hessian (q = -2 Ht v_t - ...)
    R: np.ndarray
    P_term: np.ndarray  # DARE solution on z = [x, u_prev]
    K_term: np.ndarray  # its gain: move = -K (z - z_ss)
    N: int
    n: int
    m: int = 4

    @property
    def n_var(self) -> int:
        return (self.N + 1) * self.n + self.N * self.m

    def x_index(self, k: int) -> slice:
        return slice(k * self.n, (k + 1) * self.n)

    def u_index(self, k: int) -> slice:
        o = (self.N + 1) * self.n
        return slice(o + k * self.m, o + (k + 1) * self.m)


def build_qp(pred: PredictionModel, weights: MpcWeights, n_steps: int,
             travel_dev_deg: tuple[float, float], lead_max_deg: float | None) -> MpcQp:
    """The QP matrices (module docstring); ``travel_dev_deg`` the travel relative to the
    model's trim, ``lead_max_deg`` the bound on the model's lead (``MpcController.
    lead_limit_deg``; None: ideal actuators, no rate rows)."""
    N, n, m = int(n_steps), pred.n, 4
    if N < 1:
        raise InputError("controller.horizon_s", N, "needs at least one step")
    Q = np.zeros((n, n))
    Q[0:2, 0:2] = np.eye(2) / weights.position_m**2
    Q[2:4, 2:4] = np.eye(2) / weights.velocity_mps**2
    Ru = np.eye(m) / weights.input_deg**2
    R = np.eye(m) / weights.move_deg**2
    # terminal cost: DARE on z = [x, u_prev], input the move
    Az = np.block([[pred.Ad, pred.Bd], [np.zeros((m, n)), np.eye(m)]])
    Bz = np.vstack([pred.Bd, np.eye(m)])
    Qz = sla.block_diag(Q, Ru)
    from .lqr import solve_riccati

    Pz, Kz = solve_riccati("the terminal cost's discrete Riccati equation",
                           sla.solve_discrete_are,
                           lambda P: np.linalg.solve(R + Bz.T @ P @ Bz, Bz.T @ P @ Az),
                           Az, Bz, Qz, R, field="MpcWeights")
    nx = (N + 1) * n
    nv = nx + N * m
    Ht = np.zeros((nv, nv))

    def xi(k):
        return slice(k * n, (k + 1) * n)

    def ui(k):
        return slice(nx + k * m, nx + (k + 1) * m)

    for k in range(1, N):
        Ht[xi(k), xi(k)] += Q
        Ht[ui(k - 1), ui(k - 1)] += Ru
    zi = np.r_[np.arange(N * n, nx), np.arange(nx + (N - 1) * m, nv)]
    Ht[np.ix_(zi, zi)] += Pz
    Hm = np.zeros((nv, nv))
    for k in range(N):
        Hm[ui(k), ui(k)] += R
        if k > 0:
            Hm[ui(k - 1), ui(k - 1)] += R
            Hm[ui(k), ui(k - 1)] -= R
            Hm[ui(k - 1), ui(k)] -= R
    H = Ht + Hm
    H = 0.5 * (H + H.T)
    # constraints
    rows = []
    Aeq = np.zeros(((N + 1) * n, nv))
    Aeq[0:n, xi(0)] = np.eye(n)
    for k in range(N):
        r0 = (k + 1) * n
        Aeq[r0:r0 + n, xi(k + 1)] = np.eye(n)
        Aeq[r0:r0 + n, xi(k)] = -pred.Ad
        Aeq[r0:r0 + n, ui(k)] = -pred.Bd
    rows.append(Aeq)
    Atr = np.zeros((N * m, nv))
    for k in range(N):
        Atr[k * m:(k + 1) * m, ui(k)] = np.eye(m)
    rows.append(Atr)
    lo, hi = float(travel_dev_deg[0]), float(travel_dev_deg[1])
    l0 = [np.zeros((N + 1) * n), np.full(N * m, lo)]
    u0 = [np.zeros((N + 1) * n), np.full(N * m, hi)]
    if lead_max_deg is not None:
        if not pred.lagged:
            raise InputError("controller", "rate constraint", "needs the lag states")
        Ara = np.zeros((N * m, nv))
        for k in range(N):
            Ara[k * m:(k + 1) * m, ui(k)] = np.eye(m)
            Ara[k * m:(k + 1) * m, slice(k * n + 4, k * n + 8)] = -np.eye(m)
        rows.append(Ara)
        l0.append(np.full(N * m, -lead_max_deg))
        u0.append(np.full(N * m, lead_max_deg))
    A = np.vstack(rows)
    return MpcQp(sp.csc_matrix(2.0 * np.triu(H)), sp.csc_matrix(A), np.concatenate(l0),
                 np.concatenate(u0), sp.csr_matrix(Ht), R, Pz, Kz, N, n, m)


def _solve_small(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """``np.linalg.solve(a, b)`` for a non-singular ``a`` and a vector ``b``: LAPACK's gesv
    through numpy's own gufunc, without the wrapper's checks and error state (a few
    microseconds a call); the public call where the gufunc is not there."""
    try:
        from numpy.linalg import _umath_linalg
    except ImportError:  # pragma: no cover - numpy without the private module
        return np.linalg.solve(a, b)
    x = _umath_linalg.solve1(a, b, signature="dd->d")
    if not np.all(np.isfinite(x)):
        return np.linalg.solve(a, b)  # raises LinAlgError where a is singular
    return x


class _OsqpCalls:
    """The three OSQP calls of a step (update of q, l, u; warm start; solve) on the
    extension object under ``osqp.OSQP`` where it is there: the same C calls without the
    Python wrapper's per-call work (a namespace of every info field, the derivative cache,
    the clip of l and u at OSQP_INFTY, which the MPC's finite bounds never reach). Otherwise
    the public methods."""

    def __init__(self, solver) -> None:
        import osqp

        S = osqp.SolverStatus
        self.solved, self.capped = S.OSQP_SOLVED, S.OSQP_MAX_ITER_REACHED
        self.usable = (S.OSQP_SOLVED, S.OSQP_SOLVED_INACCURATE, S.OSQP_MAX_ITER_REACHED)
        self._public = solver
        ext = getattr(solver, "_solver", None)
        self._ext = ext if all(hasattr(ext, a) for a in
                               ("update_data_vec", "warm_start", "solve", "info",
                                "solution")) else None
        try:
            self._infty = float(solver.constant("OSQP_INFTY"))
        except Exception:  # pragma: no cover - an OSQP without the constant
            self._ext = None

    def update(self, q: np.ndarray, lo: np.ndarray, hi: np.ndarray) -> None:
        if self._ext is None or not (np.all(lo > -self._infty) and np.all(hi < self._infty)):
            self._public.update(q=q, l=lo, u=hi)
        else:
            self._ext.update_data_vec(q=q, l=lo, u=hi)

    def warm_start(self, x: np.ndarray, y: np.ndarray) -> None:
        (self._ext or self._public).warm_start(x, y)

    def solve(self) -> tuple:
        """(status value, iterations, x, y)."""
        if self._ext is None:
            r = self._public.solve(raise_error=False)
            return r.info.status_val, r.info.iter, r.x, r.y
        self._ext.solve()
        info, sol = self._ext.info, self._ext.solution
        return info.status_val, info.iter, sol.x, sol.y


class MpcController:
    """Constraint-aware MPC on the hose-drogue model (module docstring); implements
    :class:`paradrogue.protocols.Controller`.

    Parameters
    ----------
    model : HoseLinearModel
        The stuck-joint N = 1 linearisation (``hose_design.linearise_hose``).
    horizon_s : float
        Prediction horizon [s] (>= 2 s, a multiple of ``period_s``).
    preview_s : float
        Gust foresight [s] from ``ctx.extras["gust_series"]`` (0: none; <= horizon).
    period_s : float
        Sample period [s].
    weights : MpcWeights
        Bryson scales.
    gust : GustInputModel, optional
        The gust input (default: ``gust_model.linearise_gust_at_drogue`` on the model).
    osqp_settings : dict, optional
        Overrides of ``OSQP_SETTINGS``.
    rate_model : {"move", "lag"}
        The lagged actuators' lead bound (module docstring).
    gust_time_s : tuple of 3 float, optional
        Correlation times L / V [s] (NED): if given, the air-data gust is predicted by the
        Dryden transverse autocorrelation ``(1 - s / (2 t)) exp(-s / t)`` over the horizon
        instead of held (measured, not the default: docs/closed_loop.md).

    Attributes (diagnostics, per run): ``solve_times_s``, ``iterations``, ``n_fallback``
    (failed solves), ``n_inaccurate``, ``n_clipped`` (``diagnostics()`` summarises them).
    """

    def __init__(self, model: HoseLinearModel, horizon_s: float = 2.0, preview_s: float = 0.0,
                 period_s: float = 0.1, weights: MpcWeights | None = None,
                 gust: GustInputModel | None = None, osqp_settings: dict | None = None,
                 rate_model: str = "move", gust_time_s: tuple | None = None) -> None:
        self.period_s = check_positive("controller.period_s", period_s, "s")
        hs = float(horizon_s)
        if not (math.isfinite(hs) and MIN_HORIZON_S - 1e-9 <= hs <= MAX_HORIZON_S):
            raise InputError("controller.horizon_s", horizon_s,
                             f"must be within {MIN_HORIZON_S}..{MAX_HORIZON_S} s")
        self.n_steps = int(round(hs / self.period_s))
        if abs(self.n_steps * self.period_s - hs) > 1e-9:
            raise InputError("controller.horizon_s", horizon_s,
                             f"must be a multiple of period_s = {self.period_s}")
        ps = float(preview_s)
        if not (math.isfinite(ps) and 0.0 <= ps <= hs + 1e-9):
            raise InputError("controller.preview_s", preview_s,
                             f"must be within 0..horizon_s = {hs} s")
        self.horizon_s, self.preview_s = hs, ps
        if rate_model not in ("lag", "move"):
            raise InputError("controller.rate_model", rate_model, "must be 'lag' or 'move'")
        self.rate_model = rate_model
        self.gust_time_s = None if gust_time_s is None else tuple(float(v) for v in gust_time_s)
        self.model = model
        self.weights = MpcWeights() if weights is None else weights
        self.gust = gust if gust is not None else linearise_gust_at_drogue(model)
        self.u0 = np.asarray(model.u_trim_deg, float).copy()
        self._Tm = model.C_pv
        Ti = np.linalg.inv(self._Tm)
        self._C_ab = model.C[4:6] @ Ti  # alpha, beta per joint state
        self._D_ab = model.D[4:6]
        self._C_qr = model.C[6:8] @ Ti  # drogue q, r of the locked drogue per joint state
        self._Cg_ed = self.gust.C_g[:, 1:3]
        from ..dynamics.integrate import state_derivative
        from ..dynamics.records import DiagView

        _, dg = state_derivative(model.plant, 0.0, model.x_eq, self.u0, "stick")
        self._ab_eq = np.array([DiagView(dg).alpha_rad, DiagView(dg).beta_rad])
        self._cache: dict = {}
        self.solve_times_s: list[float] = []
        self.n_fallback = 0
        self.n_inaccurate = 0
        self.n_clipped = 0  # solutions moved by more than 1e-3 deg onto a constraint
        self.osqp_settings = {**OSQP_SETTINGS, **(osqp_settings or {})}

    # ------------------------------------------------------------ set-up
    def _problem(self, tau_s: float, rate: float, travel: tuple[float, float]):
        key = (tau_s, rate, travel)
        if key not in self._cache:
            import osqp

            pred = prediction_model(self.model, self.gust, self.period_s, tau_s)
            lead = self.lead_limit_deg(tau_s, rate)
            u0 = float(self.u0[0])  # equal struts (reset checks)
            qp = build_qp(pred, self.weights, self.n_steps,
                          (travel[0] - u0, travel[1] - u0), lead)
            solver = osqp.OSQP()
            solver.setup(P=qp.P, q=np.zeros(qp.n_var), A=qp.A, l=qp.l0, u=qp.u0,
                         **self.osqp_settings)
            self._cache[key] = (pred, qp, solver)
        return self._cache[key]

    def lead_limit_deg(self, tau_s: float, rate: float) -> float | None:
        """The bound on the model's lead |u_cmd - u_act| [deg] (None: no rate rows)."""
        if not (tau_s > 0.0 and math.isfinite(rate)):
            return None
        if self.rate_model == "lag":
            return tau_s * rate
        return rate * self.period_s / (-math.expm1(-self.period_s / tau_s))

    def reset(self, ctx: ControllerContext) -> None:
        """Build (or reuse) the QP for the context's actuators and travel; clear the state."""
        if np.ptp(self.u0) != 0.0:
            raise InputError("controller.design_model", self.u0.tolist(),
                             "the MPC's model must be linearised at equal struts")
        tau = float(ctx.actuator_tau_s)
        self._tau, self._rate = tau, float(ctx.actuator_rate_deg_s)
        self._travel = (float(ctx.travel_deg[0]), float(ctx.travel_deg[1]))
        self.pred, self.qp, self.solver = self._problem(tau, self._rate, self._travel)
        self._r = (np.asarray(ctx.reference_ned_m, float) - self.model.joint_eq_ned_m)[1:3]
        self._ref = np.asarray(ctx.reference_ned_m, float).copy()
        self._series = ctx.extras.get("gust_series") if self.preview_s > 0.0 else None
        if self.preview_s > 0.0 and self._series is None:
            raise InputError("controller.preview_s", self.preview_s,
                             "gust preview needs a gust record (turbulence.intensity != none)")
        sc = ctx.extras.get("scenario")
        self._frozen = sc is not None and getattr(sc.turbulence, "mode", "uniform") == "frozen"
        self._d = np.zeros(2)
        self._last = None  # (x, du_cmd, g) of the previous sample
        self._u_model_prev = None  # rate_model "move": the model's command of the last step
        self._plan = None
        self.solve_times_s = []
        self.n_fallback = self.n_inaccurate = self.n_clipped = self.n_capped = 0
        self.iterations: list[int] = []
        self._warm = None
        self.n_slip = 0
        self._g_trusted = np.zeros(3)
        N, n, m = self.qp.N, self.qp.n, self.qp.m
        # dual blocks: x_0 and dynamics ((N + 1) n rows: stages of n), travel (N m), rate
        self._row_blocks = [(N + 1) * n, (N + 1) * n + N * m][: 2 if self.pred.lagged and
                                                                 self.qp.A.shape[0] >
                                                                 (N + 1) * n + N * m else 1]
        self._row_sizes = [n, m, m][: len(self._row_blocks) + 1]
        td = self.weights.disturbance_time_s
        self._L = 1.0 if td == 0.0 else -math.expm1(-self.period_s / td)
        self._Ed_pinv = np.linalg.pinv(self.pred.Ed)
        # per-step constants: the target's reference rows (``PredictionModel._ss`` of the
        # same r at every step, its r-part computed once), the travel and lead limits, and
        # the QP's vectors, refilled in place at every step
        self._y_ref = np.zeros((N, 4))
        self._y_ref[:, 0:2] = np.tile(self._r, (N, 1))
        self._yA_ref = self._y_ref @ self.pred.Ac[:4, :4].T
        self._lo_travel = np.full(4, self._travel[0])
        self._hi_travel = np.full(4, self._travel[1])
        self._lead = (self.lead_limit_deg(tau, self._rate)
                      if self.pred.lagged and math.isfinite(self._rate) else None)
        self._vt = np.zeros(self.qp.n_var)
        self._lo_qp, self._hi_qp = self.qp.l0.copy(), self.qp.u0.copy()
        self._osqp = _OsqpCalls(self.solver)

    # ------------------------------------------------------------ pieces
    def state_of(self, meas: Measurement) -> np.ndarray:
        """The prediction model's state of a measurement."""
        rj = np.asarray(meas.joint_error_ned_m, float) + self._ref - self.model.joint_eq_ned_m
        y = np.array([rj[1], rj[2], meas.joint_velocity_ned_mps[1],
                      meas.joint_velocity_ned_mps[2]])
        if self.pred.lagged:
            return np.concatenate([y, np.asarray(meas.actuator_deg, float) - self.u0])
        return y

    def gust_from_air_data(self, meas: Measurement, x: np.ndarray) -> np.ndarray:
        """(g_N = 0, g_E, g_D) [m/s]: measured alpha, beta minus their kinematic part.

        The kinematic part assumes the drogue locked to the link (the stuck joint). When the
        measured drogue rates q, r depart from the locked ones by more than
        ``SLIP_RATE_TOL_RAD_S`` the joint is slipping, the drogue's own pitch and yaw would
        be read as gust (a fast loop through the struts that the model does not contain),
        and the last estimate of a stuck sample is held instead (``n_slip`` counts it)."""
        qr = np.asarray(meas.omega_body_rad_s, float)[1:3]
        if np.abs(qr - self._C_qr @ x[:4]).max() > SLIP_RATE_TOL_RAD_S:
            self.n_slip += 1
            return self._g_trusted.copy()
        ab = np.array([meas.alpha_rad, meas.beta_rad]) - self._ab_eq - self._C_ab @ x[:4] \
            - self._D_ab @ (np.asarray(meas.actuator_deg, float) - self.u0)
        g = np.zeros(3)
        g[1:3] = _solve_small(self._Cg_ed, ab)
        self._g_trusted = g
        return g

    def _record(self, t: np.ndarray, r_north_m: float) -> np.ndarray:
        return self._series.at(t, r_north_m, frozen=self._frozen)

    def gust_sequence(self, t_s: float, meas: Measurement, x: np.ndarray) -> np.ndarray:
        """(N, 3) gust per prediction interval (module docstring)."""
        N, T = self.n_steps, self.period_s
        g_now = self.gust_from_air_data(meas, x)
        g = np.tile(g_now, (N, 1))
        if self.gust_time_s is not None:  # Dryden transverse autocorrelation, from g now
            s = (np.arange(N) + 0.5) * T
            for i in (1, 2):
                tc = self.gust_time_s[i]
                g[:, i] *= (1.0 - s / (2.0 * tc)) * np.exp(-s / tc)
        if self.preview_s > 0.0:
            s = np.minimum((np.arange(N) + 0.5) * T, self.preview_s)
            rn = float(meas.joint_ned_m[0])
            rec = self._record(t_s + s, rn)
            rec0 = self._record(np.array([t_s]), rn)[0]
            g[:, 1:3] += rec[:, 1:3] - rec0[1:3]
            g[:, 0] = rec[:, 0]
        return g

    def unconstrained_move(self, x: np.ndarray, du_prev: np.ndarray, w_c: np.ndarray
                           ) -> np.ndarray:
        """The infinite-horizon LQR command (deviation) of a constant disturbance ``w_c``."""
        xs, us = self.pred.steady_state(self._r, w_c)
        z = np.concatenate([x - xs[0], du_prev - us[0]])
        return du_prev - self.qp.K_term @ z

    # ------------------------------------------------------------ the step
    def step(self, t_s: float, meas: Measurement) -> np.ndarray:
        """The command [deg] at sample ``t_s``."""
        pred, qp = self.pred, self.qp
        N, n, m = qp.N, qp.n, qp.m
        x = self.state_of(meas)
        du_prev = np.asarray(meas.u_cmd_prev_deg if self._u_model_prev is None
                             else self._u_model_prev, float) - self.u0
        if self._last is not None:  # disturbance observer on the one-step residual
            x1, du1, g1 = self._last
            res = x - (pred.Ad @ x1 + pred.Bd @ du1 + pred.Gd @ g1 + pred.Ed @ self._d)
            self._d = self._d + self._L * (self._Ed_pinv @ res)
        g = self.gust_sequence(t_s, meas, x)
        w_d = g @ pred.Gd.T + pred.Ed @ self._d  # (N, n)
        w_c = g @ pred.Gc.T + pred.Ec @ self._d
        xs, us = pred._ss_rows(self._y_ref, self._yA_ref, w_c)
        vt = self._vt  # its x_0 block stays zero
        vt[n:(N + 1) * n] = xs.reshape(-1)  # x_k's target: the interval before it
        vt[(N + 1) * n:] = us.reshape(-1)
        q = -2.0 * (qp.Ht @ vt)
        q[qp.u_index(0)] -= 2.0 * qp.R @ du_prev
        lo, hi = self._lo_qp, self._hi_qp  # the other rows keep qp.l0, qp.u0
        lo[0:n] = hi[0:n] = x
        lo[n:(N + 1) * n] = hi[n:(N + 1) * n] = w_d.reshape(-1)
        calls = self._osqp
        calls.update(q, lo, hi)
        if self._warm is not None:
            calls.warm_start(self._warm[0], self._warm[1])
        t0 = time.perf_counter()
        st, it, rx, ry = calls.solve()
        self.solve_times_s.append(time.perf_counter() - t0)
        if st in calls.usable and rx is not None and np.all(np.isfinite(rx)):
            if st == calls.capped:
                self.n_capped += 1
            elif st != calls.solved:
                self.n_inaccurate += 1
            du = rx[qp.u_index(0)].copy()
            self._plan = rx[(N + 1) * n:].reshape(N, m).copy()
            self._warm = (self._shift(rx, [(N + 1) * n], [n, m]),
                          self._shift(ry, self._row_blocks, self._row_sizes))
            self.iterations.append(int(it))
        else:
            self.n_fallback += 1
            if self._plan is not None and self._plan.shape[0] > 1:
                self._plan = self._plan[1:]
                du = self._plan[0].copy()
            else:
                du = self.unconstrained_move(x, du_prev, w_c[0])
        u = self._enforce(du + self.u0, meas)
        self._last = (x, u - self.u0, g[0])
        if self.rate_model == "move" and self.pred.lagged and math.isfinite(self._rate):
            self._u_model_prev = u
            return self._command_of_move(u, meas)
        return u

    def _command_of_move(self, u_model: np.ndarray, meas: Measurement) -> np.ndarray:
        """``rate_model = "move"``: the command whose one-period response of the
        rate-limited lag (Eq. 22) is the model's move ``lead (1 - exp(-T / tau))``.

        With u_cmd held over T and a lead L = u_cmd - u_act, the actuator moves
        ``L (1 - exp(-T/tau))`` if |L| <= tau R (never rate-limited), else it runs at R for
        t1 = |L| / R - tau and then lags: ``R t1 + tau R (1 - exp(-(T - t1)/tau))``, up to
        R T at |L| = R (tau + T). The inverse is exact in the linear range and found by
        bisection on t1 beyond it."""
        T, tau, R = self.period_s, self._tau, self._rate
        a = np.asarray(meas.actuator_deg, float)
        g = -math.expm1(-T / tau)
        move = (u_model - a) * g
        mag = np.minimum(np.abs(move), R * T)
        lead = mag / g
        big = mag > tau * R * g
        # the bisection per rate-limited strut, in scalar arithmetic: the same operations
        # (and libm's expm1) as on arrays, at a tenth of numpy's per-call cost
        for j in np.flatnonzero(big):
            mj, lo, hi = float(mag[j]), 0.0, T
            for _ in range(40):
                t1 = 0.5 * (lo + hi)
                if R * t1 + tau * R * (-math.expm1(-(T - t1) / tau)) < mj:
                    lo = t1
                else:
                    hi = t1
            lead[j] = R * (0.5 * (lo + hi) + tau)
        return np.clip(a + np.sign(move) * lead, self._travel[0], self._travel[1])

    @staticmethod
    def _shift(v: np.ndarray, starts: list[int], sizes: list[int]) -> np.ndarray:
        """A solution one step on: each block of stage vectors moved up, the last repeated
        (the warm start of the next sample)."""
        out = v.copy()
        bounds = [0] + list(starts) + [v.size]
        for b0, b1, s in zip(bounds[:-1], bounds[1:], sizes, strict=True):
            if b1 - b0 > s:
                out[b0:b1 - s] = v[b0 + s:b1]
        return out

    def _enforce(self, u: np.ndarray, meas: Measurement) -> np.ndarray:
        """The hard constraints, exactly (the solver meets them to its tolerance)."""
        lo, hi = self._lo_travel, self._hi_travel
        lead = self._lead
        if lead is not None:
            a = np.asarray(meas.actuator_deg, float)
            lo, hi = np.maximum(lo, a - lead), np.minimum(hi, a + lead)
        uc = np.clip(u, lo, hi)
        if np.any(np.abs(uc - u) > 1e-3):
            self.n_clipped += 1
        return uc

    def diagnostics(self) -> dict:
        """Solve-time statistics [s] and counts of fallbacks, inaccurate solves, clips."""
        ts = np.asarray(self.solve_times_s)
        return {"n_solves": int(ts.size),
                "solve_time_median_s": float(np.median(ts)) if ts.size else float("nan"),
                "solve_time_max_s": float(ts.max()) if ts.size else float("nan"),
                "n_fallback": self.n_fallback, "n_inaccurate": self.n_inaccurate,
                "n_capped": self.n_capped,
                "n_clipped": self.n_clipped, "n_slip": self.n_slip,
                "iterations_max": max(self.iterations) if self.iterations else 0}


__all__ = ["MpcController", "MpcWeights", "PredictionModel", "MpcQp", "prediction_model",
           "build_qp", "MIN_HORIZON_S", "MAX_HORIZON_S"]
