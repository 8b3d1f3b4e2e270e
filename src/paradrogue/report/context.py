"""What every report section builder gets (:class:`Context`) and its figure helpers."""

from __future__ import annotations

import io
from collections.abc import Callable
from dataclasses import dataclass, field
from typing import Any

from .model import Figure, Section


@dataclass
class Context:
    """What every section builder may use."""

    quick: bool
    seeds: dict[str, int] = field(default_factory=dict)
    config: dict[str, Any] = field(default_factory=dict)

    def seed(self, name: str, default: int) -> int:
        """Seed for a named stochastic study, recorded for the page."""
        return self.seeds.setdefault(name, default)


def figure_png(fig: Any, dpi: int = 110) -> bytes:
    """Render a matplotlib figure to PNG bytes and close it."""
    from ..figure_io import close_figure, render

    buf = io.BytesIO()
    render(fig, buf, format="png", dpi=dpi, bbox_inches="tight")
    close_figure(fig)
    return buf.getvalue()


def make_figure(name: str, caption: str, fig: Any) -> Figure:
    """A report figure from a matplotlib figure."""
    return Figure(name, caption, figure_png(fig))


SectionBuilder = Callable[[Context], Section]


__all__ = ["Context", "figure_png", "make_figure", "SectionBuilder"]
