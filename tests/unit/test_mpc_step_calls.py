"""The MPC step's direct calls (control/mpc.py: ``_solve_small``, ``_OsqpCalls``) are the
public calls' arithmetic: bit-identical results, and the public path where the direct one
cannot be taken."""

from __future__ import annotations

import numpy as np
import pytest
import scipy.sparse as sp

from paradrogue.control import mpc


@pytest.mark.filterwarnings("ignore:invalid value encountered:RuntimeWarning")
def test_small_solve_is_numpys_bit_for_bit():
    """Verifies: 2,000 random 2x2 systems solve to the same bits as np.linalg.solve, and a
    singular matrix still raises numpy's LinAlgError."""
    rng = np.random.default_rng(7)
    for _ in range(2000):
        a = rng.normal(size=(2, 2)) * 10.0 ** rng.uniform(-3, 3)
        b = rng.normal(size=2)
        assert np.array_equal(mpc._solve_small(a, b), np.linalg.solve(a, b))
    with pytest.raises(np.linalg.LinAlgError):
        mpc._solve_small(np.ones((2, 2)), np.ones(2))


def _qp(seed: int):
    import osqp

    rng = np.random.default_rng(seed)
    n, m = 6, 9
    M = rng.normal(size=(n, n))
    P = sp.csc_matrix(np.triu(M @ M.T + np.eye(n)))
    A = sp.csc_matrix(rng.normal(size=(m, n)))
    s = osqp.OSQP()
    s.setup(P=P, q=np.zeros(n), A=A, l=-np.ones(m), u=np.ones(m), **mpc.OSQP_SETTINGS)
    return s, rng


@pytest.mark.parametrize("infinite_bound", [False, True])
def test_direct_osqp_calls_equal_the_public_ones(infinite_bound):
    """Verifies: five updated, warm-started solves through ``_OsqpCalls`` give the status,
    iterations, primal and dual solutions of the same solves through ``osqp.OSQP``'s public
    methods, bit for bit; with an infinite bound the public update (which clips it) is
    used."""
    s_fast, rng = _qp(3)
    s_pub, _ = _qp(3)
    calls = mpc._OsqpCalls(s_fast)
    assert calls._ext is not None
    warm = None
    for _ in range(5):
        q = rng.normal(size=6)
        lo, hi = -rng.uniform(0.1, 2.0, 9), rng.uniform(0.1, 2.0, 9)
        if infinite_bound:
            hi[0] = np.inf
        calls.update(q, lo, hi)
        s_pub.update(q=q, l=lo, u=hi)
        if warm is not None:
            calls.warm_start(*warm)
            s_pub.warm_start(x=warm[0], y=warm[1])
        st, it, x, y = calls.solve()
        r = s_pub.solve(raise_error=False)
        assert (st, it) == (r.info.status_val, r.info.iter)
        assert np.array_equal(x, r.x) and np.array_equal(y, r.y)
        warm = (x.copy(), y.copy())


def test_mpc_run_equals_the_public_calls_run(monkeypatch):
    """Verifies: a lagged, rate-limited MPC run (bandwidth-50, 6 s) is bit-identical whether
    the step takes the direct calls or numpy's and OSQP's public ones."""
    from paradrogue.scenarios.run import prepare, resolve_scenario, simulate_prepared

    sc = resolve_scenario("bandwidth-50").with_changes(
        {"controller": {"design": "mpc"}, "run": {"duration_s": 6.0}})

    def run():
        res, _ = simulate_prepared(prepare(sc, 4))
        return res

    fast = run()
    init = mpc._OsqpCalls.__init__

    def public_only(self, solver):
        init(self, solver)
        self._ext = None

    monkeypatch.setattr(mpc._OsqpCalls, "__init__", public_only)
    monkeypatch.setattr(mpc, "_solve_small", np.linalg.solve)
    slow = run()
    assert fast.channels.keys() == slow.channels.keys()
    for name, ch in fast.channels.items():
        assert np.array_equal(ch.values, slow.channels[name].values,
                              equal_nan=True), name
    assert fast.metrics == slow.metrics
