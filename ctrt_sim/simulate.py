"""The push simulator: quasi-static time stepping with stick-slip events.

Stick: ``r_c`` frozen; each output step solves the equilibrium at
``(r_c, T_ext(t))`` (warm-started from the previous step) and the capstan
criterion ``mu_c <= mu_s``. Onset: since ``mu_c`` rises with ``T_ext``, it
happens exactly when ``T_ext(t)`` reaches ``release_tension(r_c, mu_s)``;
that time is found by inverting the linear push segment, independent of
``dt``. Slip: the quasi-static cascade (:mod:`ctrt_sim.cascade`) at frozen
``T_ext``, or, with ``[slip] drag``, the rate-dependent DAE (:mod:`ctrt_sim.slip`)
while the push goes on. Units: s, coin radii, T0 = 4 G h0.
"""

from __future__ import annotations

import csv
import math
from dataclasses import asdict, dataclass, field

from .cascade import run_cascade
from .equilibrium import T_max, equilibrium, release_state
from .errors import CtrtError, NoEquilibriumError
from .scene import Scene

COLUMNS = ["t_s", "step", "T_ext_T0", "r_c", "r_h", "R_h", "mu_c", "phase"]
UNIT_COLUMNS = ["T_ext_N_per_m", "edge_force_N"]


@dataclass(frozen=True)
class Event:
    """A stick-slip event: ``kind`` in slip_start, restick, ejection, back_slip."""

    kind: str
    t: float
    T_ext: float
    r_c: float
    note: str = ""

    def as_dict(self) -> dict:
        return asdict(self)


@dataclass
class Result:
    """Outcome of :func:`simulate`.

    ``rows``: one dict per output step or cascade sub-state, keys ``COLUMNS``
    (plus ``UNIT_COLUMNS`` with ``[units]``); ``phase`` is ``stick``, ``slip``
    or ``ejected``; quantities undefined after ejection are ``None``.
    """

    scene: Scene
    events: list[Event] = field(default_factory=list)
    rows: list[dict] = field(default_factory=list)
    stop_reason: str = "end of push"
    error: str | None = None

    @property
    def ejected(self) -> bool:
        return any(e.kind == "ejection" for e in self.events)

    def first(self, kind: str) -> Event | None:
        return next((e for e in self.events if e.kind == kind), None)

    @property
    def columns(self) -> list[str]:
        return COLUMNS + (UNIT_COLUMNS if self.scene.units else [])

    def summary(self) -> dict:
        """The ``summary.json`` content (DESIGN.md section 7); deterministic."""
        sc = self.scene

        def ev(e):
            return None if e is None else {"t": e.t, "T_ext": e.T_ext, "r_c": e.r_c}

        out = {
            "scene": sc.name,
            "material": repr(sc.material),
            "r_c": sc.r_c,
            "r_m": sc.r_m,
            "mu_s": sc.mu_s,
            "mu_k": sc.mu_k,
            "slip_model": "rate-dependent" if sc.drag else "quasi-static",
            "drag": sc.drag,
            "ejected": self.ejected,
            "release": ev(self.first("slip_start")),
            "ejection": ev(self.first("ejection")),
            "events": [e.as_dict() for e in self.events],
            "stop_reason": self.stop_reason,
            "error": self.error,
            "n_rows": len(self.rows),
        }
        if sc.units:
            T0 = sc.units.T0_N_per_m
            rel = self.first("slip_start")
            out["units"] = {
                "T0_N_per_m": T0,
                "release_T_ext_N_per_m": None if rel is None else rel.T_ext * T0,
            }
        return out

    def to_csv(self, path) -> None:
        """Write the time series; empty cells where a quantity is undefined."""
        cols = self.columns
        with open(path, "w", newline="") as fh:
            w = csv.writer(fh)
            w.writerow(cols)
            for r in self.rows:
                w.writerow(["" if r.get(c) is None else _cell(r.get(c)) for c in cols])


def _cell(v):
    return repr(v) if isinstance(v, float) else v


class Stepper:
    """Runs one scene. Holds the stepping state; the physics lives in pure functions."""

    def __init__(self, scene: Scene, n_sub: int = 40):
        self.sc = scene
        self.n_sub = n_sub
        self.kw = dict(material=scene.material, r_m=scene.r_m, rtol=scene.rtol)
        self.res = Result(scene)
        self.q = None

    # -- helpers -----------------------------------------------------------------
    def solve(self, r_c, T):
        e = equilibrium(r_c, T, q_guess=self.q, **self.kw)
        self.q = e.q
        return e

    def row(self, t, T, r_c, e, phase):
        sc = self.sc
        r = {
            "t_s": t,
            "step": sc.push.step_at(t),
            "T_ext_T0": T,
            "r_c": r_c,
            "r_h": None if e is None else e.r_h,
            "R_h": None if e is None else e.R_h,
            "mu_c": None if e is None else e.mu_c,
            "phase": phase,
        }
        if sc.units:
            T0 = sc.units.T0_N_per_m
            r["T_ext_N_per_m"] = T * T0
            if e is None:
                r["edge_force_N"] = None
            else:  # total radial pull on the held edge: T_ext * 2 pi R(r_m), R in mm
                R_m_mm = e.rim_radius() * sc.units.coin_radius_mm
                r["edge_force_N"] = T * T0 * 2.0 * math.pi * R_m_mm * 1e-3
        self.res.rows.append(r)

    def event(self, kind, t, T, r_c, note=""):
        self.res.events.append(Event(kind, t, T, r_c, note))

    def release(self, r_c):
        """Release tension at ``r_c``, or None if the pocket cannot hold at rest."""
        try:
            return release_state(r_c, self.sc.mu_s, **self.kw).T_ext
        except NoEquilibriumError as e:
            if "at rest" in str(e):
                return None
            raise

    # -- the run -----------------------------------------------------------------
    def run(self) -> Result:
        sc, res = self.sc, self.res
        push = sc.push
        n = max(1, math.ceil(push.duration / sc.dt - 1e-9))
        times = [min(k * sc.dt, push.duration) for k in range(n + 1)]
        r_c = sc.r_c
        T_rel = self.release(r_c)
        t_prev = 0.0
        k = 0
        try:
            while k < len(times):
                t = times[k]
                T = push.T_ext(t)
                if T_rel is None or T >= T_rel:
                    # slip onset: the exact instant the capstan limit is reached
                    if T_rel is None:
                        t_on, T_on = t_prev, push.T_ext(t_prev)
                        note = "the pocket cannot hold even at rest (mu_c > mu_s at t = 0)"
                    else:
                        t_on, T_on = push.first_reach(T_rel, t_prev, t), T_rel
                        note = "mu_c reached mu_s"
                    self.event("slip_start", t_on, T_on, r_c, note)
                    r_c, k, t_prev, ended = self.slip(t_on, T_on, r_c, times, k)
                    if ended:
                        return res
                    T_rel = self.release(r_c)
                    continue
                e = self.solve(r_c, T)
                if e.mu_c < -sc.mu_s:  # bottom tension wins: back-slip
                    self.event("back_slip", t, T, r_c, "T_bottom > T_top exp(pi mu_s)")
                    r_c = self.cascade(t, T, r_c, direction=-1)
                    T_rel = self.release(r_c)
                    continue
                self.row(t, T, r_c, e, "stick")
                t_prev = t
                k += 1
        except CtrtError as err:
            t = times[min(k, len(times) - 1)]
            res.error = (
                f"solve failed at t = {t:.6g} s (output step {k}, push step "
                f"{push.step_at(t)}), r_c = {r_c:.6g}, T_ext = {push.T_ext(t):.6g} T0: {err}"
            )
            res.stop_reason = "error"
        return res

    def slip(self, t_on, T_on, r_c, times, k):
        """Handle one slip from its onset; returns ``(r_c, next k, t_end, run ended?)``."""
        sc = self.sc
        if sc.drag is None:
            r_new = self.cascade(t_on, T_on, r_c, direction=+1)
            return r_new, k, t_on, self.res.ejected
        from .slip import rate_slip  # only scenes with [slip] pay for the DAE solver

        out = rate_slip(sc, t_on, r_c, [t for t in times[k:] if t > t_on], self.kw)
        for t, T, rc, e in out.rows:
            self.row(t, T, rc, e, "slip")
        k += sum(1 for t in times[k:] if t <= out.t)
        self.q = None
        if out.kind == "ejection":
            self.event("ejection", out.t, out.T_ext, out.r_c, out.note)
            self.row(out.t, out.T_ext, out.r_c, None, "ejected")
            self.res.stop_reason = "ejection"
            return out.r_c, k, out.t, True
        if out.kind == "restick":
            self.event("restick", out.t, out.T_ext, out.r_c, out.note)
            return out.r_c, k, out.t, False
        self.res.stop_reason = "end of push (still slipping)"
        return out.r_c, k, out.t, True

    def cascade(self, t, T, r_c, direction):
        sc = self.sc
        kw = self.kw

        seen = {}

        def mu_of(x):
            try:
                e = equilibrium(x, T, **kw)
            except NoEquilibriumError:
                return math.inf
            if not e.valid:  # e.g. a Hookean fold with R' >= 0: no pocket to hold
                return math.inf
            seen[x] = e
            return e.mu_c

        def tmax_of(x):
            return T_max(x, **kw)

        c = run_cascade(r_c, T, mu_of, tmax_of, sc.mu_k, direction, self.n_sub)
        for x, _ in c.states:
            if x in seen:  # only realizable folds are shown
                self.row(t, T, x, seen[x], "slip")
        self.q = None
        if c.kind == "ejection":
            self.event("ejection", t, T, c.r_c, "no folded equilibrium left (T_ext >= T_max)")
            self.row(t, T, c.r_c, None, "ejected")
            self.res.stop_reason = "ejection"
        else:
            self.event("restick", t, T, c.r_c, "kinetic friction holds (|mu_c| <= mu_k)")
        return c.r_c


def simulate(scene: Scene, n_sub: int = 40) -> Result:
    """Run a scene (see :func:`ctrt_sim.scene.load_scene`); returns a :class:`Result`."""
    return Stepper(scene, n_sub).run()
