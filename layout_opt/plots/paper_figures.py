"""Drawings of the seed paper's error-analysis figures (Fig. 2-6) and the first-order validity plot.

The data come from :func:`layout_opt.studies.paper_figures.run` (its ``SlicesFigure``,
``TimeSeriesFigure`` and ``ValidityFigure`` records, told apart by their ``kind``); this module only
draws them (``layout-opt paper`` saves the figures).
"""

from __future__ import annotations

from matplotlib.figure import Figure

from .sensitivity import mc_vs_first_order_figure, slices_figure, time_series_figure

__all__ = ["draw_figure", "paper_figures"]


def draw_figure(data) -> Figure:
    """The Figure of one figure's data (a record with ``kind`` "slices", "time_series" or "validity")."""
    kind = getattr(data, "kind", None)
    if kind == "slices":
        return slices_figure(data.x, data.y, data.rows, xlabel=data.xlabel, ylabel=data.ylabel,
                             row_labels=data.row_labels, colorbar_label=data.colorbar_label, title=data.title)
    if kind == "time_series":
        return time_series_figure(data.times, data.rows, title=data.title)
    if kind == "validity":
        return mc_vs_first_order_figure(data.scale, data.curves, title=data.title, xlabel=data.xlabel,
                                        ylabel=data.ylabel)
    raise TypeError(f"not a paper figure's data: {type(data).__name__} (kind {kind!r})")


def paper_figures(result) -> list[tuple[str, Figure]]:
    """(file name ``<stem>.png``, Figure) of every figure of a
    :class:`~layout_opt.studies.paper_figures.PaperFiguresResult`, in its order."""
    return [(f"{fd.stem}.png", draw_figure(fd)) for fd in result.figures]
