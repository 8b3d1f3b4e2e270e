"""Hose aerodynamics per link: cross-flow normal drag and skin friction.

The paper uses coefficients "developed by Eichler" that it does not give. We use the
cross-flow principle for a circular cylinder (Hoerner, *Fluid-Dynamic Drag*, ch. 3 and 4):
for a segment of length ``l`` and diameter ``d`` with air velocity relative to it ``v_rel``
split into the component along its axis ``v_t`` and normal to it ``v_n``:

    F_normal  = 0.5 rho |v_n| v_n d l C_dn          (pressure drag of the cross flow)
    F_tangent = 0.5 rho |v_t| v_t (pi d l) C_f      (skin friction on the wetted area)

Defaults: C_dn = 1.1 (subcritical circular cylinder; the hose Reynolds number at 125 KIAS is
about 3.7e5, at the drag crisis, where a rough hose stays near 1.0-1.2) and C_f = 0.01
(turbulent skin friction of a long rough cylinder in axial flow). Both are settable.
"""

from __future__ import annotations

from dataclasses import dataclass

import numba as nb
import numpy as np

from ..errors import check_range

DEFAULT_CD_NORMAL = 1.1
DEFAULT_CF_TANGENT = 0.01


@dataclass(frozen=True)
class HoseAeroCoefficients:
    """Settable hose aerodynamic coefficients (dimensionless)."""

    cd_normal: float = DEFAULT_CD_NORMAL  # normal (cross-flow) drag, on d*l
    cf_tangent: float = DEFAULT_CF_TANGENT  # axial skin friction, on pi*d*l

    def __post_init__(self) -> None:
        check_range("hose_cd_normal", self.cd_normal, 0.0, 3.0)
        check_range("hose_cf_tangent", self.cf_tangent, 0.0, 0.2)


@nb.njit(cache=True, no_cfunc_wrapper=True)
def segment_aero_force(axis_unit, v_air_rel_mps, length_m, diameter_m, rho_kgpm3,
                       cd_normal, cf_tangent, out):
    """Force [N] on a hose segment, in the frame of the inputs, into ``out`` (3,).

    ``axis_unit``: unit vector along the segment; ``v_air_rel_mps``: air velocity relative to
    the segment (air minus segment velocity), both in the same frame.
    """
    vt_s = (v_air_rel_mps[0] * axis_unit[0] + v_air_rel_mps[1] * axis_unit[1]
            + v_air_rel_mps[2] * axis_unit[2])
    vn0 = v_air_rel_mps[0] - vt_s * axis_unit[0]
    vn1 = v_air_rel_mps[1] - vt_s * axis_unit[1]
    vn2 = v_air_rel_mps[2] - vt_s * axis_unit[2]
    vn = np.sqrt(vn0 * vn0 + vn1 * vn1 + vn2 * vn2)
    kn = 0.5 * rho_kgpm3 * vn * diameter_m * length_m * cd_normal
    kt = 0.5 * rho_kgpm3 * abs(vt_s) * vt_s * np.pi * diameter_m * length_m * cf_tangent
    out[0] = kn * vn0 + kt * axis_unit[0]
    out[1] = kn * vn1 + kt * axis_unit[1]
    out[2] = kn * vn2 + kt * axis_unit[2]
