"""Matplotlib on the non-interactive Agg backend: a new figure, and its atomic save.

Shared by the figures (``plots``), the 3-D viewer's stills and videos (``viz``), the report
and the CLI; nothing here draws. Matplotlib is not thread-safe (pyplot's registry of
figures, the mathtext parser that lays out tick labels such as ``10^0``): making, laying
out, rendering and closing a figure hold :data:`FIGURE_LOCK`, so the report's sections may
draw from several threads. Code that lays out a figure calls :func:`tight_layout` here, not
``fig.tight_layout()``.
"""

from __future__ import annotations

import threading
from pathlib import Path
from typing import Any

FIGURE_LOCK = threading.RLock()
"""Held while a figure is made, laid out, rendered or closed (module docstring)."""


def new_figure(*args: Any, **kwargs: Any):
    """``plt.subplots`` on the non-interactive Agg backend."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    with FIGURE_LOCK:
        return plt.subplots(*args, **kwargs)


def tight_layout(fig: Any) -> None:
    """``fig.tight_layout()`` (text is measured: the mathtext parser runs)."""
    with FIGURE_LOCK:
        fig.tight_layout()


def render(fig: Any, target: Any, **savefig_kwargs: Any) -> None:
    """``fig.savefig(target, **savefig_kwargs)``."""
    with FIGURE_LOCK:
        fig.savefig(target, **savefig_kwargs)


def close_figure(fig: Any) -> None:
    """Close ``fig`` (drop it from pyplot's registry)."""
    import matplotlib.pyplot as plt

    with FIGURE_LOCK:
        plt.close(fig)


def save_figure(fig: Any, path: str | Path, dpi: int = 120) -> Path:
    """Save ``fig`` atomically (no half-written file) in the format of the suffix; close it."""
    from .io import atomic_path

    path = Path(path)
    with atomic_path(path) as tmp:
        render(fig, tmp, dpi=dpi, format=path.suffix.lstrip(".") or "png")
    close_figure(fig)
    return path


__all__ = ["new_figure", "tight_layout", "render", "close_figure", "save_figure",
           "FIGURE_LOCK"]
