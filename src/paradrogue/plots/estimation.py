"""Figure of the estimation study (``studies.estimation``): error against sensor noise."""

from __future__ import annotations

from typing import Any

from . import new_figure, tight_layout


def estimation_figure(res: dict[str, Any]):
    """Max error after 5 s (median, min-max band over seeds) against the position sensor's
    sigma, one line per case and design; the perfect-measurement loop dashed."""
    fig, axes = new_figure(1, 2, figsize=(11, 4), sharey=True)
    cases = list(dict.fromkeys(sw["case"] for sw in res["sweeps"]))
    for ax, case in zip(axes, cases, strict=False):
        for sw in (s for s in res["sweeps"] if s["case"] == case):
            x = [100 * r["position_sigma_m"] for r in sw["rows"]]
            med = [r["median_max_error_after_5s_m"] for r in sw["rows"]]
            lo = [r["min_max_error_after_5s_m"] for r in sw["rows"]]
            hi = [r["max_max_error_after_5s_m"] for r in sw["rows"]]
            (ln,) = ax.plot(x, med, marker="o", label=sw["design"])
            ax.fill_between(x, lo, hi, color=ln.get_color(), alpha=0.15)
            ax.axhline(sw["perfect"]["median_max_error_after_5s_m"], color=ln.get_color(),
                       ls="--", lw=1)
        ax.axhline(0.05, color="k", lw=0.8, ls=":")
        ax.set_title(f"{case} (dashed: perfect measurements)")
        ax.set_xlabel("position sensor sigma per axis [cm]")
        ax.grid(True)
        ax.legend()
    axes[0].set_ylabel("max |e| after 5 s [m]")
    tight_layout(fig)
    return fig
