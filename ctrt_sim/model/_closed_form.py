"""The Hookean sheet solved in closed form (paper Table 1, Eqs. 8-18): the
``"closed-form"`` solver. The formulas are in :mod:`ctrt_sim.model.hookean`;
this module answers the solver questions with them.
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
from . import hookean as hk
from ._roots import brent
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

    def at_release(self, mat, r_c, mu_s, r_m, rtol):
        r_h0 = self.check_rim(mat, r_c, r_m, rtol)
        mu0 = hk.mu_c(r_c, r_h0)
        if mu0 > mu_s:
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

    # -- arrays (element by element: the closed form is cheap) ---------------------------
    def batch_equilibrium(self, mat, rc, T, r_m, rtol):
        import numpy as np

        keys = ("r_h", "R_h", "T_top", "T_bottom", "mu_c")
        out = {k: np.full(rc.shape, np.nan) for k in keys}
        out["valid"] = np.zeros(rc.shape, bool)
        out["T_max"] = np.array([hk.T_max(x, r_m) for x in rc])
        for i, (x, t) in enumerate(zip(rc, T, strict=True)):
            try:
                e = self.at_tension(mat, float(x), float(t), r_m, rtol)
            except NoEquilibriumError:
                continue
            for k in keys:
                out[k][i] = getattr(e, k) if e.valid else np.nan
            out["valid"][i] = e.valid
        out["r_c"], out["T_ext"] = rc, T
        return out

    def batch_release(self, mat, rc, mu, r_m, rtol):
        import numpy as np

        out = {k: np.full(rc.shape, np.nan) for k in ("T_release", "mu_rest", "r_h", "R_h")}
        for i, (x, m) in enumerate(zip(rc, mu, strict=True)):
            out["mu_rest"][i] = self.mu_rest(mat, float(x), r_m, rtol)
            try:
                s = self.at_release(mat, float(x), float(m), r_m, rtol)
            except NoEquilibriumError:
                continue
            out["T_release"][i], out["r_h"][i], out["R_h"][i] = s.T_ext, s.r_h, s.R_h
        # holds: the pocket holds at rest; T_release is nan where, although it holds,
        # the Hookean release state is not realizable (r_c < 1/3 near T_max)
        out.update(r_c=rc, mu_s=mu, holds=out["mu_rest"] <= mu)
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
