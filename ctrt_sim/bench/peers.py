"""Peer neo-Hookean equilibrium solvers: what a user would write instead of ctrt-sim.

These are the *comparison* methods of the work-precision benchmark. They solve the
same problem as :func:`ctrt_sim.equilibrium` for the neo-Hookean sheet, written the
straightforward way from the paper, with off-the-shelf SciPy / SUNDIALS tools and
none of the package's own machinery (nothing from ``ctrt_sim`` is imported except
its error classes). Each is a pure function of ``(r_c, T_ext, r_m, tolerance)``
returning ``{"r_h", "R_h", "mu_c", "nfev"}``:

- :func:`paper_shooting`: the paper's method (Sect. 2.2): nested shooting with
  :func:`scipy.integrate.solve_ivp` (any of its methods) and :func:`scipy.optimize.brentq`.
- :func:`solve_bvp_formulation`: regions 2 and 3 as one two-point boundary-value
  problem for :func:`scipy.integrate.solve_bvp`, with ``r_h`` an unknown parameter.
- :func:`cvode_shooting`: the same nested shooting as :func:`paper_shooting`, with
  SUNDIALS CVODE (scikit-sundae, ``Adams`` or ``BDF``) as the integrator.

Units and conventions: lengths in coin radii; ``r`` is the material
radius, ``R(r)`` the deformed one; tensions per deformed length in ``T0 = 4 G h0``.
Stretches ``l1 = s R'`` (radial), ``l2 = R / r`` (hoop), ``s = sign(R')``: region 2
(under the coin, ``r_c <= r <= r_h``) has ``s = -1``, region 3 (``r_h <= r <= r_m``)
``s = +1``.

Equations. With ``W = (1/2)(l1^2 + l2^2 + l1^-2 l2^-2 - 3)`` (Eq. 21, units of G), the
Euler-Lagrange equation ``d/dr (r s W_1) = W_2`` reads, for ``R(r)``,

    R'' = [W_2 - s W_1 - W_12 (l1 - s l2)] / (r W_11),

    W_1 = l1 - l1^-3 l2^-2,   W_2 = l2 - l1^-2 l2^-3,
    W_11 = 1 + 3 l1^-4 l2^-2, W_12 = 2 l1^-3 l2^-3.

For ``s = +1`` this is the paper's Eq. (22),
``r R'' = (1 + 3 r^3/(R^3 R'^3)) / (1 + 3 r^2/(R^2 R'^4)) (R/r - R')``, and since
Eq. (22) only involves ``R'`` itself it holds for ``s = -1`` as well. The radial
tension (Eq. 23) is ``T_r = W_1 / (4 l2) = (1/(4 l2)) (l1 - l1^-3 l2^-2)``; it vanishes
where ``l1 = sqrt(r / R)``.

Boundary conditions: ``R(r_c) = 1``; zero radial tension on both sides of the hole,
so ``R'(r_h) = -sqrt(r_h/R_h)`` in region 2 and ``+sqrt(r_h/R_h)`` in region 3; ``R``
continuous at ``r_h``; ``T_r(r_m) = T_ext``.

Capstan criterion (Eq. 25): ``mu_c = (1/pi) ln(T_top / T_bottom)`` with
``T_top = (1 - r_c^6)/4`` (region 1, ``l1 = l2 = 1/r_c``) and ``T_bottom = |T_r(r_c+)|``
from the region-2 solution.

``nfev`` counts right-hand-side evaluations of the ODE (every call, including those
made for finite-difference Jacobians); for :func:`solve_bvp_formulation` it counts
point evaluations (the number of mesh points summed over all vectorised calls).

Every failure raises a ``ValueError`` subclass from :mod:`ctrt_sim.errors`:
``InputError`` for bad arguments, ``NoEquilibriumError`` when no folded state exists
(``T_ext >= T_max(r_c)``), ``SolverError`` when a numerical method fails.
"""

from __future__ import annotations

import math

import numpy as np

from ctrt_sim.errors import InputError, NoEquilibriumError, SolverError

__all__ = ["paper_shooting", "solve_bvp_formulation", "cvode_shooting"]

_IVP_METHODS = ("RK45", "RK23", "DOP853", "LSODA", "Radau", "BDF")
_CVODE_METHODS = ("Adams", "BDF")


# ----------------------------------------------------------------------------- physics


def _ddR(r, R, Rp, s):
    """``R''`` from the neo-Hookean Euler-Lagrange equation (scalars or arrays)."""
    l1 = s * Rp
    l2 = R / r
    a = l1**-3 * l2**-2  # l1^-3 l2^-2
    W1 = l1 - a
    W2 = l2 - l1**-2 * l2**-3
    W11 = 1.0 + 3.0 * a / l1
    W12 = 2.0 * a / l2
    return (W2 - s * W1 - W12 * (l1 - s * l2)) / (r * W11)


def _W1(l1, l2):
    return l1 - l1**-3 * l2**-2


def _tension(l1, l2):
    """Radial tension ``T_r`` in T0 units (Eq. 23)."""
    return _W1(l1, l2) / (4.0 * l2)


def _t_top(r_c):
    return 0.25 * (1.0 - r_c**6)


def _mu_c(r_c, R_c, Rp_c):
    """Critical friction from the region-2 state ``(R, R')`` just under the coin edge."""
    t_bottom = abs(_tension(-Rp_c, R_c / r_c))
    if not (t_bottom > 0.0 and math.isfinite(t_bottom)):
        raise SolverError(f"r_c = {r_c:g}: tension under the coin edge is {t_bottom!r}")
    return math.log(_t_top(r_c) / t_bottom) / math.pi


def _check(r_c, T_ext, r_m, tol, tol_name):
    def num(name, x):
        if isinstance(x, bool) or not isinstance(x, (int, float, np.floating, np.integer)):
            raise InputError(f"{name} = {x!r}: must be a real number")
        x = float(x)
        if not math.isfinite(x):
            raise InputError(f"{name} = {x!r}: must be finite")
        return x

    r_c, T_ext, r_m, tol = num("r_c", r_c), num("T_ext", T_ext), num("r_m", r_m), num(tol_name, tol)
    if not 0.0 < r_c < 1.0:
        raise InputError(f"r_c = {r_c:g}: must be in (0, 1)")
    if not r_m > r_c:
        raise InputError(f"r_m = {r_m:g}: must exceed r_c = {r_c:g}")
    if T_ext < 0.0:
        raise InputError(f"T_ext = {T_ext:g}: must be >= 0")
    if not 1e-14 <= tol <= 1e-2:
        raise InputError(f"{tol_name} = {tol:g}: must be in [1e-14, 1e-2]")
    return r_c, T_ext, r_m, tol


# ----------------------------------------------------------------------------- nested shooting


def _outer_bracket(g, r_c, r_m, T_ext):
    """A hole radius in ``(r_c, r_m)`` where ``g = T_r(r_m) - T_ext`` is negative."""
    hi = r_c + 0.5 * (r_m - r_c)
    for _ in range(10):
        if g(hi) < 0.0:
            return hi
        hi = 0.5 * (hi + r_m)
    raise SolverError(
        f"r_c = {r_c:g}, T_ext = {T_ext:g}: T_r(r_m) stays above T_ext for every "
        f"hole radius tried in (r_c, r_m = {r_m:g}); r_m may be too small"
    )


def _nested_shooting(r_c, T_ext, r_m, rtol, integrate):
    """The paper's nested shooting; ``integrate(s, r0, r1, y0) -> (R, R') at r1``.

    Inner: for a trial hole ``r_h``, Brent on ``R_h`` so that region 2, shot inward
    from the tension-free hole, lands on ``R(r_c) = 1``. Outer: Brent on ``r_h`` so that
    region 3, shot outward from the same hole, has ``T_r(r_m) = T_ext``. At
    ``r_h = r_c`` region 2 vanishes (``R_h = 1``) and region 3 carries ``T_max``.
    """
    from scipy.optimize import brentq

    xtol = 0.1 * rtol
    R_lo = 1e-3  # bottom of the R_h bracket (the top is R_h = 1, the coin radius)
    ends = {}  # (r_h, R_h) -> region-2 state at r_c

    def region2(r_h, R_h):
        y = integrate(-1.0, r_h, r_c, (R_h, -math.sqrt(r_h / R_h)))
        ends[(r_h, R_h)] = y
        return y

    def hole(r_h):
        """``R_h`` for the hole at ``r_h`` (inner root find)."""
        if r_h == r_c:
            return 1.0

        def f(R_h):
            return region2(r_h, R_h)[0] - 1.0

        f_lo, f_hi = f(R_lo), f(1.0)
        if not (f_lo < 0.0 < f_hi):
            raise SolverError(
                f"r_c = {r_c:g}, r_h = {r_h:.6g}: R(r_c) - 1 = {f_lo:.3g}, {f_hi:.3g} at "
                f"R_h = {R_lo:g}, 1: the inner shooting bracket does not straddle a root"
            )
        return brentq(f, R_lo, 1.0, xtol=xtol, maxiter=200)

    def edge_tension(r_h, R_h):
        R, Rp = integrate(1.0, r_h, r_m, (R_h, math.sqrt(r_h / R_h)))
        return _tension(Rp, R / r_m)

    def g(r_h):
        return edge_tension(r_h, hole(r_h)) - T_ext

    try:
        g_lo = g(r_c)
        if not g_lo > 0.0:
            raise NoEquilibriumError(
                f"T_ext = {T_ext:.6g}: at or above T_max(r_c={r_c:g}) = {g_lo + T_ext:.6g}, "
                "no fold can hold"
            )
        r_h = brentq(g, r_c, _outer_bracket(g, r_c, r_m, T_ext), xtol=xtol, maxiter=200)
        R_h = hole(r_h)
        y_c = ends.get((r_h, R_h)) or region2(r_h, R_h)
        return r_h, R_h, _mu_c(r_c, y_c[0], y_c[1])
    except RuntimeError as e:  # brentq did not converge
        raise SolverError(f"r_c = {r_c:g}, T_ext = {T_ext:g}: root finding failed ({e})") from None
    except (ZeroDivisionError, OverflowError, FloatingPointError) as e:
        raise SolverError(
            f"r_c = {r_c:g}, T_ext = {T_ext:g}: numerical failure in the shooting ({e})"
        ) from None


def _fold_event(s):
    def ev(r, y):
        return s * y[1]  # l1 = s R' reaching 0: the fold is lost

    ev.terminal = True
    return ev


def _zero_event(r, y):
    return y[0]  # R reaching 0


_zero_event.terminal = True


def paper_shooting(r_c, T_ext, r_m=1.2, rtol=1e-8, method="RK45"):
    """The paper's nested shooting with :func:`scipy.integrate.solve_ivp`.

    Outer unknown ``r_h`` (Brent on ``T_r(r_m) - T_ext``), inner unknown ``R_h``
    (Brent on ``R(r_c) - 1``), the Euler-Lagrange equation integrated in ``r`` with
    ``method`` (any ``solve_ivp`` method), ``rtol`` and ``atol = 1e-3 rtol``.
    Returns ``{"r_h", "R_h", "mu_c", "nfev"}``.

    Parameters
    ----------
    r_c, T_ext : float
        The state.
    r_m : float
        The held edge.
    rtol : float
        solve_ivp's tolerance.
    method : str
        A solve_ivp method.
    """
    r_c, T_ext, r_m, rtol = _check(r_c, T_ext, r_m, rtol, "rtol")
    if method not in _IVP_METHODS:
        raise InputError(f"method = {method!r}: must be one of {', '.join(_IVP_METHODS)}")
    from scipy.integrate import solve_ivp

    count = [0]
    events = {s: [_fold_event(s), _zero_event] for s in (-1.0, 1.0)}

    def make_rhs(s):
        def rhs(r, y):
            count[0] += 1
            return [y[1], _ddR(r, y[0], y[1], s)]

        return rhs

    rhs = {s: make_rhs(s) for s in (-1.0, 1.0)}

    def integrate(s, r0, r1, y0):
        sol = solve_ivp(
            rhs[s], (r0, r1), y0, method=method, rtol=rtol, atol=1e-3 * rtol, events=events[s]
        )
        if sol.status != 0:
            where = "region 2" if s < 0 else "region 3"
            why = sol.message if sol.status < 0 else "R' or R reached 0 (the fold is lost)"
            raise SolverError(f"{where} from r = {r0:.6g} (R = {y0[0]:.6g}): {why}")
        return float(sol.y[0, -1]), float(sol.y[1, -1])

    r_h, R_h, mu = _nested_shooting(r_c, T_ext, r_m, rtol, integrate)
    return {"r_h": r_h, "R_h": R_h, "mu_c": mu, "nfev": count[0]}


def cvode_shooting(r_c, T_ext, r_m=1.2, rtol=1e-8, method="BDF"):
    """The nested shooting of :func:`paper_shooting` with SUNDIALS CVODE (scikit-sundae).

    ``method`` is ``"BDF"`` or ``"Adams"``; ``atol = 1e-3 rtol``; a fresh solver per
    integration. Returns ``{"r_h", "R_h", "mu_c", "nfev"}``.

    Parameters
    ----------
    r_c, T_ext : float
        The state.
    r_m : float
        The held edge.
    rtol : float
        CVODE's tolerance.
    method : str
        ``"BDF"`` or ``"Adams"``.
    """
    r_c, T_ext, r_m, rtol = _check(r_c, T_ext, r_m, rtol, "rtol")
    if method not in _CVODE_METHODS:
        raise InputError(f"method = {method!r}: must be one of {', '.join(_CVODE_METHODS)}")
    from sksundae.cvode import CVODE

    count = [0]

    def make(s):
        def rhsfn(r, y, yp):
            count[0] += 1
            yp[0] = y[1]
            yp[1] = _ddR(r, y[0], y[1], s)

        def eventsfn(r, y, ev):
            ev[0] = s * y[1]  # fold lost
            ev[1] = y[0]  # R = 0

        eventsfn.terminal = [True, True]
        return rhsfn, eventsfn

    fns = {s: make(s) for s in (-1.0, 1.0)}

    def integrate(s, r0, r1, y0):
        rhsfn, eventsfn = fns[s]
        solver = CVODE(
            rhsfn,
            method=method,
            rtol=rtol,
            atol=1e-3 * rtol,
            max_num_steps=100000,
            eventsfn=eventsfn,
            num_events=2,
        )
        sol = solver.solve(np.array([r0, r1]), np.array(y0, dtype=float))
        where = "region 2" if s < 0 else "region 3"
        if not sol.success:
            raise SolverError(f"{where} from r = {r0:.6g} (R = {y0[0]:.6g}): {sol.message}")
        if sol.t[-1] != r1:
            raise SolverError(
                f"{where} from r = {r0:.6g} (R = {y0[0]:.6g}): R' or R reached 0 at "
                f"r = {sol.t[-1]:.6g} (the fold is lost)"
            )
        y = sol.y[-1]
        return float(y[0]), float(y[1])

    r_h, R_h, mu = _nested_shooting(r_c, T_ext, r_m, rtol, integrate)
    return {"r_h": r_h, "R_h": R_h, "mu_c": mu, "nfev": count[0]}


# ----------------------------------------------------------------------------- boundary-value


def _bvp_guess(r_c, r_m):
    """Initial guess: the unloaded sheet folded with unit slopes, ``R = 1 - (r - r_c)``
    under the coin and ``R = r`` beyond the hole. It meets every boundary condition at
    ``T_ext = 0`` except the ODE itself; the hole is where the two lines cross,
    ``r_h = (1 + r_c)/2`` (~0.7-0.75 for the usual ``r_c ~ 0.4-0.5``)."""
    r_h0 = min(0.5 * (1.0 + r_c), 0.5 * (r_c + r_m))
    R_h0 = 1.0 - (r_h0 - r_c)
    x = np.linspace(0.0, 1.0, 21)
    y0 = np.vstack(
        (
            1.0 + x * (R_h0 - 1.0),
            np.full_like(x, (R_h0 - 1.0) / (r_h0 - r_c)),
            R_h0 + x * (r_m - r_h0),
            np.full_like(x, (r_m - R_h0) / (r_m - r_h0)),
        )
    )
    return x, y0, r_h0


def solve_bvp_formulation(r_c, T_ext, r_m=1.2, tol=1e-8):
    """Regions 2 and 3 as one boundary-value problem for :func:`scipy.integrate.solve_bvp`.

    Both regions are mapped to ``x in [0, 1]``: ``r = r_c + x (r_h - r_c)`` in region 2
    and ``r = r_h + x (r_m - r_h)`` in region 3, giving four first-order ODEs for
    ``(R2, R2', R3, R3')`` (derivatives in ``r``) with the hole radius ``r_h`` the unknown
    parameter. Boundary conditions: ``R2(0) = 1``; ``W_1 = 0`` on both sides of the hole;
    ``R3(0) = R2(1)``; ``T_r(r_m) = T_ext``. Initial guess: linear profiles of unit
    slope crossing at ``r_h = (1 + r_c)/2`` (about 0.7 for the usual ``r_c``). ``tol`` is
    solve_bvp's residual tolerance (also used for the boundary conditions).
    Returns ``{"r_h", "R_h", "mu_c", "nfev"}``.

    Parameters
    ----------
    r_c, T_ext : float
        The state.
    r_m : float
        The held edge.
    tol : float
        solve_bvp's tolerance.
    """
    r_c, T_ext, r_m, tol = _check(r_c, T_ext, r_m, tol, "tol")
    from scipy.integrate import solve_bvp

    count = [0]

    def fun(x, y, p):
        count[0] += x.size
        r_h = p[0]
        L2, L3 = r_h - r_c, r_m - r_h
        r2 = r_c + x * L2
        r3 = r_h + x * L3
        return np.vstack(
            (
                L2 * y[1],
                L2 * _ddR(r2, y[0], y[1], -1.0),
                L3 * y[3],
                L3 * _ddR(r3, y[2], y[3], 1.0),
            )
        )

    def bc(ya, yb, p):
        r_h = p[0]
        return np.array(
            (
                ya[0] - 1.0,  # R(r_c) = 1
                _W1(-yb[1], yb[0] / r_h),  # region 2: T_r(r_h) = 0
                ya[2] - yb[0],  # R continuous at the hole
                _W1(ya[3], ya[2] / r_h),  # region 3: T_r(r_h) = 0
                _tension(yb[3], yb[2] / r_m) - T_ext,  # T_r(r_m) = T_ext
            )
        )

    x, y0, r_h0 = _bvp_guess(r_c, r_m)
    with np.errstate(all="ignore"):
        try:
            sol = solve_bvp(fun, bc, x, y0, p=[r_h0], tol=tol, bc_tol=tol, max_nodes=100000)
        except (ZeroDivisionError, OverflowError, FloatingPointError, np.linalg.LinAlgError) as e:
            raise SolverError(f"r_c = {r_c:g}, T_ext = {T_ext:g}: solve_bvp failed ({e})") from None
    if not sol.success:
        raise SolverError(
            f"r_c = {r_c:g}, T_ext = {T_ext:g}: solve_bvp found no folded equilibrium "
            f"({sol.message}); T_ext may be at or above T_max(r_c)"
        )
    r_h = float(sol.p[0])
    R2, Rp2, R3, Rp3 = sol.y
    if not (r_c < r_h < r_m and np.all(Rp2 < 0.0) and np.all(Rp3 > 0.0) and np.all(R3 > 0.0)):
        raise SolverError(
            f"r_c = {r_c:g}, T_ext = {T_ext:g}: solve_bvp converged to a non-folded or "
            f"unphysical state (r_h = {r_h:.6g}); T_ext may be at or above T_max(r_c)"
        )
    return {
        "r_h": r_h,
        "R_h": float(R2[-1]),
        "mu_c": _mu_c(r_c, float(R2[0]), float(Rp2[0])),
        "nfev": count[0],
    }
