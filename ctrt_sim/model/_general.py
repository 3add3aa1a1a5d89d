"""Any hyperelastic sheet by phase-plane shooting: the ``"shooting"`` solver.

Each region is one trajectory from the hole (see :mod:`ctrt_sim.model.shooting`),
so a state is fixed by the hole's hoop stretch ``q = R_h / r_h`` in
``[1, 1/r_c]`` (``q = 1``: rest, ``T_ext = 0``; ``q = 1/r_c``: ``T_max``, the fold
vanishes). ``(r_c, T_ext)`` is a one-dimensional root in ``q``
(:mod:`ctrt_sim.model._qroot`);
the release state ``mu_c = mu_s`` needs region 2 alone. Every root finder keeps
what it integrated at its last iterate, so the returned state costs no extra
integration. ``T_max(r_c)`` (a pure function) is cached per material, ``r_c``,
``r_m`` and tolerance. A solve given a ``warm`` store (a dict owned by the caller,
e.g. one simulation's :class:`~ctrt_sim.sim._sheet.Sheet`) starts from what the
previous solves on the same curve left (:class:`~ctrt_sim.model._qroot.Curve`):
one integration of each region per step is typical. Nothing that can change a
result is kept by the process: two runs in one process give identical numbers.
Arrays of states go to :mod:`ctrt_sim.model._general_batch`.
"""

from __future__ import annotations

import functools
import math

from ..errors import (
    CannotHoldError,
    InputError,
    NoEquilibriumError,
    NotRealizableError,
    SolverError,
)
from . import _general_batch as gb
from . import shooting as sh
from ._qroot import Curve, QRoot
from ._roots import brent
from .capstan import holds_at_rest, top_tension
from .capstan import mu_c as capstan_mu_c
from .limit_point import MatKey
from .limit_point import clear_cache as clear_limit_points
from .material import radial_tension
from .state import make_state

INT_RTOL_FACTOR = 0.3  # integrate a little tighter than asked, so the result meets rtol
T_MAX_COARSE = 1e-4  # T_max to this tolerance is enough unless T_ext is close to it
NEAR_T_MAX = 1e-3  # ... closer than this fraction of T_max: T_max at full accuracy
TMAX_CACHE = 4096  # T_max values kept (per material, r_c, r_m, tolerance)
# Near T_max, mu_c ~ -ln(1/r_c - q)/pi amplifies an error in q by about
# T_max / (T_max - T_ext): the integrations are that much tighter there.
TIGHTEN_GAIN, TIGHTEN_FLOOR = 3.0, 1e-4


def int_rtol(rtol):
    """Integrator tolerance that keeps the achieved error within ``rtol``."""
    return INT_RTOL_FACTOR * rtol


@functools.lru_cache(maxsize=TMAX_CACHE)
def _tmax_cached(key: MatKey, r_c: float, r_m: float, irt: float) -> float:
    """``T_max``: region 3 from the vanishing fold (``q = 1/r_c`` at ``r_h = r_c``)."""
    L = 1.0 / r_c
    a_m, b_m, _ = sh.region3(key.mat, L, math.log(r_m / r_c), irt)
    return key.mat.T_radial(a_m, b_m)


CURVES_KEPT = 256  # curves a warm store keeps (it is emptied when full)


def clear_caches() -> None:
    """Forget the cached ``T_max`` values (so that the next solve costs what a single
    call costs; for benchmarks). Warm stores belong to their callers."""
    _tmax_cached.cache_clear()
    clear_limit_points()


class Shooting:
    """Solver for any :class:`~ctrt_sim.model.materials.Material` by shooting."""

    name = "shooting"

    # -- states ---------------------------------------------------------------------------
    def state(self, mat, r_c, q, r_m, rtol, r_h=None, T_ext=None, pre=None):
        """The state with hole stretch ``q``; ``pre = (r_h, N_c)`` reuses a region-2 solve."""
        irt = int_rtol(rtol)
        L = 1.0 / r_c
        if pre is not None:
            r_h, N_c = pre
        else:
            _, tau_c, N_c, _ = sh.region2(mat, q, r_c, irt)
            if r_h is None:
                r_h = r_c * math.exp(tau_c)
        if T_ext is None:
            if r_h >= r_m:
                raise NoEquilibriumError(
                    f"hole r_h = {r_h:.6g} lies beyond the rim r_m = {r_m:g}", key="r_m"
                )
            a_m, b_m, _ = sh.region3(mat, q, math.log(r_m / r_h), irt)
            T_ext = mat.T_radial(a_m, b_m)
        return make_state(
            self,
            mat,
            r_c,
            r_h,
            q * r_h,
            T_ext,
            top_tension(mat, r_c),
            radial_tension(N_c, L),
            r_m,
            rtol,
        )

    def check_rim(self, mat, r_c, r_m, rtol):
        """At rest ``r_h = R_h < 1`` (the hole is inside the coin), so ``r_m >= 1`` needs
        no solve; otherwise the rest hole is computed and must lie inside the rim."""
        if r_m >= 1.0:
            return None
        _, tau, _, _ = sh.region2(mat, 1.0, r_c, int_rtol(rtol))
        r_h0 = r_c * math.exp(tau)
        if r_m <= r_h0:
            raise InputError(
                f"r_m = {r_m:g}: must exceed the hole radius at rest r_h = {r_h0:.6g}", key="r_m"
            )
        return r_h0

    def _tmax(self, mat, r_c, r_m, rtol):
        return _tmax_cached(MatKey(mat), float(r_c), float(r_m), int_rtol(rtol))

    def T_max(self, mat, r_c, r_m, rtol):
        self.check_rim(mat, r_c, r_m, rtol)
        return self._tmax(mat, r_c, r_m, rtol)

    def at_q(self, mat, r_c, q, r_m, rtol):
        return self.state(mat, r_c, q, r_m, rtol)

    def at_tension(self, mat, r_c, T_ext, r_m, rtol, q_guess=None, warm=None):
        self.check_rim(mat, r_c, r_m, rtol)
        if T_ext == 0.0:
            return self.state(mat, r_c, 1.0, r_m, rtol, T_ext=0.0)
        q, pre = self._solve_q(mat, r_c, T_ext, r_m, rtol, q_guess, warm)
        return self.state(mat, r_c, q, r_m, rtol, T_ext=T_ext, pre=pre)

    def _solve_q(self, mat, r_c, T_ext, r_m, rtol, q_guess=None, warm=None):
        """Hole stretch ``q`` with edge tension ``T_ext``, and ``(r_h, N_c)`` there.

        ``warm`` (a dict, the caller's) maps each curve ``(material, r_c, r_m, rtol)`` to
        its :class:`Curve`; with ``q_guess`` the solve starts from it, and every solve
        given it leaves its points there. Without it the solve depends on its
        arguments alone."""
        tmax = self._tmax(mat, r_c, r_m, max(rtol, T_MAX_COARSE / INT_RTOL_FACTOR))
        if T_ext > tmax * (1.0 - NEAR_T_MAX):
            tmax = self._tmax(mat, r_c, r_m, rtol)
        if T_ext >= tmax:
            raise NoEquilibriumError(
                f"T_ext = {T_ext:.6g}: at or above T_max(r_c={r_c:g}) = {tmax:.6g}, "
                "no fold can hold"
            )
        gain = TIGHTEN_GAIN * (tmax - T_ext) / tmax
        irt = int_rtol(rtol) * max(TIGHTEN_FLOOR, min(1.0, gain))
        root = QRoot(mat, r_c, r_m, T_ext, tmax, irt)
        if warm is None:
            return root.solve(q_guess, None)
        key = (MatKey(mat), r_c, r_m, rtol)
        curve = warm.get(key)
        q, pre = root.solve(q_guess, curve if q_guess is not None else None)
        if curve is None:
            if len(warm) >= CURVES_KEPT:
                warm.clear()
            curve = warm[key] = Curve()
        curve.remember(root, T_ext, q)
        return q, pre

    def at_hole(self, mat, r_c, r_h, r_m, rtol):
        self.check_rim(mat, r_c, r_m, rtol)
        L = 1.0 / r_c
        target = math.log(r_h / r_c)
        irt = int_rtol(rtol)
        last = {}

        def g(q):
            _, tau, N_c, _ = sh.region2(mat, q, r_c, irt)
            last[q] = N_c
            return tau - target

        lo = 1.0
        while (g_lo := g(lo)) < 0.0:
            lo *= 0.5
            if lo < 1e-3:
                raise NoEquilibriumError(f"no fold reaches r_h = {r_h:g} from r_c = {r_c:g}")
        a_edge = sh.hole_state(mat, L) if mat.l1_free(L) > 0 else 1.0
        gap_est = max(target * (a_edge + L), 1e-300)
        xtol = max(1e-3 * irt * min(gap_est, 1.0), 1e-16 * L)
        q = brent(g, lo, L, xtol, what="q at hole", fa=g_lo)
        pre = (r_h, last[q]) if q in last else None
        return self.state(mat, r_c, q, r_m, rtol, r_h=r_h, pre=pre)

    def _mu_of_u(self, mat, r_c, rtol, last=None):
        """``mu_c`` as a function of ``u = ln(1/r_c - q)`` (region 2 alone); ``last[u]``
        keeps ``(r_h, N_c)`` of every evaluation."""
        L = 1.0 / r_c
        irt = int_rtol(rtol)
        W1_top = mat.W1(L, L)
        last = {} if last is None else last

        def mu(u):
            _, tau, N_c, _ = sh.region2(mat, L - math.exp(u), r_c, irt)
            last[u] = (r_c * math.exp(tau), N_c)
            return capstan_mu_c(W1_top, N_c)

        return mu

    def mu_rest(self, mat, r_c, r_m, rtol):
        return self._mu_of_u(mat, r_c, rtol)(math.log(1.0 / r_c - 1.0))

    def at_release(self, mat, r_c, mu_s, r_m, rtol, inward=True):
        self.check_rim(mat, r_c, r_m, rtol)
        L = 1.0 / r_c
        last = {}
        mu_of = self._mu_of_u(mat, r_c, rtol, last)
        u_hi = math.log(L - 1.0)
        mu0 = mu_of(u_hi)
        if mu0 > mu_s or (inward and not holds_at_rest(mu0, mu_s)):
            raise CannotHoldError.at_rest(mu0, mu_s)
        if mu0 == mu_s:
            return self.state(mat, r_c, 1.0, r_m, rtol, T_ext=0.0, pre=last[u_hi])
        u_lo = u_hi - 5.0
        while (mu_lo := mu_of(u_lo)) < mu_s:
            u_lo -= 5.0
            if u_lo < u_hi - 600:
                raise SolverError("release_tension: bracket search failed")
        u = brent(
            lambda u: mu_of(u) - mu_s,
            u_lo,
            u_hi,
            1e-3 * int_rtol(rtol),
            what="release",
            fa=mu_lo - mu_s,
            fb=mu0 - mu_s,
        )
        st = self.state(mat, r_c, L - math.exp(u), r_m, rtol, pre=last.get(u))
        if not st.valid:
            raise NotRealizableError(f"release state not realizable: {st.reason}")
        return st

    # -- profiles -------------------------------------------------------------------------
    def stretches(self, e, n):
        """``(r, l1, l2, region)`` on ``n`` points per region (region 2 evenly in ``l2``,
        region 3 evenly in ``ln r``)."""
        import numpy as np

        mat, q, L = e.material, e.q, 1.0 / e.r_c
        _, _, _, s2 = sh.region2(mat, q, e.r_c, e.rtol, n_eval=n)
        b2 = np.array([q + (L - q) * i / (n - 1) for i in range(n)])
        a2 = np.array([y[0] for y in s2.ys])
        r2 = e.r_h * np.exp(-np.array([y[1] for y in s2.ys]))
        t_end = math.log(e.r_m / e.r_h)
        _, _, s3 = sh.region3(mat, q, t_end, e.rtol, n_eval=n)
        a3 = np.array([y[0] for y in s3.ys])
        b3 = np.array([y[1] for y in s3.ys])
        r3 = e.r_h * np.exp(np.linspace(0.0, t_end, n))
        r1 = np.linspace(0.0, e.r_c, n)
        # region 2 was integrated from the hole inward: flip to increasing r
        r = np.concatenate([r1, r2[::-1], r3])
        l1 = np.concatenate([np.full(n, L), a2[::-1], a3])
        l2 = np.concatenate([np.full(n, L), b2[::-1], b3])
        return r, l1, l2, np.repeat([1, 2, 3], n)

    def rim_radius(self, e):
        _, b_m, _ = sh.region3(e.material, e.q, math.log(e.r_m / e.r_h), e.rtol)
        return b_m * e.r_m

    # -- arrays ---------------------------------------------------------------------------
    batch_equilibrium = staticmethod(gb.equilibrium_batch)
    batch_release = staticmethod(gb.release_batch)
    batch_rim_radius = staticmethod(gb.rim_radius_batch)
    fold_family = staticmethod(gb.fold_family)
