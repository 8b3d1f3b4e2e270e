"""Beyond the paper: how a gust at the drogue enters the hose-drogue design model.

The plant adds the gust velocity to the air-mass velocity at the drogue only (``[turbulence]
apply_to = "drogue"``, the paper's "added to the airspeed at the drogue", Sec. IV; the
kernel's ``wind_at`` with ``W_GUST_HOSE`` = 0). This module linearises that input for the
stuck-joint N = 1 hose-drogue of :mod:`paradrogue.control.hose_design`:

    x_h_dot = A x_h + B (u - u_trim) + G g,     [alpha - alpha_eq, beta] = ... + C_g g

with ``g`` the gust velocity at the drogue in tanker NED [m/s]. ``G`` (4, 3) has rows of
zeros for phi (phi_dot = w) and the central finite differences of the compiled right-hand
side's w_dot for the rows of w; ``C_g`` (2, 3) is the same for the drogue's alpha and beta of
the relative wind (Eq. 18). Both come from the one gust linearisation of the hose design
(``hose_design.linearise_gust``, at the drogue only): this module only names its rows the
way the MPC uses them.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .hose_design import HoseLinearModel, linearise_gust


@dataclass(frozen=True)
class GustInputModel:
    """Linear gust input of the hose model (module docstring)."""

    G: np.ndarray  # (4, 3): x_h_dot per m/s of gust at the drogue (NED)
    C_g: np.ndarray  # (2, 3): [alpha, beta] [rad] per m/s of gust at the drogue


def linearise_gust_at_drogue(model: HoseLinearModel, step_mps: float = 1e-3
                             ) -> GustInputModel:
    """``G`` and ``C_g`` of a gust at the drogue (module docstring): the w_dot rows and the
    alpha, beta rows of ``hose_design.linearise_gust(model, on_hose=False)`` (central
    differences of the compiled right-hand side at the stuck-joint equilibrium, N = 1)."""
    g = linearise_gust(model, on_hose=False, step_mps=step_mps)
    return GustInputModel(g.Bg.copy(), g.G[4:6].copy())


__all__ = ["GustInputModel", "linearise_gust_at_drogue"]
