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


def _col(rows, key):
    return np.array([np.nan if r.get(key) is None else r[key] for r in rows], dtype=float)


def groups(events, t_span: float) -> list[list[int]]:
    """Events close in time share one label (indices into ``events``)."""
    out: list[list[int]] = []
    for k, ev in enumerate(events):
        if out and abs(ev.t - events[out[-1][0]].t) < 0.15 * t_span:
            out[-1].append(k)
        else:
            out.append([k])
    return out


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
        ax.set_title("holds while μ_c ≤ μ_s", fontsize=10, pad=9)
        shown = [self.mu_st] + [self.mu_sl] * bool((ph == Phase.SLIP).any())
        shown += [self.mu_cr] * bool((ph == Phase.CREEP).any())
        loc = self._free_corner([a.get_label() for a in shown])
        ax.legend(handles=shown, loc=loc, fontsize=9, frameon=False)
        self.curm = ax.axvline(0, color="k", lw=0.8, animated=True)

    def _free_corner(self, labels) -> str:
        """Where the legend covers the fewest of the whole run's points (axes fractions)."""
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
        ok = np.isfinite(mu)
        count = {
            k: int(np.sum(ok & (t > x) & (t < x + w) & (mu > y) & (mu < y + h)))
            for k, (x, y) in boxes.items()
        }
        return min(boxes, key=lambda k: count[k])  # ties: the first, upper left

    def _events(self):
        evs = self.res.events
        self.ev_marks, self.ev_lines, self.ev_labels = [], [], []
        for ev in evs:
            k = ev.kind  # an EventKind: its marker and colour
            (p,) = self.axT.plot(
                [ev.t], [ev.T_ext], k.marker, color=k.color, ms=8, mec="w", animated=True
            )
            (ln,) = self.axm.plot(
                [ev.t, ev.t], [0, self.mu_top], color=k.color, lw=1, ls=":", animated=True
            )
            self.ev_marks.append(p)
            self.ev_lines.append(ln)
        self.groups = groups(evs, self.t_span)
        from ._render_sprites import SpriteText

        for g in self.groups:
            x = evs[g[0]].t / self.t_span
            ha = "left" if x < 0.2 else "right" if x > 0.8 else "center"
            t = SpriteText(
                (x, 0.97), transform=self.axT.transAxes, size=9, ha=ha, va="top", background="w"
            )
            self.axT.add_artist(t)
            self.ev_labels.append(t)

    def artists(self):
        """The moving artists."""
        return [
            self.curT,
            self.curm,
            self.lineT,
            *self.ev_lines,
            self.mu_st,
            self.mu_sl,
            self.mu_cr,
            self.dotm,
            *self.ev_marks,
            self.dotT,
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
        ok = np.isfinite(mu[-1])
        self.dotm.set_data(t[-1:] if ok else [], mu[-1:] if ok else [])
        seen = [r <= i for r in self.ev_rows]
        for k, on in enumerate(seen):
            self.ev_marks[k].set_visible(on)
            self.ev_lines[k].set_visible(on)
        evs = self.res.events
        for g, lab in zip(self.groups, self.ev_labels, strict=True):
            names = [evs[k].kind.label for k in g if seen[k]]
            lab.set_text(" + ".join(dict.fromkeys(names)))
