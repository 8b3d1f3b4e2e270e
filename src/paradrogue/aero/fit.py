"""Least-squares fit of the 42 parameters of Eq. 1 to wind-tunnel data (Eqs. 2-7).

    A_{6N x 42} x_{42} = b_{6N}                                                 (Eq. 2)

x = [C0; Cu1; Cu2; Cu3; Cu4; Calpha; Cbeta] (Eq. 3), each a 6-vector in ``paper.AXES`` order.
The 6x42 block of row i is [I, I(u1-u0), I(u2-u0), I(u3-u0), I(u4-u0), A_alpha_i, A_beta_i]
(Eq. 4, columns in the order of Eq. 3), where A_alpha and A_beta are diagonal with
cos(alpha - alpha0) and cos(beta) for drag and (alpha - alpha0), beta [deg] for the others
(Eqs. 5-6).

Before the fit, every row in which actuator 1 is off hole 9 is reflected about the drogue's
X-Z plane to synthesise actuator-3 data (Sec. III.A): u1 <-> u3, beta -> -beta, and C_Y, C_rm,
C_ym change sign. Optionally (default, as the paper's Table 2 has C_rm0 = 0 "after the
rolling moment bias was removed", Sec. II.A) the rolling-moment bias is estimated from the
baseline rows (all struts at hole 9: C_rm = bias + slope*beta) and subtracted first;
otherwise the reflected rows would carry the bias with the opposite sign.

Solving: A is block-diagonal by axis after a permutation, so the 42-parameter problem is six
7-parameter problems; we solve each with an SVD-based least squares (``numpy.linalg.lstsq``),
not the normal equations of Eq. 7, which square the condition number.

Conditioning: over the tested angles cos(alpha - alpha0) and cos(beta) differ from 1 by at
most 1.4e-3 and 1.5e-2, so the drag columns [1, cos(alpha-alpha0), cos(beta)] are nearly
collinear. Only the sum C_D0 + C_Dalpha + C_Dbeta (the x-force at trim) and the curvatures
C_Dalpha, C_Dbeta (through 1 - cos ~ angle^2/2) are identified; C_D0 inherits the
uncertainty of both. The result reports the condition numbers and the standard errors.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .. import paper
from ..errors import InputError
from .linear import LinearAero
from .regressors import design_matrix, regressors  # noqa: F401  (re-exported)
from .windtunnel import MIRROR_SIGN, WindTunnelData

AX_SHORT = ("D", "Y", "L", "rm", "pm", "ym")
GROUPS = ("0", "u1", "u2", "u3", "u4", "alpha", "beta")
# parameter names in the order of x (Eq. 3): C_D0.., C_Du1.., ..., C_Dalpha.., C_Dbeta..
PARAM_NAMES = tuple(f"C_{a}{g}" for g in GROUPS for a in AX_SHORT)



def reflect_actuator1(data: WindTunnelData, u0_deg: float) -> tuple[np.ndarray, ...]:
    """Rows with u1 off hole 9 reflected about the X-Z plane: (u, alpha, beta, coeffs)."""
    sel = np.abs(data.u_deg[:, 0] - u0_deg) > 1e-9
    u = data.u_deg[sel][:, [2, 1, 0, 3]]
    return u, data.alpha_deg[sel], -data.beta_deg[sel], data.coeffs[sel] * MIRROR_SIGN


@dataclass(frozen=True)
class FitResult:
    """The 42 fitted parameters, their standard errors, fit quality and conditioning.

    ``std_error`` is the usual residual-based estimate with independent rows: it counts model
    error (the nonlinearities) as noise, so it is conservative where those dominate, and it
    ignores that the reflected rows repeat the measured noise and the roll-bias estimate's
    own error, so it is optimistic (by up to ~3x on the synthetic set) for C_rm0 and C_rmu3.
    """

    x: np.ndarray  # (42,) in the order of PARAM_NAMES (Eq. 3), paper units
    std_error: np.ndarray  # (42,) 1-sigma from residual variance per axis
    rms: np.ndarray  # (6,) RMS residual on the measured rows, paper units
    rel_rms: np.ndarray  # (6,) rms / RMS of the measured values
    rel_max: np.ndarray  # (6,) max |residual| / max |measured value|
    cond: np.ndarray  # (6,) 2-norm condition number of each axis block (columns scaled)
    drag_trim_sum: float  # C_D0 + C_Dalpha + C_Dbeta [ft^2]
    drag_trim_sum_std_error: float
    roll_bias_ft3: float  # subtracted before the fit (0 if not removed)
    n_measured: int
    n_reflected: int
    u0_deg: float
    alpha0_deg: float

    @property
    def parameters(self) -> dict[str, float]:
        return dict(zip(PARAM_NAMES, self.x.tolist(), strict=True))

    @property
    def standard_errors(self) -> dict[str, float]:
        return dict(zip(PARAM_NAMES, self.std_error.tolist(), strict=True))

    def to_linear_aero(self) -> LinearAero:
        """The fitted model as a :class:`LinearAero` (Eq. 1)."""
        xm = self.x.reshape(7, 6)
        return LinearAero(c0=xm[0].copy(), cu=xm[1:5].T.copy(), calpha=xm[5].copy(),
                          cbeta=xm[6].copy(), u0_deg=self.u0_deg, alpha0_deg=self.alpha0_deg)

    def quality(self) -> dict[str, dict[str, float]]:
        return {ax: {"rms": float(self.rms[k]), "rel_rms": float(self.rel_rms[k]),
                     "rel_max": float(self.rel_max[k])} for k, ax in enumerate(paper.AXES)}


def fit(data: WindTunnelData, *, reflect: bool = True, remove_roll_bias: bool = True,
        u0_deg: float = paper.U0_DEG, alpha0_deg: float = paper.ALPHA0_DEG) -> FitResult:
    """Fit Eq. 1's 42 parameters to ``data`` (Eqs. 2-7) with the paper's actuator-1 reflection."""
    if len(data) < 8:
        raise InputError("data", f"{len(data)} rows", "too few rows to fit 7 parameters per axis")
    coeffs = data.coeffs.copy()
    bias = 0.0
    if remove_roll_bias:
        base = np.all(np.abs(data.u_deg - u0_deg) < 1e-9, axis=1)
        if base.sum() < 2:
            raise InputError("data", "no baseline rows",
                             "the roll-bias estimate needs rows with all struts at hole 9 "
                             "(or fit with remove_roll_bias=False)")
        g = np.column_stack([np.ones(base.sum()), data.beta_deg[base]])
        bias = float(np.linalg.lstsq(g, coeffs[base, 3], rcond=None)[0][0])
        coeffs[:, 3] -= bias
    measured = WindTunnelData(data.u_deg, data.alpha_deg, data.beta_deg, data.qbar_psf, coeffs)
    u, a, b, c = data.u_deg, data.alpha_deg, data.beta_deg, coeffs
    n_ref = 0
    if reflect:
        ru, ra, rb, rc = reflect_actuator1(measured, u0_deg)
        n_ref = ra.size
        u, a, b, c = (np.vstack([u, ru]), np.concatenate([a, ra]), np.concatenate([b, rb]),
                      np.vstack([c, rc]))
    x = np.zeros((7, 6))
    se = np.zeros((7, 6))
    cond = np.zeros(6)
    trim_sum, trim_se = 0.0, 0.0
    for k in range(6):
        r = regressors(u, a, b, k, u0_deg, alpha0_deg)
        scale = np.linalg.norm(r, axis=0)
        if np.any(scale == 0.0):
            missing = [PARAM_NAMES[6 * j + k] for j in np.flatnonzero(scale == 0.0)]
            raise InputError("data", ", ".join(missing), "not excited by any row: cannot fit")
        rs = r / scale
        sol, _, rank, sv = np.linalg.lstsq(rs, c[:, k], rcond=None)
        if rank < 7:
            raise InputError("data", f"rank {rank} for axis {paper.AXES[k]}",
                             "the test matrix does not determine all 7 parameters")
        cond[k] = sv[0] / sv[-1]
        xk = sol / scale
        res = c[:, k] - r @ xk
        dof = max(r.shape[0] - 7, 1)
        s2 = float(res @ res) / dof
        cov = s2 * np.linalg.inv(rs.T @ rs) / np.outer(scale, scale)
        x[:, k] = xk
        se[:, k] = np.sqrt(np.diag(cov))
        if k == 0:
            w = np.array([1.0, 0, 0, 0, 0, 1.0, 1.0])
            trim_sum, trim_se = float(w @ xk), float(np.sqrt(w @ cov @ w))
    # fit quality on the measured (not reflected) rows, as the paper compares with its data
    pred = np.column_stack([
        regressors(data.u_deg, data.alpha_deg, data.beta_deg, k, u0_deg, alpha0_deg) @ x[:, k]
        for k in range(6)])
    res = coeffs - pred
    rms = np.sqrt(np.mean(res**2, axis=0))
    rel_rms = rms / np.sqrt(np.mean(coeffs**2, axis=0))
    rel_max = np.max(np.abs(res), axis=0) / np.max(np.abs(coeffs), axis=0)
    return FitResult(x.ravel(), se.ravel(), rms, rel_rms, rel_max, cond, trim_sum, trim_se,
                     bias, len(data), n_ref, u0_deg, alpha0_deg)


def paper_parameters() -> np.ndarray:
    """Tables 2-5 as the 42-vector x of Eq. 3 (order of PARAM_NAMES)."""
    return np.concatenate([paper.TABLE2_C0, paper.TABLE3_CU.T.ravel(), paper.TABLE4_CALPHA,
                           paper.TABLE5_CBETA])


__all__ = ["fit", "FitResult", "PARAM_NAMES", "design_matrix", "reflect_actuator1",
           "paper_parameters", "regressors"]
