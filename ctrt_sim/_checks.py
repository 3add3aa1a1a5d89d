"""Argument rules shared by every entry point: one home for each range.

The Python API, scene files, sweep files and the command line all check
``r_c``, ``r_m`` and ``rtol`` here, so a value is accepted or refused the same
way wherever it is given. Messages are one line naming the argument.
"""

from __future__ import annotations

import difflib
import math

from .errors import InputError

RTOL_RANGE = (1e-12, 1e-2)  # relative tolerance of an equilibrium solve
R_M_DEFAULT = 1.2  # paper: "we have chosen r_m = 1.2 somewhat arbitrarily"


def fmt(v) -> str:
    """A value as it appears in a message: ``repr``, cut to 60 characters."""
    s = repr(v)
    return s if len(s) <= 60 else s[:57] + "..."


def suggest(key: str, allowed) -> str:
    """``" (did you mean 'x'?)"`` for the closest allowed name, or ``""``."""
    m = difflib.get_close_matches(str(key), [str(a) for a in allowed], n=1, cutoff=0.6)
    return f" (did you mean '{m[0]}'?)" if m else ""


def interval(lo, hi, lo_open=True, hi_open=True) -> str:
    """``"(0, 1)"``, ``"[1e-12, 0.01]"``, ``"> 0"`` ...: an allowed range as text."""
    if hi is None:
        return f"{'>' if lo_open else '>='} {lo:g}"
    if lo is None:
        return f"{'<' if hi_open else '<='} {hi:g}"
    return f"{'(' if lo_open else '['}{lo:g}, {hi:g}{')' if hi_open else ']'}"


def number(name, x, lo=None, hi=None, lo_open=True, hi_open=True) -> float:
    """``x`` as a finite float inside the given range, or :class:`InputError` naming ``name``."""
    if isinstance(x, bool) or not isinstance(x, (int, float)):
        raise InputError(f"{name} = {fmt(x)}: must be a real number", key=name)
    x = float(x)
    if not math.isfinite(x):
        raise InputError(f"{name} = {x!r}: must be finite", key=name)
    bad_lo = lo is not None and (x <= lo if lo_open else x < lo)
    bad_hi = hi is not None and (x >= hi if hi_open else x > hi)
    if bad_lo or bad_hi:
        rng = interval(lo, hi, lo_open, hi_open)
        where = rng if lo is None or hi is None else f"in {rng}"
        raise InputError(f"{name} = {x:g}: must be {where}", key=name)
    return x


def check_r_c(r_c) -> float:
    """``r_c`` in ``(0, 1)``: the material radius that lands on the coin's edge."""
    return number("r_c", r_c, 0.0, 1.0)


def check_r_m(r_m, r_c: float) -> float:
    """``r_m > r_c``: the held edge lies outside the coin's material radius.

    (That the rim also lies beyond the hole is checked by the solver, which knows
    the hole.)
    """
    r_m = number("r_m", r_m)
    if not r_m > r_c:
        raise InputError(f"r_m = {r_m:g}: must be > r_c = {r_c:g}", key="r_m")
    return r_m


def check_rtol(rtol) -> float:
    """``rtol`` in :data:`RTOL_RANGE` (closed)."""
    return number("rtol", rtol, RTOL_RANGE[0], RTOL_RANGE[1], False, False)
