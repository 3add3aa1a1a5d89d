"""The cup, the coin and the sheet (left panel) and a zoom on the coin's edge.

matplotlib artists for the cross-section drawn by :mod:`._render_geometry`. The
static parts (cup, axes, the coin in the zoom) are drawn once; the moving
parts are ``animated`` artists updated from precomputed arrays each frame.
The main view is one fixed box for the whole run (``World.box``, decided by
:func:`~._render_geometry.make_world` before any frame is drawn): the cup as the
scene gives it, every drawn state's sheet and the coin's whole path.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from . import _render_geometry as geo

MARK_STEP = 0.01  # material radii of the marks (the zoom shows all)
MAIN_EVERY = 10  # the main view shows every 10th mark (every 0.1)
LABEL_EVERY = 5  # the zoom labels every 5th mark
INSET_X = (0.70, 1.27)  # zoom window, coin radii
INSET_Z0 = -0.22  # its bottom, relative to the coin's centre
ARROW_MAX = geo.ARROW_MAX  # arrow length at the largest push (coin radii)
N_LABELS = 12
SHEET_KW = dict(cmap="viridis", capstyle="round", joinstyle="round", animated=True)
MARK_KW = dict(ls="none", marker="o", mfc="k", mec="w", animated=True)


@dataclass(frozen=True)
class Drawn:
    """One state, ready to draw: the sheet's right half, the marks and the coin height."""

    x: np.ndarray
    z: np.ndarray
    h: np.ndarray
    mx: np.ndarray
    mz: np.ndarray
    mreg: np.ndarray
    zc: float


def drawn(e, prof, w, r_marks) -> Drawn:
    """Precompute the drawing of state ``e`` (profile ``prof``) in world ``w``."""
    x, z, h = geo.section(e, prof, w)
    mx, mz, reg = geo.marks_xz(r_marks, e, prof, w)
    return Drawn(x, z, h, mx, mz, reg, geo.coin_z(e.R_h, float(prof.R[-1]), w))


def box_aspect(ax) -> float:
    """Height / width of an axes box on its figure."""
    pos, fig = ax.get_position(), ax.figure
    return pos.height * fig.get_figheight() / (pos.width * fig.get_figwidth())


def segments(x, z, halves=(1.0, -1.0)):
    """Both halves of a polyline as line segments (for a LineCollection)."""
    out = []
    for s in halves:
        p = np.column_stack([s * np.asarray(x), z])
        out.append(np.stack([p[:-1], p[1:]], axis=1))
    return np.concatenate(out)


def _mid(h, n=2):
    h = np.asarray(h)
    return np.concatenate([0.5 * (h[1:] + h[:-1])] * n)


class SceneView:
    """The left panel (the cup) and the zoom on the coin's edge."""

    def __init__(self, fig, w, sc, norm, rects):
        from matplotlib.collections import LineCollection

        self.w, self.sc, self.units = w, sc, sc.units
        self.r = geo.marks(MARK_STEP, sc.r_m)
        self.big = (np.round(self.r / MARK_STEP).astype(int) % LABEL_EVERY) == 0
        self.red = np.isclose(self.r, sc.r_c)
        self.every = (np.round(self.r / MARK_STEP).astype(int) % MAIN_EVERY) == 0
        self.z3 = geo.layer_z(0.0, w)[2]  # region 3's flat run, relative to the coin
        self.ax = fig.add_axes(rects[0])
        self.axi = fig.add_axes(rects[1])
        self.sheet = self.ax.add_collection(LineCollection([], norm=norm, lw=3.2, **SHEET_KW))
        self.isheet = self.axi.add_collection(LineCollection([], norm=norm, lw=6, **SHEET_KW))
        self._main_static(fig)
        self._inset_static()
        self._moving()

    def _main_static(self, fig):
        from matplotlib.patches import Rectangle

        ax, w = self.ax, self.w
        x0, x1, z0, z1 = w.box
        ax.set_xlim(x0, x1)
        ax.set_ylim(z0, z1)
        ax.set_xlabel("radius R / R_c" + ("   (top: mm)" if self.units else ""))
        ax.set_ylabel("height z / R_c (rim: z = 0)")
        glass = dict(color="#6d8fae", lw=3, solid_capstyle="butt")
        xw = w.R_cup + 0.035
        for s in (-1, 1):
            ax.plot([s * xw, s * xw], [0, -w.depth], **glass)
            ax.add_patch(Rectangle((s * xw - 0.05, -0.03), 0.1, 0.06, color="0.15", zorder=5))
        ax.plot([-xw, xw], [-w.depth, -w.depth], **glass)
        ax.annotate(  # just above the rim post, whatever the view's scale
            "held\nedge",
            (xw, 0.03),
            xytext=(0, 4),
            textcoords="offset points",
            fontsize=9,
            va="bottom",
            ha="center",
        )
        if w.depth_given:  # the cup's bottom as the scene gives it
            mm = f"{self.units.cup_depth_mm:g} mm"
            ax.text(xw + 0.08, -w.depth, f"bottom\n{mm}", fontsize=8, va="bottom")
        if self.units:
            mm = self.units.coin_radius_mm
            ax.secondary_xaxis("top", functions=(lambda v: v * mm, lambda v: v / mm))

    def _inset_static(self):
        from matplotlib.patches import Rectangle

        axi, w = self.axi, self.w
        pos = axi.get_position()
        fig = axi.figure
        zspan = (INSET_X[1] - INSET_X[0]) * pos.height * fig.get_figheight()
        zspan /= pos.width * fig.get_figwidth()
        axi.set_xlim(*INSET_X)
        axi.set_ylim(INSET_Z0, INSET_Z0 + zspan)
        axi.set_xticks([])
        axi.set_yticks([])
        axi.add_patch(Rectangle((-1, -w.tc / 2), 2, w.tc, color="0.72", zorder=1))
        axi.text(0.75, 0, "coin", va="center", ha="left", fontsize=9, color="0.25")
        x0, z0 = INSET_X[0] + 0.03, 0.042  # inside the coin, clear of every label
        axi.plot([x0, x0 + 0.1], [z0, z0], color="k", lw=2.5, solid_capstyle="butt")
        bar = "0.1 R_c" + (f" = {0.1 * self.units.coin_radius_mm:.2g} mm" if self.units else "")
        axi.set_xlabel(f"bar on the coin: {bar}", fontsize=9, labelpad=2)
        axi.set_title("zoom on the coin's edge", fontsize=10)

    def _moving(self):
        from matplotlib.patches import FancyArrowPatch, Rectangle

        ax, axi, w = self.ax, self.axi, self.w
        self.coin = ax.add_patch(
            Rectangle((-1, 0), 2, w.tc, fc="0.72", ec="0.35", lw=1, zorder=3, animated=True)
        )
        (self.marks,) = ax.plot([], [], ms=4, zorder=6, **MARK_KW)
        (self.redm,) = ax.plot([], [], ms=6.5, zorder=7, **{**MARK_KW, "mfc": "tab:red"})
        (self.imarks,) = axi.plot([], [], ms=3.2, zorder=6, **MARK_KW)
        (self.ibig,) = axi.plot([], [], ms=6.5, zorder=7, **MARK_KW)
        (self.ired,) = axi.plot([], [], ms=8, zorder=8, **{**MARK_KW, "mfc": "tab:red"})
        self.arrow = ax.add_patch(
            FancyArrowPatch(
                (0, 1),
                (0, 0),
                arrowstyle="simple,head_length=0.9,head_width=0.9,tail_width=0.4",
                mutation_scale=16,
                color="#c0392b",
                zorder=8,
                animated=True,
            )
        )
        from ._render_sprites import SpriteText

        def txt(a, xy, tr, **kw):
            t = SpriteText(xy, transform=tr, size=9, **kw)
            a.add_artist(t)
            return t

        self.push_txt = txt(ax, (-0.1, 0), ax.transData, ha="right", va="center", color="#c0392b")
        self.push_txt.set_text("push")
        self.note = txt(axi, (0.97, 0.97), axi.transAxes, ha="right", va="top")
        self.labels = [
            txt(axi, (0, 0), axi.transData, ha="center", clip=axi) for _ in range(N_LABELS)
        ]

    def artists(self):
        """The moving artists, in drawing order."""
        return [
            self.sheet,
            self.coin,
            self.marks,
            self.redm,
            self.arrow,
            self.push_txt,
            self.isheet,
            self.imarks,
            self.ibig,
            self.ired,
            self.note,
            *self.labels,
        ]

    def show_state(self, d: Drawn, T: float, T_peak: float):
        """Draw a folded state ``d`` pushed with edge tension ``T`` (T0)."""
        w = self.w
        self.sheet.set_segments(segments(d.x, d.z))
        self.sheet.set_array(_mid(d.h))
        self.isheet.set_segments(segments(d.x, d.z - d.zc, (1.0,)))
        self.isheet.set_array(_mid(d.h, 1))
        self.coin.set_y(d.zc - w.tc / 2)
        self._marks(d.mx, d.mz, d.zc, d.mreg)
        tip = d.zc + w.tc / 2 + w.gap
        L = ARROW_MAX * T / T_peak if T_peak > 0 else 0.0
        self.arrow.set_visible(L > 1e-3)
        self.push_txt.set_visible(L > 1e-3)
        self.arrow.set_positions((0, tip + L), (0, tip))
        self.push_txt.set_position((-0.1, tip + 0.6 * L))
        self.note.set_text("")

    def _marks(self, mx, mz, zc, reg):
        ev, red = self.every, self.red
        self.marks.set_data(np.concatenate([mx[ev], -mx[ev]]), np.concatenate([mz[ev], mz[ev]]))
        self.redm.set_data(np.concatenate([mx[red], -mx[red]]), np.concatenate([mz[red], mz[red]]))
        self.imarks.set_data(mx, mz - zc)
        self.ibig.set_data(mx[self.big], mz[self.big] - zc)
        self.ired.set_data(mx[self.red], mz[self.red] - zc)
        z_lo, z_hi = self.axi.get_ylim()
        zr = mz - zc
        inside = (mx > INSET_X[0] + 0.05) & (mx < INSET_X[1] - 0.1)
        inside &= (zr > z_lo + 0.075) & (zr < z_hi - 0.045)
        show = geo.label_spots(mx, mz, reg, self.big & inside, 0.09)
        idx = np.flatnonzero(show)[:N_LABELS]
        for k, t in enumerate(self.labels):
            t.set_text(f"{self.r[idx[k]]:.2f}" if k < len(idx) else "")
            if k < len(idx):
                self._place(t, mx[idx[k]], zr[idx[k]], int(reg[idx[k]]))

    def _place(self, t, x, z, reg):
        """A mark's label: above it on top of the coin, inside the coin above region 2,
        below region 3's flat run, right of the cone."""
        if reg == 3 and x > self.w.R_bend + 1e-9 and z > self.z3 + 0.03:
            t.set_ha("left"), t.set_va("center"), t.set_position((x + 0.025, z))
            return
        t.set_ha("center")
        t.set_va("top" if reg == 3 else "bottom")
        t.set_position((x, z + {1: 0.03, 2: 0.022, 3: -0.03}[reg]))

    def show_relaxed(self, zc_coin: float, r_m: float, what: str):
        """After the ejection: the sheet flat at the rim, the coin at height ``zc_coin``."""
        w = self.w
        (x, z, h), (mx, mz) = geo.relaxed(self.r, r_m, w)
        self.sheet.set_segments(segments(x, z))
        self.sheet.set_array(_mid(h))
        self.isheet.set_segments([])
        self.coin.set_y(zc_coin - w.tc / 2)
        self._marks(mx, mz, 0.0, np.full(len(mx), 1))
        self.imarks.set_data([], [])
        self.ibig.set_data([], [])
        self.ired.set_data([], [])
        for t in self.labels:
            t.set_text("")
        self.arrow.set_visible(False)
        self.push_txt.set_visible(False)
        self.note.set_text(what)
