"""What every figure shares: a matplotlib :class:`~matplotlib.figure.Figure` without pyplot (so
no GUI backend is chosen or needed, and the global backend is never switched), leg colours and
dashed limit lines. matplotlib is in the ``fmu`` extra and imported only when a figure is made.
"""

from __future__ import annotations

#: One colour per leg, leg 1 first.
LEG_COLOURS = ("#1f77b4", "#ff7f0e", "#2ca02c", "#d62728", "#9467bd", "#8c564b")


def new_figure(**options):
    """A matplotlib figure; ``ValueError`` naming the extra when matplotlib is missing."""
    try:
        from matplotlib.figure import Figure
    except ImportError:
        raise ValueError("plots need matplotlib: pip install 'hexamodel[fmu]'") from None
    return Figure(**options)


def picture_formats() -> frozenset[str]:
    """The file suffixes (without the dot, lower case) of the formats a figure can be saved
    in: matplotlib's, chosen by the file's suffix."""
    from matplotlib.backend_bases import FigureCanvasBase

    return frozenset(FigureCanvasBase.get_supported_filetypes())


def limit_lines(axis, low: float, high: float, label: str | None = "limit") -> None:
    """Dashed horizontal lines at ``low`` and ``high``, labelled once for the legend."""
    for k, value in enumerate((low, high)):
        axis.axhline(value, color="k", linestyle="--", linewidth=0.8,
                     label=label if k == 0 else None)
