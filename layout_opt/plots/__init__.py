"""Plotting: the only part of layout_opt that imports matplotlib.

Functions take results (data) and return :class:`matplotlib.figure.Figure` objects built without
pyplot (no global state, no display needed: the Agg canvas), or save them. One module per area.
"""

from __future__ import annotations

from pathlib import Path

from matplotlib.backends.backend_agg import FigureCanvasAgg
from matplotlib.figure import Figure

__all__ = ["new_figure", "save_figure"]


def new_figure(width: float = 7.0, height: float = 5.0, **kwargs) -> Figure:
    """A Figure with an Agg canvas attached (thread-safe, no pyplot state)."""
    fig = Figure(figsize=(width, height), **kwargs)
    FigureCanvasAgg(fig)
    return fig


def save_figure(fig: Figure, path: str | Path, *, dpi: int = 120) -> Path:
    """Save ``fig`` as PNG (the caller writes into an atomic result directory)."""
    p = Path(path)
    p.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(p, dpi=dpi, bbox_inches="tight")
    return p
