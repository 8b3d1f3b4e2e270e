"""Figures (matplotlib, Agg). Each function returns a Figure; the CLI or the report saves it.

Physics modules never import this package.
"""

from __future__ import annotations

from ..figure_io import new_figure, save_figure, tight_layout

__all__ = ["new_figure", "save_figure", "tight_layout"]
