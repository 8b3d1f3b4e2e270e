"""Beyond the paper: how a gust at the drogue enters the hose-drogue design model.

The plant adds the gust velocity to the air-mass velocity at the drogue only (``[turbulence]
apply_to = "drogue"``, the paper's "added to the airspeed at the drogue", Sec. IV; the
kernel's ``wind_at`` with ``W_GUST_HOSE`` = 0). This module linearises that input for the
stuck-joint N = 1 hose-drogue of :mod:`paradrogue.control.hose_design`:

    x_h_dot = A x_h + B (u - u_trim) + G g,     [alpha - alpha_eq, beta] = ... + C_g g

with ``g`` the gust velocity at the drogue in tanker NED [m/s]. ``G`` (4, 3) has rows of
zeros for phi (phi_dot = w) and the central finite differences of the compiled right-hand
side's w_dot for the rows of w; ``C_g`` (2, 3) is the same for the drogue's alpha and beta of
the relative wind (Eq. 18). The perturbed plant is the design plant with a constant gust
record in the uniform mode at the drogue only.
"""

from __future__ import annotations

from dataclasses import dataclass, replace

import numpy as np

from ..dynamics.integrate import state_derivative
from ..dynamics.plant import PackedPlant, build_plant
from ..dynamics.records import DiagView
from ..errors import check_positive


@dataclass(frozen=True)
class _ConstantGust:
    """A gust record holding one NED value (the two samples ``pack_wind`` needs)."""

    value_ned_mps: tuple[float, float, float]

    @property
    def t_s(self) -> np.ndarray:
        return np.array([-1.0e3, 1.0e3])

    @property
    def gust_ned_mps(self) -> np.ndarray:
        return np.tile(np.asarray(self.value_ned_mps, float), (2, 1))


@dataclass(frozen=True)
class GustInputModel:
    """Linear gust input of the hose model (module docstring)."""

    G: np.ndarray  # (4, 3): x_h_dot per m/s of gust at the drogue (NED)
    C_g: np.ndarray  # (2, 3): [alpha, beta] [rad] per m/s of gust at the drogue


def _w_dot_alpha_beta(plant: PackedPlant, x: np.ndarray, u_deg: np.ndarray):
    xd, dg = state_derivative(plant, 0.0, x, u_deg, "stick")
    return xd[plant.layout.w_link].copy(), np.array([DiagView(dg).alpha_rad, DiagView(dg).beta_rad])


def linearise_gust_at_drogue(plant: PackedPlant, x_eq: np.ndarray, u_trim_deg,
                             step_mps: float = 1e-3) -> GustInputModel:
    """``G`` and ``C_g`` of a gust at the drogue (module docstring) by central differences
    of the compiled right-hand side at the stuck-joint equilibrium ``x_eq`` (N = 1).

    Parameters
    ----------
    plant : the design plant (no gusts, no forebody); its config is reused with a constant
        gust record of +/- ``step_mps`` per NED axis, uniform mode, drogue only.
    x_eq : full plant state at the equilibrium (``HoseLinearModel.x_eq``).
    u_trim_deg : (4,) strut setting of the equilibrium [deg].
    """
    h = check_positive("gust_model.step_mps", step_mps, "m/s")
    u0 = np.asarray(u_trim_deg, float).reshape(4)
    x_eq = np.asarray(x_eq, float).reshape(-1)
    G = np.zeros((4, 3))
    C_g = np.zeros((2, 3))
    for j in range(3):
        out = []
        for s in (1.0, -1.0):
            v = [0.0, 0.0, 0.0]
            v[j] = s * h
            cfg = replace(plant.config, gust_series=_ConstantGust(tuple(v)), gust_mode=1,
                          gust_on_hose=False, forebody=None)
            out.append(_w_dot_alpha_beta(build_plant(cfg), x_eq, u0))
        G[2:4, j] = (out[0][0] - out[1][0]) / (2 * h)
        C_g[:, j] = (out[0][1] - out[1][1]) / (2 * h)
    return GustInputModel(G, C_g)


__all__ = ["GustInputModel", "linearise_gust_at_drogue"]
