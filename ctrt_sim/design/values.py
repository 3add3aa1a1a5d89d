"""Uncertain inputs of a design: a number, ``{ uniform = [lo, hi] }`` or
``{ normal = [mean, sd] }``, each checked against its physical range, and the samples.

A normal is truncated to the physical range of its input (``> 0`` for lengths and the
modulus, ``>= 0`` for ``mu_s``, ``(0, 1]`` for ``mu_k / mu_s``) and sampled by inverting
its cumulative distribution on that range, so no sample is ever rejected or clipped.
Every input has its own random stream, child ``i`` of ``numpy.random.SeedSequence(seed)``
for the ``i``-th input of :data:`UNCERTAIN` (a fixed input draws nothing), so the samples
of one input do not change when another input is made uncertain or fixed.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from .._checks import fmt, interval

DISTRIBUTIONS = ("uniform", "normal")
# the inputs that may be uncertain, in sampling order: key -> (lo, lo_open, hi, hi_open)
UNCERTAIN = {
    "coin.diameter_mm": (0.0, True, None, True),
    "sheet.shear_modulus_MPa": (0.0, True, None, True),
    "sheet.thickness_mm": (0.0, True, None, True),
    "friction.static": (0.0, False, None, True),
    "friction.kinetic_ratio": (0.0, True, 1.0, False),
}
GRAMMAR = "a value is a number, { uniform = [lo, hi] } or { normal = [mean, sd] }"


@dataclass(frozen=True)
class Value:
    """One input: ``kind`` is ``"fixed"`` (``a`` the number), ``"uniform"`` (``a, b`` the
    bounds) or ``"normal"`` (``a, b`` the mean and standard deviation, before truncation
    to ``lo..hi``, the input's physical range). Units: those of the input's key."""

    key: str
    kind: str
    a: float
    b: float = 0.0

    @property
    def fixed(self) -> bool:
        """Whether the value is a plain number."""
        return self.kind == "fixed"

    @property
    def nominal(self) -> float:
        """The number, the uniform's midpoint, or the normal's mean."""
        return self.a if self.kind != "uniform" else 0.5 * (self.a + self.b)

    def as_data(self):
        """The value as a design file writes it (a number or a one-key table)."""
        return self.a if self.fixed else {self.kind: [self.a, self.b]}

    def words(self) -> str:
        """``"0.25"``, ``"uniform in [0.3, 0.5]"``, ``"normal(mean 0.25, sd 0.02)"``."""
        if self.fixed:
            return f"{self.a:g}"
        if self.kind == "uniform":
            return f"uniform in [{self.a:g}, {self.b:g}]"
        return f"normal(mean {self.a:g}, sd {self.b:g})"

    def truncation(self) -> tuple[str, float] | None:
        """For a normal: ``(the range in words, the probability it cuts off)``; else None."""
        if self.kind != "normal":
            return None
        lo, lo_open, hi, hi_open = UNCERTAIN[self.key]
        za, zb = _z(lo, self), _z(hi, self)
        cut = float(_ndtr(za) + _ndtr(-zb))
        return interval(lo, hi, lo_open, hi_open), cut

    def draw(self, rng: np.random.Generator, n: int) -> np.ndarray:
        """``n`` samples (a fixed value draws nothing from ``rng``)."""
        if self.fixed:
            return np.full(n, float(self.a))
        v = np.clip(rng.random(n), 1e-16, 1.0 - 1e-16)  # never an end of the range
        if self.kind == "uniform":
            return self.a + (self.b - self.a) * v
        lo, _, hi, _ = UNCERTAIN[self.key]
        from scipy.special import ndtri

        pa, pb = _ndtr(_z(lo, self)), _ndtr(_z(hi, self))
        x = self.a + self.b * ndtri(pa + (pb - pa) * v)
        return np.clip(x, lo if lo is not None else -np.inf, hi if hi is not None else np.inf)


def _z(bound, v: Value) -> float:
    if bound is None:
        return math.inf
    return (bound - v.a) / v.b


def _ndtr(z):
    from scipy.special import ndtr

    return ndtr(z)


def _number(x) -> bool:
    return not isinstance(x, bool) and isinstance(x, (int, float)) and math.isfinite(x)


def _inside(key: str, x: float) -> bool:
    lo, lo_open, hi, hi_open = UNCERTAIN[key]
    ok_lo = lo is None or (x > lo if lo_open else x >= lo)
    ok_hi = hi is None or (x < hi if hi_open else x <= hi)
    return ok_lo and ok_hi


def _where(key: str) -> str:
    lo, lo_open, hi, hi_open = UNCERTAIN[key]
    rng = interval(lo, hi, lo_open, hi_open)
    return rng if lo is None or hi is None else f"in {rng}"


def parse_value(key: str, raw, probs) -> Value | None:
    """``raw`` (a number or a one-key table) as a :class:`Value` of input ``key``, or None
    with one problem line naming ``key`` added to ``probs``.

    Parameters
    ----------
    key : str
        ``table.key``, one of :data:`UNCERTAIN`.
    raw : object
        What the file gives.
    probs : Problems
        Where problems go.

    Returns
    -------
    Value or None
    """
    if _number(raw):
        if not _inside(key, raw):
            probs.add(key, f"{key} = {fmt(raw)}: must be {_where(key)}")
            return None
        return Value(key, "fixed", float(raw))
    if not isinstance(raw, dict) or len(raw) != 1:
        probs.add(key, f"{key} = {fmt(raw)}: {GRAMMAR}")
        return None
    ((kind, pair),) = raw.items()
    if kind not in DISTRIBUTIONS:
        probs.add(key, f"{key}: unknown distribution '{kind}'; {GRAMMAR}")
        return None
    if not isinstance(pair, list) or len(pair) != 2 or not all(_number(x) for x in pair):
        what = "[lo, hi]" if kind == "uniform" else "[mean, sd]"
        probs.add(key, f"{key}.{kind} = {fmt(pair)}: must be two finite numbers {what}")
        return None
    a, b = float(pair[0]), float(pair[1])
    if kind == "uniform":
        if a >= b:
            probs.add(key, f"{key}.uniform = {fmt(pair)}: needs lo < hi")
            return None
        if not (_inside(key, a) and _inside(key, b)):
            probs.add(key, f"{key}.uniform = {fmt(pair)}: both ends must be {_where(key)}")
            return None
    else:
        if b <= 0:
            probs.add(key, f"{key}.normal = {fmt(pair)}: needs sd > 0")
            return None
        if not _inside(key, a):
            probs.add(key, f"{key}.normal = {fmt(pair)}: the mean must be {_where(key)}")
            return None
    return Value(key, kind, a, b)


def draw_all(values: dict[str, Value], n: int, seed: int) -> dict[str, np.ndarray]:
    """``n`` samples of every input of :data:`UNCERTAIN` (the same for a given seed).

    Parameters
    ----------
    values : dict
        ``key -> Value`` for every key of :data:`UNCERTAIN`.
    n : int
        Number of samples.
    seed : int
        The seed.

    Returns
    -------
    dict of ndarray
        ``key -> (n,)`` array, in the input's units.
    """
    streams = np.random.SeedSequence(seed).spawn(len(UNCERTAIN))
    return {
        key: values[key].draw(np.random.default_rng(ss), n)
        for key, ss in zip(UNCERTAIN, streams, strict=True)
    }


def truncation_notes(values: dict[str, Value]) -> list[str]:
    """One line per normal input: the range it is truncated to and what that cuts off."""
    out = []
    for key, v in values.items():
        t = v.truncation()
        if t is not None:
            rng, cut = t
            out.append(
                f"{key}: {v.words()} truncated to {rng} (cuts off {cut:.2g} of its probability)"
            )
    return out
