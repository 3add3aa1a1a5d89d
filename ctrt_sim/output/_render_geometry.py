"""Geometry of the animation's cross-section: pure functions of the solved states.

Everything here is plain numpy (no matplotlib) and in coin radii ``R_c``, with
``z = 0`` at the cup's rim. The picture keeps the model where it can and says
where it cannot:

- to scale: the coin's radius, ``R(r)`` of region 1 (on top of the coin,
  ``R = r/r_c``) and of region 2 (folded under it, from the edge to the hole at
  ``R_h``), and the developed length ``R(r_m) - R_h`` of region 3;
- drawing choices: the sheet layers are drawn :data:`GAP` apart; region 3 runs
  flat under the coin to just past its edge (``R_bend``) and then rises as a
  cone to a rim of fixed radius ``R_cup`` (the model's sheet is flat, its held
  edge at ``R(r_m)``, which moves): the cone keeps region 3's developed length,
  so the coin sinks into the cup as the push stretches the sheet; the coin's
  thickness and the cup's depth, unless ``[units]`` gives them.

The view is one fixed box for the whole run (:func:`make_world`); a pocket
deeper than the cup the scene gives is drawn below the cup's bottom, to scale,
and the frame says so (the model has no cup).

Material marks at fixed material radii ``r`` are placed by the state's own
mapping: ``R = r/r_c`` on top, ``R(r)`` from the profile under the coin, and at
developed length ``R(r) - R_h`` from the hole along region 3.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

GAP = 0.04  # spacing of the sheet layers (coin radii): a drawing choice
TC_DEFAULT = 0.14  # coin thickness without [units] (coin radii): an illustration
ABOVE = 0.85  # the view's top above the rim (room for the push arrow), coin radii
BELOW = 0.12  # the view's bottom below the cup's bottom
SIDE = 0.34  # the view's margin beside the cup
ARROW_MAX = 0.6  # the push arrow's length at the largest push (coin radii)
LABEL_ROOM = 0.13  # the view's share kept above the rim for the "held edge" label
G_MM_S2 = 9810.0  # gravity, mm/s^2
WRAP_PTS, FOLD_PTS, CONE_PTS, FLAT_PTS = 15, 9, 12, 10


@dataclass(frozen=True)
class World:
    """The fixed frame of the picture (coin radii; the rim at ``z = 0``).

    Decided once per run, from every drawn state, before any frame is drawn
    (:func:`make_world`); no frame moves it.

    Attributes
    ----------
    R_cup : float
        Inner radius of the cup's rim, where the held edge is drawn.
    depth : float
        Depth of the cup's bottom below the rim: ``cup_depth_mm`` as given, or an
        illustration when ``[units]`` does not give it.
    tc : float
        Coin thickness.
    gap : float
        Drawn spacing of the sheet layers.
    R_bend : float
        Where region 3 leaves the flat run under the coin and rises to the rim.
    tc_given, depth_given : bool
        Whether ``[units]`` gave the coin's thickness and the cup's depth.
    z_low : float
        The sheet's deepest point over the run (``<= 0``): the pocket's depth is ``-z_low``.
    box : tuple of float
        The view ``(x0, x1, z0, z1)``, the same for every frame, equal scales on
        both axes: it holds the cup, the sheet of every drawn state, the push
        arrow and the coin's whole path.
    """

    R_cup: float
    depth: float
    tc: float
    gap: float
    R_bend: float
    tc_given: bool = False
    depth_given: bool = False
    z_low: float = 0.0
    box: tuple = (-1.6, 1.6, -2.5, ABOVE)

    @property
    def below_cup(self) -> bool:
        """The pocket reaches deeper than the cup's bottom (the model has no cup)."""
        return self.z_low < -self.depth - 1e-9


def coin_thickness(units) -> tuple[float, bool]:
    """Coin thickness in coin radii and whether it was given (``[units]``)."""
    if units is not None and units.coin_thickness_mm:
        return units.coin_thickness_mm / units.coin_radius_mm, True
    return TC_DEFAULT, False


def fit_depth(R_cup: float, aspect: float) -> float:
    """Cup depth that fills a view of height/width ``aspect`` exactly (coin radii)."""
    return 2 * (R_cup + SIDE) * aspect - ABOVE - BELOW


def view_box(R_cup: float, top: float, low: float, aspect: float) -> tuple:
    """The view ``(x0, x1, z0, z1)`` of height/width ``aspect`` (equal scales) from
    ``top`` down to at least ``low``, at least the cup's width plus margins."""
    half = R_cup + SIDE
    height = top - low
    if height > 2 * half * aspect:  # deeper than wide: widen
        half = height / (2 * aspect)
    return (-half, half, top - 2 * half * aspect, top)


def make_world(units, rims, R_hs, r_m: float, aspect: float = 1.0) -> World:
    """The picture's fixed frame for states with rim radii ``rims`` and hole radii ``R_hs``.

    Parameters
    ----------
    units : Units or None
        ``[units]``: ``cup_depth_mm`` is drawn as given (to scale, in coin radii);
        without it the cup's depth is an illustration that fills the view and
        holds the deepest pocket.
    rims, R_hs : sequence of float
        ``R(r_m)`` and ``R_h`` of every state drawn (coin radii).
    r_m : float
        The held edge's material radius (the rim when no state is drawn).
    aspect : float
        Height / width of the view on the figure.

    Returns
    -------
    World
        The cup's rim radius is the smallest ``R(r_m)`` of the run (the sheet at
        its least stretched is flat across the cup). A pocket deeper than a given
        cup is drawn below the cup's bottom (``World.below_cup``), never by
        deepening the cup.
    """
    tc, tc_given = coin_thickness(units)
    R_bend = 1.0 + tc / 2 + 1.5 * GAP
    R_cup = max(min(rims) if len(rims) else r_m, R_bend + 0.02)
    w = World(R_cup, 1.0, tc, GAP, R_bend, tc_given)
    zs = [coin_z(a, b, w) for a, b in zip(R_hs, rims, strict=True)]
    z_top = max(zs, default=tc / 2 + 1.5 * GAP)
    z_low = min(min(zs, default=z_top) - tc / 2 - 1.5 * GAP, 0.0)  # region 3's flat run
    given = units is not None and bool(units.cup_depth_mm)
    if given:
        depth = units.cup_depth_mm / units.coin_radius_mm
    else:
        fit = fit_depth(R_cup, aspect)
        depth = fit if -z_low + 0.55 <= fit else -z_low + 0.85
    low = min(-depth, z_low) - BELOW
    top = max(
        ABOVE,
        z_top + tc / 2 + GAP + ARROW_MAX + 0.1,  # the push arrow at full length
        -LABEL_ROOM * low / (1 - LABEL_ROOM),  # the label, in a deep view
        LABEL_ROOM * 2 * (R_cup + SIDE) * aspect,  # the label, in a wide view
    )
    box = view_box(R_cup, top, low, aspect)
    return World(R_cup, depth, tc, GAP, R_bend, tc_given, given, z_low, box)


def coin_z(R_h: float, rim: float, w: World) -> float:
    """Height of the coin's centre for a state with hole ``R_h`` and rim radius ``rim``.

    Region 3 (developed length ``rim - R_h``) runs flat from the hole to
    ``R_bend`` and then straight up to the rim at ``(R_cup, 0)``; the cone's
    height follows from its length (0 when the sheet is too short to sink).
    """
    cone = rim - w.R_bend
    dx = w.R_cup - w.R_bend
    rise = math.sqrt(max(cone * cone - dx * dx, 0.0))
    return -rise + w.tc / 2 + 1.5 * w.gap


def layer_z(zc: float, w: World) -> tuple[float, float, float]:
    """Heights of region 1 (on top), region 2 (under the coin) and region 3's flat run."""
    a = w.tc / 2 + w.gap / 2
    return zc + a, zc - a, zc - a - w.gap


def region3_nodes(R_h: float, zc: float, w: World):
    """Region 3's path: developed length ``s`` from the hole and ``(x, z)`` at its nodes."""
    z3 = layer_z(zc, w)[2]
    flat = w.R_bend - R_h
    s = np.array([0.0, flat, flat + math.hypot(w.R_cup - w.R_bend, z3)])
    return s, np.array([R_h, w.R_bend, w.R_cup]), np.array([z3, z3, 0.0])


def _masks(prof):
    return [np.asarray(prof.region) == k for k in (1, 2, 3)]


def section(e, prof, w: World):
    """The right half of the sheet for state ``e`` with profile ``prof``.

    Returns
    -------
    x, z, h : ndarray
        Polyline in coin radii (the left half is ``-x``) and the thickness
        ``h/h0`` at each vertex: region 1, the wrap round the coin's edge,
        region 2, the fold at the hole, region 3 out to the rim.
    """
    R, h = np.asarray(prof.R), np.asarray(prof.thickness)
    m1, m2, m3 = _masks(prof)
    zc = coin_z(e.R_h, R[-1], w)
    z1, z2, z3 = layer_z(zc, w)
    a = w.tc / 2 + w.gap / 2
    th = np.linspace(math.pi / 2, -math.pi / 2, WRAP_PTS)
    hw = np.interp(th, [-math.pi / 2, math.pi / 2], [h[m2][0], h[m1][-1]])
    ph = np.linspace(math.pi / 2, 3 * math.pi / 2, FOLD_PTS)
    s3, x3, zz3 = region3_path(e.R_h, zc, w)
    h3 = np.interp(e.R_h + s3, R[m3], h[m3])
    ends = np.flatnonzero(m1)[[0, -1]]  # region 1 is straight and uniform: its two ends
    i2 = np.flatnonzero(m2)  # region 2 is straight: a few points carry its colour
    i2 = i2[np.unique(np.round(np.linspace(0, len(i2) - 1, FLAT_PTS)).astype(int))]
    xs = [R[ends], 1 + a * np.cos(th), R[i2], e.R_h + w.gap / 2 * np.cos(ph), x3]
    zs = [
        np.full(2, z1),
        zc + a * np.sin(th),
        np.full(len(i2), z2),
        (z2 + z3) / 2 + w.gap / 2 * np.sin(ph),
        zz3,
    ]
    hs = [h[ends], hw, h[i2], np.full(FOLD_PTS, h[m2][-1]), h3]
    return np.concatenate(xs), np.concatenate(zs), np.concatenate(hs)


def region3_path(R_h: float, zc: float, w: World):
    """Points along region 3: developed length ``s`` from the hole and ``(x, z)``."""
    sn, xn, zn = region3_nodes(R_h, zc, w)
    s = np.unique(np.concatenate([np.linspace(0, sn[-1], CONE_PTS), sn]))
    return s, np.interp(s, sn, xn), np.interp(s, sn, zn)


def marks_xz(r_marks, e, prof, w: World):
    """Where the material marks at radii ``r_marks`` sit in state ``e``.

    Returns
    -------
    x, z : ndarray
        Drawn position (coin radii): on top ``x = r/r_c``; under the coin
        ``x = R(r)``; on region 3 the point at developed length ``R(r) - R_h``
        from the hole. Marks beyond the held edge (``r > r_m``) are ``nan``.
    region : ndarray of int
        1, 2, 3 (0 beyond the held edge).
    """
    r = np.asarray(r_marks, dtype=float)
    pr, R = np.asarray(prof.r), np.asarray(prof.R)
    m1, m2, m3 = _masks(prof)
    zc = coin_z(e.R_h, R[-1], w)
    z1, z2, _ = layer_z(zc, w)
    reg = np.where(r <= e.r_c, 1, np.where(r <= e.r_h, 2, np.where(r <= pr[-1] + 1e-12, 3, 0)))
    x = np.full(r.shape, np.nan)
    z = np.full(r.shape, np.nan)
    x[reg == 1], z[reg == 1] = r[reg == 1] / e.r_c, z1
    x[reg == 2] = np.interp(r[reg == 2], pr[m2], R[m2])
    z[reg == 2] = z2
    sn, xn, zn = region3_nodes(e.R_h, zc, w)
    s = np.interp(r[reg == 3], pr[m3], R[m3]) - e.R_h
    x[reg == 3], z[reg == 3] = np.interp(s, sn, xn), np.interp(s, sn, zn)
    return x, z, reg


def relaxed(r_marks, r_m: float, w: World):
    """The sheet after ejection: flat at the rim's height, stretched uniformly to the rim.

    Returns ``(x, z, h)`` of the sheet's right half and ``(x, z)`` of the marks
    (``R = r R_cup / r_m``: a uniform stretch is an equilibrium of any of the models).
    """
    lam = w.R_cup / r_m
    x = np.linspace(0.0, w.R_cup, 25)
    r = np.asarray(r_marks, dtype=float)
    xm = np.where(r <= r_m + 1e-12, r * lam, np.nan)
    return (x, np.zeros_like(x), np.full_like(x, 1 / lam**2)), (xm, np.zeros_like(xm))


def fall_time_s(drop: float, units) -> float | None:
    """Free-fall time (s) over ``drop`` coin radii, with ``[units]``; None without."""
    if units is None or drop <= 0:
        return None
    return math.sqrt(2 * drop * units.coin_radius_mm / G_MM_S2)


def fall_z(z0: float, z_end: float, frac: float) -> float:
    """Coin height a fraction ``frac`` of the way through a free fall (``z ~ t^2``)."""
    return z0 + (z_end - z0) * min(max(frac, 0.0), 1.0) ** 2


def marks(step: float = 0.01, r_m: float = 1.2) -> np.ndarray:
    """Material radii of the marks: every ``step`` from 0 to ``r_m``."""
    n = int(math.floor(r_m / step + 1e-9))
    return np.round(np.arange(n + 1) * step, 10)


def label_spots(x, z, reg, keep, min_d: float):
    """Which of the marks flagged ``keep`` get a label: greedily, at least ``min_d``
    (coin radii) from the last labelled mark of the same region, so labels never overlap."""
    show = np.zeros(len(x), dtype=bool)
    last: dict[int, tuple[float, float]] = {}
    for i in np.flatnonzero(np.asarray(keep) & np.isfinite(x)):
        k = int(reg[i])
        if k not in last or math.hypot(x[i] - last[k][0], z[i] - last[k][1]) >= min_d:
            show[i] = True
            last[k] = (x[i], z[i])
    return show
