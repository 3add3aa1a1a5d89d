"""General hyperelastic shooting in the phase plane of the stretches (any material).

The Euler-Lagrange equation ``d/dr(r s W_1) = W_2`` (stationarity of the sheet
energy ``2 pi h0 integral W(l1, l2) r dr``, paper Eqs. 6, 21) is invariant
under ``r -> c r, R -> c R``. In ``t = ln r`` the stretches ``a = l1 = s R'``
and ``b = l2 = R/r`` obey an *autonomous* system

    da/dt = s [W_2 - s W_1 - W_12 (a - s b)] / W_11,     db/dt = s a - b,

so each region is one trajectory starting on the hole, where the radial
tension vanishes (``W_1(a, b) = 0``, ``a = l1_free(b)``) at hoop stretch
``q = R_h / r_h``:

- Region 2 (``s = -1``) runs inward; ``b`` rises monotonically from ``q`` to
  ``1/r_c`` (where ``R(r_c) = 1``), so ``b`` is the independent variable:
  ``tau = ln(r_h/r)`` and the radial stress ``N = W_1`` ride along as states
  (``dN/dt = -(W_2 + N)`` exactly, which keeps ``N`` accurate near the hole).
  One integration gives ``r_h = r_c exp(tau(1/r_c))`` and ``T_bottom = N / (4 l2)``.
- Region 3 (``s = +1``) runs outward in ``t`` over ``ln(r_m / r_h)``; the end
  gives ``T_ext = W_1 / (4 l2)``.

The right-hand sides are written once (:func:`region2_rates`,
:func:`region3_rates`) and serve the scalar integrations here, the batch
solver and the map. Tensions are ``T_r = W_1/(4 l2)``, ``T_phi = W_2/(4 l1)``
in T0 = 4 G h0. ``mat`` is a :class:`~ctrt_sim.model.materials.Material`.
"""

from __future__ import annotations

import math

from ..errors import BeyondLimitError, FoldLostError, NoEquilibriumError
from . import _dop853

_LIMIT = (
    "a stretch beyond what the material's energy holds (W_11 <= 0: Gent's locking, or an "
    "energy that softens that far) is reached"
)
ATOL_FACTOR = 1e-6  # absolute tolerance of the region integrations, relative to rtol
# A trial stage outside the domain (no fold, past a locking stretch) rejects the step and
# the integrator retries shorter; only a trajectory that itself leaves the domain raises.
REJECT = (FoldLostError, BeyondLimitError)


def region2_rates(W, a, b, N):
    """Region 2 in ``b = l2``: ``(da/db, dtau/db, dN/db)`` with ``W = (W_1, W_2, W_11, W_12)``.

    From the autonomous system with ``s = -1`` divided by ``db/dt = -(a + b)``;
    floats or arrays.

    Parameters
    ----------
    W : tuple
        ``(W_1, W_2, W_11, W_12)`` at ``(a, b)``.
    a, b : float or ndarray
        Radial and hoop stretch.
    N : float or ndarray
        The radial stress ``W_1`` carried along.

    Returns
    -------
    tuple
    """
    W1, W2, W11, W12 = W
    s = a + b
    return (W2 + W1 - W12 * s) / (W11 * s), 1.0 / s, (W2 + N) / s


def region3_rates(W, a, b):
    """Region 3 in ``t = ln r``: ``(da/dt, db/dt)`` with ``W = (W_1, W_2, W_11, W_12)`` (s = +1).

    Parameters
    ----------
    W : tuple
        ``(W_1, W_2, W_11, W_12)`` at ``(a, b)``.
    a, b : float or ndarray
        Radial and hoop stretch.

    Returns
    -------
    tuple
    """
    W1, W2, W11, W12 = W
    return (W2 - W1 - W12 * (a - b)) / W11, a - b


# ----------------------------------------------------------------------------- floats


def _rhs2(mat):
    derivs = mat.derivs

    def f(b, y):
        a, _, N = y
        if not a > 0.0:
            raise FoldLostError("the fold is lost: R' reaches 0 inside region 2")
        W = derivs(a, b)
        if not W[2] > 0.0:
            raise BeyondLimitError(f"region 2: {_LIMIT} at l1 = {a:.4g}, l2 = {b:.4g}")
        return region2_rates(W, a, b, N)

    return f


def _rhs3(mat):
    derivs = mat.derivs

    def f(t, y):
        a, b = y
        if not (a > 0.0 and b > 0.0):
            raise FoldLostError("region 3 reaches zero stretch")
        W = derivs(a, b)
        if not W[2] > 0.0:
            raise BeyondLimitError(f"region 3: {_LIMIT} at l1 = {a:.4g}, l2 = {b:.4g}")
        return region3_rates(W, a, b)

    return f


def hole_state(mat, q: float) -> float:
    """Radial stretch at the hole for hoop stretch ``q`` (zero radial tension).

    Parameters
    ----------
    mat : Material
        The sheet's material.
    q : float
        ``R_h / r_h``.

    Returns
    -------
    float

    Raises
    ------
    FoldLostError
        No tension-free radial stretch exists there.
    """
    a = mat.l1_free(q)
    if not (a > 0.0 and math.isfinite(a)):
        raise FoldLostError(f"no tension-free radial stretch at the hole for R_h/r_h = {q:.6g}")
    return a


def region2(mat, q: float, r_c: float, rtol: float, n_eval: int = 0):
    """Integrate region 2 from the hole (hoop stretch ``q``) to the coin edge.

    Returns ``(a_c, tau_c, N_c, sol)``: radial stretch and ``W_1`` just under the
    coin edge, ``tau_c = ln(r_h / r_c)``; ``sol.ys`` holds ``(a, tau, N)`` at
    ``n_eval`` points evenly spaced in ``b`` when asked.

    Parameters
    ----------
    mat : Material
        The sheet's material.
    q : float
        Hoop stretch at the hole, ``R_h / r_h``.
    r_c : float
        Material radius on the coin's edge.
    rtol : float
        Integrator tolerance.
    n_eval : int
        Output points (0: the end only).
    """
    b_end = 1.0 / r_c
    a0 = hole_state(mat, q)
    t_eval = [q + (b_end - q) * i / (n_eval - 1) for i in range(n_eval)] if n_eval else None
    sol = _dop853.solve(
        _rhs2(mat),
        q,
        b_end,
        (a0, 0.0, 0.0),
        rtol=rtol,
        atol=rtol * ATOL_FACTOR,
        t_eval=t_eval,
        reject=REJECT,
    )
    a_c, tau_c, N_c = sol.y
    return a_c, tau_c, N_c, sol


def region3(mat, q: float, t_end: float, rtol: float, n_eval: int = 0):
    """Integrate region 3 from the hole over ``t_end = ln(r_m / r_h)``.

    Returns ``(a_m, b_m, sol)``; ``sol.ys`` holds ``(a, b)`` at ``n_eval`` points
    evenly spaced in ``t`` when asked.

    Parameters
    ----------
    mat : Material
        The sheet's material.
    q : float
        Hoop stretch at the hole.
    t_end : float
        ``ln(r_m / r_h)``.
    rtol : float
        Integrator tolerance.
    n_eval : int
        Output points (0: the end only).
    """
    a0 = hole_state(mat, q)
    t_eval = [t_end * i / (n_eval - 1) for i in range(n_eval)] if n_eval else None
    sol = _dop853.solve(
        _rhs3(mat),
        0.0,
        t_end,
        (a0, q),
        rtol=rtol,
        atol=rtol * ATOL_FACTOR,
        t_eval=t_eval,
        reject=REJECT,
    )
    a_m, b_m = sol.y
    return a_m, b_m, sol


def T_ext_of(mat, q: float, r_c: float, r_m: float, rtol: float):
    """Edge tension of the state with hole stretch ``q``; returns ``(T_ext, r_h, N_c)``.

    Parameters
    ----------
    mat : Material
        The sheet's material.
    q : float
        Hoop stretch at the hole.
    r_c, r_m : float
        Material radii of the coin's edge and of the held edge.
    rtol : float
        Integrator tolerance.

    Raises
    ------
    NoEquilibriumError
        The hole lies beyond the rim.
    """
    a_c, tau_c, N_c, _ = region2(mat, q, r_c, rtol)
    r_h = r_c * math.exp(tau_c)
    if r_h >= r_m:
        raise NoEquilibriumError(
            f"hole r_h = {r_h:.6g} lies beyond the rim r_m = {r_m:.6g}", key="r_m"
        )
    a_m, b_m, _ = region3(mat, q, math.log(r_m / r_h), rtol)
    return mat.T_radial(a_m, b_m), r_h, N_c


# ----------------------------------------------------------------------------- arrays


def region2_batch(mat, q, L, rtol):
    """Region 2 for arrays of hole stretches ``q`` and ``L = 1/r_c`` at once.

    Integrated on ``s`` in ``[0, 1]`` with ``ln b = ln q + s ln(L/q)`` (``b`` spans
    up to a factor ``1/r_c``). Returns ``(tau_c, N_c)``: ``ln(r_h/r_c)`` and ``W_1``
    under the coin edge, ``nan`` where no fold exists.

    Parameters
    ----------
    mat : Material
        The sheet's material.
    q, L : ndarray
        Hoop stretches at the hole and ``1/r_c``, per element.
    rtol : float
        Integrator tolerance.
    """
    import numpy as np

    a0 = mat.l1_free_vec(q)
    lq = np.log(q)
    derivs = mat.derivs

    def f(s, y, p):
        a, _, N = y
        lq, span = p
        b = np.exp(lq + s * span)
        da, dtau, dN = region2_rates(derivs(a, b), a, b, N)
        g = span * b  # d b / d s
        return (g * da, g * dtau, g * dN)

    zero = np.zeros_like(q)
    a, tau, N = _dop853.solve_batch(
        f, (a0, zero, zero), rtol, ATOL_FACTOR * rtol, params=(lq, np.log(L) - lq)
    )
    bad = ~(a0 > 0) | ~(a > 0)
    return np.where(bad, np.nan, tau), np.where(bad, np.nan, N)


def region3_batch(mat, q, t_end, rtol):
    """Region 3 for arrays of ``q`` over ``t_end = ln(r_m/r_h)``; returns ``(a_m, b_m)``
    at the rim (``t = s t_end``, ``s`` in ``[0, 1]``).

    Parameters
    ----------
    mat : Material
        The sheet's material.
    q, t_end : ndarray
        Hoop stretches at the hole and ``ln(r_m/r_h)``, per element.
    rtol : float
        Integrator tolerance.
    """
    derivs = mat.derivs

    def f(s, y, p):
        a, b = y
        (t_end,) = p
        da, db = region3_rates(derivs(a, b), a, b)
        return (t_end * da, t_end * db)

    return _dop853.solve_batch(
        f, (mat.l1_free_vec(q), q.copy()), rtol, ATOL_FACTOR * rtol, params=(t_end,)
    )
