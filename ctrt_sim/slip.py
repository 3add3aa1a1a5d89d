"""Rate-dependent slip: an overdamped slip law solved as an index-1 DAE with IDA.

    eta * dr_c/dt = T_top(r_c) - exp(pi mu_k) T_bottom(r_c, q)     (differential)
    0 = T_ext(r_c, q) - T_push(t)                                   (algebraic)

``q = R_h/r_h`` is the hole's hoop stretch, the algebraic unknown that puts the
sheet in equilibrium at the current edge tension (DESIGN.md section 5;
tensions in T0, ``eta`` in T0 s per unit r_c). Root functions stop the
integration at re-stick (the driving force falls to zero: ``mu_c = mu_k``)
and at ejection (the fold has all but vanished: ``1 - q r_c = GAP_EJECT``).
Imported only by scenes with ``[slip]``.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from . import shooting as sh
from .equilibrium import equilibrium, state_from_q
from .errors import CtrtError, SolverError

GAP_EJECT = 1e-4  # 1 - R_h r_c / r_h: the fold is 1e-4 from vanishing


@dataclass
class SlipOutcome:
    rows: list  # (t, T_ext, r_c, Equilibrium)
    kind: str  # restick | ejection | end
    t: float
    T_ext: float
    r_c: float
    note: str


def rate_slip(scene, t_on: float, r_c0: float, t_out: list[float], kw: dict) -> SlipOutcome:
    """Integrate the slip from ``t_on`` with output at ``t_out`` (increasing, > t_on)."""
    from sksundae.ida import IDA

    mat, r_m = scene.material, scene.r_m
    eta, gain = scene.drag, math.exp(math.pi * scene.mu_k)
    push = scene.push
    tol = kw["rtol"]
    cache = {}

    def forces(r_c, q):
        key = (r_c, q)
        if key not in cache:
            T, _, N_c = sh.T_ext_of(mat, q, r_c, r_m, tol * 0.1)
            L = 1.0 / r_c
            cache.clear()
            cache[key] = (T, (mat.W1(L, L) - gain * N_c) / (4.0 * L))
        return cache[key]

    def resfn(t, y, yp, res):
        try:
            T, F = forces(y[0], y[1])
            res[0] = eta * yp[0] - F
            res[1] = T - push.T_ext(t)
        except (CtrtError, ZeroDivisionError, OverflowError, ValueError):
            res[0] = res[1] = np.nan

    def eventsfn(t, y, yp, events):
        try:
            events[0] = forces(y[0], y[1])[1]
        except (CtrtError, ZeroDivisionError, OverflowError, ValueError):
            events[0] = -1.0
        events[1] = 1.0 - y[1] * y[0] - GAP_EJECT

    eventsfn.terminal = [True, True]
    eventsfn.direction = [-1, -1]

    e0 = equilibrium(r_c0, push.T_ext(t_on), **kw)
    y0 = np.array([r_c0, e0.q])
    _, F0 = forces(r_c0, e0.q)
    yp0 = np.array([max(F0, 0.0) / eta, 0.0])
    t_end = push.duration
    tspan = np.array([t_on] + [t for t in t_out if t > t_on] or [t_on])
    if tspan[-1] < t_end:
        tspan = np.append(tspan, t_end)
    if len(tspan) < 2 or tspan[-1] <= t_on:
        return SlipOutcome([], "end", t_on, push.T_ext(t_on), r_c0, "push ended at onset")
    if len(tspan) == 2:  # IDA reports internal steps for 2 points: keep an output grid
        tspan = np.linspace(t_on, tspan[-1], 3)
    solver = IDA(
        resfn,
        algebraic_idx=[1],
        calc_initcond="yp0",
        rtol=max(tol, 1e-9),
        atol=max(tol, 1e-9) * 1e-2,
        eventsfn=eventsfn,
        num_events=2,
        max_num_steps=20000,
    )
    sol = solver.solve(tspan, y0, yp0)
    if sol.status < 0:
        raise SolverError(
            f"rate-dependent slip: IDA failed at t = {sol.t[-1]:.6g} s, r_c = {sol.y[-1, 0]:.6g}:"
            f" {sol.message}"
        )
    rows = []
    kw_state = dict(material=mat, r_m=r_m, rtol=tol)
    for t, (rc, q) in zip(sol.t[1:], sol.y[1:], strict=True):
        if sol.status == 2 and t >= sol.t_events[-1]:
            break
        rows.append((float(t), push.T_ext(t), float(rc), state_from_q(rc, q, **kw_state)))
    if sol.status == 2:
        te = float(sol.t_events[-1])
        rc, q = (float(v) for v in sol.y_events[-1])
        which = int(np.flatnonzero(sol.i_events[-1])[0])
        if which == 1:
            note = f"the fold vanished during rate-dependent slip (1 - R_h r_c/r_h = {GAP_EJECT:g})"
            return SlipOutcome(rows, "ejection", te, push.T_ext(te), rc, note)
        rows.append((te, push.T_ext(te), rc, state_from_q(rc, q, **kw_state)))
        return SlipOutcome(rows, "restick", te, push.T_ext(te), rc, "slip arrested (mu_c = mu_k)")
    rc = float(sol.y[-1, 0])
    return SlipOutcome(rows, "end", float(sol.t[-1]), push.T_ext(sol.t[-1]), rc, "end of push")
