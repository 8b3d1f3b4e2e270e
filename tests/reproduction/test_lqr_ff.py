"""Beyond the paper: lqr-ff (the hose design plus the gust feed-forward, control/hose_design.py)
against the paper's design in the worst case. Not a claim of the paper: the paper's LQR is
the yardstick (docs/closed_loop.md, "lqr-ff"); the full seed set is slow."""

import pytest

from paradrogue.scenarios.run import prepare, resolve_scenario, simulate_prepared
from paradrogue.studies.closed_loop import metrics
from paradrogue.studies.hose_lqr import with_design


def _max_after_5s(design: str, seed: int) -> float:
    sc = with_design(resolve_scenario("worst-case"), design, None)
    res, _ = simulate_prepared(prepare(sc, seed))
    return metrics(res)["max_error_after_5s_m"]


def _check(seed: int) -> None:
    ff, paper = _max_after_5s("lqr-ff", seed), _max_after_5s("lqr-paper", seed)
    print(f"\nseed {seed}: max error after 5 s, lqr-ff {ff:.3f} m, lqr-paper {paper:.3f} m")
    assert ff < paper


@pytest.mark.parametrize("seed", [1, 2])
def test_lqr_ff_beats_paper_design_worst_case(seed):
    """Worst case (1 m offset, moderate turbulence, F-18), ideal actuators. Bound: lqr-ff's
    max error after 5 s below the paper's design's on every seed (no tolerance: a strict
    improvement is the claim). Ours (seeds 1-6, docs/closed_loop.md): lqr-ff median
    0.05 m, lqr-paper 0.67 m; seeds 1, 2 here, 3-6 in the slow test."""
    _check(seed)


@pytest.mark.slow
@pytest.mark.parametrize("seed", [3, 4, 5, 6])
def test_lqr_ff_beats_paper_design_worst_case_all_seeds(seed):
    """As above, the rest of seeds 1-6."""
    _check(seed)
