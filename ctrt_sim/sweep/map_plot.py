"""The "will the trick work?" map as a picture: one panel per material.

Colour: the edge tension that releases the coin where the pocket holds; grey:
the pocket cannot hold at rest; hatched: no such sheet (beyond the locking
stretch) or a release state that is not realizable. matplotlib is imported
only here.
"""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np

from ..model.catalog import get_material, label
from ..output._mpl import blank, wrap
from .map import PAPER_MU_LATEX_AL, MapResult
from .map_regions import (
    DARK,
    FAILED,
    GREY,
    ORANGE,
    cannot_hold,
    limit_points,
    limit_strips,
    mask_fill,
    paper_marks,
)

# what bounds the release tension, where a model bounds it (see the README)
_PLATEAU = {"neo-hookean": ": release below $T_0/4$ (its plateau at large stretch)"}
STAR = "#ff2fb0"
DPI = 110  # map.png's resolution


def _title(model: str, params: dict) -> str:
    return label(get_material(model, **params))


def _levels(res):
    finite = [d["T_release"] for d in res.data.values() if np.isfinite(d["T_release"]).any()]
    tmax = max((float(np.nanmax(t)) for t in finite), default=0.1)
    step = 0.025 if tmax <= 0.3 else 0.05
    top = step * math.ceil(tmax / step - 1e-9)
    return np.linspace(0.0, top, int(round(top / step)) * 2 + 1)


def _contours(ax, rc, mus, d, levels, avoid=()):
    T = _fill_for_contours(d["T_release"], d["outcome"], d["mu_rest"])
    if not (np.isfinite(T).any() and len(rc) > 1 and len(mus) > 1):
        return None
    cf = ax.contourf(rc, mus, T, levels=levels, cmap="viridis")
    cs = ax.contour(rc, mus, T, levels=levels[::2][1:], colors="white", linewidths=0.6)
    room = (d["outcome"] == "holds") & (_spacing(T, rc, mus, levels[2] - levels[0]) > 0.05)
    spots = _label_spots(cs, rc, mus, room, avoid)
    if spots:
        ax.clabel(cs, fmt="%.3g", fontsize=7, inline_spacing=2, manual=spots)
    return cf


def _spacing(T, rc, mus, step):
    """Distance between neighbouring labelled contours (``step`` apart in T), as a
    fraction of the axes, at every grid point."""
    with np.errstate(invalid="ignore", divide="ignore"):
        d_mu, d_rc = np.gradient(T, mus, rc)
        g = np.hypot(d_rc * np.ptp(rc), d_mu * np.ptp(mus))
        return np.where(np.isfinite(g), step / g, 0.0)


def _label_spots(cs, rc, mus, holds, avoid=(), margin=0.08, apart=0.14):
    """One spot per contour level for its label, in data coordinates: on the contour,
    inside the axes by ``margin`` (a fraction of the axes), clear of the paper's marks
    along the top and of the latex line, where ``holds`` (the pocket holds and the
    contours leave room for a label), at least ``apart``
    from the other labels and from the points ``avoid``; as near mid-height as that
    allows."""
    x0, x1, y0, y1 = rc.min(), rc.max(), mus.min(), mus.max()
    y_latex = (PAPER_MU_LATEX_AL - y0) / (y1 - y0)
    spots = []
    taken = [((x - x0) / (x1 - x0), (y - y0) / (y1 - y0)) for x, y in avoid]
    for segs in cs.allsegs:
        best = None
        for seg in segs:
            fx, fy = (seg[:, 0] - x0) / (x1 - x0), (seg[:, 1] - y0) / (y1 - y0)
            ix = np.clip(np.searchsorted(rc, seg[:, 0]), 0, rc.size - 1)
            iy = np.clip(np.searchsorted(mus, seg[:, 1]), 0, mus.size - 1)
            ok = (fx > margin) & (fx < 1 - margin) & (fy > margin) & (fy < 0.84)
            ok &= np.abs(fy - y_latex) > 0.06
            ok &= holds[iy, ix]
            for t in taken:
                ok &= np.hypot(fx - t[0], fy - t[1]) > apart
            if ok.any():
                k = np.flatnonzero(ok)[np.argmin(np.abs(fy[ok] - 0.45))]
                if best is None or abs(fy[k] - 0.45) < best[0]:
                    best = (abs(fy[k] - 0.45), seg[k], (fx[k], fy[k]))
        if best is not None:
            spots.append(tuple(best[1]))
            taken.append(best[2])
    return spots


def _axes_labels(ax, k, n, ncol, rc):
    if k + ncol >= n:
        ax.set_xlabel("$r_c$: material radius on the coin's edge (coin radii)")
        ax.tick_params(labelbottom=True)
    if k % ncol == 0:
        ax.set_ylabel("static friction of rubber on coin $\\mu_s$")
    with np.errstate(divide="ignore"):
        sec = ax.secondary_xaxis("top", functions=(_inv, _inv))
    sec.set_xticks([t for t in (1.5, 2, 2.5, 3, 4, 5, 7, 10) if rc.min() <= 1 / t <= rc.max()])
    sec.tick_params(labelsize=8)
    if k < ncol:
        sec.set_xlabel("stretch on top of the coin $1/r_c$", fontsize=9)


def _panel(ax, res, k, levels, ncol, title_y):
    spec = res.spec
    rc, mus = np.asarray(spec.r_c), np.asarray(spec.mu_s)
    model, params = spec.materials[k]
    label = res.labels[k]
    d = res.data[label]
    cf = _contours(ax, rc, mus, d, levels, [spec.mark] if spec.mark is not None else [])
    mask_fill(ax, rc, mus, d["outcome"] == "not_realizable", ORANGE, "xx")
    mask_fill(ax, rc, mus, d["outcome"] == "failed", FAILED, "..")
    limit_strips(ax, rc, limit_points(res, k))
    cannot_hold(ax, rc, mus, d, get_material(model, **params))
    paper_marks(ax, rc, mus)
    title = _title(model, params) + _PLATEAU.get(model, "")
    if spec.mark is not None:
        ax.plot(*spec.mark, marker="*", ms=13, mfc=STAR, mec="white", mew=0.8, zorder=5)
        title += "\n" + _mark_text(res.marks.get(label), spec.T0_N_per_m)
    ax.set_title(title, fontsize=TITLE_PT, y=title_y)  # placed, not fitted at each draw
    ax.set_xlim(rc.min(), rc.max())
    ax.set_ylim(float(mus.min()), float(mus.max()))
    _axes_labels(ax, k, len(res.labels), ncol, rc)
    return cf


def _rest_curve_label(res) -> str:
    """The rest curve's legend: ``|mu_c|`` where some ``mu_c`` at rest is negative (the
    tension under the coin's edge above the one on top: friction holds the other way)."""
    if any(np.nanmin(d["mu_rest"], initial=0.0) < 0 for d in res.data.values()):
        return "$\\mu_s = |\\mu_c|$ at rest"
    return "$\\mu_s = \\mu_c$ at rest"


def _legend_handles(res):
    from matplotlib.lines import Line2D
    from matplotlib.patches import Patch

    spec = res.spec
    handles = [
        Patch(facecolor=GREY, edgecolor="#7a7a7a", hatch="///", label="cannot hold at rest"),
        Line2D([], [], color="black", lw=1.3, label=_rest_curve_label(res)),
    ]
    if any((d["outcome"] == "not_realizable").any() for d in res.data.values()):
        handles.append(
            Patch(
                facecolor=ORANGE,
                hatch="xx",
                label="holds, but the release state is not realizable "
                "(Hookean fold with $R' \\geq 0$)",
            )
        )
    if any(limit_points(res, k).any() for k in range(len(res.labels))):
        handles.append(
            Patch(
                facecolor=DARK,
                edgecolor="#2b2b2b",
                hatch="\\\\",
                label="beyond the model: the edge tension peaks before the fold vanishes "
                "(a limit point)",
            )
        )
    if any((d["outcome"] == "failed").any() for d in res.data.values()):
        handles.append(Patch(facecolor=FAILED, hatch="..", label="solver failed"))
    if spec.mark is not None:
        handles.append(
            Line2D(
                [],
                [],
                marker="*",
                ls="",
                ms=12,
                mfc=STAR,
                mec="white",
                label=f"$r_c$ = {spec.mark[0]:g}, $\\mu_s$ = {spec.mark[1]:g}",
            )
        )
    return handles


def _suptitle_text(spec) -> str:
    sub = f"Held edge at material radius $r_m$ = {spec.r_m:g} coin radii"
    if spec.units:
        u = spec.units
        sub += (
            f";  $G$ = {u['shear_modulus_MPa']:g} MPa, $h_0$ = {u['thickness_mm']:g} mm, "
            f"coin radius {u['coin_radius_mm']:g} mm; the pull on the held edge (N) is in map.csv"
        )
    return (
        "Will the trick work?   Colour: the pocket holds the coin, and pushing until the edge"
        " tension reaches the colour releases it.\nGrey: the friction is too low, the rubber"
        " slips over the coin's edge at once and no pocket forms.\n" + sub + "."
    )


# map.png's layout, fixed, in inches: every text that sets a margin has a known font size
# and number of lines, so no layout pass measures the drawn figure (it cost more than
# drawing it). Font sizes in points; one line of text takes 1.2 times its size.
SUP_PT, TITLE_PT, LEGEND_PT = 10.0, 9.5, 8.5
EDGE = 0.08  # the figure's top and bottom margins
LEFT = 0.62  # the y tick labels and the y label
GAP_X = 0.36  # between columns (the y axis is shared: tick marks only)
X_DECOR = 0.5  # under a panel with x tick labels: them and the x label
TITLE_UP = (0.2, 0.36)  # a title above its panel: over the stretch scale's tick labels,
# and in the top row its label; the title's own pad, 6 pt, and lines come on top
ROW_GAP = 0.15  # between a row and the titles of the next
BAR_GAP = (0.75, 0.2)  # panels to colour bar: with its scale in N/m on the left, without
BAR_RIGHT = (0.72, 0.9)  # right of the colour bar: its tick labels and label (1, 2 lines)
BAR_LABEL = "edge tension that releases the coin,{}$T_{{ext}}/T_0$   ($T_0 = 4 G h_0$)"
BAR_SHRINK, BAR_ASPECT = 0.85, 30.0  # the bar's height (of the panels') and its length/width


def _lines(n, pt):
    return n * 1.2 * pt / 72


def _layout(size, n, ncol, title_lines, sup_lines, legend_rows, bar_gap, bar_right=BAR_RIGHT[0]):
    """Where everything goes: ``(panels, title_y, bar, legend_y, sup_y)``: the panels'
    and the colour bar's rectangles ``[x0, y0, width, height]``, the bottom of the
    legend and the top of the figure title in figure fractions, and the height of each
    panel's title in its axes' fraction, for a figure of ``size`` (inches) with ``n``
    panels in ``ncol`` columns."""
    W, H = size
    nrow = math.ceil(n / ncol)
    labelled = [
        any(k + ncol >= n for k in range(r * ncol, min(n, r * ncol + ncol))) for r in range(nrow)
    ]
    above = [
        TITLE_UP[r == 0] + 6 / 72 + _lines(title_lines, TITLE_PT) + (0.0 if r == 0 else ROW_GAP)
        for r in range(nrow)
    ]
    top = EDGE + _lines(sup_lines, SUP_PT) + 0.14
    legend = EDGE + _lines(legend_rows, LEGEND_PT) + 0.15
    h = (H - top - legend - sum(above) - X_DECOR * sum(labelled)) / nrow
    rows, y = [], H - top
    for r in range(nrow):
        y -= above[r] + h
        rows.append(y)
        y -= X_DECOR * labelled[r]
    block = (rows[0] + h) - rows[-1]
    bar_h = BAR_SHRINK * block
    bar_w = bar_h / BAR_ASPECT
    w = (W - LEFT - GAP_X * (ncol - 1) - bar_gap - bar_w - bar_right) / ncol
    panels = [
        [(LEFT + (k % ncol) * (w + GAP_X)) / W, rows[k // ncol] / H, w / W, h / H] for k in range(n)
    ]
    title_y = [1.0 + TITLE_UP[k < ncol] / h for k in range(n)]
    x_bar = LEFT + ncol * w + GAP_X * (ncol - 1) + bar_gap
    bar = [x_bar / W, (rows[-1] + 0.5 * (block - bar_h)) / H, bar_w / W, bar_h / H]
    return panels, title_y, bar, EDGE / H, 1.0 - EDGE / H


def map_figure(res: MapResult, dpi: float = DPI):
    """The figure of :func:`plot_map`, laid out (a fixed layout, see :func:`_layout`) and
    measured at ``dpi``, not drawn yet.

    Parameters
    ----------
    res : MapResult
        From :func:`ctrt_sim.sweep.map.compute_map`.
    dpi : float
        The resolution it will be saved at.

    Returns
    -------
    matplotlib.figure.Figure
    """
    n = len(res.labels)
    ncol = 1 if n == 1 else 2
    nrow = math.ceil(n / ncol)
    fig = blank((6.0 * ncol + 1.6, 4.6 * nrow + 1.6), layout=None)
    T0 = res.spec.T0_N_per_m
    fig.set_dpi(dpi)
    r = fig.canvas.get_renderer()  # at dpi, to measure with (the draw reuses what it measures)
    sup = fig.suptitle(_suptitle_text(res.spec), fontsize=SUP_PT, va="top")
    if sup.get_window_extent(r).width > 0.97 * fig.bbox.width:  # a narrow figure
        sup.set_text(wrap(fig, sup.get_text(), SUP_PT))
    handles = _legend_handles(res)
    per_row = len(handles) if ncol == 2 else 2
    panels, title_y, bar, legend_y, sup_y = _layout(
        fig.get_size_inches(),
        n,
        ncol,
        1 + (res.spec.mark is not None),
        sup.get_text().count("\n") + 1,
        math.ceil(len(handles) / per_row),
        BAR_GAP[T0 is None],
        BAR_RIGHT[nrow == 1],  # one row: a short bar, its label on two lines
    )
    axs = fig.subplots(nrow, ncol, squeeze=False, sharex=True, sharey=True)
    levels = _levels(res)
    cfs = []
    for k in range(n):
        ax = axs[k // ncol][k % ncol]
        ax.set_position(panels[k])
        cfs.append(_panel(ax, res, k, levels, ncol, title_y[k]))
    for k in range(n, nrow * ncol):
        axs[k // ncol][k % ncol].set_visible(False)
    cf = next((c for c in cfs if c is not None), None)
    if cf is not None:
        cb = fig.colorbar(cf, cax=fig.add_axes(bar), ticks=levels[::2])
        cb.ax.yaxis.set_major_formatter(_plain())
        cb.set_label(BAR_LABEL.format("\n" if nrow == 1 else " "))
        if T0 is not None:
            sec = cb.ax.secondary_yaxis("left", functions=(lambda t: t * T0, lambda s: s / T0))
            sec.set_ylabel(f"in N/m  ($T_0$ = {T0:.4g} N/m)", labelpad=2)
    fig.legend(
        handles=handles,
        loc="lower center",
        bbox_to_anchor=(0.5, legend_y),
        ncol=per_row,
        fontsize=LEGEND_PT,
        frameon=False,
    )
    sup.set_y(sup_y)
    _drop_cut_labels(fig, r)
    return fig


def _plain():
    """Tick labels as the shortest decimal (0.05, not 0.0500)."""
    from matplotlib.ticker import FuncFormatter

    return FuncFormatter(lambda v, _: f"{v:.10g}")


def _drop_cut_labels(fig, r):
    """Remove any contour label that the laid-out axes would cut (a safety net: the
    spots are chosen inside), measured with the renderer ``r``, without drawing."""
    for ax in fig.axes:
        box = ax.get_window_extent(r)
        for t in list(ax.texts):
            if _is_clabel(ax, t):
                e = t.get_window_extent(r)
                if e.x0 < box.x0 or e.x1 > box.x1 or e.y0 < box.y0 or e.y1 > box.y1:
                    t.remove()


def _is_clabel(ax, t):
    from matplotlib.contour import ContourSet

    return any(isinstance(c, ContourSet) and t in c.labelTexts for c in ax.collections)


def plot_map(res: MapResult, path: Path) -> None:
    """Filled contours of the release tension, one panel per material, written to ``path``.

    Parameters
    ----------
    res : MapResult
        The computed map.
    path : Path
        The ``.png`` to write (the caller writes it atomically).

    Returns
    -------
    None
    """
    Path(path).write_bytes(map_png(res))


def map_png(res: MapResult) -> bytes:
    """The bytes of the ``.png`` that :func:`plot_map` writes (drawn in memory, to be
    written once its map.csv is).

    Parameters
    ----------
    res : MapResult
        The computed map.

    Returns
    -------
    bytes
    """
    import io

    buf = io.BytesIO()
    # one draw (the layout is fixed); zlib's fastest level: a third less time, 4 % more bytes
    map_figure(res, DPI).savefig(buf, format="png", dpi=DPI, pil_kwargs={"compress_level": 1})
    return buf.getvalue()


def prepare() -> None:
    """Import what :func:`plot_map` draws with (matplotlib), ahead of it: work for a
    process that waits while a pool solves the map."""
    import matplotlib.backends.backend_agg  # noqa: F401
    import matplotlib.contour  # noqa: F401
    import matplotlib.figure  # noqa: F401


def _inv(x):
    x = np.asarray(x, dtype=float)
    with np.errstate(divide="ignore", invalid="ignore"):
        return np.where(x > 1e-6, 1.0 / np.maximum(x, 1e-6), 1e6)


def _mark_text(m, T0) -> str:
    if m is None or m["outcome"] != "holds":
        what = {"cannot_hold": "cannot hold", "beyond_limit": "no such sheet"}
        return "at the star: " + what.get(m["outcome"] if m else "", "no release state")
    t = f"at the star: release at {m['T_release']:.3g} $T_0$"
    if T0 is not None:
        t += f" = {m['T_release'] * T0:.3g} N/m, edge pull {m['edge_force_N']:.3g} N"
    return t


def _fill_for_contours(T, oc, mu_rest):
    """``T_release`` ready for contourf: 0 where the pocket cannot hold (it goes to 0 at
    that boundary when ``mu_c`` at rest is positive; where it is negative the release
    tension does not, and those cells stay blank under the grey), and the nearest value
    along ``mu_s`` under a hatched region, so that colour and hatching meet without a
    gap; the hatching is drawn on top."""
    T = np.where((oc == "cannot_hold") & ~(mu_rest < 0), 0.0, T)
    for j in range(T.shape[1]):
        col = T[:, j]
        fin = np.flatnonzero(np.isfinite(col))
        if fin.size and fin.size < col.size:
            near = fin[np.abs(np.arange(col.size)[:, None] - fin[None, :]).argmin(axis=1)]
            keep = (oc[:, j] == "not_realizable") | (oc[:, j] == "failed")
            T[:, j] = np.where(keep, col[near], col)
    return T
