"""Curves of the model that the figures draw: pure functions of plain numbers and arrays.

Lengths in coin radii, tensions in T0 = 4 G h0, the held edge at ``r_m = 1.2``
unless told. No matplotlib here. States the model does not have (beyond
``T_max``, beyond a material's stretch limit) are left out; states that exist
but are not realizable carry ``valid = False``.
"""

from __future__ import annotations

import contextlib
import itertools
import math

import numpy as np

from .._checks import R_M_DEFAULT
from ..errors import CtrtError, NoEquilibriumError
from ..model._roots import brent
from ..model.batch import equilibrium_batch, fold_family, release_tension_batch
from ..model.catalog import get_material
from ..model.equilibrium import T_max, equilibrium
from .refine import known_values, prefetch, refine, refine_many  # noqa: F401 (refine: re-exported)

# the solver tolerance of the release loci: against 1e-8 they move by at most 1e-4 of
# their range (a tenth of a pixel, the most near their ends), in about a quarter less
# time. (The R_h curves stay at 1e-8: their ends at R_h = 1 need it.)
RTOL = 1e-6


def _tmax_or_nan(r_c, material, r_m):
    try:
        return T_max(float(r_c), material=material, r_m=r_m)
    except CtrtError:
        return math.nan


def fold_end(T_ext, material, r_m=R_M_DEFAULT, lo=0.01, hi=0.999):
    """The ``r_c`` where ``T_max(r_c) = T_ext``: there ``r_h -> r_c`` and ``R_h -> 1``
    (the fold vanishes). ``1.0`` for ``T_ext = 0``; ``nan`` if ``T_ext`` exceeds
    ``T_max`` everywhere in ``[lo, hi]``. ``T_max`` falls with ``r_c``.

    Parameters
    ----------
    T_ext : float
        The edge tension (T0).
    material : str or Material
        The sheet's material.
    r_m : float
        The held edge.
    lo, hi : float
        The range of ``r_c`` searched.

    Returns
    -------
    float
    """
    if T_ext <= 0.0:
        return 1.0
    grid = np.linspace(lo, hi, 40)
    tm = np.array([_tmax_or_nan(x, material, r_m) for x in grid])
    above = np.flatnonzero(np.isfinite(tm) & (tm > T_ext))
    if above.size == 0:
        return math.nan
    i = above[-1]
    if i == grid.size - 1:
        return math.nan  # still holds at hi: the end is beyond the grid
    return brent(
        lambda x: _tmax_or_nan(x, material, r_m) - T_ext,
        grid[i],
        grid[i + 1],
        xtol=1e-12,
        what="fold end",
    )


def rh_vs_rc(material, T_ext, *, r_m=R_M_DEFAULT, n=120, lo=0.01, grid=None):
    """Hole radius ``R_h`` against ``r_c`` at fixed edge tension (batch solver).

    Parameters
    ----------
    material : str or Material
        The sheet's material.
    T_ext : float
        Edge tension, in T0.
    r_m : float
        Material radius of the held edge.
    n, lo : int, float
        Without ``grid``: ``n`` points from ``lo``, crowded towards ``r_c_end``, and
        24 more spaced geometrically near ``lo``.
    grid : array_like, optional
        The ``r_c`` to sample instead (those below ``r_c_end`` are kept).

    Returns
    -------
    dict
        ``T_ext, r_c, R_h, r_c_end``: only valid states, plus a few points right at
        ``r_c_end`` (where ``R_h -> 1``, see :func:`fold_end`). ``r_c_end`` is ``nan``
        when the computed curve does not reach it (the states near the end are not
        realizable, or the end lies beyond the grid).
    """
    return rh_curves(material, [T_ext], r_m=r_m, n=n, lo=lo, grid=grid)[0]


def rh_curves(material, tensions, *, r_m=R_M_DEFAULT, n=120, lo=0.01, grid=None):
    """:func:`rh_vs_rc` for several edge tensions, all states solved in one batch (and
    those already solved for another figure of the same run taken from there).

    Parameters
    ----------
    material : str or Material
        The sheet's material.
    tensions : sequence of float
        The curves' edge tensions (T0).
    r_m, n, lo, grid
        As for :func:`rh_vs_rc`.

    Returns
    -------
    list of dict
        One curve per tension, as :func:`rh_vs_rc`.
    """
    key = _key("rh", material, r_m, n, lo, None if grid is None else np.asarray(grid).tobytes())
    memo = _memo()
    todo = [float(T) for T in dict.fromkeys(tensions) if (key, float(T)) not in memo]
    plans = [_rh_plan(material, T, r_m, n, lo, grid) for T in todo]
    if plans:
        r_c = np.concatenate([p[0] for p in plans])
        T = np.concatenate([np.full(p[0].size, t) for p, t in zip(plans, todo, strict=True)])
        d = equilibrium_batch(r_c, T, material=material, r_m=r_m)
        at = np.cumsum([0] + [p[0].size for p in plans])
        for k, (t, (x, end)) in enumerate(zip(todo, plans, strict=True)):
            sl = slice(at[k], at[k + 1])
            ok = d["valid"][sl] & np.isfinite(d["R_h"][sl])
            if not (ok[-1] and math.isfinite(end)):
                end = math.nan
            curve = dict(T_ext=t, r_c=x[ok], R_h=d["R_h"][sl][ok], r_c_end=end)
            memo[(key, t)] = curve
    return [memo[(key, float(T))] for T in tensions]


def _rh_plan(material, T_ext, r_m, n, lo, grid):
    """The ``r_c`` of one curve of :func:`rh_curves` and the fold's end."""
    if grid is not None:
        lo = float(np.min(grid))
    end = fold_end(T_ext, material, r_m, lo=lo)
    hi = end if math.isfinite(end) else 0.999
    if grid is None:
        s = np.linspace(0.0, 1.0, n + 1)[:-1]
        r_c = lo + (hi - lo) * (1.0 - (1.0 - s) ** 2)  # crowded towards the end
        if 0.3 * hi > lo:  # and geometric near lo, where R_h rises steeply
            r_c = np.unique(np.concatenate([np.geomspace(lo, 0.3 * hi, 24), r_c]))
    else:
        r_c = np.unique(np.asarray(grid, float))
        r_c = r_c[r_c < hi]
    if math.isfinite(end):  # a few points right at the end, where R_h bends up to 1
        r_c = np.concatenate([r_c, end - (end - r_c[-1]) * np.geomspace(0.3, 1e-4, 4)])
    return r_c, end


# curves solved once per run of the figures (see shared_curves); None: not sharing
_SHARED: dict | None = None


def _memo() -> dict:
    """The run's shared curves, or a dict of one call's own."""
    return _SHARED if _SHARED is not None else {}


def _key(kind, material, *args):
    return (kind, repr(get_material(material)), *args)


@contextlib.contextmanager
def shared_curves():
    """Within this block every curve of :func:`rh_curves` and :func:`release_loci` is
    solved once and handed to every figure that asks for it again.

    Returns
    -------
    context manager
    """
    global _SHARED
    outer = _SHARED
    _SHARED = {} if outer is None else outer
    try:
        yield
    finally:
        _SHARED = outer


def _mu_rest(material, r_c, r_m):
    try:
        return equilibrium(float(r_c), 0.0, material=material, r_m=r_m).mu_c
    except CtrtError:
        return math.nan


def _loci_at(material, mus, r_m):
    """``f([x, ...]) -> [([T_release, R_h], ok), ...]`` for :func:`refine_many`: the
    locus of each ``mu`` at its own ``r_c``, all in one batch."""

    def f(xs):
        x = np.concatenate(xs)
        mu = np.concatenate([np.full(v.size, m) for v, m in zip(xs, mus, strict=True)])
        if not x.size:
            return [([v, v], v.astype(bool)) for v in xs]
        d = release_tension_batch(x, mu, material=material, r_m=r_m, rtol=RTOL)
        ok = d["holds"] & np.isfinite(d["R_h"]) & np.isfinite(d["T_release"])
        at = np.cumsum([0] + [v.size for v in xs])
        return [([d["T_release"][a:b], d["R_h"][a:b]], ok[a:b]) for a, b in itertools.pairwise(at)]

    return f


def release_locus(material, mu, *, r_m=R_M_DEFAULT, n=120, lo=0.01, hi=0.99, tol=1.5e-3):
    """Stability limit (paper Fig. 17, dashed): the state with ``mu_c = mu`` for each ``r_c``.

    Parameters
    ----------
    material : str or Material
        The sheet's material.
    mu : float
        The friction coefficient (``mu_c = mu`` on the locus).
    r_m : float
        Material radius of the held edge.
    n, lo, hi : int, float, float
        The starting grid of ``r_c``, refined where the curve bends (:func:`refine`,
        ``tol`` of 0.45 T0 in ``T_release`` and of 1 in ``R_h``).

    Returns
    -------
    dict
        ``mu, r_c, R_h, T_release, ends`` where the pocket holds at rest
        (``mu_c(r_c, T_ext = 0) <= mu``); elsewhere there is no release state. Where
        the locus stops because the rest state itself reaches ``mu_c = mu``, that
        ``r_c`` is found (``ends``) and the locus is closed there at ``T_release = 0``,
        on the ``T_ext = 0`` curve.
    """
    return release_loci(material, [mu], r_m=r_m, n=n, lo=lo, hi=hi, tol=tol)[0]


def release_loci(material, mus, *, r_m=R_M_DEFAULT, n=120, lo=0.01, hi=0.99, tol=1.5e-3):
    """:func:`release_locus` for several ``mu``: every batch (the grid, the points near
    the ends, each round of refinement) solves all loci at once; loci already solved
    for another figure of the same run are taken from there.

    Parameters
    ----------
    material : str or Material
        The sheet's material.
    mus : sequence of float
        The friction coefficients.
    r_m, n, lo, hi, tol
        As for :func:`release_locus`.

    Returns
    -------
    list of dict
        One locus per ``mu``, as :func:`release_locus`.
    """
    key = _key("locus", material, r_m, n, lo, hi, tol)
    memo = _memo()
    todo = [float(m) for m in dict.fromkeys(mus) if (key, float(m)) not in memo]
    if todo:
        r_c = np.linspace(lo, hi, n)
        # beyond a stretch limit the batch cannot integrate
        r_c = r_c[get_material(material).top_within_limit(r_c)]
        d = release_tension_batch(
            np.tile(r_c, len(todo)),
            np.repeat(todo, r_c.size),
            material=material,
            r_m=r_m,
            rtol=RTOL,
        )
        d = {k: v.reshape(len(todo), r_c.size) for k, v in d.items()}
        ok = d["holds"] & np.isfinite(d["R_h"]) & np.isfinite(d["T_release"])
        starts = [
            _locus_start(
                material, m, r_m, r_c, d["T_release"][k], d["R_h"][k], ok[k], d["mu_rest"][k]
            )
            for k, m in enumerate(todo)
        ]
        f = _loci_at(material, todo, r_m)
        # the points near the ends, and the first rounds of refinement of the curves they
        # will be part of, in one solve
        known = [{} for _ in todo]
        guess = [np.concatenate([st[0][0], st[2], st[1]]) for st in starts]
        prefetch(f, [st[2] for st in starts], guess, known)
        extra = [known_values(kn, st[2]) for kn, st in zip(known, starts, strict=True)]
        curves = [_locus_join(material, r_m, st, ex) for st, ex in zip(starts, extra, strict=True)]
        refined = refine_many(curves, f, scales=[0.45, 1.0], tol=tol, known=known)
        for m, st, (x_all, (T_all, R_all)) in zip(todo, starts, refined, strict=True):
            memo[(key, m)] = dict(mu=m, r_c=x_all, R_h=R_all, T_release=T_all, ends=st[1])
    return [memo[(key, float(m))] for m in mus]


def _locus_start(material, mu, r_m, r_c, T, R_h, ok, mu_rest):
    """One locus on the grid: ``(the grid's points, ends, their neighbours)``, the ends
    where the rest state itself reaches ``mu_c = mu`` (Brent on the scalar solver)."""
    f = mu_rest - mu
    ends, extra = [], []
    for i in np.flatnonzero(ok[:-1] != ok[1:]):
        if not (np.isfinite(f[i]) and np.isfinite(f[i + 1]) and f[i] * f[i + 1] < 0):
            continue  # the locus stops for another reason (e.g. not realizable)
        x = brent(
            lambda x: _mu_rest(material, x, r_m) - mu,
            r_c[i],
            r_c[i + 1],
            xtol=1e-10,
            what="locus end",
        )
        ends.append(x)
        inside = r_c[i] if ok[i] else r_c[i + 1]
        extra.append(x + (inside - x) * np.geomspace(0.5, 1e-3, 6))
    pts = (r_c[ok], R_h[ok], T[ok])
    return pts, ends, np.concatenate(extra) if extra else np.array([])


def _locus_join(material, r_m, start, extra):
    """The grid's points, those near the ends and the ends themselves, in order of r_c."""
    (x_all, R_all, T_all), ends, xe = start
    (Te, Re), ke = extra
    if ends:
        x0 = np.array(ends)
        R0 = np.array([equilibrium(x, 0.0, material=material, r_m=r_m).R_h for x in x0])
        x_all = np.concatenate([x_all, xe[ke], x0])
        R_all = np.concatenate([R_all, Re[ke], R0])
        T_all = np.concatenate([T_all, Te[ke], np.zeros(x0.size)])
    order = np.argsort(x_all)
    return x_all[order], [T_all[order], R_all[order]]


def crossings(locus, T_ext):
    """Where the stability limit ``locus`` meets the curve at ``T_ext``: the ``r_c``
    with ``T_release(r_c) = T_ext`` (linear interpolation); ``(r_c, R_h)`` or None.

    Parameters
    ----------
    locus : dict
        From :func:`release_locus`.
    T_ext : float
        The curve's edge tension (T0).

    Returns
    -------
    tuple of float or None
    """
    x, T, R = locus["r_c"], locus["T_release"], locus["R_h"]
    f = T - T_ext
    idx = np.flatnonzero((f[:-1] > 0) & (f[1:] <= 0))
    if idx.size == 0:
        return None
    i = idx[0]
    w = f[i] / (f[i] - f[i + 1])
    return float(x[i] + w * (x[i + 1] - x[i])), float(R[i] + w * (R[i + 1] - R[i]))


def profile_state(material, r_c, T_ext, *, r_m=R_M_DEFAULT, n=160):
    """One equilibrium and its profile over the three regions, as plain arrays.

    Returns ``dict(material, r_c, T_ext, r_h, R_h, mu_c, valid, reason, r, R, T_r,
    T_phi, thickness, region)``, or ``dict(..., valid=False, reason=...)`` without
    arrays when there is no equilibrium (``T_ext > T_max``).

    Parameters
    ----------
    material : str or Material
        The sheet's material.
    r_c, T_ext : float
        The state.
    r_m : float
        The held edge.
    n : int
        Points per region.

    Returns
    -------
    dict
    """
    base = dict(material=str(material), r_c=float(r_c), T_ext=float(T_ext))
    try:
        e = equilibrium(r_c, T_ext, material=material, r_m=r_m)
    except NoEquilibriumError as err:
        return dict(base, valid=False, reason=str(err))
    p = e.profile(n)
    return dict(
        base,
        r_h=e.r_h,
        R_h=e.R_h,
        mu_c=e.mu_c,
        valid=e.valid,
        reason=e.reason,
        r=np.asarray(p.r),
        R=np.asarray(p.R),
        T_r=np.asarray(p.T_r),
        T_phi=np.asarray(p.T_phi),
        thickness=np.asarray(p.thickness),
        region=np.asarray(p.region),
    )


def mu_vs_rh(material, r_c, *, r_m=R_M_DEFAULT, n=160):
    """``mu_c(r_h)`` at fixed ``r_c`` (paper Figs. 12, 16), from ``r_h -> r_c``
    (``T_ext -> T_max``) to the rest hole (``T_ext = 0``).

    Returns ``dict(r_c, r_h, mu_c, valid, r_h_rest, mu_rest)`` ordered by ``r_h``;
    ``valid`` is the model's flag (Hookean: False where the fold has ``R' >= 0``);
    an empty curve when ``r_c`` is beyond the material's limit.

    Parameters
    ----------
    material : str or Material
        The sheet's material.
    r_c : float
        Material radius on the coin's edge.
    r_m : float
        The held edge.
    n : int
        About how many states.

    Returns
    -------
    dict
    """
    empty = dict(r_c=float(r_c), r_h=np.array([]), mu_c=np.array([]), valid=np.array([], bool))
    try:
        f = fold_family(r_c, material=material, r_m=r_m, n=n)
    except CtrtError:
        return dict(empty, r_h_rest=math.nan, mu_rest=math.nan)
    keep = np.isfinite(f["mu_c"]) & np.isfinite(f["r_h"])
    rest = np.flatnonzero(keep & (f["T_ext"] == 0.0))
    return dict(
        r_c=float(r_c),
        r_h=f["r_h"][keep],
        mu_c=f["mu_c"][keep],
        valid=f["valid"][keep],
        r_h_rest=float(f["r_h"][rest[0]]) if rest.size else math.nan,
        mu_rest=float(f["mu_c"][rest[0]]) if rest.size else math.nan,
    )
