"""The hole stretch ``q`` of a shooting state with a given edge tension: ``T_ext(q) = T``.

``T_ext(q)`` rises from 0 at ``q = 1`` (rest) to ``T_max`` at ``q = 1/r_c`` (the fold
vanishes); one evaluation integrates regions 2 and 3
(:func:`ctrt_sim.model.shooting.T_ext_of`). :class:`QRoot` finds the root with few
and mostly cheap evaluations; :class:`Curve` is what solves on one curve (a material,
``r_c``, ``r_m``, tolerance) leave for the next one along a path (a warm start).
"""

from __future__ import annotations

import math
from typing import NamedTuple

from . import shooting as sh
from ._roots import brent

PSI_FAR = math.log(1e-15)  # a fold 1e-15 (relative) from vanishing: the far end in psi
Y_MAX = 1.0 - 1e-16  # T_ext(q)/T_max is clipped below 1 (T_max itself has an error)
# The cold start: T_ext/T_max = y ~ 1 - (1 - x)^p with p = 1 + P_A (1/r_c - 1)^P_K (1 - y)^P_B,
# fitted to the neo-Hookean sheet (within 8 % over 0.2 <= r_c <= 0.7; other materials
# within ~30 %: only the first iterate depends on it)
P_A, P_K, P_B = 0.543, 1.383, 0.309
LADDER_START = 1e-3  # tolerance of the first evaluation of a cold root (tighter closer than
NEAR_FRACTION = 0.1  # this fraction of T_max to it, where a T_ext error weighs more in F)
GUESS_TOL = 1e-6  # a guess on an unknown curve is first evaluated to this tolerance
CHORD_CONTRACTION = 0.3  # the residual after a secant step on the chord from rest, at most
LADDER_SAFETY = 3e-5  # an evaluation's error is kept this far below the residual expected
# An evaluation at tolerance tol is off by about tol T_ext (measured: at most 1-4 x; see
# the tests): its sign counts when its residual exceeds ERR_BOUND tol T_ext, and a secant
# slope is taken from two points whose F values differ by SLOPE_TRUST x their errors.
ERR_BOUND = 3.0
SLOPE_TRUST = 2.0
FINAL_ZONE = 1.0  # a point expected within this many ftol of the root is evaluated in full
INTERP_SAFETY = 0.3  # an interpolated answer's predicted error, as a fraction of ftol
FALLBACK_AFTER = 12  # secant iterations before a plain Brent at full tolerance takes over
FTOL_FACTOR = 1.0  # done when |T_ext(q) - T| <= FTOL_FACTOR * tolerance * T
CURVE_POINTS = 2  # full-tolerance points a curve keeps from its last solve
CURVE_PATH = 3  # solved (T, q) a curve keeps, for extrapolating along a path
GUESS_MOVED = 0.1  # a guess this close to the last state (relative to the step) is none


class Region2(NamedTuple):
    """What a region-2 integration gives a state: the hole ``r_h`` (coin radii) and the
    radial stress measure ``N_c`` under the coin's edge."""

    r_h: float
    N_c: float


class Point(NamedTuple):
    """One evaluation of the root: ``psi``, ``F(psi)``, the error ``bound`` of its
    ``T_ext`` (T0), its residual ``g = T_ext(q) - T`` (T0) and its region-2 result
    ``pre`` (None for the exact rest point)."""

    psi: float
    f: float
    bound: float
    g: float
    pre: Region2 | None


class Fine(NamedTuple):
    """A full-tolerance evaluation a :class:`Curve` keeps: ``q``, ``T_ext(q)`` (T0), its
    error ``bound`` (T0) and its region-2 result ``pre``."""

    q: float
    T: float
    bound: float
    pre: Region2


class Curve:
    """What solves on one curve ``T_ext(q)`` leave for the next: the newest
    full-tolerance ``points`` ``(q, T_ext(q), error bound, (r_h, N_c))``, its secant
    ``slope`` (``dF/dpsi`` does not depend on ``T``) and the ``path`` of solved ``(T, q)``."""

    __slots__ = ("points", "slope", "path")

    def __init__(self):
        self.points, self.slope, self.path = [], None, []

    def remember(self, root, T, q):
        """Keep what :class:`QRoot` ``root`` found (``q`` at tension ``T``)."""
        if root.fine:  # points of earlier solves lie on the same curve: keep the newest
            self.points, self.slope = (self.points + root.fine)[-CURVE_POINTS:], root.slope
        if not self.path or self.path[-1][0] != T:
            self.path = (self.path + [(T, q)])[-CURVE_PATH:]


class QRoot:
    """The hole stretch ``q`` with ``T_ext(q) = T`` on ``[1, 1/r_c]``, by a safeguarded
    secant whose evaluations are only as accurate as the iterate needs.

    Coordinates that make the function nearly straight: ``y = T_ext(q)/T_max`` is
    close to ``1 - (1 - x)^p`` with ``x = (q - 1)/(1/r_c - 1)``, so
    ``F = ln(1 - y) - ln(1 - T/T_max)`` is nearly linear in ``psi = ln(1 - x)``, with the
    exact point ``F(0) = -ln(1 - T/T_max)`` (rest) for free. A cold start evaluates at
    ``LADDER_START`` and tightens each next evaluation to a fraction of the residual
    expected there, down to the full tolerance ``irt``; from the third point on the step
    is an inverse quadratic through the last three. The answer is the first
    full-tolerance iterate with ``|T_ext(q) - T| <= FTOL_FACTOR irt T`` (its integrations
    are kept: no repeated solve), or the next secant iterate, interpolated from the last
    two, when the quadratic through the last three puts it well within that.
    """

    def __init__(self, mat, r_c, r_m, T, tmax, irt):
        self.mat, self.r_c, self.r_m, self.T, self.tmax, self.irt = mat, r_c, r_m, T, tmax, irt
        self.L = 1.0 / r_c
        self.lyt = math.log1p(-T / tmax)
        self.ftol = FTOL_FACTOR * irt * T
        self.f_far = math.log1p(-Y_MAX) - self.lyt  # F where T_ext(q) = T_max (q -> 1/r_c)
        gap = (self.L - 1.0) * min(1.0, (tmax - T) / tmax)
        self.xtol = max(1e-3 * irt * gap, 4e-16 * self.L)
        self.lo, self.hi = (PSI_FAR, self.f_far), (0.0, -self.lyt)  # F(lo) < 0 < F(hi)
        self.slope, self.fine = None, []
        # (psi, F, error bound, residual, (r_h, N_c)); the first is rest, exactly
        self.pts = [Point(0.0, -self.lyt, 0.0, -T, None)]

    def q_of(self, psi):
        return 1.0 - math.expm1(psi) * (self.L - 1.0)

    def psi_of(self, q):
        return math.log1p(-(q - 1.0) / (self.L - 1.0))

    def F(self, psi, tol):
        """``(q, T_ext(q) - T, F(psi), (r_h, N_c))`` with integrations at ``tol``."""
        q = self.q_of(psi)
        Tq, r_h, N_c = sh.T_ext_of(self.mat, q, self.r_c, self.r_m, tol)
        y = min(Tq / self.tmax, Y_MAX)
        return q, Tq - self.T, math.log1p(-y) - self.lyt, Region2(r_h, N_c)

    def start(self, q_guess, known=False):
        """First iterate and its tolerance: the guess, or the cold-start model. A guess
        is evaluated in full only when the curve is ``known`` (its quality is)."""
        p = 1.0 + P_A * (self.L - 1.0) ** P_K * (1.0 - self.T / self.tmax) ** P_B
        near = min(1.0, (self.tmax - self.T) / (self.tmax * NEAR_FRACTION))  # T_max: F is steep
        psi, tol = max(self.lyt / p, PSI_FAR), max(self.irt, LADDER_START * near)
        if q_guess is not None and 1.0 < q_guess < self.L:
            guess = self.psi_of(q_guess)
            if PSI_FAR < guess < 0.0:
                return guess, self.irt if known else max(self.irt, min(tol, GUESS_TOL))
        return psi, tol

    def next_tol(self, tol, g, g_prev):
        """Tolerance of the next evaluation: well below the residual expected there (the
        last residual times the last contraction; a chord from rest promises less)."""
        shrink = CHORD_CONTRACTION if g_prev == -self.T else min(1.0, abs(g / g_prev))
        expect = abs(g) * shrink
        if expect < FINAL_ZONE * self.ftol:  # the next point may be the last: full accuracy
            return self.irt
        want = LADDER_SAFETY * expect / self.T
        return self.irt if want < 3.0 * self.irt else min(tol, want)

    def solve(self, q_guess=None, curve: Curve | None = None):
        """Returns ``(q, (r_h, N_c) at q)``.

        With a ``curve`` (a warm start) its points count as evaluated, so the first
        iterate is a prediction along the path (or a local Newton step), and a guess
        that is one of them costs nothing.
        """
        psi, tol = self.start(q_guess, curve is not None and bool(curve.points))
        if curve is not None:
            done = self.recall(curve)
            if done is not None:
                return done
            psi = self.predict(curve, psi)
        for _ in range(FALLBACK_AFTER):
            q, g, f, pre = self.F(psi, tol)
            if tol == self.irt:
                self.fine.append(Fine(q, g + self.T, tol * self.T, pre))
                if abs(g) <= self.ftol:
                    return q, pre
            new = self.take(psi, f, tol * self.T, g, pre)
            if tol == self.irt:
                if abs(self.q_of(new) - q) <= self.xtol:
                    return q, pre  # the step is below what the integration resolves
                done = self.interpolate(self.pts[-3:], new)
                if done is not None:
                    return done
            psi, tol = new, self.next_tol(tol, g, self.pts[-2].g)
        return self.fallback()

    def recall(self, curve):
        """Take the curve's points as evaluated; one of them may be the answer already."""
        for q, Tq, bound, pre in curve.points:
            if not (1.0 < q < self.L and Tq < self.tmax):
                continue
            if abs(Tq - self.T) <= self.ftol and bound <= self.irt * self.T * (1.0 + 1e-9):
                return q, pre  # solved before, as accurately as now
            f = math.log1p(-Tq / self.tmax) - self.lyt
            self.take(self.psi_of(q), f, bound, Tq - self.T, pre)
        if curve.slope is not None and len(self.pts) > 1:
            self.slope = curve.slope
        return None

    def predict(self, curve, psi):
        """The first iterate of a warm start: extrapolation along the path (quadratic in
        ``ln(1 - T/T_max)``, in which psi is nearly linear) once it has three states;
        else the caller's guess ``psi``, or a Newton step from the last state when the
        guess is just that state (no prediction)."""
        if len(self.pts) < 2:
            return psi
        path = [(math.log1p(-T / self.tmax), self.psi_of(q)) for T, q in curve.path]
        if len(path) == CURVE_PATH and len({y for y, _ in path}) == CURVE_PATH:
            x = _lagrange(path, self.lyt)
            if self.lo[0] < x < self.hi[0]:
                return x
        last = self.pts[-1].psi
        newton = self.next_from(self.pts[-1])
        return newton if abs(psi - last) < GUESS_MOVED * abs(newton - last) else psi

    def take(self, psi, f, bound, g, pre):
        """Add a point: tighten the bracket, update the secant slope; the next iterate
        (inverse quadratic through the last three points where they are all trusted).

        Trust is judged in ``F``: an error ``bound`` in ``T_ext`` is ``bound/(T_max -
        T_ext(q))`` in ``F``, large near ``T_max``."""
        if abs(g) > ERR_BOUND * bound:
            self.lo, self.hi = ((psi, f), self.hi) if f < 0.0 else (self.lo, (psi, f))
        p0, f0 = self.pts[-1].psi, self.pts[-1].f
        noise = [self.f_noise(p.bound, p.g) for p in self.pts[-2:]] + [self.f_noise(bound, g)]
        trusted = abs(f - f0) > SLOPE_TRUST * (noise[-1] + noise[-2]) and psi != p0
        if trusted:
            self.slope = (f - f0) / (psi - p0)
            if len(self.pts) == 1 and psi < 0.0:  # from rest: the model's local slope
                self.slope = self.model_slope(psi, f)
        self.pts.append(Point(psi, f, bound, g, pre))
        if trusted and len(self.pts) >= 3:
            pa, fa = self.pts[-3].psi, self.pts[-3].f
            if min(abs(fa - f0), abs(fa - f)) > SLOPE_TRUST * (noise[0] + max(noise[1:])):
                x = _inverse_quadratic(((fa, pa), (f0, p0), (f, psi)))
                if self.lo[0] < x < self.hi[0]:
                    return x
        return self.next_from(self.pts[-1])

    def model_slope(self, psi, f):
        """``dF/dpsi`` at a point of the cold-start model ``ln(1 - y) = p(y) psi`` through
        the point (``p = 1 + c (1 - y)^P_B``, so ``dp/d ln(1 - y) = P_B (p - 1)``)."""
        Y = f + self.lyt  # ln(1 - y) at the point
        p = Y / psi
        return p / (1.0 - psi * P_B * (p - 1.0)) if p > 1.0 else p

    def f_noise(self, bound, g):
        """The error in ``F`` of a point whose ``T_ext`` is off by up to ``bound``."""
        return bound / max(self.tmax - self.T - g, self.tmax * 1e-16)

    def next_from(self, point):
        """The Newton step from ``point`` with the current slope, kept inside the bracket."""
        psi, f = point.psi, point.f
        new = psi - f / self.slope if self.slope else math.nan
        if not self.lo[0] < new < self.hi[0]:  # outside the bracket: regula falsi / bisection
            new = _inside(self.lo, self.hi)
        return new

    def interpolate(self, pts, new):
        """``(q, (r_h, N_c))`` at ``psi = new`` from the last two points, when the
        quadratics through the last three say that neither the residual there nor the
        interpolated ``ln r_h``, ``ln N_c`` are off by more than the tolerance (and the
        older point's error, weighted by its share, is not either); else None."""
        if len(pts) < 3 or any(p.pre is None or p.pre.N_c <= 0.0 for p in pts):
            return None
        psis = [p.psi for p in pts]
        if len(set(psis)) < 3:
            return None
        w = (new - psis[2]) / (psis[1] - psis[2])  # the older point's share
        bend = (new - psis[2]) * (new - psis[1])  # times a second divided difference
        fs = [p.f for p in pts]
        f_new = fs[2] + (new - psis[2]) * _dd(psis[1:], fs[1:]) + bend * _dd2(psis, fs)
        if (self.tmax - self.T) * abs(f_new) + abs(w) * pts[1].bound > INTERP_SAFETY * self.ftol:
            return None
        logs = [[math.log(p.pre.r_h) for p in pts], [math.log(p.pre.N_c) for p in pts]]
        if any(abs(bend * _dd2(psis, v)) > INTERP_SAFETY * self.irt for v in logs):
            return None
        r_h, N_c = (math.exp(v[2] + w * (v[1] - v[2])) for v in logs)
        return self.q_of(new), Region2(r_h, N_c)

    def fallback(self):
        """Brent on ``psi`` at full tolerance over the whole bracket (met where ``T`` is
        within the integration noise of ``T_max``)."""
        memo = {}

        def F(psi):
            q, _, f, pre = self.F(psi, self.irt)
            memo[psi] = (q, pre)
            return f

        psi = brent(F, PSI_FAR, 0.0, 1e-3 * self.irt, fa=self.f_far, fb=-self.lyt, what="q")
        if psi in memo:
            return memo[psi]
        q = min(max(self.q_of(psi), math.nextafter(1.0, self.L)), math.nextafter(self.L, 1.0))
        return q, None  # at an end of the bracket: a fold, however thin


def _inside(lo, hi):
    """A point strictly inside the bracket: regula falsi if both ends are known, else halving."""
    (a, fa), (b, fb) = lo, hi
    if fa is not None and fb is not None and fb != fa:
        x = a - fa * (b - a) / (fb - fa)
        if a < x < b:
            return x
    return 0.5 * (a + b)


def _dd(x, y):
    """First divided difference through two points."""
    return (y[1] - y[0]) / (x[1] - x[0])


def _dd2(x, y):
    """Second divided difference through three points."""
    return (_dd(x[1:], y[1:]) - _dd(x[:2], y[:2])) / (x[2] - x[0])


def _inverse_quadratic(pts):
    """``psi`` where the quadratic ``psi(F)`` through ``pts = [(F_i, psi_i)]`` has ``F = 0``."""
    return _lagrange(pts, 0.0)


def _lagrange(pts, x):
    """The polynomial through ``pts = [(x_i, y_i)]`` at ``x``."""
    total = 0.0
    for i, (xi, yi) in enumerate(pts):
        w = yi
        for j, (xj, _) in enumerate(pts):
            if j != i:
                w *= (x - xj) / (xi - xj)
        total += w
    return total
