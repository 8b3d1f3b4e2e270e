"""Named records of the compiled loop (dynamics.records): the declared layouts generate the
kernels' offsets, the diagnostics view and the named plant parameters read the same numbers
as the offsets, and the plant-uncertainty factors of PlantConfig scale what they name."""

import numpy as np
import pytest

from paradrogue.dynamics import chain, wind
from paradrogue.dynamics.plant import PlantConfig, build_plant
from paradrogue.dynamics.records import (
    ACTUATOR_PARAMS,
    DIAG,
    PLANT_PARAMS,
    WIND_PARAMS,
    DiagView,
    PlantArrays,
    WorkArrays,
    make_work,
)
from paradrogue.errors import InputError


def test_offsets_are_generated_from_the_layouts():
    """Each layout packs its fields back to back; the kernels' constants are its offsets."""
    for lay in (PLANT_PARAMS, ACTUATOR_PARAMS, WIND_PARAMS, DIAG):
        ends = [lay.offset[n] + lay.width(n) for n in lay.names()]
        assert [lay.offset[n] for n in lay.names()][1:] == ends[:-1]
        assert ends[-1] == lay.size
    assert chain.P_SIZE == PLANT_PARAMS.size and chain.A_SIZE == ACTUATOR_PARAMS.size
    assert chain.D_SIZE == DIAG.size and wind.W_SIZE == WIND_PARAMS.size
    assert chain.P_JD == PLANT_PARAMS.offset["drogue_inertia_joint_body_kg_m2"]
    assert chain.D_RJ == DIAG.offset["joint_ned_m"]
    assert wind.W_GUST_HOSE == WIND_PARAMS.offset["gust_on_hose"]


def test_diag_view_on_rows_and_records():
    """A row gives scalars and (3,) vectors, a record (n,) and (n, 3), both views."""
    d = np.arange(2 * DIAG.size, dtype=float).reshape(2, DIAG.size)
    v = DiagView(d)
    o = DIAG.offset["joint_ned_m"]
    assert v.joint_ned_m.shape == (2, 3)
    assert np.array_equal(v.joint_ned_m, d[:, o:o + 3])
    assert np.array_equal(v.alpha_rad, d[:, DIAG.offset["alpha_rad"]])
    row = DiagView(d[1])
    assert row.hose_tension_N == d[1, DIAG.offset["hose_tension_N"]]
    assert np.shares_memory(row.joint_moment_ned_Nm, d)
    with pytest.raises(ValueError):
        DiagView(np.zeros(5))


def test_plant_param_reads_and_with_params_copies():
    plant = build_plant(PlantConfig(n_links=2))
    assert plant.param("n_links") == 2.0
    assert plant.param("link_length_m") == plant.link_length_m
    jd = plant.param("drogue_inertia_joint_body_kg_m2")
    assert jd.shape == (3, 3)
    assert np.array_equal(jd.ravel(), plant.pp[chain.P_JD:chain.P_JD + 9])
    assert plant.param("u_max_deg") == plant.ap[chain.A_UMAX]
    assert plant.param("true_airspeed_mps") == plant.true_airspeed_mps
    p2 = plant.with_params(drogue_mass_kg=1.5, u_min_deg=-3.0, drogue_cg_body_m=0.0)
    assert p2.param("drogue_mass_kg") == 1.5 and p2.param("u_min_deg") == -3.0
    assert np.all(p2.param("drogue_cg_body_m") == 0.0)
    assert plant.param("drogue_mass_kg") != 1.5  # the original is untouched
    assert p2.wp is plant.wp  # unchanged arrays are shared
    with pytest.raises(InputError):
        plant.param("drogue_mass")
    with pytest.raises(InputError):
        plant.with_params(no_such_field=1.0)


def test_kernel_records_have_their_declared_fields():
    plant = build_plant(PlantConfig())
    arr = plant.arrays
    assert isinstance(arr, PlantArrays) and arr.pp is plant.pp and arr.fbp is plant.fbp
    w = make_work(3)
    assert isinstance(w, WorkArrays)
    assert w.C.shape == (4, 3, 3) and w.A.shape == (5, 3, 3) and w.diag.shape == (DIAG.size,)
    # every work array is its own buffer (no slot shared between two quantities)
    assert len({id(a) for a in w}) == len(w)
    wk = chain.Work(3)
    assert wk.diag is wk.record.diag and wk.tuple() is wk.record


@pytest.mark.parametrize("name", ["drogue_mass_scale", "hose_mass_scale", "aero_force_scale",
                                  "aero_moment_scale", "aero_control_scale"])
@pytest.mark.parametrize("bad", [0.0, -1.0, float("nan"), float("inf"), True])
def test_plant_scale_factors_are_validated(name, bad):
    with pytest.raises(InputError) as e:
        PlantConfig(**{name: bad})
    assert e.value.field == name


def test_plant_scale_factors_scale_what_they_name():
    """Drogue mass and inertia, link mass and inertias, Eq. 1 force / moment rows and the
    control derivatives scale by their factors; everything else is untouched."""
    p0 = build_plant(PlantConfig(n_links=2))
    p1 = build_plant(PlantConfig(n_links=2, drogue_mass_scale=1.1, hose_mass_scale=0.9,
                                 aero_force_scale=0.8, aero_moment_scale=1.2,
                                 aero_control_scale=1.05))
    assert p1.param("drogue_mass_kg") == p0.param("drogue_mass_kg") * 1.1
    assert np.array_equal(p1.param("drogue_inertia_joint_body_kg_m2"),
                          p0.param("drogue_inertia_joint_body_kg_m2") * 1.1)
    for f in ("link_mass_kg", "link_axial_inertia_kg_m2", "link_transverse_inertia_kg_m2"):
        assert p1.param(f) == p0.param(f) * 0.9
    a0, a1 = p0.arrays, p1.arrays
    for k in ("c0", "calpha", "cbeta"):
        assert np.array_equal(getattr(a1, k)[:3], getattr(a0, k)[:3] * 0.8)
        assert np.array_equal(getattr(a1, k)[3:], getattr(a0, k)[3:] * 1.2)
    assert np.array_equal(a1.cu, a0.cu * 1.05)
    same = [n for n in PLANT_PARAMS.names() if n not in (
        "drogue_mass_kg", "drogue_inertia_joint_body_kg_m2", "link_mass_kg",
        "link_axial_inertia_kg_m2", "link_transverse_inertia_kg_m2")]
    for n in same:
        assert np.array_equal(p1.param(n), p0.param(n)), n


def test_aero_scale_factors_need_the_linear_model():
    with pytest.raises(InputError) as e:
        build_plant(PlantConfig(aero_model="none", aero_moment_scale=1.1))
    assert e.value.field == "aero_moment_scale"
