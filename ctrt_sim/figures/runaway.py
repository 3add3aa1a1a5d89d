"""Where is the release a runaway? The sign of ``d mu_c / d r_c`` at fixed ``T_ext``.

The paper (Sect. 2.1.2) argues a slip feeds itself: ``r_c`` grows and the pocket needs
more friction. That holds where ``mu_c`` rises with ``r_c`` at the frozen edge tension.
Where it falls (strain-stiffening sheets at strong stretch) the slip re-sticks, or with
``mu_k = mu_s`` creeps, unless ``mu_k`` is already below the least ``mu_c`` ahead (up to
where the fold vanishes; the simulator's rule): then it runs away at once. The boundary
``r_b(T)`` (``d mu_c/d r_c = 0``) is a root at tension levels, a grid only brackets it;
the Hookean folds that are not realizable (``R' >= 0``, Sect. 2.1.3) are bounded by a
bisection on the model's validity flag (the numerics: :mod:`.slopes`). Lengths in coin
radii, tensions in T0.
"""

from __future__ import annotations

import numpy as np

from .._checks import R_M_DEFAULT
from ..model.catalog import get_material, label, shipped
from ..output._mpl import caption, figure
from .data import RELEASE_MU, release_lines
from .slopes import (
    NEAR,
    falling_region,
    map_states,
    slope_map,
    t_max_of,
    unrealizable,
    with_slope,
)

__all__ = ["build_runaway", "runaway_data", "slope_map"]

TRICK_RANGE = (0.2, 0.5)  # paper Sect. 2.1.2: "the range of stretches is 0.2 < r_c < 0.5"
T_TOP = 0.4  # T_ext axis (T0)
T_TALL = 0.8  # T_ext axis of a panel with folds that are not realizable (they lie near T_max)
DT = 0.02  # spacing of the tension levels where the boundary is solved (T0)
RED, BLUE, LINE = "#fc9272", "#9ecae1", "#08306b"
TMAX_LABEL = r"$T_{max}(r_c)$: no fold above it (grey)"
UNREAL_LABEL = "Hookean fold not realizable ($R' \\geq 0$)"


def _panel_data(mat, grid, r_m):
    """The data of one material's panel (see :func:`runaway_data`)."""
    lock = mat.lock_r_c()
    r_c = grid if lock is None else np.union1d(grid[grid > lock], [lock * (1 + 1e-6)])
    tmax = t_max_of(mat, r_c, r_m)
    # the map to T_TOP and the states near T_max that find the folds that are not
    # realizable, in one batch; with such folds the map goes on to T_TALL
    fin = np.isfinite(tmax)
    levels = np.linspace(0.0, T_TOP, round(T_TOP / DT) + 1)
    mu, valid, near = map_states(mat, r_c, levels, tmax, r_m, (r_c[fin], tmax[fin] * (1 - NEAR)))
    unreal = unrealizable(mat, r_c, tmax, r_m, near_valid=near)
    top = T_TOP if unreal is None else T_TALL  # a taller axis shows them (near T_max)
    if unreal is not None:
        more = np.linspace(0.0, T_TALL, round(T_TALL / DT) + 1)[levels.size :]
        mu2, valid2, _ = map_states(mat, r_c, more, tmax, r_m)
        levels, mu, valid = np.r_[levels, more], np.r_[mu, mu2], np.r_[valid, valid2]
    d = with_slope(mu, valid, r_c, levels, tmax)
    rel = release_lines(mat, RELEASE_MU, r_m)  # as the materials' release figure
    ok = np.isfinite(tmax)
    fall = falling_region(mat, r_c, levels, d["slope"], tmax, r_m)
    line_r, line_t = r_c[ok], tmax[ok]
    if unreal is not None:  # the region's closing point is on the T_max line too
        line_r, line_t = np.append(line_r, unreal["r_end"]), np.append(line_t, unreal["T_end"])
        order = np.argsort(line_r)
        line_r, line_t = line_r[order], line_t[order]
    at_rest = fall["boundary"][0]
    return dict(
        model=mat.name,
        params=mat.params(),
        r_c=r_c,
        lock=lock,
        top=top,
        release={mu: (c["r_c"], c["T_release"]) for mu, c in zip(RELEASE_MU, rel, strict=True)},
        falling=fall,
        unrealizable=unreal,
        T_max_line=(line_r, line_t),
        boundary_at_rest=None if np.isnan(at_rest) else float(at_rest),
        **d,
    )


def runaway_data(n_r: int = 72, r_m: float = R_M_DEFAULT) -> dict:
    """The data of the runaway figure, one panel per shipped material.

    Returns ``dict(r_c, panels, r_m)``; each panel has its ``r_c`` grid (from the locking
    limit ``lock``, None: none), ``top`` (its ``T_ext`` axis), ``T_max_line``, the
    :func:`slope_map` on levels :data:`DT` apart, ``falling`` (:func:`falling_region`),
    ``unrealizable`` (:func:`unrealizable`), ``release`` (each friction of
    :data:`RELEASE_MU` to its release locus ``(r_c, T_release)``, where the pocket holds at
    rest: :func:`~ctrt_sim.figures.data.release_lines`, as the materials' release figure)
    and ``boundary_at_rest`` (the root ``r_b(0)``, None where ``mu_c`` never falls at
    rest). Lengths in coin radii, tensions in T0.

    Parameters
    ----------
    n_r : int
        Grid size along ``r_c`` (it brackets the boundary's roots).
    r_m : float
        The held edge.
    """
    grid = np.linspace(0.05, 0.95, n_r)
    panels = [_panel_data(mat, grid, r_m) for mat in shipped()]
    return dict(r_c=grid, panels=panels, r_m=r_m)


def _regions(ax, p):
    """Red under ``T_max`` (the fold), blue where ``mu_c`` falls (clipped to the fold),
    the boundary from the same roots, and the hatched folds that are not realizable."""
    from matplotlib.patches import Polygon

    r, t = p["T_max_line"]
    fold = Polygon(
        np.column_stack([np.r_[r[0], r, r[-1]], np.r_[0.0, t, 0.0]]),
        closed=True,
        facecolor=RED,
        edgecolor="none",
        gid="fold",
    )
    ax.add_patch(fold)
    f = p["falling"]
    has = np.isfinite(f["lo"])
    if has.any():
        fill = ax.fill_betweenx(f["T"], f["lo"], f["hi"], where=has, color=BLUE, lw=0)
        fill.set_gid("falling")
        fill.set_clip_path(fold)
        rb, fin = np.asarray(f["boundary"], float), np.isfinite(f["boundary"])
        (ln,) = ax.plot(rb[fin], f["T"][fin], color=LINE, lw=1.2, gid="boundary")
        ln.set_clip_path(fold)
    u = p["unrealizable"]
    if u is not None:
        xy = np.r_[
            np.column_stack([u["r"], u["T_lo"]]),
            [[u["r_end"], u["T_end"]]],
            np.column_stack([u["r"], u["T_hi"]])[::-1],
        ]
        ax.add_patch(
            Polygon(
                xy,
                closed=True,
                facecolor="white",
                hatch="xxx",
                edgecolor="0.3",
                lw=0.6,
                gid="unrealizable",
            )
        )


def _visible_unrealizable(p) -> bool:
    u = p["unrealizable"]
    return u is not None and float(np.min(u["T_lo"])) < p["top"]


def _panel(ax, d, p):
    ax.set_facecolor("0.85")  # no fold: above T_max
    _regions(ax, p)
    ax.plot(*p["T_max_line"], color="black", lw=1.2, label=TMAX_LABEL)
    for mu, ls in zip(RELEASE_MU, ("--", ":"), strict=True):
        ax.plot(
            *p["release"][mu],
            ls,
            color="black",
            lw=1.3,
            label=rf"release tension, $\mu_s$ = {mu:g}",
        )
    if p["lock"] is not None:
        ax.axvspan(d["r_c"][0], p["lock"], facecolor="0.45", hatch="\\\\", edgecolor="0.3")
    ax.axvspan(*TRICK_RANGE, facecolor="none", edgecolor="#d62728", lw=1.2, ls="-.")
    ax.set(xlim=(d["r_c"][0], d["r_c"][-1]), ylim=(0, p["top"]))
    title = label(get_material(p["model"], **p["params"]))
    if p["top"] != T_TOP:
        title += f" (note the $T_{{ext}}$ axis, to {p['top']:g})"
    ax.set_title(title, fontsize=10)
    b = p["boundary_at_rest"]
    if b is not None:
        ax.text(
            0.98,
            0.96,
            f"at rest $\\mu_c$ falls with $r_c$ below $r_c$ = {b:.3f}",
            transform=ax.transAxes,
            ha="right",
            va="top",
            fontsize=8.5,
            bbox=dict(facecolor="white", alpha=0.85, edgecolor="none"),
            gid="boundary_at_rest",
        )


def _legend_handles(d, used):
    from matplotlib.patches import Patch

    handles = [
        Patch(color=RED, label=r"$d\mu_c/dr_c > 0$: a slip feeds itself (ejection)"),
        Patch(
            color=BLUE,
            label="$d\\mu_c/dr_c < 0$: a slip re-sticks or creeps, unless $\\mu_k$\n"
            "is below the least $\\mu_c$ ahead: then it runs away at once",
        ),
    ]
    if any(_visible_unrealizable(p) for p in d["panels"]):
        handles.append(Patch(facecolor="white", hatch="xxx", edgecolor="0.3", label=UNREAL_LABEL))
    if any(p["lock"] is not None for p in d["panels"]):
        lock = "no such sheet (Gent: beyond locking)"
        handles.append(Patch(facecolor="0.45", hatch="\\\\", edgecolor="0.3", label=lock))
    handles.append(
        Patch(facecolor="none", edgecolor="#d62728", ls="-.", label="the trick's range of $r_c$")
    )
    return handles + [ln for ln in used[0].lines if not ln.get_label().startswith("_")]


def build_runaway(d):
    """One panel per material, two columns: red where a slip feeds itself
    (``d mu_c/d r_c > 0``: ejection), blue where ``mu_c`` falls (a slip re-sticks or
    creeps unless ``mu_k`` is below the least ``mu_c`` ahead), grey where no fold exists
    (``T_ext > T_max``), hatched white where a fold exists but is not realizable. A
    spare panel holds the legend."""
    n = len(d["panels"])
    rows = -(-n // 2)
    fig, axs = figure(rows, 2, size=(10.5, 4.1 * rows), sharex=True)
    used = axs.flat[:n]
    for ax, p in zip(used, d["panels"], strict=True):
        _panel(ax, d, p)
    for k, ax in enumerate(used):
        if k >= n - 2:  # the lowest panel of each column
            ax.set_xlabel(r"$r_c$ (material radius on the coin edge; stretch on top $1/r_c$)")
            ax.xaxis.set_tick_params(labelbottom=True)
        ax.set_ylabel(r"edge tension $T_{ext}/T_0$")
    handles = _legend_handles(d, used)
    if n % 2:  # the spare panel holds the legend
        spare = axs.flat[n]
        spare.set_axis_off()
        spare.legend(handles=handles, loc="center", fontsize=8.5, frameon=False)
    else:
        used[1].legend(handles=handles, loc="upper right", fontsize=7.5, framealpha=0.9)
    fig.suptitle(
        "Where is the release a runaway? The sign of $d\\mu_c/dr_c$ at fixed edge tension",
        fontsize=11,
    )
    caption(
        fig,
        f"extra (paper Sect. 2.1.2, the subcritical claim): r_m = {d['r_m']:g}; a slip starts "
        "on a release line, at the frozen T_ext. Red: mu_c rises with r_c, the slip feeds "
        "itself (ejection). Blue: mu_c falls as r_c grows, so the slip re-sticks (or, with "
        "mu_k = mu_s, creeps) unless mu_k is already below the least mu_c ahead (up to where "
        "the fold vanishes): then it runs away at once (Mooney-Rivlin at r_c = 0.15, mu_s "
        "0.6, mu_k 0.45). Boundary: roots of d mu_c/d r_c = 0 every 0.02 T0",
    )
    return fig
