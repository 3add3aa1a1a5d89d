"""matplotlib figures without pyplot: an Agg canvas, no global state (imported lazily)."""

from __future__ import annotations

import bisect
import itertools

CAPTION_PT = 8.0  # caption font size (points)


def blank(size=(6.4, 4.8), layout="constrained"):
    """An empty Figure on the Agg canvas (no pyplot state), constrained-layout by default.

    Parameters
    ----------
    size : tuple of float
        Width and height in inches.
    layout : str or None
        The layout engine (``None``: the caller places the axes).

    Returns
    -------
    matplotlib.figure.Figure
    """
    from matplotlib.backends.backend_agg import FigureCanvasAgg
    from matplotlib.figure import Figure

    fig = Figure(figsize=size, layout=layout)
    FigureCanvasAgg(fig)
    return fig


def figure(nrows=1, ncols=1, size=(6.4, 4.8), **kw):
    """A constrained-layout Figure on the Agg canvas and its axes (a 2-D array).

    Parameters
    ----------
    nrows, ncols : int
        The grid of axes.
    size : tuple of float
        Width and height in inches.
    **kw
        Passed to ``Figure.subplots`` (``sharex``, ``height_ratios``, ...).

    Returns
    -------
    tuple
        ``(fig, axs)``, ``axs`` a 2-D array of axes.
    """
    fig = blank(size)
    axs = fig.subplots(nrows, ncols, squeeze=False, **kw)
    return fig, axs


def freeze_layout(fig, dpi):
    """Lay ``fig`` out once, at the resolution it will be saved at, and keep that layout:
    ``savefig`` at ``dpi`` then draws the figure once, with no layout pass of its own (a
    constrained-layout figure is otherwise laid out in a first, unrendered draw).

    Parameters
    ----------
    fig : matplotlib.figure.Figure
        The figure, complete.
    dpi : float
        The resolution it will be saved at (dots per inch).

    Returns
    -------
    matplotlib.backends.backend_agg.RendererAgg
        A renderer at that resolution, to measure the laid-out artists with.
    """
    fig.set_dpi(dpi)
    engine = fig.get_layout_engine()
    if engine is not None:
        engine.execute(fig)  # (a no-op for a figure already frozen)
        fig.set_layout_engine(None)  # (with the default rc: no engine, no layout pass)
    return fig.canvas.get_renderer()


def text_width(text, fontsize, **font):
    """Width of one line of ``text`` in points (mathtext measured as such), with the
    few per cent the rendered glyphs take beyond the outline.

    Parameters
    ----------
    text : str
        One line.
    fontsize : float
        Font size in points.
    **font
        Passed to ``FontProperties`` (``style``, ``weight``).

    Returns
    -------
    float
    """
    from matplotlib.font_manager import FontProperties
    from matplotlib.textpath import text_to_path

    prop = FontProperties(size=fontsize, **font)
    ismath = text.count("$") >= 2 and text.count("$") % 2 == 0
    w, _, _ = text_to_path.get_text_width_height_descent(text, prop, ismath=ismath)
    return 1.05 * float(w)


def wrap(fig, text, fontsize, frac=0.97, **font):
    """``text`` wrapped to ``frac`` of the width of ``fig`` (existing line breaks
    kept; a break never falls inside ``a = b`` or inside ``$...$``).

    Each line takes as many words as fit (at least one): the same lines as adding
    words one by one while the line fits, since a line only widens as words are
    added, found from a guess at the break (the last line's width per character)
    with two or three measurements a line instead of one a word.

    Parameters
    ----------
    fig : matplotlib.figure.Figure
        The figure the text goes on.
    text : str
        The text.
    fontsize : float
        Font size in points.
    frac : float
        Fraction of the figure width a line may take.
    **font
        As for :func:`text_width`.

    Returns
    -------
    str
    """
    room = frac * fig.get_figwidth() * 72
    per_char = [0.5 * fontsize]  # points a character, from the last line measured
    out = []
    for para in text.split("\n"):
        words = _words(para)
        if not words:
            out.append("")
        while words:
            k = _fitting(words, room, per_char, lambda s: text_width(s, fontsize, **font))
            out.append(" ".join(words[:k]))
            words = words[k:]
    return "\n".join(out)


def _fitting(words, room, per_char, width):
    """The most leading ``words`` (at least one) whose line is at most ``room`` wide;
    ``per_char`` (a one-element list) holds and updates the guess of a character's width."""

    def fits(k):
        line = " ".join(words[:k])
        w = width(line)
        per_char[0] = w / max(len(line), 1)
        return w <= room

    ends = list(itertools.accumulate(len(w) + 1 for w in words))  # a line's length + 1
    k = min(max(bisect.bisect_right(ends, room / per_char[0] + 1), 1), len(words))
    if fits(k):
        while k < len(words) and fits(k + 1):
            k += 1
        return k
    while k > 1:
        k -= 1
        if fits(k):
            return k
    return 1


def _words(para):
    """Words to wrap: ``x = y`` and ``$...$`` stay in one piece."""
    words = []
    for w in para.split(" "):
        if words and (w == "=" or words[-1].endswith("=") or words[-1].count("$") % 2):
            words[-1] += " " + w
        else:
            words.append(w)
    return [w for w in words if w]


def caption(fig, text):
    """A caption under the axes (what is shown, where it comes from), wrapped to the
    figure's width; the axes are laid out above it.

    Parameters
    ----------
    fig : matplotlib.figure.Figure
        A constrained-layout figure.
    text : str
        The caption.

    Returns
    -------
    matplotlib.text.Text
    """
    text = wrap(fig, text, CAPTION_PT, style="italic")
    n = text.count("\n") + 1
    bottom = (n * 1.3 * CAPTION_PT + 6.0) / (fig.get_figheight() * 72)
    fig.get_layout_engine().set(rect=(0, bottom, 1, 1 - bottom))
    return fig.text(0.5, 0.01, text, ha="center", va="bottom", fontsize=CAPTION_PT, style="italic")
