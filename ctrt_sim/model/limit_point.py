"""Limit points: a material whose edge tension peaks before the fold vanishes.

The solvers take ``T_max(r_c)`` from the fold's end, ``q = R_h / r_h -> 1/r_c``,
where region 2 vanishes; that assumes the edge tension ``T_ext(q)`` rises all the
way there. A softening material can instead have a limit point: ``T_ext`` peaks at
some ``q < 1/r_c`` and falls towards the end, so the sheet snaps at the peak, above
the ``T_max`` the fold's end gives, and tensions between the two have two folds.
The model does not describe that, so what depends on it is refused, never reported:
``T_max`` there, a tension at or above the fold end's (where the solvers would say no
fold exists), the release state and a state given by its hole (which may lie past the
peak). A state below the fold end's tension is still right (it lies on the rising
branch, the only one at that tension) and is solved as usual, so a push pays for the
check only where it reaches those.

The check compares ``T_ext`` at one probe near the end, ``q = 1/r_c - u (1/r_c - 1)``
with ``u = PROBE_U``, against ``T_ext`` at the end (both integrated to
``PROBE_RTOL``): a higher probe means the tension falls into the end. It resolves
peaks at ``u >~ PROBE_U / 2`` (for a peak of curvature ``b`` at ``u_p``, an excess of
about ``b u_p^2`` relative: one still missed is ``<~ 1e-5``). The shipped models are
not checked: their parameter ranges keep ``T_ext`` rising (their limits say so, and
the tests check it); every other material is, once per ``(material, r_c, r_m)``.
"""

from __future__ import annotations

import functools
import math

import numpy as np

from ..errors import CtrtError, LimitPointError
from . import shooting as sh
from .materials import SHIPPED

PROBE_U = 1e-2  # the probe's distance from the fold's end, as a fraction of 1/r_c - 1
PROBE_RTOL = 1e-9  # both tensions are integrated this tightly
PEAK_MARGIN = 1e-6  # a probe this much (relative) above the end's tension is a peak
CHECKS_KEPT = 4096  # (material, r_c, r_m) verdicts kept
SCALAR_MAX = 8  # a batch with at most this many distinct r_c is checked one by one (cached)


class MatKey:
    """A material as a cache key: equal for the same model class with the same parameters."""

    __slots__ = ("mat", "_k")

    def __init__(self, mat):
        self.mat = mat
        try:
            self._k = (type(mat), tuple(sorted(vars(mat).items())))
            hash(self._k)
        except TypeError:  # unhashable parameters: only this very object
            self._k = (type(mat), mat)

    def __hash__(self):
        return hash(self._k)

    def __eq__(self, other):
        return isinstance(other, MatKey) and self._k == other._k


def checked(mat) -> bool:
    """Whether ``mat`` is checked for limit points (shooting materials not shipped)."""
    return mat.solver == "shooting" and type(mat) not in SHIPPED


def tensions(mat, r_c, r_m):
    """The edge tension at the probe and at the fold's end.

    Parameters
    ----------
    mat : Material
        The material.
    r_c : array_like
        Material radii on the coin's edge, in ``(0, 1)``.
    r_m : float
        The held edge's material radius (coin radii).

    Returns
    -------
    T_probe, T_end : ndarray
        In T0 (one batch integration of region 2 and two of region 3; ``nan`` where the
        probe's hole is beyond ``r_m``). :class:`~ctrt_sim.SolverError` if the shared
        step fails.
    """
    rc = np.asarray(r_c, dtype=float)
    L = 1.0 / rc
    q = L - PROBE_U * (L - 1.0)
    tau, _ = sh.region2_batch(mat, q, L, PROBE_RTOL)
    r_h = rc * np.exp(tau)
    with np.errstate(invalid="ignore", divide="ignore"):
        a, b = sh.region3_batch(mat, q, np.log(r_m / r_h), PROBE_RTOL)
        T_probe = np.where(r_h < r_m, mat.T_radial(a, b), np.nan)
        a, b = sh.region3_batch(mat, L, np.log(r_m / rc), PROBE_RTOL)
        T_end = mat.T_radial(a, b)
    return T_probe, T_end


def _tensions_one(mat, r_c: float, r_m: float):
    """:func:`tensions` at one ``r_c``, by the scalar integrators (floats)."""
    L = 1.0 / r_c
    q = L - PROBE_U * (L - 1.0)
    _, tau, _, _ = sh.region2(mat, q, r_c, PROBE_RTOL)
    r_h = r_c * math.exp(tau)
    if not r_h < r_m:
        return math.nan, math.nan
    a, b, _ = sh.region3(mat, q, math.log(r_m / r_h), PROBE_RTOL)
    T_probe = mat.T_radial(a, b)
    a, b, _ = sh.region3(mat, L, math.log(r_m / r_c), PROBE_RTOL)
    return T_probe, mat.T_radial(a, b)


def peaks_early(mat, r_c, r_m: float):
    """Where ``T_ext`` peaks before the fold's end.

    Parameters
    ----------
    mat : Material
        The material.
    r_c : array_like
        Material radii on the coin's edge, in ``(0, 1)``.
    r_m : float
        The held edge's material radius (coin radii).

    Returns
    -------
    ndarray of bool
        In the shape of ``r_c``; False for materials not :func:`checked`, beyond the
        material's limit on top of the coin, and where the probe cannot be integrated
        (the solve itself then fails, with its own error).
    """
    rc = np.asarray(r_c, dtype=float)
    out = np.zeros(rc.shape, bool)
    if not checked(mat):
        return out
    ok = np.asarray(mat.top_within_limit(rc), bool) & np.ones(rc.shape, bool)
    uniq, inv = np.unique(rc[ok], return_inverse=True)
    if not uniq.size:
        return out
    if uniq.size <= SCALAR_MAX:  # few: one by one, in the scalar path's cache
        key = MatKey(mat)
        peak = np.array([_verdict(key, float(x), float(r_m)) is not None for x in uniq])
        out[ok] = peak[inv.ravel()]
        return out
    try:
        T_probe, T_end = tensions(mat, uniq, r_m)
    except CtrtError:  # one hard r_c stops the shared step: each alone
        T_probe, T_end = np.full(uniq.shape, np.nan), np.full(uniq.shape, np.nan)
        for i, r in enumerate(uniq):
            try:
                (T_probe[i],), (T_end[i],) = tensions(mat, [r], r_m)
            except CtrtError:
                pass
    with np.errstate(invalid="ignore"):
        peak = T_probe > T_end * (1.0 + PEAK_MARGIN)
    out[ok] = peak[inv.ravel()]
    return out


def beyond_model(mat, r_c, r_m: float):
    """Where the model cannot describe a pocket at ``r_c``.

    Parameters
    ----------
    mat, r_c, r_m
        As for :func:`peaks_early`.

    Returns
    -------
    ndarray of bool
        Beyond the material's limit on top of the coin, or a limit point before the
        fold's end.
    """
    rc = np.asarray(r_c, dtype=float)
    top_ok = np.asarray(mat.top_within_limit(rc), bool) & np.ones(rc.shape, bool)
    return ~top_ok | peaks_early(mat, rc, r_m)


@functools.lru_cache(maxsize=CHECKS_KEPT)
def _verdict(key: MatKey, r_c: float, r_m: float):
    """``None``, or the message of the :class:`LimitPointError` at ``(r_c, r_m)``."""
    try:
        T_probe, T_end = _tensions_one(key.mat, r_c, r_m)
    except (CtrtError, ArithmeticError):
        return None
    if not T_probe > T_end * (1.0 + PEAK_MARGIN):
        return None
    q_end = 1.0 / r_c
    q = q_end - PROBE_U * (q_end - 1.0)
    return (
        f"r_c = {r_c:g}: with {key.mat!r} the edge tension peaks before the fold vanishes "
        f"(a limit point: T_ext reaches at least {T_probe:.6g} T0, at R_h/r_h = {q:.6g}, "
        f"above {T_end:.6g} T0 where the fold vanishes, at {q_end:.6g}), so the sheet snaps "
        "at a tension the model's T_max does not give; the model needs T_ext to rise "
        "until the fold vanishes (for a softening sheet: a weaker stretch, a larger r_c)"
    )


def check_fold_rises(mat, r_c: float, r_m: float) -> None:
    """Refuse ``r_c`` if the material's edge tension peaks before the fold's end there.

    Cached per material, ``r_c`` and ``r_m``.

    Parameters
    ----------
    mat : Material
        The material.
    r_c, r_m : float
        Material radii of the coin's edge and of the held edge (coin radii).

    Raises
    ------
    LimitPointError
        With key ``r_c`` and the two tensions in its message.
    """
    if not checked(mat):
        return
    if isinstance(r_c, float) and not mat.top_within_limit(r_c):
        return
    msg = _verdict(MatKey(mat), float(r_c), float(r_m))
    if msg is not None:
        raise LimitPointError(msg, key="r_c")


def clear_cache() -> None:
    """Forget the cached verdicts (benchmarks)."""
    _verdict.cache_clear()
