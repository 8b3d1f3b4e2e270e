"""The report's results without what differs between two builds of the same report: the
creation time and, per section, its timings and whether it came from the study cache."""

from __future__ import annotations

from typing import Any


def comparable_results(data: Any) -> dict:
    """``results_json(data)`` without ``created_utc`` and the sections' ``seconds``,
    ``from_cache`` and ``compute_seconds``."""
    from paradrogue.report.html import results_json

    d = results_json(data)
    d.pop("created_utc")
    for s in d["sections"].values():
        for k in ("seconds", "from_cache", "compute_seconds"):
            s.pop(k)
    return d
