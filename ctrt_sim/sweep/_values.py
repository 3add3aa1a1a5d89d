"""The value grammar shared by ``[grid]`` and ``[map]``: a list, a scalar, or a range
``{ from, to, num[, scale = "linear" | "log"] }``."""

from __future__ import annotations

import math

from .._checks import fmt as _fmt
from .._checks import suggest as _suggest

MAX_VALUES = 10_000
_RANGE_KEYS = ("from", "to", "num", "scale")


def range_values(where: str, spec: dict, errs: list):
    """``{from, to, num[, scale = "linear" | "log"]}`` -> list of floats (12 digits)."""
    bad = [k for k in spec if k not in _RANGE_KEYS]
    for k in bad:
        errs.append(
            f"{where}.{k}: unknown key{_suggest(k, _RANGE_KEYS)}; a range has from, to, num"
            " and optionally scale"
        )
    missing = [k for k in ("from", "to", "num") if k not in spec]
    if missing:
        errs.append(f"{where}: missing {', '.join(missing)} (a range is {{ from, to, num }})")
    if bad or missing:
        return None
    a, b, n = spec["from"], spec["to"], spec["num"]
    scale = spec.get("scale", "linear")
    for k, v in (("from", a), ("to", b)):
        if isinstance(v, bool) or not isinstance(v, (int, float)) or not math.isfinite(v):
            errs.append(f"{where}.{k} = {_fmt(v)}: must be a finite number")
            return None
    if isinstance(n, bool) or not isinstance(n, int) or not 1 <= n <= MAX_VALUES:
        errs.append(f"{where}.num = {_fmt(n)}: must be a whole number in [1, {MAX_VALUES}]")
        return None
    if scale not in ("linear", "log"):
        errs.append(f"{where}.scale = {_fmt(scale)}: must be 'linear' or 'log'")
        return None
    if scale == "log" and not (a > 0 and b > 0):
        errs.append(f"{where}: a log range needs from > 0 and to > 0")
        return None
    if n == 1:
        return [float(a)]
    if scale == "log":
        la, lb = math.log(a), math.log(b)
        vals = [math.exp(la + (lb - la) * i / (n - 1)) for i in range(n)]
    else:
        vals = [a + (b - a) * i / (n - 1) for i in range(n)]
    vals[0], vals[-1] = float(a), float(b)
    return [float(f"{v:.12g}") for v in vals]
