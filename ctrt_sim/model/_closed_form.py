"""The Hookean sheet solved in closed form (paper Table 1, Eqs. 8-18): the
``"closed-form"`` solver. The formulas are in :mod:`ctrt_sim.model.hookean`;
this module answers the solver questions with them.
"""

from __future__ import annotations

import math

import numpy as np

from ..errors import (
    CannotHoldError,
    InputError,
    NoEquilibriumError,
    NotRealizableError,
    SolverError,
)
from . import hookean as hk
from ._roots import EPS, brent, illinois
from .capstan import holds_at_rest
from .state import make_state

NOT_REALIZABLE = (
    "Hookean fold not realizable: R' >= 0 inside region 2 "
    "(paper Sect. 2.1.3; large stretch r_c < 1/3 near T_max)"
)


class ClosedForm:
    """Solver for :class:`~ctrt_sim.model.materials.Hookean` sheets (closed form)."""

    name = "closed-form"

    # -- scalar -------------------------------------------------------------------------
    def state(self, mat, r_c, r_h, r_m, T_ext, rtol):
        reason = NOT_REALIZABLE if hk.min_fold_slope(r_c, r_h) <= 0.0 else None
        return make_state(
            self,
            mat,
            r_c,
            r_h,
            hk.hole_radius(r_c, r_h),
            T_ext,
            hk.T_top(r_c),
            hk.T_bottom(r_c, r_h),
            r_m,
            rtol,
            reason,
        )

    def check_rim(self, mat, r_c, r_m, rtol):
        """The rest hole; :class:`InputError` if the rim does not lie beyond it."""
        r_h0 = hk.rest_hole(r_c)
        if r_m <= r_h0:
            raise InputError(
                f"r_m = {r_m:g}: must exceed the hole radius at rest r_h = {r_h0:.6g}", key="r_m"
            )
        return r_h0

    def T_max(self, mat, r_c, r_m, rtol):
        self.check_rim(mat, r_c, r_m, rtol)
        return hk.T_max(r_c, r_m)

    def at_tension(self, mat, r_c, T_ext, r_m, rtol, q_guess=None):
        r_h0 = self.check_rim(mat, r_c, r_m, rtol)
        tmax = hk.T_max(r_c, r_m)
        if T_ext > tmax:
            raise NoEquilibriumError(
                f"T_ext = {T_ext:.6g}: above T_max(r_c={r_c:g}) = {tmax:.6g}, no fold can hold"
            )
        if T_ext == tmax:
            raise NoEquilibriumError(f"T_ext = T_max(r_c={r_c:g}) = {tmax:.6g}: the fold vanishes")
        if T_ext == 0.0:
            r_h = r_h0
        else:
            r_h = brent(
                lambda rh: hk.T_ext(r_c, rh, r_m) - T_ext,
                r_c * (1 + 1e-15),
                r_h0,
                1e-16,
                what="Hookean r_h",
            )
        return self.state(mat, r_c, r_h, r_m, T_ext, rtol)

    def at_hole(self, mat, r_c, r_h, r_m, rtol):
        return self.state(mat, r_c, r_h, r_m, hk.T_ext(r_c, r_h, r_m), rtol)

    def at_release(self, mat, r_c, mu_s, r_m, rtol, inward=True):
        r_h0 = self.check_rim(mat, r_c, r_m, rtol)
        mu0 = hk.mu_c(r_c, r_h0)
        if mu0 > mu_s or (inward and not holds_at_rest(mu0, mu_s)):
            raise CannotHoldError.at_rest(mu0, mu_s)
        if mu0 == mu_s:
            return self.state(mat, r_c, r_h0, r_m, 0.0, rtol)
        # mu_c ~ -ln(r_h - r_c)/pi near the corner: solve in u = ln(r_h - r_c)
        u_hi = math.log(r_h0 - r_c)
        u_lo = u_hi - 5.0
        while hk.mu_c(r_c, r_c + math.exp(u_lo)) < mu_s:
            u_lo -= 5.0
            if u_lo < -700:
                raise SolverError("release_tension: bracket search failed")
        u = brent(
            lambda u: hk.mu_c(r_c, r_c + math.exp(u)) - mu_s, u_lo, u_hi, 1e-14, what="release"
        )
        r_h = r_c + math.exp(u)
        st = self.state(mat, r_c, r_h, r_m, hk.T_ext(r_c, r_h, r_m), rtol)
        if not st.valid:
            raise NotRealizableError(f"release state not realizable: {st.reason}")
        return st

    def mu_rest(self, mat, r_c, r_m, rtol):
        return hk.mu_c(r_c, hk.rest_hole(r_c))

    def stretches(self, e, n):
        return hk.profile(e.r_c, e.r_h, e.r_m, n)

    def rim_radius(self, e):
        A3, B3 = hk.region3_coeffs(e.r_h, e.R_h)
        return A3 * e.r_m + B3 / e.r_m

    # -- arrays (the same closed form and roots, on whole arrays) -------------------------
    def _rest_holes(self, mat, rc, r_m, rtol):
        """Rest hole radii of the distinct ``r_c`` (one vectorised root per value)."""
        uniq, inv = np.unique(rc, return_inverse=True)
        lo, hi = uniq * (1 + 1e-15), np.ones(uniq.size)
        rh0 = _root_vec(lambda x, i: hk.hole_radius_vec(uniq[i], x) - x, lo, hi, 1e-15)
        if np.any(r_m <= rh0):  # as the scalar path: the rim must lie beyond the hole
            self.check_rim(mat, float(uniq[np.argmax(r_m <= rh0)]), r_m, rtol)
        return rh0[inv.ravel()]

    def batch_equilibrium(self, mat, rc, T, r_m, rtol):
        keys = ("r_h", "R_h", "T_top", "T_bottom", "mu_c")
        out = {k: np.full(rc.shape, np.nan) for k in keys}
        out["T_max"] = tmax = hk.T_max(rc, r_m)
        rh0 = self._rest_holes(mat, rc, r_m, rtol) if rc.size else rc.copy()
        live = T < tmax  # T_ext >= T_max: no fold (the scalar path raises)
        r_h = np.where(T == 0.0, rh0, np.nan)
        run = np.flatnonzero(live & (T > 0.0))
        if run.size:
            c, t = rc[run], T[run]
            r_h[run] = _root_vec(
                lambda x, i: hk.T_ext_vec(c[i], x, r_m) - t[i], c * (1 + 1e-15), rh0[run], 1e-16
            )
        with np.errstate(invalid="ignore", divide="ignore"):
            T_bot = hk.T_bottom_vec(rc, r_h)
            valid = live & (hk.min_fold_slope_vec(rc, r_h) > 0.0) & (T_bot > 0.0)
            vals = dict(
                r_h=r_h,
                R_h=hk.hole_radius_vec(rc, r_h),
                T_top=hk.T_top(rc),
                T_bottom=T_bot,
                mu_c=hk.mu_c_vec(rc, r_h),
            )
        for k in keys:
            out[k] = np.where(valid, vals[k], np.nan)
        out.update(valid=valid, r_c=rc, T_ext=T)
        return out

    def batch_release(self, mat, rc, mu, r_m, rtol):
        out = {k: np.full(rc.shape, np.nan) for k in ("T_release", "r_h", "R_h")}
        rh0 = self._rest_holes(mat, rc, r_m, rtol) if rc.size else rc.copy()
        out["mu_rest"] = mu0 = hk.mu_c_vec(rc, rh0)
        r_h = np.where(mu0 == mu, rh0, np.nan)  # exactly at rest: T_ext = 0
        run = np.flatnonzero(mu0 < mu)
        if run.size:  # mu_c ~ -ln(r_h - r_c)/pi near the corner: solve in u = ln(r_h - r_c)
            c, m = rc[run], mu[run]
            u_hi = np.log(rh0[run] - c)
            u_lo = u_hi - 5.0
            for _ in range(140):  # down to u = -700, as the scalar path
                low = hk.mu_c_vec(c, c + np.exp(u_lo)) < m
                if not low.any():
                    break
                u_lo[low] -= 5.0
            if np.any(u_lo < -700):
                raise SolverError("release_tension: bracket search failed")
            u = _root_vec(
                lambda x, i: hk.mu_c_vec(c[i], c[i] + np.exp(x)) - m[i], u_lo, u_hi, 1e-14
            )
            r_h[run] = c + np.exp(u)
        with np.errstate(invalid="ignore", divide="ignore"):
            T_rel = np.where(mu0 == mu, 0.0, hk.T_ext_vec(rc, r_h, r_m))
            ok = (hk.min_fold_slope_vec(rc, r_h) > 0.0) & (hk.T_bottom_vec(rc, r_h) > 0.0)
            ok &= T_rel >= -1e-12 * hk.T_top(rc)
            ok |= mu0 == mu  # the scalar path returns the rest state as it is
            out["T_release"] = np.where(ok, T_rel, np.nan)
            out["r_h"] = np.where(ok, r_h, np.nan)
            out["R_h"] = np.where(ok, hk.hole_radius_vec(rc, r_h), np.nan)
        # holds: the pocket holds at rest; T_release is nan where, although it holds,
        # the Hookean release state is not realizable (r_c < 1/3 near T_max)
        out.update(r_c=rc, mu_s=mu, holds=holds_at_rest(mu0, mu))
        return out

    def batch_rim_radius(self, mat, rh, Rh, r_m, rtol):
        A3, B3 = hk.region3_coeffs(rh, Rh)
        return A3 * r_m + B3 / r_m

    def fold_family(self, mat, r_c, r_m, n, rtol):
        """States at fixed ``r_c`` from ``T_max`` (``r_h -> r_c``) to rest, by ``r_h``.

        Returns ``dict(r_h, R_h, mu_c, T_ext, valid)`` ordered by ``r_h``, the model's
        validity flag included (False where the fold has ``R' >= 0``).
        """
        import numpy as np

        r_h0 = self.check_rim(mat, r_c, r_m, rtol)
        u = np.geomspace(1e-6, 1.0, n)[:-1]
        states = [self.at_hole(mat, r_c, float(x), r_m, rtol) for x in r_c + (r_h0 - r_c) * u]
        # the rest state itself: T_ext = 0 exactly (at the rest hole, the computed T_ext
        # can round to -1e-16, which the at-hole view would flag as compression)
        states.append(self.at_tension(mat, r_c, 0.0, r_m, rtol))
        return {
            k: np.array([getattr(s, k) for s in states])
            for k in ("r_h", "R_h", "mu_c", "T_ext", "valid")
        }


def _root_vec(f, lo, hi, xtol):
    """Roots of ``f(x, idx)`` in the brackets ``[lo, hi]`` (arrays), each to
    ``xtol + 4 eps |x|`` as the scalar Brent: a vectorised Illinois iteration."""
    idx = np.arange(lo.size)
    flo, fhi = f(lo, idx), f(hi, idx)
    x = np.where(flo == 0.0, lo, np.where(fhi == 0.0, hi, np.nan))
    todo = np.flatnonzero(np.isnan(x) & (np.sign(flo) != np.sign(fhi)))

    def done(i, xi, fx, a, b):
        return (fx == 0.0) | (np.abs(b - a) <= xtol + 4.0 * EPS * np.abs(xi))

    if todo.size:
        x[todo] = illinois(
            lambda xi, i: f(xi, todo[i]), lo[todo], hi[todo], flo[todo], fhi[todo], done, 200
        )
    return x
