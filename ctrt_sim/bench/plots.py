"""Plots of the benchmark tables (matplotlib is imported only here).

Every plot keeps its legend out of the data (one legend for the figure, under the
panels) and leaves room inside each panel for the tolerance labels. The labels are
placed after the layout: each tries a few spots round its point and takes the first
that covers no other label, no curve and no marker; a label with no free spot is left
out (its value is in the table), so no label overprints another or the data.
"""

from __future__ import annotations

import math
from pathlib import Path

from ..output.writers import save_figure

LEGEND_FONT = 8
LABEL_FONT = 6
# where a label may sit, offsets from its point (points; "w": the label's width to the left)
SPOTS = ((3, 3), (3, -9), ("w", 3), ("w", -9), (-3, 8), (-3, -15), (8, 0), ("w8", 0))
XLABEL = "achieved relative error (max over r_h, R_h, mu_c)"
MARGINS = (0.12, 0.1)  # room inside a log-log panel (fraction of the data span)


def _pyplot():
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    return plt


def _legend_below_and_save(fig, axes, path: Path, ncol: int = 3, top: float = 0.93) -> None:
    """:func:`_legend_below`, then the figure written atomically and freed."""
    _legend_below(fig, axes, ncol, top)
    save_figure(fig, path, dpi=100)
    _pyplot().close(fig)


def _legend_below(fig, axes, ncol: int = 3, top: float = 0.93) -> None:
    """One legend for all panels under them, the panels laid out above it (and below
    ``top``, the suptitle's room), then each panel's labels placed."""
    handles, labels = {}, []
    for ax in axes:
        for h, lab in zip(*ax.get_legend_handles_labels(), strict=True):
            if lab not in handles:
                handles[lab] = h
                labels.append(lab)
    if labels:
        leg = fig.legend(
            [handles[lab] for lab in labels],
            labels,
            loc="lower center",
            ncol=min(ncol, len(labels)),
            fontsize=LEGEND_FONT,
            frameon=False,
        )
        fig.canvas.draw()
        height = leg.get_window_extent().height / fig.bbox.height
        fig.tight_layout(rect=(0.0, height + 0.01, 1.0, top))
    else:
        fig.tight_layout(rect=(0.0, 0.0, 1.0, top))
    fig.canvas.draw()
    for ax in axes:
        place_labels(ax)


def _obstacles(ax):
    """The data in display space: every line's path and a box round every marker."""
    from matplotlib.transforms import Bbox

    paths, boxes = [], []
    for ln in ax.lines:
        paths.append(ln.get_transform().transform_path(ln.get_path()))
        if ln.get_marker() not in (None, "None", "", " "):
            r = 0.5 * ln.get_markersize() * ax.figure.dpi / 72 + 1
            for x, y in ln.get_transform().transform(ln.get_xydata()):
                boxes.append(Bbox.from_extents(x - r, y - r, x + r, y + r))
    return paths, boxes


def place_labels(ax) -> None:
    """Draw the labels queued on ``ax`` (``ax._pending_labels``: ``(text, (x, y), color)``
    in data coordinates), each at the first of :data:`SPOTS` where it stays in the axes and
    covers no placed label, curve or marker; a label with no such spot is left out.

    Parameters
    ----------
    ax : matplotlib.axes.Axes
        A panel, laid out (its limits and position final).
    """
    pending = getattr(ax, "_pending_labels", [])
    if not pending:
        return
    renderer = ax.figure.canvas.get_renderer()
    paths, boxes = _obstacles(ax)
    placed = [t.get_window_extent(renderer) for t in ax.texts]
    inside = ax.get_window_extent(renderer)
    for text, xy, color in pending:
        for dx, dy in SPOTS:
            ann = ax.annotate(
                text,
                xy,
                xytext=(0, dy),
                textcoords="offset points",
                fontsize=LABEL_FONT,
                color=color,
            )
            w = ann.get_window_extent(renderer).width * 72 / ax.figure.dpi
            off = -w - 3 if dx == "w" else -w - 8 if dx == "w8" else dx
            ann.set_position((off, dy))
            bb = ann.get_window_extent(renderer).padded(1)
            free = (
                inside.contains(bb.x0, bb.y0)
                and inside.contains(bb.x1, bb.y1)
                and not any(bb.overlaps(o) for o in placed + boxes)
                and not any(p.intersects_bbox(bb, filled=False) for p in paths)
            )
            if free:
                placed.append(bb)
                break
            ann.remove()
    ax._pending_labels = []


def plot_work_precision(
    path: Path,
    rows: list[dict],
    title: str,
    info: dict,
    xlabel: str = XLABEL,
) -> Path:
    """Log-log work-precision plot (time against achieved error), one panel per state.

    Returns the path written.

    Parameters
    ----------
    path : Path
        The PNG file.
    rows : list of dict
        The study's rows.
    title : str
        The figure's title.
    info : dict
        The machine's description.
    xlabel : str
        The error axis label.
    """
    fig = work_precision_figure(rows, title, info, xlabel)
    save_figure(fig, path, dpi=100)
    _pyplot().close(fig)
    return path


def work_precision_figure(rows: list[dict], title: str, info: dict, xlabel: str = XLABEL):
    """The figure of :func:`plot_work_precision`, laid out and labelled, not saved.

    Parameters
    ----------
    rows, title, info, xlabel
        As for :func:`plot_work_precision`.

    Returns
    -------
    matplotlib.figure.Figure
    """
    plt = _pyplot()
    states = list(dict.fromkeys(r["state"] for r in rows))
    fig, axs = plt.subplots(1, len(states), figsize=(6.5 * len(states), 6.0), squeeze=False)
    for ax, stt in zip(axs[0], states, strict=True):
        _panel(ax, [r for r in rows if r["state"] == stt])
        ax.set(xlabel=xlabel, ylabel="median wall time per solve (s)", title=stt)
        ax.grid(True, which="both", alpha=0.3)
        ax.margins(*MARGINS)
    fig.suptitle(
        f"{title}  (labels: requested tolerance; {info['cpus']} cpus, "
        f"python {info['python']}, {info['repeats']} repeats)",
        fontsize=10,
    )
    _legend_below(fig, axs[0])
    return fig


def _panel(ax, sub):
    """The curves of one state: time against error per method, the floor as a line."""
    for m in dict.fromkeys(r["method"] for r in sub):
        pts = [r for r in sub if r["method"] == m and math.isfinite(r["time_s"])]
        if m.startswith("Hookean"):
            if pts:  # one legend entry for every panel; the panel's value on the line
                t = pts[0]["time_s"]
                ax.axhline(t, color="k", ls=":", lw=1, label=m)
                ax.annotate(
                    f"{t * 1e6:.0f} us",
                    (0.01, t),
                    xycoords=("axes fraction", "data"),
                    xytext=(0, 3),
                    textcoords="offset points",
                    fontsize=LABEL_FONT + 1,
                )
            continue
        pts = [r for r in pts if math.isfinite(r["error"])]
        if not pts:
            continue
        err = [max(r["error"], 1e-16) for r in pts]
        (ln,) = ax.loglog(err, [r["time_s"] for r in pts], "o-", ms=4, label=m)
        queue = ax.__dict__.setdefault("_pending_labels", [])  # placed after the layout
        for r, e in zip(pts, err, strict=True):
            queue.append((f"{r['tol']:.0e}", (e, r["time_s"]), ln.get_color()))


def plot_stepping(path: Path, rows: list[dict]) -> Path:
    """Event-time errors against ``push.dt`` and ``solver.rtol``; returns the path.

    Parameters
    ----------
    path : Path
        The PNG file.
    rows : list of dict
        The stepping study's rows.

    Returns
    -------
    Path
    """
    plt = _pyplot()
    fig, (a, b) = plt.subplots(1, 2, figsize=(12, 5.2))
    styles = {
        ("quasi-static", "release_err_s"): ("o", "-", 9, "none"),
        ("quasi-static", "ejection_err_s"): ("s", "--", 6, "none"),
        ("rate-dependent (IDA)", "release_err_s"): ("^", "-", 5, None),
        ("rate-dependent (IDA)", "ejection_err_s"): ("v", "--", 5, None),
    }
    for model in dict.fromkeys(r["model"] for r in rows):
        by_dt = {r["dt"]: r for r in rows if r["model"] == model and r["rtol"] == 1e-8}
        by_rt = {r["rtol"]: r for r in rows if r["model"] == model and r["dt"] == 0.02}
        for key in ("release_err_s", "ejection_err_s"):
            mk, ls, ms, fc = styles[(model, key)]
            lab = f"{model}: {key.split('_')[0]} time"
            for ax, series in ((a, by_dt), (b, by_rt)):
                xs = sorted(series)
                ax.loglog(
                    xs,
                    [max(series[x][key], 1e-16) for x in xs],
                    marker=mk,
                    ls=ls,
                    ms=ms,
                    mfc=fc,
                    label=lab,
                )
    a.set(
        xlabel="output step push.dt (s)",
        ylabel="|error| in event time (s)",
        title="event times vs output step (solver.rtol = 1e-8)",
    )
    b.set(
        xlabel="solver.rtol",
        ylabel="|error| in event time (s)",
        title="event times vs tolerance (push.dt = 0.02 s)",
    )
    for ax in (a, b):
        ax.grid(True, which="both", alpha=0.3)
        ax.margins(*MARGINS)
    fig.suptitle(
        "classic push (r_c = 0.4, mu_s 0.6 / mu_k 0.45); reference: rtol = 1e-11. "
        "Quasi-static: ejection at the release instant, so both errors coincide",
        fontsize=9,
    )
    _legend_below_and_save(fig, (a, b), path, ncol=2)
    return path
