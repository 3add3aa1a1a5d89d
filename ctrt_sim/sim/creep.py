"""Creep: the rubber sliding over the coin's edge as slowly as the push rises.

On a *falling* branch of ``mu_c(r_c)`` (strain-stiffening sheets at strong
stretch) a slip lowers the friction it needs: with ``mu_k = mu_s`` the rubber
stops as soon as it moves, and while the push rises it slides on with
``mu_c(r_c, T_ext(t)) = mu_s`` (Eq. 25 held as an equality). Creep runs away
when the least ``mu_c`` along ``r_c`` (the interior minimum) reaches ``mu_k``:
from then on a slip only raises ``mu_c`` and ends in ejection. Pure functions
of callables, ``mu_of(r_c, T)`` (``inf`` where no fold exists).
"""

from __future__ import annotations

from ..model._roots import brent, secant
from . import cascade

T_TOL = 1e-12  # tension resolution of the runaway (T0)


def least_mu(mu_of_r, r0: float, r_end: float) -> tuple[float, float]:
    """The least ``mu_c`` on ``[r0, r_end)`` and where: ``(r_min, mu_min)`` (scan and refine).

    Parameters
    ----------
    mu_of_r : callable
        ``mu_c(r_c)`` at one tension.
    r0, r_end : float
        The range of ``r_c``.

    Returns
    -------
    tuple of float
    """
    pts = cascade.scan(mu_of_r, r0, r_end)
    mins = cascade.local_minima(pts, mu_of_r)
    return min(((x, m) for _, x, m in mins), key=lambda p: p[1], default=pts[0])


def creep_r_c(mu_of_r, lo: float, hi: float, mu_s: float, guess: float | None = None) -> float:
    """``r_c`` in ``[lo, hi]`` on the falling branch with ``mu_c = mu_s``.

    ``mu_c(lo) >= mu_s``; ``hi`` is the least ``mu_c`` or beyond it on the falling side.
    When even the least ``mu_c`` is not below ``mu_s`` (the instant the creep runs away)
    the creep state is ``hi`` itself. ``guess`` (extrapolated from the previous states)
    starts a secant iteration.

    Parameters
    ----------
    mu_of_r : callable
        ``mu_c(r_c)`` at the present tension.
    lo, hi : float
        The bracket on the falling branch.
    mu_s : float
        Static friction.
    guess : float, optional
        A first guess.

    Returns
    -------
    float
        The creep ``r_c``.
    """
    f_lo = mu_of_r(lo) - mu_s
    if f_lo <= 0.0:
        return lo
    f_hi = mu_of_r(hi) - mu_s
    if f_hi >= 0.0:
        return hi

    def g(x):  # rises through 0 on [lo, hi]
        return mu_s - mu_of_r(x)

    if guess is not None and lo < guess < hi:
        return secant(g, guess, 1e-3 * (hi - lo), cascade.X_TOL, lo, hi, what="creep")
    return brent(g, lo, hi, xtol=cascade.X_TOL, what="creep", fa=-f_lo, fb=-f_hi)


def runaway_tension(g, T0: float, T1: float) -> float | None:
    """The tension where the creep runs away, ``g(T) = 0`` with ``g`` = least ``mu_c``
    minus ``mu_k`` (rising with ``T``), on ``[T0, T1]``; None if it does not.

    The returned tension has ``g >= 0`` (just past the runaway), so that the slip
    that follows cannot stop at the minimum itself.

    Parameters
    ----------
    g : callable
        ``g(T)``, the least ``mu_c`` minus ``mu_k``.
    T0, T1 : float
        The tensions of the rising push stretch.

    Returns
    -------
    float or None
    """
    g1 = g(T1)
    if g1 < 0.0:
        return None
    g0 = g(T0)
    if g0 >= 0.0:
        return T0
    T = brent(g, T0, T1, xtol=T_TOL, what="creep runaway", fa=g0, fb=g1)
    step = T_TOL
    while g(T) < 0.0 and T < T1:
        T = min(T + step, T1)
        step *= 2.0
    return T
