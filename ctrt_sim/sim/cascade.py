"""The quasi-static slip at frozen edge tension: where it stops, exactly.

Once the capstan limit is passed the rubber slides over the coin's edge and
``r_c`` grows with ``T_ext`` frozen (the slip is fast next to the push). Kinetic
friction ``mu_k`` holds it again at the first ``r_c`` beyond the start where
``mu_c(r_c, T_ext)`` falls to ``mu_k`` (re-stick); if there is none, the slip runs
until no fold is left, ``T_max(r_c) = T_ext`` (ejection).

``mu_c`` along ``r_c`` is smooth but need not be monotone: for strain-stiffening
sheets at strong stretch it first falls, then rises (an interior minimum). So the
crossing is never looked for between samples: ``mu_c`` is scanned on a grid
dense at both ends, every sampled local minimum is refined (golden section), and
the crossing is bracketed on a falling piece, from a point above ``mu_k`` to a
minimum below it. Two ``mu_c`` values count as equal within the solves' error,
``max(MU_TIE, 10 rtol max(1, mu_k))`` (:func:`mu_tie`): a slip starts where
``mu_c = mu_s`` to that error, so with ``mu_k = mu_s`` a falling branch that starts at
the slip (a dip far larger than the error, however shallow) is found at every
``rtol``. Pure functions of callables (``mu_of(r_c)`` at the frozen tension, ``inf``
where no fold exists), so they can be tested on their own.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

from ..model._roots import brent
from .kinds import EventKind

R_C_MAX = 1.0 - 1e-6  # a pocket at r_c -> 1 has shrunk to nothing
R_C_MIN = 1e-3
N_SCAN = 24  # samples of mu_c along r_c per slip (dense at both ends)
X_TOL = 1e-12  # r_c resolution of the crossing and the fold's end
MU_TIE = 1e-7  # mu_c this close to mu_k counts as equal at the default rtol (1e-8)
TIE_RTOL = 10.0  # ... and at any rtol: mu_c is good to 10 rtol (relative; tested)
C_GOLD = (3.0 - math.sqrt(5.0)) / 2.0  # the golden-section fraction
MIN_XTOL = 1e-8  # relative r_c resolution of a minimum of mu_c (its value: ~1e-16)


@dataclass(frozen=True)
class Resolution:
    """How a slip at frozen ``T_ext`` ends.

    Attributes
    ----------
    kind : EventKind
        ``RESTICK`` (kinetic friction holds at ``r_end``) or ``EJECTION``
        (no fold is left at ``r_end``).
    r_end : float
        ``r_c`` where it ends.
    r_min, mu_min : float
        The least ``mu_c`` found along the way and where (``r_min = r0`` when
        ``mu_c`` only rises).
    """

    kind: EventKind
    r_end: float
    r_min: float
    mu_min: float


def mu_tie(rtol: float, mu: float) -> float:
    """How close two ``mu_c`` values must be to count as equal: the solves' error,
    ``max(MU_TIE, TIE_RTOL rtol max(1, |mu|))`` (``mu_c`` is good to 10 rtol relative).

    Parameters
    ----------
    rtol : float
        The tolerance the ``mu_c`` values are solved to.
    mu : float
        The friction level compared with (``mu_k``).

    Returns
    -------
    float
        The tie width (dimensionless, like ``mu_c``).
    """
    return max(MU_TIE, TIE_RTOL * rtol * max(1.0, abs(mu)))


def ejection_r_c(T: float, r_c0: float, T_max_of) -> float:
    """Smallest ``r_c >= r_c0`` with ``T_max(r_c) = T`` (``T_max`` falls with ``r_c``):
    where the fold vanishes at edge tension ``T``; ``r_c0`` itself if ``T >= T_max(r_c0)``.

    Parameters
    ----------
    T : float
        The frozen edge tension (T0).
    r_c0 : float
        Where the slip starts.
    T_max_of : callable
        ``T_max(r_c)``.

    Returns
    -------
    float
        ``r_c`` where the fold vanishes (at most :data:`R_C_MAX`).
    """
    if T_max_of(r_c0) <= T:
        return r_c0
    if T_max_of(R_C_MAX) > T:
        return R_C_MAX
    return brent(lambda x: T_max_of(x) - T, r_c0, R_C_MAX, xtol=X_TOL, what="fold end")


def scan(mu_of, r0: float, r_end: float, n: int = N_SCAN):
    """``[(r_c, mu_c)]`` at ``n`` points from ``r0`` towards ``r_end`` (excluded), dense
    at both ends (where a slip starts and where the fold vanishes).

    Parameters
    ----------
    mu_of : callable
        ``mu_c(r_c)`` at the frozen tension.
    r0, r_end : float
        The range of ``r_c``.
    n : int
        Number of samples.

    Returns
    -------
    list of tuple
        ``(r_c, mu_c)`` in order.
    """
    xs = [r0 + (r_end - r0) * 0.5 * (1.0 - math.cos(math.pi * k / n)) for k in range(n)]
    return [(x, mu_of(x)) for x in xs]


def minimum(f, a: float, b: float, xtol: float = MIN_XTOL, maxiter: int = 100):
    """A minimum of ``f`` on ``[a, b]`` by Brent's method (golden section steps with
    parabolic interpolation, Brent 1973 ``localmin``): ``(x, f(x))``.

    Parameters
    ----------
    f : callable
        The function (of one float).
    a, b : float
        The bracket.
    xtol : float
        Relative resolution in ``x``.
    maxiter : int
        At most this many evaluations.

    Returns
    -------
    tuple of float
        ``(x, f(x))``.
    """
    x = w = v = a + C_GOLD * (b - a)
    fx = fw = fv = f(x)
    d = e = 0.0
    for _ in range(maxiter):
        m = 0.5 * (a + b)
        tol = xtol * abs(x) + 1e-15
        if abs(x - m) <= 2.0 * tol - 0.5 * (b - a):
            break
        p = q = r = 0.0
        if abs(e) > tol:  # try a parabola through x, w, v
            r = (x - w) * (fx - fv)
            q = (x - v) * (fx - fw)
            p = (x - v) * q - (x - w) * r
            q = 2.0 * (q - r)
            p, q = (-p, q) if q > 0 else (p, -q)
            r, e = e, d
        if abs(p) < abs(0.5 * q * r) and q * (a - x) < p < q * (b - x):
            d = p / q
            if (x + d) - a < 2.0 * tol or b - (x + d) < 2.0 * tol:
                d = tol if x < m else -tol
        else:  # golden section into the larger part
            e = (b - x) if x < m else (a - x)
            d = C_GOLD * e
        u = x + (d if abs(d) >= tol else math.copysign(tol, d))
        fu = f(u)
        if fu <= fx:
            a, b = (a, x) if u < x else (x, b)
            v, fv, w, fw, x, fx = w, fw, x, fx, u, fu
        else:
            a, b = (u, b) if u < x else (a, u)
            if fu <= fw or w == x:
                v, fv, w, fw = w, fw, u, fu
            elif fu <= fv or v in (x, w):
                v, fv = u, fu
    return x, fx


def local_minima(pts, mu_of) -> list[tuple[int, float, float]]:
    """The sampled local minima, each refined: ``[(sample index, r_min, mu_min)]``.

    A minimum at the first sample means ``mu_c`` rises from the start; it is kept
    as is (the start is where the slip begins).

    Parameters
    ----------
    pts : list of tuple
        ``(r_c, mu_c)`` from :func:`scan`.
    mu_of : callable
        ``mu_c(r_c)``, for the refinement.

    Returns
    -------
    list of tuple
        ``(sample index, r_min, mu_min)`` in order.
    """
    out = []
    for i in range(len(pts)):
        left = pts[i - 1][1] if i > 0 else math.inf
        right = pts[i + 1][1] if i + 1 < len(pts) else math.inf
        if not (pts[i][1] <= left and pts[i][1] <= right and math.isfinite(pts[i][1])):
            continue
        if i == 0 or i + 1 == len(pts):
            out.append((i, pts[i][0], pts[i][1]))
        else:
            x, fx = minimum(mu_of, pts[i - 1][0], pts[i + 1][0])
            out.append((i, x, fx) if fx <= pts[i][1] else (i, pts[i][0], pts[i][1]))
    return out


def resolve_forward(
    r0: float,
    mu_of,
    r_end: float,
    mu_k: float,
    skip: float = 0.0,
    n: int = N_SCAN,
    margin: float = 0.0,
    tie: float = MU_TIE,
) -> Resolution:
    """Where a forward slip from ``r0`` at frozen ``T_ext`` stops.

    Parameters
    ----------
    r0 : float
        ``r_c`` where the slip starts (``mu_c(r0) >= mu_k``).
    mu_of : callable
        ``mu_c(r_c)`` at the frozen tension; ``inf`` where no fold exists.
    r_end : float
        Where the fold vanishes, ``T_max(r_end) = T_ext`` (:func:`ejection_r_c`).
    mu_k : float
        Kinetic friction.
    skip : float
        Crossings closer than this to ``r0`` are not a re-stick. With ``skip = 0`` a
        slip that starts on a falling branch with ``mu_c(r0) = mu_k`` stops at ``r0``.
    margin : float
        A minimum of ``mu_c`` must go this far below ``mu_k`` to stop the slip (a slip
        that runs away from a minimum touching ``mu_k`` passes it).
    n : int
        Samples of the scan.
    tie : float
        ``mu_c`` values this close to ``mu_k`` count as equal (the solves' error,
        :func:`mu_tie`): a falling piece that starts within it of ``mu_k`` (the slip's
        own start, where ``mu_c = mu_s`` up to that error) reaches ``mu_k``.

    Returns
    -------
    Resolution
        ``restick`` at the first ``r_c > r0 + skip`` where ``mu_c`` falls to ``mu_k``,
        else ``ejection`` at ``r_end``.
    """
    pts = scan(mu_of, r0, r_end, n)
    mins = local_minima(pts, mu_of)
    r_min, mu_min = min(((x, m) for _, x, m in mins), key=lambda p: p[1], default=(r0, pts[0][1]))
    prev = r0
    for i, x, fx in mins:
        if i == 0:  # mu_c rises from the start
            continue
        # the falling piece into this minimum starts at the largest sample since the last one
        a, fa = max(
            ((p, m) for p, m in pts if prev <= p < x and math.isfinite(m)), key=lambda q: q[1]
        )
        if fx <= mu_k - margin and fa >= mu_k - tie:
            if fa <= mu_k:  # at the start already: the slip stops as it begins
                xr = a
            else:
                xr = brent(
                    lambda y: mu_of(y) - mu_k,
                    a,
                    x,
                    xtol=X_TOL,
                    what="re-stick",
                    fa=fa - mu_k,
                    fb=fx - mu_k,
                )
            if xr >= r0 + skip:
                return Resolution(EventKind.RESTICK, xr, r_min, mu_min)
        prev = x
    return Resolution(EventKind.EJECTION, r_end, r_min, mu_min)


def falling_at_start(r0: float, mu_of, r_end: float, n: int = N_SCAN) -> bool:
    """Whether ``mu_c`` falls as ``r_c`` leaves ``r0`` (the first step of the scan).

    Parameters
    ----------
    r0, r_end : float
        The start of the slip and the fold's end.
    mu_of : callable
        ``mu_c(r_c)`` at the frozen tension.
    n : int
        The scan's number of samples (sets the first step).

    Returns
    -------
    bool
    """
    s = 0.5 * (1.0 - math.cos(math.pi / n))
    return mu_of(r0 + (r_end - r0) * s) < mu_of(r0)


def resolve_backward(r0: float, mu_of, mu_k: float, n: int = N_SCAN) -> float:
    """Where a back-slip (``T_bottom > T_top exp(pi mu_s)``, ``r_c`` shrinking) stops:
    the first ``r_c < r0`` with ``mu_c >= -mu_k``, or None if there is none above
    ``R_C_MIN`` (the rubber slides off the coin's top: beyond the model).

    Parameters
    ----------
    r0 : float
        Where the back-slip starts.
    mu_of : callable
        ``mu_c(r_c)`` at the frozen tension.
    mu_k : float
        Kinetic friction.
    n : int
        Samples of the scan towards :data:`R_C_MIN`.

    Returns
    -------
    float or None
        ``r_c`` where it stops.
    """
    prev = r0
    for k in range(1, n + 1):
        x = r0 + (R_C_MIN - r0) * (1.0 - (1.0 - k / n) ** 2)
        if mu_of(x) >= -mu_k:
            return brent(lambda y: mu_of(y) + mu_k, x, prev, xtol=X_TOL, what="back-slip")
        prev = x
    return None


def draw_points(r0: float, r_end: float, n: int) -> list[float]:
    """``n`` sub-states from ``r0`` towards ``r_end`` for drawing a slip, packed towards
    the end where the pocket changes fastest (they do not decide anything).

    Parameters
    ----------
    r0, r_end : float
        The slip's start and end.
    n : int
        Number of sub-states.

    Returns
    -------
    list of float
    """
    return [r0 + (r_end - r0) * (1.0 - (1.0 - j / n) ** 2) for j in range(n)]
