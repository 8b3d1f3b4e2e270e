"""Dryden continuous random turbulence (MIL-F-8785C and MIL-HDBK-1797 forms), Sec. IV of the paper.

The paper's "DFRC wind-turbulence model" passes random numbers through shaping filters,
"proportional to the wind turbulence expected for a given altitude and airspeed"; its runs use
moderate turbulence at 125 KIAS. This module gives the Dryden spectra of both published forms,
each paired with its own scale-length rules, and a discrete-time generator that is exact at any
step.

Spectra (one-sided in the spatial frequency Omega [rad/m], integral over 0..inf = sigma^2):

MIL-F-8785C, 3.7.2 (continuous random turbulence), Dryden form:
    Phi_u = sigma_u^2 (2 L_u / pi) / (1 + (L_u Omega)^2)
    Phi_v = sigma_v^2 (L_v / pi) (1 + 3 (L_v Omega)^2) / (1 + (L_v Omega)^2)^2    (w alike)
MIL-HDBK-1797 (Appendix A, Dryden form):
    Phi_u as above
    Phi_v = sigma_v^2 (2 L_v / pi) (1 + 12 (L_v Omega)^2) / (1 + 4 (L_v Omega)^2)^2  (w alike)
The two forms are the same spectra once each uses its own scale lengths: the handbook defines
L_v and L_w half as long (Lu = 2 Lv = 2 Lw), so L_8785C = 2 L_1797 for v and w. The filters
below are built from the 8785C-equivalent lengths; the spectra functions evaluate each form with
its own lengths, so the tests check the equivalence rather than assume it.

Scale lengths and intensities [ft, ft/s] (MIL-F-8785C; the 1797 lengths follow by the rule above):
- low altitude, h < 1000 ft (Figs. 10 and 11, pp. 55-56): L_w = h,
  L_u = L_v = h/(0.177+0.000823h)^1.2;
  sigma_w = 0.1 W20, sigma_u = sigma_v = sigma_w / (0.177 + 0.000823 h)^0.4, W20 the wind speed at
  20 ft: light 15 kt, moderate 30 kt, severe 45 kt (Fig. 11).
- medium/high altitude, h > 2000 ft (3.7.2.1, p. 48): L_u = L_v = L_w = 1750 ft;
  sigma_u = sigma_v = sigma_w from Fig. 7 (p. 49, probability of exceedance vs altitude):
  light 1e-2, moderate 1e-3, severe 1e-5.
- 1000..2000 ft: each sigma and L linearly interpolated between the low-altitude value at 1000 ft
  and the medium/high-altitude value at 2000 ft.
Section, figure and page numbers are those JSBSim cites; the standard itself was not at hand.
The Fig. 7 table is the one JSBSim (FGWinds.cpp, "Figure 7 from p. 49 of MIL-F-8785C") and the
MathWorks Dryden block carry, checked number for number against both.

Angular gusts (MIL-F-8785C 3.7.2, rotary components of the Dryden form; b = span of the vehicle):
    Phi_p(w) = sigma_w^2 / (V L_w) * 0.8 (pi L_w / (4 b))^(1/3) / (1 + (4 b w / (pi V))^2)
    H_q(s) = -(s/V) / (1 + 4 b s / (pi V)) H_w(s)      H_r(s) = +(s/V) / (1 + 3 b s / (pi V)) H_v(s)
Sign convention (ours; the standard states only |H|^2): (p, q, r) is the solid-body rotation rate
of the air that matches the gust gradients, p = dw/dy, q = -dw/dx, r = dv/dx (Etkin), so the
aerodynamic rates of a body are omega_body - omega_gust. With the field frozen and convected aft,
d/dx = (1/V) d/dt, which gives the signs above.

Frames. The standard's u, v, w are along the body axes of a vehicle flying through the field
(x forward, y starboard, z down). Here the vehicle (hose and drogue) flies with the tanker, north
and level, so body axes = tanker NED and ``gust_ned_mps = (u_g, v_g, w_g)``: +north (forward,
i.e. a tailwind gust that lowers the airspeed), +east, +down; ``omega_ned_rad_s = (p_g, q_g, r_g)``
about north, east, down. The air velocity at a point is ``(-V_tas, 0, 0) + gust``
(docs/interfaces.md).

Discretisation. Each filter is a linear system x' = A x + B n with n unit-intensity white noise
(E[n(t) n(s)] = delta(t - s)). Over a step dt, x_{k+1} = Ad x_k + w_k with Ad = expm(A dt) and
w_k ~ N(0, Qd), Qd = int_0^dt expm(A s) B B' expm(A' s) ds computed by Van Loan's method (for
steps much longer than the fastest filter time constant, as Qd = P - Ad P Ad', the same
integral in closed form). The first state is drawn from the stationary covariance P, so every
sample has exactly the spectrum's variance and the sampled process has exactly the (aliased)
continuous spectrum at any dt; no 1/sqrt(dt) scaling is involved, which is where discrete
Dryden generators usually go wrong.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numba as nb
import numpy as np
from scipy.linalg import expm, solve_continuous_lyapunov

from ..errors import InputError, check_positive, check_range, check_seed
from ..memo import BoundedCache
from ..paper import SHROUD_RADIUS_M, TE_STRUT_LENGTH_M
from ..units import FT_M, KT_MPS

SPECS = ("8785c", "1797")
INTENSITIES = ("light", "moderate", "severe")

# MIL-F-8785C Fig. 11: wind speed at 20 ft [kt] for the low-altitude model
W20_KT = {"light": 15.0, "moderate": 30.0, "severe": 45.0}
# probability of exceedance used above 2000 ft (MIL-F-8785C 3.7.2.1 and Fig. 7)
POE = {"light": 1e-2, "moderate": 1e-3, "severe": 1e-5}

# MIL-F-8785C Fig. 7: sigma [ft/s] (sigma_u = sigma_v = sigma_w) vs altitude [ft], one row per
# probability-of-exceedance curve.
POE_ALTITUDES_FT = np.array([500.0, 1750.0, 3750.0, 7500.0, 15000.0, 25000.0, 35000.0, 45000.0,
                             55000.0, 65000.0, 75000.0, 80000.0])
POE_SIGMA_FPS = {
    2e-1: (3.2, 2.2, 1.5, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0),
    1e-1: (4.2, 3.6, 3.3, 1.6, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0),
    1e-2: (6.6, 6.9, 7.4, 6.7, 4.6, 2.7, 0.4, 0.0, 0.0, 0.0, 0.0, 0.0),
    1e-3: (8.6, 9.6, 10.6, 10.1, 8.0, 6.6, 5.0, 4.2, 2.7, 0.0, 0.0, 0.0),
    1e-4: (11.8, 13.0, 16.0, 15.1, 11.6, 9.7, 8.1, 8.2, 7.9, 4.9, 3.2, 2.1),
    1e-5: (15.6, 17.6, 23.0, 23.6, 22.1, 20.0, 16.0, 15.1, 12.1, 7.9, 6.2, 5.1),
    1e-6: (18.7, 21.5, 28.4, 30.2, 30.7, 31.0, 25.2, 23.1, 17.5, 10.7, 8.4, 7.2),
}
L_HIGH_FT = 1750.0  # MIL-F-8785C 3.7.2.1: medium/high-altitude scale length
H_LOW_FT = 1000.0  # upper end of the low-altitude model (3.7.3)
H_HIGH_FT = 2000.0  # lower end of the medium/high-altitude model
ALTITUDE_RANGE_FT = (10.0, 65000.0)  # low-altitude formulas clipped at 10 ft (as JSBSim); ISA top
AIRSPEED_RANGE_KIAS = (40.0, 400.0)
AIRSPEED_RANGE_TAS_MPS = (20.0, 300.0)

# Span b for the rotary gusts: the drogue's canopy diameter. Trailing-edge struts (Table 7,
# 27.5 in) on a 20 deg cone from the shroud's aft rim (docs/conventions.md, mass properties).
DEFAULT_SPAN_M = 2.0 * (SHROUD_RADIUS_M + TE_STRUT_LENGTH_M * math.sin(math.radians(20.0)))


# the paper says "light, moderate, or heavy": heavy is read as the standard's severe
INTENSITY_ALIASES = {"heavy": "severe"}


def _check_choice(fieldname: str, value: str, choices: tuple[str, ...]) -> str:
    v = str(value).lower()
    v = INTENSITY_ALIASES.get(v, v) if fieldname == "intensity" else v
    if v not in choices:
        raise InputError(fieldname, value, f"must be one of {', '.join(choices)}")
    return v


def poe_sigma_mps(poe: float, altitude_ft: float) -> float:
    """MIL-F-8785C Fig. 7: sigma [m/s] for probability of exceedance ``poe`` at ``altitude_ft``,
    linear in altitude between the tabulated points, held beyond the ends."""
    if poe not in POE_SIGMA_FPS:
        raise InputError("probability_of_exceedance", poe,
                         f"must be one of {sorted(POE_SIGMA_FPS)}")
    return float(np.interp(altitude_ft, POE_ALTITUDES_FT, POE_SIGMA_FPS[poe])) * FT_M


def _low_altitude_ft(h_ft: float, w20_fps: float) -> tuple[np.ndarray, np.ndarray]:
    """MIL-F-8785C Figs. 10-11 (low altitude, below 1000 ft): (sigma_uvw [ft/s], L_uvw [ft],
    8785C definition)."""
    k = 0.177 + 0.000823 * h_ft
    sig_w = 0.1 * w20_fps
    sig_uv = sig_w / k**0.4
    l_uv = h_ft / k**1.2
    return np.array([sig_uv, sig_uv, sig_w]), np.array([l_uv, l_uv, h_ft])


@dataclass(frozen=True)
class DrydenParameters:
    """Intensities and scale lengths at one flight condition.

    ``scale_length_m`` follows the selected spec's own definition (for "1797", L_v and L_w are
    half the 8785C values); ``filter_length_m`` is the 8785C-equivalent length the filters use.
    """

    spec: str
    intensity: str
    altitude_m: float
    airspeed_tas_mps: float
    sigma_mps: tuple[float, float, float]
    scale_length_m: tuple[float, float, float]
    span_m: float
    regime: str  # "low", "transition" or "medium/high"

    @property
    def filter_length_m(self) -> np.ndarray:
        """8785C-equivalent (L_u, L_v, L_w) [m]."""
        lengths = np.array(self.scale_length_m, dtype=float)
        if self.spec == "1797":
            lengths[1:] *= 2.0
        return lengths

    def as_dict(self) -> dict:
        """Plain dict for JSON output and metadata."""
        return {
            "spec": self.spec, "intensity": self.intensity, "altitude_m": self.altitude_m,
            "airspeed_tas_mps": self.airspeed_tas_mps, "sigma_mps": list(self.sigma_mps),
            "scale_length_m": list(self.scale_length_m), "span_m": self.span_m,
            "regime": self.regime,
        }


_PARAMS_CACHE = BoundedCache(1024)


def dryden_parameters(intensity: str = "moderate", spec: str = "8785c", *,
                      altitude_m: float, airspeed_tas_mps: float,
                      span_m: float = DEFAULT_SPAN_M) -> DrydenParameters:
    """Sigmas and scale lengths of the standard at ``altitude_m`` [m] (above ground) and true
    airspeed ``airspeed_tas_mps`` [m/s] (memoised: a pure function, called for every run)."""
    args = (intensity, spec, altitude_m, airspeed_tas_mps, span_m)
    return _PARAMS_CACHE.get_or_make(tuple((type(a), a) for a in args),
                                     lambda: _dryden_parameters(*args))


def _dryden_parameters(intensity: str, spec: str, altitude_m: float, airspeed_tas_mps: float,
                       span_m: float) -> DrydenParameters:
    intensity = _check_choice("intensity", intensity, INTENSITIES)
    spec = _check_choice("spec", spec, SPECS)
    h_ft = check_range("altitude_ft", altitude_m / FT_M, *ALTITUDE_RANGE_FT, "ft")
    v = check_range("airspeed_tas_mps", airspeed_tas_mps, *AIRSPEED_RANGE_TAS_MPS, "m/s")
    b = check_positive("span_m", span_m, "m")
    w20_fps = W20_KT[intensity] * KT_MPS / FT_M
    if h_ft <= H_LOW_FT:
        sig_fps, l_ft = _low_altitude_ft(h_ft, w20_fps)
        regime = "low"
    else:
        sig_hi = poe_sigma_mps(POE[intensity], max(h_ft, H_HIGH_FT)) / FT_M
        if h_ft >= H_HIGH_FT:
            sig_fps, l_ft = np.full(3, sig_hi), np.full(3, L_HIGH_FT)
            regime = "medium/high"
        else:  # linear interpolation between the models at 1000 ft and 2000 ft
            s_lo, l_lo = _low_altitude_ft(H_LOW_FT, w20_fps)
            f = (h_ft - H_LOW_FT) / (H_HIGH_FT - H_LOW_FT)
            sig_fps = s_lo + f * (sig_hi - s_lo)
            l_ft = l_lo + f * (L_HIGH_FT - l_lo)
            regime = "transition"
    l_m = l_ft * FT_M
    if spec == "1797":  # MIL-HDBK-1797: L_u = 2 L_v = 2 L_w (low altitude: 2 L_w = h)
        l_m = np.array([l_m[0], 0.5 * l_m[1], 0.5 * l_m[2]])
    sig_m = sig_fps * FT_M
    return DrydenParameters(spec, intensity, h_ft * FT_M, v,
                            tuple(float(s) for s in sig_m), tuple(float(x) for x in l_m),
                            b, regime)


# ---------------------------------------------------------------- analytic spectra
def velocity_psd(params: DrydenParameters, omega_rad_s: np.ndarray) -> np.ndarray:
    """One-sided temporal PSD [(m/s)^2 / (rad/s)] of u, v, w at circular frequency ``omega``,
    evaluated with the selected spec's own formula and scale lengths; shape (n, 3).

    Phi(omega) = Phi(Omega) / V with Omega = omega / V; integral over omega in 0..inf = sigma^2.
    """
    w = np.asarray(omega_rad_s, dtype=float)
    v = params.airspeed_tas_mps
    out = np.empty((w.size, 3))
    su, sv, sw = params.sigma_mps
    lu, lv, lw = params.scale_length_m
    x = (lu * w / v) ** 2
    out[:, 0] = su**2 * 2.0 * lu / (math.pi * v) / (1.0 + x)
    for j, (s, ell) in enumerate(((sv, lv), (sw, lw)), start=1):
        x = (ell * w / v) ** 2
        if params.spec == "8785c":
            out[:, j] = s**2 * ell / (math.pi * v) * (1.0 + 3.0 * x) / (1.0 + x) ** 2
        else:
            out[:, j] = s**2 * 2.0 * ell / (math.pi * v) * (1.0 + 12.0 * x) / (1.0 + 4.0 * x) ** 2
    return out


def angular_psd(params: DrydenParameters, omega_rad_s: np.ndarray) -> np.ndarray:
    """One-sided temporal PSD [(rad/s)^2 / (rad/s)] of p, q, r (MIL-F-8785C rotary components
    of the Dryden form, with the 8785C-equivalent L_v, L_w); shape (n, 3)."""
    w = np.asarray(omega_rad_s, dtype=float)
    v, b = params.airspeed_tas_mps, params.span_m
    lw = params.filter_length_m[2]
    sw = params.sigma_mps[2]
    out = np.empty((w.size, 3))
    out[:, 0] = (sw**2 / (v * lw) * 0.8 * (math.pi * lw / (4.0 * b)) ** (1.0 / 3.0)
                 / (1.0 + (4.0 * b * w / (math.pi * v)) ** 2))
    vel = velocity_psd(params, w)
    out[:, 1] = (w / v) ** 2 / (1.0 + (4.0 * b * w / (math.pi * v)) ** 2) * vel[:, 2]
    out[:, 2] = (w / v) ** 2 / (1.0 + (3.0 * b * w / (math.pi * v)) ** 2) * vel[:, 1]
    return out


def velocity_autocorrelation(params: DrydenParameters, tau_s: np.ndarray) -> np.ndarray:
    """Analytic autocovariance [(m/s)^2] of u, v, w at lag ``tau``; shape (n, 3).
    Longitudinal: sigma^2 exp(-xi/L); transverse: sigma^2 (1 - xi/(2L)) exp(-xi/L), xi = V |tau|,
    with the 8785C-equivalent lengths."""
    xi = params.airspeed_tas_mps * np.abs(np.asarray(tau_s, dtype=float))
    lu, lv, lw = params.filter_length_m
    su, sv, sw = params.sigma_mps
    out = np.empty((xi.size, 3))
    out[:, 0] = su**2 * np.exp(-xi / lu)
    out[:, 1] = sv**2 * (1.0 - xi / (2.0 * lv)) * np.exp(-xi / lv)
    out[:, 2] = sw**2 * (1.0 - xi / (2.0 * lw)) * np.exp(-xi / lw)
    return out


# ---------------------------------------------------------------- shaping filters
N_STATES = 8  # u(1), v(2), w(2), p(1), q-lag(1), r-lag(1)
N_NOISE = 4  # independent unit white noises driving u, v, w, p


def continuous_model(params: DrydenParameters) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """(A, B, C) of the shaping filters driven by unit-intensity white noise.

    Outputs y = C x = (u, v, w, p, q, r). |H(j omega)|^2 = pi Phi(omega) because a
    unit-intensity noise has a one-sided PSD of 1/pi per rad/s.
    """
    v = params.airspeed_tas_mps
    b = params.span_m
    lu, lv, lw = params.filter_length_m
    su, sv, sw = params.sigma_mps
    a = np.zeros((N_STATES, N_STATES))
    bm = np.zeros((N_STATES, N_NOISE))
    c = np.zeros((6, N_STATES))
    # u: H = sigma sqrt(2 L / V) / (1 + (L/V) s)
    tu = lu / v
    a[0, 0] = -1.0 / tu
    bm[0, 0] = su * math.sqrt(2.0 * tu) / tu
    c[0, 0] = 1.0
    # v, w: H = sigma sqrt(L/V) (1 + sqrt(3) (L/V) s) / (1 + (L/V) s)^2, controllable canonical
    for i0, out_row, noise, s, ell in ((1, 1, 1, sv, lv), (3, 2, 2, sw, lw)):
        t = ell / v
        k = s * math.sqrt(t)
        a[i0, i0 + 1] = 1.0
        a[i0 + 1, i0] = -1.0 / t**2
        a[i0 + 1, i0 + 1] = -2.0 / t
        bm[i0 + 1, noise] = 1.0
        c[out_row, i0] = k / t**2
        c[out_row, i0 + 1] = k * math.sqrt(3.0) / t
    # p: H = sigma_w sqrt(0.8 pi / (V L_w)) (pi L_w / (4 b))^(1/6) / (1 + T_p s), T_p = 4b/(pi V)
    tp = 4.0 * b / (math.pi * v)
    a[5, 5] = -1.0 / tp
    bm[5, 3] = sw * math.sqrt(0.8 * math.pi / (v * lw)) * (math.pi * lw / (4.0 * b)) ** (1 / 6) / tp
    c[3, 5] = 1.0
    # q = -(s/V)/(1 + T_q s) w = -(w - z)/(V T_q) with z' = (w - z)/T_q, T_q = 4b/(pi V)
    # r = +(s/V)/(1 + T_r s) v = +(v - z)/(V T_r) with z' = (v - z)/T_r, T_r = 3b/(pi V)
    for row, out_row, src_row, t, sign in ((6, 4, 2, 4.0 * b / (math.pi * v), -1.0),
                                           (7, 5, 1, 3.0 * b / (math.pi * v), 1.0)):
        a[row, :] += c[src_row, :] / t
        a[row, row] -= 1.0 / t
        c[out_row, :] = sign * c[src_row, :] / (v * t)
        c[out_row, row] -= sign / (v * t)
    return a, bm, c


def discretize(a: np.ndarray, bm: np.ndarray, dt_s: float,
               method: str = "auto") -> tuple[np.ndarray, np.ndarray]:
    """Exact zero-order discretisation of x' = A x + B n (n unit white noise): (Ad, Qd).

    ``method="vanloan"``: Van Loan's matrix exponential (C. F. Van Loan, IEEE TAC 23(3), 1978).
    ``method="stationary"``: Qd = P - Ad P Ad' with P the stationary covariance, the same
    integral in closed form for a stable A; used by ``"auto"`` when max|eig(A)| dt > 10, where
    Van Loan's expm(-A dt) overflows (the rotary filters' time constants are ~0.01 s).
    """
    dt = check_positive("dt_s", dt_s, "s")
    n = a.shape[0]
    ad = expm(a * dt)
    if method == "auto":
        method = "vanloan" if np.max(np.abs(np.linalg.eigvals(a))) * dt <= 10.0 else "stationary"
    if method == "vanloan":
        m = np.zeros((2 * n, 2 * n))
        m[:n, :n] = -a
        m[:n, n:] = bm @ bm.T
        m[n:, n:] = a.T
        e = expm(m * dt)
        qd = e[n:, n:].T @ e[:n, n:]
    elif method == "stationary":
        p = stationary_covariance(a, bm)
        qd = p - ad @ p @ ad.T
    else:
        raise InputError("method", method, "must be auto, vanloan or stationary")
    return ad, 0.5 * (qd + qd.T)


def stationary_covariance(a: np.ndarray, bm: np.ndarray) -> np.ndarray:
    """P with A P + P A' + B B' = 0 (the stationary state covariance)."""
    p = solve_continuous_lyapunov(a, -bm @ bm.T)
    return 0.5 * (p + p.T)


def _psd_factor(q: np.ndarray) -> np.ndarray:
    """F with F F' = q for a symmetric positive semi-definite q."""
    w, v = np.linalg.eigh(q)
    return v * np.sqrt(np.clip(w, 0.0, None))


@nb.njit(cache=True, no_cfunc_wrapper=True)
def _propagate(ad, g, x0, z, x_out):
    """x_out[0] = x0; x_out[k+1] = ad x_out[k] + g z[k] (state recursion)."""
    n, m = x_out.shape
    for j in range(m):
        x_out[0, j] = x0[j]
    for k in range(n - 1):
        for i in range(m):
            acc = 0.0
            for j in range(m):
                acc += ad[i, j] * x_out[k, j] + g[i, j] * z[k, j]
            x_out[k + 1, i] = acc


# ---------------------------------------------------------------- series
@dataclass(frozen=True)
class GustSeries:
    """A turbulence record sampled at a fixed step, in tanker NED (see module docstring).

    Consumers interpolate linearly in time. Uniform mode: every point sees ``series(t)``.
    Frozen mode (field convected aft at V_tas): a point at ``r_north`` sees
    ``series(t + r_north / V_tas)``; hose points aft of the tanker (r_north < 0) need the record
    to start at ``t_s[0] <= min(r_north) / V_tas``, which :func:`generate_gusts` gives with
    ``cover_aft_m``.
    """

    t_s: np.ndarray  # (n,)
    gust_ned_mps: np.ndarray  # (n, 3)
    omega_ned_rad_s: np.ndarray | None  # (n, 3) or None
    params: DrydenParameters
    seed: int
    dt_s: float
    meta: dict = field(default_factory=dict)

    def at(self, t_s: float | np.ndarray, r_north_m: float = 0.0,
           frozen: bool = False) -> np.ndarray:
        """Gust [m/s] at time ``t_s`` for a point ``r_north_m`` north of the refueling point,
        uniform (``frozen=False``) or frozen-field; linear interpolation, held beyond the ends."""
        t = np.asarray(t_s, dtype=float)
        if frozen:
            t = t + r_north_m / self.params.airspeed_tas_mps
        return np.stack([np.interp(t, self.t_s, self.gust_ned_mps[:, j]) for j in range(3)],
                        axis=-1)


_FILTER_CACHE = BoundedCache(64)


def _filters(params: DrydenParameters, dt_s: float):
    """The seed-independent part of :func:`generate_gusts`: (Ad, F_Qd, F_P, C), the discrete
    transition, the factors of the discrete noise and stationary covariances, and the output
    matrix. Cached per (params, dt_s) (callers must not modify them): a campaign's runs
    differ in the seed only, and the same inputs give the same arrays, so the records are
    unchanged bit for bit.
    """
    def make():
        a, bm, c = continuous_model(params)
        ad, qd = discretize(a, bm, dt_s)
        p = stationary_covariance(a, bm)
        return (ad, _psd_factor(qd), _psd_factor(p), c)

    # unhashable parameters (e.g. a list field): not cached
    return _FILTER_CACHE.get_or_make((params, dt_s), make)


def generate_gusts(params: DrydenParameters, duration_s: float = 20.0, dt_s: float = 0.025,
                   seed: int = 0, *, angular: bool = False, t_start_s: float | None = None,
                   cover_aft_m: float = 0.0) -> GustSeries:
    """Sample the Dryden filters exactly at step ``dt_s`` from ``t_start_s`` to ``duration_s``.

    The record starts at ``t_start_s`` if given, otherwise at ``-cover_aft_m / V_tas`` rounded
    down to a whole step (so the frozen-field mode covers points ``cover_aft_m`` aft of the
    refueling point), and always includes t = 0 as a sample when the start is a whole number of
    steps before it. The same ``seed`` and arguments give the same record; the linear gusts do
    not depend on ``angular`` (the rotary filters always run; they are only dropped on output).
    """
    dt = check_positive("dt_s", dt_s, "s")
    duration = check_positive("duration_s", duration_s, "s")
    cover = check_range("cover_aft_m", cover_aft_m, 0.0, None, "m")
    seed = check_seed("seed", seed)
    if t_start_s is None:
        t0 = -math.ceil(cover / params.airspeed_tas_mps / dt - 1e-9) * dt
    else:
        t0 = min(float(t_start_s), 0.0)
    n = int(round((duration - t0) / dt)) + 1
    if n > 50_000_000:
        raise InputError("duration_s", duration_s, f"needs {n} samples at dt = {dt} s (> 5e7)")
    if n < 2:
        raise InputError("duration_s", duration_s, f"shorter than one step dt = {dt} s")
    ad, g_qd, g_p, c = _filters(params, dt)
    rng = np.random.default_rng(int(seed))
    x0 = g_p @ rng.standard_normal(N_STATES)
    z = rng.standard_normal((n - 1, N_STATES))
    x = np.empty((n, N_STATES))
    _propagate(ad, g_qd, x0, z, x)
    y = x @ c.T
    t = t0 + dt * np.arange(n)
    return GustSeries(t, np.ascontiguousarray(y[:, 0:3]),
                      np.ascontiguousarray(y[:, 3:6]) if angular else None,
                      params, int(seed), dt,
                      {"method": "exact discretisation (expm + Van Loan), stationary start"})
