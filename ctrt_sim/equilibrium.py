"""Equilibrium of the coin pocket: the public solve functions and result object.

``equilibrium(r_c, T_ext)`` solves the physical question (given the stretch on
the coin and the edge tension, where is the hole); ``equilibrium_at_hole(r_c,
r_h)`` the paper's Fig. 12/16 view; ``release_tension(r_c, mu_s)`` the edge
tension at which the capstan limit ``mu_c = mu_s`` is reached (Eqs. 17, 25).

Lengths in coin radii, tensions in T0 = 4 G h0. The Hookean model is solved in
closed form (:mod:`ctrt_sim.hookean`); every other material by shooting in the
phase plane (:mod:`ctrt_sim.shooting`), one code path for all of them.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

from . import hookean as hk
from . import shooting as sh
from .errors import CtrtError, InputError, NoEquilibriumError, SolverError
from .materials import Hookean, Material, get_material

RTOL_RANGE = (1e-12, 1e-2)


@dataclass(frozen=True)
class Profile:
    """Arrays over all three regions, ordered by material radius ``r``.

    ``r`` (undeformed, coin radii), ``R`` (deformed, coin radii), ``T_r`` and
    ``T_phi`` (magnitudes, T0 units), ``thickness`` (h/h0), ``region`` (1, 2, 3).
    """

    r: object
    R: object
    T_r: object
    T_phi: object
    thickness: object
    region: object


@dataclass(frozen=True)
class Equilibrium:
    """One equilibrium state (units: coin radii and T0 = 4 G h0).

    ``valid`` is False when the state is not physically realizable; ``reason``
    says why (for example a Hookean fold with ``R' >= 0`` inside region 2).
    """

    r_c: float
    r_h: float
    R_h: float
    T_ext: float
    T_top: float
    T_bottom: float
    mu_c: float
    valid: bool
    reason: str | None
    material: Material = field(repr=False)
    r_m: float = 1.2
    rtol: float = 1e-8
    q: float = field(default=math.nan, repr=False)  # R_h / r_h: hoop stretch at the hole

    def __str__(self) -> str:
        flag = "valid" if self.valid else f"NOT VALID ({self.reason})"
        return (
            f"Equilibrium[{self.material!r}, r_m={self.r_m:g}] r_c={self.r_c:.6g} "
            f"T_ext={self.T_ext:.6g} T0 -> r_h={self.r_h:.6g} R_h={self.R_h:.6g} "
            f"T_top={self.T_top:.6g} T_bottom={self.T_bottom:.6g} mu_c={self.mu_c:.6g} [{flag}]"
        )

    def rim_radius(self) -> float:
        """Deformed radius ``R(r_m)`` of the held edge, in coin radii."""
        if isinstance(self.material, Hookean):
            A3, B3 = hk.region3_coeffs(self.r_h, self.R_h)
            return A3 * self.r_m + B3 / self.r_m
        _, b_m, _ = sh.region3(self.material, self.q, math.log(self.r_m / self.r_h), self.rtol)
        return b_m * self.r_m

    def profile(self, n: int = 200) -> Profile:
        """``R(r)``, tensions and thickness on ``n`` points per region."""
        import numpy as np

        n = int(n)
        if n < 2:
            raise InputError(f"n = {n}: must be an integer >= 2")
        mat = self.material
        if isinstance(mat, Hookean):
            r, R, l1, l2, region = hk.profile(self.r_c, self.r_h, self.r_m, n)
        else:
            L = 1.0 / self.r_c
            _, _, _, s2 = sh.region2(mat, self.q, self.r_c, self.rtol, n_eval=n)
            b2 = np.array([self.q + (L - self.q) * i / (n - 1) for i in range(n)])
            a2 = np.array([y[0] for y in s2.ys])
            r2 = self.r_h * np.exp(-np.array([y[1] for y in s2.ys]))
            t_end = math.log(self.r_m / self.r_h)
            _, _, s3 = sh.region3(mat, self.q, t_end, self.rtol, n_eval=n)
            a3 = np.array([y[0] for y in s3.ys])
            b3 = np.array([y[1] for y in s3.ys])
            r3 = self.r_h * np.exp(np.linspace(0.0, t_end, n))
            r1 = np.linspace(0.0, self.r_c, n)
            # region 2 was integrated from the hole inward: flip to increasing r
            r = np.concatenate([r1, r2[::-1], r3])
            l1 = np.concatenate([np.full(n, L), a2[::-1], a3])
            l2 = np.concatenate([np.full(n, L), b2[::-1], b3])
            R = l2 * r
            region = np.repeat([1, 2, 3], n)
        T_r = np.array([mat.T_radial(a, b) for a, b in zip(l1, l2, strict=True)])
        T_phi = np.array([mat.T_hoop(a, b) for a, b in zip(l1, l2, strict=True)])
        return Profile(r, R, np.abs(T_r), np.abs(T_phi), 1.0 / (l1 * l2), region)


# ----------------------------------------------------------------------------- checks


def _number(name, x, lo=None, hi=None, lo_open=True, hi_open=True):
    if isinstance(x, bool) or not isinstance(x, (int, float)):
        raise InputError(f"{name} = {x!r}: must be a real number")
    x = float(x)
    if not math.isfinite(x):
        raise InputError(f"{name} = {x!r}: must be finite")
    bad_lo = lo is not None and (x <= lo if lo_open else x < lo)
    bad_hi = hi is not None and (x >= hi if hi_open else x > hi)
    if bad_lo or bad_hi:
        lb = "(" if lo_open else "["
        rb = ")" if hi_open else "]"
        rng = f"{lb}{'-inf' if lo is None else f'{lo:g}'}, {'inf' if hi is None else f'{hi:g}'}{rb}"
        raise InputError(f"{name} = {x:g}: must be in {rng}")
    return x


def _common(r_c, r_m, rtol, material):
    r_c = _number("r_c", r_c, 0.0, 1.0)
    r_m = _number("r_m", r_m, r_c, None)
    rtol = _number("rtol", rtol, RTOL_RANGE[0], RTOL_RANGE[1], False, False)
    mat = get_material(material)
    L = 1.0 / r_c
    if not math.isfinite(mat.W1(L, L)):
        raise NoEquilibriumError(
            f"r_c = {r_c:g}: the stretch on top of the coin (1/r_c = {L:.4g}) is beyond "
            f"the limit of {mat!r}"
        )
    return r_c, r_m, rtol, mat


def _int_rtol(rtol):
    """Integrator tolerance that keeps the achieved error within ``rtol``."""
    return 0.3 * rtol


# ----------------------------------------------------------------------------- hookean


def _hookean_state(r_c, r_h, r_m, T_ext, rtol, mat) -> Equilibrium:
    R_h = hk.hole_radius(r_c, r_h)
    tb = hk.T_bottom(r_c, r_h)
    tt = hk.T_top(r_c)
    reason = None
    if hk.min_fold_slope(r_c, r_h) <= 0.0:
        reason = (
            "Hookean fold not realizable: R' >= 0 inside region 2 "
            "(paper Sect. 2.1.3; large stretch r_c < 1/3 near T_max)"
        )
    elif tb <= 0.0:
        reason = "radial tension under the coin edge is not tensile"
    elif T_ext < -1e-12 * tt:  # below rounding: a rest state is not "compressed"
        reason = f"T_ext = {T_ext:.6g} < 0: the rim would push the sheet inward (compression)"
    mu = math.log(tt / tb) / math.pi if tb > 0 else math.inf
    return Equilibrium(
        r_c, r_h, R_h, T_ext, tt, tb, mu, reason is None, reason, mat, r_m, rtol, R_h / r_h
    )


def _hookean_rest_hole(r_c, r_m):
    r_h0 = hk.rest_hole(r_c)
    if r_m <= r_h0:
        raise InputError(f"r_m = {r_m:g}: must exceed the hole radius at rest r_h = {r_h0:.6g}")
    return r_h0


# ----------------------------------------------------------------------------- general


def _general_state(mat, r_c, q, r_m, rtol, r_h=None, T_ext=None, pre=None) -> Equilibrium:
    """The state with hole stretch ``q``; ``pre = (r_h, N_c)`` reuses a region-2 solve."""
    irt = _int_rtol(rtol)
    L = 1.0 / r_c
    if pre is not None:
        r_h, N_c = pre
    else:
        _, tau_c, N_c, _ = sh.region2(mat, q, r_c, irt)
        if r_h is None:
            r_h = r_c * math.exp(tau_c)
    if T_ext is None:
        if r_h >= r_m:
            raise NoEquilibriumError(f"hole r_h = {r_h:.6g} lies beyond the rim r_m = {r_m:g}")
        a_m, b_m, _ = sh.region3(mat, q, math.log(r_m / r_h), irt)
        T_ext = mat.T_radial(a_m, b_m)
    W1_top = mat.W1(L, L)
    tt = W1_top / (4.0 * L)
    tb = N_c / (4.0 * L)
    reason = None
    if not (math.isfinite(tt) and tt > 0):
        reason = "the stretch on top of the coin is beyond the material's limit"
    elif not tb > 0.0:
        reason = "radial tension under the coin edge is not tensile"
    elif T_ext < -1e-12 * tt:  # below rounding: a rest state is not "compressed"
        reason = f"T_ext = {T_ext:.6g} < 0: the rim would push the sheet inward (compression)"
    mu = math.log(W1_top / N_c) / math.pi if reason is None or tb > 0 else math.inf
    return Equilibrium(
        r_c, r_h, q * r_h, T_ext, tt, tb, mu, reason is None, reason, mat, r_m, rtol, q
    )


def _brent(f, lo, hi, xtol, what):
    from scipy.optimize import brentq

    try:
        return brentq(f, lo, hi, xtol=xtol, rtol=1e-15, maxiter=200)
    except RuntimeError as e:  # no convergence
        raise SolverError(f"{what}: root finding did not converge ({e})") from None


def _guard(fn):
    """Turn integrator failures into typed errors (never a raw traceback)."""
    try:
        return fn()
    except CtrtError:
        raise
    except (ZeroDivisionError, OverflowError, ValueError) as e:
        raise SolverError(f"numerical failure in the shooting solve: {e}") from None


def _tmax_general(mat, r_c, r_m, rtol):
    L = 1.0 / r_c
    a_m, b_m, _ = sh.region3(mat, L, math.log(r_m / r_c), _int_rtol(rtol))
    return mat.T_radial(a_m, b_m)


def _rest_general(mat, r_c, r_m, rtol):
    """``r_h`` at ``T_ext = 0`` (``q = 1``); checks the rim lies beyond.

    At rest ``r_h = R_h < 1`` (the hole is inside the coin), so ``r_m >= 1`` needs no solve.
    """
    if r_m >= 1.0:
        return None
    _, tau, _, _ = sh.region2(mat, 1.0, r_c, _int_rtol(rtol))
    r_h0 = r_c * math.exp(tau)
    if r_m <= r_h0:
        raise InputError(f"r_m = {r_m:g}: must exceed the hole radius at rest r_h = {r_h0:.6g}")
    return r_h0


def _solve_q(mat, r_c, T_ext, r_m, rtol, q_guess=None):
    """Hole stretch ``q = R_h/r_h`` with edge tension ``T_ext``: a root of
    ``T_ext(q)`` on ``[1, 1/r_c]`` (``T_ext(1) = 0``, ``T_ext(1/r_c) = T_max``).

    Coarse-to-fine: the root is first found with cheap integrations at
    ``rtol = 1e-5`` (Brent on the whole bracket), then polished by secant steps
    at full accuracy.
    Returns ``(q, region-2 result at q)``.
    """
    L = 1.0 / r_c
    # T_max to 1e-6 is enough unless T_ext is close to it
    tmax = _tmax_general(mat, r_c, r_m, max(rtol, 1e-6 / _int_rtol(1.0)))
    if T_ext > tmax * (1.0 - 1e-3):
        tmax = _tmax_general(mat, r_c, r_m, rtol)
    if T_ext >= tmax:
        raise NoEquilibriumError(
            f"T_ext = {T_ext:.6g}: at or above T_max(r_c={r_c:g}) = {tmax:.6g}, no fold can hold"
        )
    # Near T_max, mu_c ~ -ln(1/r_c - q)/pi amplifies an error in q by about
    # T_max / (T_max - T_ext): integrate that much more tightly there.
    irt = _int_rtol(rtol) * max(1e-4, min(1.0, 3.0 * (tmax - T_ext) / tmax))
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
    coarse = max(irt, min(1e-5, 1e-2 * (tmax - T_ext) / tmax))
    if q_guess is not None and 1.0 < q_guess < L:
        q0 = q_guess
    else:
        q0 = _coarse_root(
            lambda q: g(q, coarse), T_ext, tmax, L, 10 * coarse * gap if coarse > irt else xtol
        )
    if coarse > irt or q_guess is not None:
        # stop at the noise floor of the integration (|T_ext error| ~ irt T_ext)
        ftol = 0.3 * irt * T_ext
        (qa, fa), (qb, fb) = coarse_pts[-2:] if len(coarse_pts) >= 2 else ((0, 0), (0, 0))
        f0 = g(q0, irt)
        if abs(f0) > ftol and qa != qb and fa != fb:
            # Newton step with the coarse stage's secant slope, then secant
            q1 = q0 - f0 * (qb - qa) / (fb - fa)
            q1 = q1 if 1.0 < q1 < L else 0.5 * (q0 + (L if q1 >= L else 1.0))
            q0 = _secant(lambda q: g(q, irt), q1, 0.0, xtol, 1.0, L, ftol=ftol, f0=(q0, f0))
        elif abs(f0) > ftol:
            q0 = _secant(lambda q: g(q, irt), q0, 10 * coarse * gap, xtol, 1.0, L, ftol=ftol)
    q0 = min(max(q0, math.nextafter(1.0, L)), math.nextafter(L, 1.0))  # a fold, however thin
    return q0, memo.get(q0)


def _coarse_root(g, T_ext, tmax, L, qtol):
    """Root of ``g(q) = T_ext(q) - T_ext`` on ``[1, L]`` in coordinates that make it
    nearly straight: ``y = T_ext(q)/T_max`` is close to ``1 - (1 - x)^p`` with
    ``x = (q - 1)/(L - 1)``, so ``ln(1 - y)`` is nearly linear in ``psi = ln(1 - x)``.
    Secant in ``psi`` from the known end ``psi = 0`` (``q = 1``, ``T_ext = 0``)."""
    yt = T_ext / tmax
    lyt = math.log1p(-yt)

    def q_of(psi):
        return 1.0 - math.expm1(psi) * (L - 1.0)

    def F(psi):
        y = (g(q_of(psi)) + T_ext) / tmax
        return math.log1p(-y) - lyt if y < 1.0 else -1e300

    psi_lo = math.log(1e-15)
    psi1 = max(0.5 * lyt, psi_lo)  # the p = 2 guess
    # no Brent fallback here: the fine stage that follows has a guaranteed bracket
    psi = _secant(F, psi1, 0.0, qtol / (L - 1.0), psi_lo, 0.0, f0=(0.0, -lyt), fallback=False)
    return q_of(psi)


def _secant(g, x0, dx, xtol, lo, hi, maxiter=12, ftol=0.0, f0=None, fallback=True):
    """Secant iteration from ``x0, x0 + dx`` kept inside ``[lo, hi]``; a root of
    increasing ``g`` with ``g(lo) <= 0 <= g(hi)``. ``f0 = (x, g(x))`` supplies a
    known first point instead of ``x0 + dx``. Stops when the step is below ``xtol``
    or ``|g| <= ftol``; falls back to Brent's method."""
    if f0 is not None:
        x1, (x0, f0) = x0, f0
    else:
        x1 = x0 + dx if x0 + dx < hi else 0.5 * (x0 + hi)
        if x1 == x0:
            x1 = x0 - dx if x0 - dx > lo else 0.5 * (x0 + lo)
        f0 = g(x0)
    f1 = g(x1)
    for _ in range(maxiter):
        if abs(f1) <= ftol:
            return x1
        if f1 == f0:
            break
        x2 = x1 - f1 * (x1 - x0) / (f1 - f0)
        if not lo < x2 < hi:  # stay strictly inside: the ends are the limits of a fold
            x2 = 0.5 * (x1 + (hi if x2 >= hi else lo))
        x0, f0, x1 = x1, f1, x2
        if abs(x1 - x0) <= xtol:
            return x1
        f1 = g(x1)
    if not fallback:
        return x1
    return _brent(g, lo, hi, xtol, "equilibrium q")


def state_from_q(
    r_c: float, q: float, *, material="neo-hookean", r_m: float = 1.2, rtol: float = 1e-8
) -> Equilibrium:
    """The state with hole hoop stretch ``q = R_h/r_h`` (shooting, any material).

    Used by the rate-dependent slip, whose algebraic unknown is ``q``.
    """
    mat = get_material(material)
    return _guard(lambda: _general_state(mat, r_c, q, r_m, rtol))


def T_max(r_c: float, *, material="neo-hookean", r_m: float = 1.2, rtol: float = 1e-8) -> float:
    """Largest edge tension (T0) a fold can carry at ``r_c``: the limit ``r_h -> r_c``,
    where ``R_h -> 1`` and region 2 vanishes. Above it the coin is ejected."""
    r_c, r_m, rtol, mat = _common(r_c, r_m, rtol, material)
    if isinstance(mat, Hookean):
        _hookean_rest_hole(r_c, r_m)
        return hk.T_max(r_c, r_m)
    _rest_general(mat, r_c, r_m, rtol)
    return _guard(lambda: _tmax_general(mat, r_c, r_m, rtol))


def equilibrium(
    r_c: float,
    T_ext: float = 0.0,
    *,
    material="neo-hookean",
    r_m: float = 1.2,
    rtol: float = 1e-8,
    q_guess: float | None = None,
) -> Equilibrium:
    """Equilibrium for a given stretch on the coin ``r_c`` and edge tension ``T_ext`` (T0).

    Solves for the hole radius ``r_h`` (0 < r_c < r_h < r_m). Raises
    :class:`InputError` for arguments out of range and :class:`NoEquilibriumError`
    when ``T_ext > T_max(r_c)``. ``q_guess`` (a previous ``R_h/r_h``) narrows the
    search when stepping along a path.
    """
    r_c, r_m, rtol, mat = _common(r_c, r_m, rtol, material)
    T_ext = _number("T_ext", T_ext, 0.0, None, lo_open=False)
    if isinstance(mat, Hookean):
        r_h0 = _hookean_rest_hole(r_c, r_m)
        tmax = hk.T_max(r_c, r_m)
        if T_ext > tmax:
            raise NoEquilibriumError(
                f"T_ext = {T_ext:.6g}: above T_max(r_c={r_c:g}) = {tmax:.6g}, no fold can hold"
            )
        if T_ext == 0.0:
            r_h = r_h0
        elif T_ext == tmax:
            raise NoEquilibriumError(f"T_ext = T_max(r_c={r_c:g}) = {tmax:.6g}: the fold vanishes")
        else:
            r_h = _brent(
                lambda rh: hk.T_ext(r_c, rh, r_m) - T_ext,
                r_c * (1 + 1e-15),
                r_h0,
                1e-16,
                "Hookean r_h",
            )
        return _hookean_state(r_c, r_h, r_m, T_ext, rtol, mat)

    def run():
        _rest_general(mat, r_c, r_m, rtol)
        if T_ext == 0.0:
            return _general_state(mat, r_c, 1.0, r_m, rtol, T_ext=0.0)
        q, pre = _solve_q(mat, r_c, T_ext, r_m, rtol, q_guess)
        return _general_state(mat, r_c, q, r_m, rtol, T_ext=T_ext, pre=pre)

    return _guard(run)


def equilibrium_at_hole(
    r_c: float, r_h: float, *, material="neo-hookean", r_m: float = 1.2, rtol: float = 1e-8
) -> Equilibrium:
    """Equilibrium for a given hole radius ``r_h`` in ``(r_c, r_m)``; ``T_ext`` is computed.

    A hole wider than the rest hole needs ``T_ext < 0`` (the rim pushing inward):
    such a state is returned with ``valid = False``.
    """
    r_c, r_m, rtol, mat = _common(r_c, r_m, rtol, material)
    r_h = _number("r_h", r_h, r_c, r_m)
    if isinstance(mat, Hookean):
        return _hookean_state(r_c, r_h, r_m, hk.T_ext(r_c, r_h, r_m), rtol, mat)

    def run():
        L = 1.0 / r_c
        target = math.log(r_h / r_c)
        irt = _int_rtol(rtol)

        def g(q):
            return sh.region2(mat, q, r_c, irt)[1] - target

        lo = 1.0
        while g(lo) < 0.0:
            lo *= 0.5
            if lo < 1e-3:
                raise NoEquilibriumError(f"no fold reaches r_h = {r_h:g} from r_c = {r_c:g}")
        a_edge = sh.hole_state(mat, L) if mat.l1_free(L) > 0 else 1.0
        gap_est = max(target * (a_edge + L), 1e-300)
        q = _brent(g, lo, L, max(1e-3 * irt * min(gap_est, 1.0), 1e-16 * L), "q at hole")
        return _general_state(mat, r_c, q, r_m, rtol, r_h=r_h)

    return _guard(run)


def release_tension(
    r_c: float, mu_s: float, *, material="neo-hookean", r_m: float = 1.2, rtol: float = 1e-8
) -> float:
    """Edge tension (T0) at which a sheet held at ``r_c`` starts to slip: ``mu_c = mu_s``.

    ``mu_c`` rises monotonically from its rest value to infinity at ``T_max``, so
    the root is unique. Raises :class:`NoEquilibriumError` when the pocket cannot
    hold even at rest (``mu_c(r_c, 0) > mu_s``) or the state at release is not
    realizable.
    """
    return release_state(r_c, mu_s, material=material, r_m=r_m, rtol=rtol).T_ext


def release_state(
    r_c: float, mu_s: float, *, material="neo-hookean", r_m: float = 1.2, rtol: float = 1e-8
) -> Equilibrium:
    """The equilibrium at the release point (see :func:`release_tension`)."""
    r_c, r_m, rtol, mat = _common(r_c, r_m, rtol, material)
    mu_s = _number("mu_s", mu_s, 0.0, None, lo_open=False)
    if isinstance(mat, Hookean):
        r_h0 = _hookean_rest_hole(r_c, r_m)
        mu0 = hk.mu_c(r_c, r_h0)
        if mu0 > mu_s:
            raise NoEquilibriumError(
                f"mu_s = {mu_s:g}: the pocket cannot hold even at rest (mu_c = {mu0:.6g})"
            )
        # mu_c ~ -ln(r_h - r_c)/pi near the corner: solve in u = ln(r_h - r_c)
        span = r_h0 - r_c
        u_hi = math.log(span)
        u_lo = u_hi - 5.0
        while hk.mu_c(r_c, r_c + math.exp(u_lo)) < mu_s:
            u_lo -= 5.0
            if u_lo < -700:
                raise SolverError("release_tension: bracket search failed")
        if mu0 == mu_s:
            r_h = r_h0
        else:
            u = _brent(
                lambda u: hk.mu_c(r_c, r_c + math.exp(u)) - mu_s, u_lo, u_hi, 1e-14, "release"
            )
            r_h = r_c + math.exp(u)
        st = _hookean_state(r_c, r_h, r_m, hk.T_ext(r_c, r_h, r_m), rtol, mat)
        if not st.valid:
            raise NoEquilibriumError(f"release state not realizable: {st.reason}")
        return st

    def run():
        _rest_general(mat, r_c, r_m, rtol)
        L = 1.0 / r_c
        irt = _int_rtol(rtol)
        W1_top = mat.W1(L, L)

        def mu_of(u):  # u = ln(L - q)
            N_c = sh.region2(mat, L - math.exp(u), r_c, irt)[2]
            return math.log(W1_top / N_c) / math.pi if N_c > 0 else math.inf

        u_hi = math.log(L - 1.0)
        mu0 = mu_of(u_hi)
        if mu0 > mu_s:
            raise NoEquilibriumError(
                f"mu_s = {mu_s:g}: the pocket cannot hold even at rest (mu_c = {mu0:.6g})"
            )
        if mu0 == mu_s:
            return _general_state(mat, r_c, 1.0, r_m, rtol, T_ext=0.0)
        u_lo = u_hi - 5.0
        while mu_of(u_lo) < mu_s:
            u_lo -= 5.0
            if u_lo < u_hi - 600:
                raise SolverError("release_tension: bracket search failed")
        u = _brent(lambda u: mu_of(u) - mu_s, u_lo, u_hi, 1e-3 * irt, "release")
        st = _general_state(mat, r_c, L - math.exp(u), r_m, rtol)
        if not st.valid:
            raise NoEquilibriumError(f"release state not realizable: {st.reason}")
        return st

    return _guard(run)
