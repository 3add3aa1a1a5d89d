"""Many equilibria at once: arrays of ``(r_c, T_ext)`` or ``(r_c, mu_s)`` solved together.

For figures, sweeps, maps and the stick phase of a push. Same physics as the
scalar functions of :mod:`ctrt_sim.model.equilibrium`, dispatched the same way
(the material's solver); shooting states are integrated as numpy arrays with
one shared step (:mod:`ctrt_sim.model._general_batch`). Units: coin radii and
T0 = 4 G h0.
"""

from __future__ import annotations

import numpy as np

from .._checks import check_r_m, check_rtol
from ..errors import InputError, SolverError
from ._split import solve_in_parts
from .catalog import get_material
from .equilibrium import HINT, solver_for


def _solve(call, mat, rc):
    """``call()``; a :class:`SolverError` of the shared-step integrator (one element can
    stop the whole batch) says for which ``r_c`` and material, and what may help."""
    try:
        return call()
    except SolverError as e:
        lo, hi = float(np.min(rc)), float(np.max(rc))
        where = f"r_c = {lo:g}" if lo == hi else f"r_c in [{lo:g}, {hi:g}]"
        raise SolverError(f"{where}, {mat!r}: {e}; {HINT}", key="r_c") from None


def _inputs(material, r_m, rtol, r_c, x, name):
    """Check and flatten batch arguments: ``r_c`` in (0, 1), ``x`` finite and >= 0."""
    mat = get_material(material)
    rtol = check_rtol(rtol)
    rc, xs = np.broadcast_arrays(np.asarray(r_c, dtype=float), np.asarray(x, dtype=float))
    shape = rc.shape
    rc, xs = rc.ravel().copy(), xs.ravel().copy()
    if not np.all((rc > 0) & (rc < 1)):
        raise InputError("r_c: every value must be in (0, 1)", key="r_c")
    if not np.all(np.isfinite(xs) & (xs >= 0)):
        raise InputError(f"{name}: every value must be finite and >= 0", key=name)
    r_m = check_r_m(r_m, float(rc.max()) if rc.size else 0.0)
    return mat, r_m, rtol, rc, xs, shape


def equilibrium_batch(r_c, T_ext, *, material="neo-hookean", r_m: float = 1.2, rtol: float = 1e-8):
    """Solve many states at once; ``r_c`` and ``T_ext`` broadcast against each other.

    Parameters
    ----------
    r_c : array_like
        Material radii on the coin's edge, each in ``(0, 1)``.
    T_ext : array_like
        Edge tensions in T0, each ``>= 0``.
    material, r_m, rtol
        As for :func:`ctrt_sim.equilibrium` (``r_m`` beyond every ``r_c``).

    Returns
    -------
    dict of ndarray
        ``r_c, T_ext, r_h, R_h, T_top, T_bottom, mu_c, T_max``, ``valid``
        (False, with ``nan`` values, where ``T_ext >= T_max``, no realizable
        fold exists or the stretch is beyond the material's limit) and ``failed``
        (True, with ``valid`` False and ``nan`` values, where the solver could not
        integrate the sheet: the rest of the batch is still solved), in the
        broadcast shape. Where the material's edge tension peaks before the fold
        vanishes (a limit point, :class:`ctrt_sim.LimitPointError`) ``T_max`` is
        ``nan``, and only states below the fold end's tension are solved.

    Raises
    ------
    InputError
        An argument out of range.

    Examples
    --------
    >>> import ctrt_sim as cs
    >>> b = cs.equilibrium_batch([0.3, 0.4, 0.5], [0.05, 0.1, 0.1])  # r_c, T_ext (T0)
    >>> print(b["mu_c"].round(4))
    [0.2149 0.4162 0.6793]
    """
    mat, r_m, rtol, rc, T, shape = _inputs(material, r_m, rtol, r_c, T_ext, "T_ext")
    solver = solver_for(mat)
    nan = np.full(rc.shape, np.nan)
    empty = {k: nan.copy() for k in ("r_h", "R_h", "T_top", "T_bottom", "mu_c", "T_max")}
    empty.update(r_c=rc.copy(), T_ext=T.copy(), valid=np.zeros(rc.shape, bool))
    out = solve_in_parts(lambda i: solver.batch_equilibrium(mat, rc[i], T[i], r_m, rtol), rc, empty)
    return {k: v.reshape(shape) for k, v in out.items()}


def release_tension_batch(
    r_c, mu_s, *, material="neo-hookean", r_m: float = 1.2, rtol: float = 1e-8
):
    """Release tensions for many ``(r_c, mu_s)`` at once (broadcast).

    See :func:`ctrt_sim.release_tension`. ``mu_c`` depends on region 2 alone, so
    the shooting form finds ``mu_c = mu_s`` with region-2 integrations only.

    Parameters
    ----------
    r_c : array_like
        Material radii on the coin's edge, each in ``(0, 1)``.
    mu_s : array_like
        Static friction coefficients, each ``>= 0``.
    material, r_m, rtol
        As for :func:`ctrt_sim.equilibrium`.

    Returns
    -------
    dict of ndarray
        ``r_c, mu_s, T_release, mu_rest, holds, r_h, R_h, failed``: ``failed`` is True
        (``holds`` False, ``nan`` values) where the solver could not integrate the
        sheet, the rest of the batch solved still; ``holds`` is False
        where the pocket cannot hold at rest (``T_release = nan``), and with
        ``mu_rest = nan`` where the model does not describe the material at that
        ``r_c`` (beyond its limit, or a limit point); Hookean states
        that hold at rest but are not realizable at release have ``T_release = nan``.

    Raises
    ------
    InputError
        An argument out of range.

    Examples
    --------
    >>> import ctrt_sim as cs
    >>> r = cs.release_tension_batch([0.3, 0.4], [0.6, 0.6])  # r_c, mu_s
    >>> print(r["T_release"].round(4), r["holds"])
    [0.1934 0.1418] [ True  True]
    """
    mat, r_m, rtol, rc, mu, shape = _inputs(material, r_m, rtol, r_c, mu_s, "mu_s")
    solver = solver_for(mat)
    nan = np.full(rc.shape, np.nan)
    empty = {k: nan.copy() for k in ("T_release", "mu_rest", "r_h", "R_h")}
    empty.update(r_c=rc.copy(), mu_s=mu.copy(), holds=np.zeros(rc.shape, bool))
    out = solve_in_parts(lambda i: solver.batch_release(mat, rc[i], mu[i], r_m, rtol), rc, empty)
    return {k: v.reshape(shape) for k, v in out.items()}


def rim_radius_batch(r_h, R_h, *, material="neo-hookean", r_m: float = 1.2, rtol: float = 1e-8):
    """Deformed radius ``R(r_m)`` of the held edge for states with hole ``(r_h, R_h)``.

    Region 3 integrated from the hole for all states at once; ``nan`` stays ``nan``.

    Returns
    -------
    ndarray
        ``R(r_m)`` in coin radii, in the shape of ``r_h``.

    Parameters
    ----------
    r_h, R_h : array_like
        Material and deformed hole radii of the states (coin radii).
    material, r_m, rtol
        As for :func:`ctrt_sim.equilibrium`.
    """
    mat = get_material(material)
    r_h = np.asarray(r_h, dtype=float)
    R_h = np.asarray(R_h, dtype=float)
    out = np.full(r_h.shape, np.nan)
    ok = np.isfinite(r_h) & np.isfinite(R_h) & (r_h > 0) & (r_h < r_m)
    if ok.any():
        out[ok] = solver_for(mat).batch_rim_radius(mat, r_h[ok], R_h[ok], r_m, check_rtol(rtol))
    return out


def fold_family(
    r_c: float, *, material="neo-hookean", r_m: float = 1.2, n: int = 120, rtol: float = 1e-8
):
    """Every fold at fixed ``r_c``, from rest (``T_ext = 0``) to ``T_max`` (``r_h -> r_c``).

    The curves of paper Figs. 12 and 16 (``mu_c`` against ``r_h``).

    Parameters
    ----------
    r_c : float
        Material radius on the coin's edge, in ``(0, 1)``.
    material, r_m, rtol
        As for :func:`ctrt_sim.equilibrium`.
    n : int
        About how many states.

    Returns
    -------
    dict of ndarray
        ``r_h, R_h, mu_c, T_ext, valid`` on about ``n`` states ordered by ``r_h``;
        ``valid`` is the model's flag (Hookean: False where ``R' >= 0`` in region 2).
        For a material whose edge tension peaks before the fold's end (a limit
        point, which the solvers refuse), ``T_ext`` here shows the peak.

    Examples
    --------
    >>> import ctrt_sim as cs
    >>> f = cs.fold_family(0.4)
    >>> sorted(f)
    ['R_h', 'T_ext', 'mu_c', 'r_h', 'valid']
    >>> round(float(f["T_ext"].min()), 4), round(float(f["T_ext"].max()), 4)  # rest to T_max
    (0.0, 0.1772)
    """
    from .equilibrium import _common

    r_c, r_m, rtol, mat, solver = _common(r_c, r_m, rtol, material)
    return _solve(lambda: solver.fold_family(mat, r_c, r_m, int(n), rtol), mat, r_c)
