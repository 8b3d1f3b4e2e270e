"""Beyond the paper: the hose-aware LQR (``design = "lqr-hose"`` / ``"lqr-hose-lag"``,
control/hose_design.py) on the paper's closed-loop cases, over turbulence seeds 1-6.

None of these numbers is a claim of the paper. The paper's claims (5 cm within 5 s in the
worst case; 15 deg/s suffices) are tested with the paper's design in test_closed_loop.py;
here the paper's numbers are the yardstick the retuned design is measured against, and
every test states ours and the margin it asserts. docs/closed_loop.md ("Beyond the paper")
discusses them."""

import numpy as np
import pytest

from paradrogue.scenarios.run import prepare, resolve_scenario, simulate_prepared
from paradrogue.scenarios.schema import scenario_from_dict
from paradrogue.studies import hose_lqr
from paradrogue.studies.closed_loop import metrics

SEEDS = hose_lqr.DEFAULT_SEEDS
TOL_M = 0.05  # the paper's +/- 5 cm


@pytest.fixture(scope="module")
def worst():
    return hose_lqr.worst_case(SEEDS)


def test_hose_design_beats_paper_design_but_not_5_cm(worst):
    """Worst case (1 m offset, moderate turbulence, F-18), ideal actuators. Paper's claim:
    within 5 cm after 5 s. Ours (seeds 1-6, median of the max error after 5 s): hose design
    0.46 m, paper's design 0.67 m, no control 2.74 m. Asserted: the hose design's median is
    below 0.8 x the paper design's, below half the uncontrolled run for every seed, integral
    action does not hurt (<= 1.05 x the proportional-only hose design). (No seed holds 5 cm
    with this design: printed; what a design could reach is the clairvoyant bound's.)"""
    h, p, n = worst["hose"], worst["paper"], worst["no_control"]
    hp = worst["hose_proportional"]
    print(f"\nmax error after 5 s, median: hose {h['median_max_error_after_5s_m']:.3f} m "
          f"(P only {hp['median_max_error_after_5s_m']:.3f}), paper design "
          f"{p['median_max_error_after_5s_m']:.3f} m, no control "
          f"{n['median_max_error_after_5s_m']:.3f} m; saturated "
          f"{h['median_saturated_fraction']:.2f}; ideal rate "
          f"{h['max_actuator_rate_deg_s']:.0f} deg/s")
    assert h["median_max_error_after_5s_m"] < 0.8 * p["median_max_error_after_5s_m"]
    assert h["median_max_error_after_5s_m"] <= 1.05 * hp["median_max_error_after_5s_m"]
    off = hose_lqr.over_seeds(resolve_scenario(hose_lqr.HOSE_SCENARIO), SEEDS, control=False)
    for on_m, off_m in zip(worst["runs"], off, strict=True):
        assert on_m["max_error_after_5s_m"] < 0.5 * off_m["max_error_after_5s_m"]


@pytest.mark.parametrize("design, holds", [("lqr-hose", True), ("lqr-paper", False)])
def test_without_turbulence_the_hose_design_holds_5_cm(design, holds):
    """The worst case without turbulence (1 m offset plus the F-18 forebody). Paper's claim
    for its design: within 5 cm within 5 s. Ours: hose design inside 5 cm from 1.4 s, max
    error after 5 s 2.4 cm; the paper's design 6.6 cm after 5 s (it settles the offset but
    leaves the forebody's push, ~6 cm at the end). Asserted: the hose design within 5 cm
    within 5 s (the paper's design's 6.6 cm is printed, not pinned)."""
    d = resolve_scenario(hose_lqr.HOSE_SCENARIO).model_dump(exclude_none=True)
    d["turbulence"]["intensity"] = "none"
    sc = hose_lqr.with_design(scenario_from_dict(d), design)
    m = metrics(simulate_prepared(prepare(sc, 1))[0])
    print(f"\n{design}: after 5 s {m['max_error_after_5s_m']:.4f} m, inside 5 cm from "
          f"{m['time_within_5cm_s']}")
    if holds:
        assert m["max_error_after_5s_m"] <= TOL_M
        assert m["time_within_5cm_s"] is not None and m["time_within_5cm_s"] <= 5.0


def test_authority_is_smaller_than_the_gust_push():
    """Why 5 cm is out of reach in moderate turbulence: the struts' full travel moves the
    ball joint statically by at most 1.71 m (down; 2.34 m east; linearised statics of the
    stuck hose-drogue), while the gusts alone (no receiver, no offset, no control) push it
    2.6-3.5 m over seeds 1-6. Asserted: for every seed the gust-only excursion exceeds the
    smallest static reach, and the hose design in those gusts sits at a travel limit more
    than 40 % of the time (measured median 0.59)."""
    a = hose_lqr.authority(SEEDS)
    exc = np.array(a["gust_only_max_error_m"])
    print(f"\nstatic reach {a['reach_m']}; gust-only excursion {exc.round(2)}; hose design "
          f"in the same gusts: saturated {a['hose_gust_only']['median_saturated_fraction']:.2f}"
          f", after 5 s {a['hose_gust_only']['median_max_error_after_5s_m']:.3f} m")
    assert 1.0 < a["min_reach_m"] < 3.0
    assert np.all(exc > a["min_reach_m"])
    assert a["hose_gust_only"]["median_saturated_fraction"] > 0.4


def test_turbulence_level_the_hose_design_holds():
    """The worst case with the moderate record scaled by s: the hose design holds 5 cm
    after 5 s for every seed up to s = 0.2 (measured: 0.2 all seeds, 0.3 five of six,
    0.5 none; s = 1 median 0.46 m). Asserted: the design holds at the smallest scales (some
    scale of the grid holds, at least 0.2) and the error grows with the scale."""
    r = hose_lqr.turbulence_scale_sweep(seeds=SEEDS)
    for row in r["rows"]:
        print(f"\nscale {row['turbulence_scale']}: median {row['median_max_error_after_5s_m']:.3f}"
              f" m, hold {row['hold_fraction']:.2f}", end="")
    assert r["largest_holding_scale"] is not None and r["largest_holding_scale"] >= 0.2
    med = [row["median_max_error_after_5s_m"] for row in r["rows"]]
    assert med[-1] > med[0]


def test_bandwidth_cases_lag_aware_hose_design():
    """bandwidth-10/25/50 (light turbulence, forebody, lagged rate-limited actuators) with
    the lag-aware, rate-weighted hose design against the paper's lag-aware design. Paper's
    claim for its design: 10 deg/s still settles within 5 cm. Ours, median max error after
    5 s: hose 0.47 / 0.33 / 0.28 m, paper design 0.71 / 0.57 / 0.50 m. Asserted: the hose
    design better (< 0.85 x) at every rate."""
    for row in hose_lqr.bandwidth_cases(SEEDS):
        h, p = row["hose_lag"], row["paper_lag"]
        print(f"\n{row['case']}: hose {h['median_max_error_after_5s_m']:.3f} m, paper "
              f"{p['median_max_error_after_5s_m']:.3f} m", end="")
        assert h["median_max_error_after_5s_m"] < 0.85 * p["median_max_error_after_5s_m"]


def test_smallest_rate_for_the_worst_case_with_the_hose_design():
    """Paper: 15 deg/s suffices for the worst case (its design). With the lag-aware hose
    design no rate of the grid 5-100 deg/s holds 5 cm (printed, not pinned); the
    median error after 5 s falls with the rate: 1.63 (5), 0.97 (10), 0.71 (15), 0.61 (25),
    0.56 m (50 deg/s); ideal actuators 0.46 m. Asserted: the median does not
    rise from 5 to 50 deg/s by more than 2 % between grid points."""
    r = hose_lqr.rate_sweep(seeds=SEEDS)
    med = [(row["rate_deg_s"], row["median_max_error_after_5s_m"]) for row in r["rows"]]
    print("\n" + ", ".join(f"{a:g}: {b:.3f}" for a, b in med))
    upto50 = [b for a, b in med if a <= 50.0]
    assert all(b2 <= 1.02 * b1 for b1, b2 in zip(upto50, upto50[1:], strict=False))
    assert upto50[0] > 2.0 * upto50[-1]
