"""The push protocol: a piecewise-linear edge tension ``T_ext(t)`` built from steps.

A step is ``{ramp_to = T, duration = D}`` (linear from the current value to
``T`` in T0 units over ``D`` seconds) or ``{hold = D}``. The profile starts at
``start`` (default 0). Pure data and pure functions: the slip simulator asks
for values, for the exact time a level is first reached, and for the step
index at a time.
"""

from __future__ import annotations

import bisect
import functools
from dataclasses import dataclass


@dataclass(frozen=True)
class Segment:
    """One linear piece: ``T_ext`` goes from ``T_start`` at ``t0`` to ``T_end`` at ``t1``.

    Times in s, tensions in T0 units; ``step`` is the index of the scene step
    this piece comes from.
    """

    t0: float
    t1: float
    T_start: float
    T_end: float
    step: int

    def value(self, t: float) -> float:
        """``T_ext`` at ``t`` (linear between the ends)."""
        if self.t1 == self.t0:
            return self.T_end
        w = (t - self.t0) / (self.t1 - self.t0)
        return self.T_start + w * (self.T_end - self.T_start)


@dataclass(frozen=True)
class Push:
    """A push profile; ``segments`` cover ``[0, duration]`` in order.

    ``steps`` and ``start`` are the scene's own description (kept to echo it).
    """

    segments: tuple[Segment, ...]
    steps: tuple = ()
    start: float = 0.0

    @classmethod
    def from_steps(cls, steps, start: float = 0.0) -> Push:
        """Build from step dicts (already validated: see :mod:`ctrt_sim.sim.scene`)."""
        t, T = 0.0, float(start)
        segs, norm = [], []
        for i, st in enumerate(steps):
            if "hold" in st:
                d = float(st["hold"])
                segs.append(Segment(t, t + d, T, T, i))
                norm.append({"hold": d})
            else:
                d, T1 = float(st["duration"]), float(st["ramp_to"])
                segs.append(Segment(t, t + d, T, T1, i))
                norm.append({"ramp_to": T1, "duration": d})
                T = T1
            t += d
        return cls(tuple(segs), tuple(norm), float(start))

    @property
    def duration(self) -> float:
        """Length of the push (s)."""
        return self.segments[-1].t1

    @property
    def peak(self) -> float:
        """Largest edge tension of the push (T0)."""
        return max(max(s.T_start, s.T_end) for s in self.segments)

    @functools.cached_property
    def _ends(self) -> tuple[float, ...]:
        return tuple(s.t1 for s in self.segments)

    def _index(self, t: float) -> int:
        return min(bisect.bisect_left(self._ends, t), len(self.segments) - 1)

    def T_ext(self, t: float) -> float:
        """Edge tension (T0 units) at time ``t`` (s)."""
        return self.segments[self._index(t)].value(t)

    def segment_at(self, t: float) -> Segment:
        """The segment that gives ``T_ext`` at ``t`` (at a boundary: the one ending there)."""
        return self.segments[self._index(t)]

    def step_at(self, t: float) -> int:
        """Index of the scene step active at ``t``."""
        return self.segments[self._index(t)].step

    def first_reach(self, level: float, t_from: float, t_to: float) -> float | None:
        """Earliest ``t`` in ``[t_from, t_to]`` with ``T_ext(t) >= level``, exactly
        (linear inversion inside the segment), or ``None``."""
        if self.T_ext(t_from) >= level:
            return t_from
        for s in self.segments[self._index(t_from) :]:
            if s.t0 > t_to:
                break
            a, b = max(s.t0, t_from), min(s.t1, t_to)
            if b < a:
                continue
            Ta, Tb = s.value(a), s.value(b)
            if Tb >= level > Ta:
                return a + (level - Ta) / (Tb - Ta) * (b - a)
        return None

    def first_exceed(self, level: float, t_from: float) -> float | None:
        """The instant the push first rises above ``level`` at or after ``t_from``:
        ``inf {t >= t_from : T_ext(t) > level}``, exactly (linear inversion), or ``None``.

        This is the slip onset for a release tension ``level``: the capstan holds while
        ``T_ext <= level``, so a hold exactly at the level does not slip, and a rise
        from it slips at once.
        """
        for s in self.segments[self._index_after(t_from) :]:
            a = max(s.t0, t_from)
            Ta, Tb = s.value(a), s.T_end
            if Ta > level:
                return a
            if Tb > level:
                return a + (level - Ta) / (Tb - Ta) * (s.t1 - a)
        return None

    def rise_end(self, t: float) -> float:
        """End of the stretch of rising segments that starts at ``t`` (``t`` itself if the
        push does not rise just after ``t``)."""
        end = t
        for s in self.segments[self._index_after(t) :]:
            if not s.T_end > s.T_start:
                break
            end = s.t1
        return end

    def _index_after(self, t: float) -> int:
        """Index of the segment just after ``t`` (at a boundary: the one starting there)."""
        ends = [s.t1 for s in self.segments]
        return min(bisect.bisect_right(ends, t), len(self.segments) - 1)

    def breakpoints(self) -> list[float]:
        """Segment boundaries (s), from 0 to the duration."""
        return [0.0] + [s.t1 for s in self.segments]
