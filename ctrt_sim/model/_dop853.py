"""A small explicit Runge-Kutta integrator on plain Python floats.

Why not a library integrator for the shooting? On the 2-3 state region ODEs
interpreter overhead dominates: measured on this machine (see README,
"Speed"), scikit-sundae's CVODE costs ~400 us a solve, ``odeint`` ~200 us and
``solve_ivp`` ~2 ms, while this loop over floats costs ~100-200 us at the
same accuracy. The method is Dormand-Prince 8(5,3) (``DOP853``, Hairer,
Norsett & Wanner), with scipy's published coefficient table and scipy's
error norm, so its accuracy matches ``solve_ivp(method="DOP853")``.

``solve(f, t0, t1, y0, rtol, atol, t_eval)``: ``f(t, y) -> tuple`` of floats.
Output points in ``t_eval`` are hit exactly (the step is shortened to them).
"""

from __future__ import annotations

import math
from collections.abc import Callable, Sequence

from ..errors import SolverError

SAFETY = 0.9  # step-size controller: aim below the error bound (Hairer, Norsett & Wanner)
MIN_FACTOR = 0.2  # the step shrinks at most 5x after a rejection
MAX_FACTOR = 10.0  # and grows at most 10x after an acceptance
ERR_EXP = -1.0 / 8.0  # the controller's exponent for an 8th-order method
E3_WEIGHT = 0.01  # weight of the 3rd-order estimate in DOP853's combined error norm

_TABLE = None
_STEPPERS: dict[tuple[int, bool], Callable] = {}


def _table():
    global _TABLE
    if _TABLE is None:
        from scipy.integrate._ivp import dop853_coefficients as d

        n = d.N_STAGES
        A = [[float(x) for x in d.A[i, :i]] for i in range(n)]
        B = [float(x) for x in d.B]
        C = [float(x) for x in d.C[:n]]
        E3 = [float(x) for x in d.E3]
        E5 = [float(x) for x in d.E5]
        _TABLE = (n, A, B, C, E3, E5)
    return _TABLE


def _stepper(dim: int, vector: bool = False) -> Callable:
    """One DOP853 step for a ``dim``-state system, unrolled into straight-line code.

    Generic loops over the 12-stage table cost ~4 x the right-hand side itself
    on these tiny systems; the unrolled step does the same arithmetic with the
    zero coefficients dropped. Returns ``(y_new, f(t+h, y_new), e5, e3)``, the squared
    scaled norms of the two embedded error estimates.
    """
    key = (dim, vector)
    if key in _STEPPERS:
        return _STEPPERS[key]
    n, A, B, C, E3, E5 = _table()

    def comb(coefs, i):
        terms = [f"{c!r}*k{j}_{i}" for j, c in enumerate(coefs) if c != 0.0]
        return "(" + " + ".join(terms) + ")" if terms else "0.0"

    ks = lambda s: ", ".join(f"k{s}_{i}" for i in range(dim)) + ","  # noqa: E731
    src = ["def step(f, t, y, k0, h, rtol, atol):"]
    src.append(f"    {', '.join(f'y{i}' for i in range(dim))}, = y")
    src.append(f"    {ks(0)} = k0")
    for st in range(1, n):
        args = ", ".join(f"y{i} + h*{comb(A[st], i)}" for i in range(dim))
        src.append(f"    {ks(st)} = f(t + {C[st]!r}*h, ({args},))")
    src.append(f"    yn = ({', '.join(f'y{i} + h*{comb(B, i)}' for i in range(dim))},)")
    src.append(f"    {ks(n)} = f(t + h, yn)")
    # scaled squared error norms of the 5th- and 3rd-order estimates (scipy's DOP853 norm)
    for i in range(dim):
        mx = "maximum" if vector else "max"
        src.append(f"    s{i} = atol + rtol * {mx}(abs(y{i}), abs(yn[{i}]))")
    src.append("    e5 = " + " + ".join(f"({comb(E5, i)} / s{i}) ** 2" for i in range(dim)))
    src.append("    e3 = " + " + ".join(f"({comb(E3, i)} / s{i}) ** 2" for i in range(dim)))
    src.append(f"    return yn, ({ks(n)[:-1]},), e5, e3")
    ns: dict = {}
    if vector:
        import numpy as np

        ns["maximum"] = np.maximum
    exec(compile("\n".join(src), f"<dop853 step, {dim} states>", "exec"), ns)  # noqa: S102
    _STEPPERS[key] = ns["step"]
    return ns["step"]


class Solution:
    """Result of :func:`solve`: final state ``y``, states at ``t_eval`` and counts."""

    __slots__ = ("y", "ys", "nfev", "nsteps")

    def __init__(self, y, ys, nfev, nsteps):
        self.y, self.ys, self.nfev, self.nsteps = y, ys, nfev, nsteps


def _initial_step(f, t, y, k0, direction, span, rtol, atol):
    """The classic first-step estimate (Hairer, Norsett & Wanner I, II.4); one evaluation."""
    dim = len(y)
    sc0 = [atol + rtol * abs(v) for v in y]
    d0 = math.sqrt(sum((v / s) ** 2 for v, s in zip(y, sc0, strict=True)) / dim)
    d1 = math.sqrt(sum((v / s) ** 2 for v, s in zip(k0, sc0, strict=True)) / dim)
    h0 = 1e-6 if d0 < 1e-5 or d1 < 1e-5 else 0.01 * d0 / d1
    h0 = min(h0, span)
    k1 = f(t + direction * h0, tuple(v + direction * h0 * k for v, k in zip(y, k0, strict=True)))
    d2 = math.sqrt(sum(((a - b) / c) ** 2 for a, b, c in zip(k1, k0, sc0, strict=True)) / dim)
    d2 /= h0
    dm = max(d1, d2)
    h1 = max(1e-6, h0 * 1e-3) if dm <= 1e-15 else (0.01 / dm) ** (1.0 / 8.0)
    return min(100.0 * h0, h1, span)


def solve(
    f: Callable[[float, Sequence[float]], Sequence[float]],
    t0: float,
    t1: float,
    y0: Sequence[float],
    rtol: float = 1e-9,
    atol: float = 1e-12,
    t_eval: Sequence[float] | None = None,
    max_steps: int = 20000,
) -> Solution:
    """Integrate ``y' = f(t, y)`` from ``t0`` to ``t1`` (either direction) with DOP853."""
    n_st = _table()[0]
    y = tuple(float(v) for v in y0)
    dim = len(y)
    step = _stepper(dim)
    t = float(t0)
    span = float(t1) - t
    if span == 0.0:
        return Solution(y, [y] * len(t_eval or ()), 0, 0)
    direction = 1.0 if span > 0 else -1.0
    targets = list(t_eval or ()) + [float(t1)]
    ys = []
    k0 = tuple(f(t, y))
    nfev = 1
    h = _initial_step(f, t, y, k0, direction, abs(span), rtol, atol)
    nfev += 1
    steps = 0
    ti = 0
    while ti < len(targets):
        tgt = targets[ti]
        if (tgt - t) * direction <= 0.0:
            ys.append(y)
            ti += 1
            continue
        h_try = min(h, abs(tgt - t))
        hit = h_try == abs(tgt - t)
        while True:
            steps += 1
            if steps > max_steps:
                raise SolverError(f"integrator: more than {max_steps} steps near t = {t:.6g}")
            hs = h_try * direction
            y_new, k_new, e5, e3 = step(f, t, y, k0, hs, rtol, atol)
            t_new = tgt if hit else t + hs
            nfev += n_st
            if e5 == 0.0 and e3 == 0.0:
                err = 0.0
            else:
                err = h_try * e5 / math.sqrt((e5 + E3_WEIGHT * e3) * dim)
            if not math.isfinite(err):
                err = math.inf
            if err <= 1.0:
                fac = MAX_FACTOR if err == 0.0 else min(MAX_FACTOR, SAFETY * err**ERR_EXP)
                if not hit:
                    h = h_try * fac
                else:
                    h = max(h, h_try * fac) if fac > 1 else h_try * fac
                t, y, k0 = t_new, y_new, k_new
                break
            h_try *= max(MIN_FACTOR, SAFETY * err**ERR_EXP) if math.isfinite(err) else MIN_FACTOR
            hit = False
            if h_try < 1e-14 * max(1.0, abs(t)):
                raise SolverError(f"integrator: step size underflow at t = {t:.6g}, y = {y}")
        if t == tgt:
            ys.append(y)
            ti += 1
    return Solution(ys[-1], ys[:-1], nfev, steps)


def solve_batch(f, y0, rtol: float = 1e-9, atol: float = 1e-12, max_steps: int = 5000):
    """Integrate many copies of a system at once over ``s`` in ``[0, 1]`` (DOP853).

    ``y0`` is a tuple of equal-length numpy arrays (one array a state); ``f(s, y)``
    returns such a tuple. One step size serves the whole batch (set by the worst
    element), so each element meets the tolerance. Elements that turn non-finite
    stay ``nan`` and do not hold the others back. Returns the tuple of final arrays.
    """
    import numpy as np

    dim = len(y0)
    bstep = _stepper(dim, vector=True)
    y = tuple(np.asarray(v, dtype=float) for v in y0)
    s, h = 0.0, 0.02
    with np.errstate(all="ignore"):
        k0 = tuple(f(s, y))
        for _ in range(max_steps):
            if s >= 1.0:
                return y
            h = min(h, 1.0 - s)
            y_new, k_new, e5, e3 = bstep(f, s, y, k0, h, rtol, atol)
            den = np.sqrt((e5 + E3_WEIGHT * e3) * dim)
            errs = np.where(den > 0, h * e5 / np.where(den > 0, den, 1.0), 0.0)
            errs = errs[np.isfinite(errs)]
            err = float(errs.max()) if errs.size else 0.0
            if err <= 1.0:
                s += h
                y, k0 = y_new, k_new
                h *= MAX_FACTOR if err == 0.0 else min(MAX_FACTOR, SAFETY * err**ERR_EXP)
            else:
                h *= max(MIN_FACTOR, SAFETY * err**ERR_EXP)
                if h < 1e-12:
                    raise SolverError("batch integrator: step size underflow")
    raise SolverError(f"batch integrator: more than {max_steps} steps")
