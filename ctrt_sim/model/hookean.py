"""Closed-form Hookean solution (paper Sect. 2.1, Table 1, Eqs. 8-18).

Lengths in coin radii, tensions in T0 = 4 G h0. Region 2 (``s = -1``):
``R2 = A2 r + B2/r - (3/2) r ln r`` with ``R2(r_c) = 1`` and zero radial
tension at the hole, ``2 l1 + l2 = 3``; region 3 (``s = +1``):
``R3 = A3 r + B3/r`` with ``T_r(r_h) = 0`` and ``T_r(r_m) = T_ext``.

The bottom tension is derived here from the region-2 solution (the paper's
Eq. 15 is misprinted: a sign and a factor r_c); it reproduces Eq. (18):
``T_bottom = (3/2) (r_h^2 - r_c^2 - r_c r_h^2 ln(r_h^2/r_c^2)) / (3 r_c^2 + r_h^2)``.
All functions are pure and take plain floats; each formula is written once, over
the logarithm it is given (``math.log`` here, ``numpy.log`` for the ``*_vec`` versions
on arrays that the batch solvers use).
"""

from __future__ import annotations

import math

from . import capstan
from ._roots import brent


def region2_coeffs(r_c: float, r_h: float) -> tuple[float, float]:
    """``(A2, B2)`` of Eq. (8) in region 2 for given ``(r_c, r_h)``.

    Parameters
    ----------
    r_c, r_h : float
        Material radii of the coin's edge and of the hole.

    Returns
    -------
    tuple of float
        ``(A2, B2)``.
    """
    return _region2(r_c, r_h, math.log)


def _region2(r_c, r_h, log):
    x = log(r_h * r_h / (r_c * r_c))
    B2 = r_c * r_h * r_h * (1.0 - 0.75 * r_c * x) / (3.0 * r_c * r_c + r_h * r_h)
    A2 = 3.0 * B2 / (r_h * r_h) + 1.5 * log(r_h)
    return A2, B2


def hole_radius(r_c: float, r_h: float) -> float:
    """Deformed hole radius ``R_h = R2(r_h)``.

    Parameters
    ----------
    r_c, r_h : float
        Material radii of the coin's edge and of the hole.

    Returns
    -------
    float
        ``R_h`` in coin radii.
    """
    return _hole(r_c, r_h, math.log)


def _hole(r_c, r_h, log):
    return _R2(*_region2(r_c, r_h, log), r_h, log)


def _R2(A2, B2, r, log):
    """``R2(r)`` of Eq. (8) in region 2."""
    return A2 * r + B2 / r - 1.5 * r * log(r)


def region3_coeffs(r_h: float, R_h: float) -> tuple[float, float]:
    """``(A3, B3)`` in region 3 from ``R3(r_h) = R_h`` and ``T_r(r_h) = 0``.

    Parameters
    ----------
    r_h, R_h : float or ndarray
        Material and deformed radii of the hole.

    Returns
    -------
    tuple
        ``(A3, B3)``.
    """
    A3 = (R_h + 3.0 * r_h) / (4.0 * r_h)
    return A3, 3.0 * r_h * r_h * (A3 - 1.0)


def T_top(r_c: float) -> float:
    """Eq. (14): radial tension on top of the coin, ``(3/2)(1 - r_c)``."""
    return 1.5 * (1.0 - r_c)


def T_bottom(r_c: float, r_h: float) -> float:
    """Radial tension under the coin edge, ``|T_r(r_c+)|`` (derived; see module doc).

    Parameters
    ----------
    r_c, r_h : float
        Material radii of the coin's edge and of the hole.

    Returns
    -------
    float
        ``T_bottom`` in T0 (<= 0 where the fold is not tensile).
    """
    return _T_bottom(r_c, r_h, math.log)


def _T_bottom(r_c, r_h, log):
    x = log(r_h * r_h / (r_c * r_c))
    return 1.5 * (r_h * r_h - r_c * r_c - r_c * r_h * r_h * x) / (3.0 * r_c * r_c + r_h * r_h)


def mu_c(r_c: float, r_h: float) -> float:
    """Eq. (18): critical friction coefficient ``(1/pi) ln(T_top/T_bottom)``.

    Parameters
    ----------
    r_c, r_h : float
        Material radii of the coin's edge and of the hole.

    Returns
    -------
    float
        ``mu_c`` (``inf`` where nothing holds the fold).
    """
    return capstan.mu_c(T_top(r_c), T_bottom(r_c, r_h))


def T_ext(r_c: float, r_h: float, r_m: float = 1.2) -> float:
    """Edge tension ``T_r(r_m)`` of the state with hole at ``r_h`` (Eq. 9 in region 3).

    Parameters
    ----------
    r_c, r_h : float
        Material radii of the coin's edge and of the hole.
    r_m : float
        Material radius of the held edge.

    Returns
    -------
    float
        ``T_ext`` in T0.
    """
    return _T_ext(r_c, r_h, r_m, math.log)


def _T_ext(r_c, r_h, r_m, log):
    return _edge_tension(*region3_coeffs(r_h, _hole(r_c, r_h, log)), r_m)


def _edge_tension(A3, B3, r_m):
    """``T_r(r_m)`` (Eq. 9, region 3) of ``R3 = A3 r + B3/r``."""
    R_m = A3 * r_m + B3 / r_m
    return 0.5 * (r_m / R_m) * (3.0 * A3 - B3 / (r_m * r_m) - 3.0)


def T_max(r_c: float, r_m: float = 1.2) -> float:
    """Largest edge tension a fold can carry: ``T_ext`` as ``r_h -> r_c`` (``R_h -> 1``).

    Parameters
    ----------
    r_c : float
        Material radius of the coin's edge.
    r_m : float
        Material radius of the held edge.

    Returns
    -------
    float
        ``T_max`` in T0.
    """
    return _edge_tension(*region3_coeffs(r_c, 1.0), r_m)


def rest_hole(r_c: float) -> float:
    """``r_h`` at ``T_ext = 0``: the root of ``R_h(r_c, r_h) = r_h`` in ``(r_c, 1)``."""
    return brent(
        lambda rh: hole_radius(r_c, rh) - rh, r_c * (1 + 1e-15), 1.0, xtol=1e-15, what="rest hole"
    )


def min_fold_slope(r_c: float, r_h: float) -> float:
    """Smallest ``-R'`` over region 2 (must be > 0 for a realizable fold, Sect. 2.1.3).

    ``-R2'(r) = -A2 + B2/r^2 + (3/2) ln r + 3/2`` has its one stationary point at
    ``r^2 = 4 B2 / 3``; the minimum is at an end or there.

    Parameters
    ----------
    r_c, r_h : float
        Material radii of the coin's edge and of the hole.

    Returns
    -------
    float
        The smallest ``-R'`` in region 2 (> 0: realizable).
    """
    A2, B2 = region2_coeffs(r_c, r_h)
    cands = [_fold_slope(A2, B2, r, math.log) for r in (r_c, r_h)]
    if B2 > 0:
        rs = math.sqrt(4.0 * B2 / 3.0)
        if r_c < rs < r_h:
            cands.append(_fold_slope(A2, B2, rs, math.log))
    return min(cands)


def _fold_slope(A2, B2, r, log):
    """``-R2'(r)`` in region 2."""
    return -A2 + B2 / (r * r) + 1.5 * log(r) + 1.5


def profile(r_c: float, r_h: float, r_m: float, n: int):
    """``(r, l1, l2, region)`` on ``n`` points per region (Table 1).

    Parameters
    ----------
    r_c, r_h, r_m : float
        Material radii of the coin's edge, the hole and the held edge.
    n : int
        Points per region.

    Returns
    -------
    tuple of ndarray
        ``(r, l1, l2, region)``.
    """
    import numpy as np

    A2, B2 = region2_coeffs(r_c, r_h)
    R_h = hole_radius(r_c, r_h)
    A3, B3 = region3_coeffs(r_h, R_h)
    r1 = np.linspace(0.0, r_c, n)
    r2 = np.linspace(r_c, r_h, n)
    r3 = np.linspace(r_h, r_m, n)
    R1 = r1 / r_c
    R2 = _R2(A2, B2, r2, np.log)
    R3 = A3 * r3 + B3 / r3
    l1 = np.concatenate([np.full(n, 1.0 / r_c), _fold_slope(A2, B2, r2, np.log), A3 - B3 / r3**2])
    r = np.concatenate([r1, r2, r3])
    R = np.concatenate([R1, R2, R3])
    with np.errstate(divide="ignore", invalid="ignore"):
        l2 = np.where(r > 0, R / np.where(r > 0, r, 1.0), 1.0 / r_c)
    region = np.repeat([1, 2, 3], n)
    return r, l1, l2, region


# ----------------------------------------------------------------------------- arrays
# The same formulas on numpy arrays, element by element (the batch solvers' closed form):
# the private ones above, given numpy's logarithm.


def hole_radius_vec(r_c, r_h):
    """:func:`hole_radius` on arrays (broadcast).

    Parameters
    ----------
    r_c, r_h : ndarray
        Material radii of the coin's edge and of the hole.

    Returns
    -------
    ndarray
        ``R_h`` in coin radii.
    """
    import numpy as np

    return _hole(r_c, r_h, np.log)


def T_bottom_vec(r_c, r_h):
    """:func:`T_bottom` on arrays (T0; <= 0 where the fold is not tensile).

    Parameters
    ----------
    r_c, r_h : ndarray
        Material radii of the coin's edge and of the hole.

    Returns
    -------
    ndarray
    """
    import numpy as np

    return _T_bottom(r_c, r_h, np.log)


def mu_c_vec(r_c, r_h):
    """:func:`mu_c` (Eq. 18) on arrays; ``inf`` where nothing holds the fold.

    Parameters
    ----------
    r_c, r_h : ndarray
        Material radii of the coin's edge and of the hole.

    Returns
    -------
    ndarray
    """
    return capstan.mu_c(T_top(r_c), T_bottom_vec(r_c, r_h))


def T_ext_vec(r_c, r_h, r_m=1.2):
    """:func:`T_ext` (the edge tension of the state with hole ``r_h``, T0) on arrays.

    Parameters
    ----------
    r_c, r_h : ndarray
        Material radii of the coin's edge and of the hole.
    r_m : float
        Material radius of the held edge.

    Returns
    -------
    ndarray
    """
    import numpy as np

    return _T_ext(r_c, r_h, r_m, np.log)


def min_fold_slope_vec(r_c, r_h):
    """:func:`min_fold_slope` on arrays: the smallest ``-R'`` over region 2 (> 0: realizable).

    Parameters
    ----------
    r_c, r_h : ndarray
        Material radii of the coin's edge and of the hole.

    Returns
    -------
    ndarray
    """
    import numpy as np

    A2, B2 = _region2(r_c, r_h, np.log)
    m = np.minimum(_fold_slope(A2, B2, r_c, np.log), _fold_slope(A2, B2, r_h, np.log))
    with np.errstate(invalid="ignore"):
        rs = np.sqrt(np.where(B2 > 0, 4.0 * B2 / 3.0, np.nan))
        inside = (B2 > 0) & (r_c < rs) & (rs < r_h)
        at_rs = _fold_slope(A2, B2, np.where(inside, rs, r_c), np.log)
        return np.where(inside, np.minimum(m, at_rs), m)
