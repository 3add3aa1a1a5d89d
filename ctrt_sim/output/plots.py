"""Static plots of one equilibrium (matplotlib is imported only here, lazily)."""

from __future__ import annotations

from pathlib import Path

import numpy as np

from ._mpl import figure, wrap
from .writers import save_figure

_REGIONS = {
    1: ("tab:blue", "region 1: on the coin"),
    2: ("tab:red", "region 2: folded back under the coin"),
    3: ("tab:green", "region 3: out to the held edge"),
}
_MOUTH = dict(marker="o", ms=7, mfc="white", mec="black", mew=1.5, ls="", zorder=5, clip_on=False)


def material_label(mat) -> str:
    """``neo-Hookean``, ``Gent ($J_m$ = 30)``, ...: the material as the figures name it.

    Parameters
    ----------
    mat : Material
        A material object.

    Returns
    -------
    str
    """
    from ..model.catalog import label

    return label(mat)


def _title(e) -> str:
    t = (
        f"{material_label(e.material)}: $r_c$ = {e.r_c:g}, $T_{{ext}}$ = {e.T_ext:.4g} $T_0$, "
        f"$r_m$ = {e.r_m:g}  $\\rightarrow$  $r_h$ = {e.r_h:.4f}, $R_h$ = {e.R_h:.4f}, "
        f"$\\mu_c$ = {e.mu_c:.4f}"
    )
    return t + ("" if e.valid else f"   [NOT VALID: {e.reason}]")


def _legend(fig, e):
    from matplotlib.lines import Line2D

    handles = [Line2D([], [], color=c, lw=2, label=lab) for c, lab in _REGIONS.values()]
    handles += [
        Line2D([], [], color="0.3", ls="-", label=r"$|T_r|$ radial (solid)"),
        Line2D([], [], color="0.3", ls="--", label=r"$|T_\phi|$ hoop (dashed)"),
        Line2D([], [], color="0.5", ls=":", label=rf"coin edge $r = r_c$ = {e.r_c:g}"),
        Line2D(
            [],
            [],
            **_MOUTH,
            label=rf"pocket mouth (the hole): $r = r_h$ = {e.r_h:.4f}, $R = R_h$ = {e.R_h:.4f}",
        ),
    ]
    fig.legend(handles=handles, loc="outside lower center", ncol=3, fontsize=8.5, frameon=False)


def profile_figure(e, n: int = 300):
    """The figure of :func:`plot_profile`: ``R(r)``, tensions and thickness of one state.

    Parameters
    ----------
    e : Equilibrium
        The state to draw.
    n : int
        Points per region.

    Returns
    -------
    matplotlib.figure.Figure
    """
    p = e.profile(n)
    fig, axs = figure(1, 3, size=(14, 5.0))
    ax_R, ax_T, ax_h = axs[0]
    for reg, (color, _) in _REGIONS.items():
        m = p.region == reg
        ax_R.plot(p.r[m], p.R[m], color=color, lw=1.8)
        ax_T.plot(p.r[m], p.T_r[m], color=color, lw=1.8)
        ax_T.plot(p.r[m], p.T_phi[m], color=color, lw=1.4, ls="--")
        ax_h.plot(p.r[m], p.thickness[m], color=color, lw=1.8)
    i = int(np.flatnonzero(p.region == 3)[0])  # the first point of region 3: the hole
    for ax, ys in ((ax_R, [p.R]), (ax_T, [p.T_r, p.T_phi]), (ax_h, [p.thickness])):
        ax.axvline(e.r_c, color="0.5", ls=":", lw=1)
        for y in ys:
            ax.plot([p.r[i]], [y[i]], **_MOUTH)
        top = 1.08 * max(float(np.nanmax(y)) for y in ys)
        ax.set(xlim=(0, e.r_m), ylim=(-0.03 * top, top), xlabel=r"$r/R_c$ (undeformed radius)")
        ax.grid(alpha=0.3)
    ax_R.set(ylabel=r"$R/R_c$ (deformed radius)", title="deformation $R(r)$")
    ax_T.set(
        ylabel=r"tension per deformed length $/\,T_0$  ($T_0 = 4 G h_0$)",
        title=r"tensions $|T_r|$ (solid), $|T_\phi|$ (dashed)",
    )
    ax_h.set(ylabel=r"$h/h_0$ (sheet thickness)", title="thickness $h/h_0$")
    fig.suptitle(wrap(fig, _title(e), 11), fontsize=11)
    _legend(fig, e)
    return fig


def plot_profile(e, path) -> Path:
    """``R(r)``, tensions and thickness of one state, regions and the pocket mouth marked.

    Parameters
    ----------
    e : Equilibrium
        The state to draw.
    path : str or Path
        A ``.png`` file (written atomically).

    Returns
    -------
    Path
        The file written.
    """
    return save_figure(profile_figure(e), path, dpi=110)
