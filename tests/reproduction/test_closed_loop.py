"""The paper's closed-loop claims (Sec. IV, Fig. 12, actuator bandwidth), over several
turbulence seeds. Each test states the paper's number, ours and the tolerance. Where a claim
does not hold in this model, the test asserts what does hold; docs/closed_loop.md says why.
Runs take ~10 ms each after compilation, so 6 seeds per case are cheap."""

import numpy as np
import pytest

from paradrogue.scenarios.run import resolve_scenario
from paradrogue.scenarios.schema import scenario_from_dict
from paradrogue.studies.bandwidth import over_seeds, rate_sweep, summarise, with_rate

SEEDS = tuple(range(1, 7))
TOL_M = 0.05


def _variant(name, **upd):
    d = resolve_scenario(name).model_dump(exclude_none=True)
    for k, v in upd.items():
        sec, key = k.split("__")
        d.setdefault(sec, {})[key] = v
    return scenario_from_dict(d)


@pytest.fixture(scope="module")
def worst():
    sc = resolve_scenario("worst-case")
    return {"on": over_seeds(sc, SEEDS, True), "off": over_seeds(sc, SEEDS, False)}


def test_worst_case_uncontrolled_motion_about_4_m(worst):
    """Paper: "drogue motion of 4 m from the desired catenary when no control is applied".
    Ours: the median over seeds of the largest ball-joint error without control. Tolerance:
    a factor 2 either way ("about"; our turbulence records and forebody model are not the
    paper's, and the motion scales with the gust draw)."""
    peak = np.array([m["max_error_m"] for m in worst["off"]])
    med = float(np.median(peak))
    print(f"paper ~4 m; ours median {med:.2f} m, range {peak.min():.2f}-{peak.max():.2f} m")
    assert 2.0 <= med <= 8.0


def test_worst_case_lqr_attenuates(worst):
    """Paper: with the LQR the error is within +/-5 cm within 5 s. Not reproduced: with the
    paper's weights (unchanged) the commands saturate (about half the time) and the error
    after 5 s stays at tens of cm (printed; the verdict is the report's). What must hold: the
    LQR cuts the error after 5 s by more than a factor 2 for every seed against the
    uncontrolled run on the same record."""
    on = np.array([m["max_error_after_5s_m"] for m in worst["on"]])
    off = np.array([m["max_error_after_5s_m"] for m in worst["off"]])
    print(f"paper <= 0.05 m after 5 s; ours median {np.median(on):.3f} m "
          f"(uncontrolled {np.median(off):.2f} m)")
    assert np.all(on < 0.5 * off)


def test_lqr_settles_initial_offset_within_5_cm_in_5_s():
    """The part of the Fig. 12 claim that holds: without turbulence and receiver, the 1 m
    initial vertical offset is inside 5 cm within 5 s (paper: within 5 s; ours ~2.3 s;
    tolerance: the paper's own 5 s bound)."""
    sc = _variant("worst-case", turbulence__intensity="none", forebody__enabled=False)
    m = over_seeds(sc, (1,), True)[0]
    print(f"paper <= 5 s; ours {m['time_within_5cm_s']} s")
    assert m["time_within_5cm_s"] is not None and m["time_within_5cm_s"] <= 5.0


def test_bandwidth_10_vs_50_light_turbulence_forebody():
    """Paper: with 10 deg/s (0.7 Hz) actuators the error still settles within 5 cm for light
    turbulence plus the forebody, more slowly. Not reproduced (error after 5 s tens of cm for
    every rate; printed). What must hold: the slower actuator is worse (median error after
    5 s at 10 deg/s above that at 50 deg/s) and control at 10 deg/s still beats no control."""
    s10 = summarise(over_seeds(resolve_scenario("bandwidth-10"), SEEDS))
    s50 = summarise(over_seeds(resolve_scenario("bandwidth-50"), SEEDS))
    off = summarise(over_seeds(resolve_scenario("bandwidth-10"), SEEDS, False))
    print(f"paper: holds 5 cm; ours 10 deg/s median {s10['median_max_error_after_5s_m']:.3f} m,"
          f" 50 deg/s {s50['median_max_error_after_5s_m']:.3f} m, off "
          f"{off['median_max_error_after_5s_m']:.3f} m")
    assert s10["median_max_error_after_5s_m"] > s50["median_max_error_after_5s_m"]
    assert s10["median_max_error_after_5s_m"] < off["median_max_error_after_5s_m"]


def test_smallest_rate_for_worst_case():
    """Paper: 15 deg/s suffices for the worst case. Ours: no rate of the grid holds 5 cm with
    the paper's design (the ideal actuator does not either; printed, the report's verdict).
    What must hold: the error after 5 s falls with the rate limit (5 deg/s worse than 50)."""
    s = rate_sweep("worst-case", (5.0, 15.0, 50.0), SEEDS[:4])
    rows = {r["rate_deg_s"]: r for r in s["rows"]}
    print(f"paper 15 deg/s; ours smallest holding {s['smallest_holding_rate_deg_s']}, medians "
          + ", ".join(f"{k:g}: {v['median_max_error_after_5s_m']:.3f} m" for k, v in
                      rows.items()) + f", ideal {s['ideal']['median_max_error_after_5s_m']:.3f}")
    assert rows[5.0]["median_max_error_after_5s_m"] > rows[50.0]["median_max_error_after_5s_m"]


def test_lag_aware_design_uses_12_states():
    """The bandwidth scenarios use the lag-aware design (paper: "the lag was modeled in both
    the nonlinear dynamics and in the control law"): K is (4, 12)."""
    from paradrogue.scenarios.run import prepare

    p = prepare(resolve_scenario("bandwidth-25"))
    assert p.controller.K.shape == (4, 12)
    assert with_rate(resolve_scenario("worst-case"), 15.0).controller.design == "lqr-paper-lag"
