"""The scene's sheet as the stepper asks about it: states, ``mu_c``, ``T_max``, release.

A thin layer over :mod:`ctrt_sim.model.equilibrium` that fixes the material,
``r_m`` and ``rtol`` of a scene, caches ``T_max(r_c)`` and says "no fold" the
way the slip functions want it (``mu_c = inf``). Units: coin radii, T0.
"""

from __future__ import annotations

import math

from ..errors import BeyondLimitError, NoEquilibriumError, NotRealizableError
from ..model.batch import equilibrium_batch
from ..model.equilibrium import T_max, equilibrium, release_state, solver_for
from ..model.state import make_state
from . import cascade

LIMIT_BISECTIONS = 60
BATCH_SCANS = False  # scans of ~24 states: the scalar solver is as fast as the batch one


class Sheet:
    """The sheet of one scene (material, ``r_m``, ``rtol``)."""

    def __init__(self, scene):
        self.kw = dict(material=scene.material, r_m=scene.r_m, rtol=scene.rtol)
        self.material = scene.material
        self._tmax: dict[float, float] = {}

    def state(self, r_c: float, T: float, q_guess=None):
        """The equilibrium at ``(r_c, T)``; :class:`NotRealizableError` if it is not physical."""
        e = equilibrium(r_c, T, q_guess=q_guess, **self.kw)
        if not e.valid:
            raise NotRealizableError(f"at r_c = {r_c:.6g}, T_ext = {T:.6g} T0: {e.reason}")
        return e

    def states_at(self, r_c: float, Ts) -> list:
        """The equilibria at one ``r_c`` and many ``T_ext`` (the batch solver), as
        :class:`Equilibrium` objects; a state the batch cannot give is solved alone
        (which says why)."""
        d = equilibrium_batch(r_c, Ts, **self.kw)
        solver = solver_for(self.material)
        out = []
        for k, T in enumerate(Ts):
            if not d["valid"][k]:
                out.append(self.state(r_c, T))
                continue
            out.append(
                make_state(
                    solver,
                    self.material,
                    r_c,
                    float(d["r_h"][k]),
                    float(d["R_h"][k]),
                    float(T),
                    float(d["T_top"][k]),
                    float(d["T_bottom"][k]),
                    self.kw["r_m"],
                    self.kw["rtol"],
                )
            )
        return out

    def mu(self, r_c: float, T: float) -> float:
        """``mu_c(r_c, T)``; ``inf`` where no fold exists (``T >= T_max(r_c)``)."""
        try:
            return self.state(r_c, T).mu_c
        except BeyondLimitError:
            raise
        except NotRealizableError:
            raise
        except NoEquilibriumError:
            return math.inf

    def mu_many(self, rs, T: float) -> list[float]:
        """``mu_c`` at many ``r_c`` and one ``T`` at once (the batch solver); ``inf`` where no
        fold exists. A state the batch cannot give is solved alone (which says why)."""
        d = equilibrium_batch(rs, T, **self.kw)
        out = []
        for r, mu, ok, tm in zip(rs, d["mu_c"], d["valid"], d["T_max"], strict=True):
            if ok:
                out.append(float(mu))
            elif math.isfinite(tm) and T >= tm:
                out.append(math.inf)
            else:
                out.append(self.mu(float(r), T))
        return out

    def scanner(self, T: float):
        """How to scan ``mu_c`` along ``r_c`` at ``T``: all at once with the batch solver when
        :data:`BATCH_SCANS` (None: one scalar solve per point)."""
        return (lambda xs: self.mu_many(xs, T)) if BATCH_SCANS else None

    def T_max(self, r_c: float) -> float:
        """``T_max(r_c)`` (cached)."""
        if r_c not in self._tmax:
            self._tmax[r_c] = T_max(r_c, **self.kw)
        return self._tmax[r_c]

    def ejection_r_c(self, T: float, r0: float) -> float:
        """Where the fold vanishes at tension ``T``, from ``r0`` on."""
        return cascade.ejection_r_c(T, r0, self.T_max)

    def release(self, r_c: float, mu_s: float) -> float:
        """The release tension at ``r_c`` (:class:`CannotHoldError` if none at rest)."""
        return release_state(r_c, mu_s, **self.kw).T_ext

    def valid_limit(self, r_c: float) -> float:
        """The largest ``T_ext`` at which the state at ``r_c`` is realizable (bisection)."""
        lo, hi = 0.0, self.T_max(r_c)
        for _ in range(LIMIT_BISECTIONS):
            mid = 0.5 * (lo + hi)
            try:
                ok = equilibrium(r_c, mid, **self.kw).valid
            except NoEquilibriumError:
                ok = False
            lo, hi = (mid, hi) if ok else (lo, mid)
        return lo
