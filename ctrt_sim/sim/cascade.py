"""The quasi-static slip cascade at frozen edge tension.

Once the capstan limit is passed the rubber slides over the coin's edge and
``r_c`` changes with ``T_ext`` frozen (the slip is fast next to the push). The
cascade goes on until the kinetic friction holds again (re-stick: ``mu_c <=
mu_k`` forward, ``mu_c >= -mu_k`` backward) or no folded equilibrium is left
(ejection: ``T_ext >= T_max(r_c)``, or ``r_c -> 1``).

Pure function of callables, so it can be tested on its own:
``mu_of(r_c)`` gives ``mu_c`` at the frozen tension (``inf`` where no fold),
``T_max_of(r_c)`` the largest tension a fold at ``r_c`` carries.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass

from ..model._roots import brent

R_C_MAX = 1.0 - 1e-6  # a pocket at r_c -> 1 has shrunk to nothing: ejection
R_C_MIN = 1e-3


@dataclass(frozen=True)
class CascadeResult:
    """Sub-states ``(r_c, mu_c)`` in order, how it ended and where."""

    states: list[tuple[float, float]]
    kind: str  # "restick" or "ejection"
    r_c: float  # r_c at the end (re-stick point or last folded state)


def _root(f, a, b, xtol=1e-13):
    return brent(f, a, b, xtol=xtol, rtol=1e-13, what="cascade")


def ejection_r_c(T: float, r_c0: float, T_max_of: Callable[[float], float]) -> float:
    """Smallest ``r_c >= r_c0`` with ``T_max(r_c) = T`` (``T_max`` falls with ``r_c``)."""
    if T_max_of(R_C_MAX) > T:
        return R_C_MAX
    return _root(lambda x: T_max_of(x) - T, r_c0, R_C_MAX)


def run_cascade(
    r_c0: float,
    T: float,
    mu_of: Callable[[float], float],
    T_max_of: Callable[[float], float],
    mu_k: float,
    direction: int = +1,
    n_sub: int = 40,
) -> CascadeResult:
    """Advance ``r_c`` from ``r_c0`` (``direction = +1`` forward slip, ``-1`` back-slip)
    through ``n_sub`` sub-states, packed towards the end where things change fastest."""
    if direction > 0:
        r_end = ejection_r_c(T, r_c0, T_max_of)

        def held(mu):
            return mu <= mu_k
    else:
        r_end = R_C_MIN

        def held(mu):
            return mu >= -mu_k

    target = mu_k if direction > 0 else -mu_k
    states = [(r_c0, mu_of(r_c0))]
    prev = r_c0
    for j in range(1, n_sub):
        u = j / n_sub
        x = r_c0 + (r_end - r_c0) * (1.0 - (1.0 - u) ** 2)
        mu = mu_of(x)
        if held(mu):
            xr = _root(lambda y: mu_of(y) - target, prev, x)
            states.append((xr, target))
            return CascadeResult(states, "restick", xr)
        states.append((x, mu))
        prev = x
    if direction < 0:
        return CascadeResult(states, "restick", prev)
    return CascadeResult(states, "ejection", r_end if math.isfinite(r_end) else prev)
