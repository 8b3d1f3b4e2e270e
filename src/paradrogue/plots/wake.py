"""Figure of the tanker-wake study (studies.wake): the wake's velocity field with the hose."""

from __future__ import annotations

from typing import Any

import numpy as np

from . import new_figure, tight_layout


def _grid_field(wake, north_m, e, d):
    """The wake's induced (east, down) air velocity on the plane ``north = north_m``."""
    ee, dd = np.meshgrid(e, d)
    pts = np.column_stack([np.full(ee.size, north_m), ee.ravel(), dd.ravel()])
    v = wake.induced_wind_ned_mps(pts)
    return ee, dd, v[:, 1].reshape(ee.shape), v[:, 2].reshape(ee.shape)


def wake_field_figure(study: dict[str, Any], wakes: dict[str, Any]):
    """Per scenario (rows): left, the cross-flow in the plane through the drogue's ball
    joint (speed colour, sidewash/downwash arrows, the trailing vortices' cores), the hose's
    nodes projected on it with the wake (red) and without (grey); right, the downwash in the
    vertical plane through the hose exit, the hose's side view with and without the wake.
    ``wakes``: name -> its ``TankerWake``."""
    names = list(study)
    fig, axes = new_figure(len(names), 2, figsize=(11, 4.2 * len(names)))
    axes = np.atleast_2d(axes)
    for row, name in zip(axes, names, strict=True):
        w = wakes[name]
        cat = next(c for c in study[name]["catenary"] if c["links"] == max(
            r["links"] for r in study[name]["catenary"]))
        on, off = np.array(cat["nodes_on_ned_m"]), np.array(cat["nodes_off_ned_m"])
        # cross plane at the drogue
        ax = row[0]
        x = on[-1, 0]
        span = w.vortex_spacing_m
        yc = -w.exit_span_station_m
        e = np.linspace(min(yc - 0.75 * span, -6.0), max(yc + 0.75 * span, 6.0), 121)
        d = np.linspace(-w.wing_above_m - 10.0, on[:, 2].max() + 6.0, 81)
        ee, dd, ve, vd = _grid_field(w, x, e, d)
        sp = np.hypot(ve, vd)
        cf = ax.contourf(ee, dd, sp, levels=np.linspace(0.0, np.percentile(sp, 99), 21),
                         cmap="viridis", extend="max")
        fig.colorbar(cf, ax=ax, label="cross-flow speed [m/s]")
        k = (slice(None, None, 6), slice(None, None, 6))
        ax.quiver(ee[k], dd[k], ve[k], vd[k], color="w", scale=250, width=0.002)
        ax.plot(on[:, 1], on[:, 2], "r.-", ms=3, lw=1, label="hose, in the wake")
        ax.plot(off[:, 1], off[:, 2], ".-", color="0.6", ms=3, lw=1, label="hose, no wake")
        ax.plot(0.0, 0.0, "k^", ms=6, label="hose exit")
        ax.set(xlabel="east [m]", ylabel="down [m]", aspect="equal",
               title=f"{name}: cross-flow at the drogue, {abs(x):.0f} m aft")
        ax.invert_yaxis()
        ax.legend(fontsize=7, loc="lower left")
        # side view through the exit
        ax = row[1]
        n = np.linspace(on[:, 0].min() - 5.0, min(w.wing_ahead_m + 5.0, 25.0), 121)
        nn, dd = np.meshgrid(n, d)
        pts = np.column_stack([nn.ravel(), np.full(nn.size, on[-1, 1]), dd.ravel()])
        wd = w.induced_wind_ned_mps(pts)[:, 2].reshape(nn.shape)
        lim = float(np.percentile(np.abs(wd), 99))
        cf = ax.contourf(nn, dd, wd, levels=np.linspace(-lim, lim, 21), cmap="RdBu_r",
                         extend="both")
        fig.colorbar(cf, ax=ax, label="downwash (+ down) [m/s]")
        ax.plot(on[:, 0], on[:, 2], "k.-", ms=3, lw=1.2, label="hose, in the wake")
        ax.plot(off[:, 0], off[:, 2], ".--", color="0.4", ms=3, lw=1, label="hose, no wake")
        ax.plot([w.wing_ahead_m], [-w.wing_above_m], "ks", ms=5, label="wing (bound vortex)")
        ax.set(xlabel="north [m]", ylabel="down [m]",
               title=f"downwash in the vertical plane east = {on[-1, 1]:.1f} m")
        ax.invert_yaxis()
        ax.legend(fontsize=7, loc="lower right")
    tight_layout(fig)
    return fig


__all__ = ["wake_field_figure"]
