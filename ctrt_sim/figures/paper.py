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
    MODEL_COLOR,
    T_label,
    caption,
    end_marker_legend,
    figure,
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
    ax.plot([0.5], [R05], "x", color="tab:red", ms=7, label="paper: $R_h = 0.77$ at $r_c = 0.5$")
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
        [0.6], [mu06], "x", color="tab:red", ms=7, label="paper: $\\mu_c = 0.804$\nat $r_h = 0.6$"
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


def build_fig15(d):
    """Fig. 15: ``R_h(r_c)`` at rest, both models, and their relative difference."""
    fig, axs = figure(2, 1, size=(6.6, 6.2), sharex=True, height_ratios=(3, 1.2))
    ax, ax2 = axs[0, 0], axs[1, 0]
    for a in (ax, ax2):
        a.axvspan(0.2, 0.5, color="gold", alpha=0.15, lw=0)
    rh_curve(ax, d["hookean"], MODEL_COLOR["hookean"], "Hookean")
    rh_curve(ax, d["neo"], MODEL_COLOR["neo-hookean"], "neo-Hookean")
    rh_axes(ax)
    ax.set_xlabel(None)
    ax.text(0.35, 0.05, "CTRT range\n" + r"$0.2 < r_c < 0.5$", ha="center", fontsize=8)
    ax.set_title(rf"Hole radius vs $r_c$ at {T_label(d['T_ext'])}: both models")
    ax.legend(fontsize=9, loc="upper left")
    ax2.plot(d["r_c"], 100 * d["rel_diff"], color="tab:red", label="neo-Hookean vs Hookean")
    ax2.axhline(0, color="0.5", lw=0.8)
    ax2.axhline(-20, color="0.5", lw=0.8, ls=":", label=r"$-20\,\%$ (paper: $< 20\,\%$)")
    ax2.legend(fontsize=7.5, loc="lower right")
    ax2.set(
        xlabel=r"$r_c$ (material radius on the coin edge, in $R_c$)",
        ylabel="(neo-H. - H.)/H.\n" + r"of $R_h$ (%)",
    )
    ax2.grid(alpha=0.3)
    rd = np.abs(d["rel_diff"])
    big = d["r_c"][rd > 0.2]
    caption(
        fig,
        f"cf. paper Fig. 15: T_ext = 0, r_m = {d['r_m']:g}; |difference| "
        f"{100 * rd[d['r_c'] >= 0.2].max():.0f} % at most for r_c >= 0.2"
        + (f", > 20 % only below r_c = {big.max():.2f}" if big.size else ""),
    )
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


def build_fig17(d):
    """Fig. 17: neo-Hookean ``R_h(r_c)`` and the stability limits ``mu_c = mu`` (dashed)."""
    fig, axs = figure(size=(8.6, 5.2))
    ax = axs[0, 0]
    col = tension_colors([c["T_ext"] for c in d["curves"]])
    for c in d["curves"]:
        rh_curve(ax, c, col[c["T_ext"]], T_label(c["T_ext"]))
    greys = ("0.6", "0.35", "0.05")
    for lo, g in zip(d["loci"], greys, strict=False):
        ax.plot(
            lo["r_c"],
            lo["R_h"],
            "--",
            color=g,
            lw=1.4,
            label=rf"stability limit, $\mu = {lo['mu']:g}$",
        )
    pts = [c["point"] for c in d["crossings"] if c["point"]]
    if pts:
        ax.plot(*zip(*pts, strict=True), "x", color="tab:red", ms=6, label="release point")
    rh_axes(ax)
    end_marker_legend(ax)
    ax.set_title(r"Neo-Hookean hole radius and the stability limit $\mu_c = \mu$")
    outside_legend(ax)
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
