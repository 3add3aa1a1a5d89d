"""The scene's sheet as the stepper asks about it: states, ``mu_c``, ``T_max``, release.

A thin layer over :mod:`ctrt_sim.model.equilibrium` that fixes the material,
``r_m`` and ``rtol`` of a scene, caches ``T_max(r_c)`` and says "no fold" the
way the slip functions want it (``mu_c = inf``). Units: coin radii, T0.

Every cache that can change a result belongs to the run: the Sheet owns the warm
store of its path (what the solves on each curve left, passed down as
``equilibrium(..., warm=...)``), so two runs of a scene in one process, or in two,
give identical numbers. ``mu_c`` along ``r_c`` is scanned one scalar solve per point:
measured on the shipped scenes, the batch solver is 10-35 times slower for these
scans of ~24 states at different ``r_c`` (and it is not the same function to the last
digits).
"""

from __future__ import annotations

import math

from ..errors import BeyondLimitError, NoEquilibriumError, NotRealizableError
from ..model.batch import equilibrium_batch
from ..model.equilibrium import T_max, equilibrium, outward_release, solver_for
from ..model.state import make_state
from . import cascade

LIMIT_BISECTIONS = 60


class Sheet:
    """The sheet of one scene (material, ``r_m``, ``rtol``)."""

    def __init__(self, scene):
        self.kw = dict(material=scene.material, r_m=scene.r_m, rtol=scene.rtol)
        self.material = scene.material
        self._tmax: dict[float, float] = {}
        self.warm: dict = {}  # this run's warm starts (what each curve's solves left)
        self.tie = cascade.mu_tie(scene.rtol, scene.mu_k)  # mu_c values closer are equal

    def state(self, r_c: float, T: float, q_guess=None):
        """The equilibrium at ``(r_c, T)``; :class:`NotRealizableError` if it is not physical.
        With ``q_guess`` (a step along a path) it starts from this run's warm store."""
        e = equilibrium(r_c, T, q_guess=q_guess, warm=self.warm, **self.kw)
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

    def T_max(self, r_c: float) -> float:
        """``T_max(r_c)`` (cached)."""
        if r_c not in self._tmax:
            self._tmax[r_c] = T_max(r_c, **self.kw)
        return self._tmax[r_c]

    def ejection_r_c(self, T: float, r0: float) -> float:
        """Where the fold vanishes at tension ``T``, from ``r0`` on."""
        return cascade.ejection_r_c(T, r0, self.T_max)

    def release(self, r_c: float, mu_s: float) -> float:
        """The release tension at ``r_c`` (:class:`CannotHoldError` if ``mu_c > mu_s`` at
        rest; a rest state the tension under the edge wins, ``mu_c < -mu_s``, is left to
        the stepper's back-slip)."""
        return outward_release(r_c, mu_s, **self.kw).T_ext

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
