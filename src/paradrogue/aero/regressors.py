"""The regressors of the least-squares fit of Eq. 1 (Eqs. 2-6): shared by the fit
(``aero.fit``) and the synthetic wind tunnel's projection (``aero.windtunnel``)."""

from __future__ import annotations

import numpy as np

from .. import paper


def regressors(u_deg: np.ndarray, alpha_deg: np.ndarray, beta_deg: np.ndarray, axis: int,
               u0_deg: float, alpha0_deg: float) -> np.ndarray:
    """The 7 columns of Eq. 4 for one axis: [1, u1-u0, .., u4-u0, a(alpha), b(beta)]."""
    da = alpha_deg - alpha0_deg
    if axis == 0:  # Eqs. 5-6, drag row
        a_col, b_col = np.cos(np.radians(da)), np.cos(np.radians(beta_deg))
    else:
        a_col, b_col = da, beta_deg
    return np.column_stack([np.ones_like(da), u_deg - u0_deg, a_col, b_col])


def design_matrix(u_deg: np.ndarray, alpha_deg: np.ndarray, beta_deg: np.ndarray,
                  u0_deg: float = paper.U0_DEG, alpha0_deg: float = paper.ALPHA0_DEG
                  ) -> np.ndarray:
    """The full A (6N x 42) of Eq. 2, rows run-major (6 axes per run), columns as Eq. 3."""
    n = alpha_deg.size
    a = np.zeros((n, 6, 42))
    for k in range(6):
        r = regressors(u_deg, alpha_deg, beta_deg, k, u0_deg, alpha0_deg)
        a[:, k, k::6] = r
    return a.reshape(6 * n, 42)


__all__ = ["regressors", "design_matrix"]
