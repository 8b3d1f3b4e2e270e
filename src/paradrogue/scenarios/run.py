"""Build the plant, disturbances, controller and initial state of a :class:`Scenario` and run
it, open or closed loop; the campaign run function :func:`run_one`.

The station-keeping error (docs/closed_loop.md) is the **ball joint's** position minus the
reference, in the east-down plane of tanker NED: ``e = (r_E - ref_E, r_D - ref_D)``,
``|e| = hypot(e_E, e_D)``. The reference is the natural-catenary ball-joint position (all
actuators at hole 9) plus the controller's commanded offset, the same point whether or not
the controller is on (Fig. 12 "from the desired catenary").
"""

from __future__ import annotations

import math
import time
from dataclasses import dataclass, replace
from functools import lru_cache
from pathlib import Path
from typing import Any

import numpy as np

from ..aero.struts import U_MAX_DEG, U_MIN_DEG
from ..control.actuators import ActuatorModel, bandwidth_for_rate_hz
from ..dynamics.friction import JointFriction
from ..dynamics.hose_aero import HoseAeroCoefficients
from ..dynamics.integrate import ControllerSpec, run
from ..dynamics.plant import PackedPlant, PlantConfig, build_plant, initial_state
from ..errors import InputError
from ..mass import drogue_mass_properties
from ..paper import U0_DEG
from ..results import SimulationResult, from_raw_run
from ..units import FT_M, IN_M, LBF_N
from .schema import HOSE_DESIGNS, Scenario, load_scenario, scenario_from_dict

BUILTIN_DIR = Path(__file__).parent / "builtin"
GUST_MODES = {"uniform": 1, "frozen": 2}
UNLIMITED_TRAVEL_DEG = 1000.0  # [actuators] travel_limits = false: no clip in practice


# ---------------------------------------------------------------- scenario lookup
def builtin_names() -> list[str]:
    """Names of the scenarios shipped with the package."""
    return sorted(p.stem for p in BUILTIN_DIR.glob("*.toml"))


def resolve_scenario(ref: str | Path) -> Scenario:
    """A builtin scenario name (``worst-case``) or a path to a TOML file."""
    p = Path(ref)
    if p.suffix == ".toml" or p.exists():
        if not p.is_file():
            raise InputError("scenario", str(ref), "no such scenario file")
        return load_scenario(p)
    cand = BUILTIN_DIR / f"{ref}.toml"
    if cand.is_file():
        return load_scenario(cand)
    raise InputError("scenario", str(ref), "neither a file nor a builtin scenario (builtin: "
                     + ", ".join(builtin_names()) + ")")


# ---------------------------------------------------------------- pieces
def plant_config(sc: Scenario, actuators: ActuatorModel | None = None, gust_series=None,
                 forebody=None) -> PlantConfig:
    j = sc.joint
    return PlantConfig(
        n_links=sc.hose.links,
        airspeed_kias=sc.flight.airspeed_kias,
        altitude_m=sc.flight.altitude_m,
        full_of_fuel=sc.hose.full_of_fuel,
        hose_aero=HoseAeroCoefficients(sc.hose.cd_normal, sc.hose.cf_tangent),
        struts=sc.drogue.struts,
        aero_model=sc.drogue.aero,
        aero_ref_body_m=(tuple(float(c) for c in drogue_mass_properties().cg_body_m)
                         if sc.drogue.relative_wind_point == "cg" else (0.0, 0.0, 0.0)),
        joint=JointFriction(j.model, j.mu_static, j.mu_kinetic, j.ball_radius_in * IN_M,
                            j.preload_lbf * LBF_N, j.b_f_Nms_rad),
        actuators=ActuatorModel.ideal() if actuators is None else actuators,
        steady_wind_ned_mps=tuple(sc.wind.steady_ned_mps),
        gust_series=gust_series,
        gust_mode=0 if gust_series is None else GUST_MODES[sc.turbulence.mode],
        gust_on_hose=sc.turbulence.apply_to == "hose-and-drogue",
        forebody=forebody,
    )


def actuator_model(sc: Scenario) -> ActuatorModel:
    """The plant's actuators from ``[actuators]`` (the single definition: ActuatorModel)."""
    a = sc.actuators
    if a.dynamics == "ideal":
        m = ActuatorModel.ideal()
    else:
        m = ActuatorModel.from_rate(a.rate_limit_deg_s, a.bandwidth_hz)
    if not a.travel_limits:
        m = replace(m, u_min_deg=-UNLIMITED_TRAVEL_DEG, u_max_deg=UNLIMITED_TRAVEL_DEG,
                    name=m.name + ", no travel limits")
    if a.stuck_actuator is not None:
        m = m.with_stuck(a.stuck_actuator - 1, a.stuck_deg, a.stuck_time_s)
    return m


def _static(sc: Scenario, u_deg) -> Any:
    from ..dynamics.trim import static_equilibrium

    return _static_cached(tuple(float(x) for x in u_deg), sc.flight.airspeed_kias,
                          sc.flight.altitude_m, sc.hose.links, sc.drogue.struts,
                          sc.drogue.aero, sc.hose.full_of_fuel, sc.hose.cd_normal,
                          sc.hose.cf_tangent, tuple(sc.wind.steady_ned_mps),
                          static_equilibrium)


@lru_cache(maxsize=256)
def _static_cached(u, kias, alt_m, links, struts, aero, full, cdn, cft, wind, solver):
    return solver(np.array(u), airspeed_kias=kias, altitude_m=alt_m, n_links=links,
                  struts=struts, aero=aero, hose_full=full,
                  hose_aero=HoseAeroCoefficients(cdn, cft), wind_ned_mps=wind)


def natural_catenary_attitudes(sc: Scenario, plant: PackedPlant | None = None):
    """(link_quats, drogue_quat, source) of the natural catenary (all actuators at hole 9),
    from B2's static solver ``paradrogue.dynamics.trim.static_equilibrium``."""
    st = _static(sc, np.full(4, U0_DEG))
    return np.asarray(st.link_quat), np.asarray(st.drogue_quat), "trim.static_equilibrium"


def trim_for_offset(sc: Scenario, offset_east_m: float, offset_down_m: float,
                    tol_m: float = 1e-4) -> tuple[np.ndarray, Any]:
    """Actuator setting u_trim [deg] whose static equilibrium puts the ball joint at the
    natural catenary plus (east, down) offset: the smallest deviation from hole 9 (2-norm)
    within the travel, found by Newton steps on the statics with a minimum-norm, bounded
    linear step (SLSQP). Raises InputError if the offset is outside the reachable envelope."""
    from scipy.optimize import minimize

    u0 = np.full(4, U0_DEG)
    st0 = _static(sc, u0)
    target = st0.joint_ned_m[1:] + np.array([offset_east_m, offset_down_m])
    if offset_east_m == 0.0 and offset_down_m == 0.0:
        return u0, st0
    u = u0.copy()
    st = st0
    for _ in range(8):
        r = target - st.joint_ned_m[1:]
        if np.linalg.norm(r) < tol_m:
            return u, st
        J = np.zeros((2, 4))
        h = 0.05
        for k in range(4):
            du = np.zeros(4)
            du[k] = h if u[k] + h <= U_MAX_DEG else -h
            J[:, k] = (_static(sc, u + du).joint_ned_m[1:] - st.joint_ned_m[1:]) / du[k]
        lo, hi = U_MIN_DEG - u, U_MAX_DEG - u
        base = u - u0  # minimise |u + d - u0|^2 subject to J d = r and the travel

        res = minimize(lambda d, b=base: float(np.sum((b + d) ** 2)), np.zeros(4),
                       jac=lambda d, b=base: 2.0 * (b + d), method="SLSQP",
                       bounds=list(zip(lo, hi, strict=True)),
                       constraints=[{"type": "eq", "fun": lambda d, J=J, r=r: J @ d - r,
                                     "jac": lambda d, J=J: J}])
        d = res.x
        if not res.success or np.linalg.norm(J @ d - r) > 1e-3 * max(1.0, np.linalg.norm(r)):
            raise InputError("controller.reference_offset_m", (offset_east_m, offset_down_m),
                             "outside the envelope reachable within the actuator travel "
                             "(docs/envelope.md)")
        u = np.clip(u + d, U_MIN_DEG, U_MAX_DEG)
        st = _static(sc, u)
    if np.linalg.norm(target - st.joint_ned_m[1:]) > 10 * tol_m:
        raise InputError("controller.reference_offset_m", (offset_east_m, offset_down_m),
                         "the statics did not converge to this offset within the travel")
    return u, st


def _design_lag(design: str, tau_s: float, rate: float) -> ActuatorModel:
    """The actuator lag a lag-aware ``design`` knows (an error if the actuators are ideal)."""
    if tau_s <= 0.0:
        raise InputError("controller.design", design, "a lag-aware design needs lagged "
                         "actuators (actuators.dynamics = 'lag-rate-limit')")
    return ActuatorModel(tau_s=tau_s, rate_max_deg_s=rate, name="design lag")


@lru_cache(maxsize=64)
def _regulator(design: str, method: str, kias: float, alt_m: float, struts: int,
               tau_s: float, rate: float, q_diag: tuple | None, r_diag: tuple | None,
               lag: bool, q_actuator: float, period_s: float, aero: str = "linear"):
    from ..aero.linear import LinearAero
    from ..aero.models import resolve_aero
    from ..control.design import design_model, design_regulator

    # the free-drogue design linearises Eq. 1: the scenario's own Eq. 1 model (Tables 2-5,
    # or a fit); a non-linear model (table lookup) keeps Tables 2-5 (docs/control.md)
    am = resolve_aero(aero, struts)
    model = design_model(kias, alt_m, struts,
                         aero=am if isinstance(am, LinearAero) and aero != "linear" else None)
    act = None
    if design == "lqr-paper-lag" or (design == "lqr-custom" and lag):
        act = _design_lag(design, tau_s, rate)
    Q = R = None
    if design == "lqr-custom":
        Q, R = np.diag(q_diag), np.diag(r_diag)
    return design_regulator(model, act, Q, R, method=method, q_actuator=q_actuator,
                            control_period_s=period_s)


@lru_cache(maxsize=32)
def _hose_regulator(design: str, kias: float, alt_m: float, links: int, struts: int,
                    aero: str, full: bool, cdn: float, cft: float, wind: tuple, joint: tuple,
                    tau_s: float, rate: float, integral: bool, period_s: float,
                    gust_on_hose: bool = False, gust_sigma_mps: tuple = (0.0, 0.0, 0.0),
                    gust_time_s: tuple = (1.0, 1.0, 1.0)):
    from ..control.hose_design import (
        HoseWeights,
        catenary_state,
        design_hose_ff,
        design_hose_regulator,
        ff_position_tolerance_m,
        linearise_hose,
    )
    from ..dynamics.trim import static_equilibrium

    if links != 1:
        raise InputError("hose.links", links, f"design '{design}' linearises the N = 1 "
                         "hose-drogue (one link with the stuck drogue)")
    act = None
    if design in ("lqr-hose-lag", "lqr-ff-lag"):
        act = _design_lag(design, tau_s, rate)
    u0 = np.full(4, U0_DEG)
    st = _static_cached(tuple(u0), kias, alt_m, links, struts, aero, full, cdn, cft, wind,
                        static_equilibrium)
    cfg = PlantConfig(n_links=1, airspeed_kias=kias, altitude_m=alt_m, full_of_fuel=full,
                      hose_aero=HoseAeroCoefficients(cdn, cft), struts=struts,
                      aero_model=aero, joint=JointFriction(*joint),
                      steady_wind_ned_mps=wind)
    plant = build_plant(cfg)
    model = linearise_hose(plant, catenary_state(plant, st.link_quat, st.drogue_quat, u0), u0)
    if design.startswith("lqr-ff"):  # position weight by the rule of ff_position_tolerance_m
        p = ff_position_tolerance_m(model, integral, act, gust_sigma_mps, gust_time_s,
                                    period_s, gust_on_hose)
        return design_hose_ff(model, integral, act, HoseWeights(position_m=p), period_s,
                              gust_on_hose)
    return design_hose_regulator(model, integral, act, control_period_s=period_s)


def _design_gusts(sc: Scenario) -> tuple[tuple, tuple]:
    """(sigma [m/s], correlation time L / V_tas [s]) per NED axis of the scenario's Dryden
    turbulence (scaled), the disturbance the lqr-ff position rule designs for; zero sigma
    for intensity "none"."""
    t = sc.turbulence
    if t.intensity == "none":
        return (0.0, 0.0, 0.0), (1.0, 1.0, 1.0)
    from ..atmosphere import flight_condition
    from ..disturbances.dryden import dryden_parameters

    v = flight_condition(sc.flight.airspeed_kias, sc.flight.altitude_m).true_airspeed_mps
    p = dryden_parameters(t.intensity, t.spec, altitude_m=max(sc.flight.altitude_ft, 10.0)
                          * FT_M, airspeed_tas_mps=v)
    return (tuple(float(s) * t.scale for s in p.sigma_mps),
            tuple(float(L) / v for L in p.scale_length_m))


def lead_limit_deg(act: ActuatorModel, period_s: float) -> float:
    """lqr-ff-lag's clip of the command's lead over the actuator [deg]: the lag's linear
    range tau rate_max plus what the rate limit covers in one control period, rate_max T
    (a larger lead cannot be followed before the next sample; a clip at tau rate_max alone
    would slow the actuator below its rate limit, docs/closed_loop.md)."""
    return float(act.rate_max_deg_s * (act.tau_s + period_s))


@lru_cache(maxsize=32)
def _hose_models(kias: float, alt_m: float, links: int, struts: int, aero: str, full: bool,
                 cdn: float, cft: float, wind: tuple, joint: tuple):
    """(HoseLinearModel, GustInputModel) of the nominal plant at the natural catenary."""
    from ..control.gust_model import linearise_gust_at_drogue
    from ..control.hose_design import catenary_state, linearise_hose
    from ..dynamics.trim import static_equilibrium

    if links != 1:
        raise InputError("hose.links", links, "design 'mpc' predicts with the N = 1 "
                         "hose-drogue (one link with the stuck drogue)")
    u0 = np.full(4, U0_DEG)
    st = _static_cached(tuple(u0), kias, alt_m, links, struts, aero, full, cdn, cft, wind,
                        static_equilibrium)
    cfg = PlantConfig(n_links=1, airspeed_kias=kias, altitude_m=alt_m, full_of_fuel=full,
                      hose_aero=HoseAeroCoefficients(cdn, cft), struts=struts,
                      aero_model=aero, joint=JointFriction(*joint),
                      steady_wind_ned_mps=wind)
    plant = build_plant(cfg)
    model = linearise_hose(plant, catenary_state(plant, st.link_quat, st.drogue_quat, u0), u0)
    return model, linearise_gust_at_drogue(plant, model.x_eq, u0)


def mpc_controller_for(sc: Scenario):
    """A fresh :class:`paradrogue.control.mpc.MpcController` for ``[controller] design =
    "mpc"`` on the scenario's nominal plant (the linear models cached)."""
    from ..control.mpc import MpcController

    j, c = sc.joint, sc.controller
    model, gust = _hose_models(
        sc.flight.airspeed_kias, sc.flight.altitude_m, sc.hose.links, sc.drogue.struts,
        sc.drogue.aero, sc.hose.full_of_fuel, sc.hose.cd_normal, sc.hose.cf_tangent,
        tuple(sc.wind.steady_ned_mps), (j.model, j.mu_static, j.mu_kinetic,
                                        j.ball_radius_in * IN_M, j.preload_lbf * LBF_N,
                                        j.b_f_Nms_rad))
    return MpcController(model, 2.0 if c.horizon_s is None else c.horizon_s,
                         0.0 if c.preview_s is None else c.preview_s, c.period_s, gust=gust)


def regulator_for(sc: Scenario, design_actuator: ActuatorModel):
    """The LQR of ``[controller]`` designed at the scenario's flight condition (hole 9)."""
    c = sc.controller
    if c.design.startswith(HOSE_DESIGNS):
        j = sc.joint
        return _hose_regulator(
            c.design, sc.flight.airspeed_kias, sc.flight.altitude_m, sc.hose.links,
            sc.drogue.struts, sc.drogue.aero, sc.hose.full_of_fuel, sc.hose.cd_normal,
            sc.hose.cf_tangent, tuple(sc.wind.steady_ned_mps),
            (j.model, j.mu_static, j.mu_kinetic, j.ball_radius_in * IN_M,
             j.preload_lbf * LBF_N, j.b_f_Nms_rad), design_actuator.tau_s,
            design_actuator.rate_max_deg_s,
            True if c.integral_action is None else bool(c.integral_action), c.period_s,
            sc.turbulence.apply_to == "hose-and-drogue", *_design_gusts(sc))
    return _regulator(c.design, c.method, sc.flight.airspeed_kias, sc.flight.altitude_m,
                      sc.drogue.struts, design_actuator.tau_s, design_actuator.rate_max_deg_s,
                      None if c.q_diag is None else tuple(c.q_diag),
                      None if c.r_diag is None else tuple(c.r_diag), c.lag, c.q_actuator,
                      c.period_s, sc.drogue.aero)


def gust_series_for(sc: Scenario, seed: int, scale: float = 1.0, intensity: str | None = None):
    """The gust record of ``[turbulence]``: a user's ``record`` file, else the Dryden draw
    of ``seed`` (None for intensity "none")."""
    from ..disturbances.dryden import dryden_parameters, generate_gusts
    from ..mass import hose_properties

    t = sc.turbulence
    inten = t.intensity if intensity is None else intensity
    from ..atmosphere import flight_condition

    if t.record is not None:  # a user's record (disturbances.record) in place of Dryden
        from ..disturbances.record import read_gust_record

        fc = flight_condition(sc.flight.airspeed_kias, sc.flight.altitude_m)
        cover = hose_properties(sc.hose.full_of_fuel).length_m * 1.2 \
            if t.mode == "frozen" else 0.0
        g = read_gust_record(t.record, duration_s=sc.run.duration_s, dt_s=sc.run.dt_s,
                             airspeed_tas_mps=fc.true_airspeed_mps, cover_aft_m=cover,
                             frame=t.record_frame)
        f = t.scale * scale
        return g if f == 1.0 else replace(g, gust_ned_mps=g.gust_ned_mps * f)
    if inten == "none":
        return None
    fc = flight_condition(sc.flight.airspeed_kias, sc.flight.altitude_m)
    p = dryden_parameters(inten, t.spec, altitude_m=max(sc.flight.altitude_ft, 10.0) * FT_M,
                          airspeed_tas_mps=fc.true_airspeed_mps)
    cover = hose_properties(sc.hose.full_of_fuel).length_m * 1.2 if t.mode == "frozen" else 0.0
    g = generate_gusts(p, sc.run.duration_s + 1.0, sc.run.dt_s, int(seed), cover_aft_m=cover)
    f = t.scale * scale
    if f != 1.0:
        g = replace(g, gust_ned_mps=g.gust_ned_mps * f)
    return g


def forebody_for(sc: Scenario, target_ned_m: np.ndarray, start_offset_m=None,
                 closure_mps: float | None = None):
    """The receiver's bow-wave model of ``[forebody]`` approaching ``target_ned_m``."""
    from ..atmosphere import flight_condition
    from ..disturbances.forebody import ForebodyModel
    from ..disturbances.receiver import ReceiverApproach

    f = sc.forebody
    if not f.enabled:
        return None
    fc = flight_condition(sc.flight.airspeed_kias, sc.flight.altitude_m)
    start = (f.start_aft_m, f.start_port_m, f.start_below_m) if start_offset_m is None \
        else tuple(start_offset_m)
    v = f.closure_ft_s * FT_M if closure_mps is None else closure_mps
    appr = ReceiverApproach(tuple(float(x) for x in target_ned_m), start, v, f.t_begin_s)
    return ForebodyModel(appr, fc.true_airspeed_mps, shape=f.shape)


def sensors_for(sc: Scenario, seed: int):
    """The run's sensors and filter of ``[sensors]`` (None: perfect measurements); the
    error sequences are drawn from ``seed`` (the run's seed) at run time."""
    s = sc.sensors
    if not s.enabled:
        return None
    from ..estimation.sensors import LoopSensors, SensorModel

    kw = s.model_dump()
    kw.pop("enabled")
    model = SensorModel(**kw)
    model.periods(sc.run.dt_s, sc.controller.period_s)  # rates and latency checked here
    return LoopSensors(model, int(seed))


_PLANT_SCALES = ("drogue_mass_scale", "hose_mass_scale", "aero_force_scale",
                 "aero_moment_scale", "aero_control_scale")
_AERO_SCALE_KEYS = _PLANT_SCALES[2:]


def _scaled_config(cfg: PlantConfig, ov: dict) -> PlantConfig:
    """The campaign's plant-uncertainty factors (``PlantConfig.*_scale``, applied by
    ``build_plant``)."""
    upd = {k: float(ov[k]) for k in _PLANT_SCALES if k in ov}
    return replace(cfg, **upd) if upd else cfg


def _check_aero_scales(plant: PackedPlant, ov: dict) -> None:
    """Aerodynamic factors (even a factor of 1) need the linear aero model."""
    if any(k in ov for k in _AERO_SCALE_KEYS) and int(plant.param("aero_model_code")) != 0:
        name = next(k for k in _AERO_SCALE_KEYS if k in ov)
        raise InputError(name, ov[name], "aerodynamic scale factors need the linear "
                         "aero model (drogue.aero = 'linear')")


# ---------------------------------------------------------------- preparation
@dataclass(frozen=True)
class Prepared:
    """A scenario ready to integrate."""

    scenario: Scenario
    plant: PackedPlant
    x0: np.ndarray
    u_deg: np.ndarray  # initial / fixed actuator setting [deg]
    catenary_joint_ned_m: np.ndarray  # natural catenary ball-joint position [m]
    catenary_source: str
    reference_ned_m: np.ndarray = None  # the station-keeping reference (ball joint) [m]
    controller: ControllerSpec | None = None
    regulator: Any = None
    u_trim_deg: np.ndarray = None
    plant_actuator: ActuatorModel | None = None
    seed: int = 0
    gust_series: Any = None
    forebody: Any = None
    py_controller: Any = None  # a protocols.Controller run between compiled segments
    alpha_ref_rad: float | None = None  # the controller's trim alpha (None: no controller)
    design_actuator: ActuatorModel | None = None  # the nominal actuators the designs know
    py_sensors: Any = None  # sensors (LoopSensors) whose outputs a Python controller reads


CAMPAIGN_PARAMETERS = (
    "turbulence_intensity", "turbulence_scale", "airspeed_kias", "altitude_m",
    "drogue_mass_scale", "hose_mass_scale", "aero_force_scale", "aero_moment_scale",
    "aero_control_scale", "actuator_tau_mismatch", "actuator_rate_mismatch",
    "initial_offset_east_m", "initial_offset_down_m", "receiver_start_north_m",
    "receiver_start_east_m", "receiver_start_down_m", "receiver_closure_mps")


def _apply_scenario_overrides(sc: Scenario, ov: dict) -> Scenario:
    """Overrides that change the scenario itself (flight, initial offset, turbulence)."""
    unknown = [k for k in ov if k not in CAMPAIGN_PARAMETERS]
    if unknown:
        raise InputError(unknown[0], ov[unknown[0]], "not a parameter this runner applies ("
                         + ", ".join(CAMPAIGN_PARAMETERS) + ")")
    upd: dict[str, Any] = {}
    if "airspeed_kias" in ov or "altitude_m" in ov:
        fl = {"airspeed_kias": float(ov.get("airspeed_kias", sc.flight.airspeed_kias)),
              "altitude_ft": float(ov.get("altitude_m", sc.flight.altitude_m)) / FT_M}
        upd["flight"] = sc.flight.model_copy(update=fl)
    ini = {}
    for k, f in (("initial_offset_east_m", "offset_east_m"),
                 ("initial_offset_down_m", "offset_down_m")):
        if k in ov:
            ini[f] = float(ov[k])
    if ini:
        upd["initial"] = sc.initial.model_copy(update=ini)
    if "turbulence_intensity" in ov:
        upd["turbulence"] = sc.turbulence.model_copy(
            update={"intensity": str(ov["turbulence_intensity"])})
    rec = [k for k in ov if k.startswith("receiver_")]
    if rec and not sc.forebody.enabled:
        raise InputError(rec[0], ov[rec[0]], "the scenario has no receiver (forebody.enabled "
                         "= false)")
    if not upd:
        return sc
    # re-validate so that an override outside a section's range is an error naming it
    return scenario_from_dict(_dump(sc.model_copy(update=upd)))


def _dump(sc: Scenario) -> dict:
    d = sc.model_dump(exclude_none=True)
    return d


def prepare(sc: Scenario, seed: int | None = None, control: bool | None = None,
            overrides: dict | None = None, controller: Any = None,
            gusts: Any = None) -> Prepared:
    """Plant, disturbances, controller and initial state of ``sc``.

    ``seed`` overrides ``turbulence.seed``; ``control`` False runs the controller-off case
    (actuators fixed at u_trim, the same reference); ``overrides`` are campaign parameters
    (docs/campaigns.md); ``controller`` a Python controller object (:mod:`paradrogue.protocols`)
    that replaces the scenario's design (its trim, reference and timing are kept); ``gusts``
    a wind source (``at(t_s) -> (n, 3)`` [m/s, NED], disturbances.record.sample_source) in
    place of ``[turbulence]``'s record, applied as ``mode`` and ``apply_to`` say."""
    from .controllers import check_controller, make_controller

    if controller is not None:
        check_controller(controller)
        if not sc.controller.enabled:
            sc = sc.model_copy(update={"controller": sc.controller.model_copy(
                update={"enabled": True})})
    ov = dict(overrides or {})
    sc = _apply_scenario_overrides(sc, ov)
    seed = sc.turbulence.seed if seed is None else int(seed)
    ctrl_on = sc.controller.enabled if control is None else bool(control) and \
        sc.controller.enabled
    c = sc.controller
    u_trim, st_ref = trim_for_offset(sc, c.reference_offset_east_m, c.reference_offset_down_m) \
        if sc.controller.enabled else (np.asarray(sc.actuators.angles_deg(), float), None)
    st_cat = _static(sc, np.full(4, U0_DEG))
    cat = np.asarray(st_cat.joint_ned_m, float)
    ref = cat.copy() if st_ref is None else np.asarray(st_ref.joint_ned_m, float)
    design_act = actuator_model(sc)
    plant_act = design_act
    if "actuator_tau_mismatch" in ov or "actuator_rate_mismatch" in ov:
        plant_act = replace(design_act, tau_s=design_act.tau_s * ov.get(
            "actuator_tau_mismatch", 1.0), rate_max_deg_s=design_act.rate_max_deg_s * ov.get(
            "actuator_rate_mismatch", 1.0))
    if gusts is None:
        gusts = gust_series_for(sc, seed, float(ov.get("turbulence_scale", 1.0)))
    else:
        from ..atmosphere import flight_condition
        from ..disturbances.record import sample_source
        from ..mass import hose_properties

        cover = hose_properties(sc.hose.full_of_fuel).length_m * 1.2 \
            if sc.turbulence.mode == "frozen" else 0.0
        gusts = sample_source(gusts, duration_s=sc.run.duration_s, dt_s=sc.run.dt_s,
                              airspeed_tas_mps=flight_condition(
                                  sc.flight.airspeed_kias, sc.flight.altitude_m
                              ).true_airspeed_mps, cover_aft_m=cover)
    if sc.turbulence.intensity == "none" and "turbulence_scale" in ov:
        pass  # no record to scale: "none" times any factor is none
    start = None
    if any(k.startswith("receiver_start_") for k in ov):
        f = sc.forebody
        start = (-float(ov.get("receiver_start_north_m", -f.start_aft_m)),
                 -float(ov.get("receiver_start_east_m", -f.start_port_m)),
                 float(ov.get("receiver_start_down_m", f.start_below_m)))
    fb = forebody_for(sc, ref, start, ov.get("receiver_closure_mps"))
    plant = build_plant(_scaled_config(plant_config(sc, plant_act, gusts, fb), ov))
    _check_aero_scales(plant, ov)
    ql, qd = np.asarray(st_cat.link_quat), np.asarray(st_cat.drogue_quat)
    # the run starts from the static state of the initial actuator setting (the natural
    # catenary, or the reference trim when offset-holding) plus the initial offset
    if st_ref is not None:
        ql, qd = np.asarray(st_ref.link_quat), np.asarray(st_ref.drogue_quat)
    x0 = initial_state(plant, ql, qd, u_trim, sc.initial.offset_east_m,
                       sc.initial.offset_down_m)
    spec = reg = py = alpha_ref = py_sensors = None
    if sc.controller.enabled:
        reg = None if c.design in ("python", "mpc") else regulator_for(sc, design_act)
        if c.alpha_ref_deg is not None:
            alpha_ref = math.radians(c.alpha_ref_deg)
        elif c.reference_offset_east_m or c.reference_offset_down_m:
            alpha_ref = math.radians(st_ref.alpha_deg)  # the steady state's own alpha
        elif reg is None:
            alpha_ref = math.radians(st_cat.alpha_deg)  # the natural catenary's alpha
        elif c.design.startswith(HOSE_DESIGNS):
            # lqr-hose: no gain on alpha; lqr-ff: the gust estimate needs the model's alpha
            alpha_ref = reg.model.alpha_eq_rad
        else:
            alpha_ref = reg.model.alpha_trim_rad
        if ctrl_on:
            if controller is not None or c.design in ("python", "mpc"):
                if sc.sensors.enabled and controller is None and c.design == "mpc":
                    raise InputError("sensors.enabled", True, "design 'mpc' reads perfect "
                                     "measurements (the sensor models feed the compiled "
                                     "regulators' filter, and a Python controller's "
                                     "meas.sensors)")
                # a Python controller gets the raw sensor outputs in meas.sensors
                py_sensors = sensors_for(sc, seed)
                py = controller if controller is not None else (
                    mpc_controller_for(sc) if c.design == "mpc" else
                    make_controller(c.factory))
            else:
                lead = None  # lqr-ff-lag: the lead the actuator can follow within one period
                if c.design == "lqr-ff-lag":
                    lead = lead_limit_deg(design_act, c.period_s)
                # lqr-ff: the controller knows the strut travel itself (holes 12..1),
                # whatever the plant's clip (docs/closed_loop.md, "lqr-ff")
                travel = (U_MIN_DEG, U_MAX_DEG) if c.design.startswith("lqr-ff") else None
                spec = ControllerSpec(reg.K, u_trim, ref, c.period_s, alpha_ref,
                                      sensors_for(sc, seed), lead, travel)
    return Prepared(sc, plant, x0, np.asarray(u_trim, float), cat, "trim.static_equilibrium",
                    ref, spec, reg, np.asarray(u_trim, float), plant_act, seed, gusts, fb,
                    py, alpha_ref, design_act, py_sensors)


def simulate_prepared(prep: Prepared) -> tuple[SimulationResult, float]:
    """Integrate a prepared scenario: (result, wall time of the integration [s])."""
    sc = prep.scenario
    t0 = time.perf_counter()
    if prep.py_controller is not None:
        from ..dynamics.loop import run_with_controller
        from .controllers import context_for

        if abs(prep.py_controller.period_s - sc.controller.period_s) > 1e-12:
            raise InputError("controller.period_s", prep.py_controller.period_s,
                             f"the controller's period differs from the scenario's "
                             f"controller.period_s = {sc.controller.period_s}")
        sens = None
        if prep.py_sensors is not None:
            n_steps = int(round(sc.run.duration_s / sc.run.dt_s))
            sens = prep.py_sensors.kernel_arrays(n_steps, sc.run.dt_s, sc.controller.period_s)
        raw = run_with_controller(prep.plant, prep.x0, sc.run.duration_s,
                                  prep.py_controller, context_for(prep), sc.run.dt_s,
                                  u_init_deg=prep.u_deg, record_every=sc.run.record_every,
                                  sensors=sens)
    else:
        raw = run(prep.plant, prep.x0, sc.run.duration_s, sc.run.dt_s,
                  u_open_deg=prep.u_deg, controller=prep.controller,
                  record_every=sc.run.record_every)
    wall = time.perf_counter() - t0
    meta = {"scenario": sc.name, "n_links": sc.hose.links, "airspeed_kias": sc.flight.airspeed_kias,
            "altitude_ft": sc.flight.altitude_ft, "dt_s": sc.run.dt_s,
            "joint_model": sc.joint.model, "aero": sc.drogue.aero,
            "true_airspeed_mps": prep.plant.true_airspeed_mps,
            "initial_catenary": prep.catenary_source, "seed": prep.seed,
            "control": prep.controller is not None or prep.py_controller is not None,
            "control_period_s": sc.controller.period_s,
            "turbulence": (sc.turbulence.intensity if sc.turbulence.record is None
                           else f"record {sc.turbulence.record}"),
            "forebody": sc.forebody.enabled,
            "actuators": "ideal" if prep.plant_actuator is None or prep.plant_actuator.is_ideal
            else prep.plant_actuator.name}
    if prep.controller is not None:
        meta["controller"] = sc.controller.design
        meta["sensors"] = prep.controller.sensors is not None
        meta["alpha_ref_deg"] = math.degrees(prep.controller.alpha_ref_rad)
    elif prep.py_controller is not None:
        meta["controller"] = (sc.controller.design if sc.controller.design != "python"
                              else "python") + f" ({type(prep.py_controller).__name__})"
        meta["sensors"] = prep.py_sensors is not None
        meta["alpha_ref_deg"] = math.degrees(prep.alpha_ref_rad)
    res = from_raw_run(raw, meta)
    for k, a in enumerate("ned"):
        res.meta[f"catenary_joint_{a}_m"] = float(prep.catenary_joint_ned_m[k])
        res.meta[f"reference_joint_{a}_m"] = float(prep.reference_ned_m[k])
    for k in range(4):
        res.meta[f"u_trim{k + 1}_deg"] = float(prep.u_trim_deg[k])
    if prep.forebody is not None:
        tip = prep.forebody.approach.probe_tip_ned_m(res.t_s)
        for k, a in enumerate("ned"):
            res.add(f"probe_tip_{a}_m", tip[:, k], "m", f"receiver probe tip, {'NED'[k]}")
        w = prep.forebody.induced_wind_ned_mps(res.t_s, np.column_stack(
            [res[f"joint_{a}_m"] for a in "ned"]))
        for k, a in enumerate("ned"):
            res.add(f"forebody_wind_{a}_mps", w[:, k], "m/s",
                    f"receiver-induced wind at the ball joint, {'NED'[k]}")
    if prep.gust_series is not None:
        g = prep.gust_series.at(res.t_s)
        for k, a in enumerate("ned"):
            res.add(f"gust_{a}_mps", g[:, k], "m/s", f"Dryden gust (uniform part), {'NED'[k]}")
    if raw.sensor_arrays is not None and raw.z_ctrl is not None:
        for k, (nm, un) in enumerate((("e_east", "m"), ("e_down", "m"), ("v_east", "m/s"),
                                      ("v_down", "m/s"))):
            res.add(f"ctrl_{nm}_{un.replace('/', 'p')}", raw.z_ctrl[:, k], un,
                    f"controller's input {nm} (filter estimate, held between samples)")
    from ..metrics import add_error_channels

    add_error_channels(res)
    return res, wall


def run_scenario(sc: Scenario, seed: int | None = None, control: bool | None = None,
                 controller: Any = None, gusts: Any = None
                 ) -> tuple[SimulationResult, float]:
    """Run ``sc`` (closed loop if its controller is enabled and ``control`` is not False;
    ``controller`` a Python controller object replacing the scenario's design):
    (result, wall time of the integration [s])."""
    return simulate_prepared(prepare(sc, seed, control, controller=controller, gusts=gusts))


def controller_for(sc: Scenario, seed: int | None = None):
    """The scenario's built-in regulator as a Python controller object
    (:class:`paradrogue.control.feedback.LinearFeedback`; the protocol of
    :mod:`paradrogue.protocols`), the same law the compiled loop runs."""
    from ..control.feedback import LinearFeedback

    if not sc.controller.enabled:
        raise InputError("controller.enabled", False, "the scenario has no controller")
    if sc.controller.design == "python":
        from .controllers import make_controller

        return make_controller(sc.controller.factory)
    if sc.controller.design == "mpc":
        return mpc_controller_for(sc)
    if sc.sensors.enabled:
        raise InputError("sensors.enabled", True, "the sensor and filter models run with the "
                         "compiled regulators only")
    prep = prepare(sc, seed, True)
    spec = prep.controller
    return LinearFeedback(spec.K, spec.u_trim_deg, spec.alpha_ref_rad, spec.period_s,
                          spec.travel_deg, spec.lead_limit_deg)


# ---------------------------------------------------------------- campaign protocol
def check_campaign(scenario_spec: dict, parameter_names) -> None:
    """Reject a bad scenario or an unsupported parameter before a campaign starts."""
    sc = scenario_from_dict(dict(scenario_spec))
    for name in parameter_names:
        if name not in CAMPAIGN_PARAMETERS:
            raise InputError(name, "(campaign parameter)", "not applied by "
                             "paradrogue.scenarios.run:run_one")
        if name.startswith("receiver_") and not sc.forebody.enabled:
            raise InputError(name, "(campaign parameter)",
                             "the scenario has no receiver (forebody.enabled = false)")
        if name.startswith("aero_") and sc.drogue.aero != "linear":
            raise InputError(name, "(campaign parameter)", "needs drogue.aero = 'linear'")


def run_one(scenario_spec: dict, overrides: dict, seed: int) -> dict[str, Any]:
    """The campaign run function (docs/campaigns.md): the closed-loop metrics of one run of
    ``scenario_spec`` with ``overrides`` applied and turbulence ``seed``."""
    from ..metrics import metrics

    sc = scenario_from_dict(dict(scenario_spec))
    prep = prepare(sc, int(seed) % 2**63, None, overrides)
    res, _ = simulate_prepared(prep)
    # deterministic in the inputs only, so `campaign replay` can compare every metric; the
    # campaign row records the seed and the wall time itself
    m = metrics(res)
    pa = prep.plant_actuator
    m["plant_tau_s"] = float(pa.tau_s)
    m["plant_rate_limit_deg_s"] = None if not math.isfinite(pa.rate_max_deg_s) \
        else float(pa.rate_max_deg_s)
    return m


__all__ = ["Prepared", "prepare", "run_scenario", "simulate_prepared", "run_one",
           "check_campaign", "resolve_scenario", "builtin_names", "trim_for_offset",
           "plant_config", "actuator_model", "regulator_for", "sensors_for", "CAMPAIGN_PARAMETERS",
           "controller_for", "mpc_controller_for",
           "bandwidth_for_rate_hz"]
