"""The push simulator: quasi-static time stepping with stick-slip events.

Stick: ``r_c`` frozen; each output step solves the equilibrium at
``(r_c, T_ext(t))`` (warm-started from the previous step) and the capstan
criterion ``mu_c <= mu_s``. Onset: since ``mu_c`` rises with ``T_ext``, it
happens exactly when ``T_ext(t)`` reaches ``release_tension(r_c, mu_s)``;
that time is found by inverting the linear push segment, independent of
``dt``. Slip: the quasi-static cascade (:mod:`ctrt_sim.sim.cascade`) at frozen
``T_ext``, or, with ``[slip] drag``, the rate-dependent DAE (:mod:`ctrt_sim.sim.slip`)
while the push goes on. Units: s, coin radii, T0 = 4 G h0.
"""

from __future__ import annotations

import math

from ..errors import CannotHoldError, CtrtError, NoEquilibriumError
from ..model import capstan
from ..model.equilibrium import T_max, equilibrium, release_state
from .cascade import run_cascade
from .result import Event, Result
from .scene import Scene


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
            else:  # total radial pull on the held edge: T_ext * 2 pi R(r_m)
                r["edge_force_N"] = capstan.edge_force_N(
                    T, T0, e.rim_radius(), sc.units.coin_radius_mm
                )
        self.res.rows.append(r)
        self.res.states.append(e)

    def event(self, kind, t, T, r_c, note=""):
        self.res.events.append(Event(kind, t, T, r_c, note))

    def release(self, r_c):
        """Release tension at ``r_c``, or None if the pocket cannot hold at rest."""
        try:
            return release_state(r_c, self.sc.mu_s, **self.kw).T_ext
        except CannotHoldError:
            return None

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
    """Run a scene: stick, slip events, the cascade and the ejection.

    Parameters
    ----------
    scene : Scene
        From :func:`ctrt_sim.load_scene` or :func:`ctrt_sim.scene_from_dict`.
    n_sub : int
        Sub-states drawn through a quasi-static cascade.

    Returns
    -------
    Result
        Events, time series and summary. A solve that fails mid-run stops the run
        (``stop_reason = "error"``, ``error`` says where); nothing is raised.
    """
    return Stepper(scene, n_sub).run()
