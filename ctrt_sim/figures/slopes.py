"""The sign of ``d mu_c / d r_c`` at fixed ``T_ext``, and where it changes (the runaway
figure's numerics; no matplotlib).

``mu_c`` on a grid of ``r_c`` by tension levels (one batch) brackets the boundary
``r_b(T)`` where ``d mu_c/d r_c = 0``; each root is then found by Brent on a central
difference of scalar solves. The folds that exist in the model but are not realizable
(the validity flag False: Hookean, ``R' >= 0``, paper Sect. 2.1.3) are bounded by a
bisection on the flag. Lengths in coin radii, tensions in T0.
"""

from __future__ import annotations

import numpy as np

from .._checks import R_M_DEFAULT
from ..errors import CtrtError, SolverError
from ..model._roots import brent
from ..model.batch import equilibrium_batch
from ..model.catalog import get_material
from ..model.equilibrium import equilibrium

H = 5e-4  # central-difference step of the slope d mu_c/d r_c (coin radii)
RTOL = 1e-8  # solver tolerance of those solves (their noise in the slope: ~2e-5)
MAP_RTOL = 1e-6  # of the grid that brackets the roots (its slope only brackets them)
NARROW = 0.1  # half-width of the first bracket round a root (fraction of a grid cell)
XTOL = 1e-6  # resolution of a root in r_c (coin radii)
NEAR = 1e-3  # "near T_max": T_ext = (1 - NEAR) T_max
PROBE_RTOL = 1e-5  # tolerance of the states that only probe the validity flag
PROBES = 8  # points closing in on the fold's end, where a falling interval meets it
BISECT = 24  # bisection steps of a validity boundary (resolution: bracket / 2^24, 6e-8)


def mu_slope(mat, r_c: float, T: float, r_m: float = R_M_DEFAULT) -> float:
    """``d mu_c/d r_c`` at fixed ``T_ext`` by a central difference of two scalar solves.

    Parameters
    ----------
    mat : Material
        The sheet.
    r_c, T, r_m : float
        The state: material radius, edge tension (T0), held edge.

    Returns
    -------
    float
        The slope, per coin radius.
    """

    def mu(r):
        return equilibrium(r, T, material=mat, r_m=r_m, rtol=RTOL).mu_c

    return (mu(r_c + H) - mu(r_c - H)) / (2 * H)


def boundary_root(mat, T: float, lo: float, hi: float, r_m: float = R_M_DEFAULT) -> float:
    """``r_c`` in ``[lo, hi]`` where ``d mu_c/d r_c = 0`` at ``T_ext = T`` (Brent).

    Parameters
    ----------
    mat : Material
        The sheet.
    T, lo, hi, r_m : float
        The edge tension (T0), a bracket in ``r_c`` where the slope changes sign, the
        held edge.

    Returns
    -------
    float
        The boundary ``r_b(T)`` (coin radii), to :data:`XTOL`.

    Raises
    ------
    SolverError
        The slope does not change sign over the bracket.
    """
    return brent(
        lambda r: mu_slope(mat, r, T, r_m), lo, hi, xtol=XTOL, what=f"r_b at T_ext = {T:g}"
    )


def slope_map(model, params, r_c, T, r_m=R_M_DEFAULT, tmax=None):
    """``mu_c`` and ``d mu_c/d r_c`` at fixed ``T_ext`` on a grid of ``r_c`` by tension levels.

    All states with ``T_ext < T_max(r_c)`` in one batch at :data:`MAP_RTOL`; the slope is
    the grid's (``numpy.gradient`` along ``r_c``): it brackets the roots (at :data:`RTOL`).

    Parameters
    ----------
    model, params : str, dict
        A catalogue name and its parameters.
    r_c, T : ndarray
        Material radii (columns, coin radii) and tension levels (rows, T0).
    r_m : float
        The held edge.
    tmax : ndarray, optional
        ``T_max`` on ``r_c``, when known.

    Returns
    -------
    dict
        ``T, mu_c, slope, valid, T_max``: ``T`` the grid's tensions, ``mu_c`` and
        ``slope`` ``nan`` where no realizable fold exists, ``valid`` False there,
        ``T_max`` per column (``nan`` beyond the material's limit).
    """
    mat = get_material(model, **params)
    tmax = t_max_of(mat, r_c, r_m) if tmax is None else tmax
    mu, valid, _ = map_states(mat, r_c, T, tmax, r_m)
    return with_slope(mu, valid, r_c, T, tmax)


def map_states(mat, r_c, T, tmax, r_m, probe=None):
    """``mu_c`` and the validity flag on the grid ``r_c`` by ``T`` (see :func:`slope_map`),
    and the flag of the states ``probe`` solved in the same batch (a batch costs about
    the same for a few more states).

    Parameters
    ----------
    mat : Material
        The sheet.
    r_c, T, tmax : ndarray
        The grid's columns (coin radii), its tension levels (T0) and ``T_max`` per column.
    r_m : float
        The held edge.
    probe : tuple of ndarray, optional
        ``(r_c, T_ext)`` of further states whose flag is wanted.

    Returns
    -------
    tuple
        ``(mu_c, valid, probe_valid)``: the grid's (levels by columns; ``nan`` and False
        where no realizable fold exists) and the probes' flags.
    """
    R, TT = np.meshgrid(r_c, T)
    live = TT < tmax[None, :]  # False where T_max is nan
    mu = np.full(R.shape, np.nan)
    valid = np.zeros(R.shape, bool)
    pr, pt = (np.empty(0), np.empty(0)) if probe is None else probe
    if live.any() or pr.size:
        rc, t = np.r_[R[live], pr], np.r_[TT[live], pt]
        d = equilibrium_batch(rc, t, material=mat, r_m=r_m, rtol=MAP_RTOL)
        n = int(live.sum())
        mu[live] = np.where(d["valid"][:n], d["mu_c"][:n], np.nan)
        valid[live] = d["valid"][:n]
        return mu, valid, d["valid"][n:]
    return mu, valid, np.zeros(0, bool)


def with_slope(mu, valid, r_c, T, tmax):
    """The dict of :func:`slope_map` from the grid's ``mu_c`` and validity flag.

    Parameters
    ----------
    mu, valid : ndarray
        As :func:`map_states` returns them.
    r_c, T, tmax : ndarray
        The grid's columns, its tension levels and ``T_max`` per column.

    Returns
    -------
    dict
    """
    with np.errstate(invalid="ignore"):
        slope = np.gradient(mu, r_c, axis=1)
    return dict(T=np.meshgrid(r_c, T)[1], mu_c=mu, slope=slope, valid=valid, T_max=tmax)


def t_max_of(mat, r_c, r_m):
    """``T_max`` per ``r_c`` (``nan`` beyond the material's limit), in T0.

    Parameters
    ----------
    mat : Material
        The sheet.
    r_c : ndarray
        Material radii (coin radii).
    r_m : float
        The held edge.

    Returns
    -------
    ndarray
    """
    tmax = np.full(len(r_c), np.nan)
    ok = mat.top_within_limit(r_c)
    if ok.any():
        tmax[ok] = equilibrium_batch(r_c[ok], 0.0, material=mat, r_m=r_m)["T_max"]
    return tmax


def _valid(mat, r_c, T, r_m, rtol=1e-8):
    """The model's validity flag of the states ``(r_c, T)`` (arrays)."""
    return equilibrium_batch(r_c, T, material=mat, r_m=r_m, rtol=rtol)["valid"]


def _root(mat, T, r_c, slope, a, r_m):
    """The boundary in the grid cell ``[r_c[a], r_c[a + 1]]``: first in a narrow bracket
    round the grid slope's linear root (few solves), else in the cell, else in the cell
    widened by a point each side (a root near a grid point). Bracket ends stay ``H``
    inside the grid (Gent: beyond locking)."""
    n, b = len(r_c), a + 1
    guess = r_c[a] - slope[a] * (r_c[b] - r_c[a]) / (slope[b] - slope[a])
    w = NARROW * (r_c[b] - r_c[a])
    for lo, hi in (
        (guess - w, guess + w),
        (r_c[a], r_c[b]),
        (r_c[max(a - 1, 0)], r_c[min(b + 1, n - 1)]),
    ):
        lo, hi = max(lo, r_c[0] + H), min(hi, r_c[-1] - H)
        try:
            return boundary_root(mat, T, lo, hi, r_m)
        except SolverError:
            last = (lo, hi)
    raise SolverError(f"r_b at T_ext = {T:g}: no sign change on [{last[0]:.6g}, {last[1]:.6g}]")


def _falling(mat, T, r_c, slope, tmax, r_m):
    """The interval of ``r_c`` where ``mu_c`` falls at tension ``T``: ``(lo, hi, hi_is_root)``
    or None. An end is a root of the slope, or the fold's edge: its first grid point on
    the left, and past its end on the right (the drawing clips at ``T_max``)."""
    fin = np.flatnonzero(np.isfinite(slope))
    neg = fin[slope[fin] < 0]
    if not neg.size:
        return None
    i, j = neg[0], neg[-1]
    if np.any(slope[i : j + 1] >= 0) or not np.all(np.isfinite(slope[i : j + 1])):
        raise SolverError(
            f"runaway figure: mu_c falls on more than one interval of r_c at T_ext = {T:g}"
        )
    lo = r_c[i] if i == fin[0] else _root(mat, T, r_c, slope, i - 1, r_m)
    if j < fin[-1]:
        return lo, _root(mat, T, r_c, slope, j, r_m), True
    return (lo, *_toward_fold_end(mat, T, r_c, tmax, j, r_m))


def _toward_fold_end(mat, T, r_c, tmax, j, r_m):
    """The right end of a falling interval that reaches the grid's last slope, ``r_c[j]``:
    a root between it and the fold's end (probed at points closing in on the end, where
    the slope of a decreasing ``T_max`` turns steeply positive), or past the end
    (``(r, False)``; the drawing clips at ``T_max``)."""
    m = np.flatnonzero(T < tmax)[-1]  # the last column in the fold
    past = r_c[min(m + 1, len(r_c) - 1)]
    if m + 1 >= len(r_c) or not np.isfinite(tmax[m + 1]):
        return past, False
    r_e = r_c[m] + (tmax[m] - T) / (tmax[m] - tmax[m + 1]) * (r_c[m + 1] - r_c[m])
    a = max(r_c[j], r_c[0] + H)  # the slope's solves stay on the grid (Gent: locking)
    for k in range(1, PROBES + 1):
        r = r_c[j] + (r_e - r_c[j]) * (1 - 0.5**k)
        try:
            if mu_slope(mat, r, T, r_m) > 0:
                return boundary_root(mat, T, a, r, r_m), True
        except CtrtError:  # past the fold's end
            break
        a = r
    return past, False


def falling_region(mat, r_c, levels, slope, tmax, r_m=R_M_DEFAULT):
    """Where ``mu_c`` falls with ``r_c`` at fixed ``T_ext``, level by level, its ends roots
    of the slope (or the fold's edges). One level past the last, the boundary is continued
    through its last two roots (the drawing clips it at ``T_max``).

    Parameters
    ----------
    mat : Material
        The sheet.
    r_c, levels, slope, tmax : ndarray
        The grid (coin radii), its tension levels (T0), its slope (levels by ``r_c``,
        ``nan`` outside the realizable folds) and ``T_max`` on it.
    r_m : float
        The held edge.

    Returns
    -------
    dict
        ``T, lo, hi, boundary`` per level (``nan`` where ``mu_c`` nowhere falls;
        ``boundary`` is ``hi`` where that is a root) and ``extrapolated`` (the index of
        the continued level, or None).
    """
    n = len(levels)
    lo, hi, b = np.full(n, np.nan), np.full(n, np.nan), np.full(n, np.nan)
    for k, T in enumerate(levels):
        f = _falling(mat, float(T), r_c, slope[k], tmax, r_m)
        if f is not None:
            lo[k], hi[k] = f[:2]
            b[k] = hi[k] if f[2] else np.nan
    ext = None
    roots = np.flatnonzero(np.isfinite(b))
    if roots.size >= 2 and roots[-1] + 1 < n and np.isnan(lo[roots[-1] + 1]):
        k = roots[-1]
        if roots[-2] == k - 1:
            ext = k + 1
            lo[ext] = lo[k]
            hi[ext] = b[ext] = max(lo[k], 2 * b[k] - b[k - 1])
    return dict(T=np.asarray(levels, float), lo=lo, hi=hi, boundary=b, extrapolated=ext)


def _bisect(good, lo, hi, steps=BISECT):
    """Vectorised bisection: ``good(lo)`` True, ``good(hi)`` False; returns ``hi``."""
    for _ in range(steps):
        mid = 0.5 * (lo + hi)
        g = good(mid)
        lo, hi = np.where(g, mid, lo), np.where(g, hi, mid)
    return hi


def unrealizable(mat, r_c, tmax, r_m=R_M_DEFAULT, near_valid=None):
    """The folds that exist in the model but are not realizable (the validity flag
    False: Hookean, ``R' >= 0`` in the fold), as a region under ``T_max``.

    Found where the state at ``(1 - NEAR) T_max`` is not valid; per column the lowest
    such tension is a bisection on the flag, and the region's end along ``r_c`` (where
    it meets ``T_max``) a bisection between the last such column and the next.

    Parameters
    ----------
    mat : Material
        The sheet.
    r_c, tmax : ndarray
        The grid (coin radii) and ``T_max`` on it (T0, ``nan`` beyond the limit).
    r_m : float
        The held edge.
    near_valid : ndarray of bool, optional
        The flag of the states at ``(1 - NEAR) T_max`` of the columns where ``T_max`` is
        finite, when already solved (:func:`_panel_data` solves them with its map).

    Returns
    -------
    dict or None
        ``r, T_lo, T_hi`` per column, ``r_end, T_end`` (the closing point), or None
        where every fold is realizable.
    """
    fin = np.flatnonzero(np.isfinite(tmax))
    bad = np.zeros(len(r_c), bool)  # a loose tolerance: only the flag is wanted
    if near_valid is None:
        near_valid = _valid(mat, r_c[fin], tmax[fin] * (1 - NEAR), r_m, rtol=PROBE_RTOL)
    bad[fin] = ~near_valid
    if not bad.any():
        return None
    cols = np.flatnonzero(bad)
    if np.any(np.diff(cols) != 1) or cols[-1] + 1 >= len(r_c):
        raise SolverError("runaway figure: the folds that are not realizable are not one region")
    rc, top = r_c[cols], tmax[cols] * (1 - NEAR)
    lo = np.where(_valid(mat, rc, 0.0, r_m), 0.0, top)
    t_lo = _bisect(lambda T: _valid(mat, rc, T, r_m), lo, np.maximum(top, lo))

    def near_ok(r):
        return _valid(mat, r, t_max_of(mat, r, r_m) * (1 - NEAR), r_m)

    r_end = float(_bisect(near_ok, np.array([r_c[cols[-1] + 1]]), np.array([rc[-1]]))[0])
    t_end = float(t_max_of(mat, np.array([r_end]), r_m)[0])
    return dict(r=rc, T_lo=t_lo, T_hi=tmax[cols], r_end=r_end, T_end=t_end)
