"""Verification of the clairvoyant bound (control.bound):

- the replay (one control period per kernel call, the joint mode carried) reproduces the
  continuous run of ``integrate.run`` exactly, including a stick-slip episode, and equals a
  loop of ``integrate.run`` calls bit for bit;
- the convex step is the right optimum: on a tiny linear problem the sparse QP's step matches
  a dense bounded least-squares solution, the minimax LP's value matches ``linprog``;
- on a short worst-case run the replayed error agrees with the linear prediction within the
  10 % tolerance, and the open-loop bound is no worse than the paper's causal LQR on the same
  seed (no causal controller can beat perfect foresight by more than the replay tolerance);
- the full 20 s run (slow).
"""

from __future__ import annotations

import numpy as np
import pytest
from scipy.optimize import linprog, lsq_linear

from paradrogue.control import bound
from paradrogue.dynamics import integrate
from paradrogue.dynamics.friction import MODE_STICK
from paradrogue.scenarios.run import prepare, resolve_scenario, run_scenario

TOL = 0.10  # the bound's replay tolerance: replayed and predicted error within 10 %


@pytest.fixture(scope="module")
def worst_open():
    return prepare(resolve_scenario("worst-case"), 1, control=False)


@pytest.fixture(scope="module")
def lqr_seed1():
    res, _ = run_scenario(resolve_scenario("worst-case"), 1)
    return res


def test_replay_equals_continuous_run(worst_open):
    """Constant commands for 20 s (the uncontrolled worst case breaks the joint away near
    15.9 s): per-period replay and one continuous run agree to rounding."""
    p = worst_open
    raw = integrate.run(p.plant, p.x0, 20.0, 0.025, u_open_deg=p.u_deg)
    assert raw.mode.max() == 1  # the premise: a slip episode is included
    rp = bound.replay(p.plant, p.x0, np.tile(p.u_deg, (200, 1)), 0.025, 0.1)
    np.testing.assert_allclose(rp.joint_ned_m, raw.diag[:, 19:22], rtol=0, atol=1e-11)
    np.testing.assert_allclose(rp.x[-1], raw.x[-1], rtol=0, atol=1e-11)


def test_replay_equals_integrate_run_loop(worst_open):
    """Varying commands: the preallocated kernel calls equal ``integrate.run`` one period at a
    time (t0_s, the state and the joint mode carried: stuck if stuck before the last step's
    breakaway test) bit for bit."""
    p = worst_open
    rng = np.random.default_rng(7)
    u = np.clip(p.u_deg + np.cumsum(rng.normal(0.0, 1.5, (40, 4)), axis=0), 23.0, 50.03)
    rp = bound.replay(p.plant, p.x0, u, 0.025, 0.1)
    x, stick = p.x0.copy(), True
    joint = []
    for k in range(40):
        r = integrate.run(p.plant, x, 0.1, 0.025, u_open_deg=u[k], stick_at_start=stick,
                          t0_s=0.1 * k)
        joint.append(r.diag[:-1, 19:22])
        x = r.x[-1].copy()
        stick = bool(r.mode[-2] == MODE_STICK or r.mode[-1] == MODE_STICK)
    joint.append(r.diag[-1:, 19:22])
    assert np.array_equal(np.vstack(joint), rp.joint_ned_m)
    assert np.array_equal(x, rp.x[-1])


def test_replay_from_a_later_start_is_the_tail(worst_open):
    """``t0_s``: a replay started at t0 from the state a replay from 0 had there (and its
    joint mode) is that replay's tail, to rounding (its times are t0 + j T instead of
    (k + j) T): the gust and receiver records are read on the same clock (the premise of
    studies.station_keeping.committed_error)."""
    p = worst_open
    rng = np.random.default_rng(11)
    u = np.clip(p.u_deg + np.cumsum(rng.normal(0.0, 1.5, (60, 4)), axis=0), 23.0, 50.03)
    full = bound.replay(p.plant, p.x0, u, 0.025, 0.1)
    k = 23  # t0 = 2.3 s
    tail = bound.replay(p.plant, full.x[k], u[k:], 0.025, 0.1, bool(full.stick[k]),
                        t0_s=0.1 * k)
    np.testing.assert_allclose(tail.x, full.x[k:], rtol=0, atol=1e-10)
    np.testing.assert_allclose(tail.joint_ned_m, full.joint_ned_m[4 * k:], rtol=0, atol=1e-11)
    np.testing.assert_allclose(tail.t_s, full.t_s[4 * k:], rtol=0, atol=1e-12)
    # the clock matters: the same state and commands read at t = 0 differ (other gusts)
    wrong = bound.replay(p.plant, full.x[k], u[k:], 0.025, 0.1, bool(full.stick[k]))
    assert np.abs(wrong.joint_ned_m - full.joint_ned_m[4 * k:]).max() > 1e-4


def _tiny_linear(n=6, m=2, ns=3, seed=0):
    rng = np.random.default_rng(seed)
    A = np.zeros((n, ns, ns))
    for k in range(n):
        q, _ = np.linalg.qr(rng.standard_normal((ns, ns)))
        A[k] = 0.9 * q
    B = rng.standard_normal((n, ns, 4))
    C = rng.standard_normal((n, m, 2, ns))
    D = 0.1 * rng.standard_normal((n, m, 2, 4))
    r = rng.standard_normal((n, m, 2))
    win = np.ones((n, m), dtype=bool)
    win[0] = False
    z3 = np.zeros((n, m, 3, ns))
    lin = bound._Lin(A, B, C, D, r, win, z3, np.zeros((n, m, 3, 4)), np.zeros((n, m, 3)),
                     np.zeros((n, m), dtype=bool))
    # dense condensed map: outputs in the window (2 per sample) from du (4 n)
    G = []
    rr = []
    for k in range(n):
        # d_k = sum_{i<k} Phi(k, i+1) B_i du_i
        S = np.zeros((ns, 4 * n))
        for i in range(k):
            T = B[i].copy()
            for j in range(i + 1, k):
                T = A[j] @ T
            S[:, 4 * i:4 * i + 4] = T
        for j in range(m):
            if not win[k, j]:
                continue
            row = C[k, j] @ S
            row[:, 4 * k:4 * k + 4] += D[k, j]
            G.append(row)
            rr.append(r[k, j])
    return lin, np.vstack(G), np.concatenate(rr)


def test_qp_step_matches_dense_least_squares():
    """Sparse QP (states as variables, dynamics as equalities) vs the condensed dense bounded
    least-squares problem: the same step (trust region 0.5 deg active)."""
    n, ns = 6, 3
    lin, G, r = _tiny_linear(n=n, ns=ns)
    u = np.full((n, 4), 36.0)
    lam, trust = 1e-2, 0.5
    du, e_pred, _ = bound._solve_step(lin, ns, u, None, trust, "rms", lam, None, 1.0, None,
                                      1.0, (23.0, 50.03), tol_gap=1e-8, refine=True)
    nw = r.size // 2
    Dd = bound._difference_operator(n).toarray()
    nchg = Dd.shape[0]
    M = np.vstack([G / np.sqrt(nw), np.sqrt(lam / nchg) * Dd])
    b = np.concatenate([-r / np.sqrt(nw), -np.sqrt(lam / nchg) * Dd @ u.ravel()])
    ref = lsq_linear(M, b, bounds=(-trust, trust), tol=1e-12, lsmr_tol="auto").x
    assert np.any(np.abs(ref) > 0.99 * trust)  # the trust region is active
    # interior-point accuracy (relative gap 1e-8): steps of 0.5 deg agree to 1e-5 deg, the
    # objective to 1e-7
    np.testing.assert_allclose(du.ravel(), ref, atol=1e-5)
    np.testing.assert_allclose(e_pred.ravel(), r + G @ ref, atol=1e-5)

    def obj(d):
        return float(np.sum((M @ d - b) ** 2))

    assert obj(du.ravel()) == pytest.approx(obj(ref), rel=1e-7)
    # the bound's own accuracy (bound.STEP_TOL_GAP, no refinement): the same step within
    # 1e-3 deg, the objective within 1e-5
    du_b, _, _ = bound._solve_step(lin, ns, u, None, trust, "rms", lam, None, 1.0, None, 1.0,
                                   (23.0, 50.03))
    np.testing.assert_allclose(du_b.ravel(), ref, atol=1e-3)
    assert obj(du_b.ravel()) == pytest.approx(obj(ref), rel=1e-5)


def test_minimax_step_matches_linprog():
    """The polygon minimax LP (no smoothing): its optimal polygon norm equals linprog's."""
    n, ns = 6, 3
    lin, G, r = _tiny_linear(n=n, ns=ns, seed=1)
    u = np.full((n, 4), 36.0)
    trust = 0.3
    du, e_pred, _ = bound._solve_step(lin, ns, u, None, trust, "minimax", 0.0, None, 1.0,
                                      None, 1.0, (23.0, 50.03))
    ang = 2 * np.pi * np.arange(16) / 16
    nrm = np.column_stack([np.cos(ang), np.sin(ang)])
    pnorm = (e_pred @ nrm.T).max()
    Ge, Gd, re, rd = G[0::2], G[1::2], r[0::2], r[1::2]
    A_ub = np.vstack([np.hstack([c * Ge + s * Gd, -np.ones((Ge.shape[0], 1))]) for c, s in nrm])
    b_ub = np.concatenate([-(c * re + s * rd) for c, s in nrm])
    cost = np.zeros(4 * n + 1)
    cost[-1] = 1.0
    lp = linprog(cost, A_ub=A_ub, b_ub=b_ub, bounds=[(-trust, trust)] * (4 * n) + [(None, None)])
    assert lp.status == 0
    assert pnorm == pytest.approx(lp.fun, rel=1e-6, abs=1e-8)
    # the 2-norm max is within the polygon's 2 % of the polygon norm
    emax = np.hypot(e_pred[:, 0], e_pred[:, 1]).max()
    assert pnorm - 1e-9 <= emax <= pnorm / np.cos(np.pi / 16) + 1e-9


def _window_metrics(t, e_en, lo, hi):
    sel = (t >= lo - 1e-9) & (t <= hi + 1e-9)
    mag = np.hypot(e_en[sel, 0], e_en[sel, 1])
    return float(np.sqrt(np.mean(mag**2))), float(mag.max())


def test_short_run_replay_agrees_and_beats_lqr(worst_open, lqr_seed1):
    """Worst case, seed 1, 8 s (cost window 5-8 s): both variants converge, the replayed
    error agrees with the linear prediction within 10 %, the joint stays stuck, and neither
    is worse than the paper's LQR (closed loop, same seed, same window) - the LQR is causal,
    the reference has perfect foresight."""
    p = worst_open
    r = bound.clairvoyant_bound(p.plant, p.x0, p.reference_ned_m, 8.0, 0.025, 0.1,
                                p.u_trim_deg, variant="rms")
    assert r.converged
    assert abs(r.replay_rms_error_after_5s_m - r.predicted_rms_error_after_5s_m) \
        <= TOL * r.replay_rms_error_after_5s_m
    assert r.joint_slip_fraction == 0.0
    m = bound.clairvoyant_bound(p.plant, p.x0, p.reference_ned_m, 8.0, 0.025, 0.1,
                                r.u_cmd_deg, variant="minimax")
    assert m.converged
    assert abs(m.replay_max_error_after_5s_m - m.predicted_max_error_after_5s_m) \
        <= TOL * m.replay_max_error_after_5s_m
    res = lqr_seed1
    e_lqr = np.column_stack([res["error_e_m"], res["error_d_m"]])
    lqr_rms, lqr_max = _window_metrics(res.t_s, e_lqr, 5.0, 8.0)
    print(f"\n8 s, seed 1: bound RMS {r.replay_rms_error_after_5s_m:.4f} m (predicted "
          f"{r.predicted_rms_error_after_5s_m:.4f}), minimax max "
          f"{m.replay_max_error_after_5s_m:.4f} m (predicted "
          f"{m.predicted_max_error_after_5s_m:.4f}); LQR RMS {lqr_rms:.4f}, max {lqr_max:.4f}")
    assert r.replay_rms_error_after_5s_m <= (1 + TOL) * lqr_rms
    assert m.replay_max_error_after_5s_m <= (1 + TOL) * lqr_max
    # the replayed error is the plant's: the metric recomputed from the returned commands
    rp = bound.replay(p.plant, p.x0, r.u_cmd_deg, 0.025, 0.1)
    e = rp.joint_ned_m[:, 1:3] - p.reference_ned_m[1:3]
    assert _window_metrics(rp.t_s, e, 5.0, 8.0)[0] == pytest.approx(
        r.replay_rms_error_after_5s_m, rel=1e-12)


@pytest.mark.slow
def test_full_run_seed1(lqr_seed1):
    """Worst case, seed 1, the full 20 s (both variants, via the scenario wrapper): converged,
    within a minute each, agreement within 10 %, no worse than the LQR (max after 5 s and RMS
    after 5 s)."""
    from paradrogue.studies.bound import bound_summary
    from paradrogue.studies.closed_loop import metrics

    s = bound_summary(resolve_scenario("worst-case"), 1)
    r, m = s["variants"]["rms"], s["variants"]["minimax"]
    print(f"\n20 s, seed 1: {s['rms_error_after_5s_m']:.4f} m RMS (predicted "
          f"{s['predicted_rms_error_after_5s_m']:.4f}), max {s['max_error_after_5s_m']:.4f} m; "
          f"{s['iterations']} iterations, {s['solve_time_s']:.1f} s")
    assert s["converged"]
    assert r["solve_time_s"] < 60.0 and m["solve_time_s"] < 60.0
    assert abs(r["replay_rms_error_after_5s_m"] - r["predicted_rms_error_after_5s_m"]) \
        <= TOL * r["replay_rms_error_after_5s_m"]
    lqr = metrics(lqr_seed1)
    e_lqr = np.column_stack([lqr_seed1["error_e_m"], lqr_seed1["error_d_m"]])
    lqr_rms, _ = _window_metrics(lqr_seed1.t_s, e_lqr, 5.0, 20.0)
    assert s["rms_error_after_5s_m"] <= (1 + TOL) * lqr_rms
    assert s["max_error_after_5s_m"] <= (1 + TOL) * lqr["max_error_after_5s_m"]


@pytest.mark.parametrize("hose", [{}, {"links": 2, "axial_stiffness_N": 2.5e6}],
                         ids=["rigid", "elastic"])
def test_jacobian_at_the_travel_limits(hose):
    """Commands and actuator states on the travel limits (where the kernel clips): the
    finite differences stay inside the travel, so the lag's rows of B and A are the first-order
    lag's exact discrete gains 1 - exp(-T/tau) and exp(-T/tau) (up to RK4's error). Also with
    an elastic hose, whose stretch states follow the actuators in x (8 N + 11): the actuator
    coordinates must be read and perturbed by the layout's names, not as x's last four."""
    sc = resolve_scenario("bandwidth-10")
    if hose:
        sc = sc.with_changes({"hose": hose})
    p = prepare(sc, 1, control=False)
    tau = float(p.plant.ap[0])
    u = np.tile([23.0, 50.03, 23.0, 50.03], (3, 1))
    x0 = p.x0.copy()
    # two actuators on the limits too, two 1-1.5 deg inside (below the rate limit's reach)
    x0[p.plant.layout.u_act] = [23.0, 50.03, 24.5, 49.0]
    stp = bound._Stepper(p.plant, 0.025, 4)
    rp = bound.replay(p.plant, x0, u, 0.025, 0.1, True, stp)
    tg = bound._Tangent(p.plant.layout, True)
    A, B, *_ = bound._linearise(stp, tg, rp, u, 0.1, (23.0, 50.03))
    g = np.exp(-0.1 / tau)
    for k in range(3):
        np.testing.assert_allclose(np.diag(B[k, tg.u_act, :]), 1.0 - g, atol=1e-6)
        np.testing.assert_allclose(np.diag(A[k, tg.u_act, tg.u_act]), g, atol=1e-6)


def _no_causal_controller_beats_the_bound(seed):
    """The bound is the best any command sequence does with the whole record known: no causal
    design (paper LQR, hose LQR, lqr-ff, MPC) may beat its RMS after 5 s on the same seed by
    more than the replay tolerance (10 %); if one did, the reference would not be optimal.
    Worst case, the full 20 s, one seed here (seeds 1-6 and every case in the report and in
    benchmarks/control.py, which print the per-seed gaps)."""
    import paradrogue as pdg
    from paradrogue.scenarios.overrides import with_design
    from paradrogue.studies.bound import bound_summary

    sc = pdg.load_scenario("worst-case")
    b = bound_summary(sc, seed, minimax=False)
    assert b["converged"]
    for design in ("lqr-paper", "lqr-hose", "lqr-ff", "mpc"):
        m = pdg.simulate(with_design(sc, design), seed=seed).metrics
        print(f"\nseed {seed}: {design} RMS {m['rms_error_after_5s_m']:.4f} m, bound "
              f"{b['rms_error_after_5s_m']:.4f} m")
        assert m["rms_error_after_5s_m"] >= (1 - TOL) * b["rms_error_after_5s_m"]


def test_no_causal_controller_beats_the_bound():
    _no_causal_controller_beats_the_bound(1)


@pytest.mark.slow
@pytest.mark.parametrize("seed", [2, 3, 4, 5, 6])
def test_no_causal_controller_beats_the_bound_more_seeds(seed):
    _no_causal_controller_beats_the_bound(seed)


def test_stall_rule_on_metric_sequences():
    """Verifies the stall rule's arithmetic: stalled exactly when the last five accepted
    steps gained less than a tenth of tol together while the prediction lies more than
    2 tol below the replay; never before five steps, never with the prediction close."""
    k, f = bound.STALL_STEPS, bound.STALL_FRACTION
    far = 0.5  # the linear model predicts half the replayed metric
    assert bound.stall_gain([1.0] * k, 0.1, far) is None  # too few steps to say
    slow = [1.0] + [1.0 - 0.001 * i for i in range(1, k + 1)]  # 0.5 % over five steps
    assert bound.stall_gain(slow, 0.1, far) == pytest.approx(0.005)
    assert bound.stall_gain(slow, 0.1, 0.15) is None  # prediction within 2 tol: go on
    assert bound.stall_gain(slow, 0.1, float("nan")) is None  # no prediction this time
    assert bound.stall_gain(slow, 0.02, far) is None  # 0.5 % is not below 0.2 %
    fast = [1.0, 0.5, 0.4, 0.35, 0.34, 0.339]
    assert bound.stall_gain(fast, 0.1, far) is None
    edge = [1.0] * k + [1.0 - f * 0.1]  # exactly the threshold: not stalled
    assert bound.stall_gain(edge, 0.1, far) is None


@pytest.mark.slow
def test_a_stalled_optimisation_stops_and_says_so():
    """Verifies the stall rule on a plant whose nonlinearity keeps every step from its
    prediction (the worst case at 300 KIAS and 20,000 ft, seed 1, 20 s: the linear model
    predicts about 1 mm RMS, the replays creep near 1.8 mm): the optimiser stops before
    max_iterations, not converged, its last history entry saying so, once five accepted
    steps gained less than 1 % together with the prediction far below, and not before; the
    result is the last iterate's, replayed."""
    from paradrogue.studies.flight_envelope import _base

    sc = _base(300.0, 20000.0)
    p = prepare(sc, 1, control=False)
    r = bound.clairvoyant_bound(p.plant, p.x0, p.reference_ned_m, 20.0, 0.025, 0.1,
                                p.u_trim_deg, variant="rms", max_iterations=30)
    assert not r.converged
    assert r.iterations < 30
    assert r.history[-1]["accepted"] and "stalled" in r.history[-1]["note"]
    # the metric before the first step and after each accepted one
    after = [h["replay_rms_m"] for h in r.history] + [r.replay_rms_error_after_5s_m]
    gap = [(h["replay_rms_m"] - h["predicted_rms_m"]) / h["replay_rms_m"] for h in r.history]
    assert bound.stall_gain(after, 0.10, gap[-1]) is not None
    assert all(bound.stall_gain(after[:j + 2], 0.10, gap[j]) is None
               for j in range(len(r.history) - 1))
    rp = bound.replay(p.plant, p.x0, r.u_cmd_deg, 0.025, 0.1)
    e = rp.joint_ned_m[:, 1:3] - p.reference_ned_m[1:3]
    assert _window_metrics(rp.t_s, e, 5.0, 20.0)[0] == pytest.approx(
        r.replay_rms_error_after_5s_m, rel=1e-12)
