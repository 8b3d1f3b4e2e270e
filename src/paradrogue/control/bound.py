"""The clairvoyant reference: the smallest station-keeping error an open-loop command
sequence achieves with the gusts and the receiver known in advance (beyond the paper).

Decision variables: the four strut commands ``u_cmd_deg`` at every control period (zero-order
hold), within the travel (holes 12..1) and, for lagged actuators, with the rate limit kept
inactive: ``|u_cmd - u_act| / tau <= rate_max`` at each control sample (the lag then moves the
actuator at most at that rate over the period, because under a held command the distance to
the command only shrinks). Ideal actuators: ``u_act = u_cmd``.

Variants (the error is the ball joint minus the reference in the east-down plane of tanker
NED, docs/closed_loop.md; samples every ``dt_s`` with ``t >= window_s``):

- ``"rms"``: a QP, minimise ``mean |e|^2 + lambda * mean (Delta u)^2``; ``Delta u`` the
  command change per period [deg], ``lambda = smoothing`` (default 1e-9 m^2/deg^2: 10 deg^2
  of mean squared change costs (0.1 mm)^2; it only removes the freedom of commands that do
  not affect the window).
- ``"minimax"``: an LP, minimise ``s`` subject to ``n_m . e_i <= s`` for the 16 outward
  normals of a regular 16-gon circumscribing the circle (``s`` is the polygon norm: for every
  e, ``cos(pi/16) |e| <= max_m n_m . e <= |e|``, so the optimal ``s`` is within 2 % below the
  optimal 2-norm max of the linear model), plus the same kind of tiny smoothing
  (``smoothing`` [m/deg^2] times the mean squared change, default 1e-7: 10 deg^2 -> 1 um),
  which makes it a QP with linear constraints.

Iteration (Gauss-Newton / sequential convex programming with a trust region): replay the
command sequence in the nonlinear plant (:func:`replay`: ``integrate.call_run_kernel`` one control
period at a time, carrying the state and the joint mode); linearise the one-period map along
the replayed trajectory by forward finite differences in minimal coordinates (each
quaternion perturbed by a small body rotation ``q (x) exp(dphi / 2)``; the link's and the
drogue's rotation 3 each, the link rates 2, the drogue rates 3, the actuator states 4 when
lagged), keeping the per-step joint positions as outputs; solve the sparse convex problem
(Clarabel; states and commands both variables, the linearised dynamics as equalities) for a
step with ``|delta u| <= trust`` per command; replay the candidate; accept it if the replayed
cost fell (ratio of actual to predicted reduction > 0.1), enlarge or shrink the trust region by
that ratio. Converged: the linear model's own optimum about the current trajectory (the
step not cut by the trust region) predicts the replayed metric (RMS or max after
``window_s``) within ``tol``, and no holding moment of the replay reaches the breakaway
moment. Stopped without converging: no step accepted, ``max_iterations`` replays reached,
or stalled, the last ``STALL_STEPS`` accepted steps together improving the metric by less
than ``STALL_FRACTION`` of ``tol`` (1 % at 10 %) while the linear model still predicts
more than ``STALL_GAP`` tol below the replay (the plant's nonlinearity keeps the steps from
their prediction; the history's last entry says so). A result that
did not converge is the last iterate's: an upper estimate of the bound.

Joint mode: a one-period call ends with the breakaway test of its last step made with the old
command; the continuous loop makes that test with the new command. So the next period starts
stuck if the joint was stuck before that last test (:func:`replay`), which reproduces the
continuous run exactly (tests/verification/test_bound_agreement.py). The kernel reports
exactly that mode (``RawRun.final_mode``, docs/interfaces.md "Continuing a run"); the mode
after the final test would give a spurious slip direction after such a breakaway (0.04 m of
difference in an uncontrolled worst-case run).
"""

from __future__ import annotations

import math
import time
from dataclasses import dataclass, field

import numpy as np
import scipy.sparse as sp

from .. import progress
from ..aero.struts import U_MAX_DEG, U_MIN_DEG
from ..dynamics.chain import Work
from ..dynamics.friction import MODE_SLIP, MODE_STICK
from ..dynamics.integrate import call_run_kernel, call_run_many
from ..dynamics.plant import PackedPlant
from ..dynamics.records import (
    DiagView,
    make_controller_inputs,
    make_run_records,
    make_run_settings,
    make_sensor_inputs,
)
from ..errors import DivergenceError, InputError, check_int, check_positive
from ..frames import quat_exp, quat_log_relative, quat_multiply_batch

VARIANTS = ("rms", "minimax")
N_POLYGON = 16  # sides of the polygon norm of the minimax variant
RATE_MARGIN = 0.02  # the rate constraint holds 2 % below the limit (linearisation error)
HOLD_MARGIN = 0.03  # the holding moment is kept 3 % below the breakaway moment M_s
# the convex steps' interior-point accuracy: relative and absolute duality gap of the scaled
# objective, no iterative refinement of the KKT solves. The outer loop replays every step in
# the nonlinear plant and compares it with the prediction to ``tol`` (10 %), so a gap of 1e-6
# (steps within about 1e-4 deg of the exact optimum of the linear model) costs it nothing and
# halves the solve (fewer iterations, each without refinement).
STEP_TOL_GAP = 1e-6
# stalled (module docstring): 5 accepted steps that together improve the metric by less
# than a tenth of the tolerance ``tol`` (1 % at the default 10 %)
STALL_STEPS = 5
STALL_FRACTION = 0.1  # of tol
STALL_GAP = 2.0  # of tol: the prediction that far below the replay (not about to converge)


# ---------------------------------------------------------------- tangent coordinates
class _Tangent:
    """Minimal coordinates of the state (``dynamics.state.StateLayout``): rotations of the N
    links and the drogue (3 each), link rates (2 N), drogue rates (3), then, for an elastic
    hose, the links' stretch and stretch rates (2 N), and last the actuator states (4,
    lagged actuators only)."""

    def __init__(self, layout, lagged: bool) -> None:
        self.layout = layout
        self.lagged = bool(lagged)
        n = layout.n_links
        self.n_rot = 3 * (n + 1)
        self._rates = slice(layout.w_link.start, layout.omega_drogue.stop)  # in x
        self._axial = (slice(layout.stretch.start, layout.stretch_rate.stop) if layout.elastic
                       else slice(0, 0))  # in x (empty for a rigid hose)
        self.n_rates = self._rates.stop - self._rates.start
        self.n_axial = self._axial.stop - self._axial.start
        j = self.n_rot
        self.rates = slice(j, j + self.n_rates)  # in the tangent
        self.axial = slice(self.rates.stop, self.rates.stop + self.n_axial)
        self.size = self.axial.stop + (4 if self.lagged else 0)

    def rot(self, i: int) -> slice:
        """Body i's rotation in the tangent (link i, the drogue for i == N)."""
        return slice(3 * i, 3 * i + 3)

    @property
    def u_act(self) -> slice:
        """Actuator-state entries of the tangent (lagged only)."""
        return slice(self.size - 4, self.size)

    def actuators_of(self, x: np.ndarray) -> np.ndarray:
        """The actuator states [deg] of a state x."""
        return x[self.layout.u_act]

    def retract(self, x: np.ndarray, d: np.ndarray) -> np.ndarray:
        """x (+) d for rows d (..., m, size) about states x (..., nx): states (..., m, nx)."""
        x = np.asarray(x)
        out = np.repeat(x[..., None, :], d.shape[-2], axis=-2)
        for i in range(self.layout.n_links + 1):
            qs = self.layout.quat(i)
            out[..., qs] = quat_multiply_batch(x[..., None, qs], quat_exp(d[..., self.rot(i)]))
        out[..., self._rates] += d[..., self.rates]
        out[..., self._axial] += d[..., self.axial]
        if self.lagged:
            out[..., self.layout.u_act] += d[..., self.u_act]
        return out

    def difference(self, x_nom: np.ndarray, x: np.ndarray) -> np.ndarray:
        """x (-) x_nom for rows x (..., m, nx) about x_nom (..., nx): (..., m, size)."""
        x_nom = np.asarray(x_nom)[..., None, :]
        out = np.zeros(x.shape[:-1] + (self.size,))
        for i in range(self.layout.n_links + 1):
            qs = self.layout.quat(i)
            out[..., self.rot(i)] = quat_log_relative(x_nom[..., qs], x[..., qs])
        out[..., self.rates] = x[..., self._rates] - x_nom[..., self._rates]
        out[..., self.axial] = x[..., self._axial] - x_nom[..., self._axial]
        if self.lagged:
            ua = self.layout.u_act
            out[..., self.u_act] = x[..., ua] - x_nom[..., ua]
        return out

    def steps(self) -> np.ndarray:
        """Finite-difference step per coordinate (rad, rad/s, m, m/s, deg)."""
        h = np.full(self.size, 1e-6)
        if self.lagged:
            h[self.u_act] = 1e-5
        return h


# ---------------------------------------------------------------- one-period stepper
class _Stepper:
    """``integrate.call_run_kernel`` open loop over one control period, preallocated (the same
    call as ``integrate.run(plant, x, period, dt, u_open_deg=u, stick_at_start=..., t0_s=t)``
    without its per-call set-up)."""

    def __init__(self, plant: PackedPlant, dt_s: float, n_ctrl: int, substeps: int = 1) -> None:
        from ..dynamics.integrate import sensors_off_arrays
        from ..paper import U0_DEG

        self.plant = plant
        self.dt = float(dt_s)
        self.n = int(n_ctrl)
        self.sub = int(substeps)  # RK4 steps per dt_s (the scenario's, scenarios.run.prepare)
        nx = plant.layout.size
        nrec = self.n + 2
        self.arrays = plant.arrays
        self.w = Work(plant.n_links, plant.layout.size).record
        self.K = np.zeros((4, 8))
        self.u_trim = np.full(4, U0_DEG)
        self.r_ref = np.zeros(3)
        m_tot = plant.param("drogue_mass_kg") + plant.param("link_mass_kg") * plant.n_links
        self.ke_max = 0.5 * m_tot * max(plant.true_airspeed_mps, 30.0) ** 2
        self.out = make_run_records(nrec, nx)
        self.x_out, self.mode_out, self.status = (self.out.x_out, self.out.mode_out,
                                                  self.out.status)
        self.d_out = DiagView(self.out.d_out)
        # no controller inside the kernel: its limits are the plant's travel, no lead clip
        self.c_lim = np.array([0.0, plant.param("u_min_deg"), plant.param("u_max_deg")])
        self.sens = make_sensor_inputs(sensors_off_arrays())

    def step(self, x: np.ndarray, t0_s: float, stick: bool, u_deg: np.ndarray
             ) -> tuple[np.ndarray, np.ndarray, bool]:
        """(x at the period's end, joint NED at steps 1..n (n, 3), stuck at the next start)."""
        xx = np.array(x, dtype=float)
        mode0 = MODE_STICK if stick else MODE_SLIP
        nr = call_run_kernel(xx, make_run_settings(t0_s, self.dt / self.sub, self.n * self.sub,
                                                   mode0, self.ke_max, self.sub),
                        make_controller_inputs(u_deg, self.K, 0, 1, self.u_trim, self.r_ref,
                                               0.0, self.c_lim),
                        self.sens, self.arrays, self.w, self.out)
        if self.status[0] != 0 or nr != self.n + 1:
            raise DivergenceError(f"open-loop replay diverged in the period from "
                                  f"t = {t0_s:.3f} s (status {int(self.status[0])})")
        # stuck before the last step's breakaway test (made with the old command): the
        # kernel's final mode (docs/interfaces.md, "Continuing a run")
        stick_next = int(self.status[3]) == MODE_STICK
        rj = self.d_out.joint_ned_m[1:nr].copy()
        return xx, rj, bool(stick_next)

    def many(self, xs: np.ndarray, t0_s: float, stick: bool, us: np.ndarray
             ) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """:meth:`step` from every row of ``xs`` (B, nx) with the command ``us[b]`` (B, 4),
        in one compiled call: (end states (B, nx), joint NED at steps 1..n (B, n, 3), joint
        moment NED at steps 0..n-1 (B, n, 3))."""
        xx = np.array(xs, dtype=float, order="C")
        mode0 = MODE_STICK if stick else MODE_SLIP
        ctrl = make_controller_inputs(np.zeros(4), self.K, 0, 1, self.u_trim, self.r_ref, 0.0,
                                      self.c_lim)
        d, _, status, nr = call_run_many(
            xx, us, make_run_settings(t0_s, self.dt, self.n, mode0, self.ke_max, 1), ctrl,
            self.sens, self.arrays, self.w, self.out, self.n + 1)
        bad = np.flatnonzero((status[:, 0] != 0) | (nr != self.n + 1))
        if bad.size:
            raise DivergenceError(f"open-loop replay diverged in the period from "
                                  f"t = {t0_s:.3f} s (status {int(status[bad[0], 0])})")
        dv = DiagView(d)
        return xx, dv.joint_ned_m[:, 1:], dv.joint_moment_ned_Nm[:, :self.n]

    def holds(self) -> tuple[np.ndarray, np.ndarray]:
        """After :meth:`step`: the joint moment NED [N m] at steps 0..n-1 (n, 3) (the holding
        moment where stuck) and whether each step passed the breakaway test stuck (n,)."""
        m = self.n
        return (self.d_out.joint_moment_ned_Nm[:m].copy(),
                self.mode_out[:m] == MODE_STICK)


# ---------------------------------------------------------------- replay
@dataclass
class Replay:
    """The nonlinear plant under a command sequence: states at the control samples
    (n + 1, nx), the joint stuck at each period's start (n,), sample times (m,) and the ball
    joint NED (m, 3) at every integration step (m = n * steps per period + 1), the actuator
    rate the lag demanded at each step, unclipped [deg/s] (m - 1, 4; lagged only, else
    None), the joint-slip fraction of the steps, the joint moment at each step's start (the
    holding moment where stuck) and whether each step ran stuck."""

    x: np.ndarray
    stick: np.ndarray
    t_s: np.ndarray
    joint_ned_m: np.ndarray
    demanded_rate_deg_s: np.ndarray | None
    slip_fraction: float
    hold_ned_Nm: np.ndarray  # (n, steps per period, 3) joint moment at each step's start
    stuck: np.ndarray  # (n, steps per period) the step ran stuck


def replay(plant: PackedPlant, x0: np.ndarray, u_cmd_deg: np.ndarray, dt_s: float,
           period_s: float, stick_at_start: bool = True, _stepper: _Stepper | None = None,
           t0_s: float = 0.0, substeps: int = 1) -> Replay:
    """Run ``u_cmd_deg`` (n, 4), one command per control period (zero-order hold), in the
    nonlinear plant from ``x0`` at ``t0_s`` (the gust and receiver records' time; see the
    module docstring for the joint mode)."""
    n_ctrl = _steps_per_period(dt_s, period_s)
    u = np.asarray(u_cmd_deg, dtype=float)
    stp = _stepper or _Stepper(plant, dt_s, n_ctrl, substeps)
    n = u.shape[0]
    xs = np.zeros((n + 1, plant.layout.size))
    stick = np.zeros(n, dtype=bool)
    rj = np.zeros((n * n_ctrl + 1, 3))
    xs[0] = x0
    s = bool(stick_at_start)
    tau = plant.param("tau_s")
    rates = np.zeros((n * n_ctrl, 4)) if tau > 0.0 else None
    slips = 0
    hold = np.zeros((n, n_ctrl, 3))
    stuck = np.zeros((n, n_ctrl), dtype=bool)
    for k in range(n):
        stick[k] = s
        xe, r, s = stp.step(xs[k], t0_s + k * period_s, s, u[k])
        hold[k], stuck[k] = stp.holds()
        if k == 0:
            rj[0] = stp.d_out.joint_ned_m[0]
        rj[1 + k * n_ctrl:1 + (k + 1) * n_ctrl] = r
        slips += int(np.sum(stp.mode_out[:n_ctrl] == MODE_SLIP))
        if rates is not None:
            ua = stp.x_out[:n_ctrl, plant.layout.u_act]
            rates[k * n_ctrl:(k + 1) * n_ctrl] = (u[k] - ua) / tau
        xs[k + 1] = xe
    t = float(t0_s) + np.arange(n * n_ctrl + 1) * float(dt_s)
    return Replay(xs, stick, t, rj, rates, slips / max(1, n * n_ctrl), hold, stuck)


def stall_gain(metrics: list[float], tol: float, predicted_gap: float) -> float | None:
    """The relative gain of the last ``STALL_STEPS`` accepted steps if it is below
    ``STALL_FRACTION * tol`` while the linear model still predicts more than ``STALL_GAP *
    tol`` below the replayed metric (``predicted_gap``, relative): the optimiser has
    stalled. Else None. ``metrics``: the metric before the first step and after each
    accepted one."""
    if len(metrics) <= STALL_STEPS or not predicted_gap > STALL_GAP * tol:
        return None
    before = metrics[-1 - STALL_STEPS]
    gain = (before - metrics[-1]) / before if before > 0.0 else 0.0
    return gain if gain < STALL_FRACTION * tol else None


def _steps_per_period(dt_s: float, period_s: float) -> int:
    dt = check_positive("dt_s", dt_s, "s")
    per = check_positive("period_s", period_s, "s")
    n = int(round(per / dt))
    if n < 1 or abs(n * dt - per) > 1e-9:
        raise InputError("period_s", period_s, f"must be a multiple of dt_s = {dt}")
    return n


# ---------------------------------------------------------------- linearisation
def _linearise(stp: _Stepper, tg: _Tangent, rp: Replay, u: np.ndarray, period_s: float,
               travel: tuple[float, float]):
    """Per period k: A (n, ns, ns), B (n, ns, 4), output Jacobians of the joint east/down at
    steps 1..n_ctrl: C (n, n_ctrl, 2, ns), D (n, n_ctrl, 2, 4), and of the joint moment at
    steps 0..n_ctrl-1: Hx (n, n_ctrl, 3, ns), Hu (n, n_ctrl, 3, 4). Forward differences from
    the unperturbed period run in the same batch (the same discretisation as the perturbed
    ones); a command or actuator state at the top of the travel is perturbed downwards (the
    kernel clips there). The ns + 5 runs of a period go to the kernel in one batch
    (:meth:`_Stepper.many`); the tangent arithmetic runs over all periods at once."""
    n = u.shape[0]
    ns = tg.size
    m = stp.n
    lo, hi = travel
    h_x = tg.steps()
    h_u = 1e-5
    xk = rp.x[:n]
    hx = np.tile(h_x, (n, 1))  # signed steps (n, ns)
    if tg.lagged:
        a = xk[:, tg.layout.u_act]
        hx[:, tg.u_act] = np.where(hi - a >= h_x[tg.u_act], h_x[tg.u_act],
                                   -np.minimum(h_x[tg.u_act], np.maximum(a - lo, 0.0)))
    hu = np.where(hi - u >= h_u, h_u, -np.minimum(h_u, np.maximum(u - lo, 0.0)))  # (n, 4)
    eye = np.eye(ns)
    xp = tg.retract(xk, hx[:, :, None] * eye)  # (n, ns, nx)
    starts = np.concatenate([xk[:, None, :], xp, np.repeat(xk[:, None, :], 4, axis=1)],
                            axis=1)
    cmds = np.concatenate([np.repeat(u[:, None, :], 1 + ns, axis=1),
                           u[:, None, :] + hu[:, :, None] * np.eye(4)], axis=1)
    nb = 1 + ns + 4
    ends = np.empty_like(starts)
    outs = np.empty((n, nb, m, 2))
    hs = np.empty((n, nb, m, 3))
    every = max(1, n // 100)
    for k in range(n):
        if k % every == 0:
            progress.report("linearising (periods)", k, n)
        ends[k], rj, hs[k] = stp.many(starts[k], rp.t_s[0] + k * period_s, bool(rp.stick[k]),
                                      cmds[k])
        outs[k] = rj[:, :, 1:3]
    dx = tg.difference(ends[:, 0], ends[:, 1:])  # (n, ns + 4, ns) about the unperturbed end
    dy = outs[:, 1:] - outs[:, :1]
    dh = hs[:, 1:] - hs[:, :1]
    A = np.swapaxes(dx[:, :ns] / hx[:, :, None], 1, 2)
    C = np.moveaxis(dy[:, :ns] / hx[:, :, None, None], 1, -1)
    Hx = np.moveaxis(dh[:, :ns] / hx[:, :, None, None], 1, -1)
    B = np.swapaxes(dx[:, ns:] / hu[:, :, None], 1, 2)
    D = np.moveaxis(dy[:, ns:] / hu[:, :, None, None], 1, -1)
    Hu = np.moveaxis(dh[:, ns:] / hu[:, :, None, None], 1, -1)
    return A, B, C, D, Hx, Hu


# ---------------------------------------------------------------- the convex step
@dataclass
class _Lin:
    A: np.ndarray
    B: np.ndarray
    C: np.ndarray
    D: np.ndarray
    r: np.ndarray  # (n, n_ctrl, 2) the replayed error at steps 1..n_ctrl of each period
    window: np.ndarray  # (n, n_ctrl) bool: samples in the cost
    Hx: np.ndarray  # (n, n_ctrl, 3, ns) holding moment at steps 0..n_ctrl-1 of each period
    Hu: np.ndarray  # (n, n_ctrl, 3, 4)
    hold: np.ndarray  # (n, n_ctrl, 3) replayed joint moment [N m]
    stuck: np.ndarray  # (n, n_ctrl) stuck steps (the holding moment is constrained there)


def _output_rows(kk: np.ndarray, first_row: np.ndarray, Cx: np.ndarray, Cu: np.ndarray,
                 ns: int, n: int, sign: float):
    """COO entries of rows ``first_row[i] + a`` (a over the output components) that read
    ``sign * (Cx[i, a] . d_{k-1} + Cu[i, a] . du_k)`` for sample i in period ``kk[i]`` (no
    state term in period 0, d_0 = 0); z = [d_1..d_n, du_0..du_{n-1}]."""
    n_out = Cx.shape[1]
    rows_s = (first_row[:, None] + np.arange(n_out))  # (m, n_out)
    has_x = kk > 0
    rx = np.repeat(rows_s[has_x].ravel(), ns)
    cx = (((kk[has_x] - 1) * ns)[:, None, None] + np.zeros((1, n_out, 1), dtype=np.int64)
          + np.arange(ns)).ravel()
    vx = sign * Cx[has_x].ravel()
    ru = np.repeat(rows_s.ravel(), 4)
    cu = ((n * ns + 4 * kk)[:, None, None] + np.zeros((1, n_out, 1), dtype=np.int64)
          + np.arange(4)).ravel()
    vu = sign * Cu.ravel()
    return (np.concatenate([rx, ru]), np.concatenate([cx, cu]), np.concatenate([vx, vu]))


def _structure(lin: _Lin, ns: int):
    """Sparse output map: rows (2 per window sample) over z = [d_1..d_n, du_0..du_{n-1}]:
    e_pred = r + L z."""
    n, m = lin.window.shape
    nz = n * ns + 4 * n
    kk, jj = np.nonzero(lin.window)
    rows, cols, vals = _output_rows(kk, 2 * np.arange(kk.size), lin.C[kk, jj], lin.D[kk, jj],
                                    ns, n, 1.0)
    L = sp.csr_matrix((vals, (rows, cols)), shape=(2 * kk.size, nz))
    return L, lin.r[kk, jj].ravel()


def _dynamics_rows(lin: _Lin, ns: int) -> sp.csr_matrix:
    """d_{k+1} - A_k d_k - B_k du_k = 0 for k = 0..n-1 (d_0 = 0)."""
    n = lin.A.shape[0]
    nz = n * ns + 4 * n
    kk = np.arange(n)
    rows, cols, vals = _output_rows(kk, kk * ns, lin.A, lin.B, ns, n, -1.0)
    E = sp.csr_matrix((vals, (rows, cols)), shape=(n * ns, nz))
    return (sp.eye(n * ns, nz, format="csr") + E).tocsr()


def _hold_cones(lin: _Lin, ns: int, limit: float):
    """Second-order cones ``|M_h + Hx d_k + Hu du_k| <= limit + sigma_i`` at the stuck steps,
    ``sigma_i >= 0`` a penalised slack: rows of ``b - A z`` in Clarabel's form over the
    columns [d, du] (the slack's -1 in the first row of each cone is added by the caller),
    4 rows per step (the limit, then the three moment components)."""
    n, m = lin.stuck.shape
    nzx = n * ns + 4 * n
    kk, jj = np.nonzero(lin.stuck)
    cnt = kk.size
    rows, cols, vals = _output_rows(kk, 4 * np.arange(cnt) + 1, lin.Hx[kk, jj],
                                    lin.Hu[kk, jj], ns, n, -1.0)
    S = sp.csr_matrix((vals, (rows, cols)), shape=(4 * cnt, nzx))
    b = np.column_stack([np.full(cnt, float(limit)), lin.hold[kk, jj]]).ravel()
    return S, b, cnt


def _difference_operator(n: int) -> sp.csr_matrix:
    """(4 (n-1), 4 n): u_{k+1} - u_k per actuator."""
    if n < 2:
        return sp.csr_matrix((0, 4 * n))
    d = sp.diags([-np.ones(4 * (n - 1)), np.ones(4 * (n - 1))], [0, 4],
                 shape=(4 * (n - 1), 4 * n))
    return d.tocsr()


def _solve_step(lin: _Lin, ns: int, u: np.ndarray, act_u: np.ndarray | None,
                trust_deg: float, variant: str, smoothing: float, rate_bound_deg: float | None,
                scale: float, hold_limit_Nm: float | None, penalty: float,
                travel: tuple[float, float], *, tol_gap: float = STEP_TOL_GAP,
                refine: bool = False):
    """The convex subproblem (solved to the duality gap ``tol_gap``, KKT solves refined
    iteratively if ``refine``). Columns z = [d_1..d_n, du_0..du_{n-1}, (s: minimax),
    sigma (one slack per holding-moment cone), (e: minimax, the predicted errors e = r + L
    [d, du] as variables, so that each polygon row holds three entries instead of a dense
    row of L)]. Returns (du (n, 4), predicted errors (n_w, 2),
    predicted mean violation of the holding-moment limit [N m])."""
    import clarabel

    n = u.shape[0]
    nu = 4 * n
    nzx = n * ns + nu
    n_steps = lin.stuck.size
    L, r = _structure(lin, ns)
    nw = r.size // 2
    Dd = _difference_operator(n)
    ucat = u.ravel()
    Aeq = _dynamics_rows(lin, ns)
    # command bounds: travel and trust region (u stays inside the travel: lb, ub >= 0)
    sel_u = sp.hstack([sp.csr_matrix((nu, n * ns)), sp.eye(nu)]).tocsr()
    ub = np.maximum(np.minimum(travel[1] - ucat, trust_deg), 0.0)
    lb = np.maximum(np.minimum(ucat - travel[0], trust_deg), 0.0)
    ineq = [sel_u, -sel_u]
    bineq = [ub, lb]
    if rate_bound_deg is not None:
        # |u_k + du_k - (a_k + da_k)| <= tau rate_max (1 - margin); da_0 = 0
        rows, cols, vals = [], [], []
        ia = np.arange(ns - 4, ns)
        for k in range(n):
            for j in range(4):
                rr = 4 * k + j
                rows.append(rr)
                cols.append(n * ns + 4 * k + j)
                vals.append(1.0)
                if k > 0:
                    rows.append(rr)
                    cols.append((k - 1) * ns + ia[j])
                    vals.append(-1.0)
        R = sp.csr_matrix((vals, (rows, cols)), shape=(nu, nzx))
        gap = (ucat - act_u.ravel())
        rb = np.maximum(rate_bound_deg, np.abs(gap))  # the zero step stays feasible
        ineq += [R, -R]
        bineq += [rb - gap, rb + gap]
    Dfull = sp.hstack([sp.csr_matrix((Dd.shape[0], n * ns)), Dd]).tocsr()
    du_now = Dd @ ucat
    nchg = max(1, Dd.shape[0])
    P = (2.0 * smoothing / nchg) * (Dfull.T @ Dfull)
    q = (2.0 * smoothing / nchg) * (Dfull.T @ du_now)
    if variant == "rms":
        P = P + (2.0 / nw) * (L.T @ L)
        q = q + (2.0 / nw) * (L.T @ r)
        n_s = 0
    else:
        n_s = 1
        ang = 2.0 * np.pi * np.arange(N_POLYGON) / N_POLYGON
        nrm = np.column_stack([np.cos(ang), np.sin(ang)])  # (16, 2) outward normals
    n_e = 2 * nw if n_s else 0
    S = None
    n_soc = 0
    if hold_limit_Nm is not None:
        S, bs, n_soc = _hold_cones(lin, ns, hold_limit_Nm)

    def widen(M, extra=None):
        """M over [d, du] -> over all columns; ``extra`` (rows, n_s + n_soc + n_e)
        appended."""
        ex = sp.csr_matrix((M.shape[0], n_s + n_soc + n_e)) if extra is None else extra
        return sp.hstack([M, ex]).tocsr()

    Aeq_t = widen(Aeq)
    b_eq = np.zeros(Aeq_t.shape[0])
    G_rows = [widen(g) for g in ineq]
    h_rows = list(bineq)
    if n_s:
        # e - L [d, du] = r, then n_m . e_i - s <= 0 for every sample i and normal m
        Aeq_t = sp.vstack([Aeq_t, widen(-L, sp.hstack([sp.csr_matrix((n_e, n_s + n_soc)),
                                                       sp.eye(n_e)]))]).tocsr()
        b_eq = np.concatenate([b_eq, r])
        i_s = nzx
        i_e = nzx + n_s + n_soc
        rows = np.arange(N_POLYGON * nw)
        mm, ii = np.divmod(rows, nw)  # normal-major, as the rows were stacked before
        G = sp.csr_matrix((np.column_stack([-np.ones(rows.size), nrm[mm, 0], nrm[mm, 1]]
                                           ).ravel(),
                           (np.repeat(rows, 3),
                            np.column_stack([np.full(rows.size, i_s), i_e + 2 * ii,
                                             i_e + 2 * ii + 1]).ravel())),
                          shape=(rows.size, nzx + n_s + n_soc + n_e))
        G_rows.append(G)
        h_rows.append(np.zeros(rows.size))
    if n_soc:  # sigma >= 0
        G_rows.append(sp.hstack([sp.csr_matrix((n_soc, nzx + n_s)), -sp.eye(n_soc),
                                 sp.csr_matrix((n_soc, n_e))]).tocsr())
        h_rows.append(np.zeros(n_soc))
    G = sp.vstack(G_rows).tocsr()
    h = np.concatenate(h_rows)
    blocks = [Aeq_t, G]
    bvec = [b_eq, h]
    cones = [clarabel.ZeroConeT(Aeq_t.shape[0]), clarabel.NonnegativeConeT(G.shape[0])]
    if n_soc:
        sl = sp.csr_matrix((-np.ones(n_soc), (4 * np.arange(n_soc), np.arange(n_soc))),
                           shape=(4 * n_soc, n_soc))  # limit + sigma in each cone's head
        blocks.append(sp.hstack([S, sp.csr_matrix((4 * n_soc, n_s)), sl,
                                 sp.csr_matrix((4 * n_soc, n_e))]).tocsr())
        bvec.append(bs)
        cones += [clarabel.SecondOrderConeT(4)] * n_soc
    P = sp.block_diag([P, sp.csr_matrix((n_s + n_soc + n_e, n_s + n_soc + n_e))]).tocsc()
    q = np.concatenate([q, np.ones(n_s), np.full(n_soc, penalty / n_steps), np.zeros(n_e)])
    Aall = sp.vstack(blocks).tocsc()
    ball = np.concatenate(bvec)
    Pu = sp.triu(P / scale).tocsc()
    # static regularisation 1e-7 (Clarabel's default 1e-8 fails numerically on some lagged
    # steps without refinement, at no gain in speed elsewhere); a numerical failure: once
    # more, more regularised, refined and looser
    for reg, ref, gap in ((1e-7, refine, tol_gap), (1e-6, True, max(tol_gap, 1e-6))):
        st = clarabel.DefaultSettings()
        st.verbose = False
        st.max_iter = 200
        st.static_regularization_constant = reg
        st.iterative_refinement_enable = bool(ref)
        st.tol_gap_rel = st.tol_gap_abs = gap
        if reg >= 1e-6:
            st.tol_feas = 1e-7
        sol = clarabel.DefaultSolver(Pu, q / scale, Aall, ball, cones, st).solve()
        status = str(sol.status)
        if "Solved" in status:
            break
    else:
        raise RuntimeError(f"clarabel: {status}")
    z = np.asarray(sol.x)
    du = z[n * ns:nzx].reshape(n, 4)
    e_pred = (r + L @ z[:nzx]).reshape(-1, 2)
    viol = float(np.sum(np.maximum(z[nzx + n_s:nzx + n_s + n_soc], 0.0)) / n_steps) \
        if n_soc else 0.0
    return du, e_pred, viol


# ---------------------------------------------------------------- result and driver
@dataclass
class BoundResult:
    """Result of :func:`clairvoyant_bound`. Errors [m] over the samples with t >= window_s:
    ``predicted_*`` the linear model's value at the returned commands (made at the last
    linearisation), ``replay_*`` the nonlinear plant's. ``history`` one dict per iteration
    (trust region, predicted and replayed metric, accepted)."""

    variant: str
    u_cmd_deg: np.ndarray  # (n_periods, 4)
    t_s: np.ndarray  # (m,) sample times of the replay
    error_en_m: np.ndarray  # (m, 2) replayed e_E, e_D
    predicted_rms_error_after_5s_m: float
    predicted_max_error_after_5s_m: float
    replay_rms_error_after_5s_m: float
    replay_max_error_after_5s_m: float
    iterations: int
    solve_time_s: float
    converged: bool
    window_s: float
    max_demanded_rate_deg_s: float | None  # lagged: largest |u_cmd - u_act| / tau
    rate_limit_bound: bool  # the rate limit acted in the replay
    joint_slip_fraction: float
    max_holding_moment_Nm: float  # largest holding moment of the stuck joint in the replay
    replays: int  # nonlinear replays of candidate sequences
    history: list[dict] = field(default_factory=list)
    # the last linearisation: (the commands it was made about, A, B, C, D, Hx, Hu), for a
    # continuation on the same plant (``clairvoyant_bound(start=...)``)
    linearisation: tuple | None = field(default=None, repr=False, compare=False)

    def summary(self) -> dict:
        """JSON-ready numbers (no arrays)."""
        return {"variant": self.variant,
                "predicted_rms_error_after_5s_m": self.predicted_rms_error_after_5s_m,
                "predicted_max_error_after_5s_m": self.predicted_max_error_after_5s_m,
                "replay_rms_error_after_5s_m": self.replay_rms_error_after_5s_m,
                "replay_max_error_after_5s_m": self.replay_max_error_after_5s_m,
                "iterations": self.iterations, "solve_time_s": self.solve_time_s,
                "converged": self.converged, "window_s": self.window_s,
                "max_demanded_rate_deg_s": self.max_demanded_rate_deg_s,
                "rate_limit_bound": self.rate_limit_bound,
                "joint_slip_fraction": self.joint_slip_fraction,
                "max_holding_moment_Nm": self.max_holding_moment_Nm,
                "replays": self.replays, "history": self.history}


def plant_travel_deg(plant: PackedPlant) -> tuple[float, float]:
    """The strut travel (lo, hi) [deg] the commands live in: the plant's clip within holes
    12..1."""
    return (float(max(U_MIN_DEG, plant.param("u_min_deg"))),
            float(min(U_MAX_DEG, plant.param("u_max_deg"))))


def _metrics(err: np.ndarray) -> tuple[float, float]:
    mag = np.hypot(err[:, 0], err[:, 1])
    return float(np.sqrt(np.mean(mag**2))), float(mag.max())


def clairvoyant_bound(plant: PackedPlant, x0: np.ndarray, reference_ned_m, duration_s: float,
                      dt_s: float, period_s: float, u_init_deg, *, variant: str = "rms",
                      window_s: float = 5.0, max_iterations: int = 30, tol: float = 0.10,
                      smoothing: float | None = None, trust_deg: float = 5.0,
                      stick_at_start: bool = True, keep_stuck: bool = True,
                      penalty: float | None = None, t0_s: float = 0.0,
                      substeps: int = 1, start: BoundResult | None = None) -> BoundResult:
    """The best open-loop command sequence with perfect foresight (module docstring).

    Parameters
    ----------
    plant : PackedPlant
        The plant with its disturbances (gusts, receiver) packed; its actuator model sets
        the constraints (``ap``: travel, lag ``tau``, rate limit).
    x0 : ndarray
        Initial state at ``t0_s``.
    reference_ned_m : array_like (3,)
        The ball joint's reference position, tanker NED [m].
    duration_s, dt_s, period_s : float
        Run length from ``t0_s``, integration step and control period [s] (multiples of each
        other).
    u_init_deg : array_like (4,) or (n_periods, 4)
        First guess of the commands [deg] (clipped to the travel).
    variant : {"rms", "minimax"}
        Minimise the mean square (QP) or the max (polygon-norm LP) of |e| after ``window_s``.
    window_s : float
        Start of the cost window [s], on the records' clock (the paper's "within 5 s").
    max_iterations : int
        Replays of candidate steps at most.
    tol : float
        Replayed and predicted metric must agree to this fraction.
    smoothing : float, optional
        Weight of the mean squared command change: m^2/deg^2 (rms, default 1e-9) or m/deg^2
        (minimax, default 1e-7).
    trust_deg : float
        Initial trust region, max |change of a command| per iteration [deg].
    stick_at_start : bool
        The joint is stuck at ``t0_s``.
    t0_s : float
        Start time [s] on the gust and receiver records' clock (default 0: the run's start);
        e.g. a closed-loop run's state at t0_s, to ask what foresight could still do from
        there (``studies.station_keeping.committed_error``).
    substeps : int
        RK4 steps per ``dt_s`` (``scenarios.run.prepare``'s ``substeps``: a many-link hose
        needs several, dynamics.step_size).
    start : BoundResult, optional
        A result of this function on the same plant, initial state, run and options but the
        variant (e.g. the RMS variant whose commands start the minimax one): its last
        linearisation is reused for the first iteration when it was made about the starting
        commands (the same arrays the first iteration would compute, so the same result).

    Returns
    -------
    BoundResult
    """
    t_start = time.perf_counter()
    if variant not in VARIANTS:
        raise InputError("variant", variant, f"must be one of {', '.join(VARIANTS)}")
    n_ctrl = _steps_per_period(dt_s, period_s)
    dur = check_positive("duration_s", duration_s, "s")
    n = int(round(dur / period_s))
    if n < 1 or abs(n * period_s - dur) > 1e-9 * max(1.0, dur):
        raise InputError("duration_s", duration_s, f"must be a multiple of period_s = "
                         f"{period_s}")
    t_begin = float(t0_s)
    if not (math.isfinite(t_begin) and t_begin >= 0.0):
        raise InputError("t0_s", t0_s, "must be a finite time >= 0 s")
    if not t_begin <= float(window_s) < t_begin + dur:
        raise InputError("window_s", window_s,
                         f"must be within [t0_s = {t_begin}, t0_s + duration_s = "
                         f"{t_begin + dur})")
    check_positive("tol", tol)
    check_positive("trust_deg", trust_deg, "deg")
    if int(max_iterations) < 1:
        raise InputError("max_iterations", max_iterations, "must be >= 1")
    ref = np.asarray(reference_ned_m, dtype=float).reshape(-1)
    if ref.size != 3 or not np.all(np.isfinite(ref)):
        raise InputError("reference_ned_m", reference_ned_m, "must be 3 finite numbers [m]")
    x0 = np.asarray(x0, dtype=float).reshape(-1)
    if x0.size != plant.layout.size or not np.all(np.isfinite(x0)):
        raise InputError("x0", x0.size, f"state must have {plant.layout.size} finite entries")
    u0 = np.asarray(u_init_deg, dtype=float)
    if u0.shape == (4,):
        u0 = np.tile(u0, (n, 1))
    if u0.shape != (n, 4) or not np.all(np.isfinite(u0)):
        raise InputError("u_init_deg", u0.shape, f"must be (4,) or ({n}, 4) finite angles")
    if smoothing is None:
        smoothing = 1e-9 if variant == "rms" else 1e-7
    if smoothing < 0.0:
        raise InputError("smoothing", smoothing, "must be >= 0")
    umin, umax = plant_travel_deg(plant)
    u = np.clip(u0, umin, umax)
    tau = plant.param("tau_s")
    rate_max = plant.param("rate_limit_deg_s")
    lagged = tau > 0.0
    rate_bound = tau * rate_max * (1.0 - RATE_MARGIN) if lagged and math.isfinite(
        rate_max) else None
    # the stuck joint (stick-slip plant): optimise on the same plant with the joint held
    # stuck (no breakaway: a smooth plant) and keep its holding moment below M_s; such a
    # sequence never breaks the joint away in the real plant, where it is then replayed
    hold_limit = None
    m_static = plant.param("static_limit_Nm")
    opt_plant = plant
    if keep_stuck and int(plant.param("friction_code")) == 2 and stick_at_start:
        hold_limit = m_static * (1.0 - HOLD_MARGIN)
        opt_plant = plant.with_params(static_limit_Nm=1e300)
    if penalty is None:
        penalty = 1.0
    tg = _Tangent(plant.layout, lagged)
    stp = _Stepper(opt_plant, dt_s, n_ctrl, check_int("substeps", substeps, 1))

    t_grid = t_begin + np.arange(n * n_ctrl + 1) * float(dt_s)
    in_win = t_grid >= float(window_s) - 1e-9
    win = in_win[1:].reshape(n, n_ctrl)

    def evaluate(uu, pl=opt_plant, st=stp):
        rp = replay(pl, x0, uu, dt_s, period_s, stick_at_start, st, t_begin)
        err = rp.joint_ned_m[:, 1:3] - ref[1:3]
        rms, mx = _metrics(err[in_win])
        v = 0.0
        if hold_limit is not None:
            v = float(np.mean(np.maximum(np.linalg.norm(rp.hold_ned_Nm, axis=-1)
                                         - hold_limit, 0.0)))
        return rp, err, rms, mx, v

    def merit(rms, mx, v):
        return (rms**2 if variant == "rms" else mx) + penalty * v

    rp, err, rms, mx, viol = evaluate(u)
    phi = merit(rms, mx, viol)
    history: list[dict] = []
    pred_rms, pred_mx = rms, mx
    converged = False
    trust = float(trust_deg)
    it = 0
    last_lin = None
    full = umax - umin
    replays = 1
    progress_of = [rms if variant == "rms" else mx]  # the metric after each accepted step
    while it < int(max_iterations):
        progress.report(f"{variant} iterations (at most)", it, int(max_iterations))
        it += 1
        if it == 1 and start is not None and start.linearisation is not None and \
                np.array_equal(start.linearisation[0], u):
            A, B, C, D, Hx, Hu = start.linearisation[1:]
        else:
            A, B, C, D, Hx, Hu = _linearise(stp, tg, rp, u, period_s, (umin, umax))
        last_lin = (u.copy(), A, B, C, D, Hx, Hu)
        lin = _Lin(A, B, C, D, err[1:].reshape(n, n_ctrl, 2), win, Hx, Hu, rp.hold_ned_Nm,
                   rp.stuck)
        act = rp.x[:n, plant.layout.u_act] if lagged else None

        def solve(tr, lin=lin, act=act, u=u, phi=phi):
            du, e_pred, v = _solve_step(lin, tg.size, u, act, tr, variant, smoothing,
                                        rate_bound, max(phi, 1e-12), hold_limit, penalty,
                                        (umin, umax))
            return du, _metrics(e_pred), v

        steps: dict[float, tuple] = {}  # trust region -> its step (each solved once)

        def step_for(tr, steps=steps, solve=solve):
            if tr not in steps:
                steps[tr] = solve(tr)
            return steps[tr]

        def metric_of(p):
            return p[1][0] if variant == "rms" else p[1][1]

        # the linear model's free optimum about the current trajectory (the convergence
        # test): the trust-region step when the trust region does not cut it; solved on its
        # own only when the cut step leaves the test open (the free optimum is at least as
        # good, so a cut step still short of the tolerance means: not converged)
        m_cur = rms if variant == "rms" else mx
        free = None
        try:
            if trust < full:
                t_step = step_for(trust)
                if float(np.abs(t_step[0]).max()) < 0.999 * trust:
                    free = t_step
                elif abs(m_cur - metric_of(t_step)) <= tol * m_cur:
                    free = step_for(full)
            else:
                free = step_for(full)
        except RuntimeError as exc:  # no such step this time: trust-region steps only
            history.append({"iteration": it, "note": str(exc)})
        if free is None and trust < full and trust in steps:
            shown = steps[trust]
        else:
            shown = free
        p_show = shown[1] if shown is not None else (math.nan, math.nan)
        pred_rms, pred_mx = p_show
        rec = {"iteration": it, "replay_rms_m": rms, "replay_max_m": mx,
               "hold_violation_Nm": viol, "predicted_rms_m": p_show[0],
               "predicted_max_m": p_show[1],
               "predicted_step": "free" if shown is free else "trust region",
               "trust_deg": trust}
        # feasible: no breakaway in the real plant (every holding moment below M_s)
        feasible = hold_limit is None or float(np.linalg.norm(rp.hold_ned_Nm, axis=-1).max()
                                               ) < m_static
        if free is not None and feasible and abs(m_cur - metric_of(free)) <= tol * m_cur:
            converged = True
            rec["accepted"] = True
            history.append(rec)
            break
        # a step: the free one if inside the trust region, else the trust-region step
        accepted = False
        while trust > 1e-4:
            if free is not None and float(np.abs(free[0]).max()) <= trust:
                du, (p_rms, p_mx), p_v = free
            else:
                try:
                    du, (p_rms, p_mx), p_v = step_for(trust)
                except RuntimeError:
                    trust *= 0.25
                    continue
            phi_pred = merit(p_rms, p_mx, p_v)
            u_new = np.clip(u + du, umin, umax)
            replays += 1
            try:
                cand = evaluate(u_new)
                phi_new = merit(*cand[2:])
            except DivergenceError:
                phi_new = math.inf
            red_pred = phi - phi_pred
            ratio = (phi - phi_new) / red_pred if red_pred > 0.0 else -math.inf
            cut = float(np.abs(du).max()) >= 0.999 * trust
            if phi_new < phi and ratio > 0.1:
                accepted = True
                u, phi = u_new, phi_new
                rp, err, rms, mx, viol = cand
                if ratio > 0.75 and cut:
                    trust = min(2.0 * trust, full)
                elif ratio < 0.25:
                    trust *= 0.5
                break
            trust = 0.25 * float(np.abs(du).max())
        rec.update({"accepted": accepted, "replays": replays})
        history.append(rec)
        if not accepted:
            break
        progress_of.append(rms if variant == "rms" else mx)
        m_pred = p_show[0] if variant == "rms" else p_show[1]
        gain = stall_gain(progress_of, tol, (m_cur - m_pred) / m_cur if m_cur > 0.0 else 0.0)
        if gain is not None:
            rec["note"] = (f"stalled: the last {STALL_STEPS} accepted steps improved the "
                           f"metric by {gain:.2%}")
            break
    # the result in the real plant (identical to the optimised one if the joint stayed stuck)
    rp_true = replay(plant, x0, u, dt_s, period_s, stick_at_start, t0_s=t_begin,
                     substeps=substeps)
    err = rp_true.joint_ned_m[:, 1:3] - ref[1:3]
    rms, mx = _metrics(err[in_win])
    rates = None if rp_true.demanded_rate_deg_s is None else float(
        np.abs(rp_true.demanded_rate_deg_s).max())
    bound = bool(rates is not None and rates > rate_max * (1.0 + 1e-9))
    hold_max = float(np.linalg.norm(rp_true.hold_ned_Nm, axis=-1)[rp_true.stuck].max()) \
        if rp_true.stuck.any() else 0.0
    return BoundResult(variant, u, t_grid, err, pred_rms, pred_mx, rms, mx, it,
                       time.perf_counter() - t_start, converged, float(window_s), rates, bound,
                       rp_true.slip_fraction, hold_max, replays, history,
                       linearisation=last_lin)


__all__ = ["clairvoyant_bound", "BoundResult", "replay", "Replay", "VARIANTS", "stall_gain",
           "plant_travel_deg"]
