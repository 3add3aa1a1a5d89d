"""Drawing helpers shared by the figures: Agg figures without pyplot, captions,
colours, and the solid/dashed convention (dashed: not physically realizable).

matplotlib is imported inside the functions, so importing the figures package
costs nothing until a figure is drawn.
"""

from __future__ import annotations

import math

import numpy as np

from ..output._mpl import caption, figure

MU_YMAX = 2.0

# an ordered palette whose neighbours stay apart (RGB distance > 0.3)
RC_PALETTE = ("#08306b", "#2171b5", "#17becf", "#2ca02c", "#bcbd22", "#ff7f0e", "#d62728")
# the stability limits of Fig. 17: hues outside viridis, each with its own dashes
LOCUS_STYLE = (
    ("#ff7f0e", (0, (6, 2))),
    ("#e7298a", (0, (3, 1.5))),
    ("black", (0, (9, 2, 2, 2))),
)


def _material(model):
    """A material object from a catalogue name (its default parameters) or an object."""
    from ..model.catalog import get_material

    return get_material(model)


def model_style(model):
    """``color, lw, alpha, zorder`` of ``model`` (a name or a material): its declared
    style (near-coincident curves stay visible: neo-Hookean is a wide translucent band
    at the bottom, the others thinner lines over it), or a default one."""
    from ..model.catalog import style

    return style(_material(model))


def model_label(model) -> str:
    """``Gent ($J_m$ = 30)``: the material for a legend."""
    from ..model.catalog import label

    return label(_material(model))


def model_color(model) -> str:
    """The colour of ``model`` in every figure."""
    return model_style(model)["color"]


def runs(mask):
    """``(start, stop)`` of the maximal runs of equal values in a bool array."""
    mask = np.asarray(mask, bool)
    if mask.size == 0:
        return []
    cut = np.flatnonzero(mask[1:] != mask[:-1]) + 1
    edges = np.concatenate([[0], cut, [mask.size]])
    return list(zip(edges[:-1], edges[1:], strict=True))


def plot_validity(ax, x, y, valid, label=None, **kw):
    """Solid where ``valid``, dashed where not (joined at the change); points with
    non-finite ``y`` are left out. Returns the lines drawn."""
    x, y, valid = np.asarray(x), np.asarray(y), np.asarray(valid, bool)
    fin = np.isfinite(y)
    x, y, valid = x[fin], y[fin], valid[fin]
    lines, labelled = [], False
    for a, b in runs(valid):
        lo = max(a - 1, 0)  # overlap one point so the line has no gap
        (ln,) = ax.plot(x[lo:b], y[lo:b], ls="-" if valid[a] else "--", **kw)
        if valid[a] and not labelled:
            ln.set_label(label)
            labelled = True
        lines.append(ln)
    return lines


def tension_colors(tensions):
    from matplotlib import colormaps

    cmap = colormaps["viridis"]
    top = max(max(tensions), 1e-9)
    return {T: cmap(0.85 * T / top) for T in tensions}


def rc_colors(r_cs):
    """Colours of the ``r_c`` curves by rank: :data:`RC_PALETTE` spread over them."""
    from matplotlib.colors import LinearSegmentedColormap

    order = sorted(r_cs)
    n = len(order)
    if n <= len(RC_PALETTE):
        idx = np.round(np.linspace(0, len(RC_PALETTE) - 1, n)).astype(int) if n > 1 else [0]
        return {rc: RC_PALETTE[i] for rc, i in zip(order, idx, strict=True)}
    cmap = LinearSegmentedColormap.from_list("rc", RC_PALETTE)
    return {rc: cmap(k / (n - 1)) for k, rc in enumerate(order)}


def T_label(T):
    return rf"$T_{{ext}} = {T:.2f}\,T_0$"


def rh_curve(ax, c, color, label, lw=1.6, ls="-", z=2.0, alpha=1.0):
    """A ``R_h(r_c)`` curve, closed at ``(r_c_end, 1)`` where it reaches the limit."""
    x, y = c["r_c"], c["R_h"]
    if math.isfinite(c["r_c_end"]):
        x, y = np.append(x, c["r_c_end"]), np.append(y, 1.0)
        ax.plot([c["r_c_end"]], [1.0], "o", color=color, ms=4, zorder=z + 0.1, clip_on=False)
    ax.plot(x, y, color=color, lw=lw, ls=ls, label=label, zorder=z, alpha=alpha)


def rh_axes(ax):
    ax.set(
        xlim=(0, 1),
        ylim=(0, 1.05),
        xlabel=r"$r_c$ (material radius on the coin edge, in $R_c$)",
        ylabel=r"$R_h/R_c$",
    )
    ax.axhline(1.0, color="0.6", lw=0.8, ls=":")
    ax.grid(alpha=0.3)


def end_marker_legend(ax):
    ax.plot([], [], "o", color="0.3", ms=4, label=r"$R_h = 1$: fold vanishes ($T_{ext} = T_{max}$)")


def mark_regions(ax, r_c, y_text):
    ax.axvline(r_c, color="0.5", lw=0.8, ls=":")
    kw = dict(va="top", fontsize=7, color="0.3")
    ax.text(r_c / 2, y_text, "region 1\n(on coin)", ha="center", **kw)
    ax.text(
        r_c + 0.015,
        y_text,
        r"$r_c$: regions 2 | 3" + "\n(split at the hole " + r"$\circ$)",
        ha="left",
        **kw,
    )


def by_region(ax, s, key, color=None, label=None, **kw):
    """Plot ``s[key]`` against ``r`` region by region (jumps at ``r_c`` stay jumps)."""
    first = True
    for reg in (1, 2, 3):
        m = s["region"] == reg
        y = s[key][m]
        fin = np.isfinite(y)
        ax.plot(s["r"][m][fin], y[fin], color=color, label=label if first else None, **kw)
        first = False


HOLE_MS = 4.0


def hole_marker(ax, s, key, color):
    """An open circle at the hole ``r = r_h`` on the curve ``s[key]``; returns its height."""
    i = np.flatnonzero(s["region"] == 3)[0]
    y = float(s[key][i])
    ax.plot([s["r"][i]], [y], "o", color=color, ms=HOLE_MS, mfc="white", mew=1.2, zorder=4)
    return y


def hole_legend(ax):
    ax.plot([], [], "o", color="0.3", ms=HOLE_MS, mfc="white", mew=1.2, label=r"hole $r_h$")


def bottom_room(top, ys):
    """The lower y limit: 0, or a little below it so that markers at 0 show whole."""
    return -0.03 * top if any(y < 0.03 * top for y in ys) else 0.0


def drawn(states):
    return [s for s in states if "r" in s and s["valid"]]


def skipped_note(ax, states):
    bad = [s for s in states if "r" not in s or not s["valid"]]
    if bad:
        txt = "not shown (no realizable state): " + ", ".join(
            f"{s.get('material', '')} {s['T_ext']:.2f} T0" for s in bad
        )
        ax.text(0.98, 0.02, txt, transform=ax.transAxes, ha="right", fontsize=7, color="0.4")


def top_of(states, keys, floor=0.0):
    vals = [np.nanmax(s[k]) for s in drawn(states) for k in keys]
    return 1.12 * max(vals + [floor])


def profile_figure(d, key, ylabel, title, cap, second=None, legend_loc="best"):
    """Two panels (``r_c`` of each) of ``s[key]`` against ``r``, one curve per ``T_ext``,
    and ``s[second]`` dashed; the hole marked on every curve."""
    fig, axs = figure(1, 2, size=(11, 4.9))
    for k, (ax, pan) in enumerate(zip(axs[0], d["panels"], strict=True)):
        Ts = [s["T_ext"] for s in pan["states"]]
        col = tension_colors(Ts)
        holes = []
        for s in drawn(pan["states"]):
            by_region(ax, s, key, col[s["T_ext"]], T_label(s["T_ext"]), lw=1.5)
            holes.append(hole_marker(ax, s, key, col[s["T_ext"]]))
            if second:
                by_region(ax, s, second, col[s["T_ext"]], lw=1.2, ls="--")
                holes.append(hole_marker(ax, s, second, col[s["T_ext"]]))
        top = top_of(pan["states"], [key] + ([second] if second else []))
        ax.set(xlim=(0, d["r_m"]), ylim=(bottom_room(top, holes), top))
        ax.set(xlabel=r"$r/R_c$ (undeformed radius)", ylabel=ylabel)
        ax.set_title(f"({'ab'[k]}) $r_c = {pan['r_c']:g}$", fontsize=11)
        mark_regions(ax, pan["r_c"], top * 0.985)
        ax.grid(alpha=0.3)
        hole_legend(ax)
        if second:
            ax.plot([], [], color="0.3", ls="-", label=r"$|T_r|$ (solid)")
            ax.plot([], [], color="0.3", ls="--", label=r"$|T_\phi|$ (dashed)")
        ax.legend(fontsize=7.5, loc=legend_loc)
        skipped_note(ax, pan["states"])
    fig.suptitle(title, fontsize=11)
    caption(fig, cap)
    return fig


def mu_axes(ax, ymax=MU_YMAX):
    ax.set(xlim=(0, 1), ylim=(0, ymax), xlabel=r"$r_h$  ($r_h/R_c$, undeformed hole radius)")
    ax.set_ylabel(r"$\mu_c$ (critical friction coefficient)")
    ax.grid(alpha=0.3)


def mu_curve(ax, c, color, label, lw=1.6, rest=True, z=2.0, alpha=1.0):
    """A ``mu_c(r_h)`` curve (dashed where not realizable) and its rest point."""
    plot_validity(
        ax, c["r_h"], c["mu_c"], c["valid"], label=label, color=color, lw=lw, zorder=z, alpha=alpha
    )
    if rest and math.isfinite(c["r_h_rest"]):
        ax.plot([c["r_h_rest"]], [c["mu_rest"]], "o", color=color, ms=4, zorder=z + 0.1)


def outside_legend(ax, **kw):
    ax.legend(fontsize=7.5, loc="upper left", bbox_to_anchor=(1.01, 1.0), borderaxespad=0, **kw)


def models_profile_figure(d, models, title, cap, panel_title):
    """Two panels of ``R(r)``, one curve per model; ``panel_title(panel)`` names each."""
    fig, axs = figure(1, 2, size=(11, 4.9))
    top = max(top_of(list(p["states"].values()), ["R"], 1.2) for p in d["panels"])
    for k, (ax, pan) in enumerate(zip(axs[0], d["panels"], strict=True)):
        for m in models:
            s = pan["states"][m]
            if "r" not in s or not s["valid"]:
                continue
            by_region(ax, s, "R", label=model_label(m), **model_style(m))
            hole_marker(ax, s, "R", model_color(m))
        ax.set(
            xlim=(0, d["r_m"]),
            ylim=(0, top),
            xlabel=r"$r/R_c$ (undeformed radius)",
            ylabel=r"$R/R_c$ (deformed radius)",
        )
        ax.set_title(f"({'ab'[k]}) {panel_title(pan)}", fontsize=11)
        mark_regions(ax, pan["r_c"], top * 0.985)
        hole_legend(ax)
        ax.grid(alpha=0.3)
        ax.legend(fontsize=8, loc="lower right")
        skipped_note(ax, list(pan["states"].values()))
    fig.suptitle(title)
    caption(fig, cap)
    return fig
