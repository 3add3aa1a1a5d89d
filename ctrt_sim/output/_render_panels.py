"""The animation's right-hand panels: the push ``T_ext(t)`` and the friction ``mu_c(t)``.

Drawn progressively: the simulated curves up to the frame's state only (the
push profile ahead stays as a faint guide), each slip, re-stick and ejection
marked from the frame where it happens, legends naming only what this scene's
slip model can show. Units: s, T0 (and N/m with ``[units]``).
"""

from __future__ import annotations

import numpy as np

from ..sim.kinds import Phase
from ._render_text import slip_label

MU_CAP = 6.0
GAP_PX = 5.0  # below this many pixels between mu_s and mu_k the friction panel gets a zoom
LABEL_CHARS = 18  # an event label wraps after this many characters


def _col(rows, key):
    return np.array([np.nan if r.get(key) is None else r[key] for r in rows], dtype=float)


def groups(events, t_span: float) -> list[list[int]]:
    """Events at (nearly) one instant share one label (indices into ``events``)."""
    out: list[list[int]] = []
    for k, ev in enumerate(events):
        if out and abs(ev.t - events[out[-1][0]].t) < 0.02 * t_span:
            out[-1].append(k)
        else:
            out.append([k])
    return out


def label_text(names) -> str:
    """An event group's words (``"slip + re-stick"``), wrapped after :data:`LABEL_CHARS`."""
    lines: list[str] = []
    for name in dict.fromkeys(names):
        if lines and len(lines[-1]) + 3 + len(name) <= LABEL_CHARS:
            lines[-1] += " + " + name
        else:
            lines.append(("+ " if lines else "") + name)
    return "\n".join(lines)


def zoom_range(mu_s: float, mu_k: float, mu_top: float, h_px: float):
    """The friction range of the zoom that shows the gap between ``mu_k`` and ``mu_s``, or
    None when the gap is already :data:`GAP_PX` pixels on the panel (or there is none)."""
    gap = mu_s - mu_k
    if gap <= 0 or gap / mu_top * h_px >= GAP_PX:
        return None
    return mu_k - 1.5 * gap, mu_s + 1.5 * gap


def _free_row(rows, bb, lines: int) -> int:
    """The first row from which ``lines`` rows have room for the box ``bb`` (x extents)."""

    def free(j):
        return all(bb.x1 + 3 < x0 or bb.x0 - 3 > x1 for r in rows[j : j + lines] for x0, x1 in r)

    return next(j for j in range(len(rows) + 1) if free(j))


class Panels:
    """The push and friction panels of one run; :meth:`update` shows them up to a row."""

    def __init__(self, fig, rects, res, ev_rows):
        self.res, self.ev_rows, sc = res, ev_rows, res.scene
        rows = res.rows
        self.t, self.T, self.mu = _col(rows, "t_s"), _col(rows, "T_ext_T0"), _col(rows, "mu_c")
        ph = np.array([r["phase"] for r in rows])
        self.stick, self.slip, self.creep = ph == Phase.STICK, ph == Phase.SLIP, ph == Phase.CREEP
        fin = self.mu[np.isfinite(self.mu)]
        self.mu_top = max(1.5, 2.0 * sc.mu_s, min(1.08 * float(fin.max(initial=0)), MU_CAP))
        self.axT, self.axm = fig.add_axes(rects[0]), fig.add_axes(rects[1])
        self._push_panel(sc)
        self._mu_panel(sc, ph)
        self._events()

    def _push_panel(self, sc):
        ax = self.axT
        tp = np.unique(np.concatenate([[0.0], sc.push.breakpoints(), [sc.push.duration]]))
        Tp = np.array([sc.push.T_ext(x) for x in tp])
        ax.plot(tp, Tp, color="0.65", lw=1.2, ls="--")
        (self.lineT,) = ax.plot([], [], color="tab:blue", lw=2, animated=True)
        (self.dotT,) = ax.plot([], [], "o", color="k", ms=6, animated=True)
        top = 1.3 * max(float(np.nanmax(self.T, initial=0)), float(Tp.max()), 1e-6)
        self.t_span, self.T_span = sc.push.duration * 1.02, top
        ax.set(xlim=(0, self.t_span), ylim=(0, top), xlabel="time t (s)")
        ax.set_ylabel("T_ext / T0")
        ax.set_title("the push T_ext (dashed: ahead)", fontsize=10, pad=9)
        if sc.units:
            T0 = sc.units.T0_N_per_m
            sec = ax.secondary_yaxis("right", functions=(lambda v: v * T0, lambda v: v / T0))
            sec.set_ylabel("N/m")
        self.curT = ax.axvline(0, color="k", lw=0.8, animated=True)

    def _mu_panel(self, sc, ph):
        ax = self.axm
        kw = dict(ls="none", marker=".", ms=4, animated=True)
        (self.mu_st,) = ax.plot([], [], color=Phase.STICK.color, label=Phase.STICK.label, **kw)
        (self.mu_sl,) = ax.plot([], [], color=Phase.SLIP.color, label=slip_label(self.res), **kw)
        (self.mu_cr,) = ax.plot([], [], color=Phase.CREEP.color, label=Phase.CREEP.label, **kw)
        (self.dotm,) = ax.plot([], [], "o", color="k", ms=6, animated=True)
        ax.axhline(sc.mu_s, color="tab:red", ls="--", lw=1.2)
        tr = ax.get_yaxis_transform()
        h_px = ax.get_position().height * ax.figure.get_figheight() * 72 / 10  # in 10-pt lines
        if sc.mu_k != sc.mu_s:
            ax.axhline(sc.mu_k, color="tab:orange", ls=":", lw=1.4)
        if sc.mu_k == sc.mu_s or sc.mu_k / self.mu_top * h_px < 1.4:
            lab = "μ_s=μ_k" if sc.mu_k == sc.mu_s else "μ_s, μ_k"
            ax.text(1.01, sc.mu_s, lab, transform=tr, va="bottom", color="tab:red", fontsize=9)
        else:
            ax.text(1.01, sc.mu_s, "μ_s", transform=tr, va="bottom", color="tab:red")
            ax.text(1.01, sc.mu_k, "μ_k", transform=tr, va="top", color="tab:orange")
        ax.set(xlim=(0, self.t_span), ylim=(0, self.mu_top), xlabel="time t (s)")
        ax.set_ylabel("friction needed μ_c")
        h_dev = ax.get_position().height * ax.figure.get_figheight() * ax.figure.dpi
        self.zoom = zoom_range(sc.mu_s, sc.mu_k, self.mu_top, h_dev)
        self.zoom_lines = self._zoom(sc) if self.zoom else []
        ax.set_title("holds while μ_c ≤ μ_s", fontsize=10, pad=9)
        shown = [self.mu_st] + [self.mu_sl] * bool((ph == Phase.SLIP).any())
        shown += [self.mu_cr] * bool((ph == Phase.CREEP).any())
        loc = self._free_corner([a.get_label() for a in shown], skip=bool(self.zoom))
        ax.legend(handles=shown, loc=loc, fontsize=9, frameon=False)
        self.curm = ax.axvline(0, color="k", lw=0.8, animated=True)

    def _zoom(self, sc):
        """A zoom on ``[mu_k, mu_s]`` in the friction panel's upper left: the same points."""
        ax = self.axm.inset_axes([0.04, 0.5, 0.5, 0.44])
        ax.set(xlim=(0, self.t_span), ylim=self.zoom, xticks=[], yticks=[])
        ax.set_facecolor("white")
        ax.axhline(sc.mu_s, color="tab:red", ls="--", lw=1.2)
        ax.axhline(sc.mu_k, color="tab:orange", ls=":", lw=1.4)
        kw = dict(x=0.03, transform=ax.get_yaxis_transform(), fontsize=7)
        ax.text(y=sc.mu_s, s=f"μ_s {sc.mu_s:g}", va="bottom", color="tab:red", **kw)
        ax.text(y=sc.mu_k, s=f"μ_k {sc.mu_k:g}", va="top", color="tab:orange", **kw)
        kw = dict(ls="none", marker=".", ms=3, animated=True)
        lines = [ax.plot([], [], color=c, **kw)[0] for c in (Phase.STICK.color, Phase.SLIP.color)]
        lines.append(ax.plot([], [], color=Phase.CREEP.color, **kw)[0])
        self.zoom_ax = ax
        return lines

    def _free_corner(self, labels, skip: bool = False) -> str:
        """Where the legend covers the fewest of the whole run's points (axes fractions);
        ``skip``: not the upper left (the zoom is there)."""
        ax = self.axm
        px = ax.get_position().width * ax.figure.get_figwidth() * ax.figure.dpi
        w = min((34 + 6.2 * max(len(s) for s in labels)) / px, 0.95)
        h = 0.06 + 0.11 * len(labels)
        t, mu = self.t / self.t_span, np.minimum(self.mu, self.mu_top) / self.mu_top
        boxes = {
            "upper left": (0.02, 0.98 - h),
            "upper right": (0.98 - w, 0.98 - h),
            "center right": (0.98 - w, 0.5 - h / 2),
            "lower right": (0.98 - w, 0.02),
        }
        if skip:
            del boxes["upper left"]
        ok = np.isfinite(mu)
        count = {
            k: int(np.sum(ok & (t > x) & (t < x + w) & (mu > y) & (mu < y + h)))
            for k, (x, y) in boxes.items()
        }
        return min(boxes, key=lambda k: count[k])  # ties: the first, upper left

    def _events(self):
        evs = self.res.events
        self.ev_marks, self.ev_lines, self.ev_lines_T, self.ev_labels = [], [], [], []
        for ev in evs:
            k = ev.kind  # an EventKind: its marker and colour
            (p,) = self.axT.plot(
                [ev.t], [ev.T_ext], k.marker, color=k.color, ms=8, mec="w", animated=True
            )
            self.ev_marks.append(p)
            for ax, out in ((self.axm, self.ev_lines), (self.axT, self.ev_lines_T)):
                tr = ax.get_xaxis_transform()
                kw = dict(color=k.color, lw=1, ls=":", animated=True, transform=tr)
                out.append(ax.plot([ev.t, ev.t], [0, 1], **kw)[0])
        self.groups = groups(evs, self.t_span)
        self._labels(evs)

    def _labels(self, evs):
        """One label per group at its events' line, top down in rows that do not overlap,
        inside the panel (measured with the whole run's words)."""
        from ._render_sprites import SpriteText

        ax = self.axT
        y, box = 0.97, ax.get_window_extent()
        for g in self.groups:
            x = evs[g[0]].t / self.t_span
            ha = "left" if x < 0.35 else "right" if x > 0.65 else "center"
            t = SpriteText((x, y), transform=ax.transAxes, size=9, ha=ha, va="top", background="w")
            ax.add_artist(t)
            t.set_text(label_text(evs[k].kind.label for k in g))
            self.ev_labels.append(t)
        boxes = [t.get_window_extent() for t in self.ev_labels]
        n_lines = [t.get_text().count("\n") + 1 for t in self.ev_labels]
        line_h = max((b.height / n for b, n in zip(boxes, n_lines, strict=True)), default=0) + 2
        rows: list[list[tuple[float, float]]] = []  # per row: the x extents taken
        low = 1.0
        for t, bb, lines in zip(self.ev_labels, boxes, n_lines, strict=True):
            row = _free_row(rows, bb, lines)
            while len(rows) < row + lines:
                rows.append([])
            for j in range(row, row + lines):
                rows[j].append((bb.x0, bb.x1))
            t.set_position((t.xy[0], y - row * line_h / box.height))
            low = min(low, y - (row + lines) * line_h / box.height)
            t.set_text("")
        # room for the labels above the push: raise the top until they clear its peak
        peak = float(np.nanmax(self.T, initial=0))
        if peak > 0 and peak / self.T_span > low - 0.04:
            self.T_span = peak / max(low - 0.04, 0.3)
            ax.set_ylim(0, self.T_span)

    def artists(self):
        """The moving artists."""
        return [
            self.curT,
            self.curm,
            self.lineT,
            *self.ev_lines,
            *self.ev_lines_T,
            self.mu_st,
            self.mu_sl,
            self.mu_cr,
            self.dotm,
            *self.ev_marks,
            self.dotT,
            *self.zoom_lines,
            *self.ev_labels,
        ]

    def update(self, i: int):
        """Show the run up to row ``i``."""
        n = i + 1
        t, T, mu = self.t[:n], self.T[:n], np.minimum(self.mu[:n], self.mu_top * 0.985)
        self.lineT.set_data(t, T)
        self.dotT.set_data(t[-1:], T[-1:])
        for c in (self.curT, self.curm):
            c.set_xdata([t[-1], t[-1]])
        for line, m in (
            (self.mu_st, self.stick),
            (self.mu_sl, self.slip),
            (self.mu_cr, self.creep),
        ):
            line.set_data(t[m[:n]], mu[m[:n]])
        for line, m in zip(self.zoom_lines, (self.stick, self.slip, self.creep), strict=False):
            line.set_data(t[m[:n]], self.mu[:n][m[:n]])
        ok = np.isfinite(mu[-1])
        self.dotm.set_data(t[-1:] if ok else [], mu[-1:] if ok else [])
        seen = [r <= i for r in self.ev_rows]
        for k, on in enumerate(seen):
            self.ev_marks[k].set_visible(on)
            self.ev_lines[k].set_visible(on)
            self.ev_lines_T[k].set_visible(on)
        evs = self.res.events
        for g, lab in zip(self.groups, self.ev_labels, strict=True):
            lab.set_text(label_text(evs[k].kind.label for k in g if seen[k]))
