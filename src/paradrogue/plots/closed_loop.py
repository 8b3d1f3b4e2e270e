"""Closed-loop figures: Fig. 12 style (error without and with control), Fig. 11 style
(probe tip relative to the desired position, induced wind at the drogue), the bandwidth
study. Each function returns a matplotlib Figure."""

from __future__ import annotations

from typing import Any

import numpy as np

from . import new_figure, tight_layout


def error_with_without_control(res_off: Any, res_on: Any, tol_m: float = 0.05,
                               title: str = ""):
    """Fig. 12 style: ball-joint error east and down (from the reference) without control
    (left) and with control (right), the +/- tolerance band on the right."""
    fig, axes = new_figure(1, 2, figsize=(11, 4), sharex=True)
    for ax, res, lab in ((axes[0], res_off, "without control"),
                         (axes[1], res_on, "with control")):
        t = res.t_s
        ax.plot(t, res["error_e_m"], label="east")
        ax.plot(t, res["error_d_m"], label="down")
        ax.plot(t, res["error_m"], "k:", lw=1, label="|e|")
        ax.set_title(lab)
        ax.set_xlabel("time [s]")
        ax.grid(True)
        ax.legend(loc="best")
    axes[0].set_ylabel("ball joint minus reference [m]")
    axes[1].axhspan(-tol_m, tol_m, color="g", alpha=0.15, label=f"+/-{tol_m * 100:g} cm")
    axes[1].axvline(5.0, color="gray", ls="--", lw=0.8)
    fig.suptitle(title or "Drogue position error without and with control (cf. Fig. 12)")
    tight_layout(fig)
    return fig


def forebody_approach(res: Any, title: str = ""):
    """Fig. 11 style: probe tip relative to the reference (left) and the receiver-induced
    wind at the ball joint (right). Needs a run with the forebody enabled."""
    fig, axes = new_figure(1, 2, figsize=(11, 4))
    t = res.t_s
    m = res.meta
    if "probe_tip_n_m" in res:
        for a, lab in (("n", "north"), ("e", "east"), ("d", "down")):
            axes[0].plot(t, res[f"probe_tip_{a}_m"] - m[f"reference_joint_{a}_m"], label=lab)
        for a, lab in (("n", "north"), ("e", "east"), ("d", "down")):
            axes[1].plot(t, res[f"forebody_wind_{a}_mps"], label=lab)
    else:
        axes[0].text(0.5, 0.5, "no receiver in this run", ha="center", transform=axes[0].transAxes)
    axes[0].set_ylabel("probe tip minus desired position [m]")
    axes[1].set_ylabel("induced wind at the drogue [m/s]")
    for ax in axes:
        ax.set_xlabel("time [s]")
        ax.grid(True)
        ax.legend(loc="best")
    fig.suptitle(title or "Receiver approach and induced wind (cf. Fig. 11)")
    tight_layout(fig)
    return fig


def actuators(res: Any, title: str = ""):
    """Actuator commands and states [deg] with the travel limits."""
    from ..aero.struts import U_MAX_DEG, U_MIN_DEG

    fig, ax = new_figure(1, 1, figsize=(8, 3.5))
    t = res.t_s
    for k in range(1, 5):
        (ln,) = ax.plot(t, res[f"u{k}_deg"], label=f"u{k}")
        ax.plot(t, res[f"u{k}_cmd_deg"], ls=":", color=ln.get_color())
    for v in (U_MIN_DEG, U_MAX_DEG):
        ax.axhline(v, color="k", lw=0.8, ls="--")
    ax.set_xlabel("time [s]")
    ax.set_ylabel("strut separation [deg] (dotted: command)")
    ax.grid(True)
    ax.legend(loc="best", ncol=4)
    ax.set_title(title or "Actuators")
    tight_layout(fig)
    return fig


def bandwidth_study(rows: list[dict], title: str = ""):
    """Error after 5 s (median and range over seeds) against the rate limit, per case."""
    fig, ax = new_figure(1, 1, figsize=(7, 4))
    cases = sorted({r["case"] for r in rows})
    for case in cases:
        rs = sorted((r for r in rows if r["case"] == case), key=lambda r: r["rate_deg_s"])
        rate = np.array([r["rate_deg_s"] for r in rs])
        med = np.array([r["median_max_error_after_5s_m"] for r in rs])
        lo = np.array([r["min_max_error_after_5s_m"] for r in rs])
        hi = np.array([r["max_max_error_after_5s_m"] for r in rs])
        (ln,) = ax.plot(rate, med, marker="o", label=case)
        ax.fill_between(rate, lo, hi, color=ln.get_color(), alpha=0.2)
    ax.axhline(0.05, color="g", ls="--", label="5 cm")
    ax.set_xscale("log")
    ax.set_yscale("log")
    ax.set_xlabel("actuator rate limit [deg/s] (bandwidth paired as in the paper)")
    ax.set_ylabel("max error after 5 s [m]")
    ax.grid(True, which="both")
    ax.legend(loc="best")
    ax.set_title(title or "Actuator bandwidth study")
    tight_layout(fig)
    return fig
