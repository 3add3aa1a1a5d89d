"""The paper's figures (Meng et al., Figs. 6-9 and 12-17), drawn from :mod:`.data`.

Each ``build_figNN(data)`` returns a matplotlib ``Figure`` (Agg canvas, no
pyplot). Plot conventions: a *dashed* line is a state that is not physically
realizable (a Hookean fold with R' >= 0 inside region 2, paper Sect. 2.1.3),
except in Fig. 8 (tangential tension) and Fig. 17 (the stability limit, as in
the paper), where the legend says so.
"""

from __future__ import annotations

import numpy as np

from ..model import hookean as hk
from ._draw import (
    LOCUS_STYLE,
    T_label,
    caption,
    end_marker_legend,
    figure,
    model_color,
    model_label,
    models_profile_figure,
    mu_axes,
    mu_curve,
    outside_legend,
    profile_figure,
    rc_colors,
    rh_axes,
    rh_curve,
    tension_colors,
)


def build_fig06(d):
    """Fig. 6: Hookean hole radius ``R_h`` against ``r_c`` for several ``T_ext``."""
    fig, axs = figure(size=(6.6, 5.0))
    ax = axs[0, 0]
    Ts = [c["T_ext"] for c in d["curves"]]
    col = tension_colors(Ts)
    for c in d["curves"]:
        rh_curve(ax, c, col[c["T_ext"]], T_label(c["T_ext"]))
    rh_axes(ax)
    end_marker_legend(ax)
    R05 = hk.rest_hole(0.5)
    label = rf"$r_c = 0.5$: $R_h$ = {R05:.4f} (paper: 0.77)"
    ax.plot([0.5], [R05], "x", color="tab:red", ms=7, label=label)
    ax.set_title(r"Hole radius vs $r_c$ (Hookean)")
    ax.legend(fontsize=8, loc="lower right")
    caption(
        fig,
        f"cf. paper Fig. 6: Hookean model, r_m = {d['r_m']:g}; curves end where R_h = 1 "
        "(1/r_c = stretch on the coin)",
    )
    return fig


def build_fig07(d):
    """Fig. 7: the deformation ``R(r)`` in all three regions (Hookean)."""
    fig = profile_figure(
        d,
        "R",
        r"$R/R_c$ (deformed radius)",
        "Deformation $R(r)$ in all three regions (Hookean)",
        f"cf. paper Fig. 7: Hookean model, r_m = {d['r_m']:g}; region 1 on the coin, "
        "region 2 folded back under it (R' < 0), region 3 out to the rim",
        legend_loc="lower right",
    )
    return fig


def build_fig08(d):
    """Fig. 8: radial and tangential tensions ``|T_r|``, ``|T_phi|`` (Hookean)."""
    fig = profile_figure(
        d,
        "T_r",
        r"tension per deformed length $/\,T_0$",
        r"Radial $|T_r|$ and tangential $|T_\phi|$ tensions (Hookean)",
        f"cf. paper Fig. 8: Hookean model, r_m = {d['r_m']:g}; magnitudes, T0 = 4 G h0; "
        "T_r vanishes at the hole and equals T_ext at the rim",
        second="T_phi",
        legend_loc="upper right",
    )
    return fig


def build_fig09(d):
    """Fig. 9: the sheet thickness ``h/h0`` (Hookean)."""
    fig = profile_figure(
        d,
        "thickness",
        r"$h/h_0$ (sheet thickness)",
        "Thickness of the sheet (Hookean)",
        f"cf. paper Fig. 9: Hookean model, r_m = {d['r_m']:g}; h/h0 = r/(s R' R): "
        "jumps at the coin edge, continuous at the hole",
        legend_loc="lower right",
    )
    return fig


def build_fig12(d):
    """Fig. 12: Hookean ``mu_c`` against ``r_h`` (Eq. 18), the not-realizable parts dashed."""
    fig, axs = figure(size=(8.4, 5.0))
    ax = axs[0, 0]
    col = rc_colors([c["r_c"] for c in d["curves"]])
    for c in d["curves"]:
        mu_curve(ax, c, col[c["r_c"]], rf"$r_c = {c['r_c']:g}$")
    mu_axes(ax)
    ax.plot([], [], "--", color="0.3", label="not realizable\n" + r"($R' \geq 0$ in region 2)")
    ax.plot([], [], "o", color="0.3", ms=4, label=r"rest, $T_{ext} = 0$")
    mu06 = hk.mu_c(0.5, 0.6)
    ax.plot(
        [0.6],
        [mu06],
        "x",
        color="black",
        ms=8,
        mew=1.8,
        label=f"$r_c = 0.5$, $r_h = 0.6$:\n$\\mu_c$ = {mu06:.4f} (paper: 0.804)",
    )
    ax.set_title(r"Critical friction $\mu_c$ vs hole radius (Hookean, Eq. 18)")
    outside_legend(ax)
    caption(
        fig,
        f"cf. paper Fig. 12: Hookean model, r_m = {d['r_m']:g}; r_h runs from r_c "
        "(T_ext -> T_max) to the rest hole (T_ext = 0); smaller r_h = larger T_ext",
    )
    return fig


def build_fig13(d):
    """Fig. 13: Hookean vs neo-Hookean ``R(r)`` at ``r_c = 0.5``."""
    return _build_models_profiles(d, 13)


def build_fig14(d):
    """Fig. 14: Hookean vs neo-Hookean ``R(r)`` at ``r_c = 0.2``."""
    return _build_models_profiles(d, 14)


def fig15_caption(d):
    """Fig. 15's caption, its numbers from the data.

    Parameters
    ----------
    d : dict
        From :func:`ctrt_sim.figures.data.fig15_data`.

    Returns
    -------
    str
        The largest difference on the trick's range (in %, one decimal) and the ``r_c``
        below which it exceeds the paper's 20 % (three decimals).
    """
    lo, hi = d["band"]
    text = (
        f"cf. paper Fig. 15: T_ext = {d['T_ext']:g}, r_m = {d['r_m']:g}; |difference| at most "
        f"{100 * d['max_diff_band']:.1f} % on {lo:g} <= r_c <= {hi:g} (at r_c = "
        f"{d['r_c_max_diff']:g})"
    )
    if np.isfinite(d["r_c_cross"]):
        text += f"; it exceeds {100 * d['limit']:.0f} % only for r_c < {d['r_c_cross']:.3f}"
    return text


def build_fig15(d):
    """Fig. 15: ``R_h(r_c)`` at rest, both models, and their relative difference."""
    fig, axs = figure(2, 1, size=(6.8, 6.6), sharex=True, height_ratios=(3, 1.4))
    ax, ax2 = axs[0, 0], axs[1, 0]
    lo, hi = d["band"]
    for a in (ax, ax2):
        a.axvspan(lo, hi, color="gold", alpha=0.15, lw=0)
    rh_curve(ax, d["hookean"], model_color("hookean"), model_label("hookean"))
    rh_curve(ax, d["neo"], model_color("neo-hookean"), model_label("neo-hookean"))
    rh_axes(ax)
    ax.set_xlabel(None)
    ax.text(
        0.5 * (lo + hi), 0.05, "CTRT range\n" + rf"${lo:g} < r_c < {hi:g}$", ha="center", fontsize=8
    )
    ax.set_title(rf"Hole radius vs $r_c$ at {T_label(d['T_ext'])}: both models")
    end_marker_legend(ax)
    ax.legend(fontsize=9, loc="upper left")
    pct = 100 * d["rel_diff"]
    ax2.plot(d["r_c"], pct, color="tab:red", label="neo-Hookean vs Hookean")
    ax2.axhline(0, color="0.5", lw=0.8)
    lim = 100 * d["limit"]
    ax2.axhline(
        -lim, color="0.5", lw=0.8, ls=":", label=rf"$-{lim:.0f}\,\%$ (paper: $< {lim:.0f}\,\%$)"
    )
    k = np.argmin(np.abs(d["r_c"] - d["r_c_max_diff"]))
    ax2.plot(
        [d["r_c_max_diff"]],
        [pct[k]],
        "s",
        color="tab:red",
        mfc="white",
        ms=5,
        label=rf"largest on ${lo:g} \leq r_c \leq {hi:g}$: ${pct[k]:.1f}\,\%$",
    )
    if np.isfinite(d["r_c_cross"]):
        ax2.plot(
            [d["r_c_cross"]],
            [-lim],
            "o",
            color="black",
            ms=5,
            label=rf"$-{lim:.0f}\,\%$ at $r_c = {d['r_c_cross']:.3f}$",
        )
    ax2.legend(fontsize=7.5, loc="lower right")
    ax2.set(
        xlabel=r"$r_c$ (material radius on the coin edge, in $R_c$)",
        ylabel="(neo-H. - H.)/H.\n" + r"of $R_h$ (%)",
        ylim=(1.12 * min(pct.min(), -lim), 3.0),
    )
    ax2.grid(alpha=0.3)
    caption(fig, fig15_caption(d))
    return fig


def build_fig16(d):
    """Fig. 16: ``mu_c`` against ``r_h``, both models."""
    fig, axs = figure(size=(8.4, 5.0))
    ax = axs[0, 0]
    col = rc_colors([c["r_c"] for c in d["neo"]])
    for ch, cn in zip(d["hookean"], d["neo"], strict=True):
        mu_curve(ax, cn, col[cn["r_c"]], rf"$r_c = {cn['r_c']:g}$", lw=2.4)
        mu_curve(ax, ch, col[ch["r_c"]], None, lw=1.0)
    mu_axes(ax)
    ax.plot([], [], "-", color="0.3", lw=2.4, label="neo-Hookean")
    ax.plot([], [], "-", color="0.3", lw=1.0, label="Hookean")
    ax.plot([], [], "--", color="0.3", lw=1.0, label="Hookean, not\nrealizable")
    ax.plot([], [], "o", color="0.3", ms=4, label=r"rest, $T_{ext} = 0$")
    ax.set_title(r"Critical friction $\mu_c$ vs hole radius: both models")
    outside_legend(ax)
    caption(
        fig,
        f"cf. paper Fig. 16 (compare Fig. 12): Hookean (thin) and neo-Hookean (thick), "
        f"r_m = {d['r_m']:g}",
    )
    return fig


def fig17_zoom(d, pad=0.03):
    """The limits of Fig. 17's zoomed panel: every release point and the ends of every
    stability limit, with a margin.

    Parameters
    ----------
    d : dict
        From :func:`ctrt_sim.figures.data.fig17_data`.
    pad : float
        Margin in ``R_h`` (twice that in ``r_c``).

    Returns
    -------
    tuple
        ``((x0, x1), (y0, y1))``.
    """
    pts = [c["point"] for c in d["crossings"] if c["point"]]
    xs = [p[0] for p in pts] + [x for lo in d["loci"] for x in lo["ends"]]
    ys = [p[1] for p in pts] + [
        float(np.min(lo["R_h"][lo["r_c"] >= min(xs)])) for lo in d["loci"] if lo["r_c"].size
    ]
    return (min(xs) - 2 * pad, max(xs) + 2 * pad), (min(ys) - pad, 1.0 + pad / 2)


def _fig17_panel(ax, d, col, zoom=None):
    for c in d["curves"]:
        rh_curve(ax, c, col[c["T_ext"]], T_label(c["T_ext"]))
    for lo, (color, dashes) in zip(d["loci"], LOCUS_STYLE, strict=False):
        label = rf"stability limit $\mu_c = \mu = {lo['mu']:g}$"
        ax.plot(lo["r_c"], lo["R_h"], color=color, ls=dashes, lw=1.6, label=label, zorder=3)
        pts = [c["point"] for c in d["crossings"] if c["point"] and c["mu"] == lo["mu"]]
        if pts:
            ax.plot(*zip(*pts, strict=True), "x", color=color, ms=7, mew=2.0, zorder=5)
    rh_axes(ax)
    if zoom is not None:
        ax.set(xlim=zoom[0], ylim=zoom[1])


def build_fig17(d):
    """Fig. 17: neo-Hookean ``R_h(r_c)`` and the stability limits ``mu_c = mu`` (dashed),
    the whole range (a) and zoomed on the limits and release points (b)."""
    from matplotlib.patches import Rectangle

    fig, axs = figure(1, 2, size=(13.0, 5.4), width_ratios=(1, 1.1))
    col = tension_colors([c["T_ext"] for c in d["curves"]])
    zoom = fig17_zoom(d)
    _fig17_panel(axs[0, 0], d, col)
    _fig17_panel(axs[0, 1], d, col, zoom)
    (x0, x1), (y0, y1) = zoom
    axs[0, 0].add_patch(Rectangle((x0, y0), x1 - x0, y1 - y0, fill=False, ec="0.3", lw=0.9))
    axs[0, 0].text(x1, y0 - 0.01, "zoomed in (b)", ha="right", va="top", fontsize=8, color="0.3")
    axs[0, 0].set_title("(a) the whole range", fontsize=11)
    axs[0, 1].set_title(r"(b) zoomed: stability limits and release points", fontsize=11)
    ax = axs[0, 1]
    ax.plot([], [], "x", color="0.3", ms=7, mew=2.0, label="release point (colour of its $\\mu$)")
    end_marker_legend(ax)
    outside_legend(ax, handlelength=3.6)
    fig.suptitle(r"Neo-Hookean hole radius and the stability limit $\mu_c = \mu$")
    caption(
        fig,
        f"cf. paper Fig. 17: neo-Hookean, r_m = {d['r_m']:g}; solid: R_h at fixed T_ext; "
        "dashed: states with mu_c = mu; the coin is released where they cross",
    )
    return fig


def _build_models_profiles(d, fignum):
    fig = models_profile_figure(
        d,
        ("hookean", "neo-hookean"),
        f"Deformation $R(r)$, $r_c = {d['r_c']:g}$: Hookean vs neo-Hookean",
        f"cf. paper Fig. {fignum}: Hookean and neo-Hookean models, r_c = {d['r_c']:g}, "
        f"r_m = {d['r_m']:g}; (a) T_ext = 0, (b) T_ext = 0.10 T0",
        lambda pan: T_label(pan["T_ext"]),
    )
    return fig
