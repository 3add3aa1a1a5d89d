"""A small explicit Runge-Kutta integrator on plain Python floats.

Why not a library integrator for the shooting? On the 2-3 state region ODEs
interpreter overhead dominates: measured on this machine (see README,
"Speed"), scikit-sundae's CVODE costs ~400 us a solve, ``odeint`` ~200 us and
``solve_ivp`` ~2 ms, while this loop over floats costs ~50-150 us at the
same accuracy. The method is Dormand-Prince 8(5,3) (``DOP853``, Hairer,
Norsett & Wanner) with its published coefficients (below, as literals: no
scipy import) and scipy's error norm, so its accuracy matches
``solve_ivp(method="DOP853")``.

``solve(f, t0, t1, y0, rtol, atol, t_eval)``: ``f(t, y) -> tuple`` of floats.
Output points in ``t_eval`` are hit exactly (the step is shortened to them).
The first step is a fixed fraction of the span (the controller corrects it in
one or two rejections), so an integration costs a few steps, not a ramp from a
tiny start. :func:`counts` tells how many integrations ran (the benchmark reads it).
"""

from __future__ import annotations

import math
from collections.abc import Callable, Sequence

from ..errors import SolverError

SAFETY = 0.9  # step-size controller: aim below the error bound (Hairer, Norsett & Wanner)
MIN_FACTOR = 0.2  # the step shrinks at most 5x after a rejection
STAGE_FAIL_FACTOR = 0.5  # ... and is halved when a trial stage left the domain
MAX_FACTOR = 10.0  # and grows at most 10x after an acceptance
ERR_EXP = -1.0 / 8.0  # the controller's exponent for an 8th-order method
REJECT_EXP = -1.0 / 5.0  # ... after a rejection (faster: a rejected long step is far off)
E3_WEIGHT = 0.01  # weight of the 3rd-order estimate in DOP853's combined error norm
# The first trial step, as a fraction of the span: FIRST_STEP_FRACTION at rtol =
# FIRST_STEP_RTOL, scaled as rtol^FIRST_STEP_EXP (a little faster than the rtol^(1/8) of
# an 8th-order step: the whole span in one step from rtol ~ 1e-4), at most 1.
FIRST_STEP_FRACTION = 0.25
FIRST_STEP_RTOL = 1e-8
FIRST_STEP_EXP = 1.0 / 6.0
UNDERFLOW = 1e-14  # smallest step, relative to max(1, |t|)
MAX_STEPS = 20000  # steps (accepted and rejected) per scalar integration
BATCH_MAX_STEPS = 5000  # rounds of batch steps
BATCH_NAN_STEP = 0.02  # below this step an element that turns non-finite is left as nan
BATCH_UNDERFLOW = 1e-12  # smallest step of the batch integrator

# Dormand-Prince 8(5,3): the coefficients as published (Hairer, Norsett & Wanner; the
# same decimal literals as scipy.integrate's DOP853 table, checked against it in the tests).
N_STAGES = 12
C = (
    0.0,
    0.526001519587677318785587544488e-01,
    0.789002279381515978178381316732e-01,
    0.118350341907227396726757197510,
    0.281649658092772603273242802490,
    0.333333333333333333333333333333,
    0.25,
    0.307692307692307692307692307692,
    0.651282051282051282051282051282,
    0.6,
    0.857142857142857142857142857142,
    1.0,
)
A = {  # row i: {j: a_ij}, the nonzero entries; row 12 holds the weights B
    1: {
        0: 5.26001519587677318785587544488e-2,
    },
    2: {
        0: 1.97250569845378994544595329183e-2,
        1: 5.91751709536136983633785987549e-2,
    },
    3: {
        0: 2.95875854768068491816892993775e-2,
        2: 8.87627564304205475450678981324e-2,
    },
    4: {
        0: 2.41365134159266685502369798665e-1,
        2: -8.84549479328286085344864962717e-1,
        3: 9.24834003261792003115737966543e-1,
    },
    5: {
        0: 3.7037037037037037037037037037e-2,
        3: 1.70828608729473871279604482173e-1,
        4: 1.25467687566822425016691814123e-1,
    },
    6: {
        0: 3.7109375e-2,
        3: 1.70252211019544039314978060272e-1,
        4: 6.02165389804559606850219397283e-2,
        5: -1.7578125e-2,
    },
    7: {
        0: 3.70920001185047927108779319836e-2,
        3: 1.70383925712239993810214054705e-1,
        4: 1.07262030446373284651809199168e-1,
        5: -1.53194377486244017527936158236e-2,
        6: 8.27378916381402288758473766002e-3,
    },
    8: {
        0: 6.24110958716075717114429577812e-1,
        3: -3.36089262944694129406857109825,
        4: -8.68219346841726006818189891453e-1,
        5: 2.75920996994467083049415600797e1,
        6: 2.01540675504778934086186788979e1,
        7: -4.34898841810699588477366255144e1,
    },
    9: {
        0: 4.77662536438264365890433908527e-1,
        3: -2.48811461997166764192642586468,
        4: -5.90290826836842996371446475743e-1,
        5: 2.12300514481811942347288949897e1,
        6: 1.52792336328824235832596922938e1,
        7: -3.32882109689848629194453265587e1,
        8: -2.03312017085086261358222928593e-2,
    },
    10: {
        0: -9.3714243008598732571704021658e-1,
        3: 5.18637242884406370830023853209,
        4: 1.09143734899672957818500254654,
        5: -8.14978701074692612513997267357,
        6: -1.85200656599969598641566180701e1,
        7: 2.27394870993505042818970056734e1,
        8: 2.49360555267965238987089396762,
        9: -3.0467644718982195003823669022,
    },
    11: {
        0: 2.27331014751653820792359768449,
        3: -1.05344954667372501984066689879e1,
        4: -2.00087205822486249909675718444,
        5: -1.79589318631187989172765950534e1,
        6: 2.79488845294199600508499808837e1,
        7: -2.85899827713502369474065508674,
        8: -8.87285693353062954433549289258,
        9: 1.23605671757943030647266201528e1,
        10: 6.43392746015763530355970484046e-1,
    },
    12: {
        0: 5.42937341165687622380535766363e-2,
        5: 4.45031289275240888144113950566,
        6: 1.89151789931450038304281599044,
        7: -5.8012039600105847814672114227,
        8: 3.1116436695781989440891606237e-1,
        9: -1.52160949662516078556178806805e-1,
        10: 2.01365400804030348374776537501e-1,
        11: 4.47106157277725905176885569043e-2,
    },
}
B = A[N_STAGES]
# the 3rd-order error weights: B minus these (stage 12, the new point, has weight 0)
_E3_SHIFT = {
    0: 0.244094488188976377952755905512,
    8: 0.733846688281611857341361741547,
    11: 0.220588235294117647058823529412e-1,
}
E3 = {j: B.get(j, 0.0) - _E3_SHIFT.get(j, 0.0) for j in range(N_STAGES)}
E5 = {  # the 5th-order error weights
    0: 0.1312004499419488073250102996e-1,
    5: -0.1225156446376204440720569753e1,
    6: -0.4957589496572501915214079952,
    7: 0.1664377182454986536961530415e1,
    8: -0.3503288487499736816886487290,
    9: 0.3341791187130174790297318841,
    10: 0.8192320648511571246570742613e-1,
    11: -0.2235530786388629525884427845e-1,
}

_TABLE = None
_STEPPERS: dict[tuple[int, bool], Callable] = {}
_COUNTS = {"integrations": 0, "rhs_evaluations": 0, "batch_integrations": 0, "batch_steps": 0}


def counts() -> dict:
    """How much integrating this process has done so far.

    Returns
    -------
    dict
        ``integrations`` (scalar :func:`solve` calls), ``rhs_evaluations`` (their
        right-hand-side calls), ``batch_integrations`` and ``batch_steps``
        (:func:`solve_batch` calls and their steps). Take differences around a run.
    """
    return dict(_COUNTS)


def _table():
    """The table as dense lists: ``(n, A rows, B, C, E3, E5)`` (error weights of length n + 1)."""
    global _TABLE
    if _TABLE is None:
        n = N_STAGES
        rows = [[A.get(i, {}).get(j, 0.0) for j in range(i)] for i in range(n)]
        dense = [[d.get(j, 0.0) for j in range(n + 1)] for d in (E3, E5)]
        _TABLE = (n, rows, [B.get(j, 0.0) for j in range(n)], list(C), dense[0], dense[1])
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
    n, A_, B_, C_, E3_, E5_ = _table()

    def comb(coefs, i):
        terms = [f"{c!r}*k{j}_{i}" for j, c in enumerate(coefs) if c != 0.0]
        return "(" + " + ".join(terms) + ")" if terms else "0.0"

    ks = lambda s: ", ".join(f"k{s}_{i}" for i in range(dim)) + ","  # noqa: E731
    src = ["def step(f, t, y, k0, h, rtol, atol):"]
    src.append(f"    {', '.join(f'y{i}' for i in range(dim))}, = y")
    src.append(f"    {ks(0)} = k0")
    for st in range(1, n):
        args = ", ".join(f"y{i} + h*{comb(A_[st], i)}" for i in range(dim))
        src.append(f"    {ks(st)} = f(t + {C_[st]!r}*h, ({args},))")
    src.append(f"    yn = ({', '.join(f'y{i} + h*{comb(B_, i)}' for i in range(dim))},)")
    src.append(f"    {ks(n)} = f(t + h, yn)")
    # scaled squared error norms of the 5th- and 3rd-order estimates (scipy's DOP853 norm)
    for i in range(dim):
        mx = "maximum" if vector else "max"
        src.append(f"    s{i} = atol + rtol * {mx}(abs(y{i}), abs(yn[{i}]))")
    src.append("    e5 = " + " + ".join(f"({comb(E5_, i)} / s{i}) ** 2" for i in range(dim)))
    src.append("    e3 = " + " + ".join(f"({comb(E3_, i)} / s{i}) ** 2" for i in range(dim)))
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


def _error(h, e5, e3, dim):
    """DOP853's combined error norm from the squared scaled norms (scipy's formula)."""
    if e5 == 0.0 and e3 == 0.0:
        return 0.0
    err = h * e5 / math.sqrt((e5 + E3_WEIGHT * e3) * dim)
    return err if math.isfinite(err) else math.inf


def _grow(err):
    """Step factor after an accepted step with error ``err <= 1``."""
    return MAX_FACTOR if err == 0.0 else min(MAX_FACTOR, SAFETY * err**ERR_EXP)


def _shrink(err):
    """Step factor after a rejected step with error ``err > 1`` (``inf``: a failed stage)."""
    return max(MIN_FACTOR, SAFETY * err**REJECT_EXP) if math.isfinite(err) else MIN_FACTOR


def solve(
    f: Callable[[float, Sequence[float]], Sequence[float]],
    t0: float,
    t1: float,
    y0: Sequence[float],
    rtol: float = 1e-9,
    atol: float = 1e-12,
    t_eval: Sequence[float] | None = None,
    max_steps: int = MAX_STEPS,
    first_step: float | None = None,
    reject: tuple[type[BaseException], ...] = (),
) -> Solution:
    """Integrate ``y' = f(t, y)`` from ``t0`` to ``t1`` (either direction) with DOP853.

    Parameters
    ----------
    f : callable
        ``f(t, y) -> tuple`` of floats.
    t0, t1 : float
        The span.
    y0 : sequence of float
        The state at ``t0`` (``f`` must accept it: errors there propagate).
    rtol, atol : float
        Tolerances of scipy's DOP853 error norm.
    t_eval : sequence of float, optional
        Output points (hit exactly), in the direction of integration.
    max_steps : int
        Accepted plus rejected steps before giving up.
    first_step : float, optional
        The first trial step; default a fraction of the span that grows with ``rtol``
        (``FIRST_STEP_FRACTION`` at ``FIRST_STEP_RTOL``).
    reject : tuple of exception classes
        Errors that ``f`` raises at a trial stage outside its domain: they reject
        the step (which is retried shorter) instead of propagating. When the step
        cannot shrink any further, the last of them is raised.

    Returns
    -------
    Solution

    Raises
    ------
    SolverError
        Too many steps, or a step-size underflow.
    """
    y = tuple(map(float, y0))
    dim = len(y)
    step = _STEPPERS.get((dim, False)) or _stepper(dim)
    t = float(t0)
    span = float(t1) - t
    _COUNTS["integrations"] += 1
    if span == 0.0:
        return Solution(y, [y] * len(t_eval or ()), 0, 0)
    direction = 1.0 if span > 0 else -1.0
    targets = [*t_eval, float(t1)] if t_eval else (float(t1),)
    ys = []
    k0 = tuple(f(t, y))
    if first_step is None:
        first_step = abs(span) * FIRST_STEP_FRACTION * (rtol / FIRST_STEP_RTOL) ** FIRST_STEP_EXP
    h = first_step if first_step < abs(span) else abs(span)
    nfev = steps = 0
    for tgt in targets:
        while (tgt - t) * direction > 0.0:
            left = abs(tgt - t)
            h_try, hit = (h, False) if h < left else (left, True)
            failure, rejected = None, False  # after a rejection the next step does not grow
            while True:
                steps += 1
                if steps > max_steps:
                    raise SolverError(f"integrator: more than {max_steps} steps near t = {t:.6g}")
                try:
                    y_new, k_new, e5, e3 = step(f, t, y, k0, h_try * direction, rtol, atol)
                    err = _error(h_try, e5, e3, dim)
                    failure = None
                except reject as exc:  # a trial stage outside the domain: a rejected step
                    failure, err = exc, math.inf
                if err <= 1.0:
                    fac = min(1.0, _grow(err)) if rejected else _grow(err)
                    h = h_try * fac if not hit or fac <= 1.0 else max(h, h_try * fac)
                    t, y, k0 = tgt if hit else t + h_try * direction, y_new, k_new
                    break
                if failure is not None and err == math.inf:  # no error estimate: halve
                    h_try *= STAGE_FAIL_FACTOR
                else:
                    h_try *= _shrink(err)
                    rejected = True
                hit = False
                if h_try < UNDERFLOW * max(1.0, abs(t)):
                    if failure is not None:
                        raise failure
                    at = ", ".join(f"{v:.4g}" for v in y)
                    raise SolverError(f"integrator: step size underflow at t = {t:.6g}, y = ({at})")
        ys.append(y)
    nfev = 1 + N_STAGES * steps
    _COUNTS["rhs_evaluations"] += nfev
    return Solution(y, ys[:-1], nfev, steps)


def _first_fraction(rtol: float) -> float:
    """The batch integrator's first trial step on ``s`` in ``[0, 1]`` at tolerance ``rtol``."""
    return min(1.0, FIRST_STEP_FRACTION * (rtol / FIRST_STEP_RTOL) ** FIRST_STEP_EXP)


def _grow_all(err):
    import numpy as np

    return np.where(err == 0.0, MAX_FACTOR, np.minimum(MAX_FACTOR, SAFETY * err**ERR_EXP))


def _shrink_all(err):
    import numpy as np

    return np.where(np.isfinite(err), np.maximum(MIN_FACTOR, SAFETY * err**REJECT_EXP), MIN_FACTOR)


def solve_batch(
    f,
    y0,
    rtol: float = 1e-9,
    atol: float = 1e-12,
    params=(),
    max_steps: int = BATCH_MAX_STEPS,
):
    """Integrate many copies of a system at once over ``s`` in ``[0, 1]`` (DOP853).

    Parameters
    ----------
    f : callable
        ``f(s, y, p) -> tuple`` of arrays: ``s`` an array (one value per element), ``y``
        a tuple of state arrays, ``p`` the tuple ``params`` for the same elements.
    y0 : tuple of ndarray
        Initial states, one equal-length array per state.
    rtol, atol : float or ndarray
        Tolerances (scipy's DOP853 norm), met by every element: one for all, or one per
        element (kept aligned as elements finish, like ``params``).
    params : tuple of ndarray
        Per-element parameters of ``f`` (kept aligned as elements finish).
    max_steps : int
        Rounds of steps before giving up.

    Returns
    -------
    tuple of ndarray
        The states at ``s = 1``.

    Notes
    -----
    Each element has its own step size and error control, and leaves the batch when it
    arrives, so an easy trajectory does not pay for a hard one. An element that turns
    non-finite rejects its step while the step is longer than ``BATCH_NAN_STEP``; below
    that it ends as ``nan`` and does not hold the others back.
    """
    import numpy as np

    dim = len(y0)
    bstep = _stepper(dim, vector=True)
    y = tuple(np.array(v, dtype=float) for v in y0)
    out = [v.copy() for v in y]
    p = tuple(np.broadcast_to(np.asarray(v, dtype=float), y[0].shape).copy() for v in params)
    per_element = np.ndim(rtol) > 0 or np.ndim(atol) > 0
    tol = tuple(np.broadcast_to(np.asarray(v, dtype=float), y[0].shape) for v in (rtol, atol))
    live = np.isfinite(sum(y))  # a non-finite start ends as nan at once
    for v in out:
        v[~live] = np.nan
    idx = np.flatnonzero(live)
    y, p, tol = (tuple(v[idx] for v in x) for x in (y, p, tol))
    if not per_element:
        tol = (rtol, atol)
    s = np.zeros(idx.size)
    if per_element:  # the first trial step of each distinct tolerance
        rts, inv = np.unique(tol[0], return_inverse=True)
        h = np.array([_first_fraction(float(r)) for r in rts], dtype=float)[inv.ravel()]
    else:
        h = np.full(idx.size, _first_fraction(rtol))
    _COUNTS["batch_integrations"] += 1
    with np.errstate(all="ignore"):
        k0 = tuple(f(s, y, p))
        for i in range(max_steps):
            if not idx.size:
                _COUNTS["batch_steps"] += i
                return tuple(out)
            h = np.minimum(h, 1.0 - s)
            y_new, k_new, e5, e3 = bstep(lambda t, v, p=p: f(t, v, p), s, y, k0, h, *tol)
            den = np.sqrt((e5 + E3_WEIGHT * e3) * dim)
            err = np.where(den > 0, h * e5 / np.where(den > 0, den, 1.0), 0.0)
            bad = ~np.isfinite(err)
            dead = bad & (h <= BATCH_NAN_STEP)  # non-finite even on a short step: it stays nan
            acc = (err <= 1.0) | dead
            fin = dead | (acc & (h >= 1.0 - s))
            s = np.where(acc, s + h, s)
            y = tuple(np.where(acc, a, b) for a, b in zip(y_new, y, strict=True))
            k0 = tuple(np.where(acc, a, b) for a, b in zip(k_new, k0, strict=True))
            h = h * np.where(err <= 1.0, _grow_all(err), _shrink_all(err))
            if np.any(~acc & (h < BATCH_UNDERFLOW)):
                raise SolverError("batch integrator: step size underflow")
            if fin.any():
                for j in range(dim):
                    out[j][idx[fin]] = np.where(dead[fin], np.nan, y[j][fin])
                keep = ~fin
                idx, s, h = idx[keep], s[keep], h[keep]
                y, k0, p = (tuple(v[keep] for v in x) for x in (y, k0, p))
                if per_element:
                    tol = tuple(v[keep] for v in tol)
    raise SolverError(f"batch integrator: more than {max_steps} steps")
