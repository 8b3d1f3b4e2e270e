"""The reachable-envelope figure (like the paper's Figs. 8-9)."""

from __future__ import annotations

from collections.abc import Sequence
from typing import Any

from . import new_figure, tight_layout


def envelope_figure(envs: Sequence[Any], optimal: Sequence[Any] | None = None):
    """Points and hull in the east-down plane, natural catenary at the origin; one colour per
    envelope (e.g. per airspeed). ``optimal``: one
    :class:`~paradrogue.studies.envelope_optimal.OptimalEnvelope` per envelope, drawn as the
    hull of the optimal points (dashed) over the grid's."""
    import matplotlib.pyplot as plt

    fig, ax = new_figure(figsize=(8.0, 5.5))
    cmap = plt.get_cmap("viridis")
    for i, env in enumerate(envs):
        col = cmap(i / max(1, len(envs) - 1)) if len(envs) > 1 else "C0"
        e, d = env.east_m, env.down_m
        hull = env.hull_indices + env.hull_indices[:1]
        lab = (f"{env.airspeed_kias:g} KIAS" if len(envs) > 1 else
               "hull of the grid" if optimal else "hull")
        ax.plot(e[hull], d[hull], "-", color=col, lw=1.5, label=lab)
        ax.plot(e, d, "o", color=col, ms=2.0 if len(e) > 1000 else 3.5, alpha=0.8,
                label="grid settings" if i == 0 and optimal else None)
        if optimal:
            o = optimal[i]
            oh = o.hull_indices + o.hull_indices[:1]
            ax.plot(o.east_m[oh], o.down_m[oh], "--", color="C3" if len(envs) == 1 else col,
                    lw=1.5, label=(f"continuous optimum, holes {o.hole_range[0]:g}-"
                                   f"{o.hole_range[1]:g}" if i == 0 else None))
            ax.plot(o.east_m, o.down_m, "x", color="C3" if len(envs) == 1 else col, ms=4)
    ax.plot([0.0], [0.0], "k+", ms=14, mew=2, label="natural catenary")
    ax.invert_yaxis()  # down positive: up is up on the page
    ax.set_aspect("equal", adjustable="datalim")
    ax.grid(True, alpha=0.3)
    ax.set_xlabel("east offset from natural catenary [m]")
    ax.set_ylabel("down offset from natural catenary [m] (up is up)")
    env = envs[0]
    speeds = (f"{env.airspeed_kias:g} KIAS" if len(envs) == 1 else
              f"{envs[0].airspeed_kias:g}-{envs[-1].airspeed_kias:g} KIAS")
    ax.set_title(f"Steady-state drogue positions, {env.struts} strut(s), {env.aero} aero, "
                 f"{speeds}", fontsize=10)
    if len(envs) > 1:
        ax.text(0.01, 0.01, "each relative to its own natural catenary", fontsize=8,
                transform=ax.transAxes)
    ax.legend(fontsize=8, loc="center left", bbox_to_anchor=(1.02, 0.5))
    tight_layout(fig)
    return fig
