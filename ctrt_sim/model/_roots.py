"""Root finders, each written once: Brent (floats), secant (floats), Illinois (arrays).

Pure Python and numpy; no scipy on the scalar path. Every finder raises
:class:`~ctrt_sim.errors.SolverError` when it cannot do its job (no sign change,
no convergence), never a bare exception.
"""

from __future__ import annotations

import math
import sys

from ..errors import SolverError

EPS = sys.float_info.epsilon
HUGE = 1e300  # an infinite function value, for Brent's interpolation
BRENT_RTOL = 4.0 * EPS  # as scipy.optimize.brentq: the finest relative tolerance that makes sense


def brent(
    f,
    a: float,
    b: float,
    xtol: float = 1e-12,
    rtol: float = BRENT_RTOL,
    maxiter=100,
    what: str = "root",
    fa: float | None = None,
    fb: float | None = None,
) -> float:
    """A root of ``f`` in ``[a, b]`` by Brent's method (Brent 1973, as ``scipy.optimize.brentq``).

    Parameters
    ----------
    f : callable
        ``f(x) -> float``; ``f(a)`` and ``f(b)`` must differ in sign (or one be 0).
    a, b : float
        The bracket.
    xtol, rtol : float
        Stop when the bracket is below ``xtol + rtol |x|``.
    maxiter : int
        At most this many evaluations after the two ends.
    what : str
        Named in error messages.
    fa, fb : float, optional
        Known values at the ends (saves evaluations).

    Returns
    -------
    float
        The root.

    Raises
    ------
    SolverError
        If ``f(a)`` and ``f(b)`` have the same sign, a value is ``nan``, or there is
        no convergence in ``maxiter`` steps. (An infinite value counts by its sign.)
    """
    xpre, xcur = float(a), float(b)
    fpre = _signed(f(xpre) if fa is None else fa, what, xpre)
    fcur = _signed(f(xcur) if fb is None else fb, what, xcur)
    if fpre == 0.0:
        return xpre
    if fcur == 0.0:
        return xcur
    if (fpre > 0) == (fcur > 0):
        raise SolverError(f"{what}: no sign change on [{a:.6g}, {b:.6g}]")
    xblk = fblk = spre = scur = 0.0
    for _ in range(maxiter):
        if fpre != 0.0 and fcur != 0.0 and (fpre > 0) != (fcur > 0):
            xblk, fblk = xpre, fpre
            spre = scur = xcur - xpre
        if abs(fblk) < abs(fcur):
            xpre, xcur, xblk = xcur, xblk, xcur
            fpre, fcur, fblk = fcur, fblk, fcur
        delta = 0.5 * (xtol + rtol * abs(xcur))
        sbis = 0.5 * (xblk - xcur)
        if fcur == 0.0 or abs(sbis) < delta:
            return xcur
        if abs(spre) > delta and abs(fcur) < abs(fpre):
            if xpre == xblk:  # secant
                stry = -fcur * (xcur - xpre) / (fcur - fpre)
            else:  # inverse quadratic interpolation
                dpre = (fpre - fcur) / (xpre - xcur)
                dblk = (fblk - fcur) / (xblk - xcur)
                stry = -fcur * (fblk * dblk - fpre * dpre) / (dblk * dpre * (fblk - fpre))
            if 2.0 * abs(stry) < min(abs(spre), 3.0 * abs(sbis) - delta):
                spre, scur = scur, stry
            else:
                spre = scur = sbis
        else:
            spre = scur = sbis
        xpre, fpre = xcur, fcur
        xcur += scur if abs(scur) > delta else (delta if sbis > 0 else -delta)
        fcur = _signed(f(xcur), what, xcur)
    raise SolverError(f"{what}: no convergence in {maxiter} iterations")


def _signed(fx: float, what: str, x: float) -> float:
    """``f(x)`` for Brent: an infinite value keeps its sign (as a huge number), ``nan`` is
    an error (no sign to go by)."""
    if math.isnan(fx):
        raise SolverError(f"{what}: the function is not a number at {x:.6g}")
    return math.copysign(HUGE, fx) if math.isinf(fx) else fx


def secant(
    g, x0, dx, xtol, lo, hi, maxiter=12, ftol=0.0, f0=None, fallback=True, what="root"
) -> float:
    """Secant iteration for a root of increasing ``g`` with ``g(lo) <= 0 <= g(hi)``.

    Starts from ``x0, x0 + dx`` (or from ``x0`` and the known point ``f0 = (x, g(x))``)
    and stays strictly inside ``(lo, hi)``. Stops when a step is below ``xtol`` or
    ``|g| <= ftol``. Without convergence in ``maxiter`` steps it falls back to
    :func:`brent` on ``[lo, hi]`` (or, with ``fallback=False``, returns the last iterate).
    """
    if f0 is not None:
        x1, (x0, f0) = x0, f0
    else:
        x1 = x0 + dx if x0 + dx < hi else 0.5 * (x0 + hi)
        if x1 == x0:
            x1 = x0 - dx if x0 - dx > lo else 0.5 * (x0 + lo)
        f0 = g(x0)
    f1 = g(x1)
    for _ in range(maxiter):
        if abs(f1) <= ftol:
            return x1
        if f1 == f0:
            break
        x2 = x1 - f1 * (x1 - x0) / (f1 - f0)
        if not lo < x2 < hi:  # stay strictly inside: the ends are the limits of a fold
            x2 = 0.5 * (x1 + (hi if x2 >= hi else lo))
        x0, f0, x1 = x1, f1, x2
        if abs(x1 - x0) <= xtol:
            return x1
        f1 = g(x1)
    if not fallback:
        return x1
    return brent(g, lo, hi, xtol, what=what)


def illinois(f, a, b, fa, fb, converged, maxiter: int = 80):
    """Vectorised Illinois (modified regula falsi) on many brackets at once.

    Parameters
    ----------
    f : callable
        ``f(x, idx) -> fx`` evaluates the elements ``idx`` (integer array) at ``x``.
    a, b, fa, fb : ndarray
        Brackets and their values; ``fa`` and ``fb`` differ in sign (either order).
        Elements that are not to be solved may be marked done by ``converged``.
    converged : callable
        ``converged(idx, x, fx, a, b) -> bool array`` after each evaluation.
    maxiter : int
        At most this many rounds.

    Returns
    -------
    ndarray
        The last iterate of every element (``nan`` for elements never evaluated).
    """
    import numpy as np

    a, b, fa, fb = (np.array(v, dtype=float) for v in (a, b, fa, fb))
    x = np.full(a.shape, np.nan)
    side = np.zeros(a.shape)
    todo = np.ones(a.shape, bool)
    for _ in range(maxiter):
        if not todo.any():
            break
        idx = np.flatnonzero(todo)
        xi = (a[idx] * fb[idx] - b[idx] * fa[idx]) / (fb[idx] - fa[idx])
        fx = f(xi, idx)
        x[idx] = xi
        like_a = np.sign(fx) == np.sign(fa[idx])
        # the end that stays put for a second time has its value halved (Illinois)
        fb[idx] = np.where(like_a & (side[idx] == 1), 0.5 * fb[idx], fb[idx])
        fa[idx] = np.where(~like_a & (side[idx] == -1), 0.5 * fa[idx], fa[idx])
        a[idx] = np.where(like_a, xi, a[idx])
        fa[idx] = np.where(like_a, fx, fa[idx])
        b[idx] = np.where(like_a, b[idx], xi)
        fb[idx] = np.where(like_a, fb[idx], fx)
        side[idx] = np.where(like_a, 1, -1)
        done = converged(idx, xi, fx, a[idx], b[idx]) | ~np.isfinite(fx)
        todo[idx[done]] = False
    return x
