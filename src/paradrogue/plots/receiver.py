"""Plots of the receiver's probe against the drogue (docs/receiver.md)."""

from __future__ import annotations

from typing import Any

import numpy as np

from . import new_figure, tight_layout


def _throat(res: Any):
    from ..capture import default_geometry, drogue_axis_ned

    g = default_geometry(res.meta.get("capture_radius_m"))
    rj = np.column_stack([res[f"joint_{a}_m"] for a in "ned"])
    ax = drogue_axis_ned(np.column_stack([res[f"drogue_q{k}"] for k in range(4)]))
    return g, rj - g.throat_aft_of_joint_m * ax


def capture_approach(res: Any, title: str = ""):
    """Probe tip minus the coupling throat centre, east and down (left), and the distance
    from the tip to the canopy rim (right), with the throat and rim radii; the contact
    instant dashed. Needs a run with ``[receiver] enabled``."""
    fig, axes = new_figure(1, 2, figsize=(11, 4))
    t = res.t_s
    g, c = _throat(res)
    tip = np.column_stack([res[f"probe_tip_{a}_m"] for a in "ned"])
    rel = tip - c
    axes[0].plot(t, rel[:, 1], label="east")
    axes[0].plot(t, rel[:, 2], label="down")
    axes[0].plot(t, np.hypot(rel[:, 1], rel[:, 2]), "k", lw=1, label="|east, down|")
    for r, lab in ((g.capture_m, "capture radius"), (g.rim_radius_m, "canopy rim")):
        axes[0].axhline(r, color="g" if lab.startswith("capture") else "r", ls="--", lw=0.8,
                        label=lab)
    axes[0].set_ylabel("probe tip minus throat centre [m]")
    axes[1].plot(t, res["probe_rim_distance_m"], label="probe tip to canopy rim")
    axes[1].set_ylabel("distance [m]")
    from ..capture import capture_metrics

    m = capture_metrics(res)
    if m["contact_time_s"] is not None:
        for ax in axes:
            ax.axvline(m["contact_time_s"], color="k", ls=":", lw=0.8)
    for ax in axes:
        ax.set_xlabel("time [s]")
        ax.grid(True)
        ax.legend(loc="best", fontsize=8)
    state = ("captured" if m["captured"] else "rim strike" if m["rim_strike"] else "miss") \
        if m["crossing"] else "no crossing"
    miss = "" if m["miss_distance_m"] is None else f", miss {m['miss_distance_m']:.3f} m"
    fig.suptitle(title or f"Probe against the drogue: {state}{miss}")
    tight_layout(fig)
    return fig


def contact_response(res: Any, title: str = ""):
    """The latched contact: the probe's force on the drogue (north and |east, down|), the
    ball joint's forward push from its position at the latch against the probe's, and the
    hose tension at the tanker. Needs a run with a latched contact."""
    fig, axes = new_figure(3, 1, figsize=(8, 8), sharex=True)
    t = res.t_s
    tc = float(res.meta["contact_t_s"])
    f = np.column_stack([res[f"contact_force_{a}_N"] for a in "ned"])
    axes[0].plot(t, f[:, 0], label="north")
    axes[0].plot(t, np.hypot(f[:, 1], f[:, 2]), label="|east, down|")
    axes[0].set_ylabel("contact force on drogue [N]")
    k0 = int(np.searchsorted(t, tc))
    axes[1].plot(t, res["joint_n_m"] - res["joint_n_m"][k0], label="ball joint")
    axes[1].plot(t, res["probe_tip_n_m"] - res["probe_tip_n_m"][k0], ls="--",
                 label="probe tip")
    axes[1].set_ylabel("north from the latch [m]")
    axes[2].plot(t, res["hose_tension_N"], label="hose tension at the tanker")
    axes[2].set_ylabel("tension [N]")
    axes[2].set_xlabel("time [s]")
    for ax in axes:
        ax.axvline(tc, color="k", ls=":", lw=0.8)
        ax.grid(True)
        ax.legend(loc="best", fontsize=8)
    fig.suptitle(title or "Contact impact: latched probe pushes the drogue forward")
    tight_layout(fig)
    return fig


__all__ = ["capture_approach", "contact_response"]
