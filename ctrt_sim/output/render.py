"""The release as an animation: GIF or MP4 by the file's extension.

Left: the cup, the coin and the rubber in a cross-section through the coin's
axis (:mod:`._render_geometry` says what is to scale and what is a drawing
choice; the caption on every frame says it too), with material marks at fixed
radii ``r`` of the unstretched sheet and the push drawn as an arrow on the
coin. Middle: a zoom on the coin's edge, where the rubber slides, and the
state's numbers. Right: the push ``T_ext(t)`` and the friction ``mu_c(t)``
drawn up to the present, events marked as they happen. The clock is honest
(:mod:`._render_schedule`): real time while the pocket holds, a frozen instant
shown sub-state by sub-state for a quasi-static cascade, slowed-down real
time for rate-dependent slip and for the coin's fall.

Only the solved states of the run are drawn (``res.states``: nothing is solved
again); the static parts are drawn once and the moving parts blitted over
them. matplotlib, imageio and PIL are imported only when rendering.
"""

from __future__ import annotations

import dataclasses
from dataclasses import dataclass

import numpy as np

from .. import _progress
from ..sim.kinds import EventKind
from . import _render_geometry as geo
from ._render_schedule import END_HOLD_MS, Frame, event_rows, schedule
from ._render_text import scale_notes

N_PROF = 30  # profile points per region of each drawn state
LOG_BELOW = 0.3  # a thinner sheet gets a logarithmic colour scale
SIZE = (10.4, 5.76)  # inches: 1040 x 576 pixels at the default 100 dpi
RC = {
    "font.size": 10,
    "axes.titlesize": 10,
    "axes.labelsize": 10,
    "xtick.labelsize": 9,
    "ytick.labelsize": 9,
    "legend.fontsize": 9,
}
RECTS = {
    "main": [0.072, 0.205, 0.33, 0.57],
    "inset": [0.462, 0.48, 0.215, 0.275],
    "cbar": [0.47, 0.21, 0.2, 0.022],
    "push": [0.77, 0.555, 0.172, 0.22],
    "mu": [0.77, 0.205, 0.172, 0.22],
}


@dataclass
class Plan:
    """What to draw, computed before any figure exists (no matplotlib, no solves).

    Attributes
    ----------
    frames : list of Frame
        The schedule.
    world : World
        The fixed frame of the picture.
    drawn : dict
        Row index -> :class:`~._render_scene.Drawn`, one per drawn state.
    h_min : float
        Thinnest sheet of the run (``h/h0``, for the colour scale).
    T_peak : float
        Largest edge tension (T0), for the arrow's length.
    ev_rows : list of int
        The row from which each event is shown.
    z_ej, z_floor : float
        The coin's height at the ejection and at rest after it: on the cup's
        bottom, or where it was let go when that is below the bottom (no fall).
    t_ej : float or None
        Time of the ejection (s).
    drop : float or None
        How far the coin falls after the ejection (coin radii): ``z_ej - z_floor``,
        0 when it is let go below the cup's bottom; None without an ejection.
    fall_s : float or None
        Its free-fall time ``sqrt(2 drop / g)`` (s), with ``[units]`` and a drop.
    notes : list of str
        What the frame cannot draw as the scene gives it (see :func:`animation_notes`).
    """

    frames: list
    world: object
    drawn: dict
    h_min: float
    T_peak: float
    ev_rows: list
    z_ej: float
    z_floor: float
    t_ej: float | None
    drop: float | None = None
    fall_s: float | None = None
    notes: list = dataclasses.field(default_factory=list)


def _state(res, i):
    return res.states[i] if i < len(res.states) else None


def make_plan(res, fps: int) -> Plan:
    """The frames of ``res`` and the drawing of each state they show (profiles only).

    Parameters
    ----------
    res : Result
        A finished run.
    fps : int
        Frames per second of the clock.

    Returns
    -------
    Plan
    """
    from ._render_scene import MARK_STEP, drawn

    sc, rows = res.scene, res.rows
    need = sorted({f.row for f in schedule(rows, fps) if f.row is not None})
    need = [i for i in need if _state(res, i) is not None]
    profs = {i: res.states[i].profile(N_PROF) for i in need}
    main = RECTS["main"]
    w = geo.make_world(
        sc.units,
        [float(profs[i].R[-1]) for i in need],
        [res.states[i].R_h for i in need],
        sc.r_m,
        main[3] * SIZE[1] / (main[2] * SIZE[0]),
    )
    r_marks = geo.marks(MARK_STEP, sc.r_m)
    dr = {i: drawn(res.states[i], profs[i], w, r_marks) for i in need}
    z_ej = dr[need[-1]].zc if need else w.tc / 2
    drop = max(z_ej - (-w.depth + w.tc / 2), 0.0) if res.ejected else None
    z_floor = z_ej - (drop or 0.0)
    fall_s = geo.fall_time_s(drop, sc.units) if drop else None
    sched = schedule(rows, fps, fall_s, falls=drop is None or drop > 0)
    frames = [f for f in sched if f.row is None or f.row in dr]
    if not frames:  # nothing was solved: one frame of the empty cup
        frames = [Frame(None, "end", END_HOLD_MS, None, fall=1.0)]
    h_min = min((float(np.min(p.thickness)) for p in profs.values()), default=0.1)
    T_vals = [r["T_ext_T0"] for r in rows] + [sc.push.peak]
    ej = res.first(EventKind.EJECTION)
    return Plan(
        frames,
        w,
        dr,
        min(h_min, 0.99),
        max(T_vals),
        event_rows(rows, res.events),
        z_ej,
        z_floor,
        None if ej is None else ej.t,
        drop,
        fall_s,
        scale_notes(w, sc.units, drop, z_ej),
    )


def caption_text(res, plan: Plan) -> str:
    """The caption of every frame: what is drawn to scale and what is a drawing choice.

    Parameters
    ----------
    res : Result
        A finished run.
    plan : Plan
        From :func:`make_plan`.

    Returns
    -------
    str
    """
    from ._render_text import caption

    return caption(plan.world, res.scene.units, res.scene.r_c, plan.notes)


def animation_notes(res, fps: int = 20) -> list[str]:
    """What the animation of ``res`` cannot draw as the scene gives it, one line each.

    The same words stand on every frame (the caption's last line). Empty when the
    cup, the coin and the pocket are all drawn as the scene gives them.

    Parameters
    ----------
    res : Result
        A finished run.
    fps : int
        Frames per second of the clock (as for :func:`render_animation`).

    Returns
    -------
    list of str
        E.g. ``"cup 45 mm as given; the pocket reaches 124 mm: drawn below the
        cup's bottom"``, or ``"not to scale: the coin's thickness ..."``.
    """
    return list(make_plan(res, fps).notes)


def thickness_ticks(h_min: float) -> list[float]:
    """At most five round ticks of the thickness colour bar over ``[h_min, 1]``; over more
    than three decades only powers of ten, every ``k``-th, so that labels never touch."""
    if h_min >= LOG_BELOW:
        return [float(v) for v in np.linspace(h_min, 1.0, 4).round(2)]
    decades = int(np.floor(-np.log10(h_min) + 1e-9))
    if decades > 3:
        step = -(-decades // 4)
        return [10.0**-k for k in range(decades - (decades % step), -1, -step)]
    nice = [v * 10.0**k for k in range(-4, 1) for v in (1, 2, 5)]
    ticks = [v for v in nice if h_min <= v <= 1.0]
    step = -(-len(ticks) // 5)
    return ticks[::-1][::step][::-1]


def thickness_label(v: float, pos=None) -> str:
    """A colour-bar tick: ``0.05`` down to 0.001, ``1e-4`` style below.

    Parameters
    ----------
    v : float
        The tick's thickness ``h/h0``.
    pos : int, optional
        The tick's index (matplotlib's formatter argument; unused).

    Returns
    -------
    str
    """
    return f"{v:g}" if v >= 1e-3 else f"1e{int(round(np.log10(v)))}"


class Movie:
    """The figure: static parts drawn once, moving parts blitted over them per frame."""

    def __init__(self, res, plan: Plan, dpi: int):
        from matplotlib.backends.backend_agg import FigureCanvasAgg
        from matplotlib.colors import LogNorm, Normalize
        from matplotlib.figure import Figure

        from ._render_panels import Panels
        from ._render_scene import SceneView

        self.res, self.plan, sc = res, plan, res.scene
        self.fig = fig = Figure(figsize=SIZE, dpi=dpi)
        self.canvas = FigureCanvasAgg(fig)
        norm = (LogNorm if plan.h_min < LOG_BELOW else Normalize)(vmin=plan.h_min, vmax=1.0)
        self.scene = SceneView(fig, plan.world, sc, norm, (RECTS["main"], RECTS["inset"]))
        self.panels = Panels(fig, (RECTS["push"], RECTS["mu"]), res, plan.ev_rows)
        self._texts(norm)
        self.bg = None

    def _texts(self, norm):
        from matplotlib.cm import ScalarMappable

        from ._render_text import title_lines

        fig, sc = self.fig, self.res.scene
        name, params = title_lines(sc)
        fig.text(0.5, 0.985, name, ha="center", va="top", fontsize=12, weight="bold")
        fig.text(0.5, 0.945, params, ha="center", va="top", fontsize=10)
        cb = fig.colorbar(
            ScalarMappable(norm=norm, cmap="viridis"),
            cax=fig.add_axes(RECTS["cbar"]),
            orientation="horizontal",
            ticks=thickness_ticks(norm.vmin),
            format=thickness_label,
        )
        cb.ax.minorticks_off()
        cb.set_label("sheet thickness h / h0 (colour of the sheet)")
        cap = caption_text(self.res, self.plan)
        fig.text(0.5, 0.008, cap, ha="center", va="bottom", fontsize=9, style="italic")
        from ._render_sprites import SpriteText

        def txt(xy, **kw):
            t = SpriteText(xy, transform=fig.transFigure, va="top", **kw)
            fig.add_artist(t)
            return t

        self.banner = txt((0.072, 0.9), size=12, weight="bold")
        self.clock = txt((0.072, 0.862), size=10, mono=True)
        self.state = txt((0.462, 0.415), size=9.5, mono=True)

    def artists(self):
        """Every moving artist, in drawing order."""
        return [
            *self.scene.artists(),
            *self.panels.artists(),
            self.banner,
            self.clock,
            self.state,
        ]

    def _words(self, f: Frame, i: int, d):
        from ._render_text import banner, clock, state_lines

        pairs = list(zip(self.res.events, self.plan.ev_rows, strict=True))
        seen = [ev.kind for ev, r in pairs if r <= i]
        starts = [k for k in seen if k in (EventKind.SLIP_START, EventKind.BACK_SLIP)]
        now = next((ev.kind for ev, r in pairs if r == i and f.row is not None), "")
        back = bool(starts) and starts[-1] == EventKind.BACK_SLIP
        txt, color = banner(f, self.res, EventKind.RESTICK in seen, back, now)
        self.banner.set_text(txt)
        self.banner.set_color(color)
        row = (
            self.res.rows[i]
            if self.res.rows
            else {"t_s": 0.0, "T_ext_T0": 0.0, "r_c": self.res.scene.r_c}
        )
        units = self.res.scene.units
        p = self.plan
        self.clock.set_text(clock(f, row["t_s"], p.t_ej, p.world, units, p.drop))
        e = _state(self.res, i) if d is not None else None
        self.state.set_text(state_lines(row, e, d.zc if d else 0.0, self.res.scene.units))

    def update(self, f: Frame) -> None:
        """Set every moving artist for frame ``f`` (the view itself never moves)."""
        p, last = self.plan, max(len(self.res.rows) - 1, 0)
        i = last if f.row is None else f.row
        d = p.drawn.get(f.row) if f.row is not None else None
        if d is not None:
            self.scene.show_state(d, self.res.rows[i]["T_ext_T0"], p.T_peak)
        else:
            z = geo.fall_z(p.z_ej, p.z_floor, f.fall or 0.0) if self.res.ejected else p.z_ej
            note = "the coin is free of the rubber" if self.res.ejected else ""
            self.scene.show_relaxed(z, self.res.scene.r_m, note)
        if self.res.rows:
            self.panels.update(i)
        self._words(f, i, d)

    def render(self, f: Frame) -> np.ndarray:
        """The RGBA image of frame ``f`` (a copy of the canvas)."""
        self.update(f)
        if self.bg is None:
            self.canvas.draw()
            self.bg = self.canvas.copy_from_bbox(self.fig.bbox)
        else:
            self.canvas.restore_region(self.bg)
        for a in self.artists():
            self.fig.draw_artist(a)
        return np.asarray(self.canvas.buffer_rgba()).copy()


def palette_samples(frames) -> list[int]:
    """Indices of a few frames that together show every colour of the run."""
    n = len(frames)
    kinds = {}
    for k, f in enumerate(frames):
        kinds.setdefault(f.kind, k)
    return sorted({0, n - 1, n // 2, *kinds.values()})


def render_animation(res, path, fps: int = 20, dpi: int = 100) -> list[str]:
    """Render a run to an animation, GIF or MP4 by the file's extension.

    Parameters
    ----------
    res : Result
        A finished run (:func:`~ctrt_sim.sim.stepper.simulate`); its solved states
        (``res.states``) are drawn, none is solved again.
    path : str or Path
        ``.gif`` or ``.mp4``.
    fps : int
        Frames per second while the clock runs in real time.
    dpi : int
        Resolution: the frame is 10.4 x 5.76 inches (1040 x 576 pixels at 100 dpi).

    Returns
    -------
    list of str
        The notes the frames carry: what is not drawn as the scene gives it
        (:func:`animation_notes`), for the caller to say once.
    """
    import matplotlib

    from ._render_encode import GifWriter, Mp4Writer, palette

    plan = make_plan(res, fps)
    gif = str(path).lower().endswith(".gif")
    with matplotlib.rc_context(RC):
        movie = Movie(res, plan, dpi)
        try:
            if gif:
                pal = palette([movie.render(plan.frames[k]) for k in palette_samples(plan.frames)])
                out = GifWriter(path, pal)
            else:
                out = Mp4Writer(path, fps)
            bar = _progress.bar("rendering", len(plan.frames), "frames")
            for f in plan.frames:
                out.add(movie.render(f), f.ms)
                bar.update()
            bar.close()
            out.close()
        finally:
            movie.fig.clear()
    return list(plan.notes)
