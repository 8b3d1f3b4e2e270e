"""Figures of the disturbances: the receiver approach (Fig. 11) and turbulence spectra."""

from __future__ import annotations

import numpy as np

from . import new_figure, tight_layout


def bow_wave_figure(t_s: np.ndarray, tip_rel_ned_m: np.ndarray, wind_ned_mps: np.ndarray):
    """Probe-tip path relative to the desired drogue position and the induced wind there."""
    fig, (a1, a2) = new_figure(1, 2, figsize=(11, 4.2))
    for j, lab in enumerate(("north (fwd)", "east (stbd)", "down")):
        a1.plot(t_s, tip_rel_ned_m[:, j], label=lab)
        a2.plot(t_s, wind_ned_mps[:, j], label=lab)
    a1.set(xlabel="t [s]", ylabel="probe tip - desired drogue position [m]",
           title="Probe-tip path (cf. Fig. 11 left)")
    a2.set(xlabel="t [s]", ylabel="induced air velocity at drogue [m/s]",
           title="Forebody wind at drogue (cf. Fig. 11 right)")
    for a in (a1, a2):
        a.grid(True, alpha=0.3)
        a.legend()
    tight_layout(fig)
    return fig


def turbulence_psd_figure(f_hz: np.ndarray, psd_est: np.ndarray, psd_model: np.ndarray,
                          title: str):
    """Welch estimate against the analytic one-sided PSD for u, v, w (shape (n, 3) each)."""
    fig, ax = new_figure(figsize=(7, 4.2))
    for j, lab in enumerate("uvw"):
        ax.loglog(f_hz[1:], psd_est[1:, j], color=f"C{j}", alpha=0.6, label=f"{lab} (Welch)")
        ax.loglog(f_hz[1:], psd_model[1:, j], color=f"C{j}", ls="--", label=f"{lab} (Dryden)")
    ax.set(xlabel="frequency [Hz]", ylabel="one-sided PSD [(m/s)^2/Hz]", title=title)
    ax.grid(True, which="both", alpha=0.3)
    ax.legend(fontsize=8, ncol=2)
    tight_layout(fig)
    return fig
