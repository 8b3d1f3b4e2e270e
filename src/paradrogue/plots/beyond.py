"""Figures of the beyond-the-paper studies (finer hoses, robustness)."""

from __future__ import annotations

from typing import Any

from . import new_figure, tight_layout


def hose_study_figure(study: dict[str, Any]):
    """Left: mode frequencies against N (marker size ~ damping); right: closed-loop worst case
    (median max error after 5 s) against N for each design."""
    fig, (ax0, ax1) = new_figure(1, 2, figsize=(10, 3.8))
    for row in study["modes"]:
        for m in row.get("modes_below_5hz", row["modes"]):
            ax0.scatter(row["links"], m["frequency_hz"], s=20 + 200 * m["damping_ratio"],
                        c="C0" if m["plane"] == "vertical" else "C1", alpha=0.7,
                        zorder=3)
    ax0.axhspan(1.0, 2.8, color="0.9", zorder=0, label="Eichler: 1.0-2.8 Hz")
    ax0.scatter([], [], c="C0", label="vertical")
    ax0.scatter([], [], c="C1", label="lateral")
    ax0.set(xscale="log", xlabel="hose links N", ylabel="damped frequency [Hz]",
            title="Open-loop modes below 5 Hz, stuck joint (size ~ damping)")
    ax0.grid(True, alpha=0.3)
    ax0.legend(fontsize=8)
    designs = sorted({r["design"] for r in study["closed_loop"]})
    for d in designs:
        rows = [r for r in study["closed_loop"] if r["design"] == d and "unavailable" not in r]
        if rows:
            ax1.plot([r["links"] for r in rows], [r["median_max_error_after_5s_m"] for r in rows],
                     marker="o", label=d)
    ax1.axhline(0.05, color="k", ls="--", lw=0.8, label="5 cm")
    ax1.set(xscale="log", yscale="log", xlabel="hose links N",
            ylabel="median max error after 5 s [m]", title="Worst case (Fig. 12 setting)")
    ax1.grid(True, alpha=0.3)
    ax1.legend(fontsize=8)
    tight_layout(fig)
    return fig


def robustness_figure(studies: list[dict[str, Any]]):
    """Per campaign: the distribution of max error after 5 s (left) and the rank correlation
    of each parameter with it (right)."""
    import numpy as np

    fig, (ax0, ax1) = new_figure(1, 2, figsize=(11, 4.0))
    for k, st in enumerate(studies):
        x = np.sort(np.asarray(st["max_error_after_5s_m"], float))
        if x.size:
            ax0.step(x, np.arange(1, x.size + 1) / x.size, where="post", label=st["name"],
                     color=f"C{k}")
    ax0.axvline(0.05, color="k", ls="--", lw=0.8, label="5 cm")
    ax0.set(xscale="log", xlabel="max error after 5 s [m]", ylabel="fraction of runs",
            title="Empirical CDF")
    ax0.grid(True, alpha=0.3)
    ax0.legend(fontsize=8)
    width = 0.8 / max(1, len(studies))
    names = sorted({r["parameter"] for st in studies for r in st["sensitivity"]})
    ypos = np.arange(len(names))
    for k, st in enumerate(studies):
        rho = {r["parameter"]: r["spearman_rho"] for r in st["sensitivity"]}
        ax1.barh(ypos + k * width, [rho.get(n, 0.0) or 0.0 for n in names], height=width,
                 color=f"C{k}", label=st["name"])
    ax1.set_yticks(ypos + 0.4 - width / 2, names, fontsize=7)
    ax1.axvline(0.0, color="k", lw=0.8)
    ax1.set(xlabel="Spearman rank correlation with max error after 5 s",
            title="Sensitivity")
    ax1.grid(True, axis="x", alpha=0.3)
    if studies:
        ax1.legend(fontsize=7, loc="best", title="campaign", title_fontsize=7)
    tight_layout(fig)
    return fig


def station_keeping_scale(sweep: dict[str, Any]):
    """Median RMS (left) and max (right) of |e| after 5 s against the turbulence scale, for
    the clairvoyant bound and each design (studies.station_keeping.turbulence_scale_sweep)."""
    fig, axs = new_figure(1, 2, figsize=(10, 3.8))
    rows = sweep["rows"]
    s = [r["turbulence_scale"] for r in rows]
    for k, (key, lab) in enumerate((("median_rms_error_after_5s_m", "RMS"),
                                    ("median_max_error_after_5s_m", "max"))):
        ax = axs[k]
        if "bound" in rows[0]:
            ax.plot(s, [r["bound"][key] for r in rows], "k-", lw=2,
                    label=f"clairvoyant bound (seeds {sweep.get('bound_seeds')})")
        for fam in rows[0]["designs"]:
            ax.plot(s, [r["designs"][fam][key] for r in rows], "o-", label=fam)
        ax.axhline(0.05, color="k", ls=":", label="5 cm")
        ax.set(xlabel="turbulence scale (x moderate record)", ylabel=f"median {lab} of |e| "
               "after 5 s [m]", yscale="log", title=f"{sweep['case']}: {lab} error")
        ax.grid(True, alpha=0.3)
    axs[0].legend(fontsize=8)
    return fig
