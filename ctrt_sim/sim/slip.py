"""Rate-dependent slip: an overdamped slip law solved as an index-1 DAE with IDA.

    eta * dr_c/dt = T_top(r_c) - exp(pi mu_k) T_bottom(r_c, q)     (differential)
    0 = T_ext(r_c, q) - T_push(t)                                   (algebraic)

``q = R_h/r_h`` is the hole's hoop stretch, the algebraic unknown that puts the
sheet in equilibrium at the current edge tension (tensions in T0, ``eta`` in
T0 s per unit r_c). Root functions stop the integration at ejection (the fold has
all but vanished: ``1 - q r_c = GAP_EJECT``) and at re-stick.

**The re-stick rule.** The drive ``F = T_top - exp(pi mu_k) T_bottom`` can reach
zero in a finite time only while the push falls: at ``F = 0`` the slip speed is 0,
so ``dF/dt = (dF/dT_ext) dT_ext/dt``, negative only on a falling push (``mu_c`` rises
with ``T_ext``). There ``F`` crosses zero and the re-stick is that root, found to the
solver's tolerance. While the push rises ``F`` cannot reach zero. While it holds
(``T_ext`` constant) the slip is autonomous, ``eta dr_c/dt = F(r_c)``, and ``r_c`` only
tends to its fixed point ``r*``, the first ``r_c`` ahead where
``mu_c(r*, T_hold) = mu_k`` (found like the quasi-static cascade's re-stick), as
``exp(-t/tau)`` with ``tau = eta / |dF/dr_c|``: ``F`` never crosses zero and any time
read from ``F = 0`` would be set by solver error. So on a hold the slip is declared
arrested when ``r_c`` is within ``DR_STICK = 1e-5`` coin radii of ``r*`` (a slip-speed
floor ``v_stick = DR_STICK / tau`` r_c per s, derived from the scene): a root of the
distance ``r* - r_c - DR_STICK``, which is far larger than the solve's error, so its
time does not depend on ``dt`` and moves with ``rtol`` only by about
``tau error / DR_STICK``. The re-stick is reported at ``r*`` itself (the last
``DR_STICK`` of the approach is taken at once), so the ``r_c`` held is the fixed point.
Imported only by scenes with ``[slip]``.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ..errors import CtrtError, SolverError
from ..model import capstan
from ..model import shooting as sh
from ..model.equilibrium import equilibrium, state_from_q
from ..model.material import radial_tension
from .kinds import EventKind

GAP_EJECT = 1e-4  # 1 - R_h r_c / r_h: the fold is 1e-4 from vanishing
DR_STICK = 1e-5  # on a hold: arrested within this of the fixed point (coin radii)
ROOT_FORCE, ROOT_EJECT, ROOT_HOLD = range(3)  # the root functions


@dataclass
class SlipOutcome:
    """How a rate-dependent slip ended: ``rows`` ``(t, T_ext, r_c, Equilibrium)``, ``kind``
    (``EventKind.RESTICK``, ``EventKind.EJECTION``, or None: the push ended while slipping),
    where (``t`` s, ``T_ext`` T0, ``r_c``) and why (``note``)."""

    rows: list
    kind: EventKind | None
    t: float
    T_ext: float
    r_c: float
    note: str


class _SlipDAE:
    """Residual and root functions of the slip DAE in the form IDA wants (filled in place)."""

    SOLVE_FAILURES = (CtrtError, ZeroDivisionError, OverflowError, ValueError)

    def __init__(self, scene, tol, fixed_point=None):
        self.mat, self.r_m, self.eta, self.mu_k = scene.material, scene.r_m, scene.drag, scene.mu_k
        self.push, self.tol = scene.push, tol
        self.cache = {}
        self.fixed_point = fixed_point  # (r_c, T_hold) -> r* or None
        self.fixed: dict[int, float | None] = {}  # r* of each hold segment met

    def hold_gap(self, t, r_c):
        """``r* - r_c - DR_STICK`` on a hold segment (``r*`` its fixed point), else 1."""
        seg = self.push.segment_at(t)
        if self.fixed_point is None or seg.T_end != seg.T_start or seg.t1 == seg.t0:
            return 1.0
        i = self.push.segments.index(seg)
        if i not in self.fixed:
            self.fixed[i] = self.fixed_point(r_c, seg.T_end)
        r_star = self.fixed[i]
        return 1.0 if r_star is None else r_star - r_c - DR_STICK

    def forces(self, r_c, q):
        """``(T_ext, slip force)`` of the state ``(r_c, q)`` (the last one is cached)."""
        key = (r_c, q)
        if key not in self.cache:
            T, _, N_c = sh.T_ext_of(self.mat, q, r_c, self.r_m, self.tol * 0.1)
            T_bottom = radial_tension(N_c, 1.0 / r_c)
            F = capstan.slip_force(capstan.top_tension(self.mat, r_c), T_bottom, self.mu_k)
            self.cache = {key: (T, F)}
        return self.cache[key]

    def resfn(self, t, y, yp, res):
        try:
            T, F = self.forces(y[0], y[1])
            res[0] = self.eta * yp[0] - F
            res[1] = T - self.push.T_ext(t)
        except self.SOLVE_FAILURES:
            res[0] = res[1] = np.nan

    def eventsfn(self, t, y, yp, events):
        try:
            events[0] = self.forces(y[0], y[1])[1]  # re-stick: the driving force reaches 0
        except self.SOLVE_FAILURES:
            events[0] = -1.0
        events[1] = 1.0 - y[1] * y[0] - GAP_EJECT  # ejection: the fold all but gone
        events[2] = self.hold_gap(t, y[0])  # on a hold: next to the fixed point


def _tspan(t_on, t_out, t_end):
    tspan = np.array([t_on] + [t for t in t_out if t > t_on] or [t_on])
    if tspan[-1] < t_end:
        tspan = np.append(tspan, t_end)
    if len(tspan) == 2:  # IDA reports internal steps for 2 points: keep an output grid
        tspan = np.linspace(t_on, tspan[-1], 3)
    return tspan


def rate_slip(
    scene, t_on: float, r_c0: float, t_out: list[float], kw: dict, fixed_point=None
) -> SlipOutcome:
    """Integrate the slip from ``t_on`` with output at ``t_out`` (increasing, > t_on).

    Parameters
    ----------
    scene : Scene
        With ``drag`` set.
    t_on : float
        Onset time (s).
    r_c0 : float
        ``r_c`` at the onset.
    t_out : list of float
        Output times (s).
    kw : dict
        ``material, r_m, rtol`` for the equilibrium solves.
    fixed_point : callable, optional
        ``fixed_point(r_c, T_hold) -> r*`` or None: where a slip from ``r_c`` stops at a
        constant ``T_hold`` (``mu_c = mu_k``); without it a hold re-sticks only at ``F = 0``.

    Returns
    -------
    SlipOutcome
        Rows up to the end, how the slip ended (re-stick, ejection, end of push), and where.

    Raises
    ------
    SolverError
        IDA failed.
    """
    from sksundae.ida import IDA

    push, tol = scene.push, kw["rtol"]
    dae = _SlipDAE(scene, tol, fixed_point)
    tspan = _tspan(t_on, t_out, push.duration)
    if len(tspan) < 2 or tspan[-1] <= t_on:
        return SlipOutcome([], None, t_on, push.T_ext(t_on), r_c0, "push ended at onset")
    q0 = equilibrium(r_c0, push.T_ext(t_on), **kw).q
    F0 = dae.forces(r_c0, q0)[1]
    solver = IDA(
        dae.resfn,
        algebraic_idx=[1],
        calc_initcond="yp0",
        rtol=max(tol, 1e-9),
        atol=max(tol, 1e-9) * 1e-2,
        eventsfn=_Events(dae.eventsfn),
        num_events=3,
        max_num_steps=20000,
    )
    sol = solver.solve(tspan, np.array([r_c0, q0]), np.array([max(F0, 0.0) / scene.drag, 0.0]))
    if sol.status < 0:
        raise SolverError(
            f"rate-dependent slip: IDA failed at t = {sol.t[-1]:.6g} s, r_c = {sol.y[-1, 0]:.6g}:"
            f" {sol.message}"
        )
    return _outcome(sol, dae, dict(material=scene.material, r_m=scene.r_m, rtol=tol))


class _Events:
    """IDA's event function: all terminal, all on a falling crossing."""

    terminal = [True, True, True]
    direction = [-1, -1, -1]

    def __init__(self, fn):
        self.fn = fn

    def __call__(self, t, y, yp, events):
        self.fn(t, y, yp, events)


def _outcome(sol, dae, kw_state) -> SlipOutcome:
    push, rows = dae.push, []
    for t, (rc, q) in zip(sol.t[1:], sol.y[1:], strict=True):
        if sol.status == 2 and t >= sol.t_events[-1]:
            break
        rows.append((float(t), push.T_ext(t), float(rc), state_from_q(rc, q, **kw_state)))
    if sol.status == 2:
        te = float(sol.t_events[-1])
        rc, q = (float(v) for v in sol.y_events[-1])
        which = int(np.flatnonzero(sol.i_events[-1])[0])
        if which == ROOT_EJECT:
            note = f"the fold vanished during rate-dependent slip (1 - R_h r_c/r_h = {GAP_EJECT:g})"
            return SlipOutcome(rows, EventKind.EJECTION, te, push.T_ext(te), rc, note)
        note, T = "slip arrested (mu_c = mu_k)", push.T_ext(te)
        if which == ROOT_HOLD:  # at the fixed point, DR_STICK ahead
            note = f"slip arrested: the push holds and r_c is {DR_STICK:g} from where mu_c = mu_k"
            rc = dae.fixed[push.segments.index(push.segment_at(te))]
            rows.append((te, T, rc, equilibrium(rc, T, **kw_state)))
        else:
            rows.append((te, T, rc, state_from_q(rc, q, **kw_state)))
        return SlipOutcome(rows, EventKind.RESTICK, te, T, rc, note)
    rc = float(sol.y[-1, 0])
    return SlipOutcome(rows, None, float(sol.t[-1]), push.T_ext(sol.t[-1]), rc, "end of push")
