"""Adaptive sampling of curves for drawing: segments that bend are split until the curve
is straight to within a tolerance between its points.

A batch solve costs about the same for a few points as for hundreds (its cost is
mostly fixed per call), so the rounds of splitting are evaluated ahead: each call
solves the midpoints of a round and those the next round would ask for, and the curves
come out the same, point for point, in about half the calls.
"""

from __future__ import annotations

import numpy as np

LOOK_AHEAD = 2  # rounds of refinement evaluated per batch solve (see refine_many)


def refine(x, ys, f, *, scales, tol=1.5e-3, rounds=7):
    """Adaptive sampling of a curve ``ys(x)``: a segment whose midpoint lies farther
    than ``tol`` (in units of ``scales``) from the straight chord is split there, and
    its halves are tested again, for up to ``rounds`` rounds.

    Parameters
    ----------
    x : ndarray
        Increasing abscissae of the points already computed.
    ys : list of ndarray
        The curves at ``x`` (e.g. ``[T_release, R_h]``).
    f : callable
        ``f(xm) -> (list of ndarray, ok)``: the curves at new abscissae and where
        they exist (points that do not are not added).
    scales : list of float
        The plotted range of each curve, to measure the deviation in.
    tol, rounds : float, int
        Largest allowed deviation (fraction of the range) and number of rounds.

    Returns
    -------
    tuple
        ``(x, ys)`` with the new points merged in, in order of ``x``.
    """
    return refine_many([(x, ys)], lambda xms: [f(xms[0])], scales=scales, tol=tol, rounds=rounds)[0]


def refine_many(curves, f, *, scales, tol=1.5e-3, rounds=7, ahead=LOOK_AHEAD, known=None):
    """:func:`refine` on several curves at once: each round evaluates the midpoints of
    all of them in one call, ``f([xm, ...]) -> [(list of ndarray, ok), ...]``.

    A batch solve costs about the same for a few points as for hundreds, so each call
    also evaluates, for every segment it tests, the midpoints its halves would need in
    the next ``ahead - 1`` rounds: the rounds then run on those values, and the curves
    are the same, point for point, as with one call a round (the points are solved
    independently), in about ``rounds / ahead`` calls.

    Parameters
    ----------
    curves : list of tuple
        ``(x, ys)`` per curve, as for :func:`refine`.
    f : callable
        The curves at new abscissae, one entry per curve.
    scales, tol, rounds
        As for :func:`refine`.
    ahead : int
        Rounds evaluated per call (1: only the midpoints of the round).
    known : list of dict, optional
        Per curve, values already solved (``x -> (values, ok)``, as :func:`prefetch`
        leaves them): the rounds use them instead of solving again.

    Returns
    -------
    list of tuple
        ``(x, ys)`` per curve, refined.
    """
    xs = [np.asarray(x, float) for x, _ in curves]
    yss = [[np.asarray(y, float) for y in ys] for _, ys in curves]
    todo = [np.ones(max(x.size - 1, 0), bool) for x in xs]
    known = known if known is not None else [{} for _ in curves]  # x -> (values, ok)
    for r in range(rounds):
        idx = [np.flatnonzero(t) for t in todo]
        if not any(i.size for i in idx):
            break
        xms = [0.5 * (x[i] + x[i + 1]) for x, i in zip(xs, idx, strict=True)]
        _fetch(f, xs, idx, known, min(ahead, rounds - r))
        for c, xm in enumerate(xms):
            ym, ok = known_values(known[c], xm, len(yss[c]))
            i, x, ys = idx[c], xs[c], yss[c]
            dev = np.zeros(xm.size)
            for y, m, sc in zip(ys, ym, scales, strict=True):
                dev = np.maximum(dev, np.abs(m - 0.5 * (y[i] + y[i + 1])) / sc)
            ok = ok & np.isfinite(dev)
            bad = xm[ok & (dev > tol)]
            x = np.concatenate([x, xm[ok]])
            ys = [np.concatenate([y, m[ok]]) for y, m in zip(ys, ym, strict=True)]
            order = np.argsort(x)
            xs[c], yss[c] = x[order], [y[order] for y in ys]
            todo[c] = np.isin(xs[c][:-1], bad) | np.isin(xs[c][1:], bad)
    return list(zip(xs, yss, strict=True))


def known_values(known, x, n=2):
    """The values at the abscissae ``x`` from the solved values ``known``.

    Parameters
    ----------
    known : dict
        ``x -> (values, ok)``, as :func:`prefetch` and :func:`refine_many` leave them.
    x : array_like
        Abscissae that are in ``known``.
    n : int
        Curves per abscissa.

    Returns
    -------
    tuple
        ``(list of n arrays, ok)``.
    """
    got = [known[v] for v in np.asarray(x, float).tolist()]
    ys = [np.array([g[0][j] for g in got], float) for j in range(n)]
    return ys, np.array([g[1] for g in got], bool)


def prefetch(f, points, xs, known, depth=LOOK_AHEAD):
    """Solve, in one call of ``f``, the abscissae ``points`` (per curve) and, ahead of
    time, the first ``depth`` rounds of :func:`refine_many` on the curves that will have
    the abscissae ``xs``; the values go into ``known`` (per curve, ``x -> (values,
    ok)``), for ``refine_many(..., known=known)``. A guess of ``xs`` that turns out wrong
    (a point left out) costs a call later, never a wrong value.

    Parameters
    ----------
    f : callable
        As for :func:`refine_many`.
    points, xs : list of ndarray
        Per curve: abscissae to solve now, and those the curve will start from.
    known : list of dict
        Filled in.
    depth : int
        Rounds solved ahead.
    """
    xs = [np.sort(np.asarray(x, float)) for x in xs]
    idx = [np.arange(max(x.size - 1, 0)) for x in xs]
    _fetch(f, xs, idx, known, depth, also=points)


def _fetch(f, xs, idx, known, depth, also=None):
    """Evaluate (one call of ``f``) the midpoints of the segments ``idx`` of ``xs`` not yet
    ``known``, with the midpoints of their halves down to ``depth`` levels, computed as
    :func:`refine_many` would compute them (and the points ``also``, per curve)."""
    want = []
    for c, (x, i, kn) in enumerate(zip(xs, idx, known, strict=True)):
        a, b = x[i], x[i + 1]
        new = np.array([v not in kn for v in (0.5 * (a + b)).tolist()], bool)
        level, pts = [(a[new], b[new])], []
        for _ in range(depth):
            nxt = []
            for lo, hi in level:
                m = 0.5 * (lo + hi)
                pts.append(m)
                nxt += [(lo, m), (m, hi)]
            level = nxt
        if also is not None:
            pts.append(np.asarray(also[c], float))
        want.append(np.unique(np.concatenate(pts)) if pts else np.zeros(0))
    if not any(w.size for w in want):
        return
    for w, kn, (ys, ok) in zip(want, known, f(want), strict=True):
        for j, v in enumerate(w.tolist()):
            kn[v] = ([y[j] for y in ys], bool(ok[j]))
