"""Verification of the committed-error study (studies.station_keeping.committed_error):

- its premise: a closed loop's own commands, replayed open loop (control.bound.replay with
  ``t0_s``) from the closed loop's state at a control sample, reproduce that closed loop, for
  the Python-side MPC (dynamics.loop) and the compiled lqr-ff;
- its result: the design's max over the window is the closed loop's, the committed max is
  never above it and is reached by a sequence (the optimiser's replay or the design's own),
  the pair authority is a fraction of the travel span.
"""

from __future__ import annotations

import numpy as np
import pytest

from paradrogue.control.bound import replay
from paradrogue.dynamics.friction import MODE_STICK
from paradrogue.dynamics.records import DiagView
from paradrogue.scenarios.run import integrate_prepared, prepare
from paradrogue.studies.station_keeping import case_with_design, committed_error


@pytest.mark.parametrize("family", ["mpc", "lqr-ff"])
def test_closed_loop_commands_replay_the_closed_loop(family):
    prep = prepare(case_with_design("worst-case", family), 1)
    raw = integrate_prepared(prep)
    dt = prep.integration_dt_s
    n_c = int(round(0.1 / dt))
    k0 = int(round(6.0 / dt))
    u = raw.u_cmd_deg[k0:k0 + 20 * n_c:n_c]
    stick = bool(raw.mode[k0] == MODE_STICK or raw.mode[k0 - 1] == MODE_STICK)
    rp = replay(prep.plant, raw.x[k0], u, dt, 0.1, stick, t0_s=float(raw.t_s[k0]))
    joint = DiagView(raw.diag).joint_ned_m[k0:k0 + 20 * n_c + 1]
    np.testing.assert_allclose(rp.joint_ned_m, joint, rtol=0, atol=1e-9)


def test_committed_error_is_bounded_by_the_design():
    r = committed_error("worst-case", "mpc", 1, leads_s=(0.5, 1.5), tail_s=0.5)
    res_max = r["max_error_after_5s_m"]
    assert r["t_max_s"] >= 5.0
    for lead in r["leads"]:
        assert lead["t0_s"] <= r["t_max_s"] - lead["lead_s"] + 1e-9
        # the window holds the largest error, so the design's max there is the run's max
        assert lead["design_max_m"] == pytest.approx(res_max, abs=1e-12)
        assert 0.0 <= lead["committed_max_m"] <= lead["design_max_m"]
        assert 0.0 <= lead["pair_authority_at_t0"] <= 1.0 + 1e-12


def test_where_the_design_slips_the_optimiser_starts_from_its_trajectory():
    """Worst-case seed 4, MPC: the joint slips in the window 2 s before the largest error
    (the re-stick after the recovery). The optimiser then works on the stick-slip plant from
    the design's own commands and accepts only improving steps, so its replayed max is never
    above the design's (a stuck-joint optimisation would start from another trajectory)."""
    r = committed_error("worst-case", "mpc", 4, leads_s=(2.0,), tail_s=0.5, max_iterations=4)
    lead = r["leads"][0]
    assert lead["design_slips"]  # the premise
    assert lead["bound_max_m"] <= lead["design_max_m"] + 1e-12
