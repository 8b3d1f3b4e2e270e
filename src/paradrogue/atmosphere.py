"""ISA atmosphere (ICAO Doc 7488, troposphere and lower stratosphere) and airspeed conversions.

Indicated airspeed is taken equal to calibrated airspeed (no position error). KIAS -> true
airspeed uses the subsonic compressible pitot relation: impact pressure from CAS at
sea-level conditions, then Mach from impact and static pressure at altitude.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

from .errors import check_range
from .memo import BoundedCache
from .units import FT_M, G0_MPS2, KT_MPS

T0_K = 288.15  # [K] sea-level temperature
P0_PA = 101325.0  # [Pa] sea-level pressure
RHO0_KGPM3 = 1.225  # [kg/m^3] sea-level density
LAPSE_K_PER_M = 0.0065  # [K/m] tropospheric lapse rate
R_AIR = 287.05287  # [J/(kg K)]
GAMMA = 1.4
G0 = G0_MPS2  # [m/s^2] standard gravity (units)
H_TROPOPAUSE_M = 11000.0
H_MAX_M = 20000.0
A0_MPS = math.sqrt(GAMMA * R_AIR * T0_K)


@dataclass(frozen=True)
class AtmosphereState:
    """ISA state at one geometric (taken as geopotential) altitude."""

    altitude_m: float  # [m]
    temperature_K: float  # [K]
    pressure_Pa: float  # [Pa]
    density_kgpm3: float  # [kg/m^3]
    speed_of_sound_mps: float  # [m/s]


def isa(altitude_m: float) -> AtmosphereState:
    """ISA at ``altitude_m`` [m], valid from -500 m to 20 km."""
    h = check_range("altitude_m", altitude_m, -500.0, H_MAX_M, "m")
    if h <= H_TROPOPAUSE_M:
        t = T0_K - LAPSE_K_PER_M * h
        p = P0_PA * (t / T0_K) ** (G0 / (LAPSE_K_PER_M * R_AIR))
    else:
        t11 = T0_K - LAPSE_K_PER_M * H_TROPOPAUSE_M
        p11 = P0_PA * (t11 / T0_K) ** (G0 / (LAPSE_K_PER_M * R_AIR))
        t = t11
        p = p11 * math.exp(-G0 * (h - H_TROPOPAUSE_M) / (R_AIR * t11))
    rho = p / (R_AIR * t)
    return AtmosphereState(h, t, p, rho, math.sqrt(GAMMA * R_AIR * t))


@dataclass(frozen=True)
class FlightCondition:
    """Airspeed at altitude: the quantities the drogue model needs."""

    airspeed_kias: float  # [kt] indicated (= calibrated)
    altitude_m: float  # [m]
    true_airspeed_mps: float  # [m/s]
    mach: float  # [-]
    qbar_Pa: float  # [Pa] dynamic pressure 0.5 rho V^2
    density_kgpm3: float  # [kg/m^3]


_FC_CACHE = BoundedCache(4096)


def flight_condition(airspeed_kias: float, altitude_m: float = 0.0) -> FlightCondition:
    """True airspeed, Mach and dynamic pressure for ``airspeed_kias`` [kt] at ``altitude_m`` [m]."""
    # a pure function of two numbers, called several times per run: memoised
    return _FC_CACHE.get_or_make(
        (type(airspeed_kias), airspeed_kias, type(altitude_m), altitude_m),
        lambda: _flight_condition(airspeed_kias, altitude_m))


def _flight_condition(airspeed_kias: float, altitude_m: float) -> FlightCondition:
    kias = check_range("airspeed_kias", airspeed_kias, 0.0, 400.0, "kt")
    atm = isa(altitude_m)
    vc = kias * KT_MPS
    # impact pressure from CAS (sea-level reference), subsonic isentropic pitot relation
    qc = P0_PA * ((1.0 + (GAMMA - 1.0) / 2.0 * (vc / A0_MPS) ** 2) ** (GAMMA / (GAMMA - 1.0)) - 1.0)
    mach = math.sqrt(
        2.0 / (GAMMA - 1.0) * ((qc / atm.pressure_Pa + 1.0) ** ((GAMMA - 1.0) / GAMMA) - 1.0)
    )
    v = mach * atm.speed_of_sound_mps
    return FlightCondition(kias, atm.altitude_m, v, mach, 0.5 * atm.density_kgpm3 * v * v,
                           atm.density_kgpm3)


def altitude_ft_to_m(altitude_ft: float) -> float:
    """Feet to metres, range-checked for the ISA model."""
    h = check_range("altitude_ft", altitude_ft, -1640.0, H_MAX_M / FT_M, "ft")
    return h * FT_M
