"""The regions and marks drawn on a panel of the map (matplotlib axes in, nothing out).

Grey and hatched where the pocket cannot hold at rest (bounded by ``mu_s = mu_c`` at
rest); dark and hatched where no such sheet exists (beyond Gent's locking stretch) or
the model does not describe it (a limit point of a material of the user's); orange
where the release state is not realizable, red where the solver failed; the paper's
range of stretches and the friction of latex on aluminium.
"""

from __future__ import annotations

import numpy as np

from ..model.catalog import get_material
from .map import PAPER_MU_LATEX_AL, PAPER_RC_RANGE

GREY, ORANGE, DARK, FAILED = "#bdbdbd", "#f6c9a3", "#555555", "#ff4d4d"


def cannot_hold(ax, rc, mus, d, mat):
    """Grey below the curve ``mu_s = |mu_c(r_c, T_ext = 0)|``; the locked strip hatched.

    Parameters
    ----------
    ax : matplotlib.axes.Axes
        The panel.
    rc, mus : ndarray
        The grid's columns (``r_c``) and rows (``mu_s``).
    d : dict of ndarray
        The panel's map data (``outcome``, ``mu_rest``).
    mat : Material
        The panel's material (its locking stretch, if any).
    """
    oc = d["outcome"]
    mu_lo, mu_hi = float(mus.min()), float(mus.max())
    # |mu_c| at rest: friction holds either way round the edge
    mu_rest = np.abs(column_value(np.where(oc == "beyond_limit", np.nan, d["mu_rest"])))
    has = np.isfinite(mu_rest)
    x, y = rc[has], np.clip(mu_rest[has], mu_lo, mu_hi)
    r_lock = mat.lock_r_c()
    if r_lock is not None and r_lock > rc.min():  # mu_rest -> infinity at the lock
        x, y = np.r_[r_lock, x], np.r_[mu_hi, y]
        ax.axvspan(rc.min(), r_lock, facecolor=DARK, edgecolor="#2b2b2b", hatch="\\\\")
        ax.text(
            0.5 * (rc.min() + r_lock),
            0.5 * (mu_lo + mu_hi),
            f"no such sheet: stretch $1/r_c$ > {1 / r_lock:.3g}\n"
            "beyond the locking limit of the rubber",
            rotation=90,
            ha="center",
            va="center",
            color="white",
            fontsize=8,
        )
    ax.fill_between(x, mu_lo, y, facecolor=GREY, edgecolor="#7a7a7a", hatch="///", lw=0)
    ax.plot(x, np.where(y > mu_lo, y, np.nan), color="black", lw=1.3)


def paper_marks(ax, rc, mus):
    """The paper's practical range of stretches and the friction of latex on aluminium.

    Parameters
    ----------
    ax : matplotlib.axes.Axes
        The panel.
    rc, mus : ndarray
        The grid's columns (``r_c``) and rows (``mu_s``).
    """
    mu_lo, mu_hi = float(mus.min()), float(mus.max())
    box = dict(facecolor="white", alpha=0.8, edgecolor="none", pad=1.0)
    ax.axvspan(*PAPER_RC_RANGE, facecolor="none", edgecolor="#d62728", lw=1.4, ls="--")
    spot = range_label_spot(float(rc.min()), float(rc.max()))
    if spot is not None:
        ax.text(
            spot[0],
            0.975,
            "paper's range $0.2 < r_c < 0.5$",
            transform=ax.get_xaxis_transform(),
            ha=spot[1],
            va="top",
            fontsize=8,
            color="#d62728",
            bbox=box,
        )
    if mu_lo <= PAPER_MU_LATEX_AL <= mu_hi:
        ax.axhline(PAPER_MU_LATEX_AL, color="#ff7f0e", ls="-.", lw=1.6)
        ax.text(
            rc.max() - 0.01 * (rc.max() - rc.min()),
            PAPER_MU_LATEX_AL + 0.01 * (mu_hi - mu_lo),
            "latex on aluminium: $\\mu \\leq 1.1$",
            ha="right",
            va="bottom",
            fontsize=8,
            color="#c55a00",
            bbox=box,
        )


def range_label_spot(lo, hi, room=0.35):
    """Where the paper's-range label goes on an axis of ``r_c``.

    Parameters
    ----------
    lo, hi : float
        The axis's ends.
    room : float
        The share of the axis the range must show for a centred label.

    Returns
    -------
    tuple or None
        ``(x, ha)``: centred on the part of the range in view, or against the axis edge
        that cuts the range when less than ``room`` of the axis shows it; None when
        none of it shows.
    """
    a, b = max(PAPER_RC_RANGE[0], lo), min(PAPER_RC_RANGE[1], hi)
    if a >= b:
        return None
    if b - a >= room * (hi - lo):
        return 0.5 * (a + b), "center"
    pad = 0.01 * (hi - lo)
    if a == lo:  # the axis starts inside the range
        return lo + pad, "left"
    if b == hi:
        return hi - pad, "right"
    return 0.5 * (a + b), "center"


def limit_points(res, k):
    """Cells of a panel beyond the model by a limit point.

    Parameters
    ----------
    res : MapResult
        The map.
    k : int
        The panel (material) index.

    Returns
    -------
    ndarray of bool
        ``beyond_limit`` cells whose stretch on the coin is within the material's limit.
    """
    model, params = res.spec.materials[k]
    d = res.data[res.labels[k]]
    within = np.asarray(get_material(model, **params).top_within_limit(d["r_c"]), bool)
    return (d["outcome"] == "beyond_limit") & within


def limit_strips(ax, rc, mask):
    """The ``r_c`` columns beyond the model by a limit point, dark and hatched.

    Parameters
    ----------
    ax : matplotlib.axes.Axes
        The panel.
    rc : ndarray
        The grid's columns.
    mask : ndarray of bool
        :func:`limit_points`; each run of its columns is drawn up to the next column
        (where the colours start), so no gap shows.
    """
    cols = mask.any(axis=0)
    j = 0
    while j < cols.size:
        if not cols[j]:
            j += 1
            continue
        k = j
        while k + 1 < cols.size and cols[k + 1]:
            k += 1
        a = rc[j - 1] if j > 0 else rc[j]
        b = rc[k + 1] if k + 1 < cols.size else rc[k]
        ax.axvspan(a, b, facecolor=DARK, edgecolor="#2b2b2b", hatch="\\\\", lw=0)
        j = k + 1


def column_value(a):
    """The first finite value in each column (``mu_rest`` depends on ``r_c`` alone)."""
    fin = np.isfinite(a)
    first = np.argmax(fin, axis=0)
    v = a[first, np.arange(a.shape[1])]
    return np.where(fin.any(axis=0), v, np.nan)


def mask_fill(ax, rc, mus, mask, color, hatch):
    """Fill the cells of ``mask`` (contoured between cells) in ``color`` with ``hatch``.

    Parameters
    ----------
    ax : matplotlib.axes.Axes
        The panel.
    rc, mus : ndarray
        The grid's columns (``r_c``) and rows (``mu_s``).
    mask : ndarray of bool
        The cells, ``(len(mus), len(rc))``.
    color, hatch : str
        matplotlib's colour and hatch pattern.
    """
    if not mask.any() or min(mask.shape) < 2:
        return
    from matplotlib.colors import ListedColormap

    ax.contourf(
        rc,
        mus,
        mask.astype(float),
        levels=[0.5, 1.5],
        cmap=ListedColormap([color]),
        hatches=[hatch],
    )
