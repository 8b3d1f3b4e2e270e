"""Figure of the contact-whip study (studies.contact_whip): the whip amplitude and the peak
hose tension against the closure speed, one line per take-up response time and the failed
reel."""

from __future__ import annotations

from typing import Any

from . import new_figure, tight_layout


def whip_grid_figure(study: dict[str, Any]):
    """Left: ``whip_amplitude_m``; middle: ``peak_hose_tension_N``; right: ``slack_max_m``;
    each against the closure speed, a line per response time (the failed reel dashed).
    Cells without a latched contact are left out of their line."""
    fig, axes = new_figure(1, 3, figsize=(13, 3.9))
    grid = study["grid"]
    lines = [*study["response_times_s"], "failed"]
    panels = (("m_whip_amplitude_m", "whip amplitude [m]"),
              ("m_peak_hose_tension_N", "peak hose tension [kN]"),
              ("m_slack_max_m", "largest slack [m]"))
    for ax, (key, label) in zip(axes, panels, strict=True):
        for tr in lines:
            rows = [r for r in grid if r["response_time_s"] == tr and r.get(key) is not None]
            if not rows:
                continue
            x = [r["closure_mps"] for r in rows]
            y = [r[key] / (1e3 if key.endswith("_N") else 1.0) for r in rows]
            ax.plot(x, y, "k--o" if tr == "failed" else "-o", ms=4,
                    label="failed reel" if tr == "failed" else f"take-up {tr:g} s")
        ax.set_xlabel("closure speed [m/s]")
        ax.set_ylabel(label)
        ax.grid(alpha=0.3)
    axes[0].legend(fontsize=8)
    fig.suptitle(f"Contact with the {study['scenario']} scenario, no turbulence: whip, "
                 "peak tension and slack against the closure speed and the take-up's "
                 "response time", fontsize=10)
    tight_layout(fig)
    return fig


__all__ = ["whip_grid_figure"]
