"""The push simulator: quasi-static time stepping with exact stick-slip events.

The run is a sequence of phases, each ended by an event found exactly (never at
an output sample, so event times do not depend on ``dt``):

- **stick**: ``r_c`` frozen; the rubber holds while ``T_ext(t) <= T_release(r_c)``
  (``mu_c`` rises with ``T_ext``). The onset is the first instant the push
  profile rises above the release tension (linear inversion of the segment).
- **slip** (quasi-static, :mod:`ctrt_sim.sim.cascade`): at frozen ``T_ext``, ``r_c``
  runs to the first re-stick (``mu_c`` falls to ``mu_k``) or to the ejection
  (``T_max(r_c) = T_ext``); with ``[slip] drag`` the rate-dependent DAE
  (:mod:`ctrt_sim.sim.slip`) runs instead, while the push goes on.
- **creep** (:mod:`ctrt_sim.sim.creep`): on a falling branch of ``mu_c(r_c)`` a slip
  that stops within :data:`DR_MERGE` of where it started is creep: ``r_c``
  follows ``mu_c(r_c, T_ext(t)) = mu_s`` while the push rises, until the push
  stops rising (``creep_end``) or the least ``mu_c`` along ``r_c`` reaches ``mu_k``
  (the creep runs away: ``slip_start``, then the slip).

Events: ``slip_start``, ``restick``, ``ejection``, ``back_slip``, ``creep_start``,
``creep_end`` (:class:`~ctrt_sim.sim.kinds.EventKind`). Units: s, coin radii, T0 = 4 G h0.

Rules that make the events independent of ``rtol`` and ``dt``:

- **no chatter**: after a re-stick at tension ``T_rs`` the next onset needs the push to
  rise above ``T_rs (1 + TIE_RTOL rtol)`` as well as above the release tension (a new
  slip at the same ``r_c`` needs a real change of the drive, not solver noise);
- **Zeno guard**: :data:`ZENO_EVENTS` events within :data:`ZENO_DT` of the push's
  duration and :data:`ZENO_DR` in ``r_c`` stop the run with a :class:`SolverError`
  (never a hang); every loop over phases is bounded (:data:`MAX_PHASES`).
- the slip's start and a re-stick compare ``mu_c`` with ``mu_k`` within the solves'
  error (:func:`ctrt_sim.sim.cascade.mu_tie`), so a falling branch that starts at the
  slip is found at every ``rtol``.
"""

from __future__ import annotations

import bisect
import enum
import math
from dataclasses import dataclass

from .. import _progress
from ..errors import (
    BeyondLimitError,
    CannotHoldError,
    CtrtError,
    LimitPointError,
    NotRealizableError,
    SolverError,
)
from ..model import capstan
from ..model.batch import rim_radius_batch
from ..model.material import Material
from . import cascade, creep
from ._sheet import Sheet
from .kinds import EventKind, Phase, StopReason
from .result import Event, Result
from .scene import Scene

DR_MERGE = 1e-3  # slips that move r_c by less than this are creep (bounds the event count)
N_SUB = 40  # sub-states drawn through a long slip
DR_DRAW = 0.05  # a slip this long in r_c gets all N_SUB sub-states; shorter ones fewer
T_TIE = 1e-12  # T_ext this close to the release tension is the release tension
MODEL_LIMIT = StopReason.NOT_REALIZABLE
N_BATCH = 200  # a stick phase with this many output steps is solved as one batch
MAX_PHASES = 100_000  # a guard: every phase ends at an event that moves time or r_c on
ZENO_EVENTS = 50  # this many events ...
ZENO_DT = 1e-4  # ... within this fraction of the push's duration ...
ZENO_DR = 1e-6  # ... and this range of r_c (coin radii) are a Zeno sequence: an error


class Mode(enum.Enum):
    """What the stepper does next."""

    STICK = "stick"
    CREEP = "creep"
    END = "end"


@dataclass(frozen=True)
class Next:
    """The phase that comes next: from time ``t`` (s) at ``r_c`` in ``mode``; ``level`` a
    known onset tension (T0) to use instead of the release tension, ``floor`` a tension
    (T0) the push must rise above before the next onset (after a re-stick)."""

    t: float
    r_c: float
    mode: Mode
    level: float | None = None
    floor: float = -math.inf


class Stepper:
    """Runs one scene. Holds the stepping state; the physics lives in pure functions."""

    def __init__(self, scene: Scene, n_sub: int = N_SUB):
        self.sc, self.n_sub = scene, n_sub
        self.push = scene.push
        self.sheet = Sheet(scene)
        self.res = Result(scene)
        self.q = None
        n = max(1, math.ceil(self.push.duration / scene.dt - 1e-9))
        self.times = [min(k * scene.dt, self.push.duration) for k in range(n + 1)]
        self.bar = _progress.bar(scene.name, len(self.times) - 1, "steps")

    # -- records ---------------------------------------------------------------------------
    def row(self, t, T, r_c, e, phase, rim=None):
        """One row of the time series (``e`` the state, None after ejection; ``rim`` its
        ``R(r_m)`` when known)."""
        sc = self.sc
        r = {
            "t_s": float(t),
            "step": sc.push.step_at(t),
            "T_ext_T0": float(T),
            "r_c": float(r_c),
            "r_h": None if e is None else float(e.r_h),
            "R_h": None if e is None else float(e.R_h),
            "mu_c": None if e is None else float(e.mu_c),
            "phase": phase,
        }
        if sc.units:
            T0 = sc.units.T0_N_per_m
            r["T_ext_N_per_m"] = float(T) * T0
            r["edge_force_N"] = (
                None
                if e is None
                else capstan.edge_force_N(
                    T, T0, e.rim_radius() if rim is None else rim, sc.units.coin_radius_mm
                )
            )
        self.res.rows.append(r)
        self.res.states.append(e)
        self.bar.update_to(bisect.bisect_right(self.times, t) - 1)  # output steps done by t

    def event(self, kind, t, T, r_c, note=""):
        self.res.events.append(Event(kind, float(t), float(T), float(r_c), note))

    def solve(self, r_c, T):
        """The state at ``(r_c, T)``, warm-started: ``q = R_h/r_h`` predicted from the last
        two states at the same ``r_c`` (linear in ``T_ext``), else the last one."""
        e = self.sheet.state(r_c, T, q_guess=self._predict_q(r_c, T))
        self.q = (r_c, T, e.q, self.q if self.q and self.q[0] == r_c else None)
        return e

    def _predict_q(self, r_c, T):
        if not self.q or self.q[0] != r_c:
            return None
        _, T1, q1, older = self.q
        if older is None or older[1] == T1:
            return q1
        _, T0, q0, _ = older
        return q1 + (q1 - q0) * (T - T1) / (T1 - T0)

    def out_times(self, t0, t1, first=False, last=False):
        """Output times in ``(t0, t1)``, with ``t0`` when ``first`` and ``t1`` when ``last``."""
        ts = [t for t in self.times if t0 < t < t1 or (first and t == t0 < t1)]
        if last and (not ts or ts[-1] < t1):
            ts.append(t1)
        return ts

    # -- the run ---------------------------------------------------------------------------
    def run(self) -> Result:
        res = self.res
        try:
            self._loop()
        except (NotRealizableError, BeyondLimitError) as err:
            res.stop_reason = MODEL_LIMIT
            res.error = f"{self._stop_where()}: {err}{_instead(err, self.sc)}"
        except CtrtError as err:
            res.stop_reason = StopReason.ERROR
            res.error = f"solve failed {self._stop_where()}: {err}"
        finally:
            self.bar.close(StopReason(res.stop_reason).words)
        return res

    def _stop_where(self):
        last = self.res.rows[-1] if self.res.rows else None
        if last is None:
            return f"at t = 0 s, r_c = {self.sc.r_c:.6g}"
        return (
            f"after t = {last['t_s']:.6g} s (output row {len(self.res.rows)}, push step "
            f"{last['step']}), r_c = {last['r_c']:.6g}, T_ext = {last['T_ext_T0']:.6g} T0"
        )

    def _loop(self):
        nxt, first = Next(0.0, self.sc.r_c, Mode.STICK), True
        for _ in range(MAX_PHASES):
            if nxt.mode is Mode.END:
                return
            nxt = self._stick(nxt, first) if nxt.mode is Mode.STICK else self._creep(nxt)
            first = False
            self._zeno()
        raise SolverError(f"more than {MAX_PHASES} stick, slip and creep phases")

    def _zeno(self):
        """Raise :class:`SolverError` on a Zeno sequence: :data:`ZENO_EVENTS` events within
        :data:`ZENO_DT` of the push's duration and :data:`ZENO_DR` in ``r_c``."""
        ev = self.res.events[-ZENO_EVENTS:]
        if len(ev) < ZENO_EVENTS:
            return
        dt = ev[-1].t - ev[0].t
        dr = max(e.r_c for e in ev) - min(e.r_c for e in ev)
        if dt <= ZENO_DT * max(self.push.duration, 1.0) and dr <= ZENO_DR:
            raise SolverError(
                f"Zeno sequence: {ZENO_EVENTS} events within {dt:.3g} s and {dr:.3g} in r_c "
                f"(t = {ev[-1].t:.9g} s, r_c = {ev[-1].r_c:.9g}); the events would be set "
                "by solver noise"
            )

    # -- stick -----------------------------------------------------------------------------
    def _release(self, r_c):
        """``(release tension or None, limit or None)``: None when the pocket cannot hold
        at rest; a limit when the state at release is not realizable (the run stops there)."""
        try:  # a rest state the bottom tension wins (mu_c < -mu_s) back-slips in _stick
            return self.sheet.release(r_c, self.sc.mu_s), None
        except CannotHoldError:
            return None, None
        except NotRealizableError:
            return math.inf, self.sheet.valid_limit(r_c)

    def _stick(self, nxt, first):
        push, t0, r_c, level = self.push, nxt.t, nxt.r_c, nxt.level
        limit = None
        if level is None:
            level, limit = self._release(r_c)
        if level is None:  # cannot hold even at rest: slips at once
            t_on, note = t0, "the pocket cannot hold even at rest (mu_c > mu_s at T_ext = 0)"
        else:
            level = max(level, nxt.floor)
            t_on, note = push.first_exceed(min(level, limit or math.inf), t0), "mu_c reached mu_s"
        t_stop = push.duration if t_on is None else t_on
        times = self.out_times(t0, t_stop, first=first, last=t_on is None)
        Ts = [push.T_ext(t) for t in times]
        states, failure = self._stick_states(r_c, Ts)
        rims = self._rims(states) if self.sc.units and states and failure is None else None
        for k, (t, T, e) in enumerate(zip(times, Ts, states, strict=False)):
            if e.mu_c < -self.sc.mu_s:  # the bottom tension wins: back-slip
                return self._back_slip(t, T, r_c)
            self.row(t, T, r_c, e, Phase.STICK, None if rims is None else float(rims[k]))
        if failure is not None:  # the rows before it are kept
            raise failure
        if t_on is None:
            self.res.stop_reason = StopReason.END_OF_PUSH
            return Next(t_stop, r_c, Mode.END)
        if limit is not None and level > limit:  # the model's limit comes first
            raise NotRealizableError(
                f"at r_c = {r_c:.6g} the fold is not realizable above T_ext = {limit:.6g} T0, "
                "below the tension that would make it slip"
            )
        T_on = push.T_ext(t_on)
        if level is not None and abs(T_on - level) <= T_TIE * max(1.0, level):
            T_on = level
        if self.sc.drag is not None:
            return self._rate_slip(t_on, T_on, r_c, note)
        return self._slip(t_on, T_on, r_c, note)

    def _stick_states(self, r_c, Ts):
        """The states of a stick phase (``r_c`` frozen) and the error that stopped them
        (None): all at once with the batch solver when there are many (:data:`N_BATCH`),
        else one by one, warm-started, so that a failure keeps the states before it."""
        if len(Ts) >= N_BATCH:
            return self.sheet.states_at(r_c, Ts), None
        out = []
        for T in Ts:
            try:
                out.append(self.solve(r_c, T))
            except CtrtError as err:
                return out, err
        return out, None

    def _rims(self, states):
        """``R(r_m)`` of many states at once (for the edge force with ``[units]``)."""
        return rim_radius_batch([e.r_h for e in states], [e.R_h for e in states], **self.sheet.kw)

    def _back_slip(self, t, T, r_c):
        self.event(EventKind.BACK_SLIP, t, T, r_c, "T_bottom > T_top exp(pi mu_s)")
        r_new = cascade.resolve_backward(r_c, lambda x: self.sheet.mu(x, T), self.sc.mu_k)
        if r_new is None:
            raise NotRealizableError(
                f"the back-slip from r_c = {r_c:.6g} at T_ext = {T:.6g} T0 does not stop: "
                f"mu_c stays below -mu_k = {-self.sc.mu_k:g} down to r_c = {cascade.R_C_MIN:g} "
                "(the rubber slides off the coin's top), which the model does not describe"
            )
        self.event(EventKind.RESTICK, t, T, r_new, "kinetic friction holds (mu_c = -mu_k)")
        self.row(t, T, r_new, self.solve(r_new, T), Phase.SLIP)
        return Next(t, r_new, Mode.STICK)

    # -- slip at frozen T_ext --------------------------------------------------------------
    def _slip(self, t, T, r0, note, runaway=False):
        """The quasi-static slip from ``r0`` at frozen ``T``; returns the next phase.

        A ``runaway`` slip (from a creep whose least ``mu_c`` reached ``mu_k``) passes
        that minimum: it cannot stop where it started, nor at a minimum touching ``mu_k``.
        """
        sc = self.sc
        r_ej = self.sheet.ejection_r_c(T, r0)
        if r_ej - r0 < DR_MERGE:  # T_ext has reached T_max: the fold vanishes under the push
            return self._eject(
                t,
                T,
                r_ej,
                f"the fold vanished: T_ext reached T_max(r_c) "
                f"= {T:.6g} T0 (mu_c <= mu_s until then)",
            )
        tie = self.sheet.tie
        skip, margin = (DR_MERGE, tie) if runaway else (0.0, 0.0)
        res = cascade.resolve_forward(
            r0, lambda x: self.sheet.mu(x, T), r_ej, sc.mu_k, skip=skip, margin=margin, tie=tie
        )
        if res.kind is EventKind.RESTICK and res.r_end - r0 < DR_MERGE:
            self.event(EventKind.CREEP_START, t, T, r0, f"{note}; mu_c falls as r_c grows: creep")
            self.row(t, T, r0, self.solve(r0, T), Phase.CREEP)
            return Next(t, r0, Mode.CREEP)
        self.event(EventKind.SLIP_START, t, T, r0, note)
        self._draw_slip(t, T, r0, res.r_end, res.kind is EventKind.EJECTION)
        if res.kind is EventKind.EJECTION:
            return self._eject(t, T, r_ej, "no folded equilibrium left (T_ext >= T_max)")
        self.event(EventKind.RESTICK, t, T, res.r_end, "kinetic friction holds (mu_c = mu_k)")
        self.row(t, T, res.r_end, self.solve(res.r_end, T), Phase.SLIP)
        return self._restuck(t, T, res.r_end)

    def _restuck(self, t, T, r_c):
        """The stick phase after a re-stick at ``(t, T, r_c)``: its onset needs the push to
        rise above ``T (1 + TIE_RTOL rtol)`` (no chatter on solver noise)."""
        return Next(t, r_c, Mode.STICK, floor=T * (1.0 + cascade.TIE_RTOL * self.sc.rtol))

    def _draw_slip(self, t, T, r0, r1, to_ejection):
        """Sub-states of a slip for drawing (chosen after the events are known)."""
        n = max(3, min(self.n_sub, math.ceil(self.n_sub * (r1 - r0) / DR_DRAW)))
        for x in cascade.draw_points(r0, r1, n):
            try:
                e = self.sheet.state(x, T)
            except NotRealizableError:
                raise
            except CtrtError:  # a fold too thin to solve, just before the ejection
                if to_ejection:
                    break
                raise
            self.row(t, T, x, e, Phase.SLIP)
        self.q = None

    def _eject(self, t, T, r_c, note):
        self.event(EventKind.EJECTION, t, T, r_c, note)
        self.row(t, T, r_c, None, Phase.EJECTED)
        self.res.stop_reason = StopReason.EJECTION
        return Next(t, r_c, Mode.END)

    # -- creep -----------------------------------------------------------------------------
    def _creep(self, nxt):
        """Creep from ``(nxt.t, nxt.r_c)`` while the push rises; returns the next phase."""
        push, sheet, sc, t0, r_c = self.push, self.sheet, self.sc, nxt.t, nxt.r_c
        t1 = push.rise_end(t0)
        T0, T1 = push.T_ext(t0), push.T_ext(t1)

        def g(T):  # the least mu_c beyond r_c, against mu_k: >= 0 means runaway
            r_end = sheet.ejection_r_c(T, r_c)
            return creep.least_mu(lambda x: sheet.mu(x, T), r_c, r_end)[1] - sc.mu_k

        T_run = creep.runaway_tension(g, T0, T1) if t1 > t0 else None
        t_stop = t1 if T_run is None else push.first_reach(T_run, t0, t1)
        r_c = self._creep_rows(t0, t_stop, r_c)
        if T_run is not None:
            why = "runaway: the least mu_c along r_c reached mu_k"
            self.event(EventKind.CREEP_END, t_stop, T_run, r_c, why)
            note = "creep ran away: past the minimum of mu_c, slip feeds itself"
            return self._slip(t_stop, T_run, r_c, note, runaway=True)
        if t_stop >= push.duration:
            self.res.stop_reason = StopReason.CREEPING
            return Next(t_stop, r_c, Mode.END)
        self.event(EventKind.CREEP_END, t_stop, T1, r_c, "the push stops rising")
        return Next(t_stop, r_c, Mode.STICK, level=T1)

    def _creep_rows(self, t0, t1, r_c):
        """Rows of a creep on ``(t0, t1]``: ``r_c`` with ``mu_c(r_c, T_ext(t)) = mu_s``.

        The last state (an event's) is found from the creep's start, not from the
        previous output step, so that it does not depend on ``dt``.
        """
        push, sheet, mu_s = self.push, self.sheet, self.sc.mu_s
        r_start, hi, past = r_c, None, [(push.T_ext(t0), r_c)]
        for t in self.out_times(t0, t1, last=True):
            T = push.T_ext(t)

            def mu_r(x, T=T):
                return sheet.mu(x, T)

            lo, guess = (r_start, None) if t == t1 else (r_c, _extrapolate(past, T))
            if t == t1 or hi is None or not mu_r(hi) < mu_s:
                hi = creep.least_mu(mu_r, lo, sheet.ejection_r_c(T, lo))[0]
            r_c = creep.creep_r_c(mu_r, lo, hi, mu_s, guess)
            past.append((T, r_c))
            self.row(t, T, r_c, self.solve(r_c, T), Phase.CREEP)
        return r_c

    # -- rate-dependent slip ---------------------------------------------------------------
    def _rate_slip(self, t_on, T_on, r_c, note):
        from .slip import rate_slip  # only scenes with [slip] pay for the DAE solver

        self.event(EventKind.SLIP_START, t_on, T_on, r_c, note)
        kw = dict(self.sheet.kw)
        t_out = [t for t in self.times if t > t_on]
        out = rate_slip(self.sc, t_on, r_c, t_out, kw, self._fixed_point)
        for t, T, rc, e in out.rows:
            self.row(t, T, rc, e, Phase.SLIP)
        self.q = None
        if out.kind is EventKind.EJECTION:
            return self._eject(out.t, out.T_ext, out.r_c, out.note)
        if out.kind is EventKind.RESTICK:
            self.event(EventKind.RESTICK, out.t, out.T_ext, out.r_c, out.note)
            return self._restuck(out.t, out.T_ext, out.r_c)
        self.res.stop_reason = StopReason.SLIPPING
        return Next(out.t, out.r_c, Mode.END)

    def _fixed_point(self, r_c, T):
        """Where a slip from ``r_c`` at constant ``T`` comes to rest (``mu_c = mu_k``, the
        first crossing ahead, as in the quasi-static cascade), or None (it runs away)."""
        sheet = self.sheet
        r_ej = sheet.ejection_r_c(T, r_c)
        if r_ej - r_c < DR_MERGE:
            return None
        res = cascade.resolve_forward(
            r_c, lambda x: sheet.mu(x, T), r_ej, self.sc.mu_k, tie=sheet.tie
        )
        return res.r_end if res.kind is EventKind.RESTICK else None


def _extrapolate(past, T):
    """The next creep ``r_c`` guessed from the last two (``r_c(T)`` is smooth), or None."""
    if len(past) < 2 or not past[-1][0] > past[-2][0]:
        return None
    (Ta, ra), (Tb, rb) = past[-2:]
    return rb + (rb - ra) * (T - Tb) / (Tb - Ta)


def _instead(err, scene) -> str:
    """The limits the material declares, after the error that stopped the run (a limit
    point's message already says what the model needs)."""
    if isinstance(err, LimitPointError) or type(scene.material).limits is Material.limits:
        return ""  # its message says it all / the material declares no limits
    return f"; the limits of {scene.material!r}: {scene.material.limits}"


def simulate(scene: Scene, n_sub: int = N_SUB) -> Result:
    """Run a scene: stick, slip and creep events, re-stick and ejection.

    Parameters
    ----------
    scene : Scene
        From :func:`ctrt_sim.load_scene` or :func:`ctrt_sim.scene_from_dict`.
    n_sub : int
        Sub-states drawn through a long quasi-static slip (fewer through short ones).

    Returns
    -------
    Result
        Events, time series and summary. A run that cannot go on stops there and
        says why (``stop_reason`` ``"error"`` or ``"not realizable"``, ``error`` the
        message, the rows up to that point kept); nothing is raised.

    Examples
    --------
    >>> import ctrt_sim as cs
    >>> res = cs.simulate(cs.load_scene("classic_quarter"))
    >>> res.ejected, [e.kind.value for e in res.events]
    (True, ['slip_start', 'ejection'])
    >>> round(res.events[0].T_ext, 4)  # the release tension (T0)
    0.1418
    """
    return Stepper(scene, n_sub).run()
