"""matplotlib figures without pyplot: an Agg canvas, no global state (imported lazily)."""

from __future__ import annotations


def figure(nrows=1, ncols=1, size=(6.4, 4.8), **kw):
    """A constrained-layout Figure on the Agg canvas and its axes (a 2-D array)."""
    from matplotlib.backends.backend_agg import FigureCanvasAgg
    from matplotlib.figure import Figure

    fig = Figure(figsize=size, layout="constrained")
    FigureCanvasAgg(fig)
    axs = fig.subplots(nrows, ncols, squeeze=False, **kw)
    return fig, axs


def caption(fig, text):
    """A caption line under the axes (what is shown, where it comes from)."""
    fig.get_layout_engine().set(rect=(0, 0.05, 1, 0.95))
    fig.text(0.5, 0.01, text, ha="center", va="bottom", fontsize=8, style="italic")
