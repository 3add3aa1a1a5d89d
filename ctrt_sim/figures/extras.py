"""Figures beyond the paper: the shipped materials side by side and a simulated push.

Each ``build_*(data)`` takes the dict of the matching :mod:`.data` function and
returns a matplotlib ``Figure`` (Agg canvas, no pyplot).
"""

from __future__ import annotations

from ..output.timeline import build_timeline as run_timeline_figure
from ._draw import (
    T_label,
    caption,
    end_marker_legend,
    figure,
    model_color,
    model_label,
    model_style,
    models_profile_figure,
    mu_axes,
    mu_curve,
    rh_axes,
    rh_curve,
)
from .data import SCENE, materials


def build_materials_rh(d):
    """Extra: ``R_h(r_c)`` for the the shipped materials, one panel per ``T_ext``."""
    fig, axs = figure(1, 2, size=(11, 4.8))
    for k, (ax, pan) in enumerate(zip(axs[0], d["panels"], strict=True)):
        for key, c in pan["curves"].items():
            st = model_style(key)
            rh_curve(
                ax, c, st["color"], model_label(key), st["lw"], z=st["zorder"], alpha=st["alpha"]
            )
        rh_axes(ax)
        end_marker_legend(ax)
        ax.set_title(f"({'ab'[k]}) {T_label(pan['T_ext'])}", fontsize=11)
        ax.legend(fontsize=8, loc="lower right")
    fig.suptitle("Hole radius vs $r_c$: the shipped materials")
    caption(
        fig,
        f"extra (cf. paper Figs. 6, 15, 17): r_m = {d['r_m']:g}; the Gent curves start where "
        "the stretch 1/r_c on the coin comes within its locking limit",
    )
    return fig


def build_materials_mu(d):
    """Extra: ``mu_c(r_h)`` for the the shipped materials, one panel per ``r_c``."""
    fig, axs = figure(1, 2, size=(11, 4.8))
    for k, (ax, pan) in enumerate(zip(axs[0], d["panels"], strict=True)):
        for key, c in pan["curves"].items():
            st = model_style(key)
            mu_curve(
                ax, c, st["color"], model_label(key), st["lw"], z=st["zorder"], alpha=st["alpha"]
            )
        mu_axes(ax)
        ax.set_xlim(pan["r_c"] - 0.02, 1.0)
        ax.plot([], [], "--", color="0.3", label=r"Hookean, not realizable")
        ax.plot([], [], "o", color="0.3", ms=4, label=r"rest, $T_{ext} = 0$")
        ax.set_title(f"({'ab'[k]}) $r_c = {pan['r_c']:g}$", fontsize=11)
        ax.legend(fontsize=8, loc="upper right")
    fig.suptitle(r"Critical friction $\mu_c$ vs hole radius: the shipped materials")
    caption(
        fig,
        f"extra (cf. paper Fig. 16): r_m = {d['r_m']:g}; r_h runs from r_c (T_ext -> T_max) "
        "to the rest hole (T_ext = 0)",
    )
    return fig


def build_materials_release(d):
    """Extra: release tension and ``T_max`` against ``r_c`` for the the shipped materials."""
    fig, axs = figure(1, len(d["mus"]), size=(11, 4.8), sharey=True)
    for k, (ax, mu) in enumerate(zip(axs[0], d["mus"], strict=True)):
        for key, _ in materials():
            tm, lo = d["tmax"][key], d["release"][key][k]
            ax.plot(lo["r_c"], lo["T_release"], "-", label=model_label(key), **model_style(key))
            # T_max on top of every release curve (a release line must not hide it)
            ax.plot(tm["r_c"], tm["T_max"], ":", color=model_color(key), lw=1.5, zorder=6)
        ax.plot([], [], ":", color="0.3", label=r"$T_{max}$: fold vanishes (ejection)")
        ax.set(
            xlim=(0, 1),
            ylim=(0, 0.45),
            xlabel=r"$r_c$ (material radius on the coin edge, in $R_c$)",
        )
        ax.set_title(rf"({'ab'[k]}) release at $\mu_c = \mu_s = {mu:g}$", fontsize=11)
        ax.grid(alpha=0.3)
        ax.legend(fontsize=8, loc="upper right")
    for ax in axs[0]:
        ax.set_ylabel(r"$T_{ext}/T_0$ (edge tension)")
    fig.suptitle("Edge tension at which the coin starts to slip, and the largest a fold carries")
    caption(
        fig,
        f"extra: release tension (solid) and T_max (dotted), r_m = {d['r_m']:g}; a solid "
        "curve stops where the pocket cannot hold even at rest (or, Hookean, is not realizable)",
    )
    return fig


def build_materials_profiles(d):
    """Extra: ``R(r)`` for the the shipped materials (cf. Figs. 13/14 (b))."""
    fig = models_profile_figure(
        d,
        [k for k, _ in materials()],
        rf"Deformation $R(r)$ at {T_label(d['T_ext'])}: the shipped materials",
        f"extra (cf. paper Figs. 13/14 (b)): T_ext = {d['T_ext']:.2f} T0, r_m = {d['r_m']:g}",
        lambda pan: f"$r_c = {pan['r_c']:g}$",
    )
    return fig


def build_timeline(d):
    """Extra: the push timeline of the shipped classic scene."""
    return run_timeline_figure(
        d, f"extra: simulated push of the shipped scene {SCENE}; outcome: {d['stop_reason']}"
    )
