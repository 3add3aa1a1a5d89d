"""The release of each stretch as a function of ``mu_s``: batch solves on a grid, splined.

The dimensionless release tension ``T_release`` (T0), the held edge's deformed radius
``R(r_m)`` (coin radii) and ``mu_rest`` depend only on (material, ``r_c``, ``r_m``,
``mu_s``); ``G``, ``h0`` and the coin only scale them. So each stretch needs one table over
``mu_s``, not one solve per sample:

- **the variable** is ``s = sqrt(mu_s - mu_rest)``: ``mu_c`` rises from ``mu_rest`` with
  zero slope in ``T_ext`` at rest, so ``T_release`` grows like ``s`` near ``mu_rest`` and is
  smooth in ``s`` (not in ``mu_s``); ``s = 0`` is the rest state (``T_release = 0``);
- **the grid**: ``2 N_NODES - 1`` evenly spaced ``s`` over the sampled ``mu_s`` that hold,
  all stretches of a block in one call of the batch solver;
- **the error bound**: a cubic spline (not-a-knot) through every other point is compared
  with the direct solves at the points between; the largest relative difference of
  ``T_release`` and of ``T_release R(r_m)`` is the stretch's bound. Above :data:`TOL` the
  grid is halved (at most :data:`MAX_REFINE` times). The results use the spline through
  every point, whose error is smaller still than the bound (fourth order in the spacing);
- **the model's limit** (a Hookean fold not realizable at release): the edge is bracketed
  by small batches; samples beyond the last realizable point count as not realizable;
- **ejection or not** (:mod:`ctrt_sim.sim.cascade`, the simulator's own rule): at the
  frozen release tension the slip re-sticks or creeps iff some local minimum of
  ``mu_c`` along ``r_c`` (from ``r_c`` to where the fold vanishes) reaches ``mu_k``. The
  scan's states are solved in one batch, each sampled interior minimum is refined by the
  simulator's :func:`~ctrt_sim.sim.cascade.local_minima`, and ``rho = min mu_c / mu_s`` is
  kept at every :data:`EJECT_EVERY`-th grid point: a sample ejects iff
  ``mu_k / mu_s < rho`` (``rho`` linear in ``s`` between those points).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from ..errors import NoEquilibriumError
from ..model.batch import equilibrium_batch, release_tension_batch, rim_radius_batch
from ..model.equilibrium import equilibrium
from ..model.limit_point import peaks_early
from ..sim import cascade
from ..sim.stepper import DR_MERGE

N_NODES = 17  # spline nodes of the first check (the grid has 2 N_NODES - 1 points)
TOL = 1e-4  # relative error allowed in T_release and the pull
MAX_REFINE = 3  # grid halvings at most (then the bound found is reported as it is)
EDGE_ROUNDS, EDGE_POINTS = 3, 8  # bracketing of the model's limit
EJECT_EVERY = 8  # ejection rule kept at every 8th grid point (9 points on the first grid)
BEYOND_PEAK = "the edge tension peaks before the fold vanishes (a limit point): beyond the model"
BEYOND_INWARD = (
    "mu_c at rest is negative (the tension under the coin's edge exceeds the one on top): "
    "beyond what the design covers"
)
BEYOND_FAILED = (
    "the sheet's equations could not be integrated at rest at this stretch (a strongly "
    "softening material at strong stretch): beyond the model"
)
RHO_CAP = 1.0 + 1e-6  # rho above 1: ejects for every mu_k <= mu_s
N_TMAX = 400  # T_max(r_c) tabulated for where the fold vanishes


@dataclass
class Stretch:
    """One stretch's tables (coin radii, T0).

    Attributes
    ----------
    r_c : float
        Material radius on the coin's edge.
    mu_rest : float
        ``mu_c`` at rest (nan when ``locked``): the pocket holds iff ``mu_s >= mu_rest``.
    locked : bool
        Beyond the material's locking stretch (no such sheet), or ``beyond``.
    beyond : str
        Why the model has no answer at this ``r_c`` ("" where it has one): the
        material's edge tension peaks before the fold vanishes (a limit point, see
        :class:`ctrt_sim.LimitPointError`), or ``mu_c`` at rest is negative (the
        tension under the coin's edge above the one on top), which this design does
        not cover, or the rest state could not be integrated. All only for strongly
        softening materials of the user's.
    s, T, R_rim : ndarray
        The grid in ``s = sqrt(mu_s - mu_rest)``, ``T_release`` and ``R(r_m)`` there
        (realizable points only).
    s_limit : float
        Samples with ``s`` above it are not realizable (``inf``: all are).
    err : float
        The interpolation bound (relative), 0 for a single point.
    eject_s, eject_rho : ndarray
        Where the ejection rule is kept, and ``rho = least mu_c / mu_s`` there.
    """

    r_c: float
    mu_rest: float = math.nan
    locked: bool = False
    beyond: str = ""
    s: np.ndarray = field(default_factory=lambda: np.zeros(0))
    T: np.ndarray = field(default_factory=lambda: np.zeros(0))
    R_rim: np.ndarray = field(default_factory=lambda: np.zeros(0))
    rim_rest: float = math.nan
    s_limit: float = math.inf
    err: float = 0.0
    eject_s: np.ndarray = field(default_factory=lambda: np.zeros(0))
    eject_rho: np.ndarray = field(default_factory=lambda: np.zeros(0))

    def spline(self, y):
        """A callable ``y(s)`` through the grid (constant or linear for 1 or 2 points)."""
        if self.s.size == 1:
            return lambda x: np.full(np.shape(x), y[0])
        from scipy.interpolate import CubicSpline

        return CubicSpline(self.s, y)


def _solve(sts, pts, material, r_m, rtol):
    """``T_release`` and ``R(r_m)`` at ``pts`` = [(stretch index, s)], one batch call."""
    if not pts:
        return np.zeros(0), np.zeros(0)
    idx = np.array([i for i, _ in pts])
    s = np.array([x for _, x in pts])
    rc = np.array([sts[i].r_c for i in idx])
    mu = np.array([sts[i].mu_rest for i in idx]) + s**2
    b = release_tension_batch(rc, mu, material=material, r_m=r_m, rtol=rtol)
    T = np.where(b["holds"], b["T_release"], np.nan)
    rim = rim_radius_batch(b["r_h"], b["R_h"], material=material, r_m=r_m, rtol=rtol)
    rest = s == 0.0
    T[rest] = 0.0
    rim[rest] = [sts[i].rim_rest for i in idx[rest]]
    ok = np.isfinite(T) & np.isfinite(rim)
    return np.where(ok, T, np.nan), np.where(ok, rim, np.nan)


def _rests(r_cs, material, r_m, rtol) -> list[Stretch]:
    """Each stretch's rest state (one batch): ``mu_rest`` and ``R(r_m)`` at rest, or locked."""
    r = np.asarray(r_cs, dtype=float)
    peak = peaks_early(material, r, r_m)
    free = material.top_within_limit(r) & ~peak
    mu, rim = np.full(r.size, np.nan), np.full(r.size, np.nan)
    failed = np.zeros(r.size, bool)
    if free.any():
        d = equilibrium_batch(r[free], 0.0, material=material, r_m=r_m, rtol=rtol)
        mu[free] = np.where(d["valid"], d["mu_c"], np.nan)
        failed[free] = d["failed"]
        rim[free] = rim_radius_batch(d["r_h"], d["R_h"], material=material, r_m=r_m, rtol=rtol)
    beyond = np.where(peak, BEYOND_PEAK, np.where(mu < 0, BEYOND_INWARD, ""))
    beyond = np.where(failed, BEYOND_FAILED, beyond).tolist()
    return [
        Stretch(float(x), mu_rest=float(m), rim_rest=float(R), locked=bool(b) or not f, beyond=b)
        for x, m, R, f, b in zip(r, mu, rim, free.tolist(), beyond, strict=True)
    ]


def _check(s, T, R, coarse):
    """The spline through ``coarse`` points against the others: the largest relative
    difference of ``T`` and of ``T R`` (0 when there is nothing to compare)."""
    if coarse.sum() < 2 or (~coarse).sum() == 0:
        return 0.0
    from scipy.interpolate import CubicSpline

    x = s[~coarse]
    f_T = CubicSpline(s[coarse], T[coarse])(x)
    f_P = f_T * CubicSpline(s[coarse], R[coarse])(x)
    T0, P0 = T[~coarse], T[~coarse] * R[~coarse]
    pos = T0 > 0
    if not pos.any():
        return 0.0
    return float(
        max(np.max(np.abs(f_T - T0)[pos] / T0[pos]), np.max(np.abs(f_P - P0)[pos] / P0[pos]))
    )


def _prefix(s, T, R):
    """The realizable prefix of a grid (``T`` finite), and the first point beyond it."""
    bad = ~np.isfinite(T)
    k = int(np.argmax(bad)) if bad.any() else s.size
    return s[:k], T[:k], R[:k], (s[k] if k < s.size else math.inf)


def build_tables(r_cs, mu_lo, mu_hi, material, r_m, rtol) -> list[Stretch]:
    """The tables of the stretches ``r_cs`` over the sampled ``mu_s`` range.

    Parameters
    ----------
    r_cs : sequence of float
        The block's stretches (solved together; a block is fixed by the design alone).
    mu_lo, mu_hi : float
        The least and largest sampled ``mu_s``.
    material : Material
        The sheet.
    r_m, rtol : float
        The held edge (coin radii) and the solves' tolerance.

    Returns
    -------
    list of Stretch
    """
    sts = _rests(r_cs, material, r_m, rtol)
    grids = {}
    for i, st in enumerate(sts):
        if st.locked or st.mu_rest > mu_hi:
            continue
        a, b = math.sqrt(max(mu_lo - st.mu_rest, 0.0)), math.sqrt(mu_hi - st.mu_rest)
        grids[i] = (
            np.array([a]) if b - a <= 1e-12 * max(b, 1.0) else np.linspace(a, b, 2 * N_NODES - 1)
        )
    pts = [(i, x) for i, g in grids.items() for x in g]
    T, R = _solve(sts, pts, material, r_m, rtol)
    data, k = {}, 0
    for i, g in grids.items():
        data[i] = (g, T[k : k + g.size], R[k : k + g.size])
        k += g.size
    _refine(sts, data, material, r_m, rtol)
    _limits(sts, data, material, r_m, rtol)
    _ejection(sts, data, material, r_m, rtol)
    return sts


def _refine(sts, data, material, r_m, rtol):
    """Check each grid against its spline; halve the grids above :data:`TOL`."""
    coarse = {i: np.arange(g[0].size) % 2 == 0 for i, g in data.items()}
    for rnd in range(MAX_REFINE + 1):
        todo = []
        for i, (s, T, R) in data.items():
            ps, pT, pR, _ = _prefix(s, T, R)
            sts[i].err = _check(ps, pT, pR, coarse[i][: ps.size])
            if sts[i].err > TOL and rnd < MAX_REFINE and ps.size >= 3:
                todo.append(i)
        if not todo:
            return
        pts = [(i, x) for i in todo for x in 0.5 * (data[i][0][1:] + data[i][0][:-1])]
        T, R = _solve(sts, pts, material, r_m, rtol)
        k = 0
        for i in todo:
            n = data[i][0].size - 1
            new = ([p[1] for p in pts[k : k + n]], T[k : k + n], R[k : k + n])
            data[i] = tuple(_interleave(a, b) for a, b in zip(data[i], new, strict=True))
            coarse[i] = np.arange(2 * n + 1) % 2 == 0
            k += n


def _interleave(a, b):
    """``a[0], b[0], a[1], b[1], ..., a[-1]`` (a grid and its midpoints)."""
    out = np.empty(len(a) + len(b))
    out[0::2], out[1::2] = a, b
    return out


def _limits(sts, data, material, r_m, rtol):
    """Keep each grid's realizable prefix; where the model's limit cuts it, bracket the
    edge (small batches) and keep its last realizable point."""
    for i, (s, T, R) in data.items():
        ps, pT, pR, beyond = _prefix(s, T, R)
        if math.isfinite(beyond):
            lo = ps[-1] if ps.size else 0.0
            hi = beyond
            for _ in range(EDGE_ROUNDS):
                xs = np.linspace(lo, hi, EDGE_POINTS + 2)[1:-1]
                t, r = _solve(sts, [(i, x) for x in xs], material, r_m, rtol)
                ok = np.isfinite(t)
                if ok.any():
                    j = int(np.flatnonzero(ok)[-1])
                    lo = xs[j]
                    ps, pT, pR = np.append(ps, xs[j]), np.append(pT, t[j]), np.append(pR, r[j])
                hi = xs[int(np.argmax(~ok))] if (~ok).any() else hi
            sts[i].s_limit = float(ps[-1]) if ps.size else -1.0
        sts[i].s, sts[i].T, sts[i].R_rim = ps, pT, pR


def _mu_scalar(T, material, r_m, rtol):
    """``mu_c(r_c)`` at the frozen tension ``T`` (``inf`` where no fold exists)."""

    def mu_of(x):
        try:
            e = equilibrium(x, T, material=material, r_m=r_m, rtol=rtol)
        except NoEquilibriumError:
            return math.inf
        return e.mu_c if e.valid else math.inf

    return mu_of


def _tmax_of(r_lo, material, r_m, rtol):
    """``T_max(r_c)`` on ``[r_lo, 1)`` by interpolation of ``log T_max`` on a fixed grid."""
    r = np.linspace(r_lo, cascade.R_C_MAX, N_TMAX)
    ok = material.top_within_limit(r)
    tm = np.full(r.size, np.nan)
    tm[ok] = equilibrium_batch(r[ok], 0.0, material=material, r_m=r_m, rtol=rtol)["T_max"]
    fin = np.isfinite(tm) & (tm > 0)
    lr, lt = r[fin], np.log(tm[fin])
    return lambda x: float(np.exp(np.interp(x, lr, lt)))


def _scan_nodes(nodes, sts, material, r_m, rtol):
    """``rho`` at each node ``(stretch, s, T, r_end)``: the scans' states in one batch, each
    sampled interior minimum refined by :func:`ctrt_sim.sim.cascade.local_minima`."""
    scans = [
        [x for x, _ in cascade.scan(lambda x: 0.0, sts[i].r_c, r_end)]
        if r_end - sts[i].r_c >= DR_MERGE
        else []  # the fold vanishes under the push: ejection (as in the simulator)
        for i, _, _, r_end in nodes
    ]
    xs = np.array([x for sc in scans for x in sc])
    Ts = np.array([n[2] for n, sc in zip(nodes, scans, strict=True) for _ in sc])
    mus = np.zeros(0)
    if xs.size:
        d = equilibrium_batch(xs, Ts, material=material, r_m=r_m, rtol=rtol)
        mus = np.where(d["valid"] & np.isfinite(d["mu_c"]), d["mu_c"], np.inf)
    out, k = [], 0
    for (i, s, T, _), sc in zip(nodes, scans, strict=True):
        pts = list(zip(sc, mus[k : k + len(sc)].tolist(), strict=True))
        k += len(sc)
        mins = cascade.local_minima(pts, _mu_scalar(T, material, r_m, rtol)) if pts else []
        m = min((fx for j, _, fx in mins if j > 0), default=math.inf)
        mu_s = sts[i].mu_rest + s * s
        out.append(RHO_CAP if m == math.inf or mu_s <= 0 else min(m / mu_s, RHO_CAP))
    return out


def _ejection(sts, data, material, r_m, rtol):
    """``rho = (least mu_c along the slip) / mu_s`` at every :data:`EJECT_EVERY`-th point.

    The two ends of each stretch's tension range are scanned first; where neither has a
    minimum of ``mu_c`` along ``r_c`` the slip feeds itself at every tension between
    (``mu_c`` falls with ``r_c`` only at strong stretch, which a slip leaves) and
    ``rho = RHO_CAP`` there; the other stretches are scanned at every kept point.
    """
    live = [i for i in data if sts[i].s.size]
    if not live:
        return
    tmax = _tmax_of(min(sts[i].r_c for i in live), material, r_m, rtol)
    keep = {}
    for i in live:
        n = sts[i].s.size
        keep[i] = np.unique(np.append(np.arange(0, n, EJECT_EVERY), n - 1))

    def node(i, j):
        T = float(sts[i].T[j])
        return (i, float(sts[i].s[j]), T, cascade.ejection_r_c(T, sts[i].r_c, tmax))

    ends = [node(i, j) for i in live for j in sorted({keep[i][0], keep[i][-1]})]
    rho_ends = _scan_nodes(ends, sts, material, r_m, rtol)
    falls = {n[0] for n, r in zip(ends, rho_ends, strict=True) if r < RHO_CAP}
    inner = [node(i, j) for i in live if i in falls for j in keep[i][1:-1]]
    rho_inner = _scan_nodes(inner, sts, material, r_m, rtol)
    got = {(n[0], n[1]): r for n, r in zip(ends + inner, rho_ends + rho_inner, strict=True)}
    for i in live:
        sts[i].eject_s = sts[i].s[keep[i]]
        sts[i].eject_rho = np.array(
            [got.get((i, float(x)), RHO_CAP) for x in sts[i].eject_s], dtype=float
        )
