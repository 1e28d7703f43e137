"""What every report figure shares: its colours, a figure of a size, panels in a grid, PNG
bytes (matplotlib's Agg, no pyplot state)."""

from __future__ import annotations

import io
import math

from matplotlib import rc_context
from matplotlib.backends.backend_agg import FigureCanvasAgg
from matplotlib.figure import Figure

__all__ = ["BAD", "DPI", "FINAL", "FIRST", "GOOD", "NEAR", "OTHER_BAR", "TARGET_BAR", "figure",
           "grid", "png_bytes"]

FIRST, FINAL = "#8c8c8c", "#1f77b4"
TARGET_BAR, OTHER_BAR = "#d95f0e", "#777777"
GOOD, BAD, NEAR = "#2ca02c", "#d62728", "#ff7f0e"
DPI = 110


def figure(width: float, height: float) -> Figure:
    fig = Figure(figsize=(width, height), dpi=DPI, layout="constrained")
    FigureCanvasAgg(fig)
    return fig


def png_bytes(fig: Figure) -> bytes:
    """The figure as PNG, without a software tag (the same figure gives the same bytes)."""
    # savefig with a layout engine draws the whole figure twice (once, output disabled, to
    # lay it out); laid out here first and saved without the engine, it draws once, the
    # same pixels. The rc keys off: with them on, no engine would mean tight or constrained.
    engine = fig.get_layout_engine()
    if engine is not None:
        engine.execute(fig)
        with rc_context({"figure.autolayout": False, "figure.constrained_layout.use": False}):
            fig.set_layout_engine(None)
    buf = io.BytesIO()
    fig.savefig(buf, format="png", dpi=DPI, metadata={"Software": None})
    return buf.getvalue()


def grid(fig: Figure, n: int, ncols: int = 3):
    ncols = min(ncols, n)
    nrows = math.ceil(n / ncols)
    axes = fig.subplots(nrows, ncols, squeeze=False)
    for ax in axes.flat[n:]:
        ax.set_visible(False)
    return list(axes.flat[:n])
