"""The release as an animation: GIF or MP4 by the file's extension.

Left: a cross-section through the coin's axis, to scale in coin radii: the
coin, region 1 across its top, the wrap around its edge, region 2 under it to
the hole at ``R_h``, the fold, region 3 out to the held rim, the sheet coloured
by its thickness ``h/h0``. Right: the push ``T_ext(t)`` and ``mu_c(t)`` against
``mu_s`` and ``mu_k``, the present time marked; the phase is written on the
frame. Every cascade sub-state gets a frame; the ejection shows the coin
dropping. matplotlib and imageio are imported only here.
"""

from __future__ import annotations

import math

import numpy as np

from .. import _progress

GAP = 0.05  # drawing offset between sheet layers (coin radii); not to scale
Z_BOT = -1.3  # bottom of the cup (coin radii)
N_DROP = 16  # frames of the coin falling after ejection
MAX_SLIP_FRAMES = 60


def _frames(res, fps):
    """Indices into ``res.rows`` to draw: the clock at ``fps`` plus every slip sub-state."""
    rows = res.rows
    slip = [i for i, r in enumerate(rows) if r["phase"] == "slip"]
    if len(slip) > MAX_SLIP_FRAMES:
        slip = [slip[int(j)] for j in np.linspace(0, len(slip) - 1, MAX_SLIP_FRAMES)]
    keep = set(slip)
    nxt = 0.0
    for i, r in enumerate(rows):
        if r["phase"] == "stick" and r["t_s"] >= nxt - 1e-12:
            keep.add(i)
            nxt = r["t_s"] + 1.0 / fps
        if r["phase"] == "ejected":
            keep.add(i)
    return sorted(keep)


def _section(e, p, tc):
    """Polyline ``(x, z, h)`` of the right half of the sheet for state ``e`` (profile ``p``)."""
    z1, z2, z3 = tc / 2 + GAP / 2, -(tc / 2 + GAP / 2), -(tc / 2 + 1.5 * GAP)
    xs, zs, hs = [], [], []
    m1, m2, m3 = (p.region == k for k in (1, 2, 3))
    xs += list(p.R[m1])
    zs += [z1] * m1.sum()
    hs += list(p.thickness[m1])
    th = np.linspace(math.pi / 2, -math.pi / 2, 12)  # wrap around the coin's edge
    rad = tc / 2 + GAP / 2
    xs += list(1 + rad * np.cos(th))
    zs += list(rad * np.sin(th))
    hs += [p.thickness[m1][-1]] * 6 + [p.thickness[m2][0]] * 6
    xs += list(p.R[m2])
    zs += [z2] * m2.sum()
    hs += list(p.thickness[m2])
    th = np.linspace(math.pi / 2, 3 * math.pi / 2, 10)  # the fold at the hole
    xs += list(e.R_h + GAP / 2 * np.cos(th))
    zs += list(-(tc / 2 + GAP) + GAP / 2 * np.sin(th))
    hs += [p.thickness[m2][-1]] * 10
    xs += list(p.R[m3])
    zs += [z3] * m3.sum()
    hs += list(p.thickness[m3])
    return np.array(xs), np.array(zs), np.array(hs)


def _segments(x, z):
    pts = np.column_stack([x, z])
    return np.stack([pts[:-1], pts[1:]], axis=1)


class _Movie:
    """The figure and its moving parts; :meth:`state_frame` and :meth:`drop_frame` draw
    one frame each and return it as an RGB array."""

    def __init__(self, res, fps, dpi, profiles, rims):
        import matplotlib

        matplotlib.use("Agg")
        import matplotlib.pyplot as plt

        self.plt, self.res, self.sc = plt, res, res.scene
        sc = self.sc
        self.tc = (
            sc.units.coin_thickness_mm / sc.units.coin_radius_mm
            if sc.units and sc.units.coin_thickness_mm
            else 0.14
        )
        hmin = min(float(np.min(p.thickness)) for p in profiles.values()) if profiles else 0.1
        R_max = max(rims.values()) if rims else sc.r_m
        self.fig = plt.figure(figsize=(10, 5), dpi=dpi)
        gs = self.fig.add_gridspec(
            2,
            2,
            width_ratios=[1.35, 1],
            left=0.08,
            right=0.98,
            top=0.88,
            bottom=0.1,
            wspace=0.22,
            hspace=0.45,
        )
        self.ax = self.fig.add_subplot(gs[:, 0])
        self.axT = self.fig.add_subplot(gs[0, 1])
        self.axm = self.fig.add_subplot(gs[1, 1])
        self.fig.suptitle(
            f"{sc.name}  ({sc.material!r}, r_c = {sc.r_c:g}, mu_s = {sc.mu_s:g}, "
            f"mu_k = {sc.mu_k:g}" + (f", drag = {sc.drag:g}" if sc.drag else "") + ")",
            fontsize=10,
        )
        self._section_axes(R_max, hmin)
        self._push_panel()
        self._mu_panel()

    def _section_axes(self, R_max, hmin):
        from matplotlib.collections import LineCollection
        from matplotlib.patches import Rectangle

        ax, tc = self.ax, self.tc
        ax.set_xlim(-R_max - 0.15, R_max + 0.15)
        ax.set_ylim(Z_BOT - 0.1, 0.45)
        ax.set_aspect("equal")
        ax.set_xlabel(r"deformed radius $R/R_c$ (to scale)")
        ax.set_ylabel(r"height $z/R_c$")
        ax.set_title(
            "cross-section through the coin's axis\n(sheet layers drawn apart)", fontsize=9
        )
        self.coin = Rectangle((-1, -tc / 2), 2, tc, color="0.55", zorder=3)
        ax.add_patch(self.coin)
        (self.cup_l,) = ax.plot([], [], color="0.3", lw=2)
        (self.cup_r,) = ax.plot([], [], color="0.3", lw=2)
        ax.plot([-R_max, R_max], [Z_BOT, Z_BOT], color="0.3", lw=2)
        norm = self.plt.Normalize(vmin=hmin, vmax=1.0)
        self.lc = LineCollection([], cmap="viridis", norm=norm, lw=4, zorder=4)
        ax.add_collection(self.lc)
        (self.relaxed,) = ax.plot([], [], color="0.5", lw=2, ls="--", zorder=4)
        cb = self.fig.colorbar(self.lc, ax=ax, orientation="horizontal", fraction=0.05, pad=0.14)
        cb.set_label(r"sheet thickness $h/h_0$")
        self.phase_txt = ax.text(
            0.02, 0.97, "", transform=ax.transAxes, va="top", fontsize=11, weight="bold"
        )
        self.state_txt = ax.text(
            0.5,
            0.06,
            "",
            transform=ax.transAxes,
            va="bottom",
            ha="center",
            fontsize=8,
            family="monospace",
        )

    def _push_panel(self):
        rows, sc, axT = self.res.rows, self.sc, self.axT
        self.t_all = np.array([r["t_s"] for r in rows])
        T_all = np.array([r["T_ext_T0"] for r in rows])
        t_push = np.linspace(0, sc.push.duration, 400)
        axT.plot(
            t_push, [sc.push.T_ext(t) for t in t_push], color="0.7", lw=1, label="push profile"
        )
        axT.plot(self.t_all, T_all, color="tab:blue", lw=1.5, label="simulated")
        rel = self.res.first("slip_start")
        if rel:
            axT.axhline(rel.T_ext, color="tab:red", ls=":", lw=1, label="release tension")
        axT.set(xlabel="time $t$ (s)", ylabel=r"edge tension $T_{ext}/T_0$", title="the push")
        axT.legend(fontsize=7, loc="upper left")
        (self.tT,) = axT.plot([], [], "o", color="k")
        self.tline = axT.axvline(0, color="k", lw=0.8)

    def _mu_panel(self):
        rows, sc, axm, t_all = self.res.rows, self.sc, self.axm, self.t_all
        mu_all = np.array([np.nan if r["mu_c"] is None else r["mu_c"] for r in rows])
        mu_fin = mu_all[np.isfinite(mu_all)]
        # show the cascade's rise (mu_c grows without bound as the fold vanishes): cap at 6
        top = min(1.05 * float(mu_fin.max()) if mu_fin.size else 0, 6.0)
        self.mu_top = max(1.5, 2.0 * sc.mu_s, top)
        stick = np.array([r["phase"] == "stick" for r in rows])
        axm.plot(
            t_all[stick], mu_all[stick], ".", ms=2, color="tab:green", label=r"$\mu_c$ (stick)"
        )
        axm.plot(
            t_all[~stick],
            mu_all[~stick],
            ".",
            ms=3,
            color="tab:purple",
            label=r"$\mu_c$ (slip cascade)",
        )
        axm.axhline(sc.mu_s, color="tab:red", ls="--", lw=1, label=rf"$\mu_s$ = {sc.mu_s:g}")
        if sc.mu_k != sc.mu_s:
            axm.axhline(sc.mu_k, color="tab:orange", ls=":", lw=1, label=rf"$\mu_k$ = {sc.mu_k:g}")
        axm.set(
            xlabel="time $t$ (s)",
            ylabel=r"required friction $\mu_c$",
            ylim=(0, self.mu_top),
            xlim=self.axT.get_xlim(),
            title=r"capstan: holds while $\mu_c \leq \mu$",
        )
        axm.legend(fontsize=7, loc="upper left", ncol=2)
        (self.mdot,) = axm.plot([], [], "o", color="k")
        self.mline = axm.axvline(0, color="k", lw=0.8)

    def _cup(self, Rm):
        z = -(self.tc / 2 + 1.5 * GAP)
        self.cup_l.set_data([-Rm, -Rm], [Z_BOT, z])
        self.cup_r.set_data([Rm, Rm], [Z_BOT, z])

    def _grab(self):
        self.fig.canvas.draw()
        return np.asarray(self.fig.canvas.buffer_rgba())[..., :3].copy()

    def clock(self, r):
        t = r["t_s"]
        self.tline.set_xdata([t, t])
        self.mline.set_xdata([t, t])
        self.tT.set_data([t], [r["T_ext_T0"]])

    def state_frame(self, r, e, profile, rim):
        """One frame of a folded state ``e`` (row ``r`` of the time series)."""
        t = r["t_s"]
        x, z, h = _section(e, profile, self.tc)
        self.lc.set_segments(np.concatenate([_segments(x, z), _segments(-x, z)]))
        self.lc.set_array(np.concatenate([0.5 * (h[1:] + h[:-1])] * 2))
        self._cup(rim)
        self.mdot.set_data([t], [min(e.mu_c, self.mu_top * 0.98)])
        stick = r["phase"] == "stick"
        self.phase_txt.set_text(
            "STICK: the pocket holds" if stick else "SLIP: rubber slides over the coin's edge"
        )
        self.phase_txt.set_color("tab:green" if stick else "tab:purple")
        self.state_txt.set_text(
            f"t = {t:.4f} s   T_ext = {r['T_ext_T0']:.4f} T0\n"
            f"r_c = {e.r_c:.4f}   R_h = {e.R_h:.4f}   mu_c = {e.mu_c:.3f}"
        )
        return self._grab()

    def drop_frames(self, Rm):
        """The frames of the coin falling after ejection."""
        ej, tc = self.res.first("ejection"), self.tc
        self.lc.set_segments([])
        self.relaxed.set_data([-Rm, Rm], [0.0, 0.0])
        self._cup(Rm)
        self.state_txt.set_position((0.5, 0.9))  # under the banner, above the relaxed sheet
        self.state_txt.set_va("top")
        self.state_txt.set_fontsize(7)
        self.phase_txt.set_text("EJECTED: the coin drops into the cup")
        self.phase_txt.set_color("tab:red")
        self.state_txt.set_text(
            f"t = {ej.t:.4f} s   T_ext = {ej.T_ext:.4f} T0   r_c = {ej.r_c:.4f}\n"
            "fold gone: the sheet relaxes, unfolded (dashed)"
        )
        for j in range(N_DROP):
            u = (j + 1) / N_DROP
            self.coin.set_y(-tc / 2 - 0.12 + (Z_BOT + tc / 2 + 0.12) * u * u)
            yield self._grab()

    def close(self):
        self.plt.close(self.fig)


def render_animation(res, path, fps: int = 20, dpi: int = 80) -> None:
    """Render a run to an animation, GIF or MP4 by the file's extension.

    Parameters
    ----------
    res : Result
        A finished run (:func:`ctrt_sim.simulate`).
    path : str or Path
        ``.gif`` or ``.mp4``.
    fps : int
        Frames per second of the clock.
    dpi : int
        Resolution (the frame is 10 x 5 inches).
    """
    from ..model.equilibrium import equilibrium

    sc = res.scene
    kw = dict(material=sc.material, r_m=sc.r_m, rtol=max(sc.rtol, 1e-8))
    rows = res.rows
    idx = _frames(res, fps)
    states = {
        i: equilibrium(rows[i]["r_c"], rows[i]["T_ext_T0"], **kw)
        for i in idx
        if rows[i]["phase"] != "ejected"
    }
    # one profile and rim radius per drawn state (each is an integration)
    profiles = {i: e.profile(60) for i, e in states.items()}
    rims = {i: e.rim_radius() for i, e in states.items()}
    movie = _Movie(res, fps, dpi, profiles, rims)
    bar = _progress.bar("rendering", len(idx) + (N_DROP if res.ejected else 0), "frames")
    frames = []
    try:
        for i in idx:
            movie.clock(rows[i])
            if i in states:
                frames.append(movie.state_frame(rows[i], states[i], profiles[i], rims[i]))
            bar.update()
        if res.ejected:
            drawn = [i for i in idx if i in rims]
            for f in movie.drop_frames(rims[drawn[-1]] if drawn else sc.r_m * 1.25):
                frames.append(f)
                bar.update()
    finally:
        bar.close()
        movie.close()
    _encode(frames, str(path), fps)


def _encode(frames, path: str, fps: int) -> None:
    import imageio.v2 as iio

    if path.lower().endswith(".gif"):
        iio.mimsave(path, frames, duration=1000.0 / fps, loop=0)
    else:
        with iio.get_writer(path, fps=fps, codec="libx264", quality=7, macro_block_size=16) as w:
            for f in frames:
                w.append_data(f)
