"""Any hyperelastic sheet by phase-plane shooting: the ``"shooting"`` solver.

Each region is one trajectory from the hole (see :mod:`ctrt_sim.model.shooting`),
so a state is fixed by the hole's hoop stretch ``q = R_h / r_h`` in
``[1, 1/r_c]`` (``q = 1``: rest, ``T_ext = 0``; ``q = 1/r_c``: ``T_max``, the fold
vanishes). ``(r_c, T_ext)`` is a one-dimensional root in ``q``; the release state
``mu_c = mu_s`` needs region 2 alone. Arrays of states go to
:mod:`ctrt_sim.model._general_batch`.
"""

from __future__ import annotations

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
from ._roots import brent, secant
from .capstan import mu_c as capstan_mu_c
from .capstan import top_tension
from .materials import radial_tension
from .state import make_state

INT_RTOL_FACTOR = 0.3  # integrate a little tighter than asked, so the result meets rtol
T_MAX_COARSE = 1e-6  # T_max to this tolerance is enough unless T_ext is close to it
COARSE_RTOL = 1e-5  # the coarse stage of the q root


def int_rtol(rtol):
    """Integrator tolerance that keeps the achieved error within ``rtol``."""
    return INT_RTOL_FACTOR * rtol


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
        L = 1.0 / r_c
        a_m, b_m, _ = sh.region3(mat, L, math.log(r_m / r_c), int_rtol(rtol))
        return mat.T_radial(a_m, b_m)

    def T_max(self, mat, r_c, r_m, rtol):
        self.check_rim(mat, r_c, r_m, rtol)
        return self._tmax(mat, r_c, r_m, rtol)

    def at_q(self, mat, r_c, q, r_m, rtol):
        return self.state(mat, r_c, q, r_m, rtol)

    def at_tension(self, mat, r_c, T_ext, r_m, rtol, q_guess=None):
        self.check_rim(mat, r_c, r_m, rtol)
        if T_ext == 0.0:
            return self.state(mat, r_c, 1.0, r_m, rtol, T_ext=0.0)
        q, pre = self._solve_q(mat, r_c, T_ext, r_m, rtol, q_guess)
        return self.state(mat, r_c, q, r_m, rtol, T_ext=T_ext, pre=pre)

    def _solve_q(self, mat, r_c, T_ext, r_m, rtol, q_guess=None):
        """Hole stretch ``q`` with edge tension ``T_ext``: a root of ``T_ext(q)`` on
        ``[1, 1/r_c]`` (``T_ext(1) = 0``, ``T_ext(1/r_c) = T_max``).

        Coarse-to-fine: the root is first found with cheap integrations (secant in
        coordinates that make ``T_ext(q)`` nearly straight), then polished by secant
        steps at full accuracy. Returns ``(q, (r_h, N_c) at q or None)``.
        """
        L = 1.0 / r_c
        tmax = self._tmax(mat, r_c, r_m, max(rtol, T_MAX_COARSE / int_rtol(1.0)))
        if T_ext > tmax * (1.0 - 1e-3):
            tmax = self._tmax(mat, r_c, r_m, rtol)
        if T_ext >= tmax:
            raise NoEquilibriumError(
                f"T_ext = {T_ext:.6g}: at or above T_max(r_c={r_c:g}) = {tmax:.6g}, "
                "no fold can hold"
            )
        # Near T_max, mu_c ~ -ln(1/r_c - q)/pi amplifies an error in q by about
        # T_max / (T_max - T_ext): integrate that much more tightly there.
        irt = int_rtol(rtol) * max(1e-4, min(1.0, 3.0 * (tmax - T_ext) / tmax))
        memo = {}
        coarse_pts = []

        def g(q, tol):
            if q == 1.0:
                return -T_ext
            if q == L:
                return tmax - T_ext
            T, r_h, N_c = sh.T_ext_of(mat, q, r_c, r_m, tol)
            if tol == irt:
                memo[q] = (r_h, N_c)
            else:
                coarse_pts.append((q, T - T_ext))
            return T - T_ext

        gap = (L - 1.0) * min(1.0, (tmax - T_ext) / tmax)
        xtol = max(1e-3 * irt * gap, 4e-16 * L)
        # the coarse stage must resolve how far T_ext is from T_max
        coarse = max(irt, min(COARSE_RTOL, 1e-2 * (tmax - T_ext) / tmax))
        if q_guess is not None and 1.0 < q_guess < L:
            q0 = q_guess
        else:
            qtol = 10 * coarse * gap if coarse > irt else xtol
            q0 = _coarse_root(lambda q: g(q, coarse), T_ext, tmax, L, qtol)
        if coarse > irt or q_guess is not None:
            # stop at the noise floor of the integration (|T_ext error| ~ irt T_ext)
            ftol = 0.3 * irt * T_ext
            (qa, fa), (qb, fb) = coarse_pts[-2:] if len(coarse_pts) >= 2 else ((0, 0), (0, 0))
            f0 = g(q0, irt)
            fine = lambda q: g(q, irt)  # noqa: E731
            if abs(f0) > ftol and qa != qb and fa != fb:
                # Newton step with the coarse stage's secant slope, then secant
                q1 = q0 - f0 * (qb - qa) / (fb - fa)
                q1 = q1 if 1.0 < q1 < L else 0.5 * (q0 + (L if q1 >= L else 1.0))
                q0 = secant(fine, q1, 0.0, xtol, 1.0, L, ftol=ftol, f0=(q0, f0), what="q")
            elif abs(f0) > ftol:
                q0 = secant(fine, q0, 10 * coarse * gap, xtol, 1.0, L, ftol=ftol, what="q")
        q0 = min(max(q0, math.nextafter(1.0, L)), math.nextafter(L, 1.0))  # a fold, however thin
        return q0, memo.get(q0)

    def at_hole(self, mat, r_c, r_h, r_m, rtol):
        self.check_rim(mat, r_c, r_m, rtol)
        L = 1.0 / r_c
        target = math.log(r_h / r_c)
        irt = int_rtol(rtol)

        def g(q):
            return sh.region2(mat, q, r_c, irt)[1] - target

        lo = 1.0
        while g(lo) < 0.0:
            lo *= 0.5
            if lo < 1e-3:
                raise NoEquilibriumError(f"no fold reaches r_h = {r_h:g} from r_c = {r_c:g}")
        a_edge = sh.hole_state(mat, L) if mat.l1_free(L) > 0 else 1.0
        gap_est = max(target * (a_edge + L), 1e-300)
        xtol = max(1e-3 * irt * min(gap_est, 1.0), 1e-16 * L)
        q = brent(g, lo, L, xtol, what="q at hole")
        return self.state(mat, r_c, q, r_m, rtol, r_h=r_h)

    def _mu_of_u(self, mat, r_c, rtol):
        """``mu_c`` as a function of ``u = ln(1/r_c - q)`` (region 2 alone)."""
        L = 1.0 / r_c
        irt = int_rtol(rtol)
        W1_top = mat.W1(L, L)
        return lambda u: capstan_mu_c(W1_top, sh.region2(mat, L - math.exp(u), r_c, irt)[2])

    def mu_rest(self, mat, r_c, r_m, rtol):
        return self._mu_of_u(mat, r_c, rtol)(math.log(1.0 / r_c - 1.0))

    def at_release(self, mat, r_c, mu_s, r_m, rtol):
        self.check_rim(mat, r_c, r_m, rtol)
        L = 1.0 / r_c
        mu_of = self._mu_of_u(mat, r_c, rtol)
        u_hi = math.log(L - 1.0)
        mu0 = mu_of(u_hi)
        if mu0 > mu_s:
            raise CannotHoldError(
                f"mu_s = {mu_s:g}: the pocket cannot hold even at rest (mu_c = {mu0:.6g})",
                mu_rest=mu0,
                mu_s=mu_s,
                key="mu_s",
            )
        if mu0 == mu_s:
            return self.state(mat, r_c, 1.0, r_m, rtol, T_ext=0.0)
        u_lo = u_hi - 5.0
        while mu_of(u_lo) < mu_s:
            u_lo -= 5.0
            if u_lo < u_hi - 600:
                raise SolverError("release_tension: bracket search failed")
        u = brent(lambda u: mu_of(u) - mu_s, u_lo, u_hi, 1e-3 * int_rtol(rtol), what="release")
        st = self.state(mat, r_c, L - math.exp(u), r_m, rtol)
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


def _coarse_root(g, T_ext, tmax, L, qtol):
    """Root of ``g(q) = T_ext(q) - T_ext`` on ``[1, L]`` in coordinates that make it
    nearly straight: ``y = T_ext(q)/T_max`` is close to ``1 - (1 - x)^p`` with
    ``x = (q - 1)/(L - 1)``, so ``ln(1 - y)`` is nearly linear in ``psi = ln(1 - x)``.
    Secant in ``psi`` from the known end ``psi = 0`` (``q = 1``, ``T_ext = 0``)."""
    lyt = math.log1p(-T_ext / tmax)

    def q_of(psi):
        return 1.0 - math.expm1(psi) * (L - 1.0)

    def F(psi):
        y = (g(q_of(psi)) + T_ext) / tmax
        return math.log1p(-y) - lyt if y < 1.0 else -1e300

    psi_lo = math.log(1e-15)
    psi1 = max(0.5 * lyt, psi_lo)  # the p = 2 guess
    # no Brent fallback here: the fine stage that follows has a guaranteed bracket
    psi = secant(F, psi1, 0.0, qtol / (L - 1.0), psi_lo, 0.0, f0=(0.0, -lyt), fallback=False)
    return q_of(psi)
