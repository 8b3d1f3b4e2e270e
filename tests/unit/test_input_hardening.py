"""Hardening against inputs no issue names: each test states the input and what must hold
(an :class:`InputError` naming the field and the value, or the valid value kept exactly)."""

from __future__ import annotations

import numpy as np
import pytest

from paradrogue.errors import InputError
from paradrogue.scenarios.schema import scenario_from_dict


@pytest.mark.parametrize("data, field", [
    ({"run": {"duration_s": True}}, "run.duration_s"),        # a bool is not 1.0
    ({"run": {"duration_s": "20"}}, "run.duration_s"),        # a string is not 20.0
    ({"turbulence": {"seed": 3.0}}, "turbulence.seed"),       # a float is not an integer
    ({"turbulence": {"seed": "3"}}, "turbulence.seed"),
    ({"turbulence": {"seed": True}}, "turbulence.seed"),
    ({"hose": {"links": 5.0}}, "hose.links"),
    ({"hose": {"links": "5"}}, "hose.links"),
    ({"drogue": {"struts": True}}, "drogue.struts"),
    ({"drogue": {"struts": 2.0}}, "drogue.struts"),
    ({"actuators": {"holes": [True, 9, 9, 9]}}, "actuators.holes[0]"),
    ({"actuators": {"holes": ["9", 9, 9, 9]}}, "actuators.holes[0]"),
    ({"wind": {"steady_ned_mps": [0, True, 0]}}, "wind.steady_ned_mps[1]"),
    ({"controller": {"enabled": "yes"}}, "controller.enabled"),
    ({"controller": {"enabled": 1}}, "controller.enabled"),
    ({"hose": {"full_of_fuel": "true"}}, "hose.full_of_fuel"),
    ({"hose": {"axial_stiffness_N": "1e6"}}, "hose.axial_stiffness_N"),
    ({"run": {"substeps": True}}, "run.substeps"),
    ({"run": {"substeps": 2.0}}, "run.substeps"),
    ({"run": {"record_every": 2.0}}, "run.record_every"),
    ({"actuators": {"dynamics": "lag-rate-limit", "rate_limit_deg_s": True}},
     "actuators.rate_limit_deg_s"),
    ({"controller": {"design": "lqr-custom", "q_diag": [True] * 8, "r_diag": [1.0] * 4}},
     "controller.q_diag[0]"),
])
def test_a_wrong_type_is_refused_not_coerced(data, field):
    """Before: pydantic's lax mode read true as 1 (seed 1, one link, one strut), "20" as
    20.0 and 3.0 as the integer 3; now each is an InputError naming the field."""
    with pytest.raises(InputError) as exc:
        scenario_from_dict(data)
    assert exc.value.field.startswith(field), str(exc.value)


def test_numpy_values_and_tuples_are_the_plain_values():
    """A Python caller's numpy scalars and tuples are what TOML would give: the same
    scenario, not refused by the strict validation."""
    plain = scenario_from_dict({"hose": {"links": 3}, "turbulence": {"seed": 7},
                                "actuators": {"holes": [9.0, 8.0, 9.0, 10.0]},
                                "controller": {"enabled": True, "period_s": 0.1}})
    numpy = scenario_from_dict({"hose": {"links": np.int64(3)},
                                "turbulence": {"seed": np.uint32(7)},
                                "actuators": {"holes": np.array([9.0, 8.0, 9.0, 10.0])},
                                "controller": {"enabled": np.bool_(True),
                                               "period_s": np.float64(0.1)}})
    tup = scenario_from_dict({"hose": {"links": 3}, "turbulence": {"seed": 7},
                              "actuators": {"holes": (9.0, 8.0, 9.0, 10.0)},
                              "controller": {"enabled": True, "period_s": 0.1}})
    assert plain == numpy == tup
    assert type(numpy.hose.links) is int and type(numpy.controller.period_s) is float
    # an integer where a float is expected stays allowed (TOML writes 20, not 20.0)
    assert scenario_from_dict({"run": {"duration_s": 20}}).run.duration_s == 20.0


def test_a_scenario_that_is_not_a_dict_is_refused():
    with pytest.raises(InputError, match="scenario = "):
        scenario_from_dict([("run", {})])


@pytest.mark.parametrize("data, field, value", [
    ({"actuators": {"holes": [9, 9, 0, 9]}}, "actuators.holes[2]", 0.0),
    ({"actuators": {"separation_deg": [30, 30, 30, 99]}}, "actuators.separation_deg[3]", 99.0),
    ({"actuators": {"dynamics": "lag-rate-limit", "rate_limit_deg_s": -5.0}},
     "actuators.rate_limit_deg_s", -5.0),
    ({"actuators": {"stuck_actuator": 2, "stuck_deg": 80.0}}, "actuators.stuck_deg", 80.0),
    ({"joint": {"mu_static": 0.1, "mu_kinetic": 0.3}}, "joint.mu_kinetic", 0.3),
    ({"wind": {"steady_ned_mps": [0, 40, 0]}}, "wind.steady_ned_mps[1]", 40.0),
    ({"controller": {"design": "mpc", "horizon_s": 2.05}}, "controller.horizon_s", 2.05),
    ({"controller": {"design": "lqr-custom", "q_diag": [1.0] * 8, "r_diag": [1, 0, 1, 1]}},
     "controller.r_diag[1]", 0.0),
    ({"receiver": {"enabled": True}}, "receiver.enabled", True),
    ({"hose": {"axial_damping_Ns": 5.0}}, "hose.axial_damping_Ns", 5.0),
])
def test_a_cross_field_check_names_its_field_and_value(data, field, value):
    """Before: a section-level check was reported as ``actuators = '(section)': holes[2] =
    0.0 outside 1..12`` (the section and a placeholder); now the field and its value."""
    with pytest.raises(InputError) as exc:
        scenario_from_dict(data)
    assert (exc.value.field, exc.value.value) == (field, value), str(exc.value)
    assert "(section)" not in str(exc.value)


@pytest.mark.parametrize("seed", [1.5, 3.0, "3", True, -1, 2**63, 2**64])
def test_a_seed_that_is_not_an_integer_in_range_is_refused(seed):
    """Before: ``pd.simulate(sc, seed=1.5)`` ran seed 1 (``int(1.5)``), ``seed=True`` seed 1,
    ``seed="3"`` seed 3 and ``seed=2**64`` a seed no other entry accepts (the schema and the
    CLI stop at 2**63 - 1); now each is an InputError naming ``seed``."""
    import paradrogue as pd

    with pytest.raises(InputError) as exc:
        pd.simulate("open-loop", seed=seed)
    assert exc.value.field == "seed" and exc.value.value is seed


def test_control_must_be_a_bool():
    """Before: ``control="no"`` was truthy and ran the controller; now refused."""
    import paradrogue as pd

    with pytest.raises(InputError, match="control = 'no'"):
        pd.simulate("worst-case", control="no")


def test_check_seed_keeps_valid_seeds():
    from paradrogue.errors import SEED_MAX, check_seed

    assert check_seed("seed", 0) == 0 and check_seed("seed", np.int64(7)) == 7
    assert check_seed("seed", SEED_MAX) == 2**63 - 1 and type(check_seed("s", np.uint8(3))) is int
