"""Capstan friction at the coin's edge and the physical scales (paper Sect. 2.1.2).

The rubber wraps the coin's edge through an angle pi. With ``T_top = T_r(r_c-)``
on top of the coin (region 1) and ``T_bottom = |T_r(r_c+)|`` under it (region 2),
Euler's capstan equation (Eq. 16) says the rubber sticks while
``T_top <= T_bottom exp(pi mu)`` (Eq. 17), i.e. while

    mu_c = (1/pi) ln(T_top / T_bottom) <= mu        (Eqs. 18, 25).

Friction holds either way: where ``T_bottom > T_top`` (``mu_c < 0``, a strongly
softening material of the user's at strong stretch; never a shipped one) the rubber
sticks while ``-mu_c <= mu``, and otherwise slides off the top into the pocket (a
back-slip, ``r_c`` falling, which the simulator follows; :func:`holds_at_rest`).

Tensions are per unit deformed length in ``T0 = 4 G h0``; every formula here
takes floats or numpy arrays.
"""

from __future__ import annotations

import math


def mu_c(T_top, T_bottom):
    """Critical friction coefficient ``(1/pi) ln(T_top/T_bottom)`` (paper Eqs. 18, 25).

    Parameters
    ----------
    T_top, T_bottom : float or ndarray
        Radial tension on top of and under the coin's edge (T0 units, > 0).

    Returns
    -------
    float or ndarray
        ``mu_c``; ``inf`` where ``T_bottom <= 0`` (nothing holds the fold).
    """
    if isinstance(T_bottom, (int, float)) and isinstance(T_top, (int, float)):
        return math.log(T_top / T_bottom) / math.pi if T_bottom > 0 else math.inf
    import numpy as np

    T_top, T_bottom = np.asarray(T_top, dtype=float), np.asarray(T_bottom, dtype=float)
    with np.errstate(divide="ignore", invalid="ignore"):
        return np.where(T_bottom > 0, np.log(T_top / T_bottom) / math.pi, np.inf)


def holds_at_rest(mu_rest, mu_s):
    """Whether friction holds the pocket at rest: ``|mu_c(T_ext = 0)| <= mu_s``.

    ``mu_c`` rises with ``T_ext`` from ``mu_rest`` to ``mu_s`` at the release, so a
    pocket held at rest stays held until then (Eq. 17 each way round the edge).

    Parameters
    ----------
    mu_rest : float or ndarray
        ``mu_c`` at rest.
    mu_s : float or ndarray
        The static friction coefficient.

    Returns
    -------
    bool or ndarray of bool
        False where ``mu_rest`` is ``nan``.
    """
    return abs(mu_rest) <= mu_s


def slip_force(T_top, T_bottom, mu_k):
    """Net pull over the coin's edge while slipping, ``T_top - exp(pi mu_k) T_bottom``
    (T0 units): positive drives ``r_c`` up (the paper's slip), negative holds.

    This is the driving force of the rate-dependent slip law
    ``eta dr_c/dt = T_top - exp(pi mu_k) T_bottom``.

    Parameters
    ----------
    T_top, T_bottom : float
        Radial tension on top of and under the coin's edge (T0).
    mu_k : float
        Kinetic friction coefficient.

    Returns
    -------
    float
        The net pull over the edge (T0).
    """
    return T_top - math.exp(math.pi * mu_k) * T_bottom


def top_tension(mat, r_c):
    """``T_r`` on top of the coin, region 1 (uniform stretch ``1/r_c``), in T0.

    Hookean: ``(3/2)(1 - r_c)`` (Eq. 14); neo-Hookean: ``(1 - r_c^6)/4``.
    ``T_r = W_1(l1, l2) / (4 l2)`` with ``l1 = l2 = 1/r_c``.

    Parameters
    ----------
    mat : Material
        The sheet's strain energy.
    r_c : float or ndarray
        Material radius on the coin's edge.

    Returns
    -------
    float or ndarray
        ``T_top`` in T0.
    """
    L = 1.0 / r_c
    return mat.T_radial(L, L)


def T0_N_per_m(shear_modulus_MPa: float, thickness_mm: float) -> float:
    """The tension unit ``T0 = 4 G h0`` in N/m, from G in MPa and h0 in mm.

    Parameters
    ----------
    shear_modulus_MPa : float
        Small-strain shear modulus G (MPa).
    thickness_mm : float
        Unstretched sheet thickness h0 (mm).

    Returns
    -------
    float
        ``T0`` in N/m.
    """
    return 4.0 * shear_modulus_MPa * 1e6 * thickness_mm * 1e-3


def edge_force_N(T_ext, T0_per_m, R_rim, coin_radius_mm):
    """Total radial pull on the held edge, ``T_ext T0 2 pi R(r_m) R_c``, in N.

    ``T_ext`` in T0, ``T0_per_m`` in N/m, ``R_rim = R(r_m)`` in coin radii (the
    deformed radius of the held edge), ``coin_radius_mm`` in mm.

    Parameters
    ----------
    T_ext : float or ndarray
        Edge tension (T0).
    T0_per_m : float
        The tension unit in N/m.
    R_rim : float or ndarray
        Deformed radius of the held edge (coin radii).
    coin_radius_mm : float
        The coin's radius (mm).

    Returns
    -------
    float or ndarray
        The pull in N.
    """
    return T_ext * T0_per_m * 2.0 * math.pi * R_rim * coin_radius_mm * 1e-3
