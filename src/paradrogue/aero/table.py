"""Table-lookup drogue aerodynamics (Sec. II.A, Fig. 9): linear interpolation in
(strut separation angle, alpha, beta) of wind-tunnel coefficients.

    C(u, alpha, beta) = base(alpha, beta) + sum_i delta_i(u_i, alpha, beta)

base is the all-struts-at-hole-9 data on the (alpha, beta) grid; delta_i(u, alpha, beta) is the
increment measured with actuator i at separation angle u and the others at hole 9
(superposition of single-actuator increments, docs/interfaces.md). Actuator 3 is not taken
from its own few test points but, as in the paper (Sec. III.A), from actuator 1 reflected
about the X-Z plane: delta_3(u, alpha, beta) = M delta_1(u, alpha, -beta), M = diag(1, -1, 1,
-1, 1, -1). With ``symmetrize`` (default) base, delta_2 and delta_4 are replaced by their
mirror-symmetric parts f(alpha, beta) -> (f(alpha, beta) + M f(alpha, -beta)) / 2, the
paper's "inherent assumption that the drogue is symmetric about the vertical axis"; this
also removes the rolling-moment bias, as Table 2 (C_rm0 = 0) does.

Extrapolation rule: in alpha and beta, linear extrapolation from the edge cells (the paper:
"valid from 0 to 5 deg and is interpolated beyond these points", likewise -10..10 deg in
beta); the separation angle is clamped to the travel, holes 12..1 (23.00..50.03 deg).
Evaluation is bilinear in (alpha, beta) for base and trilinear in (u, alpha, beta) for each
delta. 1 or 3 strut arms per quadrant scale the deltas by 0.68 or 1.38 (Sec. II.C).
"""

from __future__ import annotations

from dataclasses import dataclass

import numba as nb
import numpy as np

from .. import paper
from ..errors import InputError, check_finite
from ..units import DEG_RAD
from .linear import AeroModel, KernelAero, LinearAero, check_array
from .struts import check_separation_angles, strut_scale
from .windtunnel import DEFAULT_SEED, MIRROR_SIGN, WindTunnelData, generate


@nb.njit(cache=True, no_cfunc_wrapper=True)
def _locate(grid, x):
    """Cell index i (0..n-2) and fraction t with x = grid[i] + t (grid[i+1] - grid[i]);
    outside the grid the edge cell is used with t < 0 or t > 1 (linear extrapolation)."""
    n = grid.size
    i = 0
    if x >= grid[n - 1]:
        i = n - 2
    elif x > grid[0]:
        i = np.searchsorted(grid, x, side="right") - 1
        if i > n - 2:
            i = n - 2
    t = (x - grid[i]) / (grid[i + 1] - grid[i])
    return i, t


@nb.njit(cache=True, no_cfunc_wrapper=True)
def table_coefficients(u_grid_deg, alpha_grid_deg, beta_grid_deg, base, delta, u_deg,
                       alpha_rad, beta_rad, out):
    """Coefficients (paper units) into ``out`` (6,): base(alpha, beta) + sum_i delta_i."""
    a_deg = alpha_rad * 57.29577951308232
    b_deg = beta_rad * 57.29577951308232
    ia, ta = _locate(alpha_grid_deg, a_deg)
    ib, tb = _locate(beta_grid_deg, b_deg)
    w00 = (1.0 - ta) * (1.0 - tb)
    w01 = (1.0 - ta) * tb
    w10 = ta * (1.0 - tb)
    w11 = ta * tb
    for k in range(6):
        out[k] = (w00 * base[ia, ib, k] + w01 * base[ia, ib + 1, k]
                  + w10 * base[ia + 1, ib, k] + w11 * base[ia + 1, ib + 1, k])
    nu = u_grid_deg.size
    for j in range(4):
        u = min(max(u_deg[j], u_grid_deg[0]), u_grid_deg[nu - 1])  # clamp to the travel
        iu, tu = _locate(u_grid_deg, u)
        d = delta[j]
        for k in range(6):
            lo = (w00 * d[iu, ia, ib, k] + w01 * d[iu, ia, ib + 1, k]
                  + w10 * d[iu, ia + 1, ib, k] + w11 * d[iu, ia + 1, ib + 1, k])
            hi = (w00 * d[iu + 1, ia, ib, k] + w01 * d[iu + 1, ia, ib + 1, k]
                  + w10 * d[iu + 1, ia + 1, ib, k] + w11 * d[iu + 1, ia + 1, ib + 1, k])
            out[k] += (1.0 - tu) * lo + tu * hi


@nb.njit(cache=True, no_cfunc_wrapper=True)
def table_loads(u_grid_deg, alpha_grid_deg, beta_grid_deg, base, delta, u_deg, alpha_rad,
                beta_rad, qbar_pa, to_si, out):
    """Body-axis force [N] (out[0:3]) and moment about the ball joint [N m] (out[3:6])."""
    table_coefficients(u_grid_deg, alpha_grid_deg, beta_grid_deg, base, delta, u_deg,
                       alpha_rad, beta_rad, out)
    for k in range(6):
        out[k] *= qbar_pa * to_si[k]


def _mirror_beta(f: np.ndarray) -> np.ndarray:
    """M f(alpha, -beta) on a symmetric beta grid (beta is axis -2, coefficients axis -1)."""
    return f[..., ::-1, :] * MIRROR_SIGN


_DEFAULT_CACHE: dict[int, TableAero] = {}


@dataclass(frozen=True)
class TableAero(AeroModel):
    """Linearly interpolated coefficient tables (paper units), see the module docstring."""

    u_grid_deg: np.ndarray  # (nu,) increasing separation angles [deg]
    alpha_grid_deg: np.ndarray  # (na,) increasing
    beta_grid_deg: np.ndarray  # (nb,) increasing
    base: np.ndarray  # (na, nb, 6)
    delta: np.ndarray  # (4, nu, na, nb, 6), already scaled for the strut-arm count
    struts: int = 2

    def __post_init__(self) -> None:
        # a table built in Python is checked once, here: the compiled lookup assumes strictly
        # increasing breakpoints (it divides by their spacing) and finite entries
        grids = []
        for name in ("u_grid_deg", "alpha_grid_deg", "beta_grid_deg"):
            g = check_array(f"TableAero.{name}", getattr(self, name), (None,))
            if g.size < 2:
                raise InputError(f"TableAero.{name}", g.tolist(), "needs at least 2 "
                                 "breakpoints")
            if np.any(np.diff(g) <= 0.0):
                k = int(np.flatnonzero(np.diff(g) <= 0.0)[0])
                raise InputError(f"TableAero.{name}", g.tolist(), f"must increase strictly "
                                 f"(entry {k + 1}: {g[k + 1]:g} after {g[k]:g})")
            grids.append(g.size)
        nu, na, nb_ = grids
        check_array("TableAero.base", self.base, (na, nb_, 6))
        check_array("TableAero.delta", self.delta, (4, nu, na, nb_, 6))

    @classmethod
    def from_data(cls, data: WindTunnelData, struts: int = 2, symmetrize: bool = True,
                  u0_deg: float = paper.U0_DEG) -> TableAero:
        """Build the tables from a wind-tunnel data set with single-actuator sweeps of
        actuators 1, 2 and 4 over holes 1-12 on the full (alpha, beta) grid."""
        scale = strut_scale(struts)
        off = np.abs(data.u_deg - u0_deg) > 1e-9
        base_rows = ~off.any(axis=1)
        if not base_rows.any():
            raise InputError("data", "no baseline rows", "need rows with all struts at hole 9")
        a_grid = np.unique(data.alpha_deg[base_rows])
        b_grid = np.unique(data.beta_deg[base_rows])
        if a_grid.size < 2 or b_grid.size < 2:
            raise InputError("data", f"{a_grid.size} x {b_grid.size} baseline grid",
                             "need at least 2 alpha and 2 beta values")
        if not np.allclose(b_grid, -b_grid[::-1]):
            raise InputError("beta_deg", b_grid.tolist(),
                             "the beta grid must be symmetric about 0 for the X-Z reflection")
        base = cls._grid(data, base_rows, a_grid, b_grid, "baseline (all at hole 9)")
        u_grid = np.sort(paper.TABLE1_SEPARATION_DEG)
        delta = np.zeros((4, u_grid.size, a_grid.size, b_grid.size, 6))
        for j in (0, 1, 3):
            others = np.delete(off, j, axis=1).any(axis=1)
            for k, ang in enumerate(u_grid):
                if abs(ang - u0_deg) < 1e-9:
                    continue
                rows = ~others & (np.abs(data.u_deg[:, j] - ang) < 1e-6)
                label = f"actuator {j + 1} at {ang:.2f} deg (others at hole 9)"
                delta[j, k] = cls._grid(data, rows, a_grid, b_grid, label) - base
        if symmetrize:
            base = 0.5 * (base + _mirror_beta(base))
            for j in (1, 3):
                delta[j] = 0.5 * (delta[j] + _mirror_beta(delta[j]))
        delta[2] = _mirror_beta(delta[0])  # Sec. III.A: actuator 3 = actuator 1 reflected
        return cls(u_grid, a_grid, b_grid, base, delta * scale, struts)

    @staticmethod
    def _grid(data: WindTunnelData, rows: np.ndarray, a_grid: np.ndarray,
              b_grid: np.ndarray, label: str) -> np.ndarray:
        """Coefficients of ``rows`` on the full (alpha, beta) grid (means of repeats)."""
        out = np.zeros((a_grid.size, b_grid.size, 6))
        count = np.zeros((a_grid.size, b_grid.size))
        ia = np.searchsorted(a_grid, data.alpha_deg[rows])
        ib = np.searchsorted(b_grid, data.beta_deg[rows])
        ok = (ia < a_grid.size) & (ib < b_grid.size)
        ia, ib = ia[ok], ib[ok]
        c = data.coeffs[rows][ok]
        on = np.isclose(a_grid[ia], data.alpha_deg[rows][ok]) & np.isclose(
            b_grid[ib], data.beta_deg[rows][ok])
        np.add.at(out, (ia[on], ib[on]), c[on])
        np.add.at(count, (ia[on], ib[on]), 1.0)
        if np.any(count == 0):
            ma, mb = np.argwhere(count == 0)[0]
            raise InputError("data", label, f"no point at alpha = {a_grid[ma]:g} deg, "
                             f"beta = {b_grid[mb]:g} deg: the table needs the full grid")
        return out / count[..., None]

    @classmethod
    def default(cls, struts: int = 2) -> TableAero:
        """Tables from the synthetic wind-tunnel data at seed ``windtunnel.DEFAULT_SEED``
        (built once per process and cached)."""
        scale = strut_scale(struts)
        if 2 not in _DEFAULT_CACHE:
            _DEFAULT_CACHE[2] = cls.from_data(generate(DEFAULT_SEED))
        if struts not in _DEFAULT_CACHE:
            t = _DEFAULT_CACHE[2]
            _DEFAULT_CACHE[struts] = cls(t.u_grid_deg, t.alpha_grid_deg, t.beta_grid_deg,
                                         t.base, t.delta * scale, struts)
        return _DEFAULT_CACHE[struts]

    def packed(self) -> tuple[np.ndarray, ...]:
        """(u_grid_deg, alpha_grid_deg, beta_grid_deg, base, delta), contiguous float64, for
        ``table_loads`` (docs/interfaces.md)."""
        return tuple(np.ascontiguousarray(a, dtype=np.float64) for a in (
            self.u_grid_deg, self.alpha_grid_deg, self.beta_grid_deg, self.base, self.delta))

    def kernel_model(self) -> KernelAero:
        """The table lookup in the compiled loop (code 1); Eq. 1's arrays unused."""
        return KernelAero(1, LinearAero.from_paper(2).packed(), self.packed())

    def coefficients(self, u_deg, alpha_deg: float, beta_deg: float) -> np.ndarray:
        """The six coefficients (paper units) at separation angles ``u_deg`` (4,) [deg]."""
        u = check_separation_angles(u_deg)
        a = check_finite("alpha_deg", alpha_deg)
        b = check_finite("beta_deg", beta_deg)
        out = np.empty(6)
        table_coefficients(*self.packed(), u, a * DEG_RAD, b * DEG_RAD, out)
        return out



__all__ = ["TableAero", "table_loads", "table_coefficients"]
